// Pairing a periodic-box continuum run with a particle run; see paired_box.h.
#include "app/paired_box.h"

#include "app/input.h"
#include "app/study_common.h"
#include "coupling/point_fields.h"
#include "scenes/field_output.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

namespace granscale::app
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void declare_particle_pairing(ParameterHandler &prm)
  {
    prm.declare_entry("Snapshot", "", Patterns::Anything(),
                      "Kind = particles: a snapshot_NNNNNN.h5 of a periodic particle run (Run/Snapshot interval > "
                      "0 in its .prm) whose coarse-grained n, u, T are the continuum's initial state; the box must "
                      "equal Box/Lengths and the run's restitution the closure's.");
    prm.declare_entry("Compare with", "", Patterns::Anything(),
                      "Kind = particles: the directory of the particle run's later snapshots, compared with the "
                      "continuum at every output whose time (snapshot time + t) has one; empty: the snapshot's "
                      "own directory.");
    prm.declare_entry("Kernel", coupling::kernel_names.name(coupling::KernelKind::gaussian),
                      Patterns::Selection(coupling::kernel_names.pattern()),
                      "Kind = particles: the coarse-graining kernel (standard deviation = Width) of the initial "
                      "fields and of the particles' fields they are compared with.");
    prm.declare_entry("Width", "2", Patterns::Double(0), "Kind = particles: the kernel's width w (> 0).");
    prm.declare_entry("Grid cells", "0", Patterns::List(Patterns::Integer(0, 100000), 1, 3),
                      "Kind = particles: cells per axis of the grid of the fields (one per dimension); 0: the box "
                      "over w/2 per axis.");
    prm.declare_entry("Parting threshold", "0.1", Patterns::Double(0),
                      "Kind = particles: the two descriptions have parted in a field when its rms difference "
                      "(relative to <n>, sqrt(<T>) or <T>) first exceeds this.");
  }

  namespace
  {
    /// Every snapshot_*.h5 of a directory by its time.
    std::map<double, std::string> snapshots_in(const std::string &directory)
    {
      namespace fs = std::filesystem;
      std::map<double, std::string> out;
      if (!fs::is_directory(directory))
        return out;
      for (const auto &entry : fs::directory_iterator(directory))
        {
          const std::string name = entry.path().filename().string();
          if (name.rfind("snapshot_", 0) == 0 && name.size() > 12 && name.substr(name.size() - 3) == ".h5")
            {
              const scenes::Snapshot snap = scenes::read_snapshot(entry.path().string());
              out[snap.time] = entry.path().string();
            }
        }
      return out;
    }
  } // namespace

  continuum::PeriodicBoxAddition prepare_particle_pairing(ParameterHandler &prm, const EntryCheck &check,
                                                          continuum::PeriodicBoxSettings &s)
  {
    const int dim = s.flow.dimension;
    const std::string path = prm.get("Snapshot");
    if (path.empty())
      check.fail("Perturbation/Snapshot", "is empty; Kind = particles starts from a snapshot");
    scenes::Snapshot snap;
    try
      {
        snap = scenes::read_snapshot(path);
      }
    catch (const std::exception &e)
      {
        check.fail("Perturbation/Snapshot", std::string("cannot be read: ") + e.what());
      }
    if (snap.dim != dim)
      check.fail("Perturbation/Snapshot", "is of dimension " + std::to_string(snap.dim) + "; Dimension = " +
                                            std::to_string(dim));
    for (int k = 0; k < dim; ++k)
      {
        if (snap.periodic[k] != 1.0)
          check.fail("Perturbation/Snapshot", "is of a scene with walls; the periodic box pairs with periodic runs");
        if (std::abs(snap.box[k] / s.flow.box[k] - 1.0) > 1e-9)
          {
            std::string box;
            for (int i = 0; i < dim; ++i)
              box += (i ? ", " : "") + format(snap.box[i]);
            check.fail("Box/Lengths", "must equal the snapshot's box: " + box);
          }
      }
    // the particle run's restitution, where its summary sits beside the snapshot
    const std::string run_summary = (std::filesystem::path(path).parent_path() / "summary.json").string();
    if (file_exists(run_summary))
      {
        const double r = study_detail::Summary(run_summary).optional_number("restitution");
        if (std::isfinite(r) && std::abs(r - s.flow.closure.restitution) > 1e-12)
          check.fail("Closure/Restitution", "is " + format(s.flow.closure.restitution) + " but the particle run's (" +
                                              run_summary + ") is " + format(r));
      }
    const double width = check.positive(prm, "Perturbation/", "Width");
    const auto kernel = std::make_shared<coupling::Kernel>(coupling::kernel_names.value(prm.get("Kernel")), width);
    coupling::PeriodicGrid grid;
    grid.dim = dim;
    std::vector<long> cells;
    for (const auto &c : dealii::Utilities::split_string_list(prm.get("Grid cells")))
      cells.push_back(std::stol(c));
    if (!(cells.size() == 1 && cells[0] == 0) && int(cells.size()) != dim)
      check.fail("Perturbation/Grid cells", "has " + std::to_string(cells.size()) + " values; give 0 or one per axis");
    for (int k = 0; k < dim; ++k)
      {
        grid.box[k] = s.flow.box[k];
        grid.cells[k] = cells[0] == 0 ? int(std::ceil(s.flow.box[k] / (0.5 * width))) : int(cells[k]);
        if (grid.cells[k] < 1)
          check.fail("Perturbation/Grid cells", "must be positive");
      }
    if (grid.size() > 4000000)
      check.fail("Perturbation/Grid cells", "asks for more than 4e6 cells");
    std::string directory = prm.get("Compare with");
    if (directory.empty())
      directory = std::filesystem::path(path).parent_path().string();
    const double threshold = check.positive(prm, "Perturbation/", "Parting threshold");

    // the initial fields; empty or cold cells are lifted to a floor so that ln n and ln T exist
    auto initial = std::make_shared<coupling::GridFlow>(coupling::particle_fields(grid, snap.x, snap.v, *kernel));
    double mean_n = 0, mean_T = 0;
    for (std::size_t c = 0; c < grid.size(); ++c)
      {
        mean_n += initial->n[c] / grid.size();
        mean_T += initial->n[c] * initial->T[c];
      }
    mean_T /= mean_n * grid.size();
    int floored = 0;
    for (std::size_t c = 0; c < grid.size(); ++c)
      if (initial->n[c] < 1e-3 * mean_n || initial->T[c] < 1e-3 * mean_T)
        {
          initial->n[c] = std::max(initial->n[c], 1e-3 * mean_n);
          initial->T[c] = std::max(initial->T[c], 1e-3 * mean_T);
          ++floored;
        }
    std::vector<double> packed(grid.size() * (2 + dim));
    for (std::size_t c = 0; c < grid.size(); ++c)
      {
        packed[c * (2 + dim)] = initial->n[c];
        for (int k = 0; k < dim; ++k)
          packed[c * (2 + dim) + 1 + k] = initial->u[c * dim + k];
        packed[c * (2 + dim) + 1 + dim] = initial->T[c];
      }
    auto fields = std::make_shared<std::vector<double>>(std::move(packed));
    s.flow.initial_state = [grid, fields, dim](const std::array<double, 3> &x) {
      continuum::FlowState f;
      f.n = coupling::interpolate(grid, *fields, 2 + dim, 0, x);
      for (int k = 0; k < dim; ++k)
        f.u[k] = coupling::interpolate(grid, *fields, 2 + dim, 1 + k, x);
      f.T = coupling::interpolate(grid, *fields, 2 + dim, 1 + dim, x);
      return f;
    };
    for (int k = 0; k < dim; ++k)
      s.flow.grid_cells[k] = unsigned(grid.cells[k]);
    const double t0 = snap.time;
    const std::string file = check.file;
    return [=](const continuum::NavierStokesSolution &sol, JsonObject &j, Hdf5File *h5) {
      std::map<double, std::string> later;
      try
        {
          later = snapshots_in(directory);
        }
      catch (const std::exception &e)
        {
          throw InputError(file + ": entry 'Perturbation/Compare with': " + e.what());
        }
      std::vector<double> times, rms_n, rms_u, rms_T, temperature_ratio;
      for (const auto &r : sol.records)
        {
          const double t = t0 + r.time;
          auto it = later.lower_bound(t - 1e-9 * std::max(1.0, t));
          if (it == later.end() || std::abs(it->first - t) > 1e-9 * std::max(1.0, t) || r.grid.empty())
            continue;
          const scenes::Snapshot p = scenes::read_snapshot(it->second);
          if (int(p.x.size()) != int(snap.x.size()))
            throw InputError(file + ": entry 'Perturbation/Compare with': " + it->second +
                             " holds another number of particles than the initial snapshot");
          const coupling::GridFlow particles = coupling::particle_fields(grid, p.x, p.v, *kernel);
          coupling::GridFlow continuum;
          continuum.grid = grid;
          const std::size_t cells = grid.size();
          continuum.n.resize(cells);
          continuum.u.resize(cells * dim);
          continuum.T.resize(cells);
          for (std::size_t c = 0; c < cells; ++c)
            {
              continuum.n[c] = r.grid[c * (2 + dim)];
              for (int k = 0; k < dim; ++k)
                continuum.u[c * dim + k] = r.grid[c * (2 + dim) + 1 + k];
              continuum.T[c] = r.grid[c * (2 + dim) + 1 + dim];
            }
          const coupling::FlowDifference d = coupling::rms_difference(continuum, particles);
          double mass = 0, heat = 0;
          for (std::size_t c = 0; c < cells; ++c)
            {
              mass += particles.n[c];
              heat += particles.n[c] * particles.T[c];
            }
          temperature_ratio.push_back(r.mean_temperature / (heat / mass));
          times.push_back(t);
          rms_n.push_back(d.n);
          rms_u.push_back(d.u);
          rms_T.push_back(d.T);
        }
      auto parting = [&](const std::vector<double> &rms) {
        for (std::size_t i = 0; i < rms.size(); ++i)
          if (rms[i] > threshold)
            return times[i] - t0;
        return std::numeric_limits<double>::quiet_NaN();
      };
      j.set("pairing_snapshot", path);
      j.set("pairing_start_time", t0);
      j.set("pairing_kernel", coupling::kernel_names.name(kernel->kind()));
      j.set("pairing_width", kernel->width());
      j.set("pairing_grid", std::vector<double>(grid.cells.begin(), grid.cells.begin() + dim));
      j.set("pairing_floored_cells", floored);
      j.set("pairing_compared_times", int(times.size()));
      j.set("pairing_threshold", threshold);
      j.set("parting_time_density", parting(rms_n));
      j.set("parting_time_velocity", parting(rms_u));
      j.set("parting_time_temperature", parting(rms_T));
      if (!times.empty())
        {
          j.set("pairing_initial_rms_density", rms_n.front());
          j.set("pairing_initial_rms_velocity", rms_u.front());
          j.set("pairing_initial_rms_temperature", rms_T.front());
          j.set("pairing_final_rms_density", rms_n.back());
          j.set("pairing_final_rms_velocity", rms_u.back());
          j.set("pairing_final_rms_temperature", rms_T.back());
          j.set("pairing_final_mean_temperature_ratio", temperature_ratio.back());
        }
      if (h5)
        {
          h5->write("/pairing/time", times);
          h5->write("/pairing/rms_density", rms_n);
          h5->write("/pairing/rms_velocity", rms_u);
          h5->write("/pairing/rms_temperature", rms_T);
          h5->write("/pairing/mean_temperature_ratio", temperature_ratio);
          h5->attribute("/pairing", "description",
                        "continuum (smoothed by the kernel) against the particles' snapshots at the same times "
                        "(particle time): rms differences of n over <n>, of u over sqrt(<T>), of T over <T>; the "
                        "continuum's mass-weighted <T> over the particles' (kinetic, at the kernel)");
        }
    };
  }
} // namespace granscale::app
