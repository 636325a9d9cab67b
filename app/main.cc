// granscale: the command-line driver.  A thin layer: it reads the command
// line, hands the parameter file to app/input.cc, and turns errors into
// one-line messages with documented exit codes (0 success, 1 run-time
// failure, 2 bad input, usage or an output that cannot be written, 128 + N
// stopped by signal N: 143 SIGTERM,
// 130 SIGINT, with the outputs written).
#include "app/cg.h"
#include "app/input_continuum.h"
#include "app/input.h"
#include "app/study.h"
#include "common/files.h"
#include "common/interrupt.h"
#include "common/provenance.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <cstring>
#include <exception>
#include <iostream>
#include <string>

namespace
{
  /// One entry per command: its line in the overview and what `granscale COMMAND --help` adds.
  struct CommandHelp
  {
    const char *name;
    const char *synopsis; ///< the command with its arguments
    const char *summary;  ///< the overview's description (lines after the first indented)
    bool takes_output;    ///< FILE.prm and --output DIR: a command that writes results
    bool writes_report;   ///< takes --no-report (a study: write summary.json and study.h5 only)
    const char *options;  ///< its options besides --output, one per line
    const char *details;  ///< the command's own help, after its options
  };

  const char *output_option = "  --output DIR, -o DIR, --output=DIR\n"
                              "        the directory for the results, made if missing (default: the file's\n"
                              "        'Output directory' entry)\n";

  const CommandHelp commands[] = {
    {"run", "run FILE.prm [--output DIR]",
     "run the scene described by FILE.prm; results go to DIR\n(default: the file's 'Output directory' entry)", true, false, "",
     "The file's 'Scene' entry names the scene ('granscale scenes' lists them); 'granscale params\n"
     "SCENE' prints every entry with its default, pattern and description. DIR receives summary.json,\n"
     "output.h5, parameters.prm (the complete parameters as parsed: 'granscale run DIR/parameters.prm'\n"
     "repeats the run) and the checkpoint. mpirun -np K granscale run FILE.prm runs one 2D or 3D\n"
     "Navier-Stokes field on K ranks. A SIGTERM or SIGINT ends a particle run at the end of its\n"
     "sampling window with its outputs written (exit 143 or 130); Run/Restart from continues it."},
    {"params", "params SCENE [--template]", "print every parameter of SCENE with its default,\npattern and description", false, false, "",
     "SCENE is one of 'granscale scenes'. The output lists each entry as 'Section/Name = default',\n"
     "its pattern (the values it accepts) and its description. With --template it is a parameter\n"
     "file instead, every entry at its default with its description as a comment, that runs as it is:\n"
     "granscale params vibrated_bed --template > bed.prm; granscale run bed.prm"},
    {"study", "study FILE.prm [--output DIR] [--no-report]",
     "a study (studies/*.prm): paired particle/continuum profiles\n(vibrated_bed, inclined_channel) or a sweep of "
     "a scene against\ntheory; replicas, comparison, verdicts, report.html;\nmpirun -np K granscale study ... spreads "
     "replicas and points",
     true, true, "  --no-report   write summary.json and study.h5, not report.html\n",
     "The file's 'Study' entry names the kind; 'granscale study-params KIND' prints its entries. Each\n"
     "point and replica runs in DIR/point_NNN/replica_NNN with its own parameters.prm."},
    {"study-params", "study-params STUDY", "every parameter of a study kind, a study file or a shipped study", false,
     false, "",
     "Prints each entry of the study kind STUDY with its default, pattern and description. STUDY\n"
     "may also be a study file or the name of a shipped study (homogeneous_cooling for\n"
     "studies/homogeneous_cooling.prm): then it says which kind the file is and prints that kind's entries."},
    {"report", "report DIR", "(re)write DIR/report.html and the index of DIR's parent", false, false, "",
     "DIR is a study's output directory (its summary.json and study.h5 are read, nothing is run)."},
    {"cg", "cg FILE.prm [--output DIR]",
     "coarse-grain a walled run afterwards from its event log\n(Run/Event log = true), any kernel and widths", true,
     false, "", "FILE.prm names the event log and the kernel and widths; 'granscale cg-params' prints its entries."},
    {"cg-params", "cg-params", "every parameter of a 'granscale cg' file", false, false, "", ""},
    {"scenes", "scenes", "list the scenes", false, false, "", ""},
    {"check", "check FILE.prm [FILE.prm ...]", "read and check scene and study files without running them", false, false,
     "",
     "Each file is read as 'run' or 'study' would read it, with the same one-line refusal (exit 2) for a\n"
     "bad entry or value; a study's every point and replica scene file is checked as well (a sweep's\n"
     "overrides, a regime map's points), in a scratch directory. Nothing runs and nothing is written to\n"
     "the files' output directories. A continuum scene's solver settings are checked as it starts."},
  };

