// A profile study's analysis after its particle runs: the replicas combined and the particle side
// (app/study_profile_replicas.cc), the continuum solved per closure and boundary data, compared point
// by point and band by band; study.h5 and summary.json (docs/models.md "Paired studies", docs/outputs.md).
#include "app/study_profile_analysis.h"

#include "app/input.h"
#include "app/parameter_sections.h"
#include "app/study.h"
#include "app/study_common.h"
#include "app/summary_reader.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "continuum/steady_1d.h"
#include "coupling/profile_pairing.h"
#include "coupling/wall_pairing.h"
#include "scenes/summary_keys.h"
#include "scenes/walled_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>

namespace granscale::app
{
  using namespace study_detail;
  using namespace profile_analysis;

  namespace
  {
    /// The figures of a comparison over a set of points, and its verdict.
    JsonObject figures_json(const coupling::Discrepancy &d, double failing_fraction)
    {
      JsonObject j;
      j.set("compared_points", d.compared);
      j.set("max_abs_z", d.max_abs_z);
      j.set("failing_fraction", d.failing_fraction);
      j.set("rms_relative_difference", d.rms_relative);
      j.set("rms_relative_error", d.rms_relative_error);
      j.set("verdict", coupling::verdict(d, failing_fraction));
      return j;
    }

    JsonObject discrepancy_json(const coupling::Discrepancy &d, double failing_fraction,
                                const std::vector<double> &y, const std::vector<double> &knudsen)
    {
      JsonObject j = figures_json(d, failing_fraction);
      std::vector<double> lo, hi, kn_lo, kn_hi;
      for (const auto &f : d.failing)
        {
          lo.push_back(f.first);
          hi.push_back(f.second);
          double a = std::numeric_limits<double>::infinity(), b = 0;
          for (std::size_t i = 0; i < y.size(); ++i)
            if (y[i] >= f.first && y[i] <= f.second && std::isfinite(knudsen[i]))
              {
                a = std::min(a, knudsen[i]);
                b = std::max(b, knudsen[i]);
              }
          kn_lo.push_back(std::isfinite(a) ? a : nan);
          kn_hi.push_back(b > 0 ? b : nan);
        }
      j.set("failing_from", lo);
      j.set("failing_to", hi);
      j.set("failing_knudsen_min", kn_lo);
      j.set("failing_knudsen_max", kn_hi);
      return j;
    }

    /// A profile comparison over all compared points (the top-level figures and `verdict_all_points`)
    /// and per Knudsen band of the particle data (`bands`); the headline `verdict` is the hydrodynamic
    /// band's (docs/outputs.md).
    JsonObject quantity_json(const std::vector<double> &y, const coupling::Series &particles,
                             const std::vector<double> &model, double threshold, const std::vector<bool> &use,
                             const std::vector<double> &knudsen, const std::vector<bool> &outside_wall_layers,
                             double failing_fraction, std::vector<double> &z)
    {
      const auto all = coupling::compare(y, particles, model, threshold, use);
      z = all.z;
      JsonObject j = discrepancy_json(all, failing_fraction, y, knudsen);
      j.set("verdict_all_points", verdict(all, failing_fraction));
      JsonObject bands;
      for (const coupling::KnudsenBand band : coupling::knudsen_bands)
        {
          const auto d = coupling::compare_in_band(y, particles, model, threshold, use, knudsen, band);
          bands.set(coupling::name(band), figures_json(d, failing_fraction));
          if (band == coupling::KnudsenBand::hydrodynamic)
            {
              j.set("verdict", verdict(d, failing_fraction));
              std::vector<bool> outside(use.size());
              for (std::size_t i = 0; i < use.size(); ++i)
                outside[i] = use[i] && outside_wall_layers[i];
              bands.set("hydrodynamic_outside_wall_layers",
                        figures_json(coupling::compare_in_band(y, particles, model, threshold, outside, knudsen, band),
                                     failing_fraction));
            }
        }
      j.set("bands", bands);
      return j;
    }

