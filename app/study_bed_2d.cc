// The vibrated bed in two dimensions; see study_bed_2d.h.
#include "app/study_bed_2d.h"
#include "app/study_bed_2d_parts.h"

#include "app/input.h"
#include "app/input_continuum.h"
#include "app/parameter_sections.h"
#include "app/particle_pairing.h"
#include "app/study.h"
#include "app/study_common.h"
#include "app/summary_reader.h"
#include "app/study_profiles.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "continuum/bed_navier_stokes.h"
#include "coupling/compare.h"
#include "scenes/field_output.h"
#include "scenes/summary_keys.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <complex>
#include <functional>
#include <iostream>
#include <map>

namespace granscale::app::bed_2d_study
{
  continuum::BedNavierStokesSettings continuum_settings(const Bed2dStudy &st, std::size_t p)
  {
    continuum::BedNavierStokesSettings b;
    b.bed = st.base.closures.front().settings;
    b.flow = st.numerics;
    b.flow.box[0] = st.widths[p];
    b.flow.cells = {{unsigned(std::max(1L, std::lround(st.widths[p] / st.cell_size))), st.vertical_cells, 1}};
    b.flow.grading = b.bed.grading;
    b.flow.end_time = st.end_time;
    b.flow.output_interval = st.output_interval;
    b.amplitude = st.amplitude;
    b.seed = st.base.particles.seed;
    b.write_fields = true;
    return b;
  }

  void mean_and_error(const std::vector<std::vector<double>> &sets, std::vector<double> &mean,
                      std::vector<double> &error)
  {
    const std::size_t n = sets.front().size(), m = sets.size();
    mean.assign(n, 0.0);
    error.assign(n, nan);
    for (const auto &s : sets)
      for (std::size_t i = 0; i < n; ++i)
        mean[i] += s[i] / m;
    if (m < 3)
      return;
    for (std::size_t i = 0; i < n; ++i)
      {
        double var = 0;
        for (const auto &s : sets)
          var += (s[i] - mean[i]) * (s[i] - mean[i]) / (m - 1);
        error[i] = std::sqrt(var / m);
      }
  }
} // namespace granscale::app::bed_2d_study

namespace granscale::app
{
  using namespace study_detail;
  using namespace bed_2d_study;

  namespace
  {
    Bed2dStudy parse(ParameterHandler &prm, const std::string &file, const std::string &output_dir)
    {
      Bed2dStudy st;
      try
        {
          st.base = parse_study(prm, file, output_dir);
        }
      catch (const std::invalid_argument &e)
        {
          throw InputError(file + ": " + e.what());
        }
      const EntryCheck check{file};
      const auto fail = [&](const std::string &entry, const std::string &what) { fail_entry(file, entry, what); };
      prm.enter_subsection("Two dimensions");
      for (const auto &v : split(prm.get("Widths"), ','))
        st.widths.push_back(std::stod(v));
      st.lateral_modes = prm.get_integer("Lateral modes");
      st.lateral_slab = check.positive(prm, "Two dimensions/", "Lateral mode slab");
      st.cell_size = check.positive(prm, "Two dimensions/", "Cell size");
      st.vertical_cells = prm.get_integer("Vertical cells");
      st.amplitude = prm.get_double("Seed amplitude");
      st.end_time = check.positive(prm, "Two dimensions/", "Continuum end time");
      st.output_interval = check.positive(prm, "Two dimensions/", "Continuum output interval");
      parse_flow_numerics(prm, EntryCheck{file, "Two dimensions/"}, st.numerics);
      prm.enter_subsection("Pairing");
      st.pairing_bed = prm.get_double("Bed width");
      for (const auto &v : split(prm.get("Kernel widths"), ','))
        st.pairing_widths.push_back(std::stod(v));
      st.pairing_replicas = prm.get_integer("Replicas");
      st.pairing_starts = prm.get_integer("Starts");
      st.pairing_duration = check.positive(prm, "Two dimensions/Pairing/", "Duration");
      st.pairing_window = prm.get_double("Averaging window");
      st.pairing_snapshot_interval = check.positive(prm, "Two dimensions/Pairing/", "Snapshot interval");
      prm.leave_subsection();
      prm.leave_subsection();
      if (st.pairing_bed > 0)
        {
          if (std::find(st.widths.begin(), st.widths.end(), st.pairing_bed) == st.widths.end())
            fail("Two dimensions/Pairing/Bed width", "is " + format(st.pairing_bed) +
                                                       ", which is none of Two dimensions/Widths (0: no pairing)");
          if (st.pairing_widths.empty())
            fail("Two dimensions/Pairing/Kernel widths", "is empty");
          for (double w : st.pairing_widths)
            if (!(w > 0))
              fail("Two dimensions/Pairing/Kernel widths", "must be positive");
          const double ratio = st.pairing_duration / st.pairing_snapshot_interval;
          if (std::abs(ratio - std::lround(ratio)) > 1e-9 * ratio || ratio > 1e5)
            fail("Two dimensions/Pairing/Duration", "must be a whole multiple (at most 1e5) of the snapshot interval");
        }
      if (st.widths.empty())
        fail("Two dimensions/Widths", "is empty");
      const double mass = st.base.particles.n / st.base.particles.width;
      for (double w : st.widths)
        {
          const double n = mass * w;
          if (!(w >= 3 * st.base.particles.diameter) || std::abs(n - std::lround(n)) > 1e-9 * n)
            fail("Two dimensions/Widths", "has " + format(w) + "; each must be at least 3 diameters and hold a whole "
                                          "number of particles at Physics/Mass per width (" + format(mass) + ")");
        }
      if (!(st.end_time / st.output_interval <= 1e5))
        fail("Two dimensions/Continuum output interval", "gives more than 1e5 outputs");
      if (st.base.channel)
        fail("Study", "vibrated_bed_2d is a bed study");
      return st;
    }

