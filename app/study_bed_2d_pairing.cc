// The vibrated bed's pairing in 2D: its particle runs with snapshots, the 2D continuum started from
// their fields at each kernel width, and what the pairing says over its runs; see
// study_bed_2d_parts.h.
#include "app/study_bed_2d_parts.h"

#include "app/input.h"
#include "app/particle_pairing.h"
#include "app/study.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "coupling/compare.h"
#include "scenes/field_output.h"

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

namespace granscale::app::bed_2d_study
{
  std::string pairing_particle_text(const Bed2dStudy &st, int k)
  {
    scenes::WalledSceneSettings s = st.base.particles;
    s.width = st.pairing_bed;
    s.n = int(std::lround(st.base.particles.n / st.base.particles.width * s.width));
    s.seed = st.base.particles.seed + 1000 + std::uint64_t(k);
    s.quiet = true;
    s.snapshot_interval = st.pairing_snapshot_interval;
    s.end_time = st.pairing_start(st.pairing_starts - 1) + st.pairing_duration + st.pairing_window;
    return walled_scene_file(s, st.base.acceleration, st.base.inclination, st.pairing_particle_dir(k));
  }

  /// The pairing per kernel width, over its runs that completed (every start of every particle run; those
  /// that stopped are counted in failed_runs): the parting
  /// times in the hydrodynamic band (mean and standard error over the runs that parted, and how many
  /// did), the rms there at the start and the end, the rolls of both at the end, and the rms against
  /// time since the start (mean and standard error over the runs) for the report.
  void analyse_pairing(const Bed2dStudy &st, JsonObject &summary, Hdf5File &out)
  {
    JsonObject all;
    const std::vector<std::string> fields{"density", "velocity", "temperature"};
    for (std::size_t w = 0; w < st.pairing_widths.size(); ++w)
      {
        JsonObject kw;
        kw.set("kernel_width", st.pairing_widths[w]);
        std::map<std::string, std::vector<double>> values;
        std::map<std::string, std::vector<std::vector<double>>> series;
        std::vector<double> time, rows_y;
        int runs = 0, failed = 0;
        for (int k = 0; k < st.pairing_replicas; ++k)
          for (int start = 0; start < st.pairing_starts; ++start)
            {
              const std::string dir = st.pairing_dir(w, k, start);
              const Summary rs(dir + "/summary.json");
              // a run that stopped (a runaway, the budget) has no parting time: it is counted, not averaged
              if (!rs.tree.get<bool>("completed", false))
                {
                  ++failed;
                  continue;
                }
              ++runs;
              for (const auto &f : fields)
                {
                  values["parting_time_" + f].push_back(rs.optional_number("parting_time_" + f));
                  values["initial_rms_" + f].push_back(rs.optional_number("pairing_initial_rms_" + f + "_hydrodynamic"));
                  values["final_rms_" + f].push_back(rs.optional_number("pairing_final_rms_" + f + "_hydrodynamic"));
                }
              values["final_roll_particles"].push_back(rs.optional_number("pairing_final_roll_amplitude_particles"));
              values["final_roll_continuum"].push_back(rs.optional_number("pairing_final_roll_amplitude_continuum"));
              values["final_failing_fraction"].push_back(
                rs.optional_number("pairing_final_failing_fraction_hydrodynamic"));
              const Hdf5Reader h5(dir + "/output.h5");
              // continuum over particles per row, at the first output after the start and at the last
              {
                const auto tp = h5.read("/pairing/profile_temperature_particles"),
                           tc = h5.read("/pairing/profile_temperature_continuum"),
                           np_ = h5.read("/pairing/profile_density_particles"),
                           nc = h5.read("/pairing/profile_density_continuum"), kn = h5.read("/pairing/knudsen");
                rows_y = h5.read("/pairing/y");
                const std::size_t rows = rows_y.size(), outputs = tp.size() / rows;
                std::vector<double> first(rows), last(rows), dens(rows), hydro(rows);
                for (std::size_t j = 0; j < rows; ++j)
                  {
                    const std::size_t a = std::min<std::size_t>(1, outputs - 1) * rows + j, z = (outputs - 1) * rows + j;
                    first[j] = tc[a] / tp[a];
                    last[j] = tc[z] / tp[z];
                    dens[j] = nc[z] / np_[z];
                    hydro[j] = coupling::in_band(coupling::KnudsenBand::hydrodynamic, kn[z]) ? 1.0 : 0.0;
                  }
                series["temperature_ratio_first"].push_back(first);
                series["temperature_ratio_final"].push_back(last);
                series["density_ratio_final"].push_back(dens);
                series["hydrodynamic_rows_final"].push_back(hydro);
              }
              std::vector<double> t = h5.read("/pairing/time");
              for (double &x : t)
                x -= rs.number("pairing_start_time");
              if (time.empty() || t.size() < time.size())
                time = t;
              for (const auto &f : fields)
                series[f].push_back(h5.read("/pairing/rms_" + f + "_hydrodynamic"));
            }
        kw.set("runs", runs);
        kw.set("failed_runs", failed);
        set_pairing_estimates(kw, values);
        const std::string g = "/pairing/kernel_" + three_digits(int(w));
        out.write(g + "/time", time);
        for (const auto &f : fields)
          {
            std::vector<std::vector<double>> cut;
            for (const auto &x : series[f])
              cut.emplace_back(x.begin(), x.begin() + long(time.size()));
            std::vector<double> mean, error;
            mean_and_error(cut, mean, error);
            out.write(g + "/rms_" + f + "_hydrodynamic", mean);
            out.write(g + "/rms_" + f + "_hydrodynamic_error", error);
          }
        // where the two part: the rows' continuum over particles (the first row is the floor's), and
        // the bulk's mean ratio over the hydrodynamic rows (in every run) above two kernel widths
        out.write(g + "/y", rows_y);
        std::vector<double> hydro_all(rows_y.size(), 1.0);
        for (const auto &h : series["hydrodynamic_rows_final"])
          for (std::size_t j = 0; j < h.size(); ++j)
            hydro_all[j] = std::min(hydro_all[j], h[j]);
        for (const char *q : {"temperature_ratio_first", "temperature_ratio_final", "density_ratio_final"})
          {
            std::vector<double> mean, error;
            mean_and_error(series[q], mean, error);
            out.write(g + "/" + q, mean);
            out.write(g + "/" + q + "_error", error);
            kw.set(std::string("floor_row_") + q, mean.front());
            kw.set(std::string("floor_row_") + q + "_error", error.front());
            double bulk = 0;
            int count = 0;
            for (std::size_t j = 0; j < rows_y.size(); ++j)
              if (hydro_all[j] > 0 && rows_y[j] > 2 * st.pairing_widths[w] && std::isfinite(mean[j]))
                {
                  bulk += mean[j];
                  ++count;
                }
            kw.set(std::string("bulk_") + q, count ? bulk / count : nan);
          }
        out.attribute(g, "kernel_width", st.pairing_widths[w]);
        all.set("kernel_" + three_digits(int(w)), kw);
      }
    JsonObject pairing;
    pairing.set("bed_width", st.pairing_bed);
    pairing.set("replicas", st.pairing_replicas);
    pairing.set("starts", st.pairing_starts);
    pairing.set("duration", st.pairing_duration);
    pairing.set("averaging_window", st.pairing_window);
    pairing.set("per_kernel_width", all);
    summary.set("pairing", pairing);
  }

