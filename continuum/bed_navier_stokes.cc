// The vibrated_bed_navier_stokes continuum scene; see bed_navier_stokes.h.
#include "continuum/bed_navier_stokes.h"

#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/statistics.h"
#include "continuum/flow_output.h"
#include "continuum/profile_tools.h"
#include "continuum/scene_names.h"


#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

namespace granscale::continuum
{
  namespace
  {
    using detail::interpolate_linear;

    struct SeedMode
    {
      double k, K, phase_x, amplitude_x, amplitude_y;
    };
  } // namespace

  JsonObject run_bed_navier_stokes(const BedNavierStokesSettings &s, const std::string &output_dir,
                                   const SolutionAddition &addition)
  {
    const Steady1dSettings &bed = s.bed;
    if (!(s.flow.box[0] > 0))
      throw std::invalid_argument("the bed's width must be positive");
    // the 1D reference: the steady solver on the same bed
    const Steady1dSolution steady = solve_steady_1d(bed);
    if (s.start == BedStart::steady_1d && !steady.converged)
      throw std::invalid_argument("Initial state = steady_1d, but the 1D steady solver did not converge (" +
                                  steady.message + "): start from isothermal");
    if (s.start == BedStart::particles && (!s.flow.initial_state || s.flow.grid_cells[0] == 0))
      throw std::invalid_argument("Initial state = particles needs the particles' fields and their grid");
    std::vector<double> y0, ln_n0, ln_T0;
    if (s.start == BedStart::steady_1d)
      {
        y0 = steady.y;
        for (std::size_t i = 0; i < y0.size(); ++i)
          {
            ln_n0.push_back(std::log(steady.n[i]));
            ln_T0.push_back(std::log(steady.T[i]));
          }
      }
    else if (s.start == BedStart::isothermal)
      {
        const int points = 4001;
        for (int i = 0; i < points; ++i)
          y0.push_back(bed.height * i / (points - 1));
        if (!detail::isothermal_profile(bed, s.initial_temperature, y0, ln_n0))
          throw std::invalid_argument("no isothermal hydrostatic profile below close packing at the initial "
                                      "temperature");
        ln_T0.assign(points, std::log(s.initial_temperature));
      }

    NavierStokesSettings flow = s.flow;
    flow.dimension = 2;
    flow.closure = bed.closure;
    flow.box[1] = bed.height;
    flow.walls = true;
    flow.bottom = bed.bottom;
    flow.top = bed.top;
    flow.gravity = {{0.0, -bed.gravity * std::sin(bed.inclination_degrees * M_PI / 180.0), 0.0}};
    if (flow.grid_cells[0] == 0)
      flow.grid_cells = {{2 * flow.cells[0] * flow.degree, 2 * flow.cells[1] * flow.degree, 1}};
    const double W = flow.box[0], H = bed.height;
    std::mt19937_64 rng(s.seed);
    std::normal_distribution<double> gauss;
    std::vector<SeedMode> modes;
    double power = 0;
    for (unsigned int a = 1; a <= s.modes; ++a)
      for (unsigned int b = 1; b <= s.modes; ++b)
        {
          SeedMode m{2 * M_PI * a / W, M_PI * b / H, 2 * M_PI * std::uniform_real_distribution<double>()(rng), gauss(rng),
                     gauss(rng)};
          power += 0.25 * (m.amplitude_x * m.amplitude_x + m.amplitude_y * m.amplitude_y);
          modes.push_back(m);
        }
    const double scale = power > 0 ? s.amplitude / std::sqrt(power) : 0.0;
    if (s.start != BedStart::particles)
      flow.initial_state = [y0, ln_n0, ln_T0, modes, scale](const std::array<double, 3> &x) {
        FlowState f;
        f.n = std::exp(interpolate_linear(y0, ln_n0, x[1]));
        f.T = std::exp(interpolate_linear(y0, ln_T0, x[1]));
        const double thermal = std::sqrt(f.T);
        for (const auto &m : modes)
          {
            const double c = std::cos(m.k * x[0] + m.phase_x);
            f.u[0] += scale * thermal * m.amplitude_x * c * std::cos(m.K * x[1]);
            f.u[1] += scale * thermal * m.amplitude_y * c * std::sin(m.K * x[1]);
          }
        return f;
      };
    direct_outputs(flow, output_dir, s.write_fields);
    const NavierStokesSolution sol = solve_navier_stokes(flow);

    // the time series and the profiles' approach to their steady state
    std::vector<double> time, mass, energy, energy_rate, dissipation, gravity_power, floor_power, lid_power, flow_ratio,
      roll_amplitude, roll_mode, change_rate;
    LateralProfiles previous, last;
    double steady_time = std::nan("");
    for (std::size_t k = 0; k < sol.records.size(); ++k)
      {
        const auto &r = sol.records[k];
        time.push_back(r.time);
        mass.push_back(r.mass / W);
        energy.push_back(r.energy / W);
        energy_rate.push_back(r.energy_rate / W);
        dissipation.push_back(r.dissipation / W);
        gravity_power.push_back(r.gravity_power / W);
        floor_power.push_back(r.wall_power[0] / W);
        lid_power.push_back(r.wall_power[1] / W);
        const LateralProfiles p = lateral_profiles(r.grid, flow.grid_cells[0], flow.grid_cells[1], H);
        // kinetic energy of the mean flow over the thermal energy, on the grid
        double kinetic = 0, thermal = 0;
        for (std::size_t c = 0; c < r.grid.size() / 4; ++c)
          {
            const double *f = &r.grid[4 * c];
            kinetic += 0.5 * f[0] * (f[1] * f[1] + f[2] * f[2]);
            thermal += f[0] * f[3];
          }
        flow_ratio.push_back(thermal > 0 ? kinetic / thermal : 0.0);
        roll_amplitude.push_back(p.roll_amplitude);
        roll_mode.push_back(p.roll_mode);
        double change = std::nan("");
        if (k > 0)
          {
            change = 0;
            const double dt = r.time - sol.records[k - 1].time;
            for (std::size_t j = 0; j < p.y.size(); ++j)
              change = std::max({change, std::abs(p.T[j] / previous.T[j] - 1.0) / dt,
                                 std::abs(p.n[j] / previous.n[j] - 1.0) / dt});
            change = std::max(change, std::abs(p.roll_amplitude - previous.roll_amplitude) / dt);
            if (!(change < s.steady_tolerance))
              steady_time = std::nan("");
            else if (std::isnan(steady_time))
              steady_time = r.time;
          }
        change_rate.push_back(change);
        previous = p;
        last = p;
      }

    JsonObject j;
    j.set("scene", continuum_scene_names.name(ContinuumScene::vibrated_bed_navier_stokes));
    j.set("model", "continuum");
    j.set("dimension", 2);
    j.set("closure", closure_names.name(bed.closure.kind));
    j.set("radial_distribution", radial_distribution_names.name(bed.closure.radial_distribution));
    j.set("restitution", bed.closure.restitution);
    j.set("width", W);
    j.set("height", H);
    j.set("mass_per_width", bed.mass_per_width);
    j.set("acceleration", bed.gravity);
    j.set("floor", wall_kind_names.name(bed.bottom.kind));
    j.set("lid", wall_kind_names.name(bed.top.kind));
    j.set("wall_law", wall_law_level_names.name(bed.bottom.level));
    j.set("initial_state", bed_start_names.name(s.start));
    if (s.start != BedStart::particles)
      j.set("perturbation_amplitude", s.amplitude);
    j.set("cells", std::vector<double>{double(flow.cells[0]), double(flow.cells[1])});
    j.set("grading", flow.grading);
    j.set("element_degree", static_cast<int>(flow.degree));
    j.set("dofs", static_cast<std::uint64_t>(sol.dofs));
    j.set("ranks", static_cast<int>(sol.ranks));
    j.set("completed", sol.completed);
    j.set("message", sol.message);
    j.set("interrupted", sol.interrupted);
    j.set("start_time", sol.start_time);
    j.set("final_time", time.empty() ? 0.0 : time.back());
    double mass_drift = 0, balance = 0;
    for (std::size_t i = 0; i < mass.size(); ++i)
      {
        mass_drift = std::max(mass_drift, std::abs(mass[i] / mass.front() - 1.0));
        const double inputs = gravity_power[i] + floor_power[i] + lid_power[i] - dissipation[i];
        const double scale = std::abs(floor_power[i]) + std::abs(lid_power[i]) + dissipation[i] + std::abs(gravity_power[i]);
        if (scale > 0)
          balance = std::max(balance, std::abs(energy_rate[i] - inputs) / scale);
      }
    j.set("mass_per_width_initial", mass.empty() ? 0.0 : mass.front());
    j.set("mass_drift", mass_drift);
    j.set("energy_balance", balance);
    j.set("steady_tolerance", s.steady_tolerance);
    j.set("steady", !std::isnan(steady_time));
    j.set("steady_time", std::isnan(steady_time) ? -1.0 : steady_time);
    j.set("final_profile_change_rate", change_rate.empty() || std::isnan(change_rate.back()) ? -1.0 : change_rate.back());
    j.set("final_flow_kinetic_ratio", flow_ratio.empty() ? 0.0 : flow_ratio.back());
    j.set("final_roll_amplitude", last.roll_amplitude);
    j.set("final_roll_height", last.roll_height);
    j.set("final_roll_mode", static_cast<int>(last.roll_mode));
    j.set("final_roll_wavelength", last.roll_mode > 0 ? W / last.roll_mode : 0.0);
    // the rolls' exponential stage: ln(amplitude) against time from the amplitude's lowest output
    // (after the seed's fast decay) up to 0.1 (still linear), if it grows over at least 3 outputs
    {
      std::size_t lowest = 0;
      for (std::size_t i = 1; i < roll_amplitude.size(); ++i)
        if (roll_amplitude[i] < roll_amplitude[lowest])
          lowest = i;
      std::vector<double> t_fit, ln_fit;
      for (std::size_t i = lowest; i < roll_amplitude.size() && roll_amplitude[i] < 0.1 && roll_amplitude[i] > 0; ++i)
        {
          t_fit.push_back(time[i]);
          ln_fit.push_back(std::log(roll_amplitude[i]));
        }
      if (t_fit.size() >= 3 && ln_fit.back() > ln_fit.front())
        {
          j.set("roll_growth_rate", fit_slope(t_fit, ln_fit).mean);
          j.set("roll_growth_fitted_outputs", static_cast<int>(t_fit.size()));
        }
    }
    j.set("floor_input_per_width", floor_power.empty() ? 0.0 : floor_power.back());
    j.set("lid_loss_per_width", lid_power.empty() ? 0.0 : -lid_power.back());
    j.set("steady_1d_converged", steady.converged);
    std::vector<double> n1, T1;
    if (steady.converged && !last.y.empty())
      {
        double rms_n = 0, rms_T = 0, max_n = 0, max_T = 0;
        for (double y : last.y)
          {
            n1.push_back(interpolate_linear(steady.y, steady.n, y));
            T1.push_back(interpolate_linear(steady.y, steady.T, y));
          }
        for (std::size_t i = 0; i < last.y.size(); ++i)
          {
            const double dn = last.n[i] / n1[i] - 1.0, dT = last.T[i] / T1[i] - 1.0;
            rms_n += dn * dn;
            rms_T += dT * dT;
            max_n = std::max(max_n, std::abs(dn));
            max_T = std::max(max_T, std::abs(dT));
          }
        j.set("steady_1d_floor_input_per_width", steady.energy_in_bottom);
        j.set("profile_rms_relative_difference_n", std::sqrt(rms_n / last.y.size()));
        j.set("profile_rms_relative_difference_T", std::sqrt(rms_T / last.y.size()));
        j.set("profile_max_relative_difference_n", max_n);
        j.set("profile_max_relative_difference_T", max_T);
      }
    const std::unique_ptr<Hdf5File> h5_file = write_summary_and_open_output(output_dir, sol, j, addition);
    if (h5_file)
      {
        Hdf5File &h5 = *h5_file;
        h5.write("/timeseries/time", time);
        h5.write("/timeseries/mass_per_width", mass);
        h5.write("/timeseries/energy_per_width", energy);
        h5.write("/timeseries/energy_rate", energy_rate);
        h5.write("/timeseries/dissipation", dissipation);
        h5.write("/timeseries/gravity_power", gravity_power);
        h5.write("/timeseries/floor_power", floor_power);
        h5.write("/timeseries/lid_power", lid_power);
        h5.write("/timeseries/flow_kinetic_ratio", flow_ratio);
        h5.write("/timeseries/roll_amplitude", roll_amplitude);
        h5.write("/timeseries/roll_mode", roll_mode);
        h5.write("/timeseries/profile_change_rate", change_rate);
        h5.attribute("/timeseries", "description",
                     "per unit width at every output: powers into the gas (floor, lid, gravity) and the "
                     "dissipation; flow_kinetic_ratio = sum n |u|^2 / 2 over sum n T on the grid; roll_amplitude = "
                     "the largest rms_x u_y / sqrt(T) over the heights; profile_change_rate = the largest relative "
                     "change of the lateral profiles per unit time since the previous output (docs/outputs.md)");
        h5.write("/profiles/position", last.y);
        h5.write("/profiles/density", last.n);
        h5.write("/profiles/temperature", last.T);
        h5.write("/profiles/rms_vertical_velocity", last.rms_uy);
        if (!n1.empty())
          {
            h5.write("/profiles/density_1d", n1);
            h5.write("/profiles/temperature_1d", T1);
          }
        h5.attribute("/profiles", "description",
                     "the final state's lateral averages at the grid's heights: n, T = <n T>/<n>, "
                     "rms_x u_y / sqrt(T); *_1d: the 1D steady solution there");
        write_grid_fields(h5, flow, sol,
                          "n, u (2 per cell), T at the cell centres of a grid over the bed (x fastest) at every "
                          "output (rows)");
        h5.close();
      }
    return j;
  }
} // namespace granscale::continuum
