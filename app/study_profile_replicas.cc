// The particle side of a profile study's analysis: the replicas combined per width, the points
// compared, the particle fields, the walls' measured fluxes and the local closure tests
// (app/study_profile_analysis.h; docs/models.md "Paired studies", docs/outputs.md).
#include "app/study_profile_analysis.h"

#include "app/input.h"
#include "app/parameter_sections.h"
#include "app/study.h"
#include "app/study_common.h"
#include "app/summary_reader.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/statistics.h"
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

namespace granscale::app::profile_analysis
{
  using namespace study_detail;

  namespace
  {
    /// Components of a row-major dim x dim tensor field.
    std::vector<double> component(const std::vector<double> &t, int stride, int k)
    {
      std::vector<double> out(t.size() / stride);
      for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = t[i * stride + k];
      return out;
    }

    std::vector<double> add(const std::vector<double> &a, const std::vector<double> &b)
    {
      std::vector<double> s(a.size());
      for (std::size_t i = 0; i < a.size(); ++i)
        s[i] = a[i] + b[i];
      return s;
    }

    /// Errors of a sum of two fields, combined in quadrature point by point.
    std::vector<double> in_quadrature(const std::vector<double> &a, const std::vector<double> &b)
    {
      std::vector<double> s(a.size());
      for (std::size_t i = 0; i < a.size(); ++i)
        s[i] = std::hypot(a[i], b[i]);
      return s;
    }
  } // namespace