  /// The pairing's particle runs, then the 2D continuum from each start's fields at each kernel
  /// width (one after the other on all ranks, each a collective solve).
  void run_pairing(const Bed2dStudy &st, const std::string &file)
  {
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    run_replicas(
      "vibrated_bed_2d (pairing)", 1, st.pairing_replicas, [&](int, int k) { return st.pairing_particle_dir(k); },
      [&](int, int k) { return pairing_particle_text(st, k); });
    const Study &b = st.base;
    const int runs = int(st.pairing_widths.size()) * st.pairing_replicas * st.pairing_starts;
    RankProgress progress(runs, 0, 1);
    // the dilute top's shape (docs/models.md, "Paired runs with particles"): the bed's 1D steady profile
    continuum::Steady1dSolution top = continuum::solve_steady_1d(continuum_settings(st, st.pairing_bed_index()).bed);
    if (!top.converged)
      top.y.clear();
    for (std::size_t w = 0; w < st.pairing_widths.size(); ++w)
      for (int k = 0; k < st.pairing_replicas; ++k)
        for (int start = 0; start < st.pairing_starts; ++start)
          on_all_ranks(
            [&] {
              continuum::BedNavierStokesSettings c = continuum_settings(st, st.pairing_bed_index());
              c.start = continuum::BedStart::particles;
              c.flow.box[1] = c.bed.height;
              c.flow.closure = c.bed.closure;
              c.flow.end_time = st.pairing_duration;
              c.flow.output_interval = st.pairing_snapshot_interval;
              c.flow.grid_cells = {{0, 0, 0}};
              c.write_fields = false;
              ParameterHandler prm;
              prm.enter_subsection("Pairing");
              declare_particle_pairing(prm);
              const int index = int(std::lround(st.pairing_start(start) / st.pairing_snapshot_interval));
              prm.set("Snapshot", scenes::snapshot_file(st.pairing_particle_dir(k), index));
              prm.set("Width", format(st.pairing_widths[w]));
              prm.set("Averaging window", format(st.pairing_window));
              PairedScene scene = PairedScene::bed("Two dimensions/Pairing/", b.particles.n / b.particles.width, c.bed.gravity);
              scene.top_y = top.y;
              scene.top_n = top.n;
              scene.top_T = top.T;
              const continuum::SolutionAddition addition = prepare_particle_pairing(prm, EntryCheck{file}, scene, c.flow);
              prm.leave_subsection();
              const std::string dir = st.pairing_dir(w, k, start);
              JsonObject j;
              const double t = seconds([&] {
                try
                  {
                    j = continuum::run_bed_navier_stokes(c, dir, addition);
                  }
                catch (const std::invalid_argument &e)
                  {
                    throw InputError(file + ": " + e.what());
                  }
              });
              if (rank == 0)
                std::cerr << "study vibrated_bed_2d: pairing at kernel width " << format(st.pairing_widths[w])
                          << ", particle run " << k + 1 << ", start " << start + 1 << " done in " << std::fixed
                          << std::setprecision(1) << t << " s (" << std::defaultfloat << j.text("message")
                          << progress.done(t) << ")\n"
                          << std::flush;
              stop_if_interrupted("a pairing run", dir);
            },
            "a pairing run");
  }
} // namespace granscale::app::bed_2d_study
