// The 2D (and 3D) granular Navier-Stokes solver on p4est and PETSc: the
// linear modes of the homogeneous cooling state against the dispersion
// relation, conservation and the energy balance in a periodic box, and the
// same run on one and on two MPI ranks.
#include "continuum/dual.h"
#include "common/statistics.h"
#include "continuum/hcs_dispersion.h"
#include "continuum/homogeneous.h"
#include "continuum/navier_stokes.h"
#include "tests/continuum/manufactured_flow.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include "tests/scratch.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace granscale::continuum;
using granscale::continuum::test_flows::disks;

namespace
{
  /// n at solid fraction nu for unit disks.
  double density(double nu) { return nu / (M_PI / 4.0); }

  /// tau(t) = integral of sqrt(T) dt for Haff's law T = 1/(1 + zeta* t/2)^2 from T = 1.
  double scaled_time(double zeta, double t) { return (2.0 / zeta) * std::log1p(0.5 * zeta * t); }

  /// Least-squares slope of y against x.
  double slope(const std::vector<double> &x, const std::vector<double> &y) { return granscale::fit_slope(x, y).mean; }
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
                    // the left eigenvector: l . A = rate l, normalised on the mode (l . v = 1)
                    const auto w = hcs_longitudinal_left_mode(c, k, l.real());
                    double norm = 0;
                    for (int j = 0; j < 3; ++j)
                      norm = std::max(norm, std::abs(w[j]));
                    for (int j = 0; j < 3; ++j)
                      EXPECT_NEAR(w[0] * a[0][j] + w[1] * a[1][j] + w[2] * a[2][j], l.real() * w[j], 1e-12 * scale * norm);
                    EXPECT_NEAR(w[0] * v[0] + w[1] * v[1] + w[2] * v[2], 1.0, 1e-12);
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

namespace
{
  /// A strongly perturbed cooling gas in a periodic box (every field varies in x and in y).
  NavierStokesSettings perturbed_box(double relative_tolerance)
  {
    NavierStokesSettings s = box(disks(ClosureKind::sonine, 0.8), 0.1, 20.0, 6);
    s.relative_tolerance = relative_tolerance;
    s.absolute_tolerance = 1e-2 * relative_tolerance;
    const double n = density(0.1), k = 2 * M_PI / 20.0;
    s.initial_state = [n, k](const std::array<double, 3> &x) {
      FlowState f;
      f.n = n * (1.0 + 0.3 * std::cos(k * x[0]) * std::sin(k * x[1]));
      f.u[0] = 0.3 * std::sin(k * x[1]) + 0.1;
      f.u[1] = 0.2 * std::cos(k * x[0]) - 0.05;
      f.T = 1.0 + 0.3 * std::sin(k * x[0] + 2 * k * x[1]);
      return f;
    };
    s.end_time = 40.0;
    s.output_interval = 1.0;
    return s;
  }

  struct Drifts
  {
    double mass = 0, momentum = 0, energy_rate = 0;
  };