    /// The particle scene of width p, replica k: the profile study's scene at that width, with the
    /// lateral modes recorded.
    std::string particle_text(const Bed2dStudy &st, std::size_t p, int k)
    {
      scenes::WalledSceneSettings s = st.base.particles;
      s.width = st.widths[p];
      s.n = int(std::lround(st.base.particles.n / st.base.particles.width * s.width));
      s.seed = st.base.particles.seed + std::uint64_t(k);
      s.quiet = true;
      s.lateral_modes = st.lateral_modes;
      s.lateral_slab = st.lateral_slab;
      return walled_scene_file(s, st.base.acceleration, st.base.inclination, st.replica_dir(p, k));
    }

    /// The continuum's roll amplitude per particle slab (rows) and mode (columns), as the particles
    /// measure it: A_m = sqrt(2) |<n u_y e^(-i k_m x)>_x| / (<n>_x sqrt(<n (T + u_y^2)>_x / <n>_x)), the
    /// grid rows in each slab pooled; `offset` is the particle coordinate of the continuum's y = 0.
    std::vector<double> continuum_rolls(const Hdf5Reader &h5, int modes, double slab, int slabs, double offset)
    {
      const auto cells = h5.read("/fields/cells"), box = h5.read("/fields/box");
      const auto n = h5.read("/fields/density"), u = h5.read("/fields/velocity"),
                 T = h5.read("/fields/temperature");
      const std::size_t cx = std::size_t(cells[0]), cy = std::size_t(cells[1]), per = cx * cy;
      const std::size_t last = n.size() / per - 1;
      std::vector<std::complex<double>> c(std::size_t(slabs) * modes, 0.0);
      std::vector<double> mass(slabs, 0.0), energy(slabs, 0.0);
      for (std::size_t j = 0; j < cy; ++j)
        {
          const double y = offset + (j + 0.5) * box[1] / cy;
          const int s = std::clamp(int(y / slab), 0, slabs - 1);
          for (std::size_t i = 0; i < cx; ++i)
            {
              const std::size_t q = last * per + j * cx + i;
              const double nn = n[q], uy = u[2 * q + 1], x = (i + 0.5) * box[0] / cx;
              mass[s] += nn;
              energy[s] += nn * (T[q] + uy * uy);
              for (int m = 0; m < modes; ++m)
                c[std::size_t(s) * modes + m] += nn * uy * std::polar(1.0, -2 * M_PI * (m + 1) * x / box[0]);
            }
        }
      std::vector<double> a(c.size(), 0.0);
      for (int s = 0; s < slabs; ++s)
        if (mass[s] > 0)
          for (int m = 0; m < modes; ++m)
            a[std::size_t(s) * modes + m] =
              std::sqrt(2.0) * std::abs(c[std::size_t(s) * modes + m]) / (mass[s] * std::sqrt(energy[s] / mass[s]));
      return a;
    }