    /// summary.json's `layer_edges` of a bulk run (docs/outputs.md).
    JsonObject layer_edges_json(const coupling::LayerEdgeProblem &b, double distance,
                                const continuum::Steady1dSolution &sol)
    {
      JsonObject e;
      e.set("bottom", b.pairing.y_floor);
      e.set("top", b.pairing.y_top);
      e.set("distance", distance);
      e.set("bottom_by_knudsen", b.bottom_by_knudsen);
      e.set("top_by_knudsen", b.top_by_knudsen);
      e.set("bottom_temperature", b.settings.bottom.prescribed_temperature);
      e.set("top_temperature", b.settings.top.prescribed_temperature);
      if (sol.converged)
        {
          // the heat flux the bulk carries at each edge (into it at the bottom, out at the top)
          e.set("bottom_heat_flux", sol.energy_in_bottom);
          e.set("top_heat_flux", sol.energy_out_top);
        }
      return e;
    }

    /// One closure run: solve (with the measured floor data, the bulk mass, or as the bulk between the
    /// layer edges, if asked), write its profiles to continuum/NAME/ and /continuum/NAME of study.h5,
    /// compare with the particles; returns its summary.json entry.
    JsonObject solve_and_compare(const Study &st, const ClosureRun &run, const Compared &cmp, Hdf5File &h5)
    {
      const Fields &f = cmp.f();
      continuum::Steady1dSettings s = run.settings;
      if (run.data == BoundaryData::measured)
        {
          s.bottom.prescribed_energy_flux = cmp.measured.fluctuation_energy_flux;
          s.bottom.prescribed_friction = cmp.measured.friction;
        }
      // the pairing and the compared points of this run: the whole domain, or the bulk between the layer edges
      coupling::ProfilePairing pairing = st.pairing;
      std::vector<bool> use = cmp.use;
      continuum::Steady1dSolution sol;
      JsonObject m;
      m.set("closure", run.name);
      m.set("boundary_data", boundary_data_names.name(run.data));
      if (run.data == BoundaryData::layer_edges)
        {
          coupling::LayerEdgeProblem b;
          try
            {
              b = coupling::layer_edge_problem(st.pairing, s, st.layer_edge_distance, f.y, f.density.mean,
                                               f.temperature.mean, cmp.knudsen, cmp.use, st.comparison_width);
            }
          catch (const std::invalid_argument &e)
            {
              // the particles leave no bulk to pose (a thin hydrodynamic band): said, not fatal
              m.set("converged", false);
              m.set("message", std::string("not posed: ") + e.what());
              std::cerr << "study: continuum " << run.name << " not posed: " << e.what() << "\n";
              return m;
            }
          pairing = b.pairing;
          use = b.inside;
          s = b.settings;
          sol = coupling::solve_with_bulk_mass(s, continuum::solve_steady_1d, pairing, f.y, f.density.mean, use,
                                               st.comparison_width);
          m.set("layer_edges", layer_edges_json(b, st.layer_edge_distance, sol));
        }
      else
        sol = st.bulk_mass ? coupling::solve_with_bulk_mass(s, continuum::solve_steady_1d, pairing, f.y,
                                                            f.density.mean, cmp.layers.inside, st.comparison_width)
                           : continuum::solve_steady_1d(s);
      const std::string out = st.dir + "/continuum/" + run.name;
      make_directories(out);
      continuum::write_steady_1d(s, sol, out);
      m.set("converged", sol.converged);
      m.set("message", sol.message);
      m.set("wall_seconds", sol.wall_seconds);
      m.set("sonine_a2", continuum::sonine_a2(s.closure));
      m.set("mass_per_width", s.mass_per_width);
      m.set("log_overshoot", sol.log_overshoot);
      if (sol.under_resolved())
        std::cerr << "study: continuum " << run.name << ": " << sol.resolution_warning() << "\n";
      if (!sol.converged)
        {
          std::cerr << "study: continuum " << run.name << " did not converge: " << sol.message << "\n";
          return m;
        }
      const std::string g = "/continuum/" + run.name + "/";
      const std::vector<double> y = coupling::particle_coordinates(pairing, sol);
      h5.write(g + "y", y);
      h5.write(g + "density", sol.n);
      h5.write(g + "temperature", sol.T);
      h5.write(g + "pressure", sol.p);
      if (st.channel)
        h5.write(g + "velocity", sol.u);
      h5.write(g + "knudsen", coupling::knudsen_number(2, st.particles.diameter, y, sol.n, sol.T,
                                                       st.channel ? sol.u : std::vector<double>{}));
      {
        std::vector<double> share(sol.y.size(), nan);
        for (std::size_t i = 0; i < share.size(); ++i)
          if (sol.p[i] > 0)
            share[i] = 1.0 - sol.n[i] * sol.T[i] / sol.p[i];
        h5.write(g + "collisional_share", share);
        m.set("collisional_share_crossings", coupling::crossings(y, share, 0.5));
      }
      const coupling::ModelOnParticles mp = coupling::smooth_model(pairing, sol, f.y, st.comparison_width);
      h5.write(g + "smoothed/density", mp.density);
      h5.write(g + "smoothed/temperature", mp.temperature);
      h5.write(g + "smoothed/pressure", mp.pressure);
      h5.write(g + "smoothed/pressure_yy", mp.pressure_yy);
      h5.write(g + "smoothed/knudsen", mp.knudsen);
      const coupling::ProfileMinimum minimum = coupling::profile_minimum(f.y, mp.temperature, {}, use);
      m.set("temperature_minimum",
            minimum_json(minimum, mp.knudsen,
                         coupling::density_power_law_above(minimum, mp.density, mp.temperature, {}, {}, use),
                         std::numeric_limits<double>::quiet_NaN()));
      std::vector<std::pair<std::string, std::pair<const coupling::Series *, const std::vector<double> *>>> q = {
        {"density", {&f.density, &mp.density}},
        {"temperature", {&f.temperature, &mp.temperature}},
        {"pressure", {&f.pressure, &mp.pressure}},
        {"pressure_yy", {&f.pressure_yy, &mp.pressure_yy}}};
      if (st.channel)
        {
          h5.write(g + "smoothed/velocity", mp.velocity);
          h5.write(g + "smoothed/shear_stress", mp.shear_stress);
          q.push_back({"velocity", {&f.velocity, &mp.velocity}});
          q.push_back({"shear_stress", {&f.shear_stress, &mp.shear_stress}});
        }
      JsonObject quantities;
      for (const auto &[name, pair] : q)
        {
          std::vector<double> z;
          quantities.set(name, quantity_json(f.y, *pair.first, *pair.second, st.threshold, use, cmp.knudsen,
                                             cmp.layers.inside, st.failing_fraction, z));
          h5.write(g + "z/" + name, z);
        }
      m.set("quantities", quantities);
      if (run.data == BoundaryData::layer_edges)
        return m; // no wall of its own, and its domain need not hold y_ref

      // walls: the continuum's side
      JsonObject walls;
      // total kinetic energy into the gas, as the particles measure it (see coupling::measured_floor)
      walls.set("floor_energy_flux",
                sol.energy_in_bottom - (st.channel ? sol.u.front() * sol.shear_traction_bottom : 0.0));
      walls.set("floor_fluctuation_energy_flux", sol.energy_in_bottom);
      walls.set("lid_energy_flux", sol.energy_out_top);
      walls.set("floor_pressure", sol.p.front());
      if (cmp.first < cmp.points())
        {
          walls.set("floor_temperature", mp.temperature[cmp.first]);
          if (std::isfinite(st.pairing.floor_wall_temperature))
            walls.set("floor_temperature_jump", mp.temperature[cmp.first] - st.pairing.floor_wall_temperature);
          walls.set("floor_density", mp.density[cmp.first]);
          if (st.channel)
            walls.set("slip_velocity", mp.velocity[cmp.first]);
        }
      if (st.channel)
        walls.set("wall_shear_traction", sol.shear_traction_bottom);
      m.set("walls", walls);
      // pressure against width at y_ref, the model smoothed at every width
      std::vector<double> pm;
      for (double w : st.particles.cg_widths)
        pm.push_back(coupling::smooth_model(st.pairing, sol, {cmp.y_reference}, w).pressure[0]);
      h5.write(g + "resolution/pressure", pm);
      h5.attribute(g.substr(0, g.size() - 1), "pressure_at_reference",
                   coupling::interpolate(y, sol.p, {cmp.y_reference})[0]);
      return m;
    }