  Drifts drifts(const NavierStokesSolution &sol)
  {
    Drifts d;
    const auto &first = sol.records.front();
    for (const auto &r : sol.records)
      {
        d.mass = std::max(d.mass, std::abs(r.mass / first.mass - 1.0));
        for (int i = 0; i < 2; ++i)
          d.momentum = std::max(d.momentum, std::abs(r.momentum[i] - first.momentum[i]) /
                                              (first.mass * std::sqrt(r.mean_temperature)));
        d.energy_rate = std::max(d.energy_rate, std::abs(r.energy_rate + r.dissipation) / r.dissipation);
      }
    return d;
  }
} // namespace

// Mass and momentum are conserved and the energy falls at the dissipation rate, to the integrator's
// tolerance: the unknowns are ln n and ln T, so BDF conserves the quadrature mass only to its truncation
// error, which the tolerance controls (the drifts fall in proportion to it), not to rounding.
TEST(NavierStokes2d, PeriodicBoxConservesMassAndMomentumToTheTolerance)
{
  Drifts at[2];
  const double tolerances[2] = {1e-5, 1e-8};
  for (int i = 0; i < 2; ++i)
    {
      const NavierStokesSolution sol = solve_navier_stokes(perturbed_box(tolerances[i]));
      ASSERT_TRUE(sol.completed) << sol.message;
      at[i] = drifts(sol);
      const auto &last = sol.records.back();
      std::printf("rtol %.0e: mass %.2e momentum %.2e energy rate %.2e; T %.3f..%.3f, n %.4f..%.4f at t = %.0f "
                  "(%lu residuals, %lu Jacobians, %.1f s)\n",
                  tolerances[i], at[i].mass, at[i].momentum, at[i].energy_rate, last.min_T, last.max_T, last.min_n,
                  last.max_n, last.time, sol.residual_evaluations, sol.jacobian_setups, sol.wall_seconds);
    }
  // measured: 1.5e-9, 4.6e-10, 1.5e-6 at 1e-8 and 190, 200, 80 times more at 1e-5
  EXPECT_LT(at[1].mass, 1e-8);
  EXPECT_LT(at[1].momentum, 1e-8);
  EXPECT_LT(at[1].energy_rate, 1e-5);
  EXPECT_LT(at[1].mass, 0.05 * at[0].mass);
  EXPECT_LT(at[1].momentum, 0.05 * at[0].momentum);
  EXPECT_LT(at[1].energy_rate, 0.05 * at[0].energy_rate);
}

// The same run on one rank and on two (mpirun, the mesh split by p4est): every recorded integral and
// Fourier coefficient agrees to the integrator's tolerance.  When GRANSCALE_NS_PROBE names a file, the
// test is the two-rank side: it runs the case and writes its records there.
TEST(NavierStokes2d, OneAndTwoRanksAgreeToTheTolerance)
{
  NavierStokesSettings s = perturbed_box(1e-8);
  s.wavevectors = {{{2 * M_PI / 20.0, 0, 0}}, {{0, 2 * M_PI / 20.0, 0}}};
  auto write = [](const NavierStokesSolution &sol, const std::string &path) {
    std::ofstream f(path);
    f.precision(17);
    f << sol.ranks << ' ' << sol.wall_seconds << ' ' << sol.records.size() << '\n';
    for (const auto &r : sol.records)
      {
        f << r.time << ' ' << r.mass << ' ' << r.momentum[0] << ' ' << r.momentum[1] << ' ' << r.energy;
        for (const auto &m : r.modes)
          for (const auto &z : m)
            f << ' ' << z.real() << ' ' << z.imag();
        f << '\n';
      }
  };
  if (const char *probe = std::getenv("GRANSCALE_NS_PROBE"))
    {
      const NavierStokesSolution sol = solve_navier_stokes(s);
      if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        write(sol, probe);
      return;
    }
  ASSERT_EQ(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 1u) << "run this test on one rank";
  char self[4096];
  const ssize_t len = readlink("/proc/self/exe", self, sizeof(self) - 1);
  ASSERT_GT(len, 0);
  self[len] = 0;
  const std::string path = granscale_test::scratch_root() + "ns_two_ranks.txt";
  // a clean environment: this process is an MPI singleton, and mpirun refuses its variables
  const char *user_path = std::getenv("PATH");
  const std::string command = "env -i PATH='" + std::string(user_path ? user_path : "/usr/bin:/bin") +
                              "' GRANSCALE_NS_PROBE=" + path +
                              " OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 " +
                              std::string(self) + " --gtest_filter=NavierStokes2d.OneAndTwoRanksAgreeToTheTolerance > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const NavierStokesSolution one = solve_navier_stokes(s);
  ASSERT_TRUE(one.completed) << one.message;
  write(one, path + ".one");
  std::ifstream a(path + ".one"), b(path);
  unsigned int ranks_a, ranks_b;
  double seconds_a, seconds_b;
  std::size_t lines_a, lines_b;
  a >> ranks_a >> seconds_a >> lines_a;
  b >> ranks_b >> seconds_b >> lines_b;
  ASSERT_EQ(ranks_b, 2u);
  ASSERT_EQ(lines_a, lines_b);
  double worst = 0;
  const std::size_t per_line = 5 + 2 * 5 * s.wavevectors.size();
  for (std::size_t l = 0; l < lines_a; ++l)
    {
      std::vector<double> x(per_line), y(per_line);
      for (auto &v : x)
        a >> v;
      for (auto &v : y)
        b >> v;
      ASSERT_DOUBLE_EQ(x[0], y[0]);
      // relative to the record's scale: mass for the integrals, the mean density and 1 for the modes
      for (std::size_t i = 1; i < per_line; ++i)
        {
          const double scale = i == 1 || i == 4 ? std::abs(x[i]) : i < 5 ? x[1] : std::max(std::abs(x[5]), 1.0);
          worst = std::max(worst, std::abs(x[i] - y[i]) / scale);
        }
    }
  std::printf("one rank %.2f s, two ranks %.2f s; largest relative difference %.2e\n", seconds_a, seconds_b, worst);
  EXPECT_LT(worst, 10 * s.relative_tolerance);
  std::remove(path.c_str());
  std::remove((path + ".one").c_str());
}

namespace
{
  using test_flows::Manufactured;

