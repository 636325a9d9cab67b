// The arithmetic of a continuum run paired with particles; see flow_pairing.h.
#include "coupling/flow_pairing.h"

#include "continuum/lateral_profiles.h"
#include "coupling/compare.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granscale::coupling
{
  std::vector<double> packed(const GridFlow &f)
  {
    const int d = f.grid.dim;
    std::vector<double> out(f.n.size() * (d + 2));
    for (std::size_t c = 0; c < f.n.size(); ++c)
      {
        out[c * (d + 2)] = f.n[c];
        for (int k = 0; k < d; ++k)
          out[c * (d + 2) + 1 + k] = f.u[c * d + k];
        out[c * (d + 2) + 1 + d] = f.T[c];
      }
    return out;
  }

  GridFlow unpacked(const PointGrid &grid, const std::vector<double> &values)
  {
    const int d = grid.dim;
    const std::size_t cells = grid.size();
    GridFlow f;
    f.grid = grid;
    f.n.resize(cells);
    f.u.resize(cells * d);
    f.T.resize(cells);
    for (std::size_t c = 0; c < cells; ++c)
      {
        f.n[c] = values[c * (d + 2)];
        for (int k = 0; k < d; ++k)
          f.u[c * d + k] = values[c * (d + 2) + 1 + k];
        f.T[c] = values[c * (d + 2) + 1 + d];
      }
    return f;
  }

  WindowFieldSums::WindowFieldSums(const PointGrid &grid, const Kernel &kernel)
    : grid_(grid)
    , kernel_(kernel)
    , sums_(grid, kernel)
    , s1_(grid.size() * (grid.dim + 2), 0.0)
    , s2_(s1_.size(), 0.0)
  {}

  void WindowFieldSums::add(const std::vector<double> &x, const std::vector<double> &v)
  {
    const int d = grid_.dim, comps = d + 2;
    sums_.add(x, v);
    const GridFlow one = particle_fields(grid_, x, v, kernel_);
    for (std::size_t c = 0; c < grid_.size(); ++c)
      for (int q = 0; q < comps; ++q)
        {
          const double f = q == 0 ? one.n[c] : q <= d ? one.u[c * d + q - 1] : one.T[c];
          s1_[c * comps + q] += f;
          s2_[c * comps + q] += f * f;
        }
  }

  WindowFields WindowFieldSums::fields() const
  {
    WindowFields w;
    w.mean = sums_.fields();
    w.snapshots = sums_.snapshots();
    const double k = w.snapshots;
    w.error.assign(s1_.size(), std::numeric_limits<double>::quiet_NaN());
    if (w.snapshots >= 2)
      for (std::size_t i = 0; i < w.error.size(); ++i)
        {
          const double mean = s1_[i] / k, var = std::max(0.0, (s2_[i] / k - mean * mean) * k / (k - 1.0));
          w.error[i] = std::sqrt(var / k);
        }
    return w;
  }

  RowBands row_bands(const GridFlow &particles, double sigma, double width)
  {
    const PointGrid &g = particles.grid;
    const int rows = g.cells[1], cols = g.cells[0];
    RowBands b;
    b.n.assign(rows, 0.0);
    b.T.assign(rows, 0.0);
    for (int j = 0; j < rows; ++j)
      {
        b.y.push_back((j + 0.5) * g.spacing(1));
        double mass = 0, heat = 0;
        for (int i = 0; i < cols; ++i)
          {
            mass += particles.n[j * cols + i];
            heat += particles.n[j * cols + i] * particles.T[j * cols + i];
          }
        b.n[j] = mass / cols;
        b.T[j] = mass > 0 ? heat / mass : 0.0;
      }
    b.knudsen = knudsen_number(2, sigma, b.y, b.n, b.T, {}, width);
    for (std::size_t k = 0; k < 3; ++k)
      {
        b.cells[k].assign(g.size(), false);
        for (int j = 0; j < rows; ++j)
          if (in_band(knudsen_bands[k], b.knudsen[j]))
            for (int i = 0; i < cols; ++i)
              b.cells[k][j * cols + i] = true;
      }
    return b;
  }

  TopExtension extend_dilute_top(GridFlow &initial, const RowBands &b, const DiluteTop &top)
  {
    TopExtension out;
    const PointGrid &grid = initial.grid;
    const int dim = grid.dim, rows = grid.cells[1], cols = grid.cells[0];
    const std::vector<double> &n_row = b.n, &T_row = b.T;
    const int densest = int(std::max_element(n_row.begin(), n_row.end()) - n_row.begin());
    int edge = -1;
    for (int j = densest + 1; j < rows; ++j)
      if (!(b.knudsen[j] < kinetic_knudsen_limit))
        {
          edge = j;
          break;
        }
    if (!(edge > 0 && T_row[edge - 1] > 0))
      return out;
    const double y_edge = b.y[edge - 1], n_edge = n_row[edge - 1], T_edge = T_row[edge - 1];
    const auto at = [&](const std::vector<double> &f, double y) {
      return interpolate(top.y, f, std::vector<double>{y}).front();
    };
    bool shaped = !top.y.empty();
    for (int j = edge - 1; shaped && j < rows; ++j)
      shaped = at(top.n, b.y[j]) > 0 && at(top.T, b.y[j]) > 0; // NaN fails too
    const double n_scale = shaped ? n_edge / at(top.n, y_edge) : 1.0,
                 T_scale = shaped ? T_edge / at(top.T, y_edge) : 1.0;
    for (int j = edge; j < rows; ++j)
      {
        const double n = shaped ? n_scale * at(top.n, b.y[j]) : n_edge * std::exp(-top.gravity * (b.y[j] - y_edge) / T_edge);
        const double T = shaped ? T_scale * at(top.T, b.y[j]) : T_edge;
        for (int i = 0; i < cols; ++i)
          {
            const std::size_t c = std::size_t(j) * cols + i;
            initial.n[c] = n;
            initial.T[c] = T;
            for (int k = 0; k < dim; ++k)
              initial.u[c * dim + k] = 0.0;
          }
        ++out.rows;
      }
    out.kind = shaped ? "steady_1d" : "isothermal";
    return out;
  }

  int lift_empty_cells(GridFlow &initial, std::size_t cells)
  {
    const std::size_t all = initial.grid.size();
    double mean_n = 0, mean_T = 0;
    for (std::size_t c = 0; c < all; ++c)
      {
        mean_n += initial.n[c] / all;
        mean_T += initial.n[c] * initial.T[c];
      }
    mean_T /= mean_n * all;
    int lifted = 0;
    for (std::size_t c = 0; c < cells; ++c)
      if (initial.n[c] < 1e-3 * mean_n)
        {
          initial.n[c] = 1e-3 * mean_n;
          initial.T[c] = mean_T;
          ++lifted;
        }
      else if (initial.T[c] < 1e-3 * mean_T)
        {
          initial.T[c] = 1e-3 * mean_T;
          ++lifted;
        }
    return lifted;
  }

  FlowPairingSeries::FlowPairingSeries(const PointGrid &grid, double sigma, double width)
    : grid_(grid)
    , sigma_(sigma)
    , width_(width)
  {}

  void FlowPairingSeries::add(double t, std::size_t record, const std::vector<double> &mean,
                              double continuum_mean_temperature, const WindowFields &p)
  {
    const int comps = grid_.dim + 2;
    const std::size_t n_cells = grid_.size();
    // the continuum at t (deterministic, it carries no noise to average away; the particles' window
    // mean stands for their state at t, as it did for the initial state)
    const GridFlow continuum = unpacked(grid_, mean);
    const FlowDifference d = rms_difference(continuum, p.mean);
    double mass = 0, heat = 0;
    for (std::size_t c = 0; c < n_cells; ++c)
      {
        mass += p.mean.n[c];
        heat += p.mean.n[c] * p.mean.T[c];
      }
    temperature_ratio.push_back(continuum_mean_temperature / (heat / mass));
    times.push_back(t);
    record_index.push_back(double(record));
    rms_n.push_back(d.n);
    rms_u.push_back(d.u);
    rms_T.push_back(d.T);
    const std::vector<double> pg = packed(p.mean);
    particle_grid.insert(particle_grid.end(), pg.begin(), pg.end());
    for (std::size_t i = 0; i < pg.size(); ++i)
      z_grid.push_back((mean[i] - pg[i]) / p.error[i]);
    if (!grid_.walled_last)
      return;
    const RowBands b = row_bands(p.mean, sigma_, width_);
    knudsen.insert(knudsen.end(), b.knudsen.begin(), b.knudsen.end());
    band_rows = b.y;
    for (std::size_t k = 0; k < 3; ++k)
      {
        const FlowDifference db = rms_difference(continuum, p.mean, b.cells[k]);
        band_n[k].push_back(db.n);
        band_u[k].push_back(db.u);
        band_T[k].push_back(db.T);
        // cells of the band where some field's |z| > 3 (NaN without errors)
        int failing = 0, counted = 0;
        for (std::size_t c = 0; c < n_cells; ++c)
          if (b.cells[k][c] && std::isfinite(p.error[c * comps]))
            {
              ++counted;
              for (int q = 0; q < comps; ++q)
                if (std::abs((mean[c * comps + q] - pg[c * comps + q]) / p.error[c * comps + q]) > 3)
                  {
                    ++failing;
                    break;
                  }
            }
        band_failing[k].push_back(counted > 0 ? double(failing) / counted : std::numeric_limits<double>::quiet_NaN());
      }
    // the convection of both, measured alike: the largest rms_x u_y / sqrt(T) over the rows of the
    // hydrodynamic band (a nearly empty row's T is no measure of its thermal speed)
    auto roll = [&](const std::vector<double> &values, std::vector<double> &n_rows, std::vector<double> &T_rows) {
      const continuum::LateralProfiles lp =
        continuum::lateral_profiles(values, unsigned(grid_.cells[0]), unsigned(grid_.cells[1]), grid_.box[1]);
      n_rows.insert(n_rows.end(), lp.n.begin(), lp.n.end());
      T_rows.insert(T_rows.end(), lp.T.begin(), lp.T.end());
      double amplitude = 0;
      for (std::size_t row = 0; row < lp.rms_uy.size(); ++row)
        if (in_band(KnudsenBand::hydrodynamic, b.knudsen[row]))
          amplitude = std::max(amplitude, lp.rms_uy[row]);
      return amplitude;
    };
    roll_particles.push_back(roll(pg, profile_n_particles, profile_T_particles));
    roll_continuum.push_back(roll(mean, profile_n_continuum, profile_T_continuum));
  }

  double FlowPairingSeries::parting_time(const std::vector<double> &rms, double threshold, double t0) const
  {
    for (std::size_t i = 0; i < rms.size(); ++i)
      if (rms[i] > threshold)
        return times[i] - t0;
    return std::numeric_limits<double>::quiet_NaN();
  }
} // namespace granscale::coupling
