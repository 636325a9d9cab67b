// Work against precision of the 2D Navier-Stokes solver (continuum/navier_stokes.h): the manufactured
// solution's L2 errors and a shear mode's growth rate against run time, over meshes, element degrees
// and tolerances.  Prints a table (docs/performance.md); not a test.  Run it under mpirun -np K to
// see the same table on K ranks.
#include "common/statistics.h"
#include "continuum/hcs_dispersion.h"
#include "continuum/navier_stokes.h"
#include "tests/continuum/manufactured_flow.h"

#include <deal.II/base/mpi.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace granscale::continuum;

namespace
{
  /// Least-squares slope of y against x.
  double slope(const std::vector<double> &x, const std::vector<double> &y) { return granscale::fit_slope(x, y).mean; }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  if (root)
    std::printf("# manufactured solution (2D, alpha = 0.8 Sonine, t = 0.5, rtol 1e-9), %u rank(s)\n"
                "degree cells dofs  L2(n)      L2(u_x)    L2(T)      residuals  seconds\n",
                ranks);
  for (unsigned int degree : {1u, 2u})
    for (unsigned int cells : {8u, 16u, 32u})
      {
        test_flows::Manufactured<2> m;
        m.closure.kind = ClosureKind::sonine;
        m.closure.restitution = 0.8;
        const NavierStokesSolution sol = solve_navier_stokes(test_flows::manufactured_settings(m, cells, degree));
        const auto &e = sol.records.back().l2_error;
        if (root)
          std::printf("%6u %5u %5lu  %.3e  %.3e  %.3e  %9lu  %7.2f\n", degree, cells, sol.dofs, e[0], e[1], e[4],
                      sol.residual_evaluations, sol.wall_seconds);
      }

  ClosureSettings closure;
  closure.kind = ClosureKind::sonine;
  closure.restitution = 0.8;
  const double n = 0.1 / (M_PI / 4.0);
  const HcsCoefficients c = hcs_coefficients(closure, n);
  const double k = 0.5 * hcs_shear_critical_wavenumber(c), L = 2 * M_PI / k, predicted = hcs_shear_rate(c, k);
  if (root)
    std::printf("\n# shear mode at k = k_c/2 (alpha = 0.8, nu = 0.1; predicted rate %.6f per unit tau), %u rank(s)\n"
                "degree cells_x rtol   dofs  relative_error  residuals  seconds\n",
                predicted, ranks);
  for (unsigned int degree : {1u, 2u})
    for (unsigned int cells : {4u, 8u, 16u})
      for (double rtol : {1e-6, 1e-8})
        {
          NavierStokesSettings s;
          s.closure = closure;
          s.box = {{L, L / 4, L}};
          s.cells = {{cells, 2, 2}};
          s.degree = degree;
          s.relative_tolerance = rtol;
          s.absolute_tolerance = 1e-2 * rtol;
          s.end_time = 4.0 / c.cooling_rate;
          s.output_interval = s.end_time / 20;
          s.wavevectors = {{{k, 0, 0}}};
          s.initial_state = [n, k](const std::array<double, 3> &x) {
            FlowState f;
            f.n = n;
            f.T = 1.0;
            f.u[1] = 1e-4 * std::sin(k * x[0]);
            return f;
          };
          const NavierStokesSolution sol = solve_navier_stokes(s);
          std::vector<double> tau, ln_w;
          for (const auto &r : sol.records)
            {
              tau.push_back((2.0 / c.cooling_rate) * std::log1p(0.5 * c.cooling_rate * r.time));
              ln_w.push_back(std::log(2.0 * std::abs(r.modes[0][2]) / std::sqrt(r.mean_temperature)));
            }
          const double measured = slope(tau, ln_w);
          if (root)
            std::printf("%6u %7u %.0e %5lu  %.3e       %9lu  %7.2f\n", degree, cells, rtol, sol.dofs,
                        std::abs(measured / predicted - 1.0), sol.residual_evaluations, sol.wall_seconds);
        }
  return 0;
}