    void analyse(const Bed2dStudy &st)
    {
      const Study &b = st.base;
      JsonObject summary, per_width;
      summary.set("study", "vibrated_bed_2d");
      summary.set("restitution", b.particles.restitution);
      summary.set("mass_per_width", b.particles.n / b.particles.width);
      summary.set("height", b.particles.height);
      summary.set("replicas", b.replicas);
      summary.set("widths", st.widths);
      summary.set("lateral_modes", st.lateral_modes);
      summary.set("lateral_mode_slab", st.lateral_slab);
      summary.set("comparison_width", b.comparison_width);
      summary.set("closure", b.closures.front().name);
      Hdf5File out(b.dir + "/study.h5");
      const auto &widths = b.particles.cg_widths;
      const std::size_t wi = std::find(widths.begin(), widths.end(), b.comparison_width) - widths.begin();
      const std::string cg = "/coarse_grained/w" + std::to_string(wi) + "/";
      const double offset = b.pairing.y_floor, sigma = b.particles.diameter;
      for (std::size_t p = 0; p < st.widths.size(); ++p)
        {
          JsonObject w;
          w.set("width", st.widths[p]);
          // the particles: lateral modes and the laterally averaged profiles, over replicas
          std::vector<std::vector<double>> amplitudes, densities, temperatures, correlations;
          std::vector<std::vector<double>> correlation_times;
          std::vector<double> slab_y, profile_y, rolls_particles;
          double seconds_particles = 0;
          for (int k = 0; k < b.replicas; ++k)
            {
              const std::string dir = st.replica_dir(p, k);
              const Summary rep(dir + "/summary.json");
              seconds_particles += rep.number(scenes::keys::wall_seconds);
              rolls_particles.push_back(rep.number(scenes::keys::lateral_roll_amplitude));
              const Hdf5Reader h5(dir + "/output.h5");
              amplitudes.push_back(h5.read("/lateral_modes/amplitude"));
              correlations.push_back(h5.read("/lateral_modes/correlation"));
              correlation_times.push_back({rep.number(scenes::keys::lateral_roll_correlation_time)});
              densities.push_back(h5.read(cg + "density"));
              temperatures.push_back(h5.read(cg + "temperature"));
              if (k == 0)
                {
                  slab_y = h5.read("/lateral_modes/y");
                  profile_y = h5.read(cg + "y");
                }
            }
          std::vector<double> a, a_err, n_p, n_err, T_p, T_err, corr, corr_err, tc, tc_err;
          mean_and_error(amplitudes, a, a_err);
          mean_and_error(correlations, corr, corr_err);
          mean_and_error(correlation_times, tc, tc_err);
          mean_and_error(densities, n_p, n_err);
          mean_and_error(temperatures, T_p, T_err);
          const int slabs = int(slab_y.size()), modes = st.lateral_modes;
          // the continuum: its summary, rolls on the particles' slabs and lateral profiles
          const std::string cdir = st.width_dir(p) + "/continuum";
          const Summary cs(cdir + "/summary.json");
          const Hdf5Reader ch5(cdir + "/output.h5");
          const std::vector<double> a_c = continuum_rolls(ch5, modes, st.lateral_slab, slabs, offset);
          std::vector<double> cy = ch5.read("/profiles/position");
          for (double &y : cy)
            y += offset;
          const auto n_c = coupling::interpolate(cy, ch5.read("/profiles/density"), profile_y),
                     T_c = coupling::interpolate(cy, ch5.read("/profiles/temperature"), profile_y),
                     n_1 = coupling::interpolate(cy, ch5.read("/profiles/density_1d"), profile_y),
                     T_1 = coupling::interpolate(cy, ch5.read("/profiles/temperature_1d"), profile_y);
          // the rolls where the particles' slabs hold at least a tenth of the fullest one's particles
          // (as lateral_mode_profile): the largest amplitude of either side, its mode and height
          const auto counted = [&](int s) {
            const double nmax = *std::max_element(n_p.begin(), n_p.end());
            const double y = slab_y[s];
            const std::size_t i = std::min(profile_y.size() - 1,
                                           std::size_t(std::lower_bound(profile_y.begin(), profile_y.end(), y) -
                                                       profile_y.begin()));
            return n_p[i] >= 0.1 * nmax;
          };
          int best_s = 0, best_m = 0, best_cs = 0, best_cm = 0;
          for (int s = 0; s < slabs; ++s)
            for (int m = 0; m < modes; ++m)
              if (counted(s))
                {
                  if (a[s * modes + m] > a[best_s * modes + best_m])
                    best_s = s, best_m = m;
                  if (a_c[s * modes + m] > a_c[best_cs * modes + best_cm])
                    best_cs = s, best_cm = m;
                }
          w.set("particle_roll_amplitude", a[best_s * modes + best_m]);
          w.set("particle_roll_amplitude_error", a_err[best_s * modes + best_m]);
          w.set("particle_roll_mode", best_m + 1);
          w.set("particle_roll_height", slab_y[best_s]);
          w.set("particle_roll_wavelength", st.widths[p] / (best_m + 1));
          // how long the particles' roll mode lives: its time correlation over the whole bed
          w.set("particle_roll_correlation_time", tc[0]);
          w.set("particle_roll_correlation_time_error", tc_err[0]);
          w.set("continuum_roll_amplitude", a_c[best_cs * modes + best_cm]);
          w.set("continuum_roll_mode", best_cm + 1);
          w.set("continuum_roll_height", slab_y[best_cs]);
          w.set("continuum_roll_wavelength", st.widths[p] / (best_cm + 1));
          w.set("continuum_at_particle_roll", a_c[best_s * modes + best_m]);
          {
            const double e = a_err[best_s * modes + best_m];
            w.set("roll_z", std::isfinite(e) && e > 0 ? (a_c[best_s * modes + best_m] - a[best_s * modes + best_m]) / e
                                                       : nan);
          }
          // profiles: rms relative differences over the points above the minimum solid fraction, all
          // and per Knudsen band of the particle data (coupling/compare.h)
          const double area = M_PI * 0.25 * sigma * sigma;
          const std::vector<double> knudsen = coupling::knudsen_number(2, sigma, profile_y, n_p, T_p);
          const auto rms = [&](const char *band_name, const std::function<bool(double)> &in) {
            double d2n = 0, d2T = 0, d1n = 0, d1T = 0;
            int points = 0;
            for (std::size_t i = 0; i < profile_y.size(); ++i)
              if (n_p[i] * area >= b.minimum_solid_fraction && profile_y[i] >= cy.front() &&
                  profile_y[i] <= cy.back() && T_p[i] > 0 && std::isfinite(n_c[i] + T_c[i] + n_1[i] + T_1[i]) &&
                  in(knudsen[i]))
                {
                  d2n += std::pow(n_c[i] / n_p[i] - 1.0, 2);
                  d2T += std::pow(T_c[i] / T_p[i] - 1.0, 2);
                  d1n += std::pow(n_1[i] / n_p[i] - 1.0, 2);
                  d1T += std::pow(T_1[i] / T_p[i] - 1.0, 2);
                  ++points;
                }
            JsonObject r;
            r.set("points", points);
            r.set("rms_n_2d", points ? std::sqrt(d2n / points) : nan);
            r.set("rms_T_2d", points ? std::sqrt(d2T / points) : nan);
            r.set("rms_n_1d", points ? std::sqrt(d1n / points) : nan);
            r.set("rms_T_1d", points ? std::sqrt(d1T / points) : nan);
            w.set(std::string("profiles_") + band_name, r);
          };
          rms("all", [](double) { return true; });
          for (const auto band : coupling::knudsen_bands)
            rms(coupling::name(band), [band](double kn) { return coupling::in_band(band, kn); });
          const std::string message = cs.word("message");
          w.set("continuum_completed", message == "completed");
          w.set("continuum_message", message);
          w.set("continuum_final_time", cs.number("final_time"));
          w.set("continuum_roll_growth_rate", cs.optional_number("roll_growth_rate"));
          w.set("continuum_wall_seconds", cs.number("wall_seconds"));
          w.set("particle_wall_seconds", seconds_particles);
          per_width.set("w_" + three_digits(int(p)), w);
          const std::string g = "/width_" + three_digits(int(p));
          out.write(g + "/slab_y", slab_y);
          out.write(g + "/particle_rolls", a, slabs, modes);
          out.write(g + "/particle_rolls_error", a_err, slabs, modes);
          out.write(g + "/continuum_rolls", a_c, slabs, modes);
          out.write(g + "/y", profile_y);
          out.write(g + "/particle_density", n_p);
          out.write(g + "/particle_density_error", n_err);
          out.write(g + "/particle_temperature", T_p);
          out.write(g + "/particle_temperature_error", T_err);
          out.write(g + "/continuum_2d_density", n_c);
          out.write(g + "/continuum_2d_temperature", T_c);
          out.write(g + "/continuum_1d_density", n_1);
          out.write(g + "/continuum_1d_temperature", T_1);
          out.write(g + "/particle_knudsen", knudsen);
          out.write(g + "/particle_correlation", corr, corr.size() / modes, modes);
          out.write(g + "/particle_correlation_error", corr_err, corr.size() / modes, modes);
          out.attribute(g, "width", st.widths[p]);
        }
      summary.set("per_width", per_width);
      if (st.pairing_bed > 0)
        analyse_pairing(st, summary, out);
      out.attribute("/", "study", std::string("vibrated_bed_2d"));
      out.attribute("/", "description",
                    "per width: the roll amplitude per particle slab (rows) and lateral mode (columns), particles "
                    "(mean and standard error over replicas) and the 2D continuum's last output; the laterally "
                    "averaged profiles of particles (at the comparison width), 2D and 1D continuum, in particle "
                    "coordinates");
      out.close();
      summary.write(b.dir + "/summary.json");
    }
  } // namespace

