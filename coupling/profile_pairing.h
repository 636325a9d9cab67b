// The pairing of a walled particle scene (a bed, a channel) with its steady
// 1D continuum problem: where the continuum's [0, H] lies among the particle
// centres, which continuum problem the particle scene poses, the continuum
// profile put on the particle data's resolution (the same kernel, and the
// bonds from the wall contacts to the centres that the particle stress
// holds), what the particles' measured floor data give the continuum's floor,
// the wall laws at the particles' own state, and the local constitutive tests
// of a closure over replicas.  No files and no deal.II: app/study.cc reads the
// runs and writes study.h5 and summary.json; docs/models.md, "Paired studies".
#pragma once

#include "continuum/steady_1d.h"
#include "coupling/compare.h"
#include "coupling/kernel.h"
#include "coupling/local_terms.h"

#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace granscale::coupling
{
  /// Where the two descriptions of one scene meet.
  struct ProfilePairing
  {
    bool channel = false;      ///< the inclined channel (u and the shear stress are compared too)
    bool lid_contacts = true;  ///< false for an open top (no contacts, no bonds)
    double diameter = 1;
    double gravity_along = 0;  ///< the channel's g sin(phi) along the flow
    double y_floor = 0.5;      ///< particle coordinate of the continuum's y = 0
    double y_top = 0;          ///< particle coordinate of the continuum's y = H
    double floor_bond = 0.5;   ///< extent along y of the bonds from the floor contacts to the centres
    /// The floor's temperature where it has one (thermal, stochastic), NaN otherwise.
    double floor_wall_temperature = std::numeric_limits<double>::quiet_NaN();
    KernelKind kernel = KernelKind::gaussian; ///< the comparison kernel of the particle data

    /// The continuum's height, y_top - y_floor.
    double height() const { return y_top - y_floor; }
  };

  /// The pairing of a scene of height `height` (floor plane to lid) between the continuum walls
  /// `bottom` and `top`: the centres reach from sigma/2 above a flat floor to sigma/2 below the lid;
  /// over bumps the continuum's floor is the mean height of a contact with a bump, for contact
  /// angles uniform in |beta| < beta_max, sin(beta_max) = spacing / (sigma + bump diameter).
  ProfilePairing profile_pairing(bool channel, const continuum::WallModel &bottom, const continuum::WallModel &top,
                                 double diameter, double height, double gravity_along, KernelKind kernel);

  /// The continuum problem the particle scene poses: `base` (closure family, wall models, numerics)
  /// with the pairing's height, the particles' mass per unit width, gravity and the particles' own
  /// restitution and diameter.
  continuum::Steady1dSettings continuum_problem(const ProfilePairing &pairing, continuum::Steady1dSettings base,
                                                double restitution, double gravity, double inclination_degrees,
                                                double mass_per_width);

  /// A continuum solution on the particle data's points: smoothed with the comparison kernel at
  /// `width`, the stress extended by the wall bonds (p in the yy component, p / d in the mean
  /// normal stress; the channel's shear stress from the weight along the slope above y).
  struct ModelOnParticles
  {
    std::vector<double> density, temperature, pressure, pressure_yy, velocity, shear_stress;
    std::vector<double> knudsen; ///< the raw (unsmoothed) model's local Knudsen number
  };
  ModelOnParticles smooth_model(const ProfilePairing &pairing, const continuum::Steady1dSolution &sol,
                                const std::vector<double> &at, double width);

  /// The continuum solution's y in particle coordinates.
  std::vector<double> particle_coordinates(const ProfilePairing &pairing, const continuum::Steady1dSolution &sol);

  /// The particles' floor data as the continuum's floor sees them.  The floor's power is the change
  /// of the whole kinetic energy; the continuum's wall flux is that of the fluctuation energy, which
  /// also receives the work of the wall traction on the slipping gas: q_fluct = q_total + u_s tau
  /// (the same for a bed, where u = 0).  In a channel the measured slip is fed too, as the friction
  /// coefficient tau / u_s of the bumps (the traction itself is fixed by the momentum balance).
  /// `velocity` and `use` on the particle points: the slip is u at the first compared point.
  struct MeasuredFloor
  {
    double fluctuation_energy_flux = 0;
    double friction = std::numeric_limits<double>::quiet_NaN(); ///< channels only
  };
  MeasuredFloor measured_floor(const ProfilePairing &pairing, double floor_energy_flux, double wall_shear_traction,
                               const std::vector<double> &velocity, const std::vector<bool> &use);

  /// The wall laws at the particles' own state at each wall (the wall's measured normal stress,
  /// T and the slip at the first and the last compared point): the law itself against the
  /// measured flux, free of the continuum's state there.
  struct WallLawsAtParticleState
  {
    double floor_fluctuation_energy_flux = 0;
    double wall_shear_traction = 0; ///< channels
    double lid_energy_flux = std::numeric_limits<double>::quiet_NaN(); ///< out of the gas; NaN for an open top
  };
  WallLawsAtParticleState wall_laws_at_particle_state(const ProfilePairing &pairing, continuum::WallModel bottom,
                                                      continuum::WallModel top, continuum::WallModel::Level level,
                                                      double floor_pressure, double lid_pressure,
                                                      double floor_temperature, double floor_slip,
                                                      double lid_temperature, double lid_slip);

  /// Comparison/Continuum mass = bulk: rescale the mass of `s` until the smoothed continuum holds
  /// the particles' mass `density` on the points `inside` (outside the wall layers); at most 10
  /// rescalings, to a relative 1e-7.  `solve` is the continuum solver; `s.mass_per_width` is
  /// updated, the solution's wall_seconds are those of all solves.  std::runtime_error if no point
  /// is inside.
  continuum::Steady1dSolution
  solve_with_bulk_mass(continuum::Steady1dSettings &s,
                       const std::function<continuum::Steady1dSolution(const continuum::Steady1dSettings &)> &solve,
                       const ProfilePairing &pairing, const std::vector<double> &y, const std::vector<double> &density,
                       const std::vector<bool> &inside, double width);

  /// Boundary data = layer_edges: the bulk problem between the edges of the walls' Knudsen layers,
  /// `distance` inside each end of the pairing (y_a = y_floor + distance, y_b = y_top - distance),
  /// narrowed to the longest run of compared points in the hydrodynamic band of the particles' own
  /// local Knudsen number between them (a bed's dilute top is no place to hold a temperature),
  /// with the particles' temperature (at the comparison width) held at both edges and the
  /// continuum's mass matched to the particles' on the compared points between them that lie at
  /// least a kernel support inside (solve_with_bulk_mass on `inside`).  A test of the bulk closure
  /// free of every wall law: what fails here fails in the bulk (docs/models.md, "Paired studies").
  struct LayerEdgeProblem
  {
    ProfilePairing pairing;              ///< the pairing of the bulk domain [y_a, y_b] (no wall bonds)
    continuum::Steady1dSettings settings; ///< height y_b - y_a, held temperatures, a first mass
    std::vector<bool> inside;            ///< the compared points at least a kernel support inside
    bool bottom_by_knudsen = false, top_by_knudsen = false; ///< an edge moved inward to the hydrodynamic band
  };
  /// std::invalid_argument if the edges leave no compared point between them, or the particles'
  /// temperature at an edge is not a positive number; channels are refused (the bed's problem only).
  LayerEdgeProblem layer_edge_problem(const ProfilePairing &pairing, continuum::Steady1dSettings base, double distance,
                                      const std::vector<double> &y, const std::vector<double> &density,
                                      const std::vector<double> &temperature, const std::vector<double> &knudsen,
                                      const std::vector<bool> &use, double width);

  /// A local test over a set of points: the least-squares factor particles / closure and whether it
  /// agrees with 1 within `threshold` of its errors (Student's, for the replicas' scatter).
  struct LocalTestFigures
  {
    int compared_points = 0;
    Factor factor;
    const char *verdict = "not compared";
  };
  LocalTestFigures local_test_figures(const std::vector<std::vector<double>> &particle,
                                      const std::vector<std::vector<double>> &model, const std::vector<bool> &use,
                                      double threshold);

  /// Every replica's local terms of one closure (coupling/local_terms.h) as one set per term, the
  /// replicas in order.
  struct LocalTermSets
  {
    std::vector<std::vector<double>> heat_flux, fourier, fourier_mu, dissipation, cooling, pressure,
      equation_of_state, shear_stress, newton;
    /// The particles' and the closure's sides of a test of local_test_names.
    std::array<const std::vector<std::vector<double>> *, 2> sides(const std::string &test) const;
  };
  LocalTermSets local_term_sets(const std::vector<LocalProfiles> &replicas, const continuum::ClosureSettings &closure,
                                const std::vector<double> &floor_fluxes, double stencil);
} // namespace granscale::coupling
