// Forward-mode automatic differentiation with a fixed number of directions.
//
// Dual<N, V> holds a value of type V and its N partial derivatives (also of
// type V), so Dual<2, Dual<6>> carries second derivatives: the steady
// solvers use the inner level for d p / d(ln n) inside p' = dp/dy and the
// outer level for the exact Jacobian with respect to the local unknowns.
// The closures (continuum/closures.h) are templates on the scalar type and
// are differentiated through this type; tests/continuum checks the result
// against finite differences.  No deal.II here.
#pragma once

#include <array>
#include <cmath>
#include <type_traits>

namespace granscale::continuum
{
  template <int N, typename V = double>
  struct Dual
  {
    V v{};
    std::array<V, N> d{};

    Dual() = default;
    Dual(const V &x) : v(x) {} // NOLINT: constants convert implicitly
    template <typename W = V, std::enable_if_t<!std::is_same_v<W, double>, int> = 0>
    Dual(double x) : v(x) {} // NOLINT

    /// The k-th independent variable with value x.
    static Dual variable(const V &x, int k)
    {
      Dual r(x);
      r.d[k] = V(1.0);
      return r;
    }

    Dual &operator+=(const Dual &b)
    {
      v += b.v;
      for (int k = 0; k < N; ++k)
        d[k] += b.d[k];
      return *this;
    }
    Dual &operator-=(const Dual &b)
    {
      v -= b.v;
      for (int k = 0; k < N; ++k)
        d[k] -= b.d[k];
      return *this;
    }
    Dual &operator*=(const Dual &b)
    {
      for (int k = 0; k < N; ++k)
        d[k] = d[k] * b.v + v * b.d[k];
      v *= b.v;
      return *this;
    }
    Dual &operator/=(const Dual &b)
    {
      const V inv = V(1.0) / b.v;
      v *= inv;
      for (int k = 0; k < N; ++k)
        d[k] = (d[k] - v * b.d[k]) * inv;
      return *this;
    }
  };

  // Value of a plain or dual number, for comparisons and branches.
  inline double value(double x) { return x; }
  template <int N, typename V>
  double value(const Dual<N, V> &x)
  {
    return value(x.v);
  }

  template <int N, typename V>
  Dual<N, V> operator-(const Dual<N, V> &a)
  {
    Dual<N, V> r;
    r.v = -a.v;
    for (int k = 0; k < N; ++k)
      r.d[k] = -a.d[k];
    return r;
  }

#define GRANSCALE_DUAL_BINARY(OP, OPEQ)                                                                          \
  template <int N, typename V>                                                                                 \
  Dual<N, V> operator OP(Dual<N, V> a, const Dual<N, V> &b)                                                    \
  {                                                                                                            \
    return a OPEQ b;                                                                                           \
  }                                                                                                            \
  template <int N, typename V>                                                                                 \
  Dual<N, V> operator OP(Dual<N, V> a, double b)                                                               \
  {                                                                                                            \
    return a OPEQ Dual<N, V>(b);                                                                               \
  }                                                                                                            \
  template <int N, typename V>                                                                                 \
  Dual<N, V> operator OP(double a, const Dual<N, V> &b)                                                        \
  {                                                                                                            \
    return Dual<N, V>(a) OPEQ b;                                                                               \
  }                                                                                                            \
  template <int N, typename V, std::enable_if_t<!std::is_same_v<V, double>, int> = 0>                          \
  Dual<N, V> operator OP(Dual<N, V> a, const V &b)                                                             \
  {                                                                                                            \
    return a OPEQ Dual<N, V>(b);                                                                               \
  }                                                                                                            \
  template <int N, typename V, std::enable_if_t<!std::is_same_v<V, double>, int> = 0>                          \
  Dual<N, V> operator OP(const V &a, const Dual<N, V> &b)                                                      \
  {                                                                                                            \
    return Dual<N, V>(a) OPEQ b;                                                                               \
  }
  GRANSCALE_DUAL_BINARY(+, +=)
  GRANSCALE_DUAL_BINARY(-, -=)
  GRANSCALE_DUAL_BINARY(*, *=)
  GRANSCALE_DUAL_BINARY(/, /=)
#undef GRANSCALE_DUAL_BINARY

  /// Apply a function with value f and derivative df (both at a.v) by the chain rule.
  template <int N, typename V>
  Dual<N, V> chain(const Dual<N, V> &a, const V &f, const V &df)
  {
    Dual<N, V> r;
    r.v = f;
    for (int k = 0; k < N; ++k)
      r.d[k] = df * a.d[k];
    return r;
  }

  template <int N, typename V>
  Dual<N, V> sqrt(const Dual<N, V> &a)
  {
    using std::sqrt;
    const V s = sqrt(a.v);
    return chain(a, s, V(0.5) / s);
  }
  template <int N, typename V>
  Dual<N, V> exp(const Dual<N, V> &a)
  {
    using std::exp;
    const V e = exp(a.v);
    return chain(a, e, e);
  }
  template <int N, typename V>
  Dual<N, V> log(const Dual<N, V> &a)
  {
    using std::log;
    return chain(a, V(log(a.v)), V(1.0) / a.v);
  }
  template <int N, typename V>
  Dual<N, V> sin(const Dual<N, V> &a)
  {
    using std::cos;
    using std::sin;
    return chain(a, V(sin(a.v)), V(cos(a.v)));
  }
  template <int N, typename V>
  Dual<N, V> cos(const Dual<N, V> &a)
  {
    using std::cos;
    using std::sin;
    return chain(a, V(cos(a.v)), V(-sin(a.v)));
  }
  template <int N, typename V>
  Dual<N, V> erfc(const Dual<N, V> &a)
  {
    using std::erfc;
    using std::exp;
    return chain(a, V(erfc(a.v)), V(-M_2_SQRTPI) * exp(-a.v * a.v));
  }
  template <int N, typename V>
  Dual<N, V> pow(const Dual<N, V> &a, double p)
  {
    using std::pow;
    const V f = pow(a.v, p);
    return chain(a, f, V(p) * pow(a.v, p - 1.0));
  }
} // namespace granscale::continuum
