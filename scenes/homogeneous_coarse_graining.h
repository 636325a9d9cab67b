// The coarse-graining of a homogeneous scene's sample windows (Coarse graining section): every
// window's events on a grid at every width, reduced to the resolution scalars (the pressure,
// temperature and density at each width: p(w)) and the local pressure tensor at four probe
// cells; the grid fields over blocks of production windows (Field output); the slab profiles
// across the last axis (Slab fields); and the event log (Run/Event log).  The runner calls
// begin_window and end_window around each window of its engine.  output.h5 /resolution, /fields,
// /coarse_grained, the local part of /intermittency; events.h5.
#pragma once

#include "common/binary_io.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/statistics.h"
#include "coupling/event_log.h"
#include "coupling/grid_observer.h"
#include "coupling/slab_observer.h"
#include "coupling/statistics.h"
#include "particles/observer.h"
#include "scenes/field_output.h"
#include "scenes/homogeneous_scene.h"
#include "scenes/homogeneous_series.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace granscale::scenes
{
  template <int dim, class EngineType>
  class HomogeneousCoarseGraining
  {
  public:
    HomogeneousCoarseGraining(const HomogeneousSceneSettings &s, const Vec<dim> &box, EngineType &engine)
      : s_(s)
      , box_(box)
      , engine_(engine)
    {}

    void begin_window()
    {
      recording_ = s_.event_log && s_.in_production(engine_.time());
      if (s_.cg_widths.empty())
        {
          // an event log only
          recorder_.set_next(nullptr);
          engine_.set_observer(recording_ ? &recorder_ : nullptr);
          return;
        }
      if (!grid_)
        {
          coupling::GridGeometry g;
          g.dim = dim;
          for (int k = 0; k < dim; ++k)
            {
              g.box[k] = box_[k];
              g.cells[k] = grid_cells();
            }
          grid_ = std::make_unique<coupling::GridObserver<dim>>(g);
        }
      grid_->bins().clear();
      // the slab blocks see the production windows only
      particles::EventObserver<dim> *cg = grid_.get();
      slab_block_ = -1;
      if (s_.cg_slabs && s_.in_production(engine_.time()))
        {
          make_slabs();
          slab_block_ = coupling::block_of(slab_windows_, production_window_count(), field_block_count);
          pair_.set(grid_.get(), slabs_[slab_block_].get());
          cg = &pair_;
        }
      if (recording_)
        {
          recorder_.set_next(cg);
          engine_.set_observer(&recorder_);
        }
      else
        engine_.set_observer(cg);
    }

    /// Reduce the window's grid fields at every width to the resolution scalars.
    void end_window()
    {
      engine_.set_observer(nullptr);
      if (recording_)
        recorder_.end_window(engine_.window().duration);
      if (s_.cg_widths.empty())
        return;
      grid_->bins().add_weight(engine_.window().duration);
      if (slab_block_ >= 0)
        {
          slabs_[slab_block_]->bins().add_weight(engine_.window().duration);
          ++slab_windows_;
        }
      if (s_.cg_fields && s_.in_production(engine_.time() - engine_.window().duration))
        {
          // blocks of production windows (the window count is known from the run's length)
          const double windows = production_window_count();
          if (field_blocks_.empty())
            field_blocks_.assign(field_block_count, coupling::GridBins(grid_->bins().geometry()));
          const int b = coupling::block_of(field_windows_, windows, field_block_count);
          field_blocks_[b].accumulate(grid_->bins());
          ++field_windows_;
          last_window_ = std::make_unique<coupling::GridBins>(grid_->bins());
        }
      const auto kind = s_.cg_kernel;
      std::vector<std::array<double, 3>> probes;
      for (const auto &fraction : probe_fractions)
        probes.push_back({{fraction[0], fraction[1], fraction[2]}});
      for (const coupling::GridScalars &f : coupling::grid_scalars(grid_->bins(), kind, s_.cg_widths, probes))
        {
          const double r[resolution_fields] = {f.pressure_volume,           f.pressure_mass,
                                               f.pressure_kinetic_mass,     f.pressure_collisional_mass,
                                               f.temperature_mass,          f.density_mass};
          resolution_.insert(resolution_.end(), r, r + resolution_fields);
          // the local pressure tensor (kinetic + collisional) at the probe cells
          for (const auto &t : f.probe_tensors)
            probes_.insert(probes_.end(), t.begin(), t.end());
        }
    }


    /// summary.json: the pressure's scale dependence over the production samples `k`.
    void summarize(const std::vector<std::size_t> &k, JsonObject &j) const { evaluate_resolution(k, j, nullptr); }

    /// output.h5 /resolution, /fields, /coarse_grained and the local part of /intermittency over the
    /// production samples `k`; events.h5.
    void write(const std::vector<std::size_t> &k, Hdf5File &h5, const std::string &dir) const
    {
      JsonObject unused;
      evaluate_resolution(k, unused, &h5);
      write_intermittency(k, h5);
      write_fields(h5);
      write_slabs(h5);
      if (s_.event_log)
        write_event_log(dir + "/events.h5", recorder_.log(),
                        EventLogHeader{homogeneous_scene_names.name(s_.scene), dim, box_[dim - 1], 1.0, s_.diameter, true});
    }

    void save(BinaryWriter &put) const
    {
      put(resolution_);
      put(probes_);
      put(std::vector<double>{double(slabs_.size()), slab_windows_});
      for (const auto &o : slabs_)
        {
          put(o->bins().data());
          put(std::vector<double>{o->bins().weight()});
        }
    }

    void load(BinaryReader &get, const std::string &path)
    {
      get(resolution_);
      get(probes_);
      std::vector<double> head;
      get(head);
      if (head.size() != 2)
        throw std::runtime_error("checkpoint " + path + " is corrupt (slab blocks)");
      slab_windows_ = head[1];
      for (std::size_t b = 0; b < std::size_t(head[0]); ++b)
        {
          std::vector<double> data, weight;
          get(data);
          get(weight);
          make_slabs();
          if (b >= slabs_.size())
            throw std::runtime_error("checkpoint " + path + " has more slab blocks than the set-up");
          slabs_[b]->bins().restore(data, weight.empty() ? 0.0 : weight[0]);
        }
    }

  private:
    static constexpr int resolution_fields = 6;
    static constexpr int field_block_count = 10;

    /// Where the local pressure tensor is recorded: fractions of the box along each axis (any point
    /// of a homogeneous box is equivalent; four well apart give four series per width).
    static constexpr double probe_fractions[4][3] = {
      {0.0, 0.0, 0.0}, {0.5, 0.5, 0.5}, {0.25, 0.75, 0.5}, {0.75, 0.25, 0.25}};
    static constexpr int n_probes = 4;

    int grid_cells() const
    {
      if (s_.cg_cells > 0)
        return s_.cg_cells;
      return coupling::default_grid_cells(box_[0], *std::min_element(s_.cg_widths.begin(), s_.cg_widths.end()));
    }

    /// The slab blocks (Slab fields): periodic along the last axis, fine bins of the smallest width / 5.
    void make_slabs()
    {
      if (!slabs_.empty())
        return;
      coupling::SlabGeometry g;
      g.dim = dim;
      g.axis = dim - 1;
      g.lower = 0.0;
      g.upper = box_[dim - 1];
      g.periodic = true;
      g.cross_section = 1.0;
      for (int k = 0; k < dim - 1; ++k)
        g.cross_section *= box_[k];
      g.bin = *std::min_element(s_.cg_widths.begin(), s_.cg_widths.end()) / 5.0;
      for (int b = 0; b < field_block_count; ++b)
        slabs_.push_back(std::make_unique<coupling::SlabObserver<dim>>(g, s_.diameter));
    }

    /// Production windows of the whole run (known from its length): the blocks' assignment.
    double production_window_count() const
    {
      return std::max(1.0, std::ceil((s_.end_time - s_.transient) / s_.sample_interval - 1e-9));
    }

    /// /coarse_grained: the slab profiles across the last axis (production mean and block errors).
    void write_slabs(Hdf5File &h5) const
    {
      if (slabs_.empty())
        return;
      std::vector<const coupling::SlabBins *> blocks;
      for (const auto &b : slabs_)
        blocks.push_back(&b->bins());
      write_slab_fields(h5, blocks, s_.cg_kernel, s_.cg_widths);
    }

    /// /fields: the grid fields of every width, production mean with block errors, and the last window.
    void write_fields(Hdf5File &h5) const
    {
      if (field_blocks_.empty() || !last_window_)
        return;
      std::vector<const coupling::GridBins *> blocks;
      for (const auto &b : field_blocks_)
        blocks.push_back(&b);
      write_grid_fields(h5, blocks, last_window_.get(), s_.cg_kernel, s_.cg_widths, box_[0]);
    }

    void evaluate_resolution(const std::vector<std::size_t> &k, JsonObject &j, Hdf5File *h5) const
    {
      const std::size_t nw = s_.cg_widths.size(), row = nw * resolution_fields;
      if (nw == 0 || k.empty() || resolution_.size() < (k.back() + 1) * row)
        return;
      const char *names[resolution_fields] = {"pressure_volume", "pressure_mass", "pressure_kinetic_mass",
                                               "pressure_collisional_mass", "temperature_mass", "density_mass"};
      std::vector<std::vector<double>> mean(resolution_fields), error(resolution_fields);
      for (std::size_t iw = 0; iw < nw; ++iw)
        for (int f = 0; f < resolution_fields; ++f)
          {
            std::vector<double> series;
            for (auto i : k)
              series.push_back(resolution_[i * row + iw * resolution_fields + f]);
            const Estimate e = block_average(series);
            mean[f].push_back(e.mean);
            error[f].push_back(e.error);
          }
      // plateau of the mass-weighted pressure: consecutive widths with |d ln p / d ln w| < 0.02
      int best_lo = -1, best_hi = -1;
      for (std::size_t a = 0; a + 1 < nw;)
        {
          std::size_t b = a;
          while (b + 1 < nw && std::abs(std::log(mean[1][b + 1] / mean[1][b]) /
                                        std::log(s_.cg_widths[b + 1] / s_.cg_widths[b])) < 0.02)
            ++b;
          if (b >= a + 2 && (best_lo < 0 || int(b - a) > best_hi - best_lo))
            {
              best_lo = int(a);
              best_hi = int(b);
            }
          a = b + 1;
        }
      j.set("pressure_mass_smallest_width", mean[1].front());
      j.set("pressure_mass_largest_width", mean[1].back());
      // the scale dependence in one number; the error treats the two widths as independent
      // (they are positively correlated, so it is an overestimate)
      const double ratio = mean[1].back() / mean[1].front();
      j.set("pressure_mass_scale_ratio", ratio);
      j.set("pressure_mass_scale_ratio_error",
            ratio * std::hypot(error[1].back() / mean[1].back(), error[1].front() / mean[1].front()));
      j.set("pressure_plateau", best_lo >= 0);
      j.set("pressure_plateau_w_min", best_lo >= 0 ? s_.cg_widths[best_lo] : std::nan(""));
      j.set("pressure_plateau_w_max", best_lo >= 0 ? s_.cg_widths[best_hi] : std::nan(""));
      if (h5)
        {
          h5->write("/resolution/widths", s_.cg_widths);
          for (int f = 0; f < resolution_fields; ++f)
            {
              h5->write(std::string("/resolution/") + names[f], mean[f]);
              h5->write(std::string("/resolution/") + names[f] + "_error", error[f]);
            }
          h5->attribute("/resolution", "kernel", std::string(coupling::kernel_names.name(s_.cg_kernel)));
          h5->attribute("/resolution", "cells_per_side", std::int64_t(grid_cells()));
          h5->attribute("/resolution", "description",
                        "fields coarse-grained on a grid at each width, reduced per sample window to the "
                        "volume average of the local pressure (its kinetic part is about the local mean "
                        "velocity, so it depends on w) and mass averages sum rho X / sum rho of pressure (total, kinetic, collisional), temperature "
                        "and density; mean and block error over the production windows; docs/outputs.md");
        }
    }

    /// The local pressure's flatness against the averaging window (coupling/statistics.h
    /// flatness_against_window) at every width: mass-averaged, and at the probes.
    void write_intermittency(const std::vector<std::size_t> &k, Hdf5File &h5) const
    {
      const std::vector<int> levels = intermittency_levels(k.size());
      if (levels.empty() || s_.cg_widths.empty())
        return;
      const std::size_t nw = s_.cg_widths.size(), row = nw * resolution_fields;
      std::vector<double> flat;
      for (std::size_t iw = 0; iw < nw; ++iw)
        {
          std::vector<double> series;
          for (auto i : k)
            if ((i + 1) * row <= resolution_.size())
              series.push_back(resolution_[i * row + iw * resolution_fields + 1]);
          const auto f = coupling::flatness_against_window(series, levels);
          flat.insert(flat.end(), f.begin(), f.end());
        }
      h5.write("/intermittency/pressure_mass_flatness", flat, nw, levels.size());
      // the local pressure at each width: flatness against the window, averaged over the probes
      const std::size_t prow = nw * n_probes * dim * dim;
      std::vector<double> local(nw * levels.size(), 0.0), tensor;
      for (std::size_t iw = 0; iw < nw; ++iw)
        for (int q = 0; q < n_probes; ++q)
          {
            std::vector<double> series;
            for (auto i : k)
              if ((i + 1) * prow <= probes_.size())
                {
                  const double *t = &probes_[i * prow + (iw * n_probes + q) * dim * dim];
                  double trace = 0;
                  for (int a = 0; a < dim; ++a)
                    trace += t[a * dim + a];
                  series.push_back(trace / dim);
                }
            const auto fl = coupling::flatness_against_window(series, levels);
            for (std::size_t l = 0; l < levels.size(); ++l)
              local[iw * levels.size() + l] += fl[l] / n_probes;
          }
      h5.write("/intermittency/local_pressure_flatness", local, nw, levels.size());
      for (auto i : k)
        if ((i + 1) * prow <= probes_.size())
          tensor.insert(tensor.end(), probes_.begin() + i * prow, probes_.begin() + (i + 1) * prow);
      h5.write("/resolution/local_pressure_tensor", tensor, tensor.size() / prow, prow);
      h5.attribute("/resolution/local_pressure_tensor", "description",
                   "per production sample (rows): for each width, each of 4 probe cells (at fractions "
                   "(0,0,0), (1/2,1/2,1/2), (1/4,3/4,1/2), (3/4,1/4,1/4) of the box) the coarse-grained "
                   "pressure tensor (kinetic + collisional, dim x dim, row major), averaged over the sample "
                   "window");
    }

    HomogeneousSceneSettings s_;
    Vec<dim> box_;
    EngineType &engine_;
    std::unique_ptr<coupling::GridObserver<dim>> grid_;
    std::vector<double> resolution_; ///< per sample and width: p_volume, p_mass, p_kin_mass, p_coll_mass, T_mass, n_mass
    std::vector<double> probes_;     ///< per sample, width and probe: the local pressure tensor (dim x dim)
    std::vector<coupling::GridBins> field_blocks_; ///< Coarse graining/Field output: blocks of windows
    std::unique_ptr<coupling::GridBins> last_window_;
    std::vector<std::unique_ptr<coupling::SlabObserver<dim>>> slabs_; ///< Slab fields: blocks of production
    double slab_windows_ = 0;
    int slab_block_ = -1;
    particles::ObserverPair<dim> pair_;
    double field_windows_ = 0;
    coupling::EventRecorder<dim> recorder_; ///< Run/Event log: the production windows' events
    bool recording_ = false;
  };
} // namespace granscale::scenes
