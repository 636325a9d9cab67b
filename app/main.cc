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

#include <deal.II/base/mpi.h>

#include <cstring>
#include <exception>
#include <iostream>
#include <string>

namespace
{
  const char *usage = R"(usage: granscale COMMAND [ARGS]

Commands:
  run FILE.prm [--output DIR]   run the scene described by FILE.prm; results go to DIR
                                (default: the file's 'Output directory' entry)
  params SCENE                  print every parameter of SCENE with its default,
                                pattern and description
  study FILE.prm [--output DIR] [--no-report]
                                a study (studies/*.prm): paired particle/continuum profiles
                                (vibrated_bed, inclined_channel) or a sweep of a scene against
                                theory; replicas, comparison, verdicts, report.html;
                                mpirun -np K granscale study ... spreads replicas and points
  study-params STUDY            every parameter of a study (vibrated_bed, inclined_channel, sweep)
  report DIR                    (re)write DIR/report.html and the index of DIR's parent
  cg FILE.prm [--output DIR]    coarse-grain a walled run afterwards from its event log
                                (Run/Event log = true), any kernel and widths
  cg-params                     every parameter of a 'granscale cg' file
  scenes                        list the scenes
  --help, -h                    this text
  --version                     version, the git commit it was built from, build type

Exit codes: 0 success, 1 run-time failure, 2 bad input or usage or an output directory
that cannot be written, 128 + N stopped by
signal N (143: SIGTERM, 130: SIGINT): a particle run ends at the end of its sampling
window and writes its checkpoint, output.h5 and summary.json ("interrupted": true);
restart it with Run/Restart from. A second signal kills at once.
Outputs (summary.json, output.h5, parameters.prm) are described in docs/outputs.md.
)";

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
  if (argc < 2)
    return fail_usage("no command given");
  const std::string command = argv[1];
  try
    {
      if (command == "--help" || command == "-h" || command == "help")
        {
          std::cout << usage;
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
          if (argc != 3)
            return fail_usage("'params' takes one scene name");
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
      if (command == "report")
        {
          if (argc != 3)
            return fail_usage("'report' takes one directory");
          write_report(argv[2]);
          return 0;
        }
      if (command == "run" || command == "study" || command == "cg")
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
              else if (arg == "--no-report" && command == "study")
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
