// Coarse-graining kernels of one variable, each normalised and specified by
// its standard deviation w, so that kernels compare at equal resolution
// (shared/reference/coarse-graining.md):
//   gaussian   truncated at 3 s and renormalised, s chosen so that the truncated std is w
//              (s = 1.01360 w: truncation alone would give 0.98658 s);
//   lucy       (5/4c)(1 + 3|x|/c)(1 - |x|/c)^3 on |x| < c, c = sqrt(21/2) w (variance 2 c^2 / 21);
//   heaviside  uniform on |x| < a, a = sqrt(3) w.
// value() is the density, cdf() its integral from -infinity.  Products of
// these make the kernels of several resolved directions.  No deal.II.
#pragma once

#include "common/name_table.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace granscale::coupling
{
  enum class KernelKind
  {
    gaussian,
    lucy,
    heaviside
  };

  inline const NameTable<KernelKind, 3> kernel_names{
    "kernel", {{{KernelKind::gaussian, "gaussian"}, {KernelKind::lucy, "lucy"}, {KernelKind::heaviside, "heaviside"}}}};

  class Kernel
  {
  public:
    Kernel(KernelKind kind, double w) : kind_(kind), w_(w)
    {
      if (!(w > 0))
        throw std::invalid_argument("kernel width must be positive");
      switch (kind)
        {
          case KernelKind::gaussian:
            {
              // variance of a normal truncated at +-3: 1 - 6 phi(3) / (2 Phi(3) - 1)
              const double phi3 = std::exp(-4.5) / std::sqrt(2 * M_PI), mass = std::erf(3 / std::sqrt(2.0));
              s_ = w / std::sqrt(1.0 - 6.0 * phi3 / mass);
              support_ = 3.0 * s_;
              norm_ = 1.0 / mass;
              break;
            }
          case KernelKind::lucy:
            support_ = std::sqrt(10.5) * w;
            break;
          case KernelKind::heaviside:
            support_ = std::sqrt(3.0) * w;
            break;
        }
    }

    KernelKind kind() const { return kind_; }
    double width() const { return w_; }
    /// Half-width of the support: the kernel vanishes for |x| >= support().
    double support() const { return support_; }

    double value(double x) const
    {
      const double ax = std::abs(x);
      if (ax >= support_)
        return 0.0;
      switch (kind_)
        {
          case KernelKind::gaussian:
            return norm_ * std::exp(-0.5 * x * x / (s_ * s_)) / (s_ * std::sqrt(2 * M_PI));
          case KernelKind::lucy:
            {
              const double u = ax / support_, m = 1.0 - u;
              return 1.25 / support_ * (1.0 + 3.0 * u) * m * m * m;
            }
          case KernelKind::heaviside:
            return 0.5 / support_;
        }
      return 0.0;
    }

    double cdf(double x) const
    {
      if (x <= -support_)
        return 0.0;
      if (x >= support_)
        return 1.0;
      switch (kind_)
        {
          case KernelKind::gaussian:
            return 0.5 + 0.5 * norm_ * std::erf(x / (s_ * std::sqrt(2.0)));
          case KernelKind::lucy:
            {
              const double u = std::abs(x) / support_;
              const double half = 1.25 * (u - 2 * u * u * u + 2 * u * u * u * u - 0.6 * u * u * u * u * u);
              return x < 0 ? 0.5 - half : 0.5 + half;
            }
          case KernelKind::heaviside:
            return 0.5 + 0.5 * x / support_;
        }
      return 0.0;
    }

  private:
    KernelKind kind_;
    double w_, s_ = 0, support_ = 0, norm_ = 1;
  };
} // namespace granscale::coupling
