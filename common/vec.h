// Small fixed-size vectors for the particle engine.
//
// The engine works in 1, 2 and 3 dimensions with the dimension as a template
// parameter, so every loop below has a compile-time trip count and is
// unrolled by the compiler.  The type is an aggregate of `dim` doubles with no
// padding, so an array of particles is laid out contiguously.
#pragma once

#include <cmath>

namespace granscale
{
  template <int dim>
  struct Vec
  {
    double c[dim];

    static Vec zero()
    {
      Vec r;
      for (int k = 0; k < dim; ++k)
        r.c[k] = 0.0;
      return r;
    }
    double &operator[](int k) { return c[k]; }
    double operator[](int k) const { return c[k]; }

    Vec &operator+=(const Vec &o)
    {
      for (int k = 0; k < dim; ++k)
        c[k] += o.c[k];
      return *this;
    }
    Vec &operator-=(const Vec &o)
    {
      for (int k = 0; k < dim; ++k)
        c[k] -= o.c[k];
      return *this;
    }
    Vec &operator*=(double s)
    {
      for (int k = 0; k < dim; ++k)
        c[k] *= s;
      return *this;
    }
  };

  template <int dim>
  inline Vec<dim> operator+(Vec<dim> a, const Vec<dim> &b)
  {
    return a += b;
  }
  template <int dim>
  inline Vec<dim> operator-(Vec<dim> a, const Vec<dim> &b)
  {
    return a -= b;
  }
  template <int dim>
  inline Vec<dim> operator*(double s, Vec<dim> a)
  {
    return a *= s;
  }
  template <int dim>
  inline double dot(const Vec<dim> &a, const Vec<dim> &b)
  {
    double s = 0.0;
    for (int k = 0; k < dim; ++k)
      s += a.c[k] * b.c[k];
    return s;
  }
  template <int dim>
  inline double norm_square(const Vec<dim> &a)
  {
    return dot(a, a);
  }
  /// a + s b, the free-flight update written once.
  template <int dim>
  inline Vec<dim> axpy(const Vec<dim> &a, double s, const Vec<dim> &b)
  {
    Vec<dim> r;
    for (int k = 0; k < dim; ++k)
      r.c[k] = a.c[k] + s * b.c[k];
    return r;
  }

  /// Symmetric-or-not dim x dim tensor, row major, used for stress sums.
  template <int dim>
  struct Tensor2
  {
    double c[dim][dim];
    static Tensor2 zero()
    {
      Tensor2 t;
      for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b)
          t.c[a][b] = 0.0;
      return t;
    }
    /// this += s * (u (x) w)
    void add_outer(double s, const Vec<dim> &u, const Vec<dim> &w)
    {
      for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b)
          c[a][b] += s * u.c[a] * w.c[b];
    }
    void add(double s, const Tensor2 &o)
    {
      for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b)
          c[a][b] += s * o.c[a][b];
    }
    double trace() const
    {
      double s = 0.0;
      for (int a = 0; a < dim; ++a)
        s += c[a][a];
      return s;
    }
  };
} // namespace granscale