  void declare_bed_2d_section(ParameterHandler &prm)
  {
    prm.enter_subsection("Two dimensions");
    prm.declare_entry("Widths", "25, 50, 100", Patterns::List(Patterns::Double(0), 1),
                      "Bed widths, each with its particle replicas (N = Mass per width x width) and its 2D "
                      "continuum run; Particles/Width is not used.");
    prm.declare_entry("Lateral modes", "4", Patterns::Integer(1, 256),
                      "Lateral Fourier modes m = 1..this of the rolls, particles and continuum alike.");
    prm.declare_entry("Lateral mode slab", "2", Patterns::Double(0), "Height of the slabs of the rolls (> 0).");
    prm.declare_entry("Cell size", "3.125", Patterns::Double(0),
                      "Lateral size of the 2D continuum's cells: Width / this cells across (rounded).");
    prm.declare_entry("Vertical cells", "32", Patterns::Integer(2, 100000),
                      "Cells of the 2D continuum up the height (graded as Continuum/Numerics/Grading).");
    prm.declare_entry("Seed amplitude", "0.01", Patterns::Double(0),
                      "rms of the 2D continuum's seeded velocities over sqrt(T) (docs/models.md).");
    prm.declare_entry("Continuum end time", "2000", Patterns::Double(0), "End time of the 2D continuum runs.");
    prm.declare_entry("Continuum output interval", "50", Patterns::Double(0), "Their output interval.");
    declare_flow_numerics(prm);
    prm.enter_subsection("Pairing");
    prm.declare_entry("Bed width", "0", Patterns::Double(0),
                      "The bed (one of Widths) whose 2D continuum is started from the particles' fields and paired "
                      "with them (docs/models.md, \"Paired runs with particles\"); 0: no pairing.");
    prm.declare_entry("Kernel widths", "2, 4, 8", Patterns::List(Patterns::Double(0), 0),
                      "Kernel widths w of the pairing (Gaussian), each paired from every start.");
    prm.declare_entry("Replicas", "2", Patterns::Integer(1, 1000),
                      "Particle runs of the paired bed (with snapshots), each giving Starts starts.");
    prm.declare_entry("Starts", "3", Patterns::Integer(1, 1000),
                      "Start times per particle run: after the transient and an averaging window, a Duration apart.");
    prm.declare_entry("Duration", "50", Patterns::Double(0), "How long each paired continuum runs (> 0).");
    prm.declare_entry("Averaging window", "8", Patterns::Double(0),
                      "The particles' fields are the mean over their snapshots within half this of each time.");
    prm.declare_entry("Snapshot interval", "2", Patterns::Double(0),
                      "Between the particles' snapshots, and the continuum's outputs (> 0).");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  namespace
  {
    /// One line per width: the rolls of particles and continuum, and the laterally averaged profiles'
    /// rms difference in the hydrodynamic band, 2D continuum against the 1D solution.
    void print_bed_2d_verdicts(const std::string &dir, std::ostream &out)
    {
      const Summary summary(dir + "/summary.json");
      for (const Summary &w : summary.children("per_width"))
        {
          const auto d = [&](const std::string &key) { return w.number(key); };
          out << printf_string("verdict width %g: roll %.3g +- %.2g (mode %g) in the particles, %.3g (mode %g) in the 2D "
                        "continuum (%s); hydrodynamic band n / T rms %.1f / %.1f %% (2D) against %.1f / %.1f %% (1D)\n",
                        d("width"), d("particle_roll_amplitude"), d("particle_roll_amplitude_error"),
                        d("particle_roll_mode"), d("continuum_roll_amplitude"), d("continuum_roll_mode"),
                        w.word("continuum_message").c_str(), 100 * d("profiles_hydrodynamic.rms_n_2d"),
                        100 * d("profiles_hydrodynamic.rms_T_2d"), 100 * d("profiles_hydrodynamic.rms_n_1d"),
                        100 * d("profiles_hydrodynamic.rms_T_1d"));
        }
      if (!summary.has("pairing"))
        return;
      for (const Summary &w : summary.children("pairing.per_kernel_width"))
        {
          const auto d = [&](const std::string &key) { return w.number(key); };
          out << printf_string("verdict pairing w = %g: in the hydrodynamic band the continuum parts from the particles after "
                        "%.3g +- %.2g (n, %g of %g runs), %.3g +- %.2g (u, %g), %.3g +- %.2g (T, %g); rms at the "
                        "start n / u / T %.2g / %.2g / %.2g; T continuum / particles at the floor row %.3g after "
                        "one output, %.3g at the end, in the bulk %.3g; %g runs stopped\n",
                        d("kernel_width"), d("parting_time_density"), d("parting_time_density_error"),
                        d("parting_time_density_runs"), d("runs"), d("parting_time_velocity"),
                        d("parting_time_velocity_error"), d("parting_time_velocity_runs"),
                        d("parting_time_temperature"), d("parting_time_temperature_error"),
                        d("parting_time_temperature_runs"), d("initial_rms_density"), d("initial_rms_velocity"),
                        d("initial_rms_temperature"), d("floor_row_temperature_ratio_first"),
                        d("floor_row_temperature_ratio_final"), d("bulk_temperature_ratio_final"), d("failed_runs"));
        }
    }
  } // namespace

  std::string run_bed_2d_study(ParameterHandler &prm, const std::string &file, const std::string &output_dir,
                               bool report, bool check)
  {
    const Bed2dStudy st = parse(prm, file, output_dir);
    if (check)
      {
        check_scene_texts(int(st.widths.size()), [&](int p) { return particle_text(st, std::size_t(p), 0); });
        if (st.pairing_bed > 0)
          check_scene_texts(1, [&](int) { return pairing_particle_text(st, 0); });
        return st.base.dir;
      }
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    if (rank == 0)
      write_parameters(prm, file, st.base.dir);
    run_replicas("vibrated_bed_2d", int(st.widths.size()), st.base.replicas,
                 [&](int p, int k) { return st.replica_dir(std::size_t(p), k); },
                 [&](int p, int k) { return particle_text(st, std::size_t(p), k); });
    // the 2D continuum runs, one after the other on all ranks (each a collective solve)
    for (std::size_t p = 0; p < st.widths.size(); ++p)
      on_all_ranks(
        [&] {
          const std::string dir = st.width_dir(p) + "/continuum";
          JsonObject j;
          const double t = seconds([&] {
            try
              {
                j = continuum::run_bed_navier_stokes(continuum_settings(st, p), dir);
              }
            catch (const std::invalid_argument &e)
              {
                throw InputError(file + ": " + e.what());
              }
          });
          if (rank == 0)
            std::cerr << "study vibrated_bed_2d: continuum at width " << format(st.widths[p]) << " done in "
                      << std::fixed << std::setprecision(1) << t << " s (" << std::defaultfloat
                      << j.text("message") << ")\n"
                      << std::flush;
          stop_if_interrupted("the continuum at width " + format(st.widths[p]), dir);
        },
        "a 2D continuum run");
    if (st.pairing_bed > 0)
      run_pairing(st, file);
    finish_study(st.base.dir, "the vibrated_bed_2d analysis", report, [&] { analyse(st); }, print_bed_2d_verdicts);
    return st.base.dir;
  }
} // namespace granscale::app
