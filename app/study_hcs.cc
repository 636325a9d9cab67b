// The cooling gas's instability study; see study_hcs.h.
#include "app/study_hcs.h"
#include "app/study_hcs_parts.h"

#include "app/parameter_sections.h"
#include "app/particle_pairing.h"
#include "app/prm_text.h"
#include "app/study.h"
#include "app/study_common.h"
#include "app/summary_reader.h"
#include "app/study_sweep.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/kinetic_theory.h"
#include "continuum/hcs_dispersion.h"
#include "continuum/periodic_box.h"
#include "coupling/mode_rates.h"
#include "scenes/field_output.h"
#include "scenes/summary_keys.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>

namespace granscale::app::hcs_study
{
  Theory theory(const HcsStudy &st, double restitution)
  {
    continuum::ClosureSettings c;
    c.dimension = st.dimension;
    c.kind = st.dimension == 2 ? continuum::ClosureKind::sonine : continuum::ClosureKind::jenkins_richman;
    c.radial_distribution = st.dimension == 2 ? continuum::RadialDistribution::henderson
                                              : continuum::RadialDistribution::carnahan_starling;
    c.restitution = restitution;
    c.diameter = st.diameter;
    Theory t;
    const double n = st.packing_fraction / kinetic_theory::particle_volume(st.dimension, st.diameter);
    t.hcs = continuum::hcs_coefficients(c, n);
    t.critical_size = 2 * M_PI / continuum::hcs_shear_critical_wavenumber(t.hcs);
    const double kh = continuum::hcs_longitudinal_critical_wavenumber(t.hcs);
    t.heat_critical_size = kh > 0 ? 2 * M_PI / kh : std::numeric_limits<double>::quiet_NaN();
    t.collision_rate = kinetic_theory::collision_frequency(st.dimension, n, st.packing_fraction, 1.0, st.diameter);
    return t;
  }

  int particles_for(const HcsStudy &st, double size)
  {
    const double n = st.packing_fraction / kinetic_theory::particle_volume(st.dimension, st.diameter);
    return std::max(16, int(std::lround(n * std::pow(size, st.dimension))));
  }

  double pairing_time_unit(const HcsStudy &st) { return 1.0 / theory(st, st.pairing_restitution).collision_rate; }
} // namespace granscale::app::hcs_study

namespace granscale::app
{
  using namespace study_detail;
  using namespace hcs_study;

