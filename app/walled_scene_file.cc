// A walled scene's settings written back as a scene file (`walled_scene_file`, app/input.h): the
// studies' per-replica files, which `granscale run` reads as any other and which repeat the replica
// alone.  Every number in its shortest form that reads back as the same double.
#include "app/input.h"

#include "app/prm_text.h"
#include "particles/walls.h"
#include "scenes/walled_scene.h"

#include <string>
#include <utility>
#include <vector>

namespace granscale::app
{
  namespace
  {
    /// A number in its shortest form that reads back as the same double.
    std::string exact(double x) { return shortest_text(x); }

    std::string exact_list(const std::vector<double> &values)
    {
      std::string s;
      for (double v : values)
        s += (s.empty() ? "" : ", ") + exact(v);
      return s;
    }

    /// `set NAME = VALUE` lines of one subsection.
    std::string section(const std::string &name, const std::vector<std::pair<std::string, std::string>> &entries)
    {
      std::string s = "subsection " + name + "\n";
      for (const auto &[entry, value] : entries)
        s += "  set " + entry + " = " + value + "\n";
      return s + "end\n";
    }
  } // namespace

  std::string walled_scene_file(const scenes::WalledSceneSettings &s, double acceleration, double inclination_degrees,
                                const std::string &output_dir)
  {
    const bool channel = s.scene == scenes::WalledScene::inclined_channel;
    if (s.scene == scenes::WalledScene::dlk_thermal_wall || s.dimension != 2)
      throw std::invalid_argument("walled_scene_file: a 2D bed or channel only");
    const auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
    std::string text = "# The particle scene of one replica of a study; `granscale run` on this file repeats it.\n";
    text += "set Scene = " + std::string(scenes::walled_scene_names.name(s.scene)) + "\n";
    if (!channel)
      text += "set Dimension = 2\n";
    text += "set Output directory = " + output_dir + "\n";
    text += section("Particles", {{"Number of particles", std::to_string(s.n)},
                                  {"Diameter", exact(s.diameter)},
                                  {"Restitution", exact(s.restitution)},
                                  {"Collapse time", exact(s.collapse_time)},
                                  {"Initial temperature", exact(s.initial_temperature)}});
    text += section("Box", {{channel ? "Length" : "Width", exact(s.width)}, {"Height", exact(s.height)}});
    text += section("Gravity", {{"Acceleration", exact(acceleration)}, {"Inclination", exact(inclination_degrees)}});
    using namespace particles;
    const auto *flat_lid = std::get_if<FlatWall>(&s.top);
    const auto *thermal_lid = std::get_if<ThermalWall>(&s.top);
    if (channel)
      {
        const auto *bumps = std::get_if<BumpyFloor>(&s.bottom);
        const auto *flat = std::get_if<FlatWall>(&s.bottom);
        if (bumps == nullptr && flat == nullptr)
          throw std::invalid_argument("walled_scene_file: a channel's floor is bumpy or flat");
        const BumpyFloor entries = bumps ? *bumps : BumpyFloor(flat->restitution, 1.0, 1.0);
        text += section("Floor", {{"Kind", wall_name(s.bottom)},
                                  {"Bump diameter", exact(entries.bump_diameter)},
                                  {"Bump spacing", exact(entries.spacing)},
                                  {"Restitution", exact(entries.restitution)},
                                  {"Tangential restitution", exact(flat ? flat->tangential : 1.0)}});
        if (flat_lid == nullptr)
          throw std::invalid_argument("walled_scene_file: a channel's lid is flat");
        text += section("Lid", {{"Restitution", exact(flat_lid->restitution)},
                                {"Tangential restitution", exact(flat_lid->tangential)}});
      }
    else
      {
        if (const auto *thermal = std::get_if<ThermalWall>(&s.bottom))
          text += section("Floor", {{"Kind", "thermal"}, {"Temperature", exact(thermal->temperature)}});
        else if (const FloorMotion *motion = floor_motion(s.bottom))
          text += section("Floor", {{"Kind", wall_name(s.bottom)},
                                    {"Amplitude", exact(motion->amplitude)},
                                    {"Frequency", exact(motion->frequency)},
                                    {"Restitution", exact(motion->restitution)}});
        else
          throw std::invalid_argument("walled_scene_file: a bed's floor is thermal or vibrating");
        if (thermal_lid != nullptr)
          text += section("Lid", {{"Kind", "thermal"}, {"Temperature", exact(thermal_lid->temperature)}});
        else if (flat_lid != nullptr && flat_lid->tangential == 1.0)
          text += section("Lid", {{"Kind", "flat"}, {"Restitution", exact(flat_lid->restitution)}});
        else
          throw std::invalid_argument("walled_scene_file: a bed's lid is flat and smooth, or thermal");
      }
    text += section("Run", {{"End time", exact(s.end_time)},
                            {"Transient", exact(s.transient)},
                            {"Seed", std::to_string(s.seed)},
                            {"Quiet", flag(s.quiet)},
                            {"Checkpoint interval", exact(s.checkpoint_interval)},
                            {"Keep checkpoint", flag(s.keep_checkpoint)},
                            {"Sample interval", exact(s.sample_interval)},
                            {"Maximum collisions", std::to_string(s.max_collisions)},
                            {"Snapshot interval", exact(s.snapshot_interval)},
                            {"Event log", flag(s.event_log)},
                            {"Sort interval", std::to_string(s.sort_interval)},
                            {"Profile bin", exact(s.profile_bin)},
                            {"Profile minimum solid fraction", exact(s.profile_minimum_solid_fraction)}});
    text += section("Coarse graining", {{"Widths", exact_list(s.cg_widths)},
                                        {"Kernel", coupling::kernel_names.name(s.cg_kernel)},
                                        {"Bin", exact(s.cg_bin)},
                                        {"Blocks", std::to_string(s.cg_blocks)},
                                        {"Grid cell size", exact(s.cg_grid)}});
    text += section("Statistics", {{"Slab positions", exact_list(s.slab_positions)},
                                   {"Slab thickness", exact(s.slab_thickness)},
                                   {"Correlation radius min", exact(s.correlation.r_min)},
                                   {"Correlation radius max", exact(s.correlation.r_max)},
                                   {"Correlation radii", std::to_string(s.correlation.radii)},
                                   {"Fit min", exact(s.correlation.fit_min)},
                                   {"Fit max", exact(s.correlation.fit_max)},
                                   {"Velocity slab width", exact(s.velocity_slab)},
                                   {"Tail fit range", exact(s.tail_range.min) + ", " + exact(s.tail_range.max)},
                                   {"Lateral modes", std::to_string(s.lateral_modes)},
                                   {"Lateral mode slab", exact(s.lateral_slab)},
                                   {"Cluster box size", exact(s.cluster_box)},
                                   {"Global correlation", flag(s.global_correlation)}});
    return text;
  }
} // namespace granscale::app
