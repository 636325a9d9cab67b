// The profiles, energy budgets and manufactured-solution errors of a converged steady 1D state;
// see steady_1d_problem.h.
#include "continuum/steady_1d_problem.h"

#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace granscale::continuum::steady_1d_detail
{
  /// The profiles at the output points (and the top end), and the resolution check.
  void sample_profiles(const Discretisation &d, const Steady1dSettings &s, const dealii::Vector<double> &U,
                       Steady1dSolution &out)
  {
    const int nc = d.components;
    const int P = std::max(1, s.output_points_per_cell);
    // Profiles at output points.
    std::vector<dealii::Point<1>> pts;
    for (int k = 0; k < P; ++k)
      pts.emplace_back(double(k) / P);
    dealii::Quadrature<1> sample(pts);
    dealii::FEValues<1> fv(d.fe, sample,
                           dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points);
    std::vector<dealii::Vector<double>> vals(P, dealii::Vector<double>(nc));
    std::vector<std::vector<dealii::Tensor<1, 1>>> grads(P, std::vector<dealii::Tensor<1, 1>>(nc));
    auto push = [&](double y, const double *v, const double *dv) {
      const double n = std::exp(v[0]), T = std::exp(v[1]);
      const Transport<double> t = transport(s.closure, n, T);
      out.y.push_back(y);
      out.n.push_back(n);
      out.nu.push_back(n * particle_volume(dim, s.closure.diameter));
      out.T.push_back(T);
      out.u.push_back(nc == 3 ? v[2] : 0.0);
      out.p.push_back(t.pressure);
      out.q.push_back(-t.conductivity * T * dv[1] - t.mu * n * dv[0]);
      out.eta.push_back(t.viscosity);
      out.kappa.push_back(t.conductivity);
      out.mu.push_back(t.mu);
    };
    // Resolution: within a cell, ln n and ln T between the ends should not leave the range of
    // their end values by much (a steep bed surface on a coarse cell makes the interpolant dip
    // by decades between sound nodal values).
    dealii::Quadrature<1> ends(std::vector<dealii::Point<1>>{dealii::Point<1>(0.0), dealii::Point<1>(1.0)});
    dealii::FEValues<1> fe_ends(d.fe, ends, dealii::update_values | dealii::update_quadrature_points);
    std::vector<dealii::Vector<double>> end_vals(2, dealii::Vector<double>(nc));
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      {
        fv.reinit(cell);
        fv.get_function_values(U, vals);
        fv.get_function_gradients(U, grads);
        fe_ends.reinit(cell);
        fe_ends.get_function_values(U, end_vals);
        for (int k = 0; k < P; ++k)
          {
            const double v[3] = {vals[k][0], vals[k][1], nc == 3 ? vals[k][2] : 0.0};
            const double dv[3] = {grads[k][0][0], grads[k][1][0], nc == 3 ? grads[k][2][0] : 0.0};
            push(fv.quadrature_point(k)[0], v, dv);
            for (int c = 0; c < 2; ++c)
              {
                const double lo = std::min(end_vals[0][c], end_vals[1][c]),
                             hi = std::max(end_vals[0][c], end_vals[1][c]);
                const double overshoot = std::max(lo - v[c], v[c] - hi);
                if (overshoot > out.log_overshoot)
                  {
                    out.log_overshoot = overshoot;
                    out.log_overshoot_y = fv.quadrature_point(k)[0];
                  }
              }
          }
      }
    {
      // the top end point
      dealii::Quadrature<1> end(std::vector<dealii::Point<1>>{dealii::Point<1>(1.0)});
      dealii::FEValues<1> fe_end(d.fe, end, dealii::update_values | dealii::update_gradients);
      auto last = d.dof_handler.begin_active();
      for (auto c = d.dof_handler.begin_active(); c != d.dof_handler.end(); ++c)
        if (c->vertex(1)[0] > last->vertex(1)[0])
          last = c;
      fe_end.reinit(last);
      std::vector<dealii::Vector<double>> v1(1, dealii::Vector<double>(nc));
      std::vector<std::vector<dealii::Tensor<1, 1>>> g1(1, std::vector<dealii::Tensor<1, 1>>(nc));
      fe_end.get_function_values(U, v1);
      fe_end.get_function_gradients(U, g1);
      const double v[3] = {v1[0][0], v1[0][1], nc == 3 ? v1[0][2] : 0.0};
      const double dv[3] = {g1[0][0][0], g1[0][1][0], nc == 3 ? g1[0][2][0] : 0.0};
      push(s.height, v, dv);
    }
  }

  /// The integrals (mass, dissipation, viscous heating) and the wall fluxes at the converged state.
  void integrate_budgets(const Discretisation &d, const Steady1dSettings &s, const dealii::Vector<double> &U,
                         Steady1dSolution &out)
  {
    const int nc = d.components;
    // the residual's quadrature, so that the budgets hold to the solver's tolerance
    dealii::QGauss<1> quad(s.degree + 2);
    dealii::FEValues<1> fq(d.fe, quad,
                           dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points |
                             dealii::update_JxW_values);
    std::vector<dealii::Vector<double>> qv(quad.size(), dealii::Vector<double>(nc));
    std::vector<std::vector<dealii::Tensor<1, 1>>> qg(quad.size(), std::vector<dealii::Tensor<1, 1>>(nc));
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      {
        fq.reinit(cell);
        fq.get_function_values(U, qv);
        fq.get_function_gradients(U, qg);
        for (unsigned int q = 0; q < quad.size(); ++q)
          {
            const double n = std::exp(qv[q][0]), T = std::exp(qv[q][1]);
            const Transport<double> t = transport(s.closure, n, T);
            const double du = nc == 3 ? qg[q][2][0] : 0.0;
            out.mass += n * fq.JxW(q);
            out.dissipation += 0.5 * dim * t.cooling_rate * n * T * fq.JxW(q);
            out.viscous_heating += t.viscosity * du * du * fq.JxW(q);
          }
      }
    const auto &bd = d.bottom, &td = d.top;
    const WallFluxes<double> fb = boundary(s, s.bottom, U(bd[0]), U(bd[1]), nc == 3 ? U(bd[2]) : 0.0);
    const WallFluxes<double> ft = boundary(s, s.top, U(td[0]), U(td[1]), nc == 3 ? U(td[2]) : 0.0);
    out.energy_in_bottom = fb.energy_into_gas;
    out.energy_out_top = -ft.energy_into_gas;
    out.shear_traction_bottom = fb.traction;
    if (s.bottom.holds_temperature() || s.top.holds_temperature())
      {
        // a wall held at a temperature carries the flux its energy row needs (the consistent flux)
        dealii::Vector<double> cells(U.size());
        Assembler(d, s).assemble(U, cells, nullptr, nullptr, false);
        if (s.bottom.holds_temperature())
          out.energy_in_bottom = cells(bd[1]);
        if (s.top.holds_temperature())
          out.energy_out_top = -cells(td[1]);
      }
  }

  /// Manufactured-solution runs: the L2 errors of ln n, ln T and u against the exact solution.
  void manufactured_errors(const Discretisation &d, const Steady1dSettings &s, const dealii::Vector<double> &U,
                           Steady1dSolution &out)
  {
    const int nc = d.components;
    std::array<double, 3> err{{0, 0, 0}};
    dealii::QGauss<1> fine(s.degree + 3);
    dealii::FEValues<1> fe_fine(d.fe, fine,
                                dealii::update_values | dealii::update_quadrature_points |
                                  dealii::update_JxW_values);
    std::vector<dealii::Vector<double>> fvv(fine.size(), dealii::Vector<double>(nc));
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      {
        fe_fine.reinit(cell);
        fe_fine.get_function_values(U, fvv);
        for (unsigned int q = 0; q < fine.size(); ++q)
          {
            const auto ex = s.manufactured(fe_fine.quadrature_point(q)[0]);
            for (int c = 0; c < nc; ++c)
              err[c] += std::pow(fvv[q][c] - ex[c].v, 2) * fe_fine.JxW(q);
          }
      }
    for (int c = 0; c < 3; ++c)
      out.l2_error[c] = std::sqrt(err[c]);
  }} // namespace granscale::continuum::steady_1d_detail
