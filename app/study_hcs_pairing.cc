// The cooling gas's pairing: its particle runs with snapshots, the periodic-box continuum started
// from their fields at each kernel width, and what the pairing says over its runs; see
// study_hcs_parts.h.
#include "app/study_hcs_parts.h"

#include "app/parameter_sections.h"
#include "app/particle_pairing.h"
#include "app/study.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "continuum/periodic_box.h"
#include "scenes/field_output.h"

#include <deal.II/base/mpi.h>

#include <cmath>
#include <iostream>
#include <map>
#include <sstream>

namespace granscale::app::hcs_study
{
  std::string pairing_particle_text(const HcsStudy &st, std::size_t b, int k)
  {
    const Theory th = theory(st, st.pairing_restitution);
    const int n = particles_for(st, st.pairing_boxes[b] * th.critical_size);
    const double unit = pairing_time_unit(st), interval = st.pairing_duration * unit / st.pairing_outputs;
    std::ostringstream o;
    o.precision(17);
    o << "set Scene = homogeneous_cooling\nset Dimension = 2\n"
      << "subsection Particles\n  set Number of particles = " << n << "\n  set Packing fraction = "
      << st.packing_fraction << "\n  set Diameter = " << st.diameter << "\n  set Restitution = "
      << st.pairing_restitution << "\n  set Initial temperature = 1\nend\n"
      << "subsection Run\n  set End time = " << (st.pairing_start + st.pairing_duration) * unit + 0.5 * interval
      << "\n  set Transient = 0\n  set Sample interval = " << interval << "\n  set Snapshot interval = " << interval
      << "\n  set Seed = "
      << st.seed + 1000 + std::uint64_t(k) << "\n  set Quiet = true\nend\n";
    return o.str();
  }

  /// The pairing's particle runs, then the periodic-box continuum from each one's start at each
  /// kernel width (one after the other on all ranks, each a collective solve).
  void run_pairing(const HcsStudy &st)
  {
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    const int boxes = int(st.pairing_boxes.size());
    run_replicas(
      "hcs_instability (pairing)", boxes, st.pairing_replicas,
      [&](int b, int k) { return st.pairing_particle_dir(std::size_t(b), k); },
      [&](int b, int k) { return pairing_particle_text(st, std::size_t(b), k); }, true);
    const double unit = pairing_time_unit(st), interval = st.pairing_duration * unit / st.pairing_outputs;
    const int start_index = int(std::lround(st.pairing_start * unit / interval));
    RankProgress progress(boxes * int(st.pairing_widths.size()) * st.pairing_replicas, 0, 1);
    for (std::size_t b = 0; b < st.pairing_boxes.size(); ++b)
      for (std::size_t w = 0; w < st.pairing_widths.size(); ++w)
        for (int k = 0; k < st.pairing_replicas; ++k)
          on_all_ranks(
            [&] {
              const std::string snapshot = scenes::snapshot_file(st.pairing_particle_dir(b, k), start_index);
              const scenes::Snapshot snap = scenes::read_snapshot(snapshot);
              continuum::PeriodicBoxSettings c;
              c.flow.dimension = 2;
              c.flow.closure.dimension = 2;
              c.flow.closure.kind = continuum::ClosureKind::sonine;
              c.flow.closure.radial_distribution = continuum::RadialDistribution::henderson;
              c.flow.closure.restitution = st.pairing_restitution;
              c.flow.closure.diameter = st.diameter;
              c.packing_fraction = st.packing_fraction;
              c.perturbation = continuum::Perturbation::particles;
              const unsigned cells = unsigned(std::max(8.0, std::ceil(snap.box[0] / st.pairing_widths[w])));
              c.flow.box = {{snap.box[0], snap.box[1], 1.0}};
              c.flow.cells = {{cells, cells, 1}};
              c.flow.end_time = st.pairing_outputs * interval;
              c.flow.output_interval = interval;
              c.write_fields = false;
              ParameterHandler prm;
              prm.enter_subsection("Pairing");
              declare_particle_pairing(prm);
              prm.set("Snapshot", snapshot);
              prm.set("Width", format(st.pairing_widths[w]));
              const continuum::SolutionAddition addition =
                prepare_particle_pairing(prm, EntryCheck{st.file}, PairedScene::periodic("Pairing/"), c.flow);
              prm.leave_subsection();
              const std::string dir = st.pairing_dir(b, w, k);
              make_directories(dir);
              JsonObject j;
              const double t = seconds([&] {
                try
                  {
                    j = continuum::run_periodic_box(c, dir, addition);
                  }
                catch (const std::invalid_argument &e)
                  {
                    throw InputError(st.file + ": " + e.what());
                  }
              });
              if (rank == 0)
                std::cerr << "study hcs_instability: pairing in box " << b + 1 << "/" << boxes << " at kernel width "
                          << format(st.pairing_widths[w]) << ", replica " << k + 1 << " done in " << std::fixed
                          << std::setprecision(1) << t << " s (" << std::defaultfloat << j.text("message")
                          << progress.done(t) << ")\n"
                          << std::flush;
              stop_if_interrupted("a pairing run", dir);
            },
            "a pairing run");
  }

