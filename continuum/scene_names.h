// The names of the continuum scenes (Scene = NAME in a parameter file, "scene" in summary.json).
// No deal.II here.
#pragma once

#include "common/name_table.h"

namespace granscale::continuum
{
  enum class ContinuumScene
  {
    homogeneous_0d,      ///< the homogeneous gas, free or in a Kramers bath (ARKODE)
    vibrated_bed_1d,     ///< steady (and transient) profiles of a bed
    inclined_channel_1d, ///< steady fully developed channel flow
    periodic_box,        ///< 2D/3D Navier-Stokes in a periodic box (p4est, PETSc, IDA)
    vibrated_bed_navier_stokes ///< the 1D bed as a 2D Navier-Stokes problem of finite width
  };

  inline const NameTable<ContinuumScene, 5> continuum_scene_names{
    "continuum scene",
    {{{ContinuumScene::homogeneous_0d, "homogeneous_0d"},
      {ContinuumScene::vibrated_bed_1d, "vibrated_bed_1d"},
      {ContinuumScene::inclined_channel_1d, "inclined_channel_1d"},
      {ContinuumScene::periodic_box, "periodic_box"},
      {ContinuumScene::vibrated_bed_navier_stokes, "vibrated_bed_navier_stokes"}}}};
} // namespace granscale::continuum