  Combined combine(const Study &st)
  {
    Combined c;
    const auto &widths = st.particles.cg_widths;
    // per width, per quantity: the replicas' values and errors
    struct Sets
    {
      std::vector<std::vector<double>> v, e;
    };
    std::vector<std::array<Sets, 7>> sets(widths.size());
    Sets a2, flat;
    for (int k = 0; k < st.replicas; ++k)
      {
        const std::string dir = st.dir + "/particles/replica_" + three_digits(k);
        const Replica rep(dir + "/summary.json");
        c.wall_seconds.push_back(rep.number(scenes::keys::wall_seconds));
        c.simulated_time += rep.number(scenes::keys::simulated_time);
        c.collisions += static_cast<std::uint64_t>(rep.number(scenes::keys::collisions));
        c.replicas.push_back(rep);
        const Hdf5Reader h5(dir + "/output.h5");
        for (std::size_t w = 0; w < widths.size(); ++w)
          {
            const std::string g = "/coarse_grained/w" + std::to_string(w) + "/";
            if (k == 0)
              c.widths.push_back(Fields{h5.read(g + "y"), {}, {}, {}, {}, {}, {}, {}});
            auto &s = sets[w];
            s[0].v.push_back(h5.read(g + "density"));
            s[0].e.push_back(h5.read(g + "density_error"));
            s[1].v.push_back(h5.read(g + "temperature"));
            s[1].e.push_back(h5.read(g + "temperature_error"));
            s[2].v.push_back(add(h5.read(g + "pressure_kinetic"), h5.read(g + "pressure_collisional")));
            s[2].e.push_back(in_quadrature(h5.read(g + "pressure_kinetic_error"), h5.read(g + "pressure_collisional_error")));
            const auto K = h5.read(g + "kinetic_stress"), C = h5.read(g + "collisional_stress");
            const auto Ke = h5.read(g + "kinetic_stress_error"), Ce = h5.read(g + "collisional_stress_error");
            s[3].v.push_back(add(component(K, 4, 3), component(C, 4, 3)));
            {
              const auto kyy = component(K, 4, 3), cyy = component(C, 4, 3);
              std::vector<double> share(kyy.size(), nan);
              for (std::size_t i = 0; i < share.size(); ++i)
                if (kyy[i] + cyy[i] > 0)
                  share[i] = cyy[i] / (kyy[i] + cyy[i]);
              s[6].v.push_back(share);
              s[6].e.push_back(std::vector<double>(share.size(), nan)); // the replicas' scatter
            }
            s[3].e.push_back(in_quadrature(component(Ke, 4, 3), component(Ce, 4, 3)));
            s[4].v.push_back(component(h5.read(g + "velocity"), 2, 0));
            s[4].e.push_back(component(h5.read(g + "velocity_error"), 2, 0));
            s[5].v.push_back(add(component(K, 4, 1), component(C, 4, 1)));
            s[5].e.push_back(in_quadrature(component(Ke, 4, 1), component(Ce, 4, 1)));
          }
        {
          const std::size_t w = std::find(widths.begin(), widths.end(), st.comparison_width) - widths.begin();
          const std::string g = "/coarse_grained/w" + std::to_string(w) + "/";
          coupling::LocalProfiles l;
          l.y = h5.read(g + "y");
          l.density = sets[w][0].v.back();
          l.temperature = sets[w][1].v.back();
          l.pressure = sets[w][2].v.back();
          l.dissipation = h5.read(g + "dissipation");
          if (st.channel)
            {
              l.velocity = sets[w][4].v.back();
              l.shear_stress = sets[w][5].v.back();
            }
          c.local.push_back(std::move(l));
        }
        if (k == 0)
          c.profile_y = h5.read("/profiles/position");
        a2.v.push_back(h5.read("/profiles/sonine_a2"));
        flat.v.push_back(h5.read("/profiles/flatness_x"));
        // a2 and the flatness per slab have no in-run errors: their error is the replica scatter
        a2.e.push_back(std::vector<double>(a2.v.back().size(), 0.0));
        flat.e.push_back(std::vector<double>(flat.v.back().size(), 0.0));
      }
    for (std::size_t w = 0; w < widths.size(); ++w)
      {
        auto &f = c.widths[w];
        auto &s = sets[w];
        f.density = coupling::combine_replicas(s[0].v, s[0].e);
        f.temperature = coupling::combine_replicas(s[1].v, s[1].e);
        f.pressure = coupling::combine_replicas(s[2].v, s[2].e);
        f.pressure_yy = coupling::combine_replicas(s[3].v, s[3].e);
        f.velocity = coupling::combine_replicas(s[4].v, s[4].e);
        f.shear_stress = coupling::combine_replicas(s[5].v, s[5].e);
        f.collisional_share = coupling::combine_replicas(s[6].v, s[6].e);
      }
    c.sonine_a2 = coupling::combine_replicas(a2.v, a2.e);
    c.flatness = coupling::combine_replicas(flat.v, flat.e);
    return c;
  }

  /// Mean and standard error of a scalar over the replicas: scatter for R >= 3, else the pooled
  /// in-run error (as combine_replicas).
  std::pair<double, double> replica_scalar(const Combined &c, const std::string &key)
  {
    std::vector<std::vector<double>> v, e;
    for (const auto &r : c.replicas)
      {
        v.push_back({r.number(key)});
        e.push_back({r.optional_number(key + "_error")});
      }
    const auto s = coupling::combine_replicas(v, e);
    return {s.mean[0], s.error[0]};
  }

  // ---------------------------------------------------------------- comparison

  JsonObject estimate(double mean, double error)
  {
    JsonObject j;
    j.set("value", mean);
    j.set("error", error);
    return j;
  }

  JsonObject estimate(const std::pair<double, double> &e) { return estimate(e.first, e.second); }

