// The periodic_box continuum scene; see periodic_box.h.
#include "continuum/periodic_box.h"

#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/statistics.h"
#include "continuum/flow_output.h"
#include "continuum/hcs_dispersion.h"
#include "continuum/scene_names.h"


#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

namespace granscale::continuum
{
  namespace
  {
    struct RandomMode
    {
      std::array<double, 3> k{};
      std::array<double, 3> cos_amplitude{}, sin_amplitude{};
    };
  } // namespace

  JsonObject run_periodic_box(const PeriodicBoxSettings &s, const std::string &output_dir,
                              const SolutionAddition &addition)
  {
    const int dim = s.flow.dimension;
    const ClosureSettings &closure = s.flow.closure;
    const double n0 = s.packing_fraction / particle_volume(dim, closure.diameter), T0 = s.initial_temperature;
    const double A = s.amplitude, k = 2 * M_PI * s.mode / s.flow.box[0];
    const HcsCoefficients hcs = hcs_coefficients(closure, n0);
    // the rates of hcs_dispersion.h at T = 1 scale as sqrt(T0) in the time of this run's tau
    double predicted = std::nan("");
    std::array<double, 3> eigenvector{};
    NavierStokesSettings flow = s.flow;
    flow.wavevectors = {{{k, 0, 0}}};
    // the linear stability of the cooling state does not hold in a bath: no rate is predicted there
    const bool cooling = !s.flow.bath;
    switch (s.perturbation)
      {
        case Perturbation::particles:
          if (!flow.initial_state)
            throw std::invalid_argument("perturbation 'particles' needs the caller's initial state");
          break;
        case Perturbation::none:
          flow.initial_state = [n0, T0](const std::array<double, 3> &) {
            FlowState f;
            f.n = n0;
            f.T = T0;
            return f;
          };
          break;
        case Perturbation::shear_mode:
          predicted = cooling ? hcs_shear_rate(hcs, k) : std::nan("");
          flow.initial_state = [n0, T0, A, k](const std::array<double, 3> &x) {
            FlowState f;
            f.n = n0;
            f.T = T0;
            f.u[1] = A * std::sqrt(T0) * std::sin(k * x[0]);
            return f;
          };
          break;
        case Perturbation::longitudinal_mode:
          {
            const auto rates = hcs_longitudinal_rates(hcs, k);
            if (rates[0].imag() != 0.0)
              throw std::invalid_argument("the largest longitudinal rate at k = 2 pi Mode / L_x is complex (a "
                                          "sound pair): no single real mode to seed; choose another Mode or "
                                          "shear_mode");
            eigenvector = hcs_longitudinal_mode(hcs, k, rates[0].real());
            predicted = cooling ? rates[0].real() : std::nan("");
            const auto e = eigenvector;
            flow.initial_state = [n0, T0, A, k, e](const std::array<double, 3> &x) {
              FlowState f;
              f.n = n0 * (1.0 + A * e[0] * std::cos(k * x[0]));
              f.u[0] = -A * e[1] * std::sqrt(T0) * std::sin(k * x[0]);
              f.T = T0 * (1.0 + A * e[2] * std::cos(k * x[0]));
              return f;
            };
            break;
          }
        case Perturbation::random:
          {
            // every wavevector with integer indices |m_i| <= mode (not all zero), Gaussian coefficients,
            // scaled so that the rms speed is A sqrt(T0)
            std::mt19937_64 rng(s.seed);
            std::normal_distribution<double> gauss;
            std::vector<RandomMode> modes;
            const int m = s.mode;
            double power = 0;
            for (int a = -m; a <= m; ++a)
              for (int b = (dim >= 2 ? -m : 0); b <= (dim >= 2 ? m : 0); ++b)
                for (int c = (dim == 3 ? -m : 0); c <= (dim == 3 ? m : 0); ++c)
                  {
                    if (a == 0 && b == 0 && c == 0)
                      continue;
                    RandomMode r;
                    const int idx[3] = {a, b, c};
                    for (int i = 0; i < dim; ++i)
                      {
                        r.k[i] = 2 * M_PI * idx[i] / s.flow.box[i];
                        r.cos_amplitude[i] = gauss(rng);
                        r.sin_amplitude[i] = gauss(rng);
                        power += 0.5 * (r.cos_amplitude[i] * r.cos_amplitude[i] + r.sin_amplitude[i] * r.sin_amplitude[i]);
                      }
                    modes.push_back(r);
                  }
            const double scale = modes.empty() ? 0.0 : A * std::sqrt(T0) / std::sqrt(power);
            flow.initial_state = [n0, T0, modes, scale, dim](const std::array<double, 3> &x) {
              FlowState f;
              f.n = n0;
              f.T = T0;
              for (const auto &r : modes)
                {
                  double phase = 0;
                  for (int i = 0; i < dim; ++i)
                    phase += r.k[i] * x[i];
                  for (int i = 0; i < dim; ++i)
                    f.u[i] += scale * (r.cos_amplitude[i] * std::cos(phase) + r.sin_amplitude[i] * std::sin(phase));
                }
              return f;
            };
            break;
          }
      }
    direct_outputs(flow, output_dir, s.write_fields);
    const NavierStokesSolution sol = solve_navier_stokes(flow);

    // the seeded mode's amplitude against tau = int sqrt(<T>) dt (trapezoid over the outputs), fitted
    // where the mode stays linear (relative amplitude below 0.1)
    std::vector<double> time, mean_T, tau, amplitude, mass, energy, energy_rate, dissipation, bath_power, min_n,
      max_n, min_T, max_T;
    double t_prev = 0, root_prev = 0, tau_now = 0;
    for (const auto &r : sol.records)
      {
        const double rt = std::sqrt(r.mean_temperature);
        if (!time.empty())
          tau_now += 0.5 * (rt + root_prev) * (r.time - t_prev);
        t_prev = r.time;
        root_prev = rt;
        time.push_back(r.time);
        tau.push_back(tau_now);
        mean_T.push_back(r.mean_temperature);
        mass.push_back(r.mass);
        energy.push_back(r.energy);
        energy_rate.push_back(r.energy_rate);
        dissipation.push_back(r.dissipation);
        bath_power.push_back(r.bath_power);
        min_n.push_back(r.min_n);
        max_n.push_back(r.max_n);
        min_T.push_back(r.min_T);
        max_T.push_back(r.max_T);
        const auto &m = r.modes[0];
        double a = 0;
        if (s.perturbation == Perturbation::shear_mode)
          a = 2.0 * std::abs(m[2]) / std::sqrt(r.mean_temperature);
        else if (s.perturbation == Perturbation::longitudinal_mode)
          a = 2.0 * std::abs(m[0]) / (r.mass / (s.flow.box[0] * s.flow.box[1] * (dim == 3 ? s.flow.box[2] : 1.0)));
        amplitude.push_back(a);
      }
    std::vector<double> fit_tau, fit_ln;
    for (std::size_t i = 0; i < amplitude.size(); ++i)
      if (amplitude[i] > 0 && std::abs(amplitude[i]) < 0.1)
        {
          fit_tau.push_back(tau[i]);
          fit_ln.push_back(std::log(amplitude[i]));
        }
    // a rate per unit tau; the dispersion relation's rates are per unit tau at any T0
    const double measured = fit_tau.size() >= 3 ? fit_slope(fit_tau, fit_ln).mean : std::nan("");
    double mass_drift = 0, balance = 0;
    for (std::size_t i = 0; i < mass.size(); ++i)
      {
        mass_drift = std::max(mass_drift, std::abs(mass[i] / mass.front() - 1.0));
        const double scale = std::max(dissipation[i], std::abs(bath_power[i]));
        if (scale > 0)
          balance = std::max(balance, std::abs(energy_rate[i] + dissipation[i] - bath_power[i]) / scale);
      }

    JsonObject j;
    j.set("scene", continuum_scene_names.name(ContinuumScene::periodic_box));
    j.set("model", "continuum");
    j.set("dimension", dim);
    j.set("closure", closure_names.name(closure.kind));
    j.set("radial_distribution", radial_distribution_names.name(closure.radial_distribution));
    j.set("restitution", closure.restitution);
    j.set("packing_fraction", s.packing_fraction);
    j.set("forcing", s.flow.bath ? "kramers" : "none");
    j.set("box", std::vector<double>(s.flow.box.begin(), s.flow.box.begin() + dim));
    j.set("element_degree", static_cast<int>(s.flow.degree));
    j.set("dofs", static_cast<std::uint64_t>(sol.dofs));
    j.set("ranks", static_cast<int>(sol.ranks));
    j.set("perturbation", perturbation_names.name(s.perturbation));
    j.set("mode_wavenumber", k);
    const double k_shear = hcs_shear_critical_wavenumber(hcs), k_heat = hcs_longitudinal_critical_wavenumber(hcs);
    j.set("critical_wavenumber_shear", k_shear);
    j.set("critical_wavenumber_longitudinal", k_heat);
    j.set("critical_box_size_shear", 2 * M_PI / k_shear);
    j.set("critical_box_size_longitudinal", k_heat > 0 ? 2 * M_PI / k_heat : 0.0);
    if (!std::isnan(predicted))
      {
        j.set("predicted_rate", predicted);
        j.set("measured_rate", measured);
        j.set("rate_relative_difference", (measured - predicted) / std::abs(predicted));
        j.set("fitted_outputs", static_cast<int>(fit_tau.size()));
      }
    j.set("completed", sol.completed);
    j.set("message", sol.message);
    j.set("interrupted", sol.interrupted);
    j.set("start_time", sol.start_time);
    j.set("final_time", time.empty() ? 0.0 : time.back());
    j.set("final_mean_temperature", mean_T.empty() ? 0.0 : mean_T.back());
    j.set("mass_drift", mass_drift);
    j.set("energy_balance", balance);
    double lo_n = 1e300, hi_n = 0, lo_T = 1e300, hi_T = 0;
    for (std::size_t i = 0; i < time.size(); ++i)
      {
        lo_n = std::min(lo_n, min_n[i]);
        hi_n = std::max(hi_n, max_n[i]);
        lo_T = std::min(lo_T, min_T[i] / mean_T[i]);
        hi_T = std::max(hi_T, max_T[i] / mean_T[i]);
      }
    j.set("density_range", std::vector<double>{lo_n, hi_n});
    j.set("temperature_contrast_range", std::vector<double>{lo_T, hi_T});
    const std::unique_ptr<Hdf5File> h5_file = write_summary_and_open_output(output_dir, sol, j, addition);
    if (h5_file)
      {
        Hdf5File &h5 = *h5_file;
        h5.write("/timeseries/time", time);
        h5.write("/timeseries/scaled_time", tau);
        h5.write("/timeseries/mean_temperature", mean_T);
        h5.write("/timeseries/mass", mass);
        h5.write("/timeseries/energy", energy);
        h5.write("/timeseries/energy_rate", energy_rate);
        h5.write("/timeseries/dissipation", dissipation);
        h5.write("/timeseries/bath_power", bath_power);
        h5.write("/timeseries/min_number_density", min_n);
        h5.write("/timeseries/max_number_density", max_n);
        h5.write("/timeseries/min_temperature", min_T);
        h5.write("/timeseries/max_temperature", max_T);
        h5.write("/timeseries/mode_amplitude", amplitude);
        write_grid_fields(h5, s.flow, sol,
                          "n, u (d per cell), T at the cell centres of a periodic grid (x fastest) at every output "
                          "(rows): the continuum's fields as points");
        h5.attribute("/timeseries", "description",
                     "integrals over the box at every output: scaled_time tau = int sqrt(<T>) dt; "
                     "mode_amplitude: the seeded mode's relative amplitude (docs/outputs.md)");
        h5.close();
      }
    return j;
  }
} // namespace granscale::continuum
