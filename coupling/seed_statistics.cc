// The seed's snapshot statistics; see seed_statistics.h.
//
// Row of one sample (doubles):
//   boxes on:        P(m) pooled over rows (cap + 1) | sum of box T (cap + 1) | sum of box T / row T
//                    (cap + 1) | boxes dropped (above the cap) | particles per row of boxes (rows)
//   correlation on:  ordered pairs within each radius (radii) | N (N - 1)
//   velocity tails:  component histogram (component_histogram_bins)
//   local tails:     the components standardised in their boxes (component_histogram_bins)
#include "coupling/seed_statistics.h"

#include "common/statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granscale::coupling
{
  struct SeedStatistics::Result
  {
    ClusterMasses clusters;
    PowerLawFit power_law;
    TemperatureByMass temperature, relative;
    double beta = std::nan(""), beta_relative = std::nan(""), dropped = 0;
    CorrelationIntegral correlation;
    std::array<double, 2> d2{{std::nan(""), std::nan("")}};
    std::vector<double> components, local_components;
    TailFit tails, local_tails;
  };

  SeedStatistics::SeedStatistics(const SeedStatisticsSettings &settings)
    : s_(settings)
  {
    if (boxes_on())
      {
        if (s_.cap < 1)
          throw std::invalid_argument("seed statistics: the occupation cap must be >= 1");
        row_totals_.reset(s_.boxes, s_.row_axis, s_.cap, s_.dim);
      }
    if (const std::string problem = local_tails_problem(s_.local_tails_from); !problem.empty())
      throw std::invalid_argument("seed statistics: the local tails' threshold " + problem);
    if (correlation_on() && !(s_.r_min > 0 && s_.r_max > s_.r_min && s_.radii >= 2))
      throw std::invalid_argument("seed statistics: need 0 < r_min < r_max and at least two radii");
    row_ = (boxes_on() ? 3 * std::size_t(s_.cap + 1) + 1 + std::size_t(row_totals_.rows) : 0) + (correlation_on() ? std::size_t(s_.radii) + 1 : 0) +
           (s_.velocity_histogram ? std::size_t(component_histogram_bins) : 0) +
           (s_.local_tails() ? std::size_t(component_histogram_bins) : 0);
  }

  void map_rods_to_free_line(const PointSet &p, const std::vector<double> &v, double sigma, PointSet &free,
                             std::vector<double> &free_v)
  {
    if (p.dim != 1 || !p.periodic[0])
      throw std::invalid_argument("free-length boxes are for a periodic line of rods");
    const std::size_t n = p.size();
    const double length = p.box[0] - double(n) * sigma;
    if (!(length > 0))
      throw std::invalid_argument("free-length boxes: the rods fill the line");
    std::vector<std::size_t> order(n);
    std::vector<double> ring(n); // each rod's place on [0, L)
    for (std::size_t i = 0; i < n; ++i)
      {
        order[i] = i;
        ring[i] = p.x[i] - p.box[0] * std::floor(p.x[i] / p.box[0]);
      }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ring[a] < ring[b]; });
    free = p;
    free.box[0] = length;
    free_v.resize(n);
    const double origin = n > 0 ? ring[order[0]] : 0.0;
    for (std::size_t k = 0; k < n; ++k)
      {
        const double y = ring[order[k]] - origin - double(k) * sigma; // the gaps to its left, summed
        free.x[k] = std::clamp(y, 0.0, std::nextafter(length, 0.0));   // round-off at contact
        free_v[k] = v[order[k]];
      }
  }

  void SeedStatistics::add(const PointSet &points, const std::vector<double> &velocities)
  {
    std::vector<double> row;
    row.reserve(row_);
    PointSet free;
    std::vector<double> free_v;
    const bool on_free_line = boxes_on() && s_.cluster_boxes == ClusterBoxes::free_length;
    if (on_free_line)
      map_rods_to_free_line(points, velocities, s_.rod_length, free, free_v);
    const PointSet &p = on_free_line ? free : points;
    const std::vector<double> &v = on_free_line ? free_v : velocities;
    if (boxes_on())
      {
        BoxStatistics b;
        b.reset(s_.boxes, s_.row_axis, s_.cap, s_.dim);
        add_box_statistics(p, v, b);
        const ClusterMasses pooled = b.pooled_masses(s_.dim);
        const TemperatureByMass t = b.pooled_temperature(false), r = b.pooled_temperature(true);
        row.insert(row.end(), pooled.histogram.begin(), pooled.histogram.end());
        row.insert(row.end(), t.sum_t.begin(), t.sum_t.end());
        row.insert(row.end(), r.sum_t.begin(), r.sum_t.end());
        row.push_back(b.dropped);
        for (int q = 0; q < b.rows; ++q)
          {
            double particles = 0;
            for (int m = 0; m <= s_.cap; ++m)
              particles += m * b.boxes[std::size_t(q) * (s_.cap + 1) + m];
            row.push_back(particles);
          }
        if (b.rows > 1)
          for (std::size_t q = 0; q < b.boxes.size(); ++q)
            {
              row_totals_.boxes[q] += b.boxes[q];
              row_totals_.sum_t[q] += b.sum_t[q];
              row_totals_.sum_t_relative[q] += b.sum_t_relative[q];
            }
      }
    if (correlation_on())
      {
        CorrelationIntegral c = make_correlation_integral(s_.r_min, s_.r_max, s_.radii);
        add_pairs(points, c); // in space, whatever the boxes
        row.insert(row.end(), c.pairs.begin(), c.pairs.end());
        row.push_back(c.normalisation);
      }
    if (s_.velocity_histogram)
      {
        std::vector<double> h;
        add_component_histogram(velocities, points.dim, h);
        h.resize(component_histogram_bins, 0.0);
        row.insert(row.end(), h.begin(), h.end());
      }
    if (s_.local_tails())
      {
        std::vector<double> h;
        add_local_component_histogram(p, v, s_.boxes, s_.local_tails_from, s_.cap, h);
        row.insert(row.end(), h.begin(), h.end());
      }
    rows_.insert(rows_.end(), row.begin(), row.end());
  }

  namespace
  {
    /// T_g(m) ~ m^(-beta) fitted over m in [2, 3 x the mean occupation] (at least [2, 3]): beta and
    /// the fit's error (NaN with fewer than three occupations, line_fit).
    std::array<double, 2> beta_over_occupations(const TemperatureByMass &t, double mean_occupation)
    {
      return fit_beta(t, 2, std::max(3, int(std::ceil(3 * mean_occupation))));
    }
  } // namespace

  SeedStatistics::Result SeedStatistics::evaluate_rows(const std::vector<std::size_t> &samples, std::size_t first,
                                                       std::size_t last) const
  {
    std::vector<double> total(row_, 0.0);
    for (std::size_t m = first; m < last; ++m)
      for (std::size_t q = 0; q < row_; ++q)
        total[q] += rows_[samples[m] * row_ + q];
    Result r;
    std::size_t at = 0;
    const std::size_t width = std::size_t(s_.cap) + 1;
    if (boxes_on())
      {
        r.clusters.histogram.assign(total.begin(), total.begin() + width);
        finish(r.clusters);
        const int n_rows = row_totals_.rows;
        if (n_rows > 1)
          {
            // a stratified ideal gas is Poisson in each row: the reference is the mixture of the
            // rows' Poisson laws with their mean occupations over these samples
            const double per_row = row_totals_.boxes_per_row(s_.dim) * double(last - first);
            r.clusters.poisson.assign(r.clusters.poisson.size(), 0.0);
            for (int q = 0; q < n_rows; ++q)
              add_poisson_reference(per_row, total[3 * width + 1 + q] / per_row, r.clusters);
            chi2_against_poisson(r.clusters);
          }
        r.clusters.cells_per_side = s_.boxes[0];
        r.power_law = fit_power_law_cutoff(r.clusters);
        r.temperature.sum_t.assign(total.begin() + width, total.begin() + 2 * width);
        r.relative.sum_t.assign(total.begin() + 2 * width, total.begin() + 3 * width);
        r.temperature.count.assign(total.begin(), total.begin() + width);
        for (std::size_t m = 0; m < 2 && m < width; ++m)
          r.temperature.count[m] = 0; // no temperature below two particles
        r.relative.count = r.temperature.count;
        r.dropped = total[3 * width];
        r.beta = beta_over_occupations(r.temperature, r.clusters.mean)[0];
        r.beta_relative = beta_over_occupations(r.relative, r.clusters.mean)[0];
        at += 3 * width + 1 + std::size_t(row_totals_.rows);
      }
    if (correlation_on())
      {
        r.correlation = make_correlation_integral(s_.r_min, s_.r_max, s_.radii);
        for (int q = 0; q < s_.radii; ++q)
          r.correlation.pairs[q] = total[at + q];
        r.correlation.normalisation = total[at + s_.radii];
        at += std::size_t(s_.radii) + 1;
        r.d2 = correlation_dimension(r.correlation, s_.fit_min, s_.fit_max);
      }
    if (s_.velocity_histogram)
      {
        r.components.assign(total.begin() + at, total.begin() + at + component_histogram_bins);
        r.tails = fit_tails(r.components, s_.tail_range);
        at += std::size_t(component_histogram_bins);
      }
    if (s_.local_tails())
      {
        r.local_components.assign(total.begin() + at, total.begin() + at + component_histogram_bins);
        r.local_tails = fit_tails(r.local_components, s_.tail_range);
      }
    return r;
  }

  void set_tail_fit(JsonObject &j, const std::string &suffix, const TailFit &fit)
  {
    j.set("tail_exponent" + suffix, fit.exponent);
    j.set("tail_exponent" + suffix + "_fit_error", fit.exponent_error);
    j.set("tail_fit_chi2" + suffix, fit.chi2);
    j.set("tail_fit_dof" + suffix, fit.dof);
    j.set("tail_chi2_gaussian" + suffix, fit.chi2_gaussian);
    j.set("tail_chi2_stretched" + suffix, fit.chi2_stretched);
    j.set("tail_chi2_exponential" + suffix, fit.chi2_exponential);
  }

  void SeedStatistics::evaluate(const std::vector<std::size_t> &k, JsonObject &j, Datasets *h5) const
  {
    if (!active() || row_ == 0 || k.empty())
      return;
    for (std::size_t i : k)
      if (i >= samples())
        throw std::out_of_range("seed statistics: sample index beyond the samples gathered");
    const Result all = evaluate_rows(k, 0, k.size());
    // block errors (10 blocks of the samples)
    const int blocks = std::min<int>(10, int(k.size()));
    std::vector<double> d2_b, beta_b, relative_b, alpha_b, cutoff_b, local_b;
    for (int b = 0; b < blocks && blocks >= 2; ++b)
      {
        const Result r = evaluate_rows(k, b * k.size() / blocks, (b + 1) * k.size() / blocks);
        d2_b.push_back(r.d2[0]);
        beta_b.push_back(r.beta);
        relative_b.push_back(r.beta_relative);
        alpha_b.push_back(r.power_law.alpha);
        cutoff_b.push_back(r.power_law.cutoff);
        local_b.push_back(r.local_tails.exponent);
      }
    auto spread = [](const std::vector<double> &x) { return mean_of_independent(x).error; };
    const bool rows = boxes_on() && row_totals_.rows > 1;
    if (boxes_on())
      {
        if (!rows)
          j.set("cluster_cells_per_side", s_.boxes[0]);
        j.set("cluster_boxes", std::vector<double>(s_.boxes.begin(), s_.boxes.begin() + s_.dim));
        j.set("cluster_boxes_in", std::string(cluster_box_names.name(s_.cluster_boxes)));
        j.set("cluster_mass_mean", all.clusters.mean);
        j.set("cluster_mass_variance", all.clusters.variance);
        j.set("cluster_mass_chi2_poisson", all.clusters.chi2);
        j.set("cluster_mass_chi2_bins", all.clusters.chi2_bins);
        j.set("cluster_mass_alpha", all.power_law.alpha);
        j.set("cluster_mass_alpha_error", spread(alpha_b));
        j.set("cluster_mass_alpha_fit_error", all.power_law.alpha_error);
        j.set("cluster_mass_cutoff", all.power_law.cutoff);
        j.set("cluster_mass_cutoff_error", spread(cutoff_b));
        j.set("cluster_mass_cutoff_fit_error", all.power_law.cutoff_error);
        j.set("cluster_mass_fit_chi2", all.power_law.chi2);
        j.set("cluster_mass_fit_dof", all.power_law.dof);
        double boxes = 0;
        for (double c : all.clusters.histogram)
          boxes += c;
        j.set("cluster_mass_dropped", boxes + all.dropped > 0 ? all.dropped / (boxes + all.dropped) : 0.0);
        j.set("beta", all.beta);
        j.set("beta_error", spread(beta_b));
        if (rows)
          {
            j.set("beta_relative", all.beta_relative);
            j.set("beta_relative_error", spread(relative_b));
            // T_g(m) ~ m^(-beta) in each row of boxes (a slab of the walled axis), over m in [2, 3 x the
            // row's mean occupation], from all the samples' row sums
            const std::size_t width = std::size_t(s_.cap) + 1;
            std::vector<double> beta_rows, beta_rows_error, mean_rows;
            for (int q = 0; q < row_totals_.rows; ++q)
              {
                TemperatureByMass t;
                t.sum_t.assign(row_totals_.sum_t.begin() + q * width, row_totals_.sum_t.begin() + (q + 1) * width);
                t.count.assign(row_totals_.boxes.begin() + q * width, row_totals_.boxes.begin() + (q + 1) * width);
                double boxes = 0, particles = 0;
                for (std::size_t m = 0; m < width; ++m)
                  {
                    boxes += t.count[m];
                    particles += double(m) * t.count[m];
                  }
                const double mean = boxes > 0 ? particles / boxes : 0.0;
                const auto b = beta_over_occupations(t, mean);
                beta_rows.push_back(b[0]);
                beta_rows_error.push_back(b[1]);
                mean_rows.push_back(mean);
              }
            j.set("beta_rows", beta_rows);
            j.set("beta_rows_fit_error", beta_rows_error);
            j.set("cluster_mass_mean_rows", mean_rows);
          }
      }
    if (s_.velocity_histogram)
      {
        set_tail_fit(j, "", all.tails);
        j.set("tail_fit_min", s_.tail_range.min);
        j.set("tail_fit_max", s_.tail_range.max);
      }
    // the local tails' Gaussian reference, from the samples' box occupations (not needed per block)
    const std::vector<double> local_null =
      s_.local_tails() ? local_component_null(all.clusters.histogram, s_.dim, s_.local_tails_from) : std::vector<double>();
    const TailFit local_tails_null = s_.local_tails() ? fit_tails(local_null, s_.tail_range) : TailFit();
    if (s_.local_tails())
      {
        double inside = 0, components = 0;
        for (std::size_t m = 0; m < all.clusters.histogram.size(); ++m)
          {
            components += all.clusters.histogram[m] * m * s_.dim;
            if (int(m) >= s_.local_tails_from)
              inside += all.clusters.histogram[m] * m * s_.dim;
          }
        j.set("tail_local_from", s_.local_tails_from);
        j.set("tail_local_fraction", components > 0 ? inside / components : std::nan(""));
        j.set("tail_exponent_local", all.local_tails.exponent);
        j.set("tail_exponent_local_error", spread(local_b));
        j.set("tail_exponent_local_fit_error", all.local_tails.exponent_error);
        j.set("tail_exponent_local_null", local_tails_null.exponent);
      }
    if (correlation_on())
      {
        j.set("d2", all.d2[0]);
        j.set("d2_error", spread(d2_b));
        j.set("d2_fit_min", s_.fit_min);
        j.set("d2_fit_max", s_.fit_max);
      }
    if (!h5)
      return;
    if (boxes_on())
      {
        h5->add("/statistics/cluster_mass_histogram", all.clusters.histogram);
        h5->add("/statistics/cluster_mass_poisson", all.clusters.poisson);
        h5->add("/statistics/temperature_by_mass", all.temperature.mean());
        h5->add("/statistics/temperature_by_mass_cells", all.temperature.count);
        if (rows)
          {
            const std::size_t width = std::size_t(s_.cap) + 1, n_rows = std::size_t(row_totals_.rows);
            h5->add("/statistics/temperature_by_mass_relative", all.relative.mean());
            h5->add("/statistics/cluster_mass_rows", row_totals_.boxes, n_rows, width);
            std::vector<double> t(row_totals_.sum_t.size(), std::nan(""));
            for (std::size_t q = 0; q < t.size(); ++q)
              if (q % width >= 2 && row_totals_.boxes[q] > 0)
                t[q] = row_totals_.sum_t[q] / row_totals_.boxes[q];
            h5->add("/statistics/temperature_by_mass_rows", t, n_rows, width);
            h5->number_attributes.emplace_back("/statistics/row_axis", double(s_.row_axis));
          }
      }
    if (correlation_on())
      {
        h5->add("/statistics/correlation_radii", all.correlation.radii);
        h5->add("/statistics/correlation_integral", all.correlation.C());
      }
    if (s_.velocity_histogram)
      h5->add("/statistics/velocity_component_histogram", all.components);
    if (s_.local_tails())
      {
        h5->add("/statistics/velocity_component_histogram_local", all.local_components);
        h5->add("/statistics/velocity_component_histogram_local_null", local_null);
      }
    h5->text_attributes.emplace_back("/statistics/description",
                  "the seed's statistics over the production samples: P(m) over boxes (histogram of box "
                  "occupations, and its Poisson reference: a mixture of the rows' Poisson laws where boxes are "
                  "in rows across a walled axis), T_g(m) (mean local temperature of boxes with m particles), "
                  "C(R); docs/outputs.md");
  }
} // namespace granscale::coupling
