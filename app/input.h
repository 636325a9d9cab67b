// Reading .prm files into the plain settings structs of the libraries.
//
// Every entry is declared once, with its pattern and description, in the
// declare_* functions of input.cc; `granscale params SCENE` prints exactly
// these declarations, so the reference cannot drift from the code.  This is
// the only place (with continuum/) that includes deal.II.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace granscale::scenes
{
  struct WalledSceneSettings;
}

namespace granscale::app
{
  /// A user error in an input file: reported as one line, exit code 2.
  class InputError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// Names of the scenes `granscale run` accepts.
  const std::vector<std::string> &scene_names();

  /// Print every parameter of `scene` with default, pattern and description.
  void print_scene_parameters(const std::string &scene, std::ostream &out);
  /// A parameter file of SCENE that runs as it is: every entry at its default, with its description.
  void print_scene_template(const std::string &scene, std::ostream &out);

  /// The scene file (`granscale run` input) of a 2D vibrated bed or inclined channel with these
  /// settings, every value written so that it reads back as the same double; gravity as the
  /// acceleration and the inclination that the scene's parser turns into the settings' components.
  /// The paired studies write one per replica.  std::invalid_argument for a wall the scene files
  /// cannot express.
  std::string walled_scene_file(const scenes::WalledSceneSettings &s, double acceleration,
                                double inclination_degrees, const std::string &output_dir);

  /// Read `file`, run the scene it describes, write into `output_dir`
  /// (the file's `Output directory` entry if empty).  Returns the output directory.
  /// Reads and checks a scene file as `run_parameter_file` does, without running it (InputError:
  /// one line naming the file and the entry). A continuum scene's sections are checked as it starts.
  void check_parameter_file(const std::string &file);
  std::string run_parameter_file(const std::string &file, const std::string &output_dir);
} // namespace granscale::app
