// Output of the steady 1D solvers: summary.json, profiles.h5, profiles.vtu
// (documented in docs/outputs.md).  No deal.II here.
#include "common/files.h"
#include "common/hdf5_file.h"
#include "continuum/scene_names.h"
#include "continuum/steady_1d.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granscale::continuum
{
  namespace
  {
    /// The profiles as written (profiles.h5 and profiles.vtu alike), the names those of the
    /// particles' profiles.
    struct ProfileField
    {
      const char *name;
      const std::vector<double> *values;
      const char *description;
    };
    std::vector<ProfileField> profile_fields(const Steady1dSolution &s)
    {
      return {{"density", &s.n, "number density n"},
              {"solid_fraction", &s.nu, "solid fraction nu"},
              {"temperature", &s.T, "granular temperature T"},
              {"velocity", &s.u, "flow velocity u along x (0 for a bed)"},
              {"pressure", &s.p, "pressure p"},
              {"heat_flux", &s.q, "upward heat flux q = -kappa T' - mu n'"},
              {"viscosity", &s.eta, "shear viscosity eta"},
              {"conductivity", &s.kappa, "thermal conductivity kappa"},
              {"heat_flux_coefficient", &s.mu, "coefficient mu of the density gradient in the heat flux"}};
    }

    void write_vtu(const std::string &path, const Steady1dSolution &s)
    {
      std::ostringstream o;
      o.precision(12);
      const std::size_t n = s.y.size();
      o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n<UnstructuredGrid>\n"
        << "<Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << (n > 0 ? n - 1 : 0) << "\">\n"
        << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (double y : s.y)
        o << "0 " << y << " 0\n";
      o << "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
      for (std::size_t k = 0; k + 1 < n; ++k)
        o << k << " " << k + 1 << "\n";
      o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
      for (std::size_t k = 0; k + 1 < n; ++k)
        o << 2 * (k + 1) << "\n";
      o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
      for (std::size_t k = 0; k + 1 < n; ++k)
        o << "3\n";
      o << "</DataArray>\n</Cells>\n<PointData>\n";
      auto field = [&](const char *name, const std::vector<double> &v) {
        o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
        for (double x : v)
          o << x << "\n";
        o << "</DataArray>\n";
      };
      for (const ProfileField &f : profile_fields(s))
        field(f.name, *f.values);
      o << "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
      write_file_atomically(path, o.str());
    }
  } // namespace

  JsonObject run_steady_1d(const Steady1dSettings &s, const std::string &output_dir)
  {
    return write_steady_1d(s, solve_steady_1d(s), output_dir);
  }

  JsonObject write_steady_1d(const Steady1dSettings &s, const Steady1dSolution &sol, const std::string &output_dir)
  {
    const bool channel = s.problem == Steady1dSettings::Problem::inclined_channel;
    JsonObject j;
    j.set("scene", continuum_scene_names.name(channel ? ContinuumScene::inclined_channel_1d : ContinuumScene::vibrated_bed_1d));
    j.set("model", "continuum");
    j.set("dimension", 2);
    j.set("closure", closure_names.name(s.closure.kind));
    j.set("radial_distribution", radial_distribution_names.name(s.closure.radial_distribution));
    j.set("restitution", s.closure.restitution);
    j.set("sonine_a2", sonine_a2(s.closure));
    j.set("bottom", wall_kind_names.name(s.bottom.kind));
    j.set("top", wall_kind_names.name(s.top.kind));
    j.set("converged", sol.converged);
    j.set("message", sol.message);
    j.set("newton_iterations", static_cast<std::int64_t>(sol.newton_iterations));
    j.set("continuation_steps", static_cast<std::int64_t>(sol.continuation_steps));
    j.set("final_residual", sol.residual);
    j.set("log_overshoot", sol.log_overshoot);
    j.set("log_overshoot_y", sol.log_overshoot_y);
    j.set("dofs", static_cast<std::int64_t>(sol.dofs));
    j.set("cells", static_cast<std::int64_t>(sol.cells));
    j.set("element_degree", s.degree);
    j.set("wall_seconds", sol.wall_seconds);
    j.set("mass_per_width", s.mass_per_width);
    if (sol.converged && !sol.y.empty())
      {
        j.set("mass_integral", sol.mass);
        const auto tmin = std::min_element(sol.T.begin(), sol.T.end());
        j.set("temperature_bottom", sol.T.front());
        j.set("temperature_top", sol.T.back());
        j.set("temperature_minimum", *tmin);
        j.set("height_of_temperature_minimum", sol.y[tmin - sol.T.begin()]);
        j.set("solid_fraction_bottom", sol.nu.front());
        j.set("solid_fraction_maximum", *std::max_element(sol.nu.begin(), sol.nu.end()));
        j.set("pressure_bottom", sol.p.front());
        double first = 0, mass = 0;
        for (std::size_t k = 0; k + 1 < sol.y.size(); ++k)
          {
            const double h = sol.y[k + 1] - sol.y[k];
            mass += 0.5 * h * (sol.n[k] + sol.n[k + 1]);
            first += 0.5 * h * (sol.n[k] * sol.y[k] + sol.n[k + 1] * sol.y[k + 1]);
          }
        j.set("centre_of_mass_height", first / mass);
        j.set("energy_input_bottom", sol.energy_in_bottom);
        j.set("energy_loss_top", sol.energy_out_top);
        j.set("collisional_dissipation", sol.dissipation);
        j.set("viscous_heating", sol.viscous_heating);
        const double scale = std::abs(sol.energy_in_bottom) + std::abs(sol.energy_out_top) + sol.dissipation +
                             sol.viscous_heating;
        j.set("energy_balance_relative_residual",
              (sol.energy_in_bottom + sol.viscous_heating - sol.dissipation - sol.energy_out_top) /
                (scale > 0 ? scale : 1.0));
        if (channel)
          {
            j.set("slip_velocity", sol.u.front());
            j.set("surface_velocity", sol.u.back());
            j.set("shear_traction_bottom", sol.shear_traction_bottom);
          }
      }
    if (!output_dir.empty())
      {
        make_directories(output_dir);
        j.write(output_dir + "/summary.json");
        if (sol.converged)
          {
            Hdf5File h5(output_dir + "/profiles.h5");
            h5.write("/profiles/position", sol.y);
            for (const ProfileField &f : profile_fields(sol))
              {
                h5.write(std::string("/profiles/") + f.name, *f.values);
                h5.attribute(std::string("/profiles/") + f.name, "description", f.description);
              }
            h5.attribute("/profiles", "description",
                         "steady continuum profiles against the height y (position), the names those of the "
                         "particles' profiles (docs/outputs.md)");
            h5.close();
            write_vtu(output_dir + "/profiles.vtu", sol);
          }
      }
    return j;
  }
} // namespace granscale::continuum