    /// Run time against error: the particles' temperature error after each replica, the first
    /// closure's discretisation error on coarser meshes against 4 Cells, and its model error.
    JsonObject work_precision(const Study &st, const Combined &c, const Compared &cmp, Hdf5File &h5)
    {
      const Fields &f = cmp.f();
      std::vector<double> cpu_p, err_p;
      std::vector<std::vector<double>> v, e;
      double t = 0;
      for (int k = 0; k < st.replicas; ++k)
        {
          const std::string g = "/coarse_grained/w" + std::to_string(cmp.width_index) + "/";
          const Hdf5Reader r(st.dir + "/particles/replica_" + three_digits(k) + "/output.h5");
          v.push_back(r.read(g + "temperature"));
          e.push_back(r.read(g + "temperature_error"));
          t += c.wall_seconds[k];
          const auto s = coupling::combine_replicas(v, e);
          double sum = 0;
          int count = 0;
          for (std::size_t i = 0; i < cmp.points(); ++i)
            if (cmp.use[i] && std::isfinite(s.error[i]) && s.mean[i] > 0)
              {
                sum += std::pow(s.error[i] / s.mean[i], 2);
                ++count;
              }
          cpu_p.push_back(t);
          err_p.push_back(count ? std::sqrt(sum / count) : nan);
        }
      h5.write("/work_precision/particle_seconds", cpu_p);
      h5.write("/work_precision/particle_error", err_p);
      JsonObject wp;
      wp.set("particle_seconds", cpu_p);
      wp.set("particle_error", err_p);
      if (st.closures.empty())
        return wp;
      continuum::Steady1dSettings s = st.closures.front().settings;
      const int base = s.cells;
      s.cells = 4 * base;
      const auto reference = continuum::solve_steady_1d(s);
      std::vector<double> cells, cpu_c, err_c;
      if (reference.converged)
        {
          const auto Tref = coupling::interpolate(coupling::particle_coordinates(st.pairing, reference), reference.T, f.y);
          for (int l = st.refinement_levels; l >= 0; --l)
            {
              s.cells = base >> l;
              const auto sol = continuum::solve_steady_1d(s);
              if (!sol.converged)
                continue;
              cells.push_back(s.cells);
              cpu_c.push_back(sol.wall_seconds);
              err_c.push_back(coupling::rms_relative_difference(
                coupling::interpolate(coupling::particle_coordinates(st.pairing, sol), sol.T, f.y), Tref, cmp.use));
            }
          // the model error: the converged model (smoothed) against the particles
          const coupling::ModelOnParticles mp = coupling::smooth_model(st.pairing, reference, f.y, st.comparison_width);
          const auto d = coupling::compare(f.y, f.temperature, mp.temperature, st.threshold, cmp.use);
          wp.set("model_error", d.rms_relative);
          wp.set("model_error_resolution", d.rms_relative_error);
          wp.set("reference_cells", 4 * base);
          wp.set("reference_seconds", reference.wall_seconds);
          h5.attribute("/work_precision", "model_error", d.rms_relative);
          h5.attribute("/work_precision", "model_error_resolution", d.rms_relative_error);
        }
      h5.write("/work_precision/continuum_cells", cells);
      h5.write("/work_precision/continuum_seconds", cpu_c);
      h5.write("/work_precision/continuum_error", err_c);
      h5.attribute("/work_precision", "closure", st.closures.front().name);
      wp.set("closure", st.closures.front().name);
      wp.set("continuum_cells", cells);
      wp.set("continuum_seconds", cpu_c);
      wp.set("continuum_error", err_c);
      return wp;
    }

    /// Everything after the particle runs: combine, solve, compare, write (rank 0 only).
    void analyse(const Study &given)
    {
      const Combined c = combine(given);
      Study st = given;
      {
        // Sonine a2 = measured: the particles' pooled a2 (replica mean) in every closure that asks for it
        const double a2 = replica_scalar(c, scenes::keys::slab_sonine_a2).first;
        for (auto &run : st.closures)
          if (run.settings.closure.a2 == continuum::SonineA2::measured)
            run.settings.closure.measured_a2 = a2;
      }
      const Compared cmp = compared_points(st, c);
      Hdf5File h5(st.dir + "/study.h5");
      write_particle_fields(h5, st, c, cmp);
      JsonObject summary;
      particle_summary(summary, st, c, cmp, h5);
      JsonObject models;
      for (const auto &run : st.closures)
        models.set(run.name, solve_and_compare(st, run, cmp, h5));
      summary.set("continuum", models);
      summary.set("work_precision", work_precision(st, c, cmp, h5));
      h5.close();
      summary.write(st.dir + "/summary.json");
    }
  } // namespace

  void study_detail::analyse_profile_study(const Study &st) { analyse(st); }
} // namespace granscale::app
