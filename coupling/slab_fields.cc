// Slab coarse-graining; see slab_fields.h.
#include "coupling/slab_fields.h"

#include "coupling/derive.h"
#include "coupling/flight.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granscale::coupling
{
  SlabBins::SlabBins(const SlabGeometry &g) : g_(g)
  {
    if (g.dim < 1 || g.dim > 3 || g.axis < 0 || g.axis >= g.dim)
      throw std::invalid_argument("slab geometry: dimension 1-3 and an axis below it");
    if (!(g.upper > g.lower) || !(g.bin > 0) || !(g.cross_section > 0) || g.padding < 0)
      throw std::invalid_argument("slab geometry: upper > lower, bin > 0, cross section > 0, padding >= 0");
    const double pad = g.periodic ? 0.0 : g.padding;
    const double length = g.upper - g.lower;
    if (g.periodic)
      {
        n_ = std::max(1, int(std::lround(length / g.bin)));
        g_.bin = length / n_; // bins tile the period exactly
      }
    else
      {
        // the walls' planes are bin centres: a wall's traction then sits where its contacts are
        // (binning spreads a point deposit symmetrically about it), which makes the momentum
        // balance of the fields exact at the walls (tests/coupling/test_slab_observer.cc)
        const int pad_bins = int(std::ceil(pad / g.bin));
        n_ = int(std::ceil(length / g.bin)) + 2 * pad_bins + 1;
      }
    origin_ = g.periodic ? g.lower : g.lower - (std::ceil(pad / g.bin) + 0.5) * g.bin;
    data_.assign(std::size_t(n_) * components(), 0.0);
  }

  void SlabBins::clear()
  {
    std::fill(data_.begin(), data_.end(), 0.0);
    weight_ = 0;
  }

  void SlabBins::accumulate(const SlabBins &other)
  {
    if (other.data_.size() != data_.size())
      throw std::invalid_argument("SlabBins::accumulate: different geometries");
    for (std::size_t i = 0; i < data_.size(); ++i)
      data_[i] += other.data_[i];
    weight_ += other.weight_;
  }

  int SlabBins::wrap(long k) const
  {
    if (g_.periodic)
      {
        k %= n_;
        if (k < 0)
          k += n_;
        return int(k);
      }
    return int(std::clamp<long>(k, 0, n_ - 1));
  }

  int SlabBins::bin_of(double y) const { return wrap(long(std::floor((y - origin_) / g_.bin))); }

  void SlabBins::add_particle(double y, const double *v, double weight)
  {
    const int d = g_.dim;
    double *b = &data_[std::size_t(bin_of(y)) * components()];
    b[0] += weight;
    for (int c = 0; c < d; ++c)
      b[1 + c] += weight * v[c];
    for (int c = 0; c < d; ++c)
      for (int e = 0; e < d; ++e)
        b[1 + d + c * d + e] += weight * v[c] * v[e];
  }

  void SlabBins::deposit_interval(double t1, double t2, const double *v, const double *a, int bin)
  {
    if (!(t2 > t1))
      return;
    const int d = g_.dim;
    const double i0 = t2 - t1, i1 = 0.5 * (t2 * t2 - t1 * t1), i2 = (t2 * t2 * t2 - t1 * t1 * t1) / 3.0;
    double *b = &data_[std::size_t(bin) * components()];
    b[0] += i0;
    for (int c = 0; c < d; ++c)
      b[1 + c] += v[c] * i0 + a[c] * i1;
    for (int c = 0; c < d; ++c)
      for (int e = 0; e < d; ++e)
        b[1 + d + c * d + e] += v[c] * v[e] * i0 + (v[c] * a[e] + a[c] * v[e]) * i1 + a[c] * a[e] * i2;
  }

  void SlabBins::add_flight(double y0, const double *v, const double *a, double dt)
  {
    if (!(dt > 0))
      return;
    const double vy = v[g_.axis], ay = a ? a[g_.axis] : 0.0;
    const double zero[3] = {0, 0, 0};
    const double *acc = a ? a : zero;
    double pieces[3];
    const int n_pieces = detail::monotone_pieces(vy, ay, dt, pieces);
    auto y_at = [&](double t) { return y0 + vy * t + 0.5 * ay * t * t; };
    auto time_at = [&](double level, double ta, double tb) {
      return detail::time_at_level(y0, vy, ay, level, ta, tb);
    };
    for (int p = 0; p < n_pieces; ++p)
      {
        const double ta = pieces[p], tb = pieces[p + 1];
        const double ya = y_at(ta), yb = y_at(tb);
        if (ya == yb)
          {
            deposit_interval(ta, tb, v, acc, bin_of(ya));
            continue;
          }
        const bool up = yb > ya;
        // walk the bin boundaries between ya and yb (unwrapped coordinates)
        long k = long(std::floor((ya - origin_) / g_.bin));
        double t = ta;
        while (true)
          {
            const double boundary = origin_ + (up ? (k + 1) : k) * g_.bin;
            const bool last = up ? boundary >= yb : boundary <= yb;
            const double t_next = last ? tb : std::clamp(time_at(boundary, ta, tb), t, tb);
            deposit_interval(t, t_next, v, acc, wrap(k));
            if (last)
              break;
            t = t_next;
            k += up ? 1 : -1;
          }
      }
  }

  void SlabBins::add_collision(double y_i, const double *r_ij, const double *dp, double dissipated)
  {
    const int d = g_.dim, off = 1 + d + d * d;
    const double dy = r_ij[g_.axis];
    const double y_j = y_i - dy; // unwrapped
    if (dissipated != 0.0)
      data_[std::size_t(bin_of(y_i - 0.5 * dy)) * components() + components() - 1] += dissipated;
    auto deposit = [&](int bin, double fraction) {
      double *b = &data_[std::size_t(bin) * components() + off];
      for (int c = 0; c < d; ++c)
        for (int e = 0; e < d; ++e)
          b[c * d + e] += fraction * dp[c] * r_ij[e];
    };
    if (dy == 0.0)
      {
        deposit(bin_of(y_i), 1.0);
        return;
      }
    const double lo = std::min(y_i, y_j), hi = std::max(y_i, y_j), length = hi - lo;
    long k = long(std::floor((lo - origin_) / g_.bin));
    double y = lo;
    while (y < hi)
      {
        const double boundary = std::min(hi, origin_ + (k + 1) * g_.bin);
        deposit(wrap(k), (boundary - y) / length);
        y = boundary;
        ++k;
      }
  }

  void SlabBins::add_wall_hit(double y_c, const double *dp)
  {
    const int d = g_.dim, off = 1 + d + 2 * d * d;
    double *b = &data_[std::size_t(bin_of(y_c)) * components() + off];
    for (int c = 0; c < d; ++c)
      b[c] += dp[c];
  }

  void SlabBins::restore(const std::vector<double> &data, double weight)
  {
    if (data.size() != data_.size())
      throw std::invalid_argument("SlabBins::restore: the checkpoint's bins do not match the geometry");
    data_ = data;
    weight_ = weight;
  }

  SlabGeometry walled_slab_geometry(int dim, double height, double cross_section, double diameter,
                                    const std::vector<double> &widths, KernelKind kernel, double bin)
  {
    if (widths.empty())
      throw std::invalid_argument("walled_slab_geometry: no widths");
    SlabGeometry g;
    g.dim = dim;
    g.axis = dim - 1;
    g.lower = 0.0;
    g.upper = height;
    g.periodic = false;
    g.cross_section = cross_section;
    const double w_min = *std::min_element(widths.begin(), widths.end());
    const double w_max = *std::max_element(widths.begin(), widths.end());
    g.bin = bin > 0 ? bin : w_min / 5.0;
    g.padding = Kernel(kernel, w_max).support() + diameter;
    return g;
  }

  SlabFields smooth_slab(const SlabBins &bins, KernelKind kind, double w)
  {
    const SlabGeometry &g = bins.geometry();
    const Kernel kernel(kind, w);
    const int n = bins.bins(), nc = bins.components(), d = g.dim;
    const double delta = g.bin;
    if (g.periodic && kernel.support() > 0.5 * n * delta)
      throw std::invalid_argument("kernel support exceeds half the period: use a smaller width");
    // weights of the convolution with box(delta): W_j = Phi((j + 1/2) delta) - Phi((j - 1/2) delta)
    const int reach = int(std::ceil(kernel.support() / delta + 0.5));
    std::vector<double> weight(2 * reach + 1);
    for (int j = -reach; j <= reach; ++j)
      weight[j + reach] = kernel.cdf((j + 0.5) * delta) - kernel.cdf((j - 0.5) * delta);
    std::vector<double> smooth(std::size_t(n) * nc, 0.0);
    const auto &data = bins.data();
    for (int m = 0; m < n; ++m)
      {
        const double *src = &data[std::size_t(m) * nc];
        bool empty = true;
        for (int c = 0; c < nc && empty; ++c)
          empty = src[c] == 0.0;
        if (empty)
          continue;
        for (int j = -reach; j <= reach; ++j)
          {
            int k = m + j;
            if (g.periodic)
              k = ((k % n) + n) % n;
            else if (k < 0 || k >= n)
              continue; // outside the padded domain: padding must cover the support
            const double wj = weight[j + reach];
            double *dst = &smooth[std::size_t(k) * nc];
            for (int c = 0; c < nc; ++c)
              dst[c] += wj * src[c];
          }
      }
    SlabFields f;
    f.kernel = kind;
    f.width = w;
    f.effective_width = std::sqrt(w * w + delta * delta / 6.0);
    const double norm = 1.0 / (bins.weight() * delta * g.cross_section);
    f.y.resize(n);
    f.density.assign(n, 0.0);
    f.velocity.assign(std::size_t(n) * d, 0.0);
    f.kinetic.assign(std::size_t(n) * d * d, 0.0);
    f.collisional.assign(std::size_t(n) * d * d, 0.0);
    f.traction.assign(std::size_t(n) * d, 0.0);
    f.temperature.assign(n, 0.0);
    f.pressure_kinetic.assign(n, 0.0);
    f.pressure_collisional.assign(n, 0.0);
    f.dissipation.assign(n, 0.0);
    for (int k = 0; k < n; ++k)
      {
        const double *s = &smooth[std::size_t(k) * nc];
        f.y[k] = bins.bin_centre(k);
        double rho, tr_k, tr_c;
        detail::derive_point(s, norm, d, rho, &f.velocity[k * d], &f.kinetic[k * d * d], &f.collisional[k * d * d], tr_k,
                             tr_c);
        f.density[k] = rho;
        for (int c = 0; c < d; ++c)
          f.traction[k * d + c] = s[1 + d + 2 * d * d + c] * norm;
        f.dissipation[k] = s[nc - 1] * norm;
        f.pressure_kinetic[k] = tr_k / d;
        f.pressure_collisional[k] = tr_c / d;
        f.temperature[k] = rho > 0 ? tr_k / (d * rho) : 0.0;
      }
    return f;
  }

  std::vector<SlabFields> smooth_slab(const SlabBins &bins, KernelKind kernel, const std::vector<double> &widths)
  {
    std::vector<SlabFields> out;
    out.reserve(widths.size());
    for (double w : widths)
      out.push_back(smooth_slab(bins, kernel, w));
    return out;
  }
} // namespace granscale::coupling