  namespace
  {
    HcsStudy parse(ParameterHandler &prm, const std::string &file, const std::string &output_dir)
    {
      HcsStudy st;
      st.file = file;
      st.dir = output_dir.empty() ? prm.get("Output directory") : output_dir;
      const auto fail = [&](const std::string &entry, const std::string &what) { fail_entry(file, entry, what); };
      prm.enter_subsection("Particles");
      st.dimension = prm.get_integer("Dimension");
      st.packing_fraction = prm.get_double("Packing fraction");
      st.diameter = prm.get_double("Diameter");
      for (const auto &v : split(prm.get("Restitutions"), ','))
        st.restitutions.push_back(std::stod(v));
      prm.leave_subsection();
      prm.enter_subsection("Runs");
      for (const auto &v : split(prm.get("Box sizes"), ','))
        st.box_sizes.push_back(std::stod(v));
      st.scaled_duration = prm.get_double("Scaled duration");
      st.replicas = prm.get_integer("Replicas");
      st.seed = static_cast<std::uint64_t>(prm.get_integer("Seed"));
      for (const auto &o : split(prm.get("Overrides"), ';'))
        {
          const auto eq = o.find('=');
          if (eq == std::string::npos || dealii::Utilities::trim(o.substr(0, eq)).empty())
            fail("Runs/Overrides", "has '" + o + "'; each item must read Section/Entry = value");
          st.overrides_text += prm_setting(dealii::Utilities::trim(o.substr(0, eq)), dealii::Utilities::trim(o.substr(eq + 1)));
        }
      prm.leave_subsection();
      prm.enter_subsection("Pairing");
      st.pairing_restitution = prm.get_double("Restitution");
      for (const auto &v : split(prm.get("Box sizes"), ','))
        st.pairing_boxes.push_back(std::stod(v));
      for (const auto &v : split(prm.get("Kernel widths"), ','))
        st.pairing_widths.push_back(std::stod(v));
      st.pairing_replicas = prm.get_integer("Replicas");
      st.pairing_start = prm.get_double("Start");
      st.pairing_duration = prm.get_double("Duration");
      st.pairing_outputs = prm.get_integer("Outputs");
      prm.leave_subsection();
      prm.enter_subsection("Analysis");
      st.lag = prm.get_double("Lag");
      st.samples_per_lag = prm.get_integer("Samples per lag");
      st.threshold = prm.get_double("Threshold");
      prm.leave_subsection();
      if (!(st.packing_fraction > 0) ||
          !(st.packing_fraction < (st.dimension == 2 ? 0.8 : 0.6)))
        fail("Particles/Packing fraction", "must lie in (0, " + std::string(st.dimension == 2 ? "0.8" : "0.6") + ")");
      if (!(st.diameter > 0))
        fail("Particles/Diameter", "must be positive");
      if (st.restitutions.empty())
        fail("Particles/Restitutions", "is empty");
      for (double r : st.restitutions)
        if (!(r > 0 && r < 1))
          fail("Particles/Restitutions", "has " + format(r) + "; each must lie in (0, 1): the elastic gas does not cool");
      if (st.box_sizes.size() < 2)
        fail("Runs/Box sizes", "needs at least two sizes (the critical size is interpolated between boxes)");
      for (double b : st.box_sizes)
        if (!(b > 0) || !(b <= 20))
          fail("Runs/Box sizes", "has " + format(b) + "; each must lie in (0, 20] (units of the predicted critical size)");
      if (!(st.scaled_duration > 0) || !(st.scaled_duration <= 20))
        fail("Runs/Scaled duration", "must lie in (0, 20]");
      if (!(st.lag > 0))
        fail("Analysis/Lag", "must be positive");
      if (!(st.threshold > 0))
        fail("Analysis/Threshold", "must be positive");
      if (st.pairing_restitution != 0)
        {
          if (!(st.pairing_restitution > 0 && st.pairing_restitution < 1))
            fail("Pairing/Restitution", "must lie in (0, 1), or be 0 for no pairing");
          if (st.dimension != 2)
            fail("Pairing/Restitution", "pairs disks only (Particles/Dimension = 2): the periodic box's Sonine closure");
          if (st.pairing_boxes.empty() || st.pairing_widths.empty())
            fail(st.pairing_boxes.empty() ? "Pairing/Box sizes" : "Pairing/Kernel widths", "is empty");
          for (double b : st.pairing_boxes)
            if (!(b > 0) || !(b <= 4))
              fail("Pairing/Box sizes", "has " + format(b) + "; each must lie in (0, 4] (units of the critical size)");
          for (double w : st.pairing_widths)
            if (!(w > 0))
              fail("Pairing/Kernel widths", "must be positive");
          if (!(st.pairing_start >= 0))
            fail("Pairing/Start", "must not be negative");
          if (!(st.pairing_duration > 0))
            fail("Pairing/Duration", "must be positive");
        }
      for (double r : st.restitutions)
        for (double b : st.box_sizes)
          {
            const int n = particles_for(st, b * theory(st, r).critical_size);
            if (n > 2000000)
              fail("Runs/Box sizes", "asks for " + std::to_string(n) + " particles at r = " + format(r) +
                                       " (more than 2e6)");
          }
      return st;
    }