  const CommandHelp *find_command(const std::string &name)
  {
    for (const auto &c : commands)
      if (name == c.name)
        return &c;
    return nullptr;
  }

  /// `text` with every line after the first indented by `indent` spaces.
  std::string indent_following(const std::string &text, std::size_t indent)
  {
    std::string out;
    for (char ch : text)
      {
        out += ch;
        if (ch == '\n')
          out += std::string(indent, ' ');
      }
    return out;
  }

  std::string usage()
  {
    constexpr std::size_t column = 32;
    std::string text = "usage: granscale COMMAND [ARGS]\n\nCommands:\n";
    for (const auto &c : commands)
      {
        std::string line = "  " + std::string(c.synopsis);
        if (line.size() + 2 > column)
          line += "\n" + std::string(column, ' ');
        else
          line += std::string(column - line.size(), ' ');
        text += line + indent_following(c.summary, column) + "\n";
      }
    text += "  --help, -h                    this text (granscale COMMAND --help: that command's own)\n"
            "  --version                     version, the git commit it was built from, build type\n";
    text += R"(
Exit codes: 0 success, 1 run-time failure, 2 bad input or usage or an output directory
that cannot be written, 128 + N stopped by
signal N (143: SIGTERM, 130: SIGINT): a particle run ends at the end of its sampling
window and writes its checkpoint, output.h5 and summary.json ("interrupted": true);
restart it with Run/Restart from. A second signal kills at once.
Outputs (summary.json, output.h5, parameters.prm) are described in docs/outputs.md.
)";
    return text;
  }

  std::string command_help(const CommandHelp &c)
  {
    std::string text = "usage: granscale " + std::string(c.synopsis) + "\n\n" + c.summary + "\n";
    if (c.takes_output)
      text += std::string("\nOptions:\n") + output_option + c.options;
    if (*c.details)
      text += "\n" + std::string(c.details) + "\n";
    return text;
  }

  int fail_usage(const std::string &message)
  {
    std::cerr << "granscale: " << message << "\n(run 'granscale --help' for usage)\n";
    return 2;
  }
} // namespace