  /// A profile's temperature minimum over the compared points: where, how low, the local Knudsen
  /// number there and the rise above it, and T ~ n^(-beta) above it with the fit's error and, for
  /// the particles, the replicas' (docs/outputs.md, "temperature_minimum").
  JsonObject minimum_json(const coupling::ProfileMinimum &m, const std::vector<double> &knudsen,
                          const coupling::DensityPowerLaw &law, double replica_error)
  {
    // the paired studies analyse an interior minimum only (docs/outputs.md)
    const coupling::DensityPowerLaw above = m.interior ? law : coupling::DensityPowerLaw();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    JsonObject j;
    j.set("interior", m.interior);
    j.set("y", m.y);
    j.set("temperature", m.value);
    j.set("temperature_error", m.error);
    j.set("knudsen", m.index < knudsen.size() ? knudsen[m.index] : std::numeric_limits<double>::quiet_NaN());
    j.set("rise", m.interior ? m.rise : nan);
    j.set("rise_z", m.interior ? m.rise_z : nan);
    j.set("beta_above", above.beta);
    j.set("beta_above_error", m.interior ? replica_error : nan);
    j.set("beta_above_fit_error", above.error);
    j.set("beta_above_chi2", above.chi2);
    j.set("beta_above_dof", above.dof);
    j.set("beta_above_points", above.points);
    j.set("density_span_above", above.density_span);
    return j;
  }

  void write_series(Hdf5File &h5, const std::string &name, const coupling::Series &s)
  {
    h5.write(name, s.mean);
    h5.write(name + "_error", s.error);
  }

  Compared compared_points(const Study &st, const Combined &c)
  {
    Compared cmp;
    const auto &widths = st.particles.cg_widths;
    cmp.width_index = std::find(widths.begin(), widths.end(), st.comparison_width) - widths.begin();
    cmp.fields = &c.widths[cmp.width_index];
    const Fields &f = cmp.f();
    const std::size_t points = f.y.size();
    const double area = M_PI * 0.25 * st.particles.diameter * st.particles.diameter;
    cmp.use.resize(points);
    for (std::size_t i = 0; i < points; ++i)
      cmp.use[i] = f.y[i] >= st.pairing.y_floor && f.y[i] <= st.pairing.y_top && std::isfinite(f.density.mean[i]) &&
                   f.density.mean[i] * area >= st.minimum_solid_fraction;
    cmp.first = cmp.last = points;
    for (std::size_t i = 0; i < points; ++i)
      if (cmp.use[i])
        {
          cmp.first = std::min(cmp.first, i);
          cmp.last = i;
        }
    cmp.layers = coupling::wall_layers(f.y, f.pressure_yy, f.pressure, cmp.use, coupling::wall_layer_anisotropy);
    cmp.knudsen = coupling::knudsen_number(2, st.particles.diameter, f.y, f.density.mean, f.temperature.mean,
                                           st.channel ? f.velocity.mean : std::vector<double>{}, st.comparison_width);
    double m0 = 0, m1 = 0;
    for (std::size_t i = 0; i < points; ++i)
      if (std::isfinite(f.density.mean[i]))
        {
          m0 += f.density.mean[i];
          m1 += f.density.mean[i] * f.y[i];
        }
    cmp.y_reference = m1 / m0;
    const auto power = replica_scalar(c, scenes::keys::floor_power);
    cmp.floor_flux = {power.first / st.particles.width, power.second / st.particles.width};
    const double tau = st.channel ? -replica_scalar(c, scenes::keys::wall_shear_force).first / st.particles.width : 0.0;
    cmp.measured = coupling::measured_floor(st.pairing, cmp.floor_flux.first, tau, f.velocity.mean, cmp.use);
    return cmp;
  }

