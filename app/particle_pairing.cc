// Pairing a Navier-Stokes continuum run with a particle run; see particle_pairing.h.
#include "app/particle_pairing.h"

#include "app/input.h"
#include "app/study_common.h"
#include "app/summary_reader.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "coupling/compare.h"
#include "coupling/flow_pairing.h"
#include "scenes/field_output.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <array>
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
                      "Kind = particles: a snapshot_NNNNNN.h5 of a particle run (Run/Snapshot interval > 0 in its "
                      ".prm) whose coarse-grained n, u, T are the continuum's initial state: a periodic run for the "
                      "periodic box (its box equal to Box/Lengths), a walled 2D bed for the bed (its width, height "
                      "and N / width equal to the bed's); the run's restitution must be the closure's.");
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
                      "(relative to <n>, sqrt(<T>) or <T>) first exceeds this (in a bed: over the cells of the "
                      "hydrodynamic band).");
    prm.declare_entry("Averaging window", "0", Patterns::Double(0),
                      "Kind = particles: the particles' fields at a time t are the mean over their snapshots with "
                      "|t_s - t| <= window / 2 (held against the continuum at t), the initial state too; the spread "
                      "of the snapshots' own fields gives the errors of the z maps. 0: the one snapshot at t.");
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

    double time_tolerance(double t) { return 1e-9 * std::max(1.0, std::abs(t)); }

    /// The files of `all` with |t_s - t| <= half + tolerance.
    std::vector<std::string> window_files(const std::map<double, std::string> &all, double t, double half)
    {
      std::vector<std::string> out;
      const double tol = time_tolerance(t);
      for (auto it = all.lower_bound(t - half - tol); it != all.end() && it->first <= t + half + tol; ++it)
        out.push_back(it->second);
      return out;
    }

    /// The particles' fields over the snapshot files of a window (their centres shifted down by
    /// `offset` along the last axis); InputError naming `entry` for a file of another particle number.
    coupling::WindowFields window_fields(const coupling::PointGrid &grid, const coupling::Kernel &kernel,
                                         const std::vector<std::string> &files, std::size_t particles, double offset,
                                         const std::string &file, const std::string &entry)
    {
      const int d = grid.dim;
      coupling::WindowFieldSums sums(grid, kernel);
      for (const auto &path : files)
        {
          scenes::Snapshot p = scenes::read_snapshot(path);
          if (p.x.size() != particles * d)
            throw InputError(file + ": entry '" + entry + "': " + path +
                             " holds another number of particles than the initial snapshot");
          if (offset != 0)
            for (std::size_t i = 0; i < particles; ++i)
              p.x[i * d + d - 1] -= offset;
          sums.add(p.x, p.v);
        }
      return sums.fields();
    }
  } // namespace

  void set_pairing_estimates(JsonObject &j, const std::map<std::string, std::vector<double>> &values)
  {
    for (const auto &[key, v] : values)
      {
        const study_detail::Estimate e = study_detail::finite_mean_and_error(v);
        j.set(key, e.mean);
        j.set(key + "_error", e.error);
        if (key.rfind("parting_time_", 0) == 0)
          j.set(key + "_runs", e.count);
      }
  }

  continuum::SolutionAddition prepare_particle_pairing(ParameterHandler &prm, const EntryCheck &check,
                                                       const PairedScene &scene, continuum::NavierStokesSettings &flow)
  {
    const int dim = flow.dimension;
    const std::string &sec = scene.section;
    const std::string path = prm.get("Snapshot");
    if (path.empty())
      check.fail(sec + "Snapshot", "is empty; Kind = particles starts from a snapshot");
    scenes::Snapshot snap;
    try
      {
        snap = scenes::read_snapshot(path);
      }
    catch (const std::exception &e)
      {
        check.fail(sec + "Snapshot", std::string("cannot be read: ") + e.what());
      }
    if (snap.dim != dim)
      check.fail(sec + "Snapshot", "is of dimension " + std::to_string(snap.dim) + "; the continuum's is " +
                                     std::to_string(dim));
    for (int k = 0; k < dim; ++k)
      if (snap.periodic[k] != (scene.walled && k == dim - 1 ? 0.0 : 1.0))
        check.fail(sec + "Snapshot", scene.walled ? "is not of a walled bed (walls across its last axis only)"
                                                  : "is of a scene with walls; the periodic box pairs with "
                                                    "periodic runs");
    // a bed's continuum spans the particles' box, or the range of their centres (a diameter less,
    // the walls at the centres' contact: the profile studies' convention), whose floor is then at
    // sigma / 2 in the particles' coordinates
    double offset = 0;
    if (scene.walled)
      {
        const double H = snap.box[dim - 1], Hc = flow.box[dim - 1];
        if (std::abs(Hc / (H - snap.diameter) - 1.0) <= 1e-9)
          offset = 0.5 * snap.diameter;
        else if (std::abs(Hc / H - 1.0) > 1e-9)
          check.fail("Bed/Height", "is " + format(Hc) + "; the snapshot's bed gives " + format(H) +
                                     " (its box) or " + format(H - snap.diameter) + " (the range of its centres)");
      }
    for (int k = 0; k < dim; ++k)
      {
        const bool walled_axis = scene.walled && k == dim - 1;
        if (!walled_axis && std::abs(snap.box[k] / flow.box[k] - 1.0) > 1e-9)
          {
            if (scene.walled)
              check.fail("Box/Width", "is " + format(flow.box[k]) + " but the snapshot's is " + format(snap.box[k]));
            std::string box;
            for (int i = 0; i < dim; ++i)
              box += (i ? ", " : "") + format(snap.box[i]);
            check.fail("Box/Lengths", "must equal the snapshot's box: " + box);
          }
      }
    const std::size_t particles = snap.x.size() / dim;
    if (scene.walled)
      {
        const double per_width = double(particles) / snap.box[0];
        if (std::abs(per_width / scene.mass_per_width - 1.0) > 1e-9)
          check.fail("Bed/Mass per width", "is " + format(scene.mass_per_width) + " but the snapshot holds " +
                                             std::to_string(particles) + " particles over a width of " +
                                             format(snap.box[0]) + " (" + format(per_width) + ")");
      }
    // the particle run's restitution (and a bed's gravity), where its summary sits beside the snapshot
    const std::string run_summary = (std::filesystem::path(path).parent_path() / "summary.json").string();
    if (file_exists(run_summary))
      {
        const study_detail::Summary summary(run_summary);
        const double r = summary.optional_number("restitution");
        if (std::isfinite(r) && std::abs(r - flow.closure.restitution) > 1e-12)
          check.fail("Closure/Restitution", "is " + format(flow.closure.restitution) + " but the particle run's (" +
                                              run_summary + ") is " + format(r));
        const double g = summary.optional_number("gravity");
        if (scene.walled && std::isfinite(g) && std::abs(g / scene.gravity - 1.0) > 1e-12)
          check.fail("Bed/Acceleration", "is " + format(scene.gravity) + " but the particle run's (" + run_summary +
                                           ") is " + format(g));
      }
    const double width = check.positive(prm, sec, "Width");
    const auto kernel = std::make_shared<coupling::Kernel>(coupling::kernel_names.value(prm.get("Kernel")), width);
    coupling::PointGrid grid;
    grid.dim = dim;
    grid.walled_last = scene.walled;
    std::vector<long> cells;
    for (const auto &c : dealii::Utilities::split_string_list(prm.get("Grid cells")))
      cells.push_back(std::stol(c));
    if (!(cells.size() == 1 && cells[0] == 0) && int(cells.size()) != dim)
      check.fail(sec + "Grid cells", "has " + std::to_string(cells.size()) + " values; give 0 or one per axis");
    for (int k = 0; k < dim; ++k)
      {
        grid.box[k] = flow.box[k];
        grid.cells[k] = cells[0] == 0 ? int(std::ceil(flow.box[k] / (0.5 * width))) : int(cells[k]);
        if (grid.cells[k] < 1)
          check.fail(sec + "Grid cells", "must be positive");
      }
    if (grid.size() > 4000000)
      check.fail(sec + "Grid cells", "asks for more than 4e6 cells");
    std::string directory = prm.get("Compare with");
    if (directory.empty())
      directory = std::filesystem::path(path).parent_path().string();
    const double threshold = check.positive(prm, sec, "Parting threshold");
    const double window = prm.get_double("Averaging window"), half = 0.5 * window;

    // the initial fields: the window's mean around the snapshot's time
    std::map<double, std::string> run_snapshots;
    try
      {
        run_snapshots = snapshots_in(std::filesystem::path(path).parent_path().string());
      }
    catch (const std::exception &e)
      {
        check.fail(sec + "Snapshot", std::string("has a neighbour that cannot be read: ") + e.what());
      }
    std::vector<std::string> start_files = window_files(run_snapshots, snap.time, half);
    if (start_files.empty())
      start_files.push_back(path);
    const coupling::WindowFields start =
      window_fields(grid, *kernel, start_files, particles, offset, check.file, sec + "Snapshot");
    auto initial = std::make_shared<coupling::GridFlow>(start.mean);
    // a bed's dilute top, from the continuum's own 1D steady profile there (scene.top_*)
    coupling::TopExtension extension;
    if (scene.walled)
      extension = coupling::extend_dilute_top(*initial, coupling::row_bands(start.mean, snap.diameter, width),
                                              {scene.top_y, scene.top_n, scene.top_T, scene.gravity});
    const int floored = coupling::lift_empty_cells(
      *initial, grid.size() - std::size_t(extension.rows) * std::size_t(grid.cells[0]));
    auto fields = std::make_shared<std::vector<double>>(coupling::packed(*initial));
    flow.initial_state = [grid, fields, dim](const std::array<double, 3> &x) {
      continuum::FlowState f;
      f.n = coupling::interpolate(grid, *fields, 2 + dim, 0, x);
      for (int k = 0; k < dim; ++k)
        f.u[k] = coupling::interpolate(grid, *fields, 2 + dim, 1 + k, x);
      f.T = coupling::interpolate(grid, *fields, 2 + dim, 1 + dim, x);
      return f;
    };
    for (int k = 0; k < dim; ++k)
      flow.grid_cells[k] = unsigned(grid.cells[k]);
    const double t0 = snap.time, sigma = snap.diameter;
    const std::string file = check.file;
    const bool walled = scene.walled;
    const int start_snapshots = start.snapshots;
    return [=](const continuum::NavierStokesSolution &sol, JsonObject &j, Hdf5File *h5) {
      const std::string compare_entry = sec + "Compare with";
      std::map<double, std::string> later;
      try
        {
          later = snapshots_in(directory);
        }
      catch (const std::exception &e)
        {
          throw InputError(file + ": entry '" + compare_entry + "': " + e.what());
        }
      coupling::FlowPairingSeries series(grid, sigma, width);
      for (std::size_t ri = 0; ri < sol.records.size(); ++ri)
        {
          const auto &r = sol.records[ri];
          const double t = t0 + r.time;
          auto it = later.lower_bound(t - time_tolerance(t));
          if (it == later.end() || std::abs(it->first - t) > time_tolerance(t) || r.grid.empty())
            continue;
          series.add(t, ri, r.grid, r.mean_temperature,
                     window_fields(grid, *kernel, window_files(later, t, half), particles, offset, file, compare_entry));
        }
      const auto parting = [&](const std::vector<double> &rms) { return series.parting_time(rms, threshold, t0); };
      const int comps = dim + 2;
      const std::size_t n_cells = grid.size();
      const std::size_t hydro = 0; // coupling::knudsen_bands[0]
      j.set("pairing_snapshot", path);
      j.set("pairing_start_time", t0);
      j.set("pairing_kernel", coupling::kernel_names.name(kernel->kind()));
      j.set("pairing_width", kernel->width());
      j.set("pairing_grid", std::vector<double>(grid.cells.begin(), grid.cells.begin() + dim));
      j.set("pairing_averaging_window", window);
      if (walled)
        {
          j.set("pairing_floor_offset", offset);
          j.set("pairing_extended_rows", extension.rows);
          j.set("pairing_extension", extension.kind);
        }
      j.set("pairing_window_snapshots", start_snapshots);
      j.set("pairing_floored_cells", floored);
      j.set("pairing_compared_times", int(series.times.size()));
      j.set("pairing_threshold", threshold);
      j.set("parting_time_density", parting(walled ? series.band_n[hydro] : series.rms_n));
      j.set("parting_time_velocity", parting(walled ? series.band_u[hydro] : series.rms_u));
      j.set("parting_time_temperature", parting(walled ? series.band_T[hydro] : series.rms_T));
      if (walled)
        {
          j.set("parting_time_density_all_cells", parting(series.rms_n));
          j.set("parting_time_velocity_all_cells", parting(series.rms_u));
          j.set("parting_time_temperature_all_cells", parting(series.rms_T));
        }
      if (!series.times.empty())
        {
          j.set("pairing_initial_rms_density", series.rms_n.front());
          j.set("pairing_initial_rms_velocity", series.rms_u.front());
          j.set("pairing_initial_rms_temperature", series.rms_T.front());
          j.set("pairing_final_rms_density", series.rms_n.back());
          j.set("pairing_final_rms_velocity", series.rms_u.back());
          j.set("pairing_final_rms_temperature", series.rms_T.back());
          j.set("pairing_final_mean_temperature_ratio", series.temperature_ratio.back());
          if (walled)
            {
              for (std::size_t k = 0; k < 3; ++k)
                {
                  const std::string band = coupling::name(coupling::knudsen_bands[k]);
                  j.set("pairing_initial_rms_density_" + band, series.band_n[k].front());
                  j.set("pairing_initial_rms_velocity_" + band, series.band_u[k].front());
                  j.set("pairing_initial_rms_temperature_" + band, series.band_T[k].front());
                  j.set("pairing_final_rms_density_" + band, series.band_n[k].back());
                  j.set("pairing_final_rms_velocity_" + band, series.band_u[k].back());
                  j.set("pairing_final_rms_temperature_" + band, series.band_T[k].back());
                  j.set("pairing_final_failing_fraction_" + band, series.band_failing[k].back());
                }
              j.set("pairing_initial_roll_amplitude_particles", series.roll_particles.front());
              j.set("pairing_initial_roll_amplitude_continuum", series.roll_continuum.front());
              j.set("pairing_final_roll_amplitude_particles", series.roll_particles.back());
              j.set("pairing_final_roll_amplitude_continuum", series.roll_continuum.back());
            }
        }
      if (h5)
        {
          h5->write("/pairing/time", series.times);
          h5->write("/pairing/record_index", series.record_index);
          h5->write("/pairing/rms_density", series.rms_n);
          h5->write("/pairing/rms_velocity", series.rms_u);
          h5->write("/pairing/rms_temperature", series.rms_T);
          h5->write("/pairing/mean_temperature_ratio", series.temperature_ratio);
          h5->write("/pairing/particle_grid", series.particle_grid, series.times.size(), n_cells * comps);
          h5->write("/pairing/z", series.z_grid, series.times.size(), n_cells * comps);
          if (walled)
            {
              h5->write("/pairing/y", series.band_rows);
              h5->write("/pairing/knudsen", series.knudsen, series.times.size(), series.band_rows.size());
              for (std::size_t k = 0; k < 3; ++k)
                {
                  const std::string band = coupling::name(coupling::knudsen_bands[k]);
                  h5->write("/pairing/rms_density_" + band, series.band_n[k]);
                  h5->write("/pairing/rms_velocity_" + band, series.band_u[k]);
                  h5->write("/pairing/rms_temperature_" + band, series.band_T[k]);
                  h5->write("/pairing/failing_fraction_" + band, series.band_failing[k]);
                }
              const std::size_t rows = series.band_rows.size();
              h5->write("/pairing/profile_density_particles", series.profile_n_particles, series.times.size(), rows);
              h5->write("/pairing/profile_density_continuum", series.profile_n_continuum, series.times.size(), rows);
              h5->write("/pairing/profile_temperature_particles", series.profile_T_particles, series.times.size(), rows);
              h5->write("/pairing/profile_temperature_continuum", series.profile_T_continuum, series.times.size(), rows);
              h5->write("/pairing/roll_amplitude_particles", series.roll_particles);
              h5->write("/pairing/roll_amplitude_continuum", series.roll_continuum);
            }
          h5->attribute("/pairing", "description",
                        "the continuum against the particles' fields at the same series.times (particle time), theirs the "
                        "mean over the averaging window around each: rms differences of n over <n>, of u over sqrt(<T>), of T "
                        "over <T> (all cells; a bed also per Knudsen band of the particles' rows); particle_grid: "
                        "the particles' n, u, T per cell (x fastest) at each time; z: (continuum - particles) over "
                        "the standard error from the spread of the window's snapshots (NaN for one snapshot); "
                        "record_index: the continuum's output (row of /fields) at each time (docs/outputs.md)");
        }
    };
  }
} // namespace granscale::app