    /// The scene file of point p = (restitution i, box j), replica k: a cooling run from T = 1 to
    /// zeta* tau = Scaled duration, sampled `Samples per lag` times per lag at the start.
    std::string input_text(const HcsStudy &st, int p, int k)
    {
      const int i = p / int(st.box_sizes.size()), j = p % int(st.box_sizes.size());
      const double r = st.restitutions[i];
      const Theory th = theory(st, r);
      const int n = particles_for(st, st.box_sizes[j] * th.critical_size);
      const double zeta = th.hcs.cooling_rate;
      const double end = 2.0 * (std::exp(0.5 * st.scaled_duration) - 1.0) / zeta;
      const double lag_tau = st.lag / th.collision_rate;
      std::ostringstream o;
      o.precision(17);
      o << "set Scene = homogeneous_cooling\nset Dimension = " << st.dimension << "\n"
        << "subsection Particles\n  set Number of particles = " << n << "\n  set Packing fraction = "
        << st.packing_fraction << "\n  set Diameter = " << st.diameter << "\n  set Restitution = " << r
        << "\n  set Initial temperature = 1\nend\n"
        << "subsection Run\n  set End time = " << end << "\n  set Transient = 0\n  set Sample interval = "
        << lag_tau / st.samples_per_lag << "\n  set Seed = " << st.seed + std::uint64_t(k)
        << "\n  set Quiet = true\nend\nsubsection Statistics\n  set Fourier modes = true\nend\n";
      std::string text = o.str();
      if (!st.overrides_text.empty())
        text += override_marker() + "\n# granscale study: overrides of every run\n" + st.overrides_text;
      return text;
    }



    /// Weighted least squares rate = a - b k^2 over the boxes with a finite rate and a positive
    /// error (weights 1 / error^2), and the critical size 2 pi / sqrt(a / b) it implies with its
    /// propagated error; NaN where fewer than two boxes or no positive a / b.
    struct RateFit
    {
      int used = 0;
      double a = std::numeric_limits<double>::quiet_NaN(), b = a, a_error = a, b_error = a, size = a, size_error = a;
    };

    RateFit fit_rate(const std::vector<double> &k2, const std::vector<double> &rate, const std::vector<double> &error)
    {
      double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
      RateFit f;
      for (std::size_t j = 0; j < k2.size(); ++j)
        if (std::isfinite(rate[j]) && error[j] > 0)
          {
            const double w = 1.0 / (error[j] * error[j]);
            sw += w;
            sx += w * k2[j];
            sy += w * rate[j];
            sxx += w * k2[j] * k2[j];
            sxy += w * k2[j] * rate[j];
            ++f.used;
          }
      if (f.used < 2)
        return f;
      const double det = sw * sxx - sx * sx;
      const double slope = (sw * sxy - sx * sy) / det, intercept = (sxx * sy - sx * sxy) / det;
      const double va = sxx / det, vb = sw / det, cab = sx / det; // cov(intercept, -slope) = sx/det
      f.a = intercept;
      f.b = -slope;
      f.a_error = std::sqrt(va);
      f.b_error = std::sqrt(vb);
      const double kc2 = f.a / f.b;
      const double var_kc2 = va / (f.b * f.b) + f.a * f.a * vb / std::pow(f.b, 4) - 2.0 * f.a * cab / std::pow(f.b, 3);
      if (kc2 > 0)
        {
          f.size = 2 * M_PI / std::sqrt(kc2);
          if (var_kc2 >= 0)
            f.size_error = M_PI * std::pow(kc2, -1.5) * std::sqrt(var_kc2);
        }
      return f;
    }

