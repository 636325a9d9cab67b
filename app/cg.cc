// `granscale cg`; see cg.h.
#include "app/cg.h"

#include "app/input.h"
#include "app/parameter_sections.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "coupling/grid_observer.h"
#include "coupling/seed_statistics.h"
#include "coupling/slab_observer.h"
#include "scenes/field_output.h"
#include "scenes/walled_scene.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <type_traits>

namespace granscale::app
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    void declare_cg(ParameterHandler &prm)
    {
      prm.declare_entry("Event log", "", Patterns::Anything(),
                        "The events.h5 of a run with Run/Event log = true (relative to this file's directory unless "
                        "absolute), coarse-grained into fields at the widths below; empty: no fields.");
      prm.declare_entry("Snapshots", "", Patterns::Anything(),
                        "Directory holding the snapshot_NNNNNN.h5 files of a run with Run/Snapshot interval > 0 "
                        "(relative to this file's directory unless absolute): the seed's statistics of the "
                        "snapshots (section Statistics); empty: none.");
      prm.declare_entry("First time", "0", Patterns::Double(0),
                        "Snapshots taken before this simulated time are left out (the transient).");
      prm.declare_entry("Output directory", "output/cg", Patterns::Anything(),
                        "Directory for output.h5 (/coarse_grained), summary.json and parameters.prm; overridden "
                        "by --output.");
      declare_slab_coarse_graining_section(prm);
      prm.enter_subsection("Statistics");
      prm.declare_entry("Cluster box size", "0", Patterns::Double(0),
                        "Side of the boxes of P(m) and T_g(m) (a whole number of boxes per axis; 0: off). With walls "
                        "the boxes form rows across them, as in the walled scenes. summary.json: cluster_mass_*, "
                        "beta (beta_relative with walls).");
      prm.declare_entry("Cluster boxes", "space", Patterns::Selection(coupling::cluster_box_names.pattern()),
                        "Where those boxes lie, as in the homogeneous scenes: space; or free_length, rods on a "
                        "periodic line only, the same number of boxes laid on the free line of length L - N sigma "
                        "(the point gas the rods map onto). summary.json: cluster_boxes_in.");
      prm.declare_entry("Local tails from", "0", Patterns::Integer(0, 1000000),
                        "With Cluster box size: also fit the velocity tails inside the boxes holding at least this "
                        "many particles (>= 4; 0: off), as in the homogeneous scenes. summary.json: "
                        "tail_exponent_local, tail_exponent_local_null, tail_local_fraction.");
      prm.declare_entry("Correlation radius min", "1", Patterns::Double(0), "Smallest R of C(R) (> 0).");
      prm.declare_entry("Correlation radius max", "0", Patterns::Double(0),
                        "Largest R of C(R), log-spaced radii (0: off); at most a third of each periodic side. "
                        "summary.json: d2, d2_error.");
      prm.declare_entry("Correlation radii", "16", Patterns::Integer(2, 1000), "Number of radii of C(R).");
      prm.declare_entry("Fit min", "0", Patterns::Double(0),
                        "Smallest R of the d2 fit (0: 4 sigma in a periodic box, 2 sigma with walls, as the scenes).");
      prm.declare_entry("Fit max", "0", Patterns::Double(0),
                        "Largest R of the d2 fit (0: half the largest radius in a periodic box, the largest radius "
                        "with walls, as the scenes).");
      prm.declare_entry("Velocity tails", "true", Patterns::Bool(),
                        "The pooled velocity-component histogram and its tail fit. summary.json: tail_*.");
      TailRangeEntry::declare(prm);
      prm.leave_subsection();
      prm.enter_subsection("Grid");
      prm.declare_entry("Cells", "0", Patterns::Integer(0, 4096),
                        "Homogeneous (periodic) logs: grid cells per side (0: the scenes' default, cells of at most "
                        "the smallest width / 2). Walled logs ignore it.");
      prm.leave_subsection();
    }

    /// Replays every window of the log into the observer of its block, as the scenes assign them.
    template <int dim, class Observer>
    void replay_into_blocks(const coupling::EventLog &log, const std::vector<std::unique_ptr<Observer>> &blocks)
    {
      const std::size_t windows = log.window_count();
      for (std::size_t w = 0; w < windows; ++w)
        {
          const int b = coupling::block_of(double(w), double(windows), static_cast<int>(blocks.size()));
          coupling::replay_window<dim>(log, w, *blocks[b]);
          blocks[b]->bins().add_weight(log.duration(w));
        }
    }

    template <class Observer>
    auto bins_of(const std::vector<std::unique_ptr<Observer>> &blocks)
    {
      std::vector<const std::decay_t<decltype(blocks.front()->bins())> *> bins;
      for (const auto &b : blocks)
        bins.push_back(&b->bins());
      return bins;
    }

    /// The periodic side of a walled log's box (its cross-section is width^(d-1)).
    double walled_width(const scenes::EventLogHeader &h)
    {
      return h.dim == 2 ? h.cross_section : std::sqrt(h.cross_section);
    }

    template <int dim>
    void coarse_grain_grid(const coupling::EventLog &log, const scenes::EventLogHeader &h,
                           const scenes::WalledSceneSettings &s, int cells, Hdf5File &out)
    {
      coupling::GridGeometry g;
      g.dim = dim;
      for (int k = 0; k < dim; ++k)
        {
          g.box[k] = h.height;
          g.cells[k] = cells > 0 ? cells
                                 : coupling::default_grid_cells(h.height, *std::min_element(s.cg_widths.begin(),
                                                                                            s.cg_widths.end()));
        }
      std::vector<std::unique_ptr<coupling::GridObserver<dim>>> blocks;
      for (int b = 0; b < s.cg_blocks; ++b)
        blocks.push_back(std::make_unique<coupling::GridObserver<dim>>(g));
      replay_into_blocks<dim>(log, blocks);
      coupling::GridObserver<dim> last(g); // the last window alone
      const std::size_t windows = log.window_count();
      if (windows > 0)
        {
          coupling::replay_window<dim>(log, windows - 1, last);
          last.bins().add_weight(log.duration(windows - 1));
        }
      scenes::write_grid_fields(out, bins_of(blocks), &last.bins(), s.cg_kernel, s.cg_widths, h.height);
    }

    template <int dim>
    std::vector<std::unique_ptr<coupling::SlabObserver<dim>>>
    replay(const coupling::EventLog &log, const scenes::EventLogHeader &h, const scenes::WalledSceneSettings &s)
    {
      const coupling::SlabGeometry g =
        coupling::walled_slab_geometry(dim, h.height, h.cross_section, h.diameter, s.cg_widths,
                                       s.cg_kernel, s.cg_bin);
      std::vector<std::unique_ptr<coupling::SlabObserver<dim>>> blocks;
      for (int b = 0; b < s.cg_blocks; ++b)
        blocks.push_back(std::make_unique<coupling::SlabObserver<dim>>(g, h.diameter));
      replay_into_blocks<dim>(log, blocks);
      return blocks;
    }

    template <int dim>
    void coarse_grain(const coupling::EventLog &log, const scenes::EventLogHeader &h,
                      const scenes::WalledSceneSettings &s, Hdf5File &out)
    {
      const auto blocks = replay<dim>(log, h, s);
      scenes::write_slab_fields(out, bins_of(blocks), s.cg_kernel, s.cg_widths);
      if constexpr (dim >= 2)
        if (s.cg_grid > 0)
          {
            // the grid across the walls as the scene makes it (widths checked when the input was read)
            const coupling::GridGeometry g = coupling::walled_grid_geometry(
              dim, h.height, walled_width(h), blocks.front()->bins().geometry().padding, s.cg_grid);
            std::vector<std::unique_ptr<coupling::GridWallObserver<dim>>> grids;
            for (int b = 0; b < s.cg_blocks; ++b)
              grids.push_back(std::make_unique<coupling::GridWallObserver<dim>>(g, h.diameter, dim - 1));
            replay_into_blocks<dim>(log, grids);
            scenes::write_grid_fields(out, bins_of(grids), nullptr, s.cg_kernel, s.cg_widths, walled_width(h));
          }
    }
    /// A path from the parameter file, relative to the file's directory unless absolute.
    std::string relative_to(const std::string &file, const std::string &path)
    {
      if (path.empty() || path[0] == '/')
        return path;
      const auto slash = file.find_last_of('/');
      return (slash == std::string::npos ? std::string() : file.substr(0, slash + 1)) + path;
    }

    /// The seed's statistics of the snapshots in `directory` from `first_time` on, into `j` and `out`
    /// (/statistics).
    void snapshot_statistics(ParameterHandler &prm, const std::string &file, const std::string &directory,
                             double first_time, JsonObject &j, Hdf5File &out)
    {
      namespace fs = std::filesystem;
      std::vector<std::string> paths;
      if (!fs::is_directory(directory))
        throw InputError(file + ": entry 'Snapshots' names no directory (" + directory + ")");
      for (const auto &entry : fs::directory_iterator(directory))
        {
          const std::string name = entry.path().filename().string();
          if (name.rfind("snapshot_", 0) == 0 && name.size() > 12 && name.substr(name.size() - 3) == ".h5")
            paths.push_back(entry.path().string());
        }
      std::sort(paths.begin(), paths.end());
      std::vector<scenes::Snapshot> snapshots;
      for (const auto &path : paths)
        {
          scenes::Snapshot snap;
          try
            {
              snap = scenes::read_snapshot(path);
            }
          catch (const std::runtime_error &e)
            {
              throw InputError(file + ": entry 'Snapshots': " + e.what());
            }
          if (snap.time >= first_time * (1 - 1e-12))
            snapshots.push_back(std::move(snap));
        }
      if (snapshots.empty())
        throw InputError(file + ": entry 'Snapshots': no snapshot in " + directory + " at or after 'First time' = " +
                         std::to_string(first_time));
      const scenes::Snapshot &first = snapshots.front();
      const int dim = first.dim;
      bool walls = false;
      int walled_axis = -1;
      for (int k = 0; k < dim; ++k)
        if (first.periodic[k] == 0)
          {
            walls = true;
            walled_axis = k;
          }
      prm.enter_subsection("Statistics");
      const double box_size = prm.get_double("Cluster box size");
      coupling::SeedStatisticsSettings c;
      c.dim = dim;
      c.cluster_boxes = coupling::cluster_box_names.value(prm.get("Cluster boxes"));
      c.rod_length = first.diameter;
      c.r_min = prm.get_double("Correlation radius min");
      c.r_max = prm.get_double("Correlation radius max");
      c.radii = prm.get_integer("Correlation radii");
      const double fit_min = prm.get_double("Fit min"), fit_max = prm.get_double("Fit max");
      c.velocity_histogram = prm.get_bool("Velocity tails");
      c.local_tails_from = prm.get_integer("Local tails from");
      TailRangeEntry::parse(prm, {file, "Statistics/"}, c.tail_range);
      prm.leave_subsection();
      if (const std::string problem = coupling::local_tails_problem(c.local_tails_from); !problem.empty())
        throw InputError(file + ": entry 'Statistics/Local tails from' " + problem);
      if (c.local_tails_from > 0 && !(box_size > 0 && c.velocity_histogram))
        throw InputError(file + ": entry 'Statistics/Local tails from' needs 'Statistics/Cluster box size' > 0 and "
                                "'Statistics/Velocity tails' = true");
      if (box_size > 0)
        {
          double volume = 1.0;
          for (int k = 0; k < dim; ++k)
            {
              if (box_size > first.box[k])
                throw InputError(file + ": entry 'Statistics/Cluster box size' = " + std::to_string(box_size) +
                                 " exceeds the box (" + std::to_string(first.box[k]) + " along axis " +
                                 std::to_string(k) + ")");
              c.boxes[k] = std::max(1, int(std::lround(first.box[k] / box_size)));
              volume *= first.box[k] / c.boxes[k] / first.diameter + 1.0;
            }
          c.row_axis = walled_axis;
          const double packing = dim == 1 ? 1.0 : dim == 2 ? 2.0 / std::sqrt(3.0) : std::sqrt(2.0);
          c.cap = int(std::ceil(volume * packing));
          if (c.cluster_boxes == coupling::ClusterBoxes::free_length)
            {
              if (dim != 1 || walls)
                throw InputError(file + ": entry 'Statistics/Cluster boxes' = free_length is for rods on a periodic "
                                        "line; allowed here: space");
              c.cap = int(first.x.size()); // a box of the free line holds up to every rod
            }
        }
      if (c.r_max > 0)
        {
          if (!(c.r_min > 0) || !(c.r_max > c.r_min))
            throw InputError(file + ": entry 'Statistics/Correlation radius max' must exceed 'Correlation radius "
                             "min' > 0");
          for (int k = 0; k < dim; ++k)
            if (first.periodic[k] != 0 && c.r_max > first.box[k] / 3.0)
              throw InputError(file + ": entry 'Statistics/Correlation radius max' = " + std::to_string(c.r_max) +
                               " exceeds a third of the periodic side " + std::to_string(first.box[k]));
          // the scenes' defaults, so that the same data give the same d2
          c.fit_min = fit_min > 0 ? fit_min : (walls ? 2.0 : 4.0) * first.diameter;
          c.fit_max = fit_max > 0 ? fit_max : (walls ? c.r_max : 0.5 * c.r_max);
          if (!walls && fit_min <= 0 && c.fit_max <= c.fit_min)
            c.fit_min = c.r_min;
        }
      coupling::SeedStatistics statistics(c);
      if (!statistics.active() && !c.velocity_histogram)
        throw InputError(file + ": entry 'Snapshots' is set but section Statistics asks for nothing");
      for (const auto &snap : snapshots)
        {
          if (snap.dim != dim || snap.box != first.box || snap.periodic != first.periodic)
            throw InputError(file + ": entry 'Snapshots': the snapshots in " + directory + " are not of one box");
          coupling::PointSet p;
          p.dim = dim;
          for (int k = 0; k < dim; ++k)
            {
              p.box[k] = snap.box[k];
              p.periodic[k] = snap.periodic[k] != 0;
            }
          p.x = snap.x;
          statistics.add(p, snap.v);
        }
      std::vector<std::size_t> all(statistics.samples());
      for (std::size_t i = 0; i < all.size(); ++i)
        all[i] = i;
      coupling::Datasets datasets;
      statistics.evaluate(all, j, &datasets);
      scenes::write_datasets(out, datasets);
      j.set("snapshots", std::int64_t(snapshots.size()));
      j.set("snapshots_directory", directory);
    }
  } // namespace

  void print_cg_parameters(std::ostream &out)
  {
    ParameterHandler prm;
    declare_cg(prm);
    print_declared_parameters(prm, "Parameters of 'granscale cg'", out);
  }

  std::string run_cg_file(const std::string &file, const std::string &output_dir)
  {
    const auto t0 = std::chrono::steady_clock::now();
    ParameterHandler prm;
    declare_cg(prm);
    read_parameter_file(file, prm, "granscale cg-params");
    scenes::WalledSceneSettings s;
    parse_slab_coarse_graining_section(prm, file, s);
    const std::string log_file = relative_to(file, prm.get("Event log"));
    const std::string snapshot_dir = relative_to(file, prm.get("Snapshots"));
    if (log_file.empty() && snapshot_dir.empty())
      throw InputError(file + ": entries 'Event log' and 'Snapshots' are both empty: nothing to do");
    if (!log_file.empty() && !file_exists(log_file))
      throw InputError(file + ": entry 'Event log' names no file (" + log_file + ")");
    if (!log_file.empty() && s.cg_widths.empty())
      throw InputError(file + ": entry 'Coarse graining/Widths' must list at least one width");
    scenes::EventLogHeader h;
    coupling::EventLog log;
    if (!log_file.empty())
      try
        {
          log = scenes::read_event_log(log_file, h);
        }
      catch (const std::runtime_error &e)
        {
          throw InputError(file + ": entry 'Event log': " + e.what());
        }
    prm.enter_subsection("Grid");
    const int cells = prm.get_integer("Cells");
    prm.leave_subsection();
    const std::string dir = output_dir.empty() ? prm.get("Output directory") : output_dir;
    if (!log_file.empty() && h.periodic)
      {
        const auto kind = s.cg_kernel;
        for (double w : s.cg_widths)
          if (coupling::Kernel(kind, w).support() > 0.5 * h.height)
            throw InputError(file + ": entry 'Coarse graining/Widths' has " + std::to_string(w) +
                             ", whose kernel reaches beyond half the periodic box (" + std::to_string(0.5 * h.height) +
                             ")");
        if (h.dim < 2)
          throw InputError(file + ": entry 'Event log': a periodic log in dimension 1 cannot be put on a grid");
      }
    if (!log_file.empty() && !h.periodic && s.cg_grid > 0)
      {
        if (h.dim < 2)
          throw InputError(file + ": entry 'Coarse graining/Grid cell size': the log is of a 1D scene, which has "
                                  "its slabs only");
        try
          {
            coupling::check_grid_widths(coupling::walled_grid_geometry(h.dim, h.height, walled_width(h), 0.0, s.cg_grid),
                                        s.cg_kernel, s.cg_widths);
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file + ": " + e.what());
          }
      }
    const double first_time = prm.get_double("First time");
    write_parameters(prm, file, dir);
    Hdf5File out(dir + "/output.h5");
    JsonObject j;
    if (!log_file.empty())
      {
        if (h.periodic)
          {
            if (h.dim == 2)
              coarse_grain_grid<2>(log, h, s, cells, out);
            else
              coarse_grain_grid<3>(log, h, s, cells, out);
          }
        else
          switch (h.dim)
            {
              case 1:
                coarse_grain<1>(log, h, s, out);
                break;
              case 2:
                coarse_grain<2>(log, h, s, out);
                break;
              case 3:
                coarse_grain<3>(log, h, s, out);
                break;
              default:
                throw InputError(file + ": entry 'Event log': dimension " + std::to_string(h.dim) + " in the log");
            }
        j.set("event_log", log_file);
        j.set("dimension", h.dim);
        j.set("periodic", h.periodic);
        j.set("windows", std::int64_t(log.window_count()));
        j.set("flights", std::int64_t(log.flights.size() / log.flight_columns()));
        j.set("collisions", std::int64_t(log.collisions.size() / log.collision_columns()));
        j.set("wall_hits", std::int64_t(log.wall_hits.size() / log.wall_columns()));
      }
    if (!snapshot_dir.empty())
      snapshot_statistics(prm, file, snapshot_dir, first_time, j, out);
    out.close();
    j.set("cg_kernel", coupling::kernel_names.name(s.cg_kernel));
    j.set("cg_widths", s.cg_widths);
    j.set("wall_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    j.write(dir + "/summary.json");
    return dir;
  }
} // namespace granscale::app