  /// /particles (the compared fields) and /resolution (pressure, density and temperature against
  /// the width at the reference height) of study.h5.
  void write_particle_fields(Hdf5File &h5, const Study &st, const Combined &c, const Compared &cmp)
  {
    const Fields &f = cmp.f();
    h5.write("/particles/y", f.y);
    write_series(h5, "/particles/density", f.density);
    write_series(h5, "/particles/temperature", f.temperature);
    write_series(h5, "/particles/pressure", f.pressure);
    write_series(h5, "/particles/pressure_yy", f.pressure_yy);
    if (st.channel)
      {
        write_series(h5, "/particles/velocity", f.velocity);
        write_series(h5, "/particles/shear_stress", f.shear_stress);
      }
    h5.write("/particles/compared", std::vector<double>(cmp.use.begin(), cmp.use.end()));
    h5.write("/particles/knudsen", cmp.knudsen);
    write_series(h5, "/particles/collisional_share", f.collisional_share);
    h5.write("/particles/profile_y", c.profile_y);
    write_series(h5, "/particles/sonine_a2", c.sonine_a2);
    write_series(h5, "/particles/flatness_x", c.flatness);
    h5.write("/particles/replica_wall_seconds", c.wall_seconds);
    h5.attribute("/particles", "comparison_width", st.comparison_width);
    h5.attribute("/particles", "kernel", std::string(coupling::kernel_names.name(st.particles.cg_kernel)));
    h5.attribute("/particles", "replicas", std::int64_t(st.replicas));
    h5.attribute("/particles", "y_floor", st.pairing.y_floor);
    h5.attribute("/particles", "y_top", st.pairing.y_top);

    std::vector<double> p_w, p_w_err, n_w, n_w_err, T_w, T_w_err;
    for (const auto &fw : c.widths)
      {
        std::size_t best = 0;
        for (std::size_t i = 0; i < fw.y.size(); ++i)
          if (std::abs(fw.y[i] - cmp.y_reference) < std::abs(fw.y[best] - cmp.y_reference))
            best = i;
        p_w.push_back(fw.pressure.mean[best]);
        p_w_err.push_back(fw.pressure.error[best]);
        n_w.push_back(fw.density.mean[best]);
        n_w_err.push_back(fw.density.error[best]);
        T_w.push_back(fw.temperature.mean[best]);
        T_w_err.push_back(fw.temperature.error[best]);
      }
    h5.write("/resolution/widths", st.particles.cg_widths);
    h5.write("/resolution/pressure", p_w);
    h5.write("/resolution/pressure_error", p_w_err);
    h5.write("/resolution/density", n_w);
    h5.write("/resolution/density_error", n_w_err);
    h5.write("/resolution/temperature", T_w);
    h5.write("/resolution/temperature_error", T_w_err);
    h5.attribute("/resolution", "y_reference", cmp.y_reference);
  }

  namespace
  {
    /// summary.json particle_walls: the measured wall data, the state next to the floor and the wall
    /// laws at the particles' own state.
    JsonObject particle_walls_json(const Study &st, const Combined &c, const Compared &cmp)
    {
      const Fields &f = cmp.f();
      const double width = st.particles.width;
      JsonObject walls;
      walls.set("floor_energy_flux", estimate(cmp.floor_flux));
      walls.set("floor_fluctuation_energy_flux", cmp.measured.fluctuation_energy_flux);
      if (st.channel)
        walls.set("floor_friction_coefficient", cmp.measured.friction);
      const auto lid_power = replica_scalar(c, scenes::keys::lid_power);
      walls.set("lid_energy_flux", estimate(-lid_power.first / width, lid_power.second / width)); // out of the gas
      walls.set("floor_pressure", estimate(replica_scalar(c, scenes::keys::floor_pressure)));
      if (st.channel)
        {
          const auto shear = replica_scalar(c, scenes::keys::wall_shear_force);
          walls.set("wall_shear_traction", estimate(-shear.first / width, shear.second / width));
          walls.set("mean_flow_velocity", estimate(replica_scalar(c, scenes::keys::flow_velocity)));
        }
      const std::size_t i = cmp.first;
      if (i == cmp.points())
        return walls;
      // the state next to the floor: the first compared point
      walls.set("floor_point", f.y[i]);
      walls.set("floor_temperature", estimate(f.temperature.mean[i], f.temperature.error[i]));
      if (std::isfinite(st.pairing.floor_wall_temperature))
        walls.set("floor_temperature_jump",
                  estimate(f.temperature.mean[i] - st.pairing.floor_wall_temperature, f.temperature.error[i]));
      walls.set("floor_density", estimate(f.density.mean[i], f.density.error[i]));
      if (st.channel)
        walls.set("slip_velocity", estimate(f.velocity.mean[i], f.velocity.error[i]));
      if (!st.closures.empty())
        {
          const continuum::Steady1dSettings &s = st.closures.front().settings;
          const std::size_t j = cmp.last;
          JsonObject laws;
          for (const auto level : {continuum::WallModel::Level::maxwellian, continuum::WallModel::Level::two_stream})
            {
              const auto at = coupling::wall_laws_at_particle_state(
                st.pairing, s.bottom, s.top, level, replica_scalar(c, scenes::keys::floor_pressure).first,
                replica_scalar(c, scenes::keys::lid_pressure).first, f.temperature.mean[i], f.velocity.mean[i],
                f.temperature.mean[j], f.velocity.mean[j]);
              JsonObject law;
              law.set("floor_fluctuation_energy_flux", at.floor_fluctuation_energy_flux);
              if (st.channel)
                law.set("wall_shear_traction", at.wall_shear_traction);
              if (st.pairing.lid_contacts)
                law.set("lid_energy_flux", at.lid_energy_flux);
              laws.set(continuum::wall_law_level_names.name(level), law);
            }
          walls.set("law_at_particle_state", laws);
        }
      return walls;
    }

