#include "scenes/measurements/intermittency.h"

#include "common/hdf5_file.h"
#include "scenes/summary_keys.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granscale::scenes
{
  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();

    /// Mean, rms deviation, skewness and flatness of x.
    std::array<double, 4> moments(const std::vector<double> &x)
    {
      if (x.size() < 2)
        return {nan, nan, nan, nan};
      double mean = 0;
      for (double v : x)
        mean += v;
      mean /= double(x.size());
      double m2 = 0, m3 = 0, m4 = 0;
      for (double v : x)
        {
          const double d = v - mean;
          m2 += d * d;
          m3 += d * d * d;
          m4 += d * d * d * d;
        }
      m2 /= double(x.size());
      m3 /= double(x.size());
      m4 /= double(x.size());
      if (!(m2 > 0))
        return {mean, 0.0, nan, nan};
      return {mean, std::sqrt(m2), m3 / std::pow(m2, 1.5), m4 / (m2 * m2)};
    }

    /// Skewness and flatness of x(t + lag) - x(t) over the lags of 1, 4, 16, 64 samples for which
    /// the series has ten times the lag, pooled over `series` interleaved series of `x` (sample-
    /// major; NaN entries, and increments from or to them, left out).
    void lag_moments(const std::vector<double> &x, std::size_t series, std::vector<double> &lags,
                     std::vector<double> &skewness, std::vector<double> &flatness)
    {
      const std::size_t samples = series > 0 ? x.size() / series : 0;
      for (std::size_t lag : {1, 4, 16, 64})
        {
          if (lag * 10 > samples)
            break;
          std::vector<double> d;
          for (std::size_t i = lag; i < samples; ++i)
            for (std::size_t k = 0; k < series; ++k)
              {
                const double a = x[i * series + k], b = x[(i - lag) * series + k];
                if (std::isfinite(a) && std::isfinite(b))
                  d.push_back(a - b);
              }
          const std::array<double, 4> m = moments(d);
          lags.push_back(double(lag));
          skewness.push_back(m[2]);
          flatness.push_back(m[3]);
        }
    }
  } // namespace

  Intermittency::Intermittency(int dim, int axis, const double *box, double height, double cell,
                               double sample_interval)
    : dim_(dim)
    , axis_(axis)
    , rows_(std::max(1, int(std::ceil(height / cell - 1e-9))))
    , cell_(cell)
    , sample_interval_(sample_interval)
    , row_sums_(std::size_t(rows_) * sums, 0.0)
  {
    for (int k = 0; k < dim; ++k)
      if (k != axis)
        {
          box_[k] = box[k];
          columns_[k] = std::max(1, int(std::lround(box[k] / cell)));
          per_row_ *= columns_[k];
        }
  }

  void Intermittency::add(const ParticleSample &sample)
  {
    const int per_row = per_row_;
    std::vector<int> count(std::size_t(rows_) * per_row, 0);
    std::vector<double> velocity(count.size(), 0.0), column_sum(std::size_t(per_row), 0.0),
      column_count(std::size_t(per_row), 0.0);
    double height_sum = 0, energy = 0, energy_squares = 0;
    for (std::size_t i = 0; i < sample.size(); ++i)
      {
        const double y = sample.position(i, axis_);
        height_sum += y;
        int column = 0;
        double e = 0;
        for (int k = 0; k < dim_; ++k)
          {
            e += 0.5 * sample.velocity(i, k) * sample.velocity(i, k);
            if (k != axis_)
              {
                double x = sample.position(i, k) / box_[k];
                x -= std::floor(x);
                column = column * columns_[k] + std::min(columns_[k] - 1, int(x * columns_[k]));
              }
          }
        energy += e;
        energy_squares += e * e;
        const int index = std::clamp(int(std::floor(y / cell_)), 0, rows_ - 1) * per_row + column;
        ++count[std::size_t(index)];
        velocity[std::size_t(index)] += sample.velocity(i, axis_);
        column_sum[std::size_t(column)] += y;
        column_count[std::size_t(column)] += 1;
      }
    for (int r = 0; r < rows_; ++r)
      {
        double *s = &row_sums_[std::size_t(r) * sums];
        for (int c = 0; c < per_row; ++c)
          {
            const std::size_t at = std::size_t(r) * per_row + c;
            if (count[at] == 0)
              continue;
            const double n = count[at], u = velocity[at] / n;
            s[cells] += 1;
            s[Sum::u] += u;
            s[Sum::count] += n;
            s[count_u] += n * u;
            s[count_count] += n * n;
            s[u_u] += u * u;
          }
      }
    if (sample.size() > 0)
      {
        centre_of_mass_.push_back(height_sum / double(sample.size()));
        energy_.push_back(energy / double(sample.size()));
        participation_.push_back(energy_squares > 0 ? energy * energy / (double(sample.size()) * energy_squares) : nan);
        for (int c = 0; c < per_row; ++c)
          column_heights_.push_back(column_count[std::size_t(c)] > 0
                                      ? column_sum[std::size_t(c)] / column_count[std::size_t(c)]
                                      : nan);
      }
  }

  void Intermittency::save(BinaryWriter &put) const
  {
    put(row_sums_);
    put(centre_of_mass_);
    put(energy_);
    put(participation_);
    put(column_heights_);
  }

  void Intermittency::load(BinaryReader &get)
  {
    get(row_sums_);
    get(centre_of_mass_);
    get(energy_);
    get(participation_);
    get(column_heights_);
    const std::size_t samples = centre_of_mass_.size();
    if (energy_.size() != samples || participation_.size() != samples ||
        column_heights_.size() != samples * std::size_t(per_row_))
      throw std::runtime_error("checkpoint is corrupt (intermittency series of unequal lengths)");
  }

  double Intermittency::correlation(int row) const
  {
    double cov = 0, var_n = 0, var_u = 0;
    for (int r = 0; r < rows_; ++r)
      {
        if (row >= 0 && r != row)
          continue;
        const double *s = &row_sums_[std::size_t(r) * sums];
        if (s[cells] < 2)
          continue;
        cov += s[count_u] - s[Sum::count] * s[Sum::u] / s[cells];
        var_n += s[count_count] - s[Sum::count] * s[Sum::count] / s[cells];
        var_u += s[u_u] - s[Sum::u] * s[Sum::u] / s[cells];
      }
    return var_n > 0 && var_u > 0 ? cov / std::sqrt(var_n * var_u) : nan;
  }

  void Intermittency::summarize(JsonObject &j) const
  {
    if (centre_of_mass_.empty())
      return;
    double occupied = 0, u = 0;
    for (int r = 0; r < rows_; ++r)
      {
        occupied += row_sums_[std::size_t(r) * sums + cells];
        u += row_sums_[std::size_t(r) * sums + Sum::u];
      }
    j.set(keys::intermittency_cell, cell_);
    j.set(keys::intermittency_density_velocity_correlation, correlation(-1));
    j.set(keys::intermittency_cell_velocity, occupied > 0 ? u / occupied : nan);
    const std::array<double, 4> c = moments(centre_of_mass_);
    std::vector<double> increments;
    for (std::size_t i = 1; i < centre_of_mass_.size(); ++i)
      increments.push_back(centre_of_mass_[i] - centre_of_mass_[i - 1]);
    const std::array<double, 4> d = moments(increments);
    j.set(keys::intermittency_centre_of_mass_rms, c[1]);
    j.set(keys::intermittency_centre_of_mass_skewness, c[2]);
    j.set(keys::intermittency_increment_skewness, d[2]);
    j.set(keys::intermittency_increment_flatness, d[3]);
    // the increments X(t + lag) - X(t) over lags of 1, 4, 16, 64 samples: a sudden rise on any of these
    // time scales shows as skewness and flatness there
    std::vector<double> lags, skewness, flatness;
    lag_moments(centre_of_mass_, 1, lags, skewness, flatness);
    j.set(keys::intermittency_increment_lags, lags);
    j.set(keys::intermittency_increment_skewness_lags, skewness);
    j.set(keys::intermittency_increment_flatness_lags, flatness);
    // the same for each column's centre of mass (an explosion of part of the bed) and for the
    // kinetic energy (one seen in the velocities)
    std::vector<double> unused, column_skewness, column_flatness, energy_skewness, energy_flatness;
    lag_moments(column_heights_, std::size_t(per_row_), unused, column_skewness, column_flatness);
    unused.clear();
    lag_moments(energy_, 1, unused, energy_skewness, energy_flatness);
    j.set(keys::intermittency_columns, per_row_);
    j.set(keys::intermittency_column_increment_skewness_lags, column_skewness);
    j.set(keys::intermittency_column_increment_flatness_lags, column_flatness);
    const std::array<double, 4> e = moments(energy_);
    j.set(keys::intermittency_energy_relative_rms, e[0] > 0 ? e[1] / e[0] : nan);
    j.set(keys::intermittency_energy_skewness, e[2]);
    j.set(keys::intermittency_energy_increment_skewness_lags, energy_skewness);
    j.set(keys::intermittency_energy_increment_flatness_lags, energy_flatness);
    // bursts: the samples with at least twice the mean energy, and who carries the energy in them
    double participation = 0, burst_participation = 0;
    std::size_t bursts = 0;
    for (std::size_t i = 0; i < energy_.size(); ++i)
      {
        participation += participation_[i] / double(energy_.size());
        if (energy_[i] >= 2 * e[0])
          {
            ++bursts;
            burst_participation += participation_[i];
          }
      }
    j.set(keys::intermittency_energy_bursts, double(bursts) / double(energy_.size()));
    j.set(keys::intermittency_energy_participation, participation);
    j.set(keys::intermittency_energy_burst_participation, bursts > 0 ? burst_participation / double(bursts) : nan);
  }

  void Intermittency::write(Hdf5File &h5) const
  {
    if (centre_of_mass_.empty())
      return;
    const int per_row = per_row_;
    std::vector<double> y, velocity, correlation_row, occupancy, occupied;
    for (int r = 0; r < rows_; ++r)
      {
        const double *s = &row_sums_[std::size_t(r) * sums];
        y.push_back((r + 0.5) * cell_);
        velocity.push_back(s[cells] > 0 ? s[Sum::u] / s[cells] : nan);
        correlation_row.push_back(correlation(r));
        occupancy.push_back(s[cells] > 0 ? s[Sum::count] / s[cells] : nan);
        occupied.push_back(s[cells] / (double(centre_of_mass_.size()) * per_row));
      }
    h5.write("/intermittency/y", y);
    h5.write("/intermittency/cell_velocity", velocity);
    h5.write("/intermittency/density_velocity_correlation", correlation_row);
    h5.write("/intermittency/occupancy", occupancy);
    h5.write("/intermittency/occupied_fraction", occupied);
    h5.write("/intermittency/centre_of_mass", centre_of_mass_);
    h5.attribute("/intermittency/centre_of_mass", "sample_interval", sample_interval_);
    h5.write("/intermittency/kinetic_energy", energy_);
    h5.write("/intermittency/energy_participation", participation_);
    h5.write("/intermittency/column_centre_of_mass", column_heights_, centre_of_mass_.size(), std::size_t(per_row_));
    h5.attribute("/intermittency", "description",
                 "per row of cells along the walled axis (y: row centres), over the occupied cells and the "
                 "production samples: the mean of a cell's mean walled velocity (cell_velocity), the correlation "
                 "of a cell's particle count with it, the mean count of an occupied cell and the occupied "
                 "fraction; and per sample the centre of mass along the walled axis, the kinetic energy per particle, "
                 "the share of the particles carrying it and each column's centre of mass (NaN: empty; docs/outputs.md)");
  }
} // namespace granscale::scenes
