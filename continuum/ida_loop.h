// What the project's IDA solvers (transient_1d.cc, navier_stokes.cc) share
// around deal.II 9.4's IDA loop, whose failures would otherwise pass unseen:
// - SUNDIALS stops an IDASolve after 500 internal steps (IDA_TOO_MUCH_WORK);
//   the wrapper keeps the IDA memory private and gives no handle on
//   IDASetMaxNumSteps, and its loop then skips that output silently and goes
//   on.  The memory is reached through the rule that an explicit
//   instantiation may name a private member ([temp.spec]): each solver's .cc
//   declares a tag for its vector type with GRANSCALE_IDA_MEMORY_TAG at
//   namespace scope of granscale::continuum::ida_loop, and calls
//   raise_step_limit<Tag>(ida) once deal.II has created the memory (in the
//   first output callback, which deal.II calls at the initial time, before
//   the first IDASolve).
// - The loop calls the output callback also after an IDASolve that failed
//   short of its output time and goes on from there: off_schedule() tells.
// - solve_quietly(): the solve with SUNDIALS' stderr silenced and IDA's
//   exception turned into the run's message.
// Only the continuum's .cc files include this (it includes deal.II).
#pragma once

#include <deal.II/sundials/ida.h>

#include "continuum/quiet_stderr.h"

#include <idas/idas.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

namespace granscale::continuum::ida_loop
{
  template <typename Tag, typename Tag::type member>
  struct Expose
  {
    friend typename Tag::type memory(Tag) { return member; }
  };

  /// The steps IDA may take per output (the solvers' residual budgets bound the work instead).
  constexpr long step_limit = 10000000L;

  template <typename Tag, typename VectorType>
  void raise_step_limit(dealii::SUNDIALS::IDA<VectorType> &ida)
  {
    IDASetMaxNumSteps(ida.*memory(Tag()), step_limit);
  }

  /// The time of output k (0: the initial state) of a run from `start` to `end` every `interval`.
  inline double scheduled_time(std::size_t k, double start, double interval, double end)
  {
    return std::min(start + double(k) * interval, end);
  }

  /// Whether output k, reported at t, is off its schedule (IDA failed short of it).
  inline bool off_schedule(double t, std::size_t k, double start, double interval, double end)
  {
    return k > 0 && std::abs(t - scheduled_time(k, start, interval, end)) > 1e-6 * interval;
  }

  /// solve_dae with SUNDIALS' stderr silenced; returns what it returns. If IDA throws, `failed` is
  /// set and, unless a callback had already failed with its own message, `message` says why; a run
  /// that ends without failure gets "completed".
  template <typename VectorType>
  unsigned int solve_quietly(dealii::SUNDIALS::IDA<VectorType> &ida, VectorType &y, VectorType &y_dot, bool &failed,
                             std::string &message)
  {
    unsigned int steps = 0;
    try
      {
        const QuietStderr quiet;
        steps = ida.solve_dae(y, y_dot);
        if (!failed)
          message = "completed";
      }
    catch (const std::exception &e)
      {
        if (!failed)
          message = std::string("IDA failed: ") + e.what();
        failed = true;
      }
    return steps;
  }
} // namespace granscale::continuum::ida_loop

/// A tag `Name` for dealii::SUNDIALS::IDA<VectorType>'s memory; once per vector type in the program.
#define GRANSCALE_IDA_MEMORY_TAG(Name, VectorType)                                                    \
  struct Name                                                                                         \
  {                                                                                                   \
    using type = void *dealii::SUNDIALS::IDA<VectorType>::*;                                          \
    friend type memory(Name);                                                                         \
  };                                                                                                  \
  template struct Expose<Name, &dealii::SUNDIALS::IDA<VectorType>::ida_mem>