int main(int argc, char **argv)
{
  using namespace granscale::app;
  granscale::set_command_line(argc, argv);
  // a deal.II assertion that fails in a Debug build (a SUNDIALS solver's status among them) throws,
  // so that the solvers report it as they report any failure, instead of aborting the process
  dealii::deal_II_exceptions::disable_abort_on_exception();
  if (argc < 2)
    return fail_usage("no command given");
  const std::string command = argv[1];
  try
    {
      if (command == "--help" || command == "-h" || command == "help")
        {
          if (argc >= 3)
            {
              const CommandHelp *c = find_command(argv[2]);
              if (c == nullptr)
                return fail_usage("unknown command '" + std::string(argv[2]) + "'");
              std::cout << command_help(*c);
              return 0;
            }
          std::cout << usage();
          return 0;
        }
      if (const CommandHelp *c = find_command(command))
        for (int a = 2; a < argc; ++a)
          if (std::strcmp(argv[a], "--help") == 0 || std::strcmp(argv[a], "-h") == 0)
            {
              std::cout << command_help(*c);
              return 0;
            }
      if (command == "--version")
        {
          const granscale::BuildInfo &b = granscale::build_info();
          std::cout << "granscale " << b.version << "\ncommit " << b.commit << "\nbuild type " << b.build_type
                    << "\n";
          return 0;
        }
      if (command == "scenes")
        {
          for (const auto &s : scene_names())
            std::cout << s << "\n";
          return 0;
        }
      if (command == "params")
        {
          const bool as_template = argc == 4 && std::strcmp(argv[3], "--template") == 0;
          if (argc != 3 && !as_template)
            return fail_usage("'params' takes one scene name (and --template)");
          if (as_template)
            print_scene_template(argv[2], std::cout);
          else
            print_scene_parameters(argv[2], std::cout);
          return 0;
        }
      if (command == "study-params")
        {
          if (argc != 3)
            return fail_usage("'study-params' takes one study name");
          print_study_parameters(argv[2], std::cout);
          return 0;
        }
      if (command == "cg-params")
        {
          print_cg_parameters(std::cout);
          return 0;
        }
      if (command == "check")
        {
          if (argc < 3)
            return fail_usage("'check' needs a parameter file");
          dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
          for (int a = 2; a < argc; ++a)
            {
              const std::string file = argv[a];
              if (is_study_file(file))
                {
                  run_study_file(file, "", false, true);
                  std::cout << file << ": a valid study file\n";
                }
              else
                {
                  check_parameter_file(file);
                  std::cout << file << ": a valid scene file\n";
                }
            }
          return 0;
        }
      if (command == "report")
        {
          if (argc != 3)
            return fail_usage("'report' takes one directory");
          write_report(argv[2]);
          return 0;
        }
      if (const CommandHelp *c = find_command(command); c != nullptr && c->takes_output)
        {
          std::string file, output;
          bool report = true;
          for (int a = 2; a < argc; ++a)
            {
              const std::string arg = argv[a];
              if (arg == "--output" || arg == "-o")
                {
                  if (a + 1 >= argc)
                    return fail_usage("--output needs a directory");
                  output = argv[++a];
                  if (output.empty())
                    return fail_usage("--output needs a directory (it is empty)");
                }
              else if (arg.rfind("--output=", 0) == 0)
                {
                  output = arg.substr(9);
                  if (output.empty())
                    return fail_usage("--output needs a directory (it is empty)");
                }
              else if (arg == "--no-report" && c->writes_report)
                report = false;
              else if (!arg.empty() && arg[0] == '-')
                return fail_usage("unknown option '" + arg + "'");
              else if (file.empty())
                file = arg;
              else
                return fail_usage("'" + command + "' takes one parameter file");
            }
          if (file.empty())
            return fail_usage("'" + command + "' needs a parameter file");
          if (command == "cg")
            {
              const std::string dir = run_cg_file(file, output);
              std::cout << "coarse-grained fields in " << dir << "/output.h5\n";
              return 0;
            }
          if (command == "run")
            {
              granscale::install_interrupt_handlers(); // a signal ends the run with its outputs
              struct StopMpi
              {
                ~StopMpi() { granscale::app::stop_mpi(); }
              } stop_mpi;
              const std::string dir = run_parameter_file(file, output);
              // the periodic box starts MPI: one line from rank 0
              int mpi_started = 0;
              MPI_Initialized(&mpi_started);
              if (!mpi_started || dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
                std::cout << "results in " << dir << "/summary.json\n";
              if (!granscale::stop_reason().empty() && !granscale::interrupted())
                {
                  std::cerr << "granscale: stopped at the end of a sampling window, with its outputs (summary.json "
                               "\"stopped\"): "
                            << granscale::stop_reason() << "; its checkpoint is " << granscale::checkpoint_path(dir)
                            << " (a shorter Run/End time, or a larger Particles/Collapse time for a collapsing "
                               "gas, finishes within the budget)\n";
                  return 1;
                }
              if (granscale::interrupted())
                {
                  std::cerr << "granscale: interrupted by signal " << granscale::interrupt_signal();
                  if (granscale::file_exists(dir + "/checkpoint/checkpoint.json"))
                    std::cerr << ": the continuum run stopped at an output and wrote its checkpoint; continue it "
                                 "with Run/Restart from = "
                              << dir << "/checkpoint\n";
                  else if (granscale::file_exists(granscale::checkpoint_path(dir)))
                    std::cerr << ": the run stopped at the end of a sampling window and wrote its outputs "
                                 "(summary.json \"interrupted\": true); continue it with Run/Restart from = "
                              << granscale::checkpoint_path(dir) << "\n";
                  else
                    std::cerr << " during a continuum solve, which ran to its end: its outputs are complete\n";
                  return 128 + granscale::interrupt_signal();
                }
              return 0;
            }
          // MPI only for the studies: a plain run needs no MPI start-up
          dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
          granscale::install_interrupt_handlers(); // after MPI's own (it installs some at start-up)
          const std::string dir = run_study_file(file, output, report);
          if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
            std::cout << "study results in " << dir << "/summary.json" << (report ? ", report in " + dir + "/report.html" : std::string()) << "\n";
          return 0;
        }
      return fail_usage("unknown command '" + command + "'");
    }
  catch (const InputError &e)
    {
      std::cerr << "granscale: error: " << e.what() << "\n";
      return 2;
    }
  catch (const granscale::FileSystemError &e)
    {
      std::cerr << "granscale: error: " << e.what() << "\n";
      return 2;
    }
  catch (const granscale::Interrupted &e)
    {
      std::cerr << "granscale: interrupted: " << e.what() << "\n";
      return 128 + granscale::interrupt_signal();
    }
  catch (const std::exception &e)
    {
      std::cerr << "granscale: run-time failure: " << e.what() << "\n";
      return 1;
    }
}
