// The discretisation the steady and transient 1D solvers share: a graded
// line mesh of [0, H] (profile_tools.h), an FESystem of `components` FE_Q
// fields, and for every dof its field and height, and the dofs at the walls.
// Internal to continuum/*.cc (includes deal.II).
#pragma once

#include "continuum/profile_tools.h"

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <cmath>
#include <vector>

namespace granscale::continuum::detail
{
  struct LineMesh
  {
    LineMesh(const Steady1dSettings &s, int n_components)
      : components(n_components)
      , fe(dealii::FE_Q<1>(s.degree), n_components)
      , dof_handler(triangulation)
    {
      dealii::GridGenerator::subdivided_hyper_rectangle(triangulation, {cell_sizes(s)}, dealii::Point<1>(0.0),
                                                        dealii::Point<1>(s.height));
      dof_handler.distribute_dofs(fe);
      const unsigned int n = dof_handler.n_dofs();
      dof_component.assign(n, 0);
      dof_y.assign(n, 0.0);
      std::vector<dealii::types::global_dof_index> local(fe.n_dofs_per_cell());
      const auto &unit = fe.get_unit_support_points();
      for (const auto &cell : dof_handler.active_cell_iterators())
        {
          cell->get_dof_indices(local);
          const double y0 = cell->vertex(0)[0], h = cell->vertex(1)[0] - y0;
          for (unsigned int i = 0; i < local.size(); ++i)
            {
              dof_component[local[i]] = fe.system_to_component_index(i).first;
              dof_y[local[i]] = y0 + h * unit[i][0];
            }
          for (unsigned int v = 0; v < 2; ++v)
            {
              const double y = cell->vertex(v)[0];
              const bool at_bottom = std::abs(y) < 1e-12 * s.height, at_top = std::abs(y - s.height) < 1e-12 * s.height;
              for (int c = 0; c < components && (at_bottom || at_top); ++c)
                (at_bottom ? bottom : top)[c] = cell->vertex_dof_index(v, c);
            }
        }
    }

    const int components;
    dealii::Triangulation<1> triangulation;
    dealii::FESystem<1> fe;
    dealii::DoFHandler<1> dof_handler;
    std::vector<int> dof_component; ///< field of each dof
    std::vector<double> dof_y;      ///< support point of each dof
    std::array<unsigned int, 4> bottom{{0, 0, 0, 0}}, top{{0, 0, 0, 0}}; ///< vertex dofs at y = 0 and y = H
  };
} // namespace granscale::continuum::detail
