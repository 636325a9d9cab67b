// The checks of a log read back from a file (event_log.h).  No deal.II.
#include "coupling/event_log.h"

#include <cmath>
#include <cstdio>

namespace granscale::coupling
{
  std::string check_event_log(const EventLog &log, double scale, double diameter, bool walled)
  {
    const int d = log.dim;
    if (d < 1 || d > 3)
      return "dimension " + std::to_string(d) + " (1, 2 or 3)";
    if (!(scale > 0) || !std::isfinite(scale) || !(diameter > 0) || !std::isfinite(diameter))
      return "its box height or diameter is not a positive number";
    if (log.windows.size() % 4 != 0)
      return "/events/windows does not have 4 columns";
    const char *table_names[3] = {"flights", "collisions", "wall_hits"};
    const std::vector<double> *tables[3] = {&log.flights, &log.collisions, &log.wall_hits};
    const int columns[3] = {log.flight_columns(), log.collision_columns(), log.wall_columns()};
    double previous[3] = {0, 0, 0};
    for (std::size_t w = 0; w < log.window_count(); ++w)
      {
        for (int kind = 0; kind < 3; ++kind)
          {
            const double end = log.windows[4 * w + kind];
            if (!(end >= previous[kind]) || end != std::floor(end) || end > 1e15)
              return "/events/windows row " + std::to_string(w) + ": the end row of " + table_names[kind] +
                     " is not a whole number at or after the previous window's";
            previous[kind] = end;
          }
        const double duration = log.duration(w);
        if (!(duration > 0) || !std::isfinite(duration))
          return "/events/windows row " + std::to_string(w) + ": the duration is not a positive number";
      }
    for (int kind = 0; kind < 3; ++kind)
      if (tables[kind]->size() != std::size_t(previous[kind]) * std::size_t(columns[kind]))
        return "/events/" + std::string(table_names[kind]) + " has " + std::to_string(tables[kind]->size()) +
               " values, not the last window's rows times " + std::to_string(columns[kind]) +
               " columns (cut or altered, or a log of another layout: v1 logs have no dissipation column; rerun "
               "the scene with this version)";
    for (int kind = 0; kind < 3; ++kind)
      for (std::size_t i = 0; i < tables[kind]->size(); ++i)
        if (!std::isfinite((*tables[kind])[i]))
          return "/events/" + std::string(table_names[kind]) + " row " + std::to_string(i / columns[kind]) +
                 " holds a value that is not finite";
    const auto in_box = [&](double x) { return x >= -scale && x <= 2.0 * scale; };
    const auto row = [](const char *table, std::size_t i, const std::string &what) {
      return "/events/" + std::string(table) + " row " + std::to_string(i) + ": " + what;
    };
    for (std::size_t i = 0; i < log.flights.size() / std::size_t(columns[0]); ++i)
      {
        const double *r = &log.flights[i * columns[0]];
        const double dt = r[3 * d];
        if (dt < 0)
          return row("flights", i, "a negative duration");
        for (int k = 0; k < d; ++k)
          {
            const double x = r[k], v = r[d + k], a = r[2 * d + k];
            const double end = x + v * dt + 0.5 * a * dt * dt;
            if (!in_box(x))
              return row("flights", i, "starts outside the box");
            if (walled && k == d - 1)
              {
                const double apex_time = a != 0.0 ? -v / a : -1.0;
                const double apex = apex_time > 0 && apex_time < dt ? x + 0.5 * v * apex_time : x;
                if (!in_box(end) || !in_box(apex))
                  return row("flights", i, "leaves the walls' box");
              }
            else if (!(std::abs(end - x) <= 1e6 * scale))
              return row("flights", i, "moves more than 1e6 box lengths");
          }
      }
    for (std::size_t i = 0; i < log.collisions.size() / std::size_t(columns[1]); ++i)
      {
        const double *r = &log.collisions[i * columns[1]];
        double separation = 0;
        for (int k = 0; k < d; ++k)
          {
            if (!in_box(r[k]))
              return row("collisions", i, "lies outside the box");
            separation += r[d + k] * r[d + k];
          }
        if (!(separation > 0) || separation > 4.0 * diameter * diameter)
          return row("collisions", i, "its pair is not at contact (separation beyond two diameters or zero)");
      }
    for (std::size_t i = 0; i < log.wall_hits.size() / std::size_t(columns[2]); ++i)
      {
        const double *r = &log.wall_hits[i * columns[2]];
        for (int k = 0; k < d; ++k)
          if (!in_box(r[k]))
            return row("wall_hits", i, "lies outside the box");
        const double code = r[d];
        if (code != std::floor(code) || code < 0 || code >= 2 * d)
          {
            char text[64];
            std::snprintf(text, sizeof text, "wall code %g (0 ... %d)", code, 2 * d - 1);
            return row("wall_hits", i, text);
          }
      }
    return {};
  }
} // namespace granscale::coupling