    void analyse(const HcsStudy &st)
    {
      JsonObject summary, per_restitution, points;
      summary.set("study", "hcs_instability");
      summary.set("dimension", st.dimension);
      summary.set("packing_fraction", st.packing_fraction);
      summary.set("replicas", st.replicas);
      summary.set("threshold", st.threshold);
      summary.set("closure", st.dimension == 2 ? "sonine" : "jenkins_richman");
      Hdf5File h5(st.dir + "/study.h5");
      double cpu = 0;
      int agree = 0, compared = 0;
      for (std::size_t i = 0; i < st.restitutions.size(); ++i)
        {
          const double r = st.restitutions[i];
          const Theory th = theory(st, r);
          const double lag_tau = st.lag / th.collision_rate;
          std::vector<double> k2, rate, rate_error, predicted, sizes, particles;
          std::vector<double> heat_rate, heat_rate_error, heat_predicted;
          for (std::size_t j = 0; j < st.box_sizes.size(); ++j)
            {
              const int p = int(i * st.box_sizes.size() + j);
              std::vector<double> rates, heat_rates;
              // the box as run (its side follows from the whole number of particles)
              const double box = Summary(st.replica_dir(p, 0) + "/summary.json").number(scenes::keys::box_length);
              int n = 0;
              // the heat mode: the longitudinal block's largest rate, where it is real (in smaller boxes
              // it is one of an oscillating pair), read from the particles through its left eigenvector
              const double k_box = 2 * M_PI / box;
              const auto longitudinal = continuum::hcs_longitudinal_rates(th.hcs, k_box);
              const bool heat_real = longitudinal[0].imag() == 0.0;
              const double heat_theory = heat_real ? longitudinal[0].real() : nan;
              const std::array<double, 3> left = heat_real ? continuum::hcs_longitudinal_left_mode(th.hcs, k_box, heat_theory)
                                                           : std::array<double, 3>{};
              for (int k = 0; k < st.replicas; ++k)
                {
                  const std::string d = st.replica_dir(p, k);
                  const Summary s(d + "/summary.json");
                  cpu += s.number(scenes::keys::wall_seconds);
                  n = int(s.number(scenes::keys::particles));
                  Hdf5Reader in(d + "/output.h5");
                  const std::vector<double> time = in.read("/timeseries/time"), T = in.read("/timeseries/temperature"),
                                            rows = in.read("/timeseries/fourier_modes");
                  const coupling::ShearModes m = coupling::shear_modes(time, T, rows, st.dimension, n);
                  rates.push_back(coupling::pooled_rate(m.tau, m.series, lag_tau));
                  if (heat_real)
                    {
                      const coupling::LongitudinalModes l = coupling::longitudinal_modes(time, T, rows, st.dimension, n);
                      heat_rates.push_back(coupling::pooled_rate(l.tau, coupling::projected_modes(l, left), lag_tau));
                    }
                }
              const Estimate e = finite_mean_and_error(rates);
              const Estimate h = heat_real ? finite_mean_and_error(heat_rates) : Estimate{nan, nan};
              heat_rate.push_back(h.mean);
              heat_rate_error.push_back(h.error);
              heat_predicted.push_back(heat_theory);
              const double k = 2 * M_PI / box, theory_rate = continuum::hcs_shear_rate(th.hcs, k);
              k2.push_back(k * k);
              rate.push_back(e.mean);
              rate_error.push_back(e.error);
              predicted.push_back(theory_rate);
              sizes.push_back(box);
              particles.push_back(n);
              const double z = (e.mean - theory_rate) / e.error;
              JsonObject point;
              point.set("restitution", r);
              point.set("box_length", box);
              point.set("N", n);
              point.set("box_over_critical_size", box / th.critical_size);
              point.set("measured_rate", e.mean);
              point.set("measured_rate_error", e.error);
              point.set("predicted_rate", theory_rate);
              point.set("z", z);
              point.set("verdict", !std::isfinite(z) ? "not compared" : std::abs(z) <= st.threshold ? "agrees" : "fails");
              const double heat_z = (h.mean - heat_theory) / h.error;
              point.set("heat_mode_real", heat_real);
              point.set("heat_measured_rate", h.mean);
              point.set("heat_measured_rate_error", h.error);
              point.set("heat_predicted_rate", heat_theory);
              point.set("heat_z", heat_z);
              point.set("heat_verdict", !heat_real ? "no real heat mode"
                                        : !std::isfinite(heat_z) ? "not compared"
                                        : std::abs(heat_z) <= st.threshold ? "agrees"
                                                                           : "fails");
              compared += std::isfinite(z);
              agree += std::isfinite(z) && std::abs(z) <= st.threshold;
              points.set("point_" + three_digits(p), point);
            }
          // weighted least squares rate = a - b k^2: a is the cooling term zeta*/2, b the viscous eta*/n
          const RateFit shear = fit_rate(k2, rate, rate_error);
          const double a = shear.a, b = shear.b, size = shear.size, size_error = shear.size_error;
          const double va = shear.a_error * shear.a_error, vb = shear.b_error * shear.b_error;
          JsonObject fit;
          fit.set("restitution", r);
          fit.set("predicted_critical_size", th.critical_size);
          fit.set("predicted_cooling_term", 0.5 * th.hcs.cooling_rate);
          fit.set("predicted_viscous_term", th.hcs.viscosity / th.hcs.number_density);
          fit.set("boxes_fitted", shear.used);
          fit.set("cooling_term", a);
          fit.set("cooling_term_error", std::sqrt(va));
          fit.set("viscous_term", b);
          fit.set("viscous_term_error", std::sqrt(vb));
          fit.set("measured_critical_size", size);
          fit.set("measured_critical_size_error", size_error);
          auto verdict = [&](double value, double error, double reference) {
            const double z = (value - reference) / error;
            return !std::isfinite(z) ? std::string("not compared")
                   : std::abs(z) <= st.threshold ? std::string("agrees")
                                                 : std::string("fails");
          };
          fit.set("cooling_term_verdict", verdict(a, std::sqrt(va), 0.5 * th.hcs.cooling_rate));
          fit.set("viscous_term_verdict", verdict(b, std::sqrt(vb), th.hcs.viscosity / th.hcs.number_density));
          fit.set("critical_size_verdict", verdict(size, size_error, th.critical_size));
          // the heat mode's rate near its critical size is close to linear in k^2 as well; the same fit
          // of the theory's own rates at these boxes (with the particles' weights) is the reference, and
          // the exact critical size is reported beside it
          const RateFit heat = fit_rate(k2, heat_rate, heat_rate_error);
          std::vector<double> heat_weights(k2.size(), nan);
          for (std::size_t j = 0; j < k2.size(); ++j)
            if (std::isfinite(heat_rate[j]) && heat_rate_error[j] > 0)
              heat_weights[j] = heat_rate_error[j];
          const RateFit heat_theory_fit = fit_rate(k2, heat_predicted, heat_weights);
          fit.set("heat_boxes_fitted", heat.used);
          fit.set("heat_predicted_critical_size", th.heat_critical_size);
          fit.set("heat_predicted_critical_size_of_the_fit", heat_theory_fit.size);
          fit.set("heat_measured_critical_size", heat.size);
          fit.set("heat_measured_critical_size_error", heat.size_error);
          fit.set("heat_critical_size_verdict", verdict(heat.size, heat.size_error, heat_theory_fit.size));
          per_restitution.set("r_" + three_digits(int(i)), fit);
          const std::string g = "/restitution_" + three_digits(int(i));
          h5.write(g + "/k_squared", k2);
          h5.write(g + "/measured_rate", rate);
          h5.write(g + "/measured_rate_error", rate_error);
          h5.write(g + "/predicted_rate", predicted);
          h5.write(g + "/box_length", sizes);
          h5.write(g + "/particles", particles);
          h5.write(g + "/heat_measured_rate", heat_rate);
          h5.write(g + "/heat_measured_rate_error", heat_rate_error);
          h5.write(g + "/heat_predicted_rate", heat_predicted);
          h5.attribute(g, "restitution", r);
          h5.attribute(g, "predicted_critical_size", th.critical_size);
          h5.attribute(g, "heat_predicted_critical_size", th.heat_critical_size);
          h5.attribute(g, "fit_cooling_term", a);
          h5.attribute(g, "fit_viscous_term", b);
        }
      summary.set("particle_wall_seconds", cpu);
      summary.set("compared", compared);
      summary.set("agreeing", agree);
      summary.set("restitutions", per_restitution);
      summary.set("points", points);
      if (st.pairing_restitution > 0)
        analyse_pairing(st, summary, h5);
      h5.attribute("/", "study", std::string("hcs_instability"));
      h5.attribute("/", "description",
                   "per restitution: the shear and the heat mode's rates per unit tau = int sqrt(T) dt measured "
                   "from the particles (mean and standard error over replicas) and predicted, against k^2 = (2 pi/L)^2 "
                   "(the heat mode NaN where the linear theory has no real heat mode at that k)");
      h5.close();
      summary.write(st.dir + "/summary.json");
    }
  } // namespace

