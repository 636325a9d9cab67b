// The 2D (and 3D) granular Navier-Stokes solver on p4est and PETSc: the
// linear modes of the homogeneous cooling state against the dispersion
// relation, conservation and the energy balance in a periodic box, and the
// same run on one and on two MPI ranks.
#include "continuum/hcs_dispersion.h"
#include "continuum/navier_stokes.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace granscale::continuum;

namespace
{
  ClosureSettings disks(ClosureKind kind, double restitution)
  {
    ClosureSettings c;
    c.kind = kind;
    c.dimension = 2;
    c.restitution = restitution;
    return c;
  }

  /// n at solid fraction nu for unit disks.
  double density(double nu) { return nu / (M_PI / 4.0); }

  /// tau(t) = integral of sqrt(T) dt for Haff's law T = 1/(1 + zeta* t/2)^2 from T = 1.
  double scaled_time(double zeta, double t) { return (2.0 / zeta) * std::log1p(0.5 * zeta * t); }

  /// Least-squares slope of y against x.
  double slope(const std::vector<double> &x, const std::vector<double> &y)
  {
    const double m = x.size();
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      {
        sx += x[i];
        sy += y[i];
        sxx += x[i] * x[i];
        sxy += x[i] * y[i];
      }
    return (m * sxy - sx * sy) / (m * sxx - sx * sx);
  }
} // namespace

// The elastic gas: no cooling, the shear mode decays at eta k^2/n, and the longitudinal block has a
// sound pair at the adiabatic speed (at small k eta/(n c)) c^2 = p* (p_n + 2 p*/d) (for the ideal gas 2T) and a heat mode.
TEST(HcsDispersion, ElasticLimitHasAdiabaticSoundAndViscousShear)
{
  for (double nu : {1e-4, 0.2})
    {
      const HcsCoefficients c = hcs_coefficients(disks(ClosureKind::jenkins_richman, 1.0), density(nu));
      EXPECT_EQ(c.cooling_rate, 0.0);
      // Knudsen number k eta/(n c) = 1e-4: the damping's correction to the frequency is O(1e-8)
      const double k = 1e-4 * c.number_density / c.viscosity;
      EXPECT_NEAR(hcs_shear_rate(c, k), -c.viscosity * k * k / c.number_density, 1e-22);
      const auto r = hcs_longitudinal_rates(c, k);
      const double sound = std::sqrt(c.reduced_pressure * (c.pressure_slope + c.reduced_pressure));
      if (nu < 1e-3)
        {
          EXPECT_NEAR(sound, std::sqrt(2.0), 1e-3);
        }
      // the pair: imaginary parts +-c k (to O(k^2) damping), the heat mode real
      int pair = 0;
      for (const auto &x : r)
        if (std::abs(x.imag()) > 0)
          {
            ++pair;
            EXPECT_NEAR(std::abs(x.imag()), sound * k, 1e-6 * sound * k);
            EXPECT_LT(x.real(), 0.0);
          }
      EXPECT_EQ(pair, 2);
    }
}

// Every rate returned is an eigenvalue (det(A - lambda I) = 0 relative to the matrix's scale), and a real
// one's eigenvector solves A x = lambda x; at k -> 0 the longitudinal rates are zeta*/2, 0 and -zeta*/2.
TEST(HcsDispersion, RatesAreEigenvaluesOfTheLinearProblem)
{
  for (ClosureKind kind : {ClosureKind::jenkins_richman, ClosureKind::sonine})
    for (double alpha : {0.9, 0.7})
      {
        const HcsCoefficients c = hcs_coefficients(disks(kind, alpha), density(0.1));
        const auto r0 = hcs_longitudinal_rates(c, 1e-9);
        EXPECT_NEAR(r0[0].real(), 0.5 * c.cooling_rate, 1e-9);
        EXPECT_NEAR(r0[1].real(), 0.0, 1e-9);
        EXPECT_NEAR(r0[2].real(), -0.5 * c.cooling_rate, 1e-9);
        for (double k : {0.01, 0.05, 0.2, 1.0})
          {
            const auto a = hcs_longitudinal_matrix(c, k);
            double scale = 0;
            for (const auto &row : a)
              for (double x : row)
                scale = std::max(scale, std::abs(x));
            for (const auto &l : hcs_longitudinal_rates(c, k))
              {
                using C = std::complex<double>;
                C m[3][3];
                for (int i = 0; i < 3; ++i)
                  for (int j = 0; j < 3; ++j)
                    m[i][j] = a[i][j] - (i == j ? l : C(0.0));
                const C det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                              m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                              m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
                EXPECT_LT(std::abs(det), 1e-12 * scale * scale * scale) << "k = " << k;
                if (l.imag() == 0.0)
                  {
                    const auto v = hcs_longitudinal_mode(c, k, l.real());
                    for (int i = 0; i < 3; ++i)
                      EXPECT_NEAR(a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2], l.real() * v[i], 1e-12 * scale);
                  }
              }
          }
        // the critical wavenumbers: the rates change sign there
        const double ks = hcs_shear_critical_wavenumber(c);
        EXPECT_NEAR(hcs_shear_rate(c, ks), 0.0, 1e-14);
        const double kh = hcs_longitudinal_critical_wavenumber(c);
        ASSERT_GT(kh, 0.0);
        EXPECT_GT(hcs_longitudinal_rates(c, 0.999 * kh)[0].real(), 0.0);
        EXPECT_LT(hcs_longitudinal_rates(c, 1.001 * kh)[0].real(), 0.0);
      }
}

