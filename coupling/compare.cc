#include "coupling/compare.h"

#include "common/kinetic_theory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granscale::coupling
{
  namespace
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
  }

  Series combine_replicas(const std::vector<std::vector<double>> &values,
                          const std::vector<std::vector<double>> &errors)
  {
    if (values.empty() || values.size() != errors.size())
      throw std::invalid_argument("combine_replicas: need as many error sets as value sets, at least one");
    const std::size_t points = values[0].size(), replicas = values.size();
    for (std::size_t k = 0; k < replicas; ++k)
      if (values[k].size() != points || errors[k].size() != points)
        throw std::invalid_argument("combine_replicas: replicas differ in length");
    Series s{std::vector<double>(points, nan), std::vector<double>(points, nan)};
    const double R = double(replicas);
    for (std::size_t i = 0; i < points; ++i)
      {
        double sum = 0, pooled = 0;
        bool finite = true;
        for (std::size_t k = 0; k < replicas; ++k)
          {
            finite = finite && std::isfinite(values[k][i]);
            sum += values[k][i];
            pooled += errors[k][i] * errors[k][i];
          }
        if (!finite)
          continue;
        const double mean = sum / R;
        double error = std::sqrt(pooled) / R;
        if (replicas >= 3)
          {
            double var = 0;
            for (std::size_t k = 0; k < replicas; ++k)
              var += (values[k][i] - mean) * (values[k][i] - mean);
            var /= (R - 1.0);
            error = std::isfinite(error) ? std::max(error, std::sqrt(var / R)) : std::sqrt(var / R);
          }
        s.mean[i] = mean;
        s.error[i] = error;
      }
    return s;
  }

  std::vector<double> interpolate(const std::vector<double> &x, const std::vector<double> &f,
                                  const std::vector<double> &at)
  {
    if (x.size() != f.size() || x.size() < 2)
      throw std::invalid_argument("interpolate: need at least two points and one value per point");
    std::vector<double> out(at.size(), nan);
    for (std::size_t i = 0; i < at.size(); ++i)
      {
        const double a = at[i];
        if (!(a >= x.front() && a <= x.back()))
          continue;
        auto hi = std::upper_bound(x.begin(), x.end(), a);
        std::size_t j = std::min<std::size_t>(std::max<std::ptrdiff_t>(hi - x.begin(), 1), x.size() - 1);
        const double t = x[j] > x[j - 1] ? (a - x[j - 1]) / (x[j] - x[j - 1]) : 0.0;
        out[i] = (1.0 - t) * f[j - 1] + t * f[j];
      }
    return out;
  }

  std::vector<double> smooth_profile(const std::vector<double> &y, const std::vector<double> &f,
                                     const coupling::Kernel &kernel, const std::vector<double> &at)
  {
    if (y.size() != f.size() || y.size() < 2)
      throw std::invalid_argument("smooth_profile: need at least two points and one value per point");
    static const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    std::vector<double> out(at.size(), 0.0);
    const double reach = kernel.support();
    for (std::size_t i = 0; i < at.size(); ++i)
      {
        double sum = 0;
        for (std::size_t j = 0; j + 1 < y.size(); ++j)
          {
            const double a = y[j], b = y[j + 1];
            if (b <= at[i] - reach || a >= at[i] + reach || !(b > a))
              continue;
            // the kernel is smooth inside its support except at its edge and (Lucy) the centre:
            // split the interval there so that the Gauss rule sees smooth pieces
            double cuts[5] = {a, b, at[i] - reach, at[i], at[i] + reach};
            std::sort(cuts, cuts + 5);
            for (int c = 0; c + 1 < 5; ++c)
              {
                const double lo = std::max(a, cuts[c]), hi = std::min(b, cuts[c + 1]);
                if (!(hi > lo))
                  continue;
                // sub-pieces of at most 1/16 of the support: 3-point Gauss is then exact to ~1e-9
                const int parts = int(std::ceil((hi - lo) / (reach / 16.0)));
                const double h = (hi - lo) / parts;
                for (int part = 0; part < parts; ++part)
                  {
                    const double mid = lo + (part + 0.5) * h, half = 0.5 * h;
                    for (int q = 0; q < 3; ++q)
                      {
                        const double yq = mid + half * gx[q], t = (yq - a) / (b - a);
                        sum += gw[q] * half * ((1.0 - t) * f[j] + t * f[j + 1]) * kernel.value(at[i] - yq);
                      }
                  }
              }
          }
        out[i] = sum;
      }
    return out;
  }

  Discrepancy compare(const std::vector<double> &y, const Series &particles, const std::vector<double> &model,
                      double threshold, const std::vector<bool> &use)
  {
    const std::size_t n = y.size();
    if (particles.mean.size() != n || particles.error.size() != n || model.size() != n ||
        (!use.empty() && use.size() != n))
      throw std::invalid_argument("compare: profiles differ in length");
    Discrepancy d;
    d.difference.assign(n, nan);
    d.z.assign(n, nan);
    double rel2 = 0, err2 = 0;
    int failing = 0;
    bool open = false;
    for (std::size_t i = 0; i < n; ++i)
      {
        const bool ok = (use.empty() || use[i]) && std::isfinite(model[i]) && std::isfinite(particles.mean[i]) &&
                        std::isfinite(particles.error[i]) && particles.error[i] > 0;
        bool fails = false;
        if (ok)
          {
            d.difference[i] = model[i] - particles.mean[i];
            d.z[i] = d.difference[i] / particles.error[i];
            d.max_abs_z = std::max(d.max_abs_z, std::abs(d.z[i]));
            ++d.compared;
            if (particles.mean[i] != 0)
              {
                rel2 += std::pow(d.difference[i] / particles.mean[i], 2);
                err2 += std::pow(particles.error[i] / particles.mean[i], 2);
              }
            fails = std::abs(d.z[i]) > threshold;
            failing += fails;
          }
        if (fails && !open)
          {
            d.failing.push_back({y[i], y[i]});
            open = true;
          }
        else if (fails)
          d.failing.back().second = y[i];
        else if (ok)
          open = false; // points that are not compared do not split a failing region
      }
    if (d.compared > 0)
      {
        d.failing_fraction = double(failing) / d.compared;
        d.rms_relative = std::sqrt(rel2 / d.compared);
        d.rms_relative_error = std::sqrt(err2 / d.compared);
      }
    return d;
  }

  const char *name(KnudsenBand band)
  {
    switch (band)
      {
        case KnudsenBand::hydrodynamic:
          return "hydrodynamic";
        case KnudsenBand::transitional:
          return "transitional";
        case KnudsenBand::kinetic:
          return "kinetic";
      }
    return "";
  }

  bool in_band(KnudsenBand band, double knudsen)
  {
    if (!std::isfinite(knudsen))
      return false;
    switch (band)
      {
        case KnudsenBand::hydrodynamic:
          return knudsen < hydrodynamic_knudsen_limit;
        case KnudsenBand::transitional:
          return knudsen >= hydrodynamic_knudsen_limit && knudsen < kinetic_knudsen_limit;
        case KnudsenBand::kinetic:
          return knudsen >= kinetic_knudsen_limit;
      }
    return false;
  }

  Discrepancy compare_in_band(const std::vector<double> &y, const Series &particles, const std::vector<double> &model,
                              double threshold, const std::vector<bool> &use, const std::vector<double> &knudsen,
                              KnudsenBand band)
  {
    if (knudsen.size() != y.size())
      throw std::invalid_argument("compare_in_band: the Knudsen profile differs in length");
    std::vector<bool> in(y.size());
    for (std::size_t i = 0; i < y.size(); ++i)
      in[i] = (use.empty() || use[i]) && in_band(band, knudsen[i]);
    return compare(y, particles, model, threshold, in);
  }

  double mean_free_path(int dim, double sigma, double n)
  {
    if (dim != 2 && dim != 3)
      throw std::invalid_argument("mean_free_path: dimension 2 or 3");
    const double nu = n * kinetic_theory::particle_volume(dim, sigma);
    const double cross = dim == 2 ? 2.0 * sigma : M_PI * sigma * sigma;
    return 1.0 / (std::sqrt(2.0) * cross * n * kinetic_theory::contact_value(dim, nu));
  }

  std::vector<double> knudsen_number(int dim, double sigma, const std::vector<double> &y, const std::vector<double> &n,
                                     const std::vector<double> &T, const std::vector<double> &u, double stencil)
  {
    const std::size_t m = y.size();
    if (n.size() != m || T.size() != m || (!u.empty() && u.size() != m) || m < 3)
      throw std::invalid_argument("knudsen_number: profiles differ in length or have fewer than 3 points");
    std::vector<double> kn(m, nan);
    for (std::size_t i = 0; i < m; ++i)
      {
        std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == m ? m - 1 : i + 1;
        while (a > 0 && y[i] - y[a - 1] <= stencil && std::isfinite(n[a - 1]) && std::isfinite(T[a - 1]))
          --a;
        while (b + 1 < m && y[b + 1] - y[i] <= stencil && std::isfinite(n[b + 1]) && std::isfinite(T[b + 1]))
          ++b;
        if (!std::isfinite(n[a]) || !std::isfinite(T[a]) || !std::isfinite(n[b]) || !std::isfinite(T[b]))
          continue;
        const double dy = y[b] - y[a];
        if (!(n[i] > 0) || !(T[i] > 0) || !(dy > 0))
          continue;
        double inverse_length = std::abs((n[b] - n[a]) / dy) / n[i];
        inverse_length = std::max(inverse_length, std::abs((T[b] - T[a]) / dy) / T[i]);
        if (!u.empty())
          inverse_length = std::max(inverse_length, std::abs((u[b] - u[a]) / dy) / std::sqrt(T[i]));
        kn[i] = mean_free_path(dim, sigma, n[i]) * inverse_length;
      }
    return kn;
  }

  std::vector<double> crossings(const std::vector<double> &y, const std::vector<double> &f, double level,
                                const std::vector<bool> &use)
  {
    if (f.size() != y.size() || (!use.empty() && use.size() != y.size()))
      throw std::invalid_argument("crossings: profiles differ in length");
    std::vector<double> out;
    std::size_t previous = y.size();
    for (std::size_t i = 0; i < y.size(); ++i)
      {
        if (!(use.empty() || use[i]) || !std::isfinite(f[i]))
          continue;
        if (previous < y.size())
          {
            const double a = f[previous] - level, b = f[i] - level;
            if ((a < 0) != (b < 0) && a != b)
              out.push_back(y[previous] + (y[i] - y[previous]) * a / (a - b));
          }
        previous = i;
      }
    return out;
  }

  WallLayers wall_layers(const std::vector<double> &y, const Series &pressure_yy, const Series &pressure,
                         const std::vector<bool> &use, double level)
  {
    const std::size_t m = y.size();
    if (pressure_yy.mean.size() != m || pressure.mean.size() != m || pressure_yy.error.size() != m ||
        pressure.error.size() != m || (!use.empty() && use.size() != m))
      throw std::invalid_argument("wall_layers: profiles differ in length");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::size_t> points;
    for (std::size_t i = 0; i < m; ++i)
      if ((use.empty() || use[i]) && std::isfinite(pressure_yy.mean[i]) && std::isfinite(pressure.mean[i]) &&
          pressure.mean[i] > 0)
        points.push_back(i);
    const auto anisotropic = [&](std::size_t i) {
      const double p = pressure.mean[i], a = pressure_yy.mean[i] / p - 1.0;
      const double e = std::hypot(pressure_yy.error[i] / p, pressure_yy.mean[i] * pressure.error[i] / (p * p));
      return std::abs(a) > level && std::abs(a) > 2.0 * e;
    };
    WallLayers w{nan, nan, std::vector<bool>(m, false)};
    // each layer ends after its last anisotropic point within the third of the range nearest its end
    const std::size_t count = points.size(), third = (count + 2) / 3;
    std::size_t lo = 0, hi = count;
    for (std::size_t k = 0; k < third; ++k)
      if (anisotropic(points[k]))
        lo = k + 1;
    for (std::size_t k = 0; k < third; ++k)
      if (anisotropic(points[count - 1 - k]))
        hi = count - 1 - k;
    if (lo >= hi)
      return w;
    w.bottom_edge = y[points[lo]];
    w.top_edge = y[points[hi - 1]];
    for (std::size_t k = lo; k < hi; ++k)
      w.inside[points[k]] = true;
    return w;
  }

  ProfileMinimum profile_minimum(const std::vector<double> &y, const std::vector<double> &f,
                                 const std::vector<double> &error, const std::vector<bool> &use)
  {
    if (f.size() != y.size() || (!use.empty() && use.size() != y.size()) || (!error.empty() && error.size() != y.size()))
      throw std::invalid_argument("profile_minimum: profiles differ in length");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    ProfileMinimum m{false, y.size(), nan, nan, nan, nan, nan};
    std::vector<std::size_t> points;
    for (std::size_t i = 0; i < y.size(); ++i)
      if ((use.empty() || use[i]) && std::isfinite(f[i]))
        points.push_back(i);
    if (points.empty())
      return m;
    std::size_t lowest = 0;
    for (std::size_t k = 1; k < points.size(); ++k)
      if (f[points[k]] < f[points[lowest]])
        lowest = k;
    const std::size_t i = points[lowest];
    m.index = i;
    m.y = y[i];
    m.value = f[i];
    m.error = error.empty() ? nan : error[i];
    m.interior = lowest > 0 && lowest + 1 < points.size();
    m.first = lowest == 0;
    if (lowest + 1 >= points.size())
      return m; // nothing above it
    std::size_t highest = lowest + 1;
    for (std::size_t k = lowest + 1; k < points.size(); ++k)
      if (f[points[k]] > f[points[highest]])
        highest = k;
    const std::size_t j = points[highest];
    m.rise = f[j] / f[i];
    if (!error.empty())
      m.rise_z = (f[j] - f[i]) / std::sqrt(error[i] * error[i] + error[j] * error[j]);
    return m;
  }

  DensityPowerLaw density_power_law_above(const ProfileMinimum &minimum, const std::vector<double> &n,
                                          const std::vector<double> &T, const std::vector<double> &n_error,
                                          const std::vector<double> &T_error, const std::vector<bool> &use)
  {
    if (n.size() != T.size() || (!use.empty() && use.size() != n.size()) ||
        (!n_error.empty() && n_error.size() != n.size()) || (!T_error.empty() && T_error.size() != n.size()))
      throw std::invalid_argument("density_power_law_above: profiles differ in length");
    DensityPowerLaw law;
    if (minimum.index >= n.size())
      return law;
    std::vector<double> x, y, sx, sy;
    const bool errors = !n_error.empty() && !T_error.empty();
    for (std::size_t i = minimum.index + 1; i < n.size(); ++i)
      if ((use.empty() || use[i]) && n[i] > 0 && T[i] > 0 && std::isfinite(n[i]) && std::isfinite(T[i]))
        {
          x.push_back(std::log(n[i]));
          y.push_back(std::log(T[i]));
          sx.push_back(errors ? n_error[i] / n[i] : 0.0);
          sy.push_back(errors ? T_error[i] / T[i] : 0.0);
        }
    const std::size_t k = x.size();
    if (k < 3)
      return law;
    law.points = int(k);
    law.dof = int(k) - 2;
    law.density_span = std::exp(*std::max_element(x.begin(), x.end()) - *std::min_element(x.begin(), x.end()));
    // ln T = a + s ln n, s = -beta
    double slope = 0, intercept = 0, slope_variance = 0, chi2 = 0;
    for (int pass = 0; pass < (errors ? 20 : 1); ++pass)
      {
        std::vector<double> w(k, 1.0);
        if (errors)
          for (std::size_t i = 0; i < k; ++i)
            {
              const double v = sy[i] * sy[i] + slope * slope * sx[i] * sx[i];
              w[i] = v > 0 ? 1.0 / v : 0.0;
            }
        double sw = 0, swx = 0, swy = 0;
        for (std::size_t i = 0; i < k; ++i)
          {
            sw += w[i];
            swx += w[i] * x[i];
            swy += w[i] * y[i];
          }
        if (!(sw > 0))
          return law;
        const double mx = swx / sw, my = swy / sw;
        double sxx = 0, sxy = 0;
        for (std::size_t i = 0; i < k; ++i)
          {
            sxx += w[i] * (x[i] - mx) * (x[i] - mx);
            sxy += w[i] * (x[i] - mx) * (y[i] - my);
          }
        if (!(sxx > 0))
          return law;
        const double next = sxy / sxx;
        intercept = my - next * mx;
        chi2 = 0;
        for (std::size_t i = 0; i < k; ++i)
          chi2 += w[i] * std::pow(y[i] - intercept - next * x[i], 2);
        slope_variance = errors ? 1.0 / sxx : chi2 / law.dof / sxx;
        const bool done = std::abs(next - slope) < 1e-12 * (1 + std::abs(slope));
        slope = next;
        if (done)
          break;
      }
    if (errors && chi2 > law.dof)
      slope_variance *= chi2 / law.dof;
    law.beta = -slope;
    law.error = std::sqrt(slope_variance);
    law.chi2 = errors ? chi2 : std::numeric_limits<double>::quiet_NaN();
    return law;
  }

  double rms_relative_difference(const std::vector<double> &a, const std::vector<double> &reference,
                                 const std::vector<bool> &use)
  {
    if (a.size() != reference.size() || (!use.empty() && use.size() != a.size()))
      throw std::invalid_argument("rms_relative_difference: profiles differ in length");
    double sum = 0;
    int count = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if ((use.empty() || use[i]) && std::isfinite(a[i]) && std::isfinite(reference[i]) && reference[i] != 0)
        {
          sum += std::pow((a[i] - reference[i]) / reference[i], 2);
          ++count;
        }
    return count ? std::sqrt(sum / count) : nan;
  }

  const char *verdict(const Discrepancy &d, double failing_fraction)
  {
    return d.compared == 0 ? "not compared" : d.failing_fraction <= failing_fraction ? "agrees" : "fails";
  }
} // namespace granscale::coupling