  void declare_hcs_study(ParameterHandler &prm)
  {
    declare_study_header(prm);
    prm.enter_subsection("Particles");
    prm.declare_entry("Dimension", "2", Patterns::Integer(2, 3), "2 (disks, Sonine theory) or 3 (spheres, Jenkins-Richman).");
    prm.declare_entry("Packing fraction", "0.1", Patterns::Double(0, 1), "Solid fraction of every run.");
    prm.declare_entry("Diameter", "1", Patterns::Double(0), "Particle diameter sigma (> 0); the mass is 1.");
    prm.declare_entry("Restitutions", "0.9, 0.8, 0.7", Patterns::List(Patterns::Double(0, 1)),
                      "Normal restitutions, each in (0, 1); one set of boxes per restitution.");
    prm.leave_subsection();
    prm.enter_subsection("Runs");
    prm.declare_entry("Box sizes", "0.6, 0.8, 1, 1.25, 1.6", Patterns::List(Patterns::Double(0)),
                      "Box sides in units of each restitution's predicted critical size of the shear mode, 2 pi / "
                      "k_perp (docs/models.md); the number of particles follows from the packing fraction.");
    prm.declare_entry("Scaled duration", "3", Patterns::Double(0),
                      "Each run cools from T = 1 until zeta* tau reaches this (tau = int sqrt(T) dt; an unstable "
                      "shear mode grows by at most exp(Scaled duration / 2)).");
    prm.declare_entry("Replicas", "10", Patterns::Integer(1, 10000),
                      "Independent runs per box (seeds Seed, Seed + 1, ...); errors over replicas from 3 on.");
    prm.declare_entry("Seed", "1", Patterns::Integer(0), "Seed of the first replica.");
    prm.declare_entry("Overrides", "", Patterns::Anything(),
                      "Settings applied to every run, 'Section/Entry = value' separated by ';' (e.g. "
                      "'Particles/Collapse time = 1e-4').");
    prm.leave_subsection();
    prm.enter_subsection("Pairing");
    prm.declare_entry("Restitution", "0", Patterns::Double(0, 1),
                      "The restitution of the paired runs: the periodic-box continuum (Sonine) started from the "
                      "particles' fields and held against them (docs/models.md, \"Paired runs with particles\"); 0: "
                      "no pairing.");
    prm.declare_entry("Box sizes", "0.6, 1.6", Patterns::List(Patterns::Double(0), 0),
                      "Box sides of the paired runs, in units of the predicted critical size at that restitution.");
    prm.declare_entry("Kernel widths", "4, 8", Patterns::List(Patterns::Double(0), 0),
                      "Kernel widths w (Gaussian) of the pairing; the continuum has a Q2 cell per w.");
    prm.declare_entry("Replicas", "3", Patterns::Integer(1, 1000), "Particle runs per paired box.");
    prm.declare_entry("Start", "5", Patterns::Double(0),
                      "When the continuum starts, in mean free times at T = 1 (1 / the Enskog collision frequency).");
    prm.declare_entry("Duration", "40", Patterns::Double(0), "How long it runs, in the same unit (> 0).");
    prm.declare_entry("Outputs", "20", Patterns::Integer(1, 100000),
                      "Compared outputs over the duration (the particles' snapshot interval).");
    prm.leave_subsection();
    prm.enter_subsection("Analysis");
    prm.declare_entry("Lag", "5", Patterns::Double(0),
                      "The shear rate is fitted to pairs of samples this many Enskog collisions per particle apart "
                      "(in tau), beyond the kinetic relaxation (coupling/mode_rates.h).");
    prm.declare_entry("Samples per lag", "4", Patterns::Integer(1, 1000), "Sample interval of the runs at T = 1.");
    prm.declare_entry("Threshold", "3", Patterns::Double(0),
                      "A rate, fitted term or critical size agrees when it lies within this many standard errors "
                      "of the theory.");
    prm.leave_subsection();
  }

