// The text of .prm files as written by people and by granscale: an entry set twice in a file is
// refused (deal.II's ParameterHandler would keep the last value silently), except below the
// override marker, under which granscale appends the settings of a study's point or replica.
// No deal.II here.
#pragma once

#include <string>

namespace granscale::app
{
  /// The line granscale writes before the settings that override a study file's own.
  inline const std::string &override_marker()
  {
    static const std::string marker = "# granscale: the settings below override those above";
    return marker;
  }

  /// The first entry `text` sets twice above the override marker, as "'Section/Entry' is set on
  /// lines A and B" for the message, or empty.  Follows the .prm syntax: `subsection NAME` ... `end`,
  /// `set NAME = VALUE`, '#' comments, a trailing '\' continues a line.
  std::string entry_set_twice(const std::string &text);

  /// The checks of a parameter file's text before deal.II parses it: InputError (one line, exit 2)
  /// naming `file` if it is a directory, holds binary data (control bytes: a checkpoint or an HDF5
  /// file given by mistake, whose bytes deal.II would echo), or sets an entry twice (and which).
  void check_parameter_text(const std::string &file);

  /// " (did you mean 'X'?)" for deal.II's message of a misspelt name, or empty: an entry or a
  /// subsection that was not declared (X the closest of the names `declared` holds, the text of
  /// ParameterHandler::print_parameters in its Text style, with its section where it has one), or a
  /// value outside a Selection (X the closest of its options, taken from the message).  Closest: the
  /// fewest single-character edits, ignoring case, at most a third of the name's length (at least 2).
  std::string did_you_mean(const std::string &message, const std::string &declared);
} // namespace granscale::app
