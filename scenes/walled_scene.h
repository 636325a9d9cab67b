// Scenes with walls along one axis (the last one: x in 1D, y in 2D, z in 3D),
// periodic along the others:
//  - `dlk_thermal_wall`: the Du-Li-Kadanoff gas, N rods on [0, L] with a
//    thermal wall at 0 and a reflecting wall at L, no gravity;
//  - `vibrated_bed`: a bed under gravity g along -axis on a driving floor
//    (thermal, zero-amplitude vibrating, finite-amplitude or stochastic),
//    with a flat inelastic lid at the given height;
//  - `inclined_channel` (2D): gravity with a component along the flow (+x),
//    a bumpy floor of fixed disks and a flat inelastic lid.
// Plain data plus one function, like homogeneous_scene.h.
#pragma once

#include "common/json.h"
#include "common/name_table.h"
#include "coupling/kernel.h"
#include "coupling/statistics.h"
#include "particles/geometry.h"
#include "scenes/scene_settings.h"

#include <cstdint>
#include <string>
#include <vector>

namespace granscale::scenes
{
  /// The walled scenes: the Du-Li-Kadanoff gas between a thermal and an elastic wall, the
  /// vibrated bed, the inclined channel.
  enum class WalledScene
  {
    dlk_thermal_wall,
    vibrated_bed,
    inclined_channel
  };
  inline const NameTable<WalledScene, 3> walled_scene_names{"walled scene",
                                                            {{{WalledScene::dlk_thermal_wall, "dlk_thermal_wall"},
                                                              {WalledScene::vibrated_bed, "vibrated_bed"},
                                                              {WalledScene::inclined_channel, "inclined_channel"}}}};

  struct WalledSceneSettings : ParticleSettings, RunSettings, SamplingSettings, DynamicsSettings
  {
    WalledSceneSettings() { n = 500; }
    WalledScene scene = WalledScene::vibrated_bed;
    int dimension = 2;
    double width = 20.0;  ///< periodic extent of each other axis (not used in 1D)
    double height = 50.0; ///< extent along the walled axis
    double gravity = 0.0;       ///< along -axis
    double gravity_along = 0.0; ///< along +x (axis 0), the flow direction of the inclined channel
    particles::Wall bottom, top;

    double profile_bin = 1.0; ///< bin width of the profiles along the walled axis
    /// the profiles' bins below this solid fraction are left out of the temperature minimum's analysis
    double profile_minimum_solid_fraction = 1e-3;

    // Streaming coarse-graining across the walled axis (coupling/slab_fields.h), over the
    // production windows; empty widths: off (and the engine runs without an observer).
    std::vector<double> cg_widths;
    coupling::KernelKind cg_kernel = coupling::KernelKind::gaussian;
    double cg_bin = 0.0;                ///< fine bin; 0: the smallest width / 5
    int cg_blocks = 10;                 ///< blocks of production windows for the error bars
    /// Grid coarse-graining across the walls as well (every direction resolved; dimensions 2 and 3):
    /// the cell side of the grid, 0: off.  The grid extends beyond the walls by the widest kernel's reach.
    double cg_grid = 0.0;

    // The seed's slab-conditioned correlation integral C_dy(y, R) (coupling/statistics.h) at the
    // end of every production sample, in slabs of thickness slab_thickness centred on
    // slab_positions; empty positions: off.
    std::vector<double> slab_positions;
    double slab_thickness = 2.0;
    /// The radii of C_dy and of the global C(R); fit range 0 .. 0: [2 sigma, r_max]
    CorrelationSettings correlation{1.0, 8.0, 12, 0.0, 0.0};
    /// Velocity distributions per slab of this width along the walled axis, each sample's components
    /// rescaled by the slab's own mean velocity and temperature, with tail fits (0: off).
    double velocity_slab = 0.0;
    coupling::TailRange tail_range; ///< |c| range of the slabs' tail fits
    /// Convection rolls: the lateral Fourier modes m = 1..lateral_modes of the walled velocity in
    /// slabs of lateral_slab along the walled axis, their power over the production samples beyond
    /// the particles' own noise (coupling/lateral_modes.h; 0: off).
    int lateral_modes = 0;
    double lateral_slab = 2.0;
    /// The intermittent state (scenes/measurements/intermittency.h): cells of about this side
    /// (0: off).
    double intermittency_cell = 0.0;
    /// The seed's cluster statistics: P(m) and T_g(m) over boxes of about this side (a whole
    /// number per axis) in rows across the walls, against the mixture of the rows' Poisson laws
    /// (0: off).
    double cluster_box = 0.0;
    /// The global correlation integral C(R) and d2 over the whole domain (walls not periodic), with
    /// the slabs' radii and fit range.
    bool global_correlation = false;
  };

  /// Run and write summary.json and output.h5 (time series and profiles) into
  /// `output_dir`; returns the summary.  std::invalid_argument for settings
  /// that cannot be set up.
  JsonObject run_walled_scene(const WalledSceneSettings &settings, const std::string &output_dir);
} // namespace granscale::scenes
