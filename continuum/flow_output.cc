// The Navier-Stokes scenes' shared outputs; see flow_output.h.
#include "continuum/flow_output.h"

#include "common/files.h"

#include <deal.II/base/mpi.h>

namespace granscale::continuum
{
  void direct_outputs(NavierStokesSettings &flow, const std::string &dir, bool write_fields)
  {
    if (dir.empty())
      return;
    if (write_fields)
      flow.vtu_directory = dir + "/fields";
    flow.checkpoint_directory = dir + "/checkpoint";
    if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      make_directories(dir);
  }

  std::unique_ptr<Hdf5File> write_summary_and_open_output(const std::string &dir, const NavierStokesSolution &sol,
                                                          JsonObject &j, const SolutionAddition &addition)
  {
    j.set("residual_evaluations", static_cast<std::uint64_t>(sol.residual_evaluations));
    j.set("jacobian_setups", static_cast<std::uint64_t>(sol.jacobian_setups));
    j.set("refused_residuals_dense", static_cast<std::uint64_t>(sol.refused_dense));
    j.set("refused_residuals_nonfinite", static_cast<std::uint64_t>(sol.refused_nonfinite));
    j.set("wall_seconds", sol.wall_seconds);
    std::unique_ptr<Hdf5File> h5;
    if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0 && !dir.empty())
      h5 = std::make_unique<Hdf5File>(dir + "/output.h5");
    if (addition)
      addition(sol, j, h5.get());
    if (h5)
      j.write(dir + "/summary.json");
    return h5;
  }

  void write_grid_fields(Hdf5File &h5, const NavierStokesSettings &flow, const NavierStokesSolution &sol,
                         const std::string &description)
  {
    if (sol.records.empty() || sol.records.front().grid.empty())
      return;
    const int dim = flow.dimension;
    const std::size_t comps = dim + 2, cells = sol.records.front().grid.size() / comps;
    std::vector<double> time, n_rows, u_rows, T_rows;
    for (const auto &r : sol.records)
      {
        time.push_back(r.time);
        for (std::size_t c = 0; c < cells; ++c)
          {
            n_rows.push_back(r.grid[c * comps]);
            for (int k = 0; k < dim; ++k)
              u_rows.push_back(r.grid[c * comps + 1 + k]);
            T_rows.push_back(r.grid[c * comps + 1 + dim]);
          }
      }
    const std::size_t outputs = sol.records.size();
    h5.write("/fields/time", time);
    h5.write("/fields/density", n_rows, outputs, cells);
    h5.write("/fields/velocity", u_rows, outputs, cells * dim);
    h5.write("/fields/temperature", T_rows, outputs, cells);
    std::vector<double> grid_cells;
    for (int k = 0; k < dim; ++k)
      grid_cells.push_back(flow.grid_cells[k]);
    h5.write("/fields/cells", grid_cells);
    h5.write("/fields/box", std::vector<double>(flow.box.begin(), flow.box.begin() + dim));
    h5.attribute("/fields", "description", description);
  }
} // namespace granscale::continuum
