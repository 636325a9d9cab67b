#include "common/bath_tail.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granscale::kinetic_theory
{
  double mean_relative_speed(int dim, double v, double T)
  {
    const double s = std::sqrt(2 * T);
    switch (dim)
      {
        case 1:
          return v * std::erf(v / s) + s / std::sqrt(M_PI) * std::exp(-v * v / (2 * T));
        case 2:
          {
            const double x = v * v / (4 * T);
            if (x > 300) // e^-x I_k(x) from the expansion for large x: v + T / (2 v)
              return v + T / (2 * v);
            return std::sqrt(M_PI * T / 2) * std::exp(-x) *
                   ((1 + 2 * x) * std::cyl_bessel_i(0.0, x) + 2 * x * std::cyl_bessel_i(1.0, x));
          }
        case 3:
          if (v < 1e-8 * s)
            return 2 * s / std::sqrt(M_PI);
          return s / std::sqrt(M_PI) * std::exp(-v * v / (2 * T)) + (v + T / v) * std::erf(v / s);
      }
    throw std::invalid_argument("bath tail: dimension must be 1, 2 or 3");
  }

  double thermal_relative_speed(int dim, double T)
  {
    return dim == 1 ? 2 * std::sqrt(T / M_PI) : dim == 2 ? std::sqrt(M_PI * T) : 4 * std::sqrt(T / M_PI);
  }

  namespace
  {
    void check(const BathTail &b)
    {
      if (b.dim < 1 || b.dim > 3)
        throw std::invalid_argument("bath tail: dimension must be 1, 2 or 3");
      if (!(b.temperature > 0 && b.bath_temperature > 0 && b.damping_time > 0 && b.collision_frequency >= 0))
        throw std::invalid_argument("bath tail: temperatures and damping time must be positive, the "
                                    "collision frequency not negative");
    }
  } // namespace

  double bath_tail_crossover(const BathTail &b)
  {
    check(b);
    const double nu0 = b.collision_frequency / thermal_relative_speed(b.dim, b.temperature);
    return 4 * nu0 * b.damping_time * b.bath_temperature / std::sqrt(2 * b.temperature);
  }

  std::vector<double> bath_tail_log_density(const BathTail &b, const std::vector<double> &values)
  {
    check(b);
    if (values.empty())
      return {};
    const int d = b.dim;
    const double T = b.temperature, Tb = b.bath_temperature, tau = b.damping_time, s = std::sqrt(2 * T);
    const double rate = b.collision_frequency / thermal_relative_speed(d, T);
    const double lo = *std::min_element(values.begin(), values.end());
    if (!(lo >= 0.5 * s * (1 - 1e-12)))
      throw std::invalid_argument("bath tail: the law is one of the tail, |v| >= 0.5 sqrt(2 T)");
    const double hi = *std::max_element(values.begin(), values.end()) + 10 * s;
    const int n = 8000;
    const double h = (hi - lo) / n;
    auto loss = [&](double v) { return tau * rate * mean_relative_speed(d, v, T); };
    auto rhs = [&](double v, double psi) { return psi * psi - (d - 1) * psi / v - v * psi / Tb + (d - loss(v)) / Tb; };
    // psi from the decaying root at the far end, integrated back toward lo (the direction in which
    // the Riccati equation's other solutions die out)
    std::vector<double> psi(n + 1), phi(n + 1, 0.0);
    {
      const double B = hi + Tb * (d - 1) / hi, disc = B * B - 4 * Tb * (d - loss(hi));
      psi[n] = disc > 0 ? (B + std::sqrt(disc)) / (2 * Tb) : hi / Tb;
    }
    for (int i = n; i > 0; --i)
      {
        const double v = lo + i * h, p = psi[i];
        const double k1 = rhs(v, p), k2 = rhs(v - h / 2, p - h / 2 * k1), k3 = rhs(v - h / 2, p - h / 2 * k2),
                     k4 = rhs(v - h, p - h * k3);
        psi[i - 1] = p - h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
    for (int i = 1; i <= n; ++i)
      phi[i] = phi[i - 1] + 0.5 * h * (psi[i] + psi[i - 1]);
    auto phi_at = [&](double v) {
      const double x = std::clamp((v - lo) / h, 0.0, double(n));
      const int i = std::min(n - 1, int(x));
      return phi[i] + (x - i) * (phi[i + 1] - phi[i]);
    };
    std::vector<double> out;
    out.reserve(values.size());
    for (double vx : values)
      {
        const double p0 = phi_at(vx);
        if (d == 1)
          {
            out.push_back(-p0);
            continue;
          }
        // the other components, s_perp from 0 to where the speed reaches hi: weight 2 (d = 2) or
        // 2 pi s_perp (d = 3)
        const double top = std::sqrt(std::max(0.0, hi * hi - vx * vx));
        const int m = 4000;
        const double ds = top / m;
        double sum = 0;
        for (int k = 0; k <= m; ++k)
          {
            const double sp = k * ds, w = (k == 0 || k == m) ? 0.5 : 1.0;
            const double f = std::exp(-(phi_at(std::sqrt(vx * vx + sp * sp)) - p0));
            sum += w * f * (d == 2 ? 2.0 : 2 * M_PI * sp);
          }
        out.push_back(-p0 + std::log(sum * ds));
      }
    return out;
  }
} // namespace granscale::kinetic_theory
