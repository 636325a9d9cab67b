// The homogeneous particle scenes of the seed paper: free cooling
// (`homogeneous_cooling`) and the randomly driven gas in a Kramers bath
// (`homogeneous_driven`), in 1, 2 and 3 dimensions, periodic boundaries.
//
// This is plain data plus one function: the command-line driver fills the
// settings from a .prm file (app/), tests fill them directly.
#pragma once

#include "common/json.h"
#include "common/name_table.h"
#include "coupling/kernel.h"
#include "coupling/seed_statistics.h"
#include "scenes/scene_settings.h"

#include <cstdint>
#include <string>
#include <vector>

namespace granscale::scenes
{
  /// The homogeneous scenes: a freely cooling gas, and a gas driven by a Kramers bath.
  enum class HomogeneousScene
  {
    cooling,
    driven
  };
  inline const NameTable<HomogeneousScene, 2> homogeneous_scene_names{
    "homogeneous scene",
    {{{HomogeneousScene::cooling, "homogeneous_cooling"}, {HomogeneousScene::driven, "homogeneous_driven"}}}};

  /// How the initial positions are placed: random placement below packing 0.3 (auto), or always
  /// random, or the densest lattice.
  enum class Placement
  {
    automatic,
    random,
    lattice
  };
  inline const NameTable<Placement, 3> placement_names{
    "initial placement", {{{Placement::automatic, "auto"}, {Placement::random, "random"}, {Placement::lattice, "lattice"}}}};

  struct HomogeneousSceneSettings : ParticleSettings, RunSettings, SamplingSettings, DynamicsSettings
  {
    HomogeneousScene scene = HomogeneousScene::driven;
    int dimension = 2;

    // particles, besides ParticleSettings
    double packing_fraction = 0.1;
    Placement placement = Placement::automatic;
    double melting_collisions = 10.0; ///< elastic collisions per particle before t = 0

    // Kramers bath (homogeneous_driven only)
    double bath_temperature = 1.0;
    double damping_time = 100.0;
    double kick_interval = 0.0;  ///< dt_kick; 0: the measured rule of bath_kick_interval

    // The seed's statistics of every sample (coupling/statistics.h); 0 cells / 0 radii: off.
    int cluster_cells = 0;            ///< cells per side for P(m) and T_g(m)
    coupling::ClusterBoxes cluster_boxes = coupling::ClusterBoxes::space; ///< where those boxes lie
    int local_tails_from = 0;         ///< the velocity tails inside boxes of at least this many (0: off)
    coupling::TailRange tail_range;   ///< |c| range of the tail fits
    bool fourier_modes = false;       ///< cooling: record the lowest density and momentum modes per sample
    /// C(R) over the periodic box; fit range of d2 0 .. 0: [4 sigma, r_max / 2]
    CorrelationSettings correlation;

    // Pressure against resolution p(w): grid coarse-graining of every sample window (dims 2, 3).
    std::vector<double> cg_widths;      ///< empty: off (the engine runs unobserved)
    coupling::KernelKind cg_kernel = coupling::KernelKind::gaussian;
    int cg_cells = 0;                   ///< cells per side of the grid; 0: box / (smallest width / 2)
    bool cg_fields = false;             ///< write the grid fields (production mean, block errors, last window)
    bool cg_slabs = false;              ///< slab profiles across the last axis (production, 10 blocks)
  };

  /// The bath's kick interval that `settings` implies: the one set, or the measured rule
  /// 0.02 sqrt(tau_b t_mft), at most t_mft and tau_b / 4, with t_mft the Enskog mean free time at
  /// T_b (its splitting error: docs/performance.md, "The bath's kick interval").
  double bath_kick_interval(const HomogeneousSceneSettings &settings);

  /// The DSMC time step that `settings` implies: the one set, or 0.02 of the Enskog mean free time
  /// at the hottest temperature the gas is given (T_b or the initial one), and under a bath at most
  /// bath_kick_interval (its measured error: docs/models.md, "The DSMC gas").
  double dsmc_time_step(const HomogeneousSceneSettings &settings);

  /// Run the scene and write into `output_dir`: summary.json, output.h5 (time
  /// series), checkpoint.bin and, on request, snapshot_NNNNNN.h5.  Throws
  /// std::invalid_argument for impossible settings, std::runtime_error for
  /// I/O failures.  Returns the summary.
  JsonObject run_homogeneous_scene(const HomogeneousSceneSettings &settings, const std::string &output_dir);
} // namespace granscale::scenes
