#include "coupling/profile_pairing.h"

#include "coupling/wall_pairing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granscale::coupling
{
  namespace
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
  }

  ProfilePairing profile_pairing(bool channel, const continuum::WallModel &bottom, const continuum::WallModel &top,
                                 double diameter, double height, double gravity_along, KernelKind kernel)
  {
    using K = continuum::WallModel::Kind;
    ProfilePairing p;
    p.channel = channel;
    p.diameter = diameter;
    p.gravity_along = gravity_along;
    p.kernel = kernel;
    if (channel && bottom.kind == K::bumpy)
      {
        const double reach = std::get<particles::BumpyFloor>(particle_wall(bottom)).reach(diameter);
        const double beta_max = std::asin(std::min(1.0, bottom.bump_spacing / (diameter + bottom.bump_diameter)));
        p.y_floor = reach * std::sin(beta_max) / beta_max;
        p.floor_bond = 0.5 * diameter * std::sin(beta_max) / beta_max;
      }
    else
      {
        p.y_floor = 0.5 * diameter;
        p.floor_bond = 0.5 * diameter;
      }
    p.y_top = height - 0.5 * diameter;
    p.lid_contacts = top.kind != K::open;
    if (bottom.kind == K::thermal || bottom.kind == K::stochastic)
      p.floor_wall_temperature = continuum::wall_temperature(bottom);
    return p;
  }

  continuum::Steady1dSettings continuum_problem(const ProfilePairing &pairing, continuum::Steady1dSettings base,
                                                double restitution, double gravity, double inclination_degrees,
                                                double mass_per_width)
  {
    base.problem = pairing.channel ? continuum::Steady1dSettings::Problem::inclined_channel
                                   : continuum::Steady1dSettings::Problem::vibrated_bed;
    base.closure.dimension = 2;
    base.closure.restitution = restitution;
    base.closure.diameter = pairing.diameter;
    base.gravity = gravity;
    base.inclination_degrees = inclination_degrees;
    base.height = pairing.height();
    base.mass_per_width = mass_per_width;
    return base;
  }

  std::vector<double> particle_coordinates(const ProfilePairing &pairing, const continuum::Steady1dSolution &sol)
  {
    std::vector<double> y(sol.y);
    for (double &v : y)
      v += pairing.y_floor;
    return y;
  }

  ModelOnParticles smooth_model(const ProfilePairing &pairing, const continuum::Steady1dSolution &sol,
                                const std::vector<double> &at, double width)
  {
    const Kernel kernel(pairing.kernel, width);
    const std::vector<double> y = particle_coordinates(pairing, sol);
    std::vector<double> nT(sol.y.size()), momentum(sol.y.size());
    for (std::size_t i = 0; i < y.size(); ++i)
      {
        nT[i] = sol.n[i] * sol.T[i];
        momentum[i] = pairing.channel ? sol.n[i] * sol.u[i] : 0.0;
      }
    ModelOnParticles m;
    m.density = smooth_profile(y, sol.n, kernel, at);
    const auto snT = smooth_profile(y, nT, kernel, at);
    const auto smomentum = smooth_profile(y, momentum, kernel, at);
    // The particle stress includes the bonds from each wall contact point to the centre
    // (coupling/slab_observer.h); they carry the wall's force across the bond's extent beyond
    // the centres' reach: sigma/2 at a flat wall, (sigma/2) <cos beta> at the bumps.  Extend the
    // continuum stress by them so that both sides hold the same stress near a wall (an open top
    // has no contacts).  A flat wall's bonds are normal to it: p in the yy component, p / d in
    // the mean normal stress; the bumps' bonds also carry the wall's shear traction.
    const auto with_bonds = [&](const std::vector<double> &values, double share) {
      std::vector<double> ye{y.front() - pairing.floor_bond, y.front()},
        ve{share * values.front(), share * values.front()};
      ye.insert(ye.end(), y.begin() + 1, y.end());
      ve.insert(ve.end(), values.begin() + 1, values.end());
      if (pairing.lid_contacts)
        {
          ve.back() = share * values.back();
          ye.push_back(y.back() + 0.5 * pairing.diameter);
          ve.push_back(share * values.back());
        }
      return smooth_profile(ye, ve, kernel, at);
    };
    m.pressure_yy = with_bonds(sol.p, 1.0);
    m.pressure = with_bonds(sol.p, 0.5);
    m.temperature.resize(at.size());
    m.velocity.resize(at.size());
    for (std::size_t i = 0; i < at.size(); ++i)
      {
        m.temperature[i] = m.density[i] > 0 ? snT[i] / m.density[i] : nan;
        m.velocity[i] = m.density[i] > 0 ? smomentum[i] / m.density[i] : nan;
      }
    const auto kn =
      knudsen_number(2, pairing.diameter, y, sol.n, sol.T, pairing.channel ? sol.u : std::vector<double>{});
    m.knudsen = interpolate(y, kn, at);
    if (pairing.channel)
      {
        // shear stress: fully developed flow carries the weight along the slope above y (the
        // smooth lid takes none); compressive-positive like the particle stress, so
        // sigma_xy = -eta du/dy = -(weight along the slope above y)
        const double gx = pairing.gravity_along;
        std::vector<double> above(y.size(), 0.0);
        for (std::size_t i = y.size() - 1; i-- > 0;)
          above[i] = above[i + 1] - 0.5 * (sol.n[i] + sol.n[i + 1]) * (y[i + 1] - y[i]) * gx;
        m.shear_stress = with_bonds(above, 1.0);
      }
    return m;
  }

  MeasuredFloor measured_floor(const ProfilePairing &pairing, double floor_energy_flux, double wall_shear_traction,
                               const std::vector<double> &velocity, const std::vector<bool> &use)
  {
    MeasuredFloor f;
    f.fluctuation_energy_flux = floor_energy_flux;
    if (pairing.channel)
      for (std::size_t i = 0; i < use.size(); ++i)
        if (use[i])
          {
            f.fluctuation_energy_flux += velocity[i] * wall_shear_traction;
            f.friction = wall_shear_traction / velocity[i];
            break;
          }
    return f;
  }

  WallLawsAtParticleState wall_laws_at_particle_state(const ProfilePairing &pairing, continuum::WallModel bottom,
                                                      continuum::WallModel top, continuum::WallModel::Level level,
                                                      double floor_pressure, double lid_pressure,
                                                      double floor_temperature, double floor_slip,
                                                      double lid_temperature, double lid_slip)
  {
    bottom.level = top.level = level;
    WallLawsAtParticleState w;
    const auto floor = continuum::wall_fluxes(bottom, 2, pairing.diameter, floor_pressure, floor_temperature,
                                              pairing.channel ? floor_slip : 0.0);
    w.floor_fluctuation_energy_flux = floor.energy_into_gas;
    w.wall_shear_traction = floor.traction;
    if (pairing.lid_contacts)
      w.lid_energy_flux = -continuum::wall_fluxes(top, 2, pairing.diameter, lid_pressure, lid_temperature,
                                                  pairing.channel ? lid_slip : 0.0)
                             .energy_into_gas;
    return w;
  }

  continuum::Steady1dSolution
  solve_with_bulk_mass(continuum::Steady1dSettings &s,
                       const std::function<continuum::Steady1dSolution(const continuum::Steady1dSettings &)> &solve,
                       const ProfilePairing &pairing, const std::vector<double> &y, const std::vector<double> &density,
                       const std::vector<bool> &inside, double width)
  {
    double particle_mass = 0;
    for (std::size_t i = 0; i < y.size(); ++i)
      if (inside[i])
        particle_mass += density[i];
    if (!(particle_mass > 0))
      throw std::runtime_error("Comparison/Continuum mass = bulk: the particle data have no compared "
                               "point outside the wall layers");
    continuum::Steady1dSolution sol = solve(s);
    double wall_seconds = sol.wall_seconds;
    for (int iteration = 0; iteration < 10 && sol.converged; ++iteration)
      {
        const ModelOnParticles mp = smooth_model(pairing, sol, y, width);
        double model_mass = 0;
        for (std::size_t i = 0; i < y.size(); ++i)
          if (inside[i])
            model_mass += mp.density[i];
        const double ratio = particle_mass / model_mass;
        if (std::abs(ratio - 1.0) < 1e-7)
          break;
        s.mass_per_width *= ratio;
        sol = solve(s);
        wall_seconds += sol.wall_seconds;
      }
    sol.wall_seconds = wall_seconds;
    return sol;
  }

  LayerEdgeProblem layer_edge_problem(const ProfilePairing &pairing, continuum::Steady1dSettings base, double distance,
                                      const std::vector<double> &y, const std::vector<double> &density,
                                      const std::vector<double> &temperature, const std::vector<double> &knudsen,
                                      const std::vector<bool> &use, double width)
  {
    if (pairing.channel)
      throw std::invalid_argument("Boundary data = layer_edges: the bulk between held temperatures is posed for "
                                  "the bed only");
    LayerEdgeProblem b;
    b.pairing = pairing;
    double ya = pairing.y_floor + distance, yb = pairing.y_top - distance;
    // the longest run of hydrodynamic compared points between the two distances
    const auto hydrodynamic = [&](std::size_t k) {
      return use[k] && y[k] >= ya && y[k] <= yb && in_band(KnudsenBand::hydrodynamic, knudsen[k]);
    };
    std::size_t best_first = 0, best_count = 0;
    for (std::size_t i = 0; i < y.size();)
      {
        if (!hydrodynamic(i))
          {
            ++i;
            continue;
          }
        std::size_t j = i;
        while (j < y.size() && hydrodynamic(j))
          ++j;
        if (j - i > best_count)
          {
            best_first = i;
            best_count = j - i;
          }
        i = j;
      }
    if (best_count > 0)
      {
        const double lo = y[best_first], hi = y[best_first + best_count - 1];
        // an edge moves only where the run ends before the distance's edge (by more than a point)
        const double step = y.size() > 1 ? std::abs(y[1] - y[0]) : 0.0;
        b.bottom_by_knudsen = lo > ya + step;
        b.top_by_knudsen = hi < yb - step;
        if (b.bottom_by_knudsen)
          ya = lo;
        if (b.top_by_knudsen)
          yb = hi;
      }
    b.pairing.y_floor = ya;
    b.pairing.y_top = yb;
    b.pairing.floor_bond = 0.0;
    b.pairing.lid_contacts = false;
    const double reach = Kernel(pairing.kernel, width).support();
    b.inside.assign(y.size(), false);
    int inside = 0;
    for (std::size_t i = 0; i < y.size(); ++i)
      {
        b.inside[i] = use[i] && y[i] >= ya + reach && y[i] <= yb - reach;
        inside += b.inside[i];
      }
    if (!(yb > ya) || inside == 0)
      throw std::invalid_argument("Boundary data = layer_edges: a layer edge distance of " + std::to_string(distance) +
                                  " leaves no compared point a kernel support inside both edges");
    const std::vector<double> held = interpolate(y, temperature, {ya, yb});
    if (!(held[0] > 0) || !(held[1] > 0) || !std::isfinite(held[0]) || !std::isfinite(held[1]))
      throw std::invalid_argument("Boundary data = layer_edges: the particles' temperature at a layer edge is not "
                                  "a positive number (the edges must lie where particles pass)");
    b.settings = std::move(base);
    b.settings.height = yb - ya;
    // no wall law enters: both ends are interior heights of the gas
    b.settings.bottom = b.settings.top = continuum::WallModel{};
    b.settings.bottom.prescribed_temperature = held[0];
    b.settings.top.prescribed_temperature = held[1];
    // a first mass: the particles' density between the edges (solve_with_bulk_mass refines it)
    const std::vector<double> ends = interpolate(y, density, {ya, yb});
    std::vector<double> ym{ya}, nm{ends[0]};
    for (std::size_t i = 0; i < y.size(); ++i)
      if (y[i] > ya && y[i] < yb && std::isfinite(density[i]))
        {
          ym.push_back(y[i]);
          nm.push_back(density[i]);
        }
    ym.push_back(yb);
    nm.push_back(ends[1]);
    double mass = 0;
    for (std::size_t i = 0; i + 1 < ym.size(); ++i)
      mass += 0.5 * (nm[i] + nm[i + 1]) * (ym[i + 1] - ym[i]);
    if (!(mass > 0) || !std::isfinite(mass))
      throw std::invalid_argument("Boundary data = layer_edges: the particles' density between the layer edges "
                                  "gives no positive mass");
    b.settings.mass_per_width = mass;
    return b;
  }

  LocalTestFigures local_test_figures(const std::vector<std::vector<double>> &particle,
                                      const std::vector<std::vector<double>> &model, const std::vector<bool> &use,
                                      double threshold)
  {
    LocalTestFigures t;
    t.factor = least_squares_factor(particle, model, use);
    for (bool m : use)
      t.compared_points += m;
    t.verdict = !(t.compared_points > 0 && std::isfinite(t.factor.value) && std::isfinite(t.factor.error))
                  ? "not compared"
                : std::abs(t.factor.value - 1.0) <= threshold * t.factor.error ? "agrees"
                                                                              : "fails";
    return t;
  }

  std::array<const std::vector<std::vector<double>> *, 2> LocalTermSets::sides(const std::string &test) const
  {
    if (test == "fourier")
      return {&heat_flux, &fourier};
    if (test == "cooling")
      return {&dissipation, &cooling};
    if (test == "newton")
      return {&shear_stress, &newton};
    if (test == "equation_of_state")
      return {&pressure, &equation_of_state};
    throw std::invalid_argument("unknown local test '" + test + "'");
  }

  LocalTermSets local_term_sets(const std::vector<LocalProfiles> &replicas, const continuum::ClosureSettings &closure,
                                const std::vector<double> &floor_fluxes, double stencil)
  {
    LocalTermSets s;
    for (std::size_t k = 0; k < replicas.size(); ++k)
      {
        const LocalTerms t = local_terms(replicas[k], closure, floor_fluxes[k], stencil);
        s.heat_flux.push_back(t.heat_flux);
        s.fourier.push_back(t.fourier);
        s.fourier_mu.push_back(t.fourier_mu);
        s.dissipation.push_back(t.dissipation);
        s.cooling.push_back(t.cooling);
        s.pressure.push_back(t.pressure);
        s.equation_of_state.push_back(t.equation_of_state);
        s.shear_stress.push_back(t.shear_stress);
        s.newton.push_back(t.newton);
      }
    return s;
  }
} // namespace granscale::coupling
