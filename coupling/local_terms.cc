#include "coupling/local_terms.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace granscale::coupling
{
  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  }

  std::vector<double> derivative(const std::vector<double> &y, const std::vector<double> &f, double stencil)
  {
    const std::size_t m = y.size();
    if (f.size() != m || m < 2)
      throw std::invalid_argument("derivative: profiles differ in length or have fewer than 2 points");
    std::vector<double> d(m, nan);
    for (std::size_t i = 0; i < m; ++i)
      {
        std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == m ? m - 1 : i + 1;
        while (a > 0 && y[i] - y[a - 1] <= stencil && std::isfinite(f[a - 1]))
          --a;
        while (b + 1 < m && y[b + 1] - y[i] <= stencil && std::isfinite(f[b + 1]))
          ++b;
        if (std::isfinite(f[a]) && std::isfinite(f[b]) && y[b] > y[a])
          d[i] = (f[b] - f[a]) / (y[b] - y[a]);
      }
    return d;
  }

  LocalTerms local_terms(const LocalProfiles &p, const continuum::ClosureSettings &closure, double floor_flux,
                         double stencil)
  {
    const std::size_t m = p.y.size();
    const bool channel = !p.velocity.empty();
    if (p.density.size() != m || p.temperature.size() != m || p.pressure.size() != m || p.dissipation.size() != m ||
        (channel && (p.velocity.size() != m || p.shear_stress.size() != m)))
      throw std::invalid_argument("local_terms: profiles differ in length");
    const int d = closure.dimension;
    LocalTerms t;
    t.dissipation = p.dissipation;
    t.pressure = p.pressure;
    if (channel)
      t.shear_stress = p.shear_stress;
    // the energy balance, trapezoid between the points: q' = H - D, H dy = -P_xy du
    t.heat_flux.assign(m, nan);
    double q = floor_flux;
    for (std::size_t i = 0; i < m; ++i)
      {
        if (i > 0)
          {
            const double dy = p.y[i] - p.y[i - 1];
            q -= 0.5 * dy * (p.dissipation[i] + p.dissipation[i - 1]);
            if (channel)
              q -= 0.5 * (p.shear_stress[i] + p.shear_stress[i - 1]) * (p.velocity[i] - p.velocity[i - 1]);
          }
        t.heat_flux[i] = q;
      }
    const auto dn = derivative(p.y, p.density, stencil), dT = derivative(p.y, p.temperature, stencil);
    const auto du = channel ? derivative(p.y, p.velocity, stencil) : std::vector<double>();
    t.fourier.assign(m, nan);
    t.fourier_mu.assign(m, nan);
    t.cooling.assign(m, nan);
    t.equation_of_state.assign(m, nan);
    if (channel)
      t.newton.assign(m, nan);
    const double nu_max = continuum::maximum_solid_fraction(closure);
    for (std::size_t i = 0; i < m; ++i)
      {
        const double n = p.density[i], T = p.temperature[i];
        const double nu = n * M_PI * 0.25 * closure.diameter * closure.diameter;
        if (!(n > 0) || !(T > 0) || !(nu < nu_max))
          continue;
        const continuum::Transport<double> c = continuum::transport(closure, n, T);
        t.fourier_mu[i] = -c.mu * dn[i];
        t.fourier[i] = -c.conductivity * dT[i] + t.fourier_mu[i];
        t.cooling[i] = 0.5 * d * n * T * c.cooling_rate;
        t.equation_of_state[i] = c.pressure;
        if (channel)
          t.newton[i] = -c.viscosity * du[i];
      }
    return t;
  }

  Factor least_squares_factor(const std::vector<std::vector<double>> &a, const std::vector<std::vector<double>> &b,
                              const std::vector<bool> &use)
  {
    if (a.size() != b.size() || a.empty())
      throw std::invalid_argument("least_squares_factor: need the same number of replicas, at least one");
    std::vector<std::vector<double>> f, e;
    Factor out;
    for (std::size_t k = 0; k < a.size(); ++k)
      {
        double ab = 0, bb = 0;
        int points = 0;
        for (std::size_t i = 0; i < a[k].size(); ++i)
          if ((use.empty() || use[i]) && std::isfinite(a[k][i]) && std::isfinite(b[k][i]))
            {
              ab += a[k][i] * b[k][i];
              bb += b[k][i] * b[k][i];
              ++points;
            }
        f.push_back({bb > 0 ? ab / bb : nan});
        e.push_back({nan});
        out.points = std::max(out.points, points);
      }
    const Series s = combine_replicas(f, e);
    out.value = s.mean[0];
    out.error = s.error[0];
    out.replicas = int(a.size());
    return out;
  }

  double student_threshold(double gaussian_threshold, int dof)
  {
    if (dof < 1)
      return nan;
    // tail mass of the Gaussian beyond the threshold, both sides
    const double tail = std::erfc(gaussian_threshold / std::sqrt(2.0));
    // two-sided tail of t beyond x: I_{dof/(dof+x^2)}(dof/2, 1/2); by the integral of the density
    const double nu = dof;
    const double norm = std::exp(std::lgamma(0.5 * (nu + 1)) - std::lgamma(0.5 * nu)) / std::sqrt(nu * M_PI);
    const auto density = [&](double t) { return norm * std::pow(1.0 + t * t / nu, -0.5 * (nu + 1)); };
    // 2 int_x^inf p(t) dt through t = x / s, s in (0, 1]: dt = x / s^2 ds (Simpson in s)
    const auto two_sided_tail = [&](double x) {
      const int m = 2000;
      double sum = 0;
      for (int j = 0; j <= m; ++j)
        {
          const double s = std::max(double(j) / m, 1e-12);
          const double w = (j == 0 || j == m) ? 1.0 : (j % 2 ? 4.0 : 2.0);
          sum += w * density(x / s) * x / (s * s);
        }
      return 2.0 * sum / (3.0 * m);
    };
    double lo = gaussian_threshold * 0.5, hi = 1e4;
    for (int it = 0; it < 200; ++it)
      {
        const double mid = std::sqrt(lo * hi);
        (two_sided_tail(mid) > tail ? lo : hi) = mid;
      }
    return std::sqrt(lo * hi);
  }

  Series replica_ratio(const std::vector<std::vector<double>> &a, const std::vector<std::vector<double>> &b)
  {
    if (a.size() != b.size() || a.empty())
      throw std::invalid_argument("replica_ratio: need the same number of replicas, at least one");
    std::vector<std::vector<double>> r(a.size()), e(a.size());
    for (std::size_t k = 0; k < a.size(); ++k)
      {
        if (a[k].size() != b[k].size())
          throw std::invalid_argument("replica_ratio: profiles differ in length");
        r[k].resize(a[k].size());
        for (std::size_t i = 0; i < a[k].size(); ++i)
          r[k][i] = b[k][i] != 0 ? a[k][i] / b[k][i] : nan;
        e[k].assign(a[k].size(), nan); // no in-run error: the replicas' scatter alone
      }
    return combine_replicas(r, e);
  }
} // namespace granscale::coupling
