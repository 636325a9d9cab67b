// Mode growth rates from particle data; see mode_rates.h.
#include "coupling/mode_rates.h"

#include <cmath>
#include <limits>
#include <string>
#include <stdexcept>

namespace granscale::coupling
{
  namespace
  {
    /// The rows' shape checked; tau = int sqrt(T) dt (trapezoid) from the first sample.
    std::vector<double> scaled_time(const char *what, const std::vector<double> &time,
                                    const std::vector<double> &temperature, const std::vector<double> &modes, int dim)
    {
      const std::size_t row = fourier_row_size(dim), samples = time.size();
      if (temperature.size() != samples || modes.size() != samples * row)
        throw std::invalid_argument(std::string(what) + ": " + std::to_string(samples) + " samples, " +
                                    std::to_string(temperature.size()) + " temperatures and " +
                                    std::to_string(modes.size()) + " mode values (" + std::to_string(row) +
                                    " per sample expected)");
      std::vector<double> tau;
      double t = 0;
      for (std::size_t i = 0; i < samples; ++i)
        {
          if (i > 0)
            t += 0.5 * (std::sqrt(temperature[i]) + std::sqrt(temperature[i - 1])) * (time[i] - time[i - 1]);
          tau.push_back(t);
        }
      return tau;
    }
  } // namespace

  ShearModes shear_modes(const std::vector<double> &time, const std::vector<double> &temperature,
                         const std::vector<double> &modes, int dim, int particles)
  {
    const std::size_t row = fourier_row_size(dim), samples = time.size();
    ShearModes s;
    s.tau = scaled_time("shear modes", time, temperature, modes, dim);
    for (int a = 0; a < dim; ++a)
      for (int b = 0; b < dim; ++b)
        {
          if (a == b)
            continue;
          std::vector<std::complex<double>> w(samples);
          for (std::size_t i = 0; i < samples; ++i)
            {
              const double *r = &modes[i * row + a * 2 * (1 + dim)];
              w[i] = std::complex<double>(r[2 + 2 * b], r[3 + 2 * b]) / (particles * std::sqrt(temperature[i]));
            }
          s.series.push_back(std::move(w));
        }
    return s;
  }

  LongitudinalModes longitudinal_modes(const std::vector<double> &time, const std::vector<double> &temperature,
                                       const std::vector<double> &modes, int dim, int particles)
  {
    const std::size_t row = fourier_row_size(dim), samples = time.size();
    LongitudinalModes m;
    m.tau = scaled_time("longitudinal modes", time, temperature, modes, dim);
    const std::complex<double> minus_i(0.0, -1.0);
    for (int a = 0; a < dim; ++a)
      {
        std::array<std::vector<std::complex<double>>, 3> x;
        for (auto &series : x)
          series.resize(samples);
        for (std::size_t i = 0; i < samples; ++i)
          {
            const double *r = &modes[i * row + a * 2 * (1 + dim)], *e = &modes[i * row + dim * 2 * (1 + dim) + 2 * a];
            const double T = temperature[i];
            const std::complex<double> n_k(r[0], r[1]), j(r[2 + 2 * a], r[3 + 2 * a]), e_k(e[0], e[1]);
            x[0][i] = n_k / double(particles);
            x[1][i] = minus_i * j / (particles * std::sqrt(T));
            x[2][i] = e_k / (particles * dim * T) - x[0][i];
          }
        m.axes.push_back(std::move(x));
      }
    return m;
  }

  std::vector<std::vector<std::complex<double>>> projected_modes(const LongitudinalModes &m,
                                                                 const std::array<double, 3> &left)
  {
    std::vector<std::vector<std::complex<double>>> out;
    for (const auto &x : m.axes)
      {
        std::vector<std::complex<double>> w(m.tau.size());
        for (std::size_t i = 0; i < w.size(); ++i)
          w[i] = left[0] * x[0][i] + left[1] * x[1][i] + left[2] * x[2][i];
        out.push_back(std::move(w));
      }
    return out;
  }

  double pooled_rate(const std::vector<double> &tau, const std::vector<std::vector<std::complex<double>>> &series,
                     double lag)
  {
    struct Pair
    {
      double dt;
      double cross, power; // Re(w_j conj(w_i)), |w_i|^2
    };
    std::vector<Pair> pairs;
    double mean_dt = 0;
    for (const auto &w : series)
      for (std::size_t i = 0, j = 0; i < tau.size(); ++i)
        {
          j = std::max(j, i + 1);
          while (j < tau.size() && tau[j] - tau[i] < lag)
            ++j;
          if (j >= tau.size())
            break;
          pairs.push_back({tau[j] - tau[i], std::real(w[j] * std::conj(w[i])), std::norm(w[i])});
          mean_dt += tau[j] - tau[i];
        }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (pairs.size() < 3)
      return nan;
    mean_dt /= pairs.size();
    // start: all pairs at the mean lag, exp(lambda dt) = sum cross / sum power
    double cross = 0, power = 0;
    for (const auto &p : pairs)
      {
        cross += p.cross;
        power += p.power;
      }
    if (!(cross > 0) || !(power > 0))
      return nan;
    double lambda = std::log(cross / power) / mean_dt;
    // Newton on g(lambda) = sum dt e (cross - e power), e = exp(lambda dt): the stationarity of
    // sum |w_j - e w_i|^2
    for (int it = 0; it < 50; ++it)
      {
        double g = 0, dg = 0;
        for (const auto &p : pairs)
          {
            const double e = std::exp(lambda * p.dt);
            g += p.dt * e * (p.cross - e * p.power);
            dg += p.dt * p.dt * e * (p.cross - 2.0 * e * p.power);
          }
        if (!(std::abs(dg) > 0))
          break;
        const double step = g / dg;
        lambda -= step;
        if (std::abs(step) < 1e-14 * (1.0 + std::abs(lambda)))
          break;
      }
    return lambda;
  }
} // namespace granscale::coupling