  /// Per paired box and kernel width, over the replicas: the parting times (mean free times at T = 1
  /// since the start; mean and standard error over the replicas that parted, and how many did), the
  /// rms at the start and the end, the continuum's <T> over the particles' at the end, and the rms
  /// against time for the report.
  void analyse_pairing(const HcsStudy &st, JsonObject &summary, Hdf5File &h5)
  {
    const double unit = pairing_time_unit(st);
    const Theory th = theory(st, st.pairing_restitution);
    JsonObject per_box;
    for (std::size_t b = 0; b < st.pairing_boxes.size(); ++b)
      {
        JsonObject box, kernels;
        box.set("box_over_critical_size", st.pairing_boxes[b]);
        double length = nan;
        for (std::size_t w = 0; w < st.pairing_widths.size(); ++w)
          {
            JsonObject kw;
            kw.set("kernel_width", st.pairing_widths[w]);
            std::map<std::string, std::vector<double>> values;
            std::map<std::string, std::vector<std::vector<double>>> series;
            std::vector<double> time;
            int runs = 0, failed = 0;
            for (int k = 0; k < st.pairing_replicas; ++k)
              {
                const std::string dir = st.pairing_dir(b, w, k);
                const Summary rs(dir + "/summary.json");
                if (!rs.tree.get<bool>("completed", false))
                  {
                    ++failed; // a run that stopped has no parting time: counted, not averaged
                    continue;
                  }
                ++runs;
                length = rs.tree.get_child("box").front().second.get_value<double>();
                for (const char *f : {"density", "velocity", "temperature"})
                  {
                    values[std::string("parting_time_") + f].push_back(rs.optional_number(std::string("parting_time_") + f) /
                                                                       unit);
                    values[std::string("initial_rms_") + f].push_back(rs.optional_number(std::string("pairing_initial_rms_") + f));
                    values[std::string("final_rms_") + f].push_back(rs.optional_number(std::string("pairing_final_rms_") + f));
                  }
                values["final_mean_temperature_ratio"].push_back(
                  rs.optional_number("pairing_final_mean_temperature_ratio"));
                const Hdf5Reader in(dir + "/output.h5");
                std::vector<double> t = in.read("/pairing/time");
                const double t0 = rs.number("pairing_start_time");
                for (double &x : t)
                  x = (x - t0) / unit;
                if (time.empty() || t.size() < time.size())
                  time = t;
                for (const char *f : {"density", "velocity", "temperature"})
                  series[f].push_back(in.read(std::string("/pairing/rms_") + f));
              }
            kw.set("replicas", runs);
            kw.set("failed_runs", failed);
            set_pairing_estimates(kw, values);
            const std::string g = "/pairing/box_" + three_digits(int(b)) + "/kernel_" + three_digits(int(w));
            h5.write(g + "/time", time);
            for (const char *f : {"density", "velocity", "temperature"})
              {
                std::vector<double> mean(time.size(), 0.0), error(time.size(), nan);
                const auto &all = series[f];
                for (std::size_t i = 0; i < time.size(); ++i)
                  {
                    std::vector<double> x;
                    for (const auto &run : all)
                      x.push_back(run[i]);
                    const Estimate e = finite_mean_and_error(x);
                    mean[i] = e.mean;
                    error[i] = e.error;
                  }
                h5.write(g + "/rms_" + f, mean);
                h5.write(g + "/rms_" + f + "_error", error);
              }
            h5.attribute(g, "kernel_width", st.pairing_widths[w]);
            h5.attribute(g, "box_over_critical_size", st.pairing_boxes[b]);
            kernels.set("kernel_" + three_digits(int(w)), kw);
          }
        box.set("box_length", length);
        box.set("per_kernel_width", kernels);
        per_box.set("box_" + three_digits(int(b)), box);
      }
    JsonObject pairing;
    pairing.set("restitution", st.pairing_restitution);
    pairing.set("critical_size", th.critical_size);
    pairing.set("time_unit", unit);
    pairing.set("start", st.pairing_start);
    pairing.set("duration", st.pairing_duration);
    pairing.set("replicas", st.pairing_replicas);
    pairing.set("per_box", per_box);
    summary.set("pairing", pairing);
  }
} // namespace granscale::app::hcs_study
