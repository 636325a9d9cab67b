// Pairing a Navier-Stokes continuum run with a particle run; see particle_pairing.h.
#include "app/particle_pairing.h"

#include "app/input.h"
#include "app/study_common.h"
#include "app/summary_reader.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "continuum/bed_navier_stokes.h"
#include "coupling/compare.h"
#include "coupling/point_fields.h"
#include "scenes/field_output.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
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

    /// The particles' fields over a window of snapshots, with the standard error of each cell's value
    /// from the spread of the snapshots' own fields (NaN for fewer than two).
    struct WindowFields
    {
      coupling::GridFlow mean;
      std::vector<double> error; ///< cells x (d + 2): n, u, T
      int snapshots = 0;
    };

    WindowFields window_fields(const coupling::PointGrid &grid, const coupling::Kernel &kernel,
                               const std::vector<std::string> &files, std::size_t particles, double offset,
                               const std::string &file, const std::string &entry)
    {
      const int d = grid.dim, comps = d + 2;
      const std::size_t cells = grid.size();
      coupling::PointFieldSums sums(grid, kernel);
      std::vector<double> s1(cells * comps, 0.0), s2(cells * comps, 0.0);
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
          const coupling::GridFlow one = coupling::particle_fields(grid, p.x, p.v, kernel);
          for (std::size_t c = 0; c < cells; ++c)
            for (int q = 0; q < comps; ++q)
              {
                const double f = q == 0 ? one.n[c] : q <= d ? one.u[c * d + q - 1] : one.T[c];
                s1[c * comps + q] += f;
                s2[c * comps + q] += f * f;
              }
        }
      WindowFields w;
      w.mean = sums.fields();
      w.snapshots = sums.snapshots();
      const double k = w.snapshots;
      w.error.assign(cells * comps, std::numeric_limits<double>::quiet_NaN());
      if (w.snapshots >= 2)
        for (std::size_t i = 0; i < w.error.size(); ++i)
          {
            const double mean = s1[i] / k, var = std::max(0.0, (s2[i] / k - mean * mean) * k / (k - 1.0));
            w.error[i] = std::sqrt(var / k);
          }
      return w;
    }

    /// A flow as the records' grid layout: cells x (n, u_0 .. u_(d-1), T).
    std::vector<double> packed(const coupling::GridFlow &f)
    {
      const int d = f.grid.dim;
      std::vector<double> out(f.n.size() * (d + 2));
      for (std::size_t c = 0; c < f.n.size(); ++c)
        {
          out[c * (d + 2)] = f.n[c];
          for (int k = 0; k < d; ++k)
            out[c * (d + 2) + 1 + k] = f.u[c * d + k];
          out[c * (d + 2) + 1 + d] = f.T[c];
        }
      return out;
    }

    coupling::GridFlow unpacked(const coupling::PointGrid &grid, const std::vector<double> &values)
    {
      const int d = grid.dim;
      const std::size_t cells = grid.size();
      coupling::GridFlow f;
      f.grid = grid;
      f.n.resize(cells);
      f.u.resize(cells * d);
      f.T.resize(cells);
      for (std::size_t c = 0; c < cells; ++c)
        {
          f.n[c] = values[c * (d + 2)];
          for (int k = 0; k < d; ++k)
            f.u[c * d + k] = values[c * (d + 2) + 1 + k];
          f.T[c] = values[c * (d + 2) + 1 + d];
        }
      return f;
    }

    /// Per row of a walled grid (the last axis): the particles' Knudsen number from their lateral
    /// profile (coupling::knudsen_number, derivatives one kernel width apart), and the cells of each band.
    struct RowBands
    {
      std::vector<double> y, n, T, knudsen; ///< per row: height, <n>_x, <n T>_x / <n>_x, Kn
      std::array<std::vector<bool>, 3> cells; ///< per band of coupling::knudsen_bands, one flag per cell
    };

    RowBands row_bands(const coupling::GridFlow &particles, double sigma, double width)
    {
      const coupling::PointGrid &g = particles.grid;
      const int rows = g.cells[1], cols = g.cells[0];
      RowBands b;
      b.n.assign(rows, 0.0);
      b.T.assign(rows, 0.0);
      for (int j = 0; j < rows; ++j)
        {
          b.y.push_back((j + 0.5) * g.spacing(1));
          double mass = 0, heat = 0;
          for (int i = 0; i < cols; ++i)
            {
              mass += particles.n[j * cols + i];
              heat += particles.n[j * cols + i] * particles.T[j * cols + i];
            }
          b.n[j] = mass / cols;
          b.T[j] = mass > 0 ? heat / mass : 0.0;
        }
      b.knudsen = coupling::knudsen_number(2, sigma, b.y, b.n, b.T, {}, width);
      for (std::size_t k = 0; k < 3; ++k)
        {
          b.cells[k].assign(g.size(), false);
          for (int j = 0; j < rows; ++j)
            if (coupling::in_band(coupling::knudsen_bands[k], b.knudsen[j]))
              for (int i = 0; i < cols; ++i)
                b.cells[k][j * cols + i] = true;
        }
      return b;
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
    const WindowFields start =
      window_fields(grid, *kernel, start_files, particles, offset, check.file, sec + "Snapshot");
    auto initial = std::make_shared<coupling::GridFlow>(start.mean);
    // a bed's dilute top: from the first row above the densest whose particles' Kn reaches 1 (a
    // particle or none per cell) the initial state is the continuum's own 1D steady profile there
    // (scene.top_*), scaled to the row below in n and in T, at rest and laterally uniform (without a
    // profile: isothermal and hydrostatic); such rows are no initial state for a continuum (a hot
    // near-empty cell beside a floored one runs away at once, and in a near vacuum a state off the
    // closure's own balance does too) and are not in the verdict's band
    int extended_rows = 0;
    std::string extension = "none";
    if (scene.walled)
      {
        const RowBands b = row_bands(start.mean, snap.diameter, width);
        const int rows = grid.cells[1], cols = grid.cells[0];
        const std::vector<double> &n_row = b.n, &T_row = b.T;
        const int densest = int(std::max_element(n_row.begin(), n_row.end()) - n_row.begin());
        int edge = -1;
        for (int j = densest + 1; j < rows; ++j)
          if (!(b.knudsen[j] < coupling::kinetic_knudsen_limit))
            {
              edge = j;
              break;
            }
        if (edge > 0 && T_row[edge - 1] > 0)
          {
            const double y_edge = b.y[edge - 1], n_edge = n_row[edge - 1], T_edge = T_row[edge - 1];
            const auto at = [&](const std::vector<double> &f, double y) {
              return coupling::interpolate(scene.top_y, f, std::vector<double>{y}).front();
            };
            bool shaped = !scene.top_y.empty();
            for (int j = edge - 1; shaped && j < rows; ++j)
              shaped = at(scene.top_n, b.y[j]) > 0 && at(scene.top_T, b.y[j]) > 0; // NaN fails too
            const double n_scale = shaped ? n_edge / at(scene.top_n, y_edge) : 1.0,
                         T_scale = shaped ? T_edge / at(scene.top_T, y_edge) : 1.0;
            for (int j = edge; j < rows; ++j)
              {
                const double n = shaped ? n_scale * at(scene.top_n, b.y[j])
                                        : n_edge * std::exp(-scene.gravity * (b.y[j] - y_edge) / T_edge);
                const double T = shaped ? T_scale * at(scene.top_T, b.y[j]) : T_edge;
                for (int i = 0; i < cols; ++i)
                  {
                    const std::size_t c = std::size_t(j) * cols + i;
                    initial->n[c] = n;
                    initial->T[c] = T;
                    for (int k = 0; k < dim; ++k)
                      initial->u[c * dim + k] = 0.0;
                  }
                ++extended_rows;
              }
            extension = shaped ? "steady_1d" : "isothermal";
          }
      }
    // empty cells are lifted to a floor density at the mean temperature, cold ones to a floor
    // temperature, so that ln n and ln T exist
    double mean_n = 0, mean_T = 0;
    for (std::size_t c = 0; c < grid.size(); ++c)
      {
        mean_n += initial->n[c] / grid.size();
        mean_T += initial->n[c] * initial->T[c];
      }
    mean_T /= mean_n * grid.size();
    int floored = 0;
    const std::size_t first_extended = grid.size() - std::size_t(extended_rows) * std::size_t(grid.cells[0]);
    for (std::size_t c = 0; c < first_extended; ++c)
      if (initial->n[c] < 1e-3 * mean_n)
        {
          initial->n[c] = 1e-3 * mean_n;
          initial->T[c] = mean_T;
          ++floored;
        }
      else if (initial->T[c] < 1e-3 * mean_T)
        {
          initial->T[c] = 1e-3 * mean_T;
          ++floored;
        }
    auto fields = std::make_shared<std::vector<double>>(packed(*initial));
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
      const int comps = dim + 2;
      const std::size_t n_cells = grid.size();
      std::vector<double> times, rms_n, rms_u, rms_T, temperature_ratio, record_index, particle_grid, z_grid, knudsen,
        roll_particles, roll_continuum, profile_n_particles, profile_T_particles, profile_n_continuum,
        profile_T_continuum;
      std::array<std::vector<double>, 3> band_n, band_u, band_T, band_failing;
      std::vector<double> band_rows;
      for (std::size_t ri = 0; ri < sol.records.size(); ++ri)
        {
          const auto &r = sol.records[ri];
          const double t = t0 + r.time;
          auto it = later.lower_bound(t - time_tolerance(t));
          if (it == later.end() || std::abs(it->first - t) > time_tolerance(t) || r.grid.empty())
            continue;
          const WindowFields p =
            window_fields(grid, *kernel, window_files(later, t, half), particles, offset, file, compare_entry);
          // the continuum at t (deterministic, it carries no noise to average away; the particles'
          // window mean stands for their state at t, as it did for the initial state)
          const std::vector<double> &mean = r.grid;
          const coupling::GridFlow continuum = unpacked(grid, mean);
          const coupling::FlowDifference d = coupling::rms_difference(continuum, p.mean);
          double mass = 0, heat = 0;
          for (std::size_t c = 0; c < n_cells; ++c)
            {
              mass += p.mean.n[c];
              heat += p.mean.n[c] * p.mean.T[c];
            }
          temperature_ratio.push_back(r.mean_temperature / (heat / mass));
          times.push_back(t);
          record_index.push_back(double(ri));
          rms_n.push_back(d.n);
          rms_u.push_back(d.u);
          rms_T.push_back(d.T);
          const std::vector<double> pg = packed(p.mean);
          particle_grid.insert(particle_grid.end(), pg.begin(), pg.end());
          for (std::size_t i = 0; i < pg.size(); ++i)
            z_grid.push_back((mean[i] - pg[i]) / p.error[i]);
          if (walled)
            {
              const RowBands b = row_bands(p.mean, sigma, width);
              knudsen.insert(knudsen.end(), b.knudsen.begin(), b.knudsen.end());
              band_rows = b.y;
              for (std::size_t k = 0; k < 3; ++k)
                {
                  const coupling::FlowDifference db = coupling::rms_difference(continuum, p.mean, b.cells[k]);
                  band_n[k].push_back(db.n);
                  band_u[k].push_back(db.u);
                  band_T[k].push_back(db.T);
                  // cells of the band where some field's |z| > 3 (NaN without errors)
                  int failing = 0, counted = 0;
                  for (std::size_t c = 0; c < n_cells; ++c)
                    if (b.cells[k][c] && std::isfinite(p.error[c * comps]))
                      {
                        ++counted;
                        for (int q = 0; q < comps; ++q)
                          if (std::abs((mean[c * comps + q] - pg[c * comps + q]) / p.error[c * comps + q]) > 3)
                            {
                              ++failing;
                              break;
                            }
                      }
                  band_failing[k].push_back(counted > 0 ? double(failing) / counted
                                                        : std::numeric_limits<double>::quiet_NaN());
                }
              // the convection of both, measured alike: the largest rms_x u_y / sqrt(T) over the rows of the
              // hydrodynamic band (a nearly empty row's T is no measure of its thermal speed)
              auto roll = [&](const std::vector<double> &values, std::vector<double> &n_rows,
                              std::vector<double> &T_rows) {
                const continuum::LateralProfiles lp =
                  continuum::lateral_profiles(values, unsigned(grid.cells[0]), unsigned(grid.cells[1]), grid.box[1]);
                n_rows.insert(n_rows.end(), lp.n.begin(), lp.n.end());
                T_rows.insert(T_rows.end(), lp.T.begin(), lp.T.end());
                double amplitude = 0;
                for (std::size_t row = 0; row < lp.rms_uy.size(); ++row)
                  if (coupling::in_band(coupling::KnudsenBand::hydrodynamic, b.knudsen[row]))
                    amplitude = std::max(amplitude, lp.rms_uy[row]);
                return amplitude;
              };
              roll_particles.push_back(roll(pg, profile_n_particles, profile_T_particles));
              roll_continuum.push_back(roll(mean, profile_n_continuum, profile_T_continuum));
            }
        }
      auto parting = [&](const std::vector<double> &rms) {
        for (std::size_t i = 0; i < rms.size(); ++i)
          if (rms[i] > threshold)
            return times[i] - t0;
        return std::numeric_limits<double>::quiet_NaN();
      };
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
          j.set("pairing_extended_rows", extended_rows);
      j.set("pairing_extension", extension);
        }
      j.set("pairing_window_snapshots", start_snapshots);
      j.set("pairing_floored_cells", floored);
      j.set("pairing_compared_times", int(times.size()));
      j.set("pairing_threshold", threshold);
      j.set("parting_time_density", parting(walled ? band_n[hydro] : rms_n));
      j.set("parting_time_velocity", parting(walled ? band_u[hydro] : rms_u));
      j.set("parting_time_temperature", parting(walled ? band_T[hydro] : rms_T));
      if (walled)
        {
          j.set("parting_time_density_all_cells", parting(rms_n));
          j.set("parting_time_velocity_all_cells", parting(rms_u));
          j.set("parting_time_temperature_all_cells", parting(rms_T));
        }
      if (!times.empty())
        {
          j.set("pairing_initial_rms_density", rms_n.front());
          j.set("pairing_initial_rms_velocity", rms_u.front());
          j.set("pairing_initial_rms_temperature", rms_T.front());
          j.set("pairing_final_rms_density", rms_n.back());
          j.set("pairing_final_rms_velocity", rms_u.back());
          j.set("pairing_final_rms_temperature", rms_T.back());
          j.set("pairing_final_mean_temperature_ratio", temperature_ratio.back());
          if (walled)
            {
              for (std::size_t k = 0; k < 3; ++k)
                {
                  const std::string band = coupling::name(coupling::knudsen_bands[k]);
                  j.set("pairing_initial_rms_density_" + band, band_n[k].front());
                  j.set("pairing_initial_rms_velocity_" + band, band_u[k].front());
                  j.set("pairing_initial_rms_temperature_" + band, band_T[k].front());
                  j.set("pairing_final_rms_density_" + band, band_n[k].back());
                  j.set("pairing_final_rms_velocity_" + band, band_u[k].back());
                  j.set("pairing_final_rms_temperature_" + band, band_T[k].back());
                  j.set("pairing_final_failing_fraction_" + band, band_failing[k].back());
                }
              j.set("pairing_initial_roll_amplitude_particles", roll_particles.front());
              j.set("pairing_initial_roll_amplitude_continuum", roll_continuum.front());
              j.set("pairing_final_roll_amplitude_particles", roll_particles.back());
              j.set("pairing_final_roll_amplitude_continuum", roll_continuum.back());
            }
        }
      if (h5)
        {
          h5->write("/pairing/time", times);
          h5->write("/pairing/record_index", record_index);
          h5->write("/pairing/rms_density", rms_n);
          h5->write("/pairing/rms_velocity", rms_u);
          h5->write("/pairing/rms_temperature", rms_T);
          h5->write("/pairing/mean_temperature_ratio", temperature_ratio);
          h5->write("/pairing/particle_grid", particle_grid, times.size(), n_cells * comps);
          h5->write("/pairing/z", z_grid, times.size(), n_cells * comps);
          if (walled)
            {
              h5->write("/pairing/y", band_rows);
              h5->write("/pairing/knudsen", knudsen, times.size(), band_rows.size());
              for (std::size_t k = 0; k < 3; ++k)
                {
                  const std::string band = coupling::name(coupling::knudsen_bands[k]);
                  h5->write("/pairing/rms_density_" + band, band_n[k]);
                  h5->write("/pairing/rms_velocity_" + band, band_u[k]);
                  h5->write("/pairing/rms_temperature_" + band, band_T[k]);
                  h5->write("/pairing/failing_fraction_" + band, band_failing[k]);
                }
              const std::size_t rows = band_rows.size();
              h5->write("/pairing/profile_density_particles", profile_n_particles, times.size(), rows);
              h5->write("/pairing/profile_density_continuum", profile_n_continuum, times.size(), rows);
              h5->write("/pairing/profile_temperature_particles", profile_T_particles, times.size(), rows);
              h5->write("/pairing/profile_temperature_continuum", profile_T_continuum, times.size(), rows);
              h5->write("/pairing/roll_amplitude_particles", roll_particles);
              h5->write("/pairing/roll_amplitude_continuum", roll_continuum);
            }
          h5->attribute("/pairing", "description",
                        "the continuum against the particles' fields at the same times (particle time), theirs the "
                        "mean over the averaging window around each: rms differences of n over <n>, of u over sqrt(<T>), of T "
                        "over <T> (all cells; a bed also per Knudsen band of the particles' rows); particle_grid: "
                        "the particles' n, u, T per cell (x fastest) at each time; z: (continuum - particles) over "
                        "the standard error from the spread of the window's snapshots (NaN for one snapshot); "
                        "record_index: the continuum's output (row of /fields) at each time (docs/outputs.md)");
        }
    };
  }
} // namespace granscale::app