  /// L2 errors of n, u, T at t = 0.5 on a periodic box of `cells` cells per side.
  template <int dim>
  std::array<double, 5> manufactured_errors(unsigned int cells, unsigned int degree)
  {
    Manufactured<dim> m;
    m.closure = disks(ClosureKind::sonine, 0.8);
    if (dim == 3)
      m.closure.kind = ClosureKind::jenkins_richman;
    m.closure.dimension = dim;
    const NavierStokesSolution sol = solve_navier_stokes(test_flows::manufactured_settings(m, cells, degree));
    EXPECT_TRUE(sol.completed) << sol.message;
    std::printf("%dD, %u cells per side, Q%u: L2 errors n %.3e u %.3e %.3e %.3e T %.3e (%lu dofs, %.1f s)\n", dim,
                cells, degree, sol.records.back().l2_error[0], sol.records.back().l2_error[1],
                sol.records.back().l2_error[2], sol.records.back().l2_error[3], sol.records.back().l2_error[4], sol.dofs,
                sol.wall_seconds);
    return sol.records.back().l2_error;
  }
} // namespace

// The manufactured solution converges in L2 at the design order: degree + 1 for u and T (parabolic),
// degree for n, whose equation is hyperbolic and discretised by plain Galerkin (h^p; Q1 on a uniform
// mesh superconverges to 2; Q2 measured 2.75 on 8 -> 16 cells and 2.45 on 16 -> 32, while u and T give
// 2.99-3.00 and 2.93-2.96).
TEST(NavierStokes2d, ManufacturedSolutionConvergesAtTheDesignOrder)
{
  for (unsigned int degree : {1u, 2u})
    {
      const auto coarse = manufactured_errors<2>(8, degree), fine = manufactured_errors<2>(16, degree);
      for (int k : {0, 1, 2, 4})
        {
          const double order = std::log2(coarse[k] / fine[k]);
          std::printf("  Q%u field %d: order %.2f\n", degree, k, order);
          EXPECT_GT(order, (k == 0 ? degree : degree + 1) - 0.2) << "field " << k;
        }
    }
}

TEST(NavierStokes3d, ManufacturedSolutionConvergesAtTheDesignOrder)
{
  // Q1 on 4^3 and 8^3 cells (Q2 on 3^3 and 6^3 gives orders 2.80-2.95 in about 3 minutes)
  const auto coarse = manufactured_errors<3>(4, 1), fine = manufactured_errors<3>(8, 1);
  for (int k : {0, 1, 2, 3, 4})
    {
      const double order = std::log2(coarse[k] / fine[k]);
      std::printf("  field %d: order %.2f\n", k, order);
      EXPECT_GT(order, 1.8) << "field " << k;
    }
}

// The stress matrix: restitution x density x box (below and far above the shear mode's critical
// size), strongly perturbed (velocities 0.5 sqrt(T0), density 20 %), to zeta* t = 40 on 8 x 8 Q2
// cells with a budget of 2500 residuals: every case completes or stops with a message (measured: 14
// complete; a temperature collapse at alpha 0.95, nu 0.02 in the large box, a failure at the closure's
// maximum solid fraction at 0.7, 0.02, the budget at 0.3, 0.02 and 0.2); every recorded state is finite
// and positive.
TEST(NavierStokes2d, StressMatrixCompletesOrStopsWithAMessage)
{
  int completed = 0, stopped = 0;
  for (double alpha : {0.95, 0.7, 0.3})
    for (double nu : {0.02, 0.2, 0.5})
      for (double size : {0.5, 4.0})
        {
          const ClosureSettings closure = disks(ClosureKind::sonine, alpha);
          const double n = density(nu);
          const HcsCoefficients c = hcs_coefficients(closure, n);
          const double L = size * 2 * M_PI / hcs_shear_critical_wavenumber(c), k = 2 * M_PI / L;
          NavierStokesSettings s = box(closure, nu, L, 8);
          s.relative_tolerance = 1e-6;
          s.absolute_tolerance = 1e-8;
          s.maximum_residual_evaluations = 2500;
          s.end_time = 40.0 / c.cooling_rate;
          s.output_interval = s.end_time / 10;
          s.initial_state = [n, k](const std::array<double, 3> &x) {
            FlowState f;
            f.n = n * (1.0 + 0.2 * std::cos(k * x[0] + 0.3) * std::cos(k * x[1]));
            f.u[0] = 0.5 * std::sin(k * x[1]);
            f.u[1] = 0.5 * std::sin(k * x[0] + 1.0);
            f.T = 1.0;
            return f;
          };
          const NavierStokesSolution sol = solve_navier_stokes(s);
          const auto &last = sol.records.back();
          std::printf("alpha %.2f nu %.2f L/L_c %.1f: %s after %lu residuals, t = %.3g of %.3g, n %.3g..%.3g, "
                      "T/<T> %.2g..%.2g (%.1f s)\n",
                      alpha, nu, size, sol.message.c_str(), sol.residual_evaluations, last.time, s.end_time,
                      last.min_n, last.max_n, last.min_T / last.mean_temperature, last.max_T / last.mean_temperature,
                      sol.wall_seconds);
          EXPECT_FALSE(sol.message.empty());
          EXPECT_EQ(sol.completed, sol.message == "completed");
          completed += sol.completed;
          stopped += !sol.completed;
          for (const auto &r : sol.records)
            {
              EXPECT_TRUE(std::isfinite(r.energy) && std::isfinite(r.mean_temperature) && r.min_n > 0 && r.min_T > 0)
                << "alpha " << alpha << " nu " << nu << " size " << size << " t " << r.time;
            }
        }
  std::printf("%d completed, %d stopped with a message\n", completed, stopped);
}

// The Kramers bath as sources: a uniform gas in the bath follows the 0D continuum (the same closure and
// continuous bath, ARKODE) to the tolerances, and a uniform flow's momentum decays as exp(-t/tau_b).
TEST(NavierStokes2d, KramersBathMatchesTheHomogeneousProblem)
{
  const ClosureSettings closure = disks(ClosureKind::sonine, 0.7);
  NavierStokesSettings s = box(closure, 0.2, 20.0, 4);
  s.bath = true;
  s.bath_temperature = 1.0;
  s.damping_time = 10.0;
  s.end_time = 60;
  s.output_interval = 5;
  const double n = density(0.2);
  s.initial_state = [n](const std::array<double, 3> &) {
    FlowState f;
    f.n = n;
    f.u = {{0.3, -0.1, 0.0}};
    f.T = 3.0;
    return f;
  };
  const NavierStokesSolution sol = solve_navier_stokes(s);
  ASSERT_TRUE(sol.completed) << sol.message;
  HomogeneousProblemSettings h;
  h.closure = closure;
  h.packing_fraction = 0.2;
  h.initial_temperature = 3.0;
  h.bath = true;
  h.bath_temperature = 1.0;
  h.damping_time = 10.0;
  h.end_time = 60;
  h.output_interval = 5;
  h.relative_tolerance = 1e-10;
  h.absolute_tolerance = 1e-12;
  const HomogeneousSolution zero_d = solve_homogeneous(h);
  ASSERT_EQ(zero_d.time.size(), sol.records.size());
  const double p0 = sol.records.front().momentum[0];
  double worst_T = 0, worst_p = 0;
  for (std::size_t i = 0; i < sol.records.size(); ++i)
    {
      const auto &r = sol.records[i];
      ASSERT_NEAR(r.time, zero_d.time[i], 1e-9);
      worst_T = std::max(worst_T, std::abs(r.mean_temperature / zero_d.temperature[i] - 1.0));
      worst_p = std::max(worst_p, std::abs(r.momentum[0] / (p0 * std::exp(-r.time / 10.0)) - 1.0));
    }
  std::printf("bath: largest relative difference of <T> from the 0D problem %.2e, of the momentum from "
              "exp(-t/tau_b) %.2e; T(60) = %.6f\n",
              worst_T, worst_p, sol.records.back().mean_temperature);
  EXPECT_LT(worst_T, 1e-6);
  EXPECT_LT(worst_p, 1e-6);
}

// A run written to a checkpoint at t = 12 and continued from it to t = 24 ends where the run straight
// to 24 ends, to the integrator's tolerance (IDA restarts at first order, so not bitwise); a checkpoint
// of another mesh is refused.
TEST(NavierStokes2d, RestartFromACheckpointContinuesTheRun)
{
  const std::string dir = granscale_test::scratch_root() + "ns_checkpoint";
  NavierStokesSettings straight = perturbed_box(1e-8);
  straight.end_time = 24;
  straight.output_interval = 4;
  const NavierStokesSolution a = solve_navier_stokes(straight);
  ASSERT_TRUE(a.completed) << a.message;
  NavierStokesSettings first = straight;
  first.end_time = 12;
  first.checkpoint_directory = dir;
  ASSERT_TRUE(solve_navier_stokes(first).completed);
  NavierStokesSettings second = straight;
  second.restart_from = dir;
  const NavierStokesSolution b = solve_navier_stokes(second);
  ASSERT_TRUE(b.completed) << b.message;
  EXPECT_EQ(b.start_time, 12.0);
  ASSERT_EQ(b.records.size(), 4u); // 12, 16, 20, 24
  EXPECT_NEAR(b.records.front().time, 12.0, 1e-12);
  const auto &x = a.records.back(), &y = b.records.back();
  ASSERT_NEAR(y.time, 24.0, 1e-12);
  const double de = std::abs(y.energy / x.energy - 1), dm = std::abs(y.mass / x.mass - 1),
               dt = std::abs(y.max_T / x.max_T - 1);
  std::printf("restart at 12: at 24 energy %.2e, mass %.2e, max T %.2e relative to the straight run\n", de, dm, dt);
  // measured 1.6e-9, 7.5e-11, 1.7e-9: ten times the relative tolerance bounds them
  EXPECT_LT(de, 1e-7);
  EXPECT_LT(dm, 1e-7);
  EXPECT_LT(dt, 1e-7);
  NavierStokesSettings other = second;
  other.cells = {{8, 8, 8}};
  EXPECT_THROW(solve_navier_stokes(other), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

// The assembled Jacobian dF/dy + alpha dF/dy' (dual numbers) against central differences of the
// residual, at a strongly perturbed state, with and without the bath, for both closures and Q1/Q2
// (measured 1.3e-11-1.7e-10: the differences' rounding).
TEST(NavierStokes2d, JacobianMatchesFiniteDifferences)
{
  for (ClosureKind kind : {ClosureKind::jenkins_richman, ClosureKind::sonine})
    for (unsigned int degree : {1u, 2u})
      for (bool bath : {false, true})
        {
          NavierStokesSettings s = perturbed_box(1e-8);
          s.closure = disks(kind, 0.8);
          s.cells = {{3, 3, 3}};
          s.degree = degree;
          s.bath = bath;
          s.damping_time = 5.0;
          const double error = navier_stokes_jacobian_error_against_finite_differences(s, 7.3);
          std::printf("Jacobian, %s Q%u%s: largest column-relative difference %.2e\n",
                      closure_names.name(kind), degree, bath ? " with the bath" : "", error);
          EXPECT_LT(error, 1e-8);
        }
}

// The near vacuum's drift (NavierStokesSettings::vacuum_knudsen): where the mean free path l is many
// box lengths L, at uniform T the drift is a diffusion of n with D = L sqrt(T) (1 + (L/l)^4)^-1, so a
// density mode decays at D k^2; it conserves mass, momentum and energy; without it, the mode stays (the
// pressure's push is held back by a viscosity that does not fall with n).  Measured on 12 Q2 cells:
// the rate within 1.0e-4 of D k^2 (1.6e-3 on 6 cells: the Q2 error falls as h^4), mass and energy
// within 2.2e-7 at rtol 1e-8 (ln n, not n, is integrated).
TEST(NavierStokes2d, TheVacuumDriftDiffusesANearVacuumAtItsRate)
{
  const double n0 = 1e-6, side = 20.0, k = 2 * M_PI / side, amplitude = 0.1;
  for (double vacuum : {1.0, 0.0})
    {
      NavierStokesSettings s = box(disks(ClosureKind::sonine, 1.0), 0.0, side, 12);
      s.vacuum_knudsen = vacuum;
      s.initial_state = [&](const std::array<double, 3> &x) {
        FlowState f;
        f.n = n0 * (1.0 + amplitude * std::cos(k * x[0]));
        f.T = 1.0;
        return f;
      };
      s.wavevectors = {{{k, 0.0, 0.0}}};
      s.end_time = 1.0;
      s.output_interval = 0.1;
      const NavierStokesSolution sol = solve_navier_stokes(s);
      ASSERT_TRUE(sol.completed) << sol.message;
      std::vector<double> t, ln_mode;
      for (const auto &r : sol.records)
        {
          t.push_back(r.time);
          ln_mode.push_back(std::log(std::abs(r.modes[0][0])));
        }
      const Drifts d = drifts(sol);
      const double rate = -slope(t, ln_mode), expected = vacuum * side * k * k;
      double energy = 0;
      for (const auto &r : sol.records)
        energy = std::max(energy, std::abs(r.energy / sol.records.front().energy - 1.0));
      std::printf("vacuum Knudsen number %.0f: mode decays at %.6f (D k^2 = %.6f); mass %.1e, energy %.1e, u_x "
                  "mode %.1e (%lu residuals)\n",
                  vacuum, rate, expected, d.mass, energy, std::abs(sol.records.back().modes[0][1]),
                  sol.residual_evaluations);
      if (vacuum > 0)
        EXPECT_NEAR(rate / expected, 1.0, 1e-3);
      else
        EXPECT_LT(std::abs(rate), 1e-3 * side * k * k);
      EXPECT_LT(d.mass, 1e-6);
      EXPECT_LT(energy, 1e-6);
    }
}

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