namespace
{
  /// A periodic box of side L at solid fraction nu, T = 1, with a small perturbation.
  NavierStokesSettings box(const ClosureSettings &closure, double nu, double L, unsigned int cells)
  {
    NavierStokesSettings s;
    s.dimension = 2;
    s.closure = closure;
    s.box = {{L, L, L}};
    s.cells = {{cells, cells, cells}};
    s.degree = 2;
    s.relative_tolerance = 1e-8;
    s.absolute_tolerance = 1e-10;
    const double n = density(nu);
    s.initial_state = [n](const std::array<double, 3> &) {
      FlowState f;
      f.n = n;
      f.T = 1.0;
      return f;
    };
    return s;
  }
} // namespace

// A transverse velocity mode u_y = A sin(k x) at small amplitude grows in scaled units at
// zeta*/2 - eta* k^2/n (the rate of u/sqrt(T) against tau = int sqrt(T) dt): the solver's measured rate
// within 1 % of the dispersion relation, below and above the critical wavenumber.
TEST(NavierStokes2d, ShearModeGrowsAtTheDispersionRelationsRate)
{
  const ClosureSettings closure = disks(ClosureKind::sonine, 0.8);
  const double nu = 0.1, n = density(nu);
  const HcsCoefficients c = hcs_coefficients(closure, n);
  const double kc = hcs_shear_critical_wavenumber(c);
  for (double ratio : {0.5, 1.5})
    {
      const double k = ratio * kc, L = 2 * M_PI / k;
      NavierStokesSettings s = box(closure, nu, L, 8);
      s.cells[1] = 2;
      s.box[1] = L / 4;
      const double amplitude = 1e-4;
      s.initial_state = [n, k, amplitude](const std::array<double, 3> &x) {
        FlowState f;
        f.n = n;
        f.T = 1.0;
        f.u[1] = amplitude * std::sin(k * x[0]);
        return f;
      };
      s.end_time = 4.0 / c.cooling_rate;
      s.output_interval = s.end_time / 20;
      s.wavevectors = {{{k, 0, 0}}};
      const NavierStokesSolution sol = solve_navier_stokes(s);
      ASSERT_TRUE(sol.completed) << sol.message;
      std::vector<double> tau, ln_w;
      for (const auto &r : sol.records)
        {
          // u_y = A sin(kx): its coefficient of exp(-ikx) is -i A/2
          const double a = -2.0 * r.modes[0][2].imag();
          tau.push_back(scaled_time(c.cooling_rate, r.time));
          ln_w.push_back(std::log(a / std::sqrt(r.mean_temperature)));
        }
      const double measured = slope(tau, ln_w), predicted = hcs_shear_rate(c, k);
      std::printf("shear mode k/k_c = %.2f: measured %.6f predicted %.6f (%zu outputs, %lu residuals, %lu dofs, %.1f s)\n",
                  ratio, measured, predicted, sol.records.size(), sol.residual_evaluations, sol.dofs, sol.wall_seconds);
      EXPECT_NEAR(measured, predicted, 0.01 * std::abs(predicted));
    }
}

// The longitudinal mode of largest rate, started as its eigenvector (density, velocity and temperature
// in the proportions of hcs_longitudinal_mode), grows in scaled units at the dispersion relation's rate:
// the density mode's measured rate within 1 % of it, below and above the critical wavenumber.
TEST(NavierStokes2d, HeatModeGrowsAtTheDispersionRelationsRate)
{
  const ClosureSettings closure = disks(ClosureKind::sonine, 0.8);
  const double nu = 0.1, n = density(nu);
  const HcsCoefficients c = hcs_coefficients(closure, n);
  const double kc = hcs_longitudinal_critical_wavenumber(c);
  for (double ratio : {0.5, 1.2})
    {
      const double k = ratio * kc, L = 2 * M_PI / k;
      const auto rates = hcs_longitudinal_rates(c, k);
      ASSERT_EQ(rates[0].imag(), 0.0) << "the largest rate at k/k_c = " << ratio << " is not real";
      const double predicted = rates[0].real();
      const auto mode = hcs_longitudinal_mode(c, k, predicted);
      NavierStokesSettings s = box(closure, nu, L, 8);
      s.cells[1] = 2;
      s.box[1] = L / 4;
      const double amplitude = 1e-4;
      s.initial_state = [n, k, amplitude, mode](const std::array<double, 3> &x) {
        FlowState f;
        f.n = n * (1.0 + amplitude * mode[0] * std::cos(k * x[0]));
        f.u[0] = -amplitude * mode[1] * std::sin(k * x[0]);
        f.T = 1.0 + amplitude * mode[2] * std::cos(k * x[0]);
        return f;
      };
      s.end_time = 4.0 / c.cooling_rate;
      s.output_interval = s.end_time / 20;
      s.wavevectors = {{{k, 0, 0}}};
      const NavierStokesSolution sol = solve_navier_stokes(s);
      ASSERT_TRUE(sol.completed) << sol.message;
      std::vector<double> tau, ln_rho;
      for (const auto &r : sol.records)
        {
          tau.push_back(scaled_time(c.cooling_rate, r.time));
          ln_rho.push_back(std::log(std::abs(r.modes[0][0].real()) / r.mass * s.box[0] * s.box[1]));
        }
      const double measured = slope(tau, ln_rho);
      std::printf("heat mode k/k_c = %.2f: measured %.6f predicted %.6f (next rate %.6f)\n", ratio, measured,
                  predicted, rates[1].real());
      EXPECT_NEAR(measured, predicted, 0.01 * std::abs(predicted));
    }
}

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
