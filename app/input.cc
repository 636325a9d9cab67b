// Parameter declarations and checks for every scene; see input.h.
#include "app/input.h"

#include "app/input_scenes.h"

#include "app/input_continuum.h"
#include "app/prm_text.h"
#include "app/parameter_sections.h"

#include "common/files.h"
#include "common/json.h"
#include "common/kinetic_theory.h"
#include "common/provenance.h"
#include "continuum/scene_names.h"
#include "scenes/homogeneous_scene.h"
#include "particles/initial_state.h"
#include "scenes/double_well.h"
#include "scenes/walled_scene.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <cctype>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace granscale::app
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  using namespace input_detail;

  namespace
  {
    /// deal.II messages span several lines; users get one.
    std::string one_line(const std::string &text)
    {
      std::string out;
      bool space = false;
      for (char c : text)
        {
          if (c == '\n' || c == '\t' || c == ' ')
            space = true;
          else
            {
              if (space && !out.empty())
                out += ' ';
              out += c;
              space = false;
            }
        }
      return out;
    }

    std::string deal_message(const dealii::ExceptionBase &e)
    {
      std::ostringstream info;
      e.print_info(info);
      return one_line(info.str());
    }

    /// Every declared subsection and entry of `prm`, as its Text output lists them.
    std::string declared_text(const ParameterHandler &prm)
    {
      std::ostringstream out;
      prm.print_parameters(out, ParameterHandler::Text);
      return out.str();
    }

    std::string selection(const std::vector<std::string> &names)
    {
      std::string s;
      for (const auto &n : names)
        s += (s.empty() ? "" : "|") + n;
      return s;
    }

    void declare_common(ParameterHandler &prm)
    {
      prm.declare_entry("Scene", scenes::homogeneous_scene_names.name(scenes::HomogeneousScene::driven), Patterns::Selection(selection(scene_names())),
                        "Which scene to run. homogeneous_cooling: free cooling of a periodic gas (Haff's law). "
                        "homogeneous_driven: the seed paper's randomly driven gas in a Kramers bath. "
                        "dlk_thermal_wall: the Du-Li-Kadanoff 1D gas between a thermal and a reflecting wall. "
                        "vibrated_bed: a bed under gravity on a driving floor below a flat lid. "
                        "double_well: two inelastic rods in a double-well potential with a Langevin bath. "
                        "inclined_channel: 2D flow down a tilted channel with a bumpy floor and a flat lid. "
                        "Continuum model (granular Navier-Stokes): homogeneous_0d: the homogeneous gas, free or "
                        "in a Kramers bath (ARKODE); vibrated_bed_1d: steady profiles of a bed; "
                        "inclined_channel_1d: steady fully developed channel flow (deal.II, KINSOL); "
                        "periodic_box: 2D or 3D Navier-Stokes in a periodic box, a seeded mode against the linear "
                        "stability of the cooling state (deal.II with p4est and PETSc, IDA; mpirun -np K runs one "
                        "field on K ranks); vibrated_bed_navier_stokes: the bed of vibrated_bed_1d in 2D at a finite "
                        "width from its 1D steady profile, its convection rolls and lateral profiles.");
      prm.declare_entry("Output directory", "output", Patterns::Anything(),
                        "Directory for summary.json, output.h5, parameters.prm and checkpoints; "
                        "overridden by --output on the command line.");
    }

    /// Which runner and which parameter sections a scene name stands for.
    enum class Family
    {
      homogeneous,
      walled,
      channel,
      double_well,
      continuum
    };
    Family family(const std::string &scene)
    {
      if (scenes::homogeneous_scene_names.contains(scene))
        return Family::homogeneous;
      if (scene == scenes::walled_scene_names.name(scenes::WalledScene::inclined_channel))
        return Family::channel;
      if (scenes::walled_scene_names.contains(scene))
        return Family::walled;
      if (scene == scenes::double_well_scene_name)
        return Family::double_well;
      if (is_continuum_scene(scene))
        return Family::continuum;
      throw InputError("unknown scene '" + scene + "'; allowed: " + selection(scene_names()));
    }

    void declare_scene(ParameterHandler &prm, const std::string &scene)
    {
      declare_common(prm);
      switch (family(scene))
        {
          case Family::homogeneous:
            declare_homogeneous(prm, scenes::homogeneous_scene_names.value(scene) == scenes::HomogeneousScene::driven);
            break;
          case Family::walled:
            declare_walled(prm, scenes::walled_scene_names.value(scene) == scenes::WalledScene::vibrated_bed);
            break;
          case Family::channel:
            declare_channel(prm);
            break;
          case Family::double_well:
            declare_double_well(prm);
            break;
          case Family::continuum:
            declare_continuum_scene(prm, scene);
            break;
        }
    }

    /// Parse `file` completely for its scene; throws InputError.
    std::string read_scene(const std::string &file, ParameterHandler &prm)
    {
      if (!file_exists(file))
        throw InputError(file + ": cannot open the parameter file (no such file)");
      check_parameter_text(file);
      std::string scene;
      ParameterHandler first;
      try
        {
          declare_common(first);
          first.parse_input(file, "", true);
          scene = first.get("Scene");
          declare_scene(prm, scene);
          prm.parse_input(file);
        }
      catch (const dealii::ExceptionBase &e)
        {
          const std::string message = deal_message(e);
          throw InputError(message + did_you_mean(message, declared_text(scene.empty() ? first : prm)) +
                           " [allowed entries: granscale params " + (scene.empty() ? std::string("SCENE") : scene) +
                           "]");
        }
      return scene;
    }
  } // namespace

  std::vector<double> input_detail::parse_positive_list(ParameterHandler &prm, const std::string &entry, const Checker &check,
                                          const std::string &section)
  {
    std::vector<double> values;
    for (const std::string &item : dealii::Utilities::split_string_list(prm.get(entry)))
      if (!item.empty())
        {
          const double w = std::stod(item);
          if (!(w > 0))
            check.fail(section + entry, "must be positive (one is " + format(w) + ")");
          values.push_back(w);
        }
    return values;
  }

  std::vector<double> input_detail::parse_widths(ParameterHandler &prm, const Checker &check)
  {
    return parse_positive_list(prm, "Widths", check, "Coarse graining/");
  }

  const std::vector<std::string> &scene_names()
  {
    using scenes::HomogeneousScene;
    using scenes::WalledScene;
    const auto &homogeneous = scenes::homogeneous_scene_names;
    const auto &walled = scenes::walled_scene_names;
    static const std::vector<std::string> names = {homogeneous.name(HomogeneousScene::cooling),
                                                   homogeneous.name(HomogeneousScene::driven),
                                                   walled.name(WalledScene::dlk_thermal_wall),
                                                   walled.name(WalledScene::vibrated_bed),
                                                   scenes::double_well_scene_name,
                                                   walled.name(WalledScene::inclined_channel),
                                                   continuum::continuum_scene_names.name(continuum::ContinuumScene::homogeneous_0d),
                                                   continuum::continuum_scene_names.name(continuum::ContinuumScene::vibrated_bed_1d),
                                                   continuum::continuum_scene_names.name(continuum::ContinuumScene::inclined_channel_1d),
                                                   continuum::continuum_scene_names.name(continuum::ContinuumScene::periodic_box),
                                                   continuum::continuum_scene_names.name(continuum::ContinuumScene::vibrated_bed_navier_stokes)};
    return names;
  }

  namespace
  {
    /// ParameterHandler mangles names in its tree: "_XX" stands for the byte 0xXX.
    std::string demangle(const std::string &s)
    {
      std::string out;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '_' && i + 2 < s.size() + 0 && std::isxdigit(s[i + 1]) && std::isxdigit(s[i + 2]))
          {
            out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
          }
        else
          out += s[i];
      return out;
    }

    void print_tree(const boost::property_tree::ptree &tree, const std::string &path, std::ostream &out)
    {
      for (const auto &child : tree)
        {
          const std::string name = demangle(child.first);
          const auto &node = child.second;
          if (node.get_child_optional("value"))
            {
              out << "  " << path << name << " = " << node.get<std::string>("default_value") << "\n"
                  << "      pattern: " << node.get<std::string>("pattern_description") << "\n"
                  << "      " << node.get<std::string>("documentation") << "\n";
            }
          else
            {
              out << "subsection " << path << name << "\n";
              print_tree(node, path + name + "/", out);
            }
        }
    }
  } // namespace

  void print_scene_parameters(const std::string &scene, std::ostream &out)
  {
    ParameterHandler prm;
    declare_scene(prm, scene);
    print_declared_parameters(prm, "Parameters of scene '" + scene + "'", out);
  }

  void print_scene_template(const std::string &scene, std::ostream &out)
  {
    ParameterHandler prm;
    declare_scene(prm, scene);
    prm.set("Scene", scene);
    out << "# A parameter file of scene '" << scene << "' with every entry at its default, each with its\n"
        << "# description and pattern (granscale params " << scene << " --template).  Change what you need and\n"
        << "# run it: granscale run FILE.prm [--output DIR].\n";
    prm.print_parameters(out, ParameterHandler::OutputStyle(ParameterHandler::PRM |
                                                            ParameterHandler::KeepDeclarationOrder));
  }


  namespace
  {
    /// A particle scene's settings as its family's parser reads them from `prm` (InputError on bad
    /// values); the one switch over the families that `check_parameter_file` and
    /// `run_parameter_file` share.
    struct ParticleScene
    {
      Family kind;
      scenes::HomogeneousSceneSettings homogeneous;
      scenes::WalledSceneSettings walled;
      scenes::DoubleWellSettings double_well;
    };

    ParticleScene parse_particle_scene(ParameterHandler &prm, const std::string &file, Family kind)
    {
      ParticleScene p{kind, {}, {}, {}};
      switch (kind)
        {
          case Family::channel:
            p.walled = parse_channel(prm, file);
            break;
          case Family::walled:
            p.walled = parse_walled(prm, file);
            break;
          case Family::double_well:
            p.double_well = parse_double_well(prm, file);
            break;
          default:
            p.homogeneous = parse_homogeneous(prm, file);
        }
      return p;
    }
  } // namespace

  void check_parameter_file(const std::string &file)
  {
    ParameterHandler prm;
    const std::string scene = read_scene(file, prm);
    const Family kind = family(scene);
    if (kind != Family::continuum) // a continuum scene's sections are checked as it starts
      parse_particle_scene(prm, file, kind);
  }

  std::string run_parameter_file(const std::string &file, const std::string &output_dir)
  {
    ParameterHandler prm;
    const std::string scene = read_scene(file, prm);
    const std::string dir = output_dir.empty() ? prm.get("Output directory") : output_dir;
    const Family kind = family(scene);
    if (kind == Family::continuum)
      {
        run_continuum_scene(prm, scene, file, dir, [&]() { write_parameters(prm, file, dir); });
        return dir;
      }
    const ParticleScene p = parse_particle_scene(prm, file, kind);
    write_parameters(prm, file, dir);
    try
      {
        if (kind == Family::channel || kind == Family::walled)
          scenes::run_walled_scene(p.walled, dir);
        else if (kind == Family::double_well)
          scenes::run_double_well(p.double_well, dir);
        else
          scenes::run_homogeneous_scene(p.homogeneous, dir);
      }
    catch (const std::invalid_argument &e)
      {
        throw InputError(file + ": " + e.what());
      }
    return dir;
  }

  std::string read_parameter_file(const std::string &file, ParameterHandler &prm, const std::string &what)
  {
    if (!file_exists(file))
      throw InputError(file + ": cannot open the parameter file (no such file)");
    check_parameter_text(file);
    try
      {
        prm.parse_input(file);
      }
    catch (const dealii::ExceptionBase &e)
      {
        const std::string message = deal_message(e);
        throw InputError(message + did_you_mean(message, declared_text(prm)) + " [allowed entries: " + what + "]");
      }
    return file;
  }

  void write_parameters(ParameterHandler &prm, const std::string &file, const std::string &dir)
  {
    make_directories(dir);
    claim_output_directory(dir); // before anything is written into it
    // the directory actually written (--output wins over the file's entry), so that the file repeats
    // the run where it went (every scene, study and cg file declares the entry)
    prm.set("Output directory", dir);
    std::ofstream out(dir + "/parameters.prm");
    if (!out)
      throw FileSystemError("cannot write " + dir + "/parameters.prm");
    out << "# Complete parameters of this run as parsed from " << file << ", defaults included.\n"
        << "# " << build_line() << ", run " << utc_now() << ": " << command_line() << "\n";
    prm.print_parameters(out, ParameterHandler::OutputStyle(ParameterHandler::PRM |
                                                            ParameterHandler::KeepDeclarationOrder));
  }

  void print_declared_parameters(ParameterHandler &prm, const std::string &title, std::ostream &out)
  {
    std::stringstream json;
    prm.print_parameters(json, ParameterHandler::OutputStyle(ParameterHandler::JSON |
                                                             ParameterHandler::KeepDeclarationOrder));
    boost::property_tree::ptree tree;
    boost::property_tree::read_json(json, tree);
    out << title << ": entry = default, its pattern, its description.\n"
        << "(A .prm file sets them as 'set Name = value' inside 'subsection ... end'.)\n\n";
    print_tree(tree, "", out);
  }

  void EntryCheck::positive(const std::string &entry, double value) const
  {
    if (!(value > 0))
      fail(entry, "must be positive (it is " + format(value) + ")");
  }

  double EntryCheck::positive(ParameterHandler &prm, const std::string &section, const std::string &entry) const
  {
    const double v = prm.get_double(entry);
    positive(section + entry, v);
    return v;
  }
} // namespace granscale::app