    /// The local constitutive tests (coupling/local_terms.h): per closure family and test, the
    /// ratio particle / closure at the particles' own state, with its bands; written to study.h5
    /// (/particles/heat_flux, /particles/dissipation, /local/CLOSURE/TEST) and returned for summary.json.
    JsonObject local_tests(const Study &st, const Combined &c, const Compared &cmp, Hdf5File &h5)
    {
      // each replica's own floor flux; the slip work at the floor (channels) from the combined data
      std::vector<double> floor_fluxes;
      for (const auto &r : c.replicas)
        floor_fluxes.push_back(r.number(scenes::keys::floor_power) / st.particles.width +
                               (cmp.measured.fluctuation_energy_flux - cmp.floor_flux.first));
      const std::vector<double> &y = c.local.front().y;
      const auto no_errors = [](const std::vector<std::vector<double>> &v) {
        std::vector<std::vector<double>> e;
        for (const auto &x : v)
          e.push_back(std::vector<double>(x.size(), nan));
        return e;
      };
      const auto combined = [&](const std::vector<std::vector<double>> &v) {
        return coupling::combine_replicas(v, no_errors(v));
      };
      const double t = coupling::student_threshold(st.threshold, st.replicas - 1);
      const auto figures = [&](const coupling::LocalTermSets &s, const std::string &test, const std::vector<bool> &mask) {
        const auto sides = s.sides(test);
        const coupling::LocalTestFigures f = coupling::local_test_figures(*sides[0], *sides[1], mask, t);
        JsonObject b;
        b.set("compared_points", f.compared_points);
        b.set("factor", f.factor.value);
        b.set("factor_error", f.factor.error);
        b.set("verdict", f.verdict);
        return b;
      };
      JsonObject out;
      bool particles_written = false;
      std::vector<std::string> done; // each closure family once (its _measured and _layer_edges runs share it)
      for (const auto &run : st.closures)
        {
          const std::string &family = run.closure;
          if (std::find(done.begin(), done.end(), family) != done.end())
            continue;
          done.push_back(family);
          const coupling::LocalTermSets s =
            coupling::local_term_sets(c.local, run.settings.closure, floor_fluxes, st.comparison_width);
          if (!particles_written)
            {
              write_series(h5, "/particles/heat_flux", combined(s.heat_flux));
              write_series(h5, "/particles/dissipation", combined(s.dissipation));
              particles_written = true;
            }
          const std::string g = "/local/" + family + "/";
          write_series(h5, g + "fourier_flux", combined(s.fourier));
          write_series(h5, g + "fourier_mu_part", combined(s.fourier_mu));
          write_series(h5, g + "cooling_term", combined(s.cooling));
          JsonObject tests;
          for (const std::string test : coupling::local_test_names)
            {
              if (test == "newton" && !st.channel)
                continue;
              const auto sides = s.sides(test);
              write_series(h5, g + test, coupling::replica_ratio(*sides[0], *sides[1]));
              // the least-squares factor particle / closure over each band's compared points; it agrees
              // with 1 within Student's threshold for the replicas' scatter
              JsonObject bands;
              for (const coupling::KnudsenBand band : coupling::knudsen_bands)
                {
                  std::vector<bool> mask(y.size());
                  for (std::size_t i = 0; i < y.size(); ++i)
                    mask[i] = cmp.use[i] && coupling::in_band(band, cmp.knudsen[i]);
                  bands.set(coupling::name(band), figures(s, test, mask));
                }
              JsonObject j = figures(s, test, cmp.use);
              j.set("threshold", t);
              j.set("bands", bands);
              tests.set(test, j);
            }
          out.set(family, tests);
        }
      return out;
    }
  } // namespace