  namespace
  {
    /// One line per restitution: the critical box size measured from the particles against the
    /// linear theory's, with the verdicts of the size and of the two fitted terms.
    void print_hcs_verdicts(const std::string &dir, std::ostream &out)
    {
      const Summary summary(dir + "/summary.json");
      for (const Summary &fit : summary.children("restitutions"))
        {
          const auto d = [&](const std::string &key) { return fit.number(key); };
          out << printf_string("verdict r = %g: critical box size %.4g +- %.2g from the particles against %.4g: %s "
                               "(cooling term %s, viscous term %s)\n",
                               d("restitution"), d("measured_critical_size"), d("measured_critical_size_error"),
                               d("predicted_critical_size"), fit.word("critical_size_verdict").c_str(),
                               fit.word("cooling_term_verdict").c_str(), fit.word("viscous_term_verdict").c_str());
          out << printf_string("verdict r = %g: heat mode's critical box size %.4g +- %.2g from the particles (%g boxes) "
                               "against %.4g from the same fit of the theory's rates (exact %.4g): %s\n",
                               d("restitution"), d("heat_measured_critical_size"),
                               d("heat_measured_critical_size_error"), d("heat_boxes_fitted"),
                               d("heat_predicted_critical_size_of_the_fit"), d("heat_predicted_critical_size"),
                               fit.word("heat_critical_size_verdict").c_str());
        }
      if (!summary.has("pairing"))
        return;
      for (const Summary &box : summary.children("pairing.per_box"))
        for (const Summary &k : box.children("per_kernel_width"))
          {
            const auto d = [&](const std::string &key) { return k.number(key); };
            out << printf_string("verdict pairing box %.3g L_c, w = %g: the continuum parts from the particles after %.3g +- "
                          "%.2g (n, %g of %g runs), %.3g +- %.2g (u, %g), %.3g +- %.2g (T, %g) mean free times; <T> "
                          "continuum / particles at the end %.4g; %g runs stopped\n",
                          box.number("box_over_critical_size"), d("kernel_width"), d("parting_time_density"),
                          d("parting_time_density_error"), d("parting_time_density_runs"), d("replicas"),
                          d("parting_time_velocity"), d("parting_time_velocity_error"), d("parting_time_velocity_runs"),
                          d("parting_time_temperature"), d("parting_time_temperature_error"),
                          d("parting_time_temperature_runs"), d("final_mean_temperature_ratio"), d("failed_runs"));
          }
    }
  } // namespace


  std::string run_hcs_study(ParameterHandler &prm, const std::string &file, const std::string &output_dir,
                            bool report, bool check)
  {
    const HcsStudy st = parse(prm, file, output_dir);
    if (check)
      {
        check_scene_texts(st.points(), [&](int p) { return input_text(st, p, 0); });
        if (st.pairing_restitution > 0)
          check_scene_texts(int(st.pairing_boxes.size()),
                            [&](int b) { return pairing_particle_text(st, std::size_t(b), 0); });
        return st.dir;
      }
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    if (rank == 0)
      write_parameters(prm, file, st.dir);
    run_replicas("hcs_instability", st.points(), st.replicas, [&](int p, int k) { return st.replica_dir(p, k); },
                 [&](int p, int k) { return input_text(st, p, k); }, true);
    if (st.pairing_restitution > 0)
      run_pairing(st);
    finish_study(st.dir, "the hcs_instability analysis", report, [&] { analyse(st); }, print_hcs_verdicts);
    return st.dir;
  }
} // namespace granscale::app
