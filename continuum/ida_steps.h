// SUNDIALS IDA stops an IDASolve after 500 internal steps (IDA_TOO_MUCH_WORK);
// deal.II 9.4's IDA wrapper keeps the IDA memory private and gives no handle
// on IDASetMaxNumSteps, and its loop then skips that output silently and goes
// on.  The memory is reached through the rule that an explicit instantiation
// may name a private member ([temp.spec]): each solver's .cc declares a tag
// for its vector type with GRANSCALE_IDA_MEMORY_TAG at namespace scope of
// granscale::continuum::ida_steps, and calls raise_step_limit<Tag>(ida, n)
// once deal.II has created the memory (in the first output callback, which
// deal.II calls at the initial time, before the first IDASolve).  Only the
// continuum's .cc files include this (it includes deal.II).
#pragma once

#include <deal.II/sundials/ida.h>

#include <idas/idas.h>

namespace granscale::continuum::ida_steps
{
  template <typename Tag, typename Tag::type member>
  struct Expose
  {
    friend typename Tag::type memory(Tag) { return member; }
  };

  template <typename Tag, typename VectorType>
  void raise_step_limit(dealii::SUNDIALS::IDA<VectorType> &ida, long steps)
  {
    IDASetMaxNumSteps(ida.*memory(Tag()), steps);
  }
} // namespace granscale::continuum::ida_steps

/// A tag `Name` for dealii::SUNDIALS::IDA<VectorType>'s memory; once per vector type in the program.
#define GRANSCALE_IDA_MEMORY_TAG(Name, VectorType)                                                    \
  struct Name                                                                                         \
  {                                                                                                   \
    using type = void *dealii::SUNDIALS::IDA<VectorType>::*;                                          \
    friend type memory(Name);                                                                         \
  };                                                                                                  \
  template struct Expose<Name, &dealii::SUNDIALS::IDA<VectorType>::ida_mem>