  /// The study's header and the particle side of summary.json.
  void particle_summary(JsonObject &summary, const Study &st, const Combined &c, const Compared &cmp, Hdf5File &h5)
  {
    const Fields &f = cmp.f();
    summary.set("study", st.kind);
    summary.set("replicas", st.replicas);
    summary.set("N", st.particles.n);
    summary.set("restitution", st.particles.restitution);
    summary.set("comparison_width", st.comparison_width);
    summary.set("kernel", coupling::kernel_names.name(st.particles.cg_kernel));
    summary.set("threshold", st.threshold);
    double cpu = 0;
    for (double s : c.wall_seconds)
      cpu += s;
    summary.set("particle_wall_seconds", cpu);
    summary.set("particle_collisions", c.collisions);
    summary.set("particle_simulated_time", c.simulated_time); // summed over the replicas
    summary.set("y_reference", cmp.y_reference);
    summary.set("particle_walls", particle_walls_json(st, c, cmp));
    double kn_max = 0;
    for (std::size_t i = 0; i < cmp.points(); ++i)
      if (cmp.use[i] && std::isfinite(cmp.knudsen[i]))
        kn_max = std::max(kn_max, cmp.knudsen[i]);
    summary.set("particle_knudsen_max_compared", kn_max);
    // where the collisional part of the normal stress crosses one half (the seed's collisional
    // against ballistic transport; its flat channel's critical height near 6 sigma)
    summary.set("particle_collisional_share_crossings",
                coupling::crossings(f.y, f.collisional_share.mean, 0.5, cmp.use));
    JsonObject wl;
    wl.set("anisotropy_level", coupling::wall_layer_anisotropy);
    wl.set("bottom_edge", cmp.layers.bottom_edge);
    wl.set("top_edge", cmp.layers.top_edge);
    summary.set("particle_wall_layers", wl);
    const coupling::ProfileMinimum minimum =
      coupling::profile_minimum(f.y, f.temperature.mean, f.temperature.error, cmp.use);
    // beta above the minimum per replica, over the same points: the profile's points are correlated
    // over the kernel's width, so the replicas' scatter is the error, not the fit's
    std::vector<double> replica_beta;
    for (const auto &l : c.local)
      replica_beta.push_back(coupling::density_power_law_above(minimum, l.density, l.temperature, {}, {}, cmp.use).beta);
    summary.set("particle_temperature_minimum",
                minimum_json(minimum, cmp.knudsen,
                             coupling::density_power_law_above(minimum, f.density.mean, f.temperature.mean,
                                                               f.density.error, f.temperature.error, cmp.use),
                             replica_beta.size() >= 3 ? mean_of_independent(replica_beta).error : nan));
    summary.set("particle_sonine_a2", estimate(replica_scalar(c, scenes::keys::slab_sonine_a2)));
    summary.set("local_tests", local_tests(st, c, cmp, h5));
  }
} // namespace granscale::app::profile_analysis
