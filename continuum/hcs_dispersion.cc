// Linear stability of the homogeneous cooling state; see hcs_dispersion.h.
#include "continuum/hcs_dispersion.h"

#include "continuum/dual.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granscale::continuum
{
  HcsCoefficients hcs_coefficients(const ClosureSettings &closure, double n)
  {
    if (!(n > 0) || !(n * particle_volume(closure.dimension, closure.diameter) < maximum_solid_fraction(closure)))
      throw std::invalid_argument("HCS coefficients: number density outside (0, close packing)");
    HcsCoefficients c;
    c.number_density = n;
    // p and zeta with their logarithmic slopes in n, at T = 1
    using D = Dual<1>;
    const D ln_n = D::variable(std::log(n), 0);
    D p, zeta;
    pressure_and_cooling(closure, exp(ln_n), D(1.0), p, zeta);
    c.reduced_pressure = p.v / n;
    c.pressure_slope = p.d[0] / p.v;
    c.cooling_rate = zeta.v;
    c.cooling_slope = zeta.v > 0 ? zeta.d[0] / zeta.v : 0.0;
    const Transport<double> t = transport(closure, n, 1.0);
    c.viscosity = t.viscosity;
    c.bulk_viscosity = t.bulk_viscosity;
    c.conductivity = t.conductivity;
    c.mu = t.mu;
    c.dimension = closure.dimension;
    return c;
  }

  double hcs_shear_rate(const HcsCoefficients &c, double k)
  {
    return 0.5 * c.cooling_rate - c.viscosity * k * k / c.number_density;
  }

  std::array<std::array<double, 3>, 3> hcs_longitudinal_matrix(const HcsCoefficients &c, double k)
  {
    const double d = c.dimension, n = c.number_density, p = c.reduced_pressure, z = c.cooling_rate;
    const double nu_l = (2.0 * (1.0 - 1.0 / d) * c.viscosity + c.bulk_viscosity) / n;
    std::array<std::array<double, 3>, 3> a{};
    a[0] = {0.0, k, 0.0};
    a[1] = {-k * p * c.pressure_slope, 0.5 * z - nu_l * k * k, -k * p};
    a[2] = {-(2.0 / d) * c.mu * k * k - z * c.cooling_slope, (2.0 / d) * p * k,
            -(2.0 / (d * n)) * c.conductivity * k * k - 0.5 * z};
    return a;
  }

  std::array<std::complex<double>, 3> hcs_longitudinal_rates(const HcsCoefficients &c, double k)
  {
    auto a = hcs_longitudinal_matrix(c, k);
    // the roots of the matrix scaled to unit norm, scaled back at the end
    double norm = 0;
    for (const auto &row : a)
      for (double x : row)
        norm += x * x;
    norm = std::sqrt(norm);
    if (norm == 0)
      return {};
    for (auto &row : a)
      for (double &x : row)
        x /= norm;
    // characteristic polynomial x^3 + b x^2 + e x + f
    const double trace = a[0][0] + a[1][1] + a[2][2];
    const double minors = a[0][0] * a[1][1] - a[0][1] * a[1][0] + a[0][0] * a[2][2] - a[0][2] * a[2][0] +
                          a[1][1] * a[2][2] - a[1][2] * a[2][1];
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    const double b = -trace, e = minors, f = -det;
    using C = std::complex<double>;
    auto poly = [&](C x) { return ((x + b) * x + e) * x + f; };
    auto slope = [&](C x) { return (3.0 * x + 2.0 * b) * x + e; };
    // Durand-Kerner from the usual non-symmetric start, then Newton polishing of each root
    const double scale = 1.0;
    std::array<C, 3> r = {C(0.4, 0.9) * scale, std::pow(C(0.4, 0.9), 2) * scale, std::pow(C(0.4, 0.9), 3) * scale};
    for (int it = 0; it < 500; ++it)
      {
        double change = 0;
        for (int i = 0; i < 3; ++i)
          {
            C den = 1.0;
            for (int j = 0; j < 3; ++j)
              if (j != i)
                den *= r[i] - r[j];
            const C step = poly(r[i]) / den;
            r[i] -= step;
            change = std::max(change, std::abs(step));
          }
        if (change < 1e-15 * scale)
          break;
      }
    for (auto &x : r)
      for (int it = 0; it < 10; ++it)
        {
          const C s = slope(x);
          if (std::abs(s) > 0)
            x -= poly(x) / s;
        }
    // roots of a real polynomial: a pair that should be real gets its imaginary rounding removed
    for (auto &x : r)
      if (std::abs(x.imag()) < 1e-12 * scale)
        x = C(x.real(), 0.0);
    for (auto &x : r)
      x *= norm;
    std::sort(r.begin(), r.end(), [](const C &x, const C &y) { return x.real() > y.real(); });
    return r;
  }

  namespace
  {
    /// The null vector of the singular 3x3 matrix a: the largest cross product of two of its rows.
    std::array<double, 3> null_vector(const std::array<std::array<double, 3>, 3> &a)
    {
      std::array<double, 3> best{};
      double best_norm = -1;
      for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
          {
            const auto &x = a[i], &y = a[j];
            const std::array<double, 3> v = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2],
                                             x[0] * y[1] - x[1] * y[0]};
            const double norm = std::abs(v[0]) + std::abs(v[1]) + std::abs(v[2]);
            if (norm > best_norm)
              {
                best_norm = norm;
                best = v;
              }
          }
      double largest = 0;
      for (double v : best)
        if (std::abs(v) > std::abs(largest))
          largest = v;
      for (double &v : best)
        v /= largest;
      return best;
    }
  } // namespace

  std::array<double, 3> hcs_longitudinal_mode(const HcsCoefficients &c, double k, double rate)
  {
    auto a = hcs_longitudinal_matrix(c, k);
    for (int i = 0; i < 3; ++i)
      a[i][i] -= rate;
    return null_vector(a);
  }

  std::array<double, 3> hcs_longitudinal_left_mode(const HcsCoefficients &c, double k, double rate)
  {
    const auto a = hcs_longitudinal_matrix(c, k);
    std::array<std::array<double, 3>, 3> t;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        t[i][j] = a[j][i] - (i == j ? rate : 0.0);
    std::array<double, 3> l = null_vector(t);
    const std::array<double, 3> r = hcs_longitudinal_mode(c, k, rate);
    const double dot = l[0] * r[0] + l[1] * r[1] + l[2] * r[2];
    for (double &x : l)
      x /= dot;
    return l;
  }

  double hcs_shear_critical_wavenumber(const HcsCoefficients &c)
  {
    return std::sqrt(c.number_density * c.cooling_rate / (2.0 * c.viscosity));
  }

  double hcs_longitudinal_critical_wavenumber(const HcsCoefficients &c)
  {
    auto grows = [&](double k) { return hcs_longitudinal_rates(c, k)[0].real() > 0; };
    // the last growing k on a fine logarithmic scan around the shear mode's critical k, then bisection
    const double k_ref = std::max(hcs_shear_critical_wavenumber(c), 1e-12);
    const int points = 2000;
    auto k_at = [&](int i) { return k_ref * std::pow(10.0, -4.0 + 6.0 * i / points); };
    int last = -1;
    for (int i = 0; i <= points; ++i)
      if (grows(k_at(i)))
        last = i;
    if (last < 0)
      return 0.0;
    if (last == points)
      throw std::runtime_error("HCS: a longitudinal mode grows up to 100 times the shear critical wavenumber");
    double lo = k_at(last), hi = k_at(last + 1);
    for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        (grows(mid) ? lo : hi) = mid;
      }
    return 0.5 * (lo + hi);
  }
} // namespace granscale::continuum
