// Zero-dimensional hydrodynamics with ARKODE; see homogeneous.h.
#include "continuum/homogeneous.h"
#include "continuum/scene_names.h"

#include "common/files.h"
#include "common/hdf5_file.h"

#include <deal.II/lac/vector.h>
#include <deal.II/sundials/arkode.h>

#include <arkode/arkode_arkstep.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace granscale::continuum
{
  namespace
  {
    double bath_rate(const HomogeneousProblemSettings &s)
    {
      if (!s.bath)
        return 0.0;
      return s.kick_interval > 0 ? (1.0 - std::exp(-2.0 * s.kick_interval / s.damping_time)) / s.kick_interval
                                 : 2.0 / s.damping_time;
    }

    double rhs(const HomogeneousProblemSettings &s, double n, double T)
    {
      double p, zeta;
      pressure_and_cooling(s.closure, n, T, p, zeta);
      return -zeta * T + bath_rate(s) * (s.bath_temperature - T);
    }
  } // namespace

  HomogeneousSolution solve_homogeneous(const HomogeneousProblemSettings &s)
  {
    if (!(s.packing_fraction > 0 && s.packing_fraction < maximum_solid_fraction(s.closure)))
      throw std::invalid_argument("packing fraction must lie in (0, " +
                                  std::to_string(maximum_solid_fraction(s.closure)) + ")");
    if (!(s.initial_temperature > 0) || !(s.end_time > 0) || !(s.output_interval > 0))
      throw std::invalid_argument("initial temperature, end time and output interval must be positive");
    if (s.bath && (!(s.bath_temperature > 0) || !(s.damping_time > 0)))
      throw std::invalid_argument("bath temperature and damping time must be positive");
    const auto start = std::chrono::steady_clock::now();
    const double n = s.packing_fraction / particle_volume(s.closure.dimension, s.closure.diameter);

    HomogeneousSolution out;
    using Vector = dealii::Vector<double>;
    dealii::SUNDIALS::ARKode<Vector>::AdditionalData data(0.0, s.end_time, 1e-3 * s.output_interval,
                                                          s.output_interval, 1e-14, 5, 10, false, false, false,
                                                          3, s.absolute_tolerance, s.relative_tolerance);
    dealii::SUNDIALS::ARKode<Vector> ode(data);
    ode.explicit_function = [&](const double, const Vector &y, Vector &f) {
      if (!(y[0] > 0))
        return 1; // recoverable: ARKODE retries with a smaller step
      f[0] = rhs(s, n, y[0]);
      return 0;
    };
    ode.output_step = [&](const double t, const Vector &y, const unsigned int) {
      out.time.push_back(t);
      out.temperature.push_back(y[0]);
    };
    void *memory = nullptr;
    ode.custom_setup = [&](void *arkode_mem) {
      memory = arkode_mem;
      ARKStepSetMaxNumSteps(arkode_mem, 1000000);
    };
    Vector y(1);
    y[0] = s.initial_temperature;
    ode.solve_ode(y);
    long int steps = 0;
    if (memory)
      ARKStepGetNumSteps(memory, &steps);
    out.steps = static_cast<unsigned long>(steps);

    if (s.bath)
      {
        // Energy balance g (T_b - T) = zeta(T) T: bisection in ln T, then Newton polish.
        double lo = 1e-12 * s.bath_temperature, hi = s.bath_temperature;
        for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it)
          {
            const double mid = std::sqrt(lo * hi);
            (rhs(s, n, mid) > 0 ? lo : hi) = mid;
          }
        out.steady_temperature = 0.5 * (lo + hi);
      }
    else
      {
        double p, zeta0;
        pressure_and_cooling(s.closure, n, s.initial_temperature, p, zeta0);
        for (std::size_t k = 0; k < out.time.size(); ++k)
          {
            const double haff = s.initial_temperature / std::pow(1.0 + 0.5 * zeta0 * out.time[k], 2);
            out.haff_max_deviation = std::max(out.haff_max_deviation, std::abs(out.temperature[k] / haff - 1.0));
          }
      }
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

  JsonObject run_homogeneous_problem(const HomogeneousProblemSettings &s, const std::string &output_dir)
  {
    const HomogeneousSolution sol = solve_homogeneous(s);
    JsonObject j;
    j.set("scene", continuum_scene_names.name(ContinuumScene::homogeneous_0d));
    j.set("model", "continuum");
    j.set("dimension", s.closure.dimension);
    j.set("closure", closure_names.name(s.closure.kind));
    j.set("radial_distribution", radial_distribution_names.name(s.closure.radial_distribution));
    j.set("restitution", s.closure.restitution);
    j.set("packing_fraction", s.packing_fraction);
    j.set("sonine_a2", sonine_a2(s.closure));
    j.set("forcing", s.bath ? "kramers" : "none");
    j.set("final_time", sol.time.empty() ? 0.0 : sol.time.back());
    j.set("final_temperature", sol.temperature.empty() ? 0.0 : sol.temperature.back());
    const double n = s.packing_fraction / particle_volume(s.closure.dimension, s.closure.diameter);
    double p, zeta;
    const double t_ref = s.bath ? sol.steady_temperature : sol.temperature.back();
    pressure_and_cooling(s.closure, n, t_ref, p, zeta);
    if (s.bath)
      {
        j.set("steady_temperature", sol.steady_temperature);
        j.set("steady_temperature_ratio", sol.steady_temperature / s.bath_temperature);
        j.set("pressure", p);
      }
    else
      {
        j.set("haff_max_relative_deviation", sol.haff_max_deviation);
        j.set("pressure", p);
      }
    j.set("cooling_rate", zeta);
    j.set("time_steps", static_cast<std::int64_t>(sol.steps));
    j.set("wall_seconds", sol.wall_seconds);
    if (!output_dir.empty())
      {
        make_directories(output_dir);
        j.write(output_dir + "/summary.json");
        Hdf5File h5(output_dir + "/output.h5");
        h5.write("/timeseries/time", sol.time);
        h5.write("/timeseries/temperature", sol.temperature);
        h5.attribute("/timeseries", "description", "granular temperature T(t) of the homogeneous gas");
        h5.close();
      }
    return j;
  }
} // namespace granscale::continuum
