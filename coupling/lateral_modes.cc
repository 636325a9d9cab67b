// Lateral modes of the vertical momentum; see lateral_modes.h.
#include "coupling/lateral_modes.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

namespace granscale::coupling
{
  LateralModeSums::LateralModeSums(int dim_, int modes_, double width_, double height, double slab_)
    : dim(dim_)
    , modes(modes_)
    , slabs(std::max(1, int(std::ceil(height / slab_ - 1e-9))))
    , width(width_)
    , slab(slab_)
    , power(std::size_t(slabs) * modes, 0.0)
    , self(slabs, 0.0)
    , count(slabs, 0.0)
  {
    if (modes < 1 || !(width > 0) || !(slab > 0) || !(height > 0))
      throw std::invalid_argument("lateral modes: modes, width, height and slab must be positive");
  }

  void LateralModeSums::add(const std::vector<double> &x, const std::vector<double> &v)
  {
    const std::size_t n = x.size() / dim;
    std::vector<std::complex<double>> sums(power.size(), 0.0), bed(modes, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      {
        const double y = x[i * dim + dim - 1], vy = v[i * dim + dim - 1];
        const int j = std::clamp(int(y / slab), 0, slabs - 1);
        self[j] += vy * vy;
        count[j] += 1.0;
        // exp(-i k_m x) by repeated multiplication with exp(-i k_1 x)
        const std::complex<double> step = std::polar(1.0, -2 * M_PI * x[i * dim] / width);
        std::complex<double> phase = step;
        for (int m = 0; m < modes; ++m)
          {
            sums[std::size_t(j) * modes + m] += vy * phase;
            bed[m] += vy * phase;
            phase *= step;
          }
      }
    for (std::size_t k = 0; k < power.size(); ++k)
      power[k] += std::norm(sums[k]);
    for (int m = 0; m < modes; ++m)
      {
        series.push_back(bed[m].real());
        series.push_back(bed[m].imag());
      }
    samples += 1.0;
  }

  LateralModeProfile lateral_mode_profile(const LateralModeSums &s)
  {
    LateralModeProfile p;
    const std::size_t cells = std::size_t(s.slabs) * s.modes;
    p.excess.assign(cells, 0.0);
    p.amplitude.assign(cells, 0.0);
    double fullest = 0;
    for (int j = 0; j < s.slabs; ++j)
      fullest = std::max(fullest, s.count[j]);
    for (int j = 0; j < s.slabs; ++j)
      {
        p.y.push_back((j + 0.5) * s.slab);
        const bool counted = s.count[j] >= 0.1 * fullest;
        const double N = s.samples > 0 ? s.count[j] / s.samples : 0.0;
        const double T = s.count[j] > 0 ? s.self[j] / s.count[j] : 0.0;
        p.particles.push_back(N);
        p.temperature.push_back(T);
        for (int m = 0; m < s.modes; ++m)
          {
            const std::size_t k = std::size_t(j) * s.modes + m;
            const double E = s.samples > 0 ? (s.power[k] - s.self[j]) / s.samples : 0.0;
            p.excess[k] = E;
            p.amplitude[k] = N > 0 && T > 0 ? std::sqrt(2.0 * std::max(E, 0.0)) / (N * std::sqrt(T)) : 0.0;
            if (counted && p.amplitude[k] > p.roll_amplitude)
              {
                p.roll_amplitude = p.amplitude[k];
                p.roll_height = p.y.back();
                p.roll_mode = m + 1;
              }
          }
      }
    return p;
  }
  std::vector<double> lateral_mode_correlation(const LateralModeSums &s, int lags)
  {
    const std::size_t n = s.series.size() / (2 * std::size_t(s.modes));
    lags = std::max(0, std::min(lags, int(n / 4)));
    std::vector<double> c(std::size_t(lags + 1) * s.modes, 0.0);
    const auto J = [&](std::size_t t, int m) {
      return std::complex<double>(s.series[2 * (t * s.modes + m)], s.series[2 * (t * s.modes + m) + 1]);
    };
    for (int m = 0; m < s.modes; ++m)
      {
        double norm = 0;
        for (std::size_t t = 0; t < n; ++t)
          norm += std::norm(J(t, m));
        for (int l = 0; l <= lags; ++l)
          {
            double sum = 0;
            for (std::size_t t = 0; t + l < n; ++t)
              sum += (J(t, m) * std::conj(J(t + l, m))).real();
            // per pair, over the mean power per sample
            c[std::size_t(l) * s.modes + m] = norm > 0 ? (sum / double(n - l)) / (norm / double(n)) : 0.0;
          }
      }
    return c;
  }

  double correlation_time(const std::vector<double> &c, int modes, int mode)
  {
    const double level = std::exp(-1.0);
    const std::size_t lags = c.size() / modes;
    for (std::size_t l = 1; l < lags; ++l)
      {
        const double a = c[(l - 1) * modes + mode], b = c[l * modes + mode];
        if (b < level)
          return double(l - 1) + (a - level) / (a - b);
      }
    return std::numeric_limits<double>::quiet_NaN();
  }
} // namespace granscale::coupling
