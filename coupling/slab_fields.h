// Coarse-graining with one resolved direction (slabs: profiles across a bed
// or a channel), at many widths in one pass.
//
// Particle data are first accumulated exactly into fine bins of width delta
// along the resolved axis (SlabBins): flights (straight or parabolic) by the
// exact time spent in each bin with the exact time integrals of v and v (x) v,
// collisions by their impulse dp_i (x) r_ij spread uniformly along the bond,
// wall hits by their impulse at the contact point.  The fields of a kernel phi
// of width w are then the fine-binned sums convolved with phi (smooth_slab):
// the value at bin centre y_k is sum_m B_m [Phi(y_k - y_m + delta/2) -
// Phi(y_k - y_m - delta/2)] / delta, i.e. each bin's content spread uniformly
// over its bin and coarse-grained with phi.  Binning forgets where in its bin
// a particle was, so the resolution is that of a kernel of variance about
// w^2 + delta^2/6 (w^2 + delta^2/12 from the spreading, as much again from the
// positions within the bins); choose delta <= w/5 for 1 %.  Every
// deposit is done once whatever the number of widths; each width costs one
// discrete convolution of the bins.  Sum rules hold to round-off: the
// smoothing weights sum to one, so the integral of each field equals the sum
// of its deposits (for any kernel and width), provided the bins cover the
// kernel's support (periodic axes wrap; walled axes get padding bins).
//
// Conventions (docs/outputs.md): mass 1, stress compressive-positive,
// collisional stress sum over collisions of dp_i (x) r_ij, r_ij = x_i - x_j.
// No deal.II.
#pragma once

#include "coupling/kernel.h"

#include <vector>

namespace granscale::coupling
{
  struct SlabGeometry
  {
    int dim = 2;            ///< number of velocity components (1, 2, 3)
    int axis = 1;           ///< the resolved axis
    double lower = 0.0;     ///< domain along the axis
    double upper = 1.0;
    bool periodic = false;  ///< periodic along the axis (else walls at lower and upper)
    double cross_section = 1.0; ///< length (2D) or area (3D) of the directions averaged over
    double bin = 0.05;      ///< fine bin delta (choose well below the smallest width)
    double padding = 0.0;   ///< walled axes: extra length beyond each wall (>= the largest kernel support);
                            ///< the bins are placed so that the lower wall's plane is a bin centre
  };

  /// Fine-binned sums over a window; see the file comment.
  class SlabBins
  {
  public:
    explicit SlabBins(const SlabGeometry &g);

    /// An instantaneous sample of a particle at position y with velocity v, with weight `weight`
    /// (snapshot averaging: weight 1 per snapshot and add_weight(1) per snapshot).
    void add_particle(double y, const double *v, double weight = 1.0);
    /// A flight of duration dt from y0 with velocity v and constant acceleration a (dim components):
    /// the exact time integrals of 1, v and v (x) v in each bin.
    void add_flight(double y0, const double *v, const double *a, double dt);
    /// A collision at the moment of contact: particle i at y_i, r_ij = x_i - x_j, impulse dp on i, the
    /// energy it dissipated (booked at the contact point, y_i - r_ij/2).
    void add_collision(double y_i, const double *r_ij, const double *dp, double dissipated = 0.0);
    /// A wall hit: impulse dp given to the particle at the contact point y_c.
    void add_wall_hit(double y_c, const double *dp);
    /// Add to the normalisation of the averages: the window duration (or the number of snapshots).
    void add_weight(double w) { weight_ += w; }

    const SlabGeometry &geometry() const { return g_; }
    int bins() const { return n_; }
    double bin_centre(int k) const { return origin_ + (k + 0.5) * g_.bin; }
    double weight() const { return weight_; }
    /// Components per bin: mass, momentum[dim], kinetic[dim*dim], collisional[dim*dim], traction[dim],
    /// dissipation.
    int components() const { return 2 + 3 * g_.dim + 2 * g_.dim * g_.dim; }
    const std::vector<double> &data() const { return data_; }
    void clear();
    /// Add the sums and the weight of `other` (same geometry).
    void accumulate(const SlabBins &other);
    /// Replace the sums and the weight (a checkpoint's); std::invalid_argument for a wrong size.
    void restore(const std::vector<double> &data, double weight);

  private:
    int bin_of(double y) const; ///< bin index with periodic wrap (or clamped into the padding)
    int wrap(long k) const;     ///< an unwrapped bin index into the bins (periodic wrap or clamp)
    void deposit_interval(double t1, double t2, const double *v, const double *a, int bin);

    SlabGeometry g_;
    int n_ = 0;
    double origin_ = 0;
    double weight_ = 0;
    std::vector<double> data_; ///< bins x components
  };

  /// Fields of one kernel and width, on the bin centres (per unit length (or area) of the averaged
  /// directions and per unit length along the axis: densities in the full dim-dimensional sense).
  struct SlabFields
  {
    KernelKind kernel = KernelKind::gaussian;
    double width = 0;           ///< the kernel's w
    double effective_width = 0; ///< sqrt(w^2 + delta^2/6): the resolution including the binning
    std::vector<double> y;
    std::vector<double> density;   ///< rho = n (mass 1)
    std::vector<double> velocity;  ///< bins x dim: u = j / rho (0 where rho = 0)
    std::vector<double> kinetic;   ///< bins x dim x dim: K - rho u (x) u
    std::vector<double> collisional; ///< bins x dim x dim
    std::vector<double> traction;  ///< bins x dim: boundary traction density
    std::vector<double> temperature; ///< tr(kinetic) / (dim n)
    std::vector<double> pressure_kinetic, pressure_collisional; ///< traces / dim
    std::vector<double> dissipation; ///< collisional energy loss per unit volume and time (at the contact points)
  };

  /// The slab geometry of a walled box's coarse-graining across its last axis: walls at 0 and
  /// `height`, fine bin `bin` (0: the smallest width / 5), padding the widest kernel's support plus
  /// a diameter.  The walled scenes and `granscale cg` use it, so a replay bins exactly as the run.
  SlabGeometry walled_slab_geometry(int dim, double height, double cross_section, double diameter,
                                    const std::vector<double> &widths, KernelKind kernel, double bin);

  /// Smooth the bins with a kernel of width w (one pass over the bins per width).
  SlabFields smooth_slab(const SlabBins &bins, KernelKind kernel, double w);

  /// Several widths from the same bins.
  std::vector<SlabFields> smooth_slab(const SlabBins &bins, KernelKind kernel, const std::vector<double> &widths);
} // namespace granscale::coupling
