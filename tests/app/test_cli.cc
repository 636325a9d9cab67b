// The command line: malformed parameter files give one clear line naming the
// file and the entry, and exit code 2; a good file runs and writes its
// documented outputs; the parameters it writes back repeat the run exactly.
#include <gtest/gtest.h>


#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/app/cli_helpers.h"

namespace
{
  const std::string good = R"(set Scene = homogeneous_driven
set Dimension = 2
subsection Particles
  set Number of particles = 200
  set Packing fraction = 0.1
  set Restitution = 0.9
end
subsection Bath
  set Damping time = 5
end
subsection Run
  set End time = 20
  set Transient = 5
  set Quiet = true
end
)";

  /// The line of `run_dir`/summary.json that holds `name`, or "missing NAME".
  std::string summary_line(const std::string &run_dir, const std::string &name)
  {
    std::ifstream in(dir() + run_dir + "/summary.json");
    std::string line;
    while (std::getline(in, line))
      if (line.find("\"" + name + "\"") != std::string::npos)
        return line;
    return "missing " + name;
  }

  std::string replace(std::string text, const std::string &from, const std::string &to)
  {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return text.replace(pos, from.size(), to);
  }

  /// Run `content` as the parameter file `file` and expect the input-error exit (2) with a message
  /// naming `entry`; returns the run for further checks.
  Result expect_refused(const std::string &file, const std::string &content, const std::string &entry)
  {
    const Result r = run("run " + write_prm(file, content) + " --output " + dir() + file + "_out");
    EXPECT_EQ(r.exit_code, 2) << file << ": " << r.stderr_text;
    EXPECT_NE(r.stderr_text.find(entry), std::string::npos) << file << ": " << r.stderr_text;
    return r;
  }
} // namespace

class CliTest : public testing::Test
{
protected:
  void SetUp() override { std::system(("mkdir -p " + dir()).c_str()); }
};

namespace
{
  std::string binary_garbage()
  {
    std::string bytes;
    for (int i = 0; i < 4096; ++i)
      bytes += char((i * 37) % 256);
    return bytes;
  }
} // namespace

TEST_F(CliTest, MalformedInputGivesOneLineAndExitCodeTwo)
{
  struct Case
  {
    const char *name;
    std::string content;    // empty: the file is not created
    std::string must_name;  // text the message must contain (entry or reason)
  };
  const Case cases[] = {
    // a misspelt name: the message offers the declared one nearest to it
    {"unknown_entry", replace(good, "set Restitution = 0.9", "set Restitutoin = 0.9"),
     "<Restitutoin> was declared in the current subsection. (did you mean 'Particles/Restitution'?)"},
    {"out_of_range", replace(good, "set Restitution = 0.9", "set Restitution = 1.5"), "Restitution"},
    {"zero_restitution", replace(good, "set Restitution = 0.9", "set Restitution = 0"), "Particles/Restitution"},
    {"wrong_type", replace(good, "set Number of particles = 200", "set Number of particles = many"),
     "Number of particles"},
    {"no_particles", replace(good, "set Number of particles = 200", "set Number of particles = 0"),
     "Number of particles"},
    {"above_close_packing", replace(good, "set Packing fraction = 0.1", "set Packing fraction = 0.95"),
     "Particles/Packing fraction"},
    {"negative_time", replace(good, "set End time = 20", "set End time = -3"), "End time"},
    {"transient_too_long", replace(good, "set Transient = 5", "set Transient = 30"), "Run/Transient"},
    {"unknown_scene", replace(good, "homogeneous_driven", "homogenous_driven"), "(did you mean 'homogeneous_driven'?)"},
    {"unknown_subsection", replace(good, "subsection Bath", "subsection Bth"), "Bth (did you mean 'Bath'?)"},
    {"bath_in_cooling", replace(good, "homogeneous_driven", "homogeneous_cooling"), "Bath"},
    {"dimension_four", replace(good, "set Dimension = 2", "set Dimension = 4"), "Dimension"},
    {"box_too_small", replace(good, "set Number of particles = 200", "set Number of particles = 1"),
     "Number of particles"},
    {"missing_restart", replace(good, "set Quiet = true", "set Quiet = true\n  set Restart from = /nonexistent.bin"),
     "Run/Restart from"},
    {"missing_file", "", "cannot open"},
    // asking for more samples than can be taken, a diameter whose box overflows
    {"sample_flood", replace(good, "set End time = 20", "set End time = 20\n  set Sample interval = 1e-7"),
     "Run/Sample interval"},
    {"more_memory_than_any_machine", replace(good, "set Number of particles = 200", "set Number of particles = 2000000000"),
     "needs about"},
    {"huge_diameter", replace(good, "set Restitution = 0.9", "set Restitution = 0.9\n  set Diameter = 1e300"),
     "Particles/Diameter"},
    // runs that would take more events than can be simulated (they seemed to hang): a melting that
    // waits for collisions that never come, collisions or bath kicks at an absurd rate
    {"no_collisions_to_melt", replace(good, "set Packing fraction = 0.1", "set Packing fraction = 1e-300"),
     "Particles/Melting collisions per particle"},
    {"diameter_of_galaxies", replace(good, "set Restitution = 0.9", "set Restitution = 0.9\n  set Diameter = 1e150"),
     "Particles/Melting collisions per particle"},
    {"scorching_start", replace(good, "set Restitution = 0.9", "set Restitution = 0.9\n  set Initial temperature = 1e300"),
     "Run/End time"},
    {"scorching_bath", replace(good, "set Damping time = 5", "set Damping time = 5\n  set Temperature = 1e300"),
     "Run/End time"},
    {"instant_damping", replace(good, "set Damping time = 5", "set Damping time = 1e-300"), "Run/End time"},
    // an entry set twice: deal.II would keep the later value silently
    {"set_twice", replace(good, "set Restitution = 0.9", "set Restitution = 0.9\n  set Restitution = 0.8"),
     "Particles/Restitution' is set on lines"},
    // 4 KiB of binary data (a checkpoint given by mistake): named, not echoed
    {"binary_garbage", binary_garbage(), "not a parameter file: it holds binary data (byte 0 is 0x00)"},
  };
  for (const Case &c : cases)
    {
      const std::string path = dir() + c.name + ".prm";
      std::remove(path.c_str());
      if (!c.content.empty())
        write_prm(std::string(c.name) + ".prm", c.content);
      const Result r = run("run " + path + " --output " + dir() + "out_" + c.name);
      EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.stderr_text;
      // exactly one line, naming the file and the entry
      EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << c.name << ": " << r.stderr_text;
      EXPECT_NE(r.stderr_text.find(c.name), std::string::npos) << c.name << " (file name): " << r.stderr_text;
      EXPECT_NE(r.stderr_text.find(c.must_name), std::string::npos) << c.name << ": " << r.stderr_text;
      std::printf("[ message  ] %s", r.stderr_text.c_str());
    }
  // the garbage's bytes stay out of the message; a directory given as the file is named as such
  const Result garbage = run("run " + dir() + "binary_garbage.prm --output " + dir() + "out_garbage");
  EXPECT_LT(garbage.stderr_text.size(), 300u) << garbage.stderr_text;
  const Result directory = run("run " + dir() + " --output " + dir() + "out_directory");
  EXPECT_EQ(directory.exit_code, 2);
  EXPECT_NE(directory.stderr_text.find("is a directory, not a parameter file"), std::string::npos) << directory.stderr_text;
  // a name near none of the declared ones gets no suggestion; a list's unknown item gets one
  const Result far = run("run " + write_prm("far.prm", replace(good, "set Restitution = 0.9",
                                                              "set Restitution = 0.9\n  set Colour = red")) +
                         " --output " + dir() + "out_far");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_EQ(far.stderr_text.find("did you mean"), std::string::npos) << far.stderr_text;
  const Result list = run("study " + write_prm("list.prm", "set Study = vibrated_bed\nsubsection Continuum\n  set "
                                                           "Closures = jenkins_richman, sonin\nend\n") +
                          " --output " + dir() + "out_list");
  EXPECT_EQ(list.exit_code, 2);
  EXPECT_NE(list.stderr_text.find("(did you mean 'sonine'?)"), std::string::npos) << list.stderr_text;
}

TEST_F(CliTest, WalledScenesRunAndCheckTheirInput)
{
  const std::string dlk = R"(set Scene = dlk_thermal_wall
subsection Particles
  set Number of particles = 10
end
subsection Run
  set End time = 2000
  set Transient = 100
  set Quiet = true
end
)";
  ASSERT_EQ(run("run " + write_prm("dlk.prm", dlk) + " --output " + dir() + "dlk").exit_code, 0);
  EXPECT_EQ(summary_line("dlk", "leftmost_energy_fraction").find("missing"), std::string::npos);
  // the DLK gas is one-dimensional: it has no Dimension entry to get wrong
  expect_refused("dlk_2d.prm", replace(dlk, "set Scene = dlk_thermal_wall", "set Scene = dlk_thermal_wall\nset Dimension = 2"), "Dimension");
  expect_refused("dlk_full.prm", replace(dlk, "set Number of particles = 10",
                                                               "set Number of particles = 500"), "Particles/Number of particles");
  const std::string bed = R"(set Scene = vibrated_bed
set Dimension = 2
subsection Particles
  set Number of particles = 50
end
subsection Box
  set Width = 10
  set Height = 30
end
subsection Floor
  set Kind = stochastic
  set Frequency = 0
end
subsection Run
  set End time = 50
  set Transient = 10
  set Quiet = true
end
)";
  expect_refused("bed_bad.prm", bed, "Floor/Frequency");
  // a floor that would shake the gas to 1e16 collisions: refused up front, not run for years
  expect_refused("bed_shaken.prm",
                 replace(replace(bed, "set Frequency = 0", "set Frequency = 10\n  set Amplitude = 1e12"), "stochastic",
                         "vibrating"),
                 "Floor/Amplitude");
  // a lid at 1e300 likewise
  expect_refused("bed_scorching_lid.prm",
                 replace(bed, "set Frequency = 0", "set Frequency = 10\nend\nsubsection Lid\n  set Kind = thermal\n"
                                                   "  set Temperature = 1e300"),
                 "Lid/Temperature");
  ASSERT_EQ(run("run " + write_prm("bed.prm", replace(bed, "set Frequency = 0", "set Frequency = 10")) +
                " --output " + dir() + "bed")
              .exit_code,
            0);
  EXPECT_EQ(summary_line("bed", "power_injected").find("missing"), std::string::npos);
  // streaming coarse-graining on request; bad widths are input errors naming the entry
  const std::string bed_cg = replace(bed, "set Frequency = 0", "set Frequency = 10") +
                             "subsection Coarse graining\n  set Widths = 0.5, 2\n  set Kernel = lucy\nend\n";
  ASSERT_EQ(run("run " + write_prm("bed_cg.prm", bed_cg) + " --output " + dir() + "bed_cg").exit_code, 0);
  EXPECT_NE(summary_line("bed_cg", "cg_kernel").find("lucy"), std::string::npos);
  expect_refused("bed_cg_bad.prm", replace(bed_cg, "0.5, 2", "0.5, -2"), "Widths");

  const std::string channel = R"(set Scene = inclined_channel
subsection Floor
  set Bump spacing = 3
end
subsection Run
  set End time = 100
  set Transient = 10
  set Quiet = true
end
)";
  expect_refused("channel_bad.prm", channel, "Floor/Bump spacing");
  ASSERT_EQ(run("run " + write_prm("channel.prm", replace(channel, "set Bump spacing = 3", "set Bump spacing = 1")) +
                " --output " + dir() + "channel")
              .exit_code,
            0);
  EXPECT_EQ(summary_line("channel", "flow_velocity").find("missing"), std::string::npos);
  // tangential restitution belongs to a flat floor; a flat floor ignores the bump entries
  expect_refused("channel_rt.prm", replace(channel, "set Bump spacing = 3",
                                                                  "set Bump spacing = 1\n  set Tangential restitution = 0.5"), "Floor/Tangential restitution");
  ASSERT_EQ(run("run " +
                write_prm("channel_flat.prm", replace(channel, "set Bump spacing = 3",
                                                      "set Kind = flat\n  set Tangential restitution = 0.5")) +
                " --output " + dir() + "channel_flat")
              .exit_code,
            0);
  EXPECT_EQ(summary_line("channel_flat", "wall_shear_force").find("missing"), std::string::npos);

  const std::string well = R"(set Scene = double_well
subsection Run
  set End time = 2000
  set Quiet = true
end
)";
  ASSERT_EQ(run("run " + write_prm("well.prm", well) + " --output " + dir() + "well").exit_code, 0);
  for (const char *key : {"tau_single", "tau_double", "T_single", "T_double", "T_single_error"})
    EXPECT_EQ(summary_line("well", key).find("missing"), std::string::npos) << key;
  expect_refused("well_bad.prm", replace(well, "subsection Run", "subsection Rods\n  set Length = 20\nend\nsubsection Run"), "Rods/Length");
}

// The seed's statistics on request in the homogeneous scenes; bad radii are input errors.
TEST_F(CliTest, HomogeneousStatistics)
{
  const std::string stats = good + "subsection Statistics\n  set Cluster cells = 5\n  set Correlation radius max = 6\nend\n";
  ASSERT_EQ(run("run " + write_prm("stats.prm", stats) + " --output " + dir() + "stats").exit_code, 0);
  for (const char *key : {"d2", "d2_error", "cluster_mass_mean", "cluster_mass_variance", "beta"})
    EXPECT_EQ(summary_line("stats", key).find("missing"), std::string::npos) << key;
  const std::string res = good + "subsection Coarse graining\n  set Widths = 1, 2, 4\nend\n";
  ASSERT_EQ(run("run " + write_prm("res.prm", res) + " --output " + dir() + "res").exit_code, 0);
  for (const char *key : {"pressure_mass_smallest_width", "pressure_plateau"})
    EXPECT_EQ(summary_line("res", key).find("missing"), std::string::npos) << key;
  expect_refused("res_bad.prm", replace(res, "1, 2, 4", "1, 200"), "half the box");
  expect_refused("stats_bad.prm", replace(stats, "set Correlation radius max = 6",
                                                                     "set Correlation radius max = 0.5"), "Statistics/Correlation radius max");
  // boxes of the free line are for rods (the scene here is 2D)
  expect_refused("stats_free.prm", replace(stats, "set Cluster cells = 5", "set Cluster cells = 5\n  set Cluster boxes = free_length"),
                 "Statistics/Cluster boxes");
  expect_refused("stats_local.prm", replace(stats, "set Cluster cells = 5", "set Cluster cells = 5\n  set Local tails from = 2"),
                 "Statistics/Local tails from");
  expect_refused("stats_local_boxes.prm", replace(stats, "set Cluster cells = 5", "set Local tails from = 10"),
                 "Statistics/Local tails from");
  // the tail fit's range: read, reported, and refused when it holds fewer than four bins or leaves the histogram
  ASSERT_EQ(run("run " + write_prm("stats_far.prm", replace(stats, "set Cluster cells = 5",
                                                            "set Cluster cells = 5\n  set Tail fit range = 0.5, 2.5")) +
                " --output " + dir() + "stats_far")
              .exit_code,
            0);
  EXPECT_NE(summary_line("stats_far", "tail_fit_min").find("0.5"), std::string::npos);
  EXPECT_NE(summary_line("stats_far", "tail_fit_max").find("2.5"), std::string::npos);
  EXPECT_EQ(summary_line("stats_far", "tail_exponent").find("null"), std::string::npos)
    << summary_line("stats_far", "tail_exponent");
  for (const char *range : {"3, 3.2", "4, 9", "2, 1"})
    expect_refused("stats_range.prm",
                   replace(stats, "set Cluster cells = 5", std::string("set Cluster cells = 5\n  set Tail fit range = ") + range),
                   "Statistics/Tail fit range");
}

TEST_F(CliTest, UsageErrorsExitWithTwo)
{
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("frobnicate").exit_code, 2);
  EXPECT_EQ(run("run").exit_code, 2);
  EXPECT_EQ(run("params no_such_scene").exit_code, 2);
  // an empty output directory is not the file's default
  const std::string prm = write_prm("usage.prm", good);
  const Result empty = run("run " + prm + " --output ''");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.stderr_text.find("--output needs a directory"), std::string::npos) << empty.stderr_text;
  EXPECT_EQ(run("run " + prm + " --output=").exit_code, 2);
  // --no-report is a study's option: a run has no report to leave out
  const Result no_report = run("run " + prm + " --no-report");
  EXPECT_EQ(no_report.exit_code, 2);
  EXPECT_NE(no_report.stderr_text.find("unknown option '--no-report'"), std::string::npos) << no_report.stderr_text;
  // an output directory that cannot be made (a path through a file): one line, exit 2
  write_prm("a_file", "not a directory\n");
  const Result blocked = run("run " + prm + " --output " + dir() + "a_file/out");
  EXPECT_EQ(blocked.exit_code, 2) << blocked.stderr_text;
  EXPECT_NE(blocked.stderr_text.find("cannot create directory"), std::string::npos) << blocked.stderr_text;
  EXPECT_EQ(std::count(blocked.stderr_text.begin(), blocked.stderr_text.end(), '\n'), 1) << blocked.stderr_text;
  const Result help = run("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.stdout_text.find("params SCENE"), std::string::npos);
}

// Every command explains itself: granscale COMMAND --help (or -h, or granscale help COMMAND) prints
// its usage line, what it does and its options, exit 0, and runs nothing.
TEST_F(CliTest, EveryCommandHasItsOwnHelp)
{
  for (const char *command : {"run", "params", "study", "study-params", "report", "cg", "cg-params", "scenes", "check"})
    {
      const Result r = run(std::string(command) + " --help");
      EXPECT_EQ(r.exit_code, 0) << command << ": " << r.stderr_text;
      EXPECT_EQ(r.stdout_text.rfind("usage: granscale " + std::string(command), 0), 0u) << r.stdout_text;
      EXPECT_EQ(run("help " + std::string(command)).stdout_text, r.stdout_text) << command;
    }
  const Result run_help = run("run some_file.prm -h");
  EXPECT_EQ(run_help.exit_code, 0);
  EXPECT_NE(run_help.stdout_text.find("--output DIR"), std::string::npos) << run_help.stdout_text;
  EXPECT_NE(run("study --help").stdout_text.find("--no-report"), std::string::npos);
  const Result unknown = run("help frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.stderr_text.find("unknown command 'frobnicate'"), std::string::npos) << unknown.stderr_text;
}

// `granscale check` reads every shipped scene and study file as run and study would, a study's every
// point's scene file included (a sweep's overrides, a regime map's points), without running or writing
// anything; a sweep whose override names no entry is refused with the point and the nearest name.
TEST_F(CliTest, CheckReadsEveryShippedFileWithoutRunningIt)
{
  std::string files;
  int count = 0;
  for (const char *folder : {"/studies", "/scenes/prm", "/continuum/prm"})
    for (const auto &entry : std::filesystem::directory_iterator(std::string(GRANSCALE_SOURCE_DIR) + folder))
      if (entry.path().extension() == ".prm")
        {
          files += " " + entry.path().string();
          ++count;
        }
  ASSERT_GT(count, 40); // 49 today
  const Result all = run("check" + files);
  EXPECT_EQ(all.exit_code, 0) << all.stderr_text;
  int valid = 0;
  for (std::size_t pos = 0; (pos = all.stdout_text.find(": a valid ", pos)) != std::string::npos; ++pos)
    ++valid;
  EXPECT_EQ(valid, count) << all.stdout_text;
  EXPECT_NE(all.stdout_text.find("seed_bed_stripes.prm: a valid study file"), std::string::npos) << all.stdout_text;
  EXPECT_NE(all.stdout_text.find("vibrated_bed_2d.prm: a valid scene file"), std::string::npos) << all.stdout_text;

  // a sweep's override that names no entry: refused before anything runs, naming the point
  const std::string bad = write_prm("bad_sweep.prm", "set Study = sweep\nset Output directory = " + dir() + "never\n"
                                                     "subsection Scene\n  set Parameter file = " +
                                                     std::string(GRANSCALE_SOURCE_DIR) +
                                                     "/scenes/prm/vibrated_bed_2d.prm\n"
                                                     "  set Overrides = Box/Widht = 50\n"
                                                     "  set Sweep entry = Particles/Restitution\n"
                                                     "  set Sweep values = 0.9, 0.8\nend\n"
                                                     "subsection Comparison\n  set Quantities = temperature:first_point\nend\n");
  const Result refused = run("check " + bad);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.stderr_text.find("did you mean 'Box/Width'"), std::string::npos) << refused.stderr_text;
  EXPECT_NE(refused.stderr_text.find("point 1"), std::string::npos) << refused.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(dir() + "never"));
  // a scene file with a bad value, as run refuses it
  const std::string scene = write_prm("bad_scene.prm", "set Scene = vibrated_bed\nsubsection Particles\n"
                                                       "  set Restitution = 1.5\nend\n");
  const Result bad_scene = run("check " + scene);
  EXPECT_EQ(bad_scene.exit_code, 2);
  EXPECT_NE(bad_scene.stderr_text.find("Restitution"), std::string::npos) << bad_scene.stderr_text;
}

TEST_F(CliTest, ParamsListsEveryDeclaredEntry)
{
  const Result r = run("params homogeneous_driven");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  for (const char *entry : {"Number of particles", "Packing fraction", "Restitution", "Collapse time", "Damping time",
                            "Kick interval", "End time", "Checkpoint interval", "Seed"})
    EXPECT_NE(r.stdout_text.find(entry), std::string::npos) << entry;
  EXPECT_NE(r.stdout_text.find("Particles/Restitution = 1\n      pattern: [Double 0...1 (inclusive)]"),
            std::string::npos)
    << "defaults and patterns are printed:\n"
    << r.stdout_text;
  // study-params takes a study kind, a study file, or a shipped study's name, and says its kind
  const Result shipped = run("study-params homogeneous_cooling");
  EXPECT_EQ(shipped.exit_code, 0) << shipped.stderr_text;
  EXPECT_NE(shipped.stdout_text.find("studies/homogeneous_cooling.prm is a study of kind 'sweep'"), std::string::npos)
    << shipped.stdout_text;
  EXPECT_NE(shipped.stdout_text.find("Scene/Sweep values = "), std::string::npos) << shipped.stdout_text;
  const std::string own = write_prm("own_study.prm", "set Study = regime_map\n");
  EXPECT_NE(run("study-params " + own).stdout_text.find(own + " is a study of kind 'regime_map'"), std::string::npos);
  const Result unknown = run("study-params homogenous_cooling");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.stderr_text.find("nor a shipped study ("), std::string::npos) << unknown.stderr_text;
  EXPECT_NE(unknown.stderr_text.find("homogeneous_cooling"), std::string::npos) << unknown.stderr_text;
}

// granscale params SCENE --template prints a parameter file that runs as it is, for every scene:
// each entry at its default with its description. (The default bed of 500 disks on a floor at
// A w = 1 under g = 1 runs 1000 time units in minutes: here its end time is cut to 20. The 2D
// Navier-Stokes bed's default closure, Jenkins-Richman, stops at t = 0 on the near-vacuum top of
// its 1D profile (n 9e-14): a known failure of issue 16's solver, which must stop with its message.)
TEST_F(CliTest, EveryScenesTemplateRuns)
{
  const Result scenes = run("scenes");
  ASSERT_EQ(scenes.exit_code, 0);
  std::istringstream names(scenes.stdout_text);
  std::string scene;
  int count = 0;
  while (names >> scene)
    {
      ++count;
      const Result t = run("params " + scene + " --template");
      ASSERT_EQ(t.exit_code, 0) << scene << ": " << t.stderr_text;
      std::string text = t.stdout_text;
      EXPECT_NE(text.find("set Scene            = " + scene), std::string::npos) << scene;
      if (scene == "vibrated_bed")
        text = std::regex_replace(std::regex_replace(text, std::regex("set End time( *)= 1000"), "set End time$1= 20"),
                                  std::regex("set Transient( *)= 200"), "set Transient$1= 5");
      const Result r = run("run " + write_prm(scene + "_template.prm", text) + " --output " + dir() + scene + "_template");
      if (scene == "vibrated_bed_navier_stokes")
        {
          EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
          EXPECT_NE(r.stderr_text.find("the integration stopped: IDA failed"), std::string::npos) << r.stderr_text;
        }
      else
        EXPECT_EQ(r.exit_code, 0) << scene << ": " << r.stderr_text;
      EXPECT_TRUE(std::ifstream(dir() + scene + "_template/summary.json").good()) << scene;
    }
  EXPECT_EQ(count, 11);
  EXPECT_EQ(run("params vibrated_bed --templat").exit_code, 2);
}

TEST_F(CliTest, RunWritesOutputsAndParametersRepeatTheRun)
{
  const std::string prm = write_prm("good.prm", good);
  const Result first = run("run " + prm + " --output " + dir() + "good1");
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  for (const char *file : {"summary.json", "output.h5", "parameters.prm"})
    EXPECT_TRUE(std::ifstream(dir() + "good1/" + file).good()) << file;
  // a completed run keeps no checkpoint unless asked (Run/Keep checkpoint)
  EXPECT_FALSE(std::ifstream(dir() + "good1/checkpoint.bin").good());
  const Result second = run("run " + dir() + "good1/parameters.prm --output " + dir() + "good2");
  ASSERT_EQ(second.exit_code, 0) << second.stderr_text;
  const auto key = summary_line;
  for (const char *name : {"collisions", "granular_temperature", "pressure", "sonine_a2", "energy_injected"})
    EXPECT_EQ(key("good1", name), key("good2", name)) << name;
  for (const char *name : {"scene", "dimension", "N", "collisions", "events", "simulated_time", "wall_seconds",
                           "collisions_per_second", "granular_temperature", "pressure", "collision_frequency",
                           "sonine_a2", "energy_injected", "energy_dissipated"})
    EXPECT_EQ(key("good1", name).find("missing"), std::string::npos) << name;
}

TEST_F(CliTest, SnapshotsOnRequest)
{
  const std::string prm =
    write_prm("snap.prm", replace(good, "set Quiet = true", "set Quiet = true\n  set Snapshot interval = 10"));
  ASSERT_EQ(run("run " + prm + " --output " + dir() + "snap").exit_code, 0);
  for (const char *file : {"snapshot_000000.h5", "snapshot_000001.h5", "snapshot_000002.h5"})
    EXPECT_TRUE(std::ifstream(dir() + "snap/" + file).good()) << file;
  EXPECT_FALSE(std::ifstream(dir() + "snap/snapshot_000003.h5").good());
  // beside each its XDMF and the series snapshots.xdmf, which an independent reader (meshio) opens
  // with the snapshots' values; the same for spheres
  const std::string check = std::string(GRANSCALE_PYTHON) + " " + GRANSCALE_SOURCE_DIR + "/tests/app/check_xdmf.py ";
  EXPECT_EQ(std::system((check + dir() + "snap 3").c_str()), 0);
  const std::string spheres = write_prm("snap3.prm", replace(replace(good, "set Dimension = 2", "set Dimension = 3"),
                                                             "set Quiet = true", "set Quiet = true\n  set Snapshot interval = 5"));
  ASSERT_EQ(run("run " + spheres + " --output " + dir() + "snap3").exit_code, 0);
  EXPECT_EQ(std::system((check + dir() + "snap3 5").c_str()), 0);
}

TEST_F(CliTest, DsmcRunsRestartsBitForBitAndRefusesWhatItCannotDo)
{
  // coarse-grained as the engine, its grids in the checkpoint
  const std::string dsmc = good + "subsection Dynamics\n  set Method = dsmc\nend\n"
                                  "subsection Coarse graining\n  set Widths = 1, 2\nend\n";
  const std::string full = write_prm("dsmc_full.prm", replace(dsmc, "set End time = 20", "set End time = 40"));
  ASSERT_EQ(run("run " + full + " --output " + dir() + "dsmc_full").exit_code, 0);
  EXPECT_NE(summary_line("dsmc_full", "dynamics").find("\"dsmc\""), std::string::npos);
  EXPECT_EQ(summary_line("dsmc_full", "dsmc_time_step").find("missing"), std::string::npos);
  const std::string half =
    write_prm("dsmc_half.prm", replace(dsmc, "set Quiet = true", "set Quiet = true\n  set Keep checkpoint = true"));
  ASSERT_EQ(run("run " + half + " --output " + dir() + "dsmc_half").exit_code, 0);
  const std::string rest =
    write_prm("dsmc_rest.prm", replace(replace(dsmc, "set End time = 20", "set End time = 40"), "set Quiet = true",
                                       "set Quiet = true\n  set Restart from = " + dir() + "dsmc_half/checkpoint.bin"));
  const Result r = run("run " + rest + " --output " + dir() + "dsmc_rest");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  for (const char *name : {"collisions", "bath_kicks", "simulated_time", "granular_temperature", "pressure", "sonine_a2",
                           "pressure_mass_smallest_width", "pressure_mass_scale_ratio"})
    EXPECT_EQ(summary_line("dsmc_full", name), summary_line("dsmc_rest", name)) << name;
  EXPECT_EQ(summary_line("dsmc_full", "pressure_mass_scale_ratio").find("missing"), std::string::npos);
  // an event-driven checkpoint is not a DSMC gas's
  const std::string edmd_half =
    write_prm("edmd_half.prm", replace(good, "set Quiet = true", "set Quiet = true\n  set Keep checkpoint = true"));
  ASSERT_EQ(run("run " + edmd_half + " --output " + dir() + "edmd_half").exit_code, 0);
  expect_refused("dsmc_foreign.prm",
                 replace(replace(dsmc, "set End time = 20", "set End time = 40"), "set Quiet = true",
                         "set Quiet = true\n  set Restart from = " + dir() + "edmd_half/checkpoint.bin"),
                 "Run/Restart from");
  expect_refused("dsmc_log.prm", replace(dsmc, "set Quiet = true", "set Quiet = true\n  set Event log = true"),
                 "Dynamics/Method");
  expect_refused("dsmc_cell.prm", replace(dsmc, "set Method = dsmc", "set Method = dsmc\n  set DSMC cell = 0.01"),
                 "Dynamics/DSMC cell");
  expect_refused("dsmc_name.prm", replace(dsmc, "set Method = dsmc", "set Method = monte_carlo"), "Method");
  // the walled scenes: cells and a step of their own, no bumpy floor
  const std::string bed = R"(set Scene = vibrated_bed
set Dimension = 2
subsection Particles
  set Number of particles = 50
end
subsection Box
  set Width = 10
  set Height = 30
end
subsection Run
  set End time = 20
  set Transient = 5
  set Quiet = true
end
subsection Dynamics
  set Method = dsmc
  set DSMC cell = 1
  set DSMC time step = 0.01
end
)";
  ASSERT_EQ(run("run " + write_prm("dsmc_bed.prm", bed) + " --output " + dir() + "dsmc_bed").exit_code, 0);
  EXPECT_NE(summary_line("dsmc_bed", "dynamics").find("\"dsmc\""), std::string::npos);
  expect_refused("dsmc_bed_cell.prm", replace(bed, "set DSMC cell = 1", "set DSMC cell = 0"), "Dynamics/DSMC cell");
  expect_refused("dsmc_bed_cg.prm", bed + "subsection Coarse graining\n  set Widths = 1\nend\n", "Dynamics/Method");
  expect_refused("dsmc_bed_step.prm", replace(bed, "set DSMC time step = 0.01", "set DSMC time step = 0"),
                 "Dynamics/DSMC time step");
  const std::string channel =
    replace(replace(bed, "set Scene = vibrated_bed\nset Dimension = 2\n", "set Scene = inclined_channel\n"),
            "subsection Box\n  set Width = 10\n  set Height = 30\nend\n", "");
  expect_refused("dsmc_channel.prm", channel, "Floor/Kind");
}

TEST_F(CliTest, RestartFromCheckpointMatchesUninterruptedRun)
{
  const std::string full = write_prm("full.prm", replace(good, "set End time = 20", "set End time = 40"));
  ASSERT_EQ(run("run " + full + " --output " + dir() + "full").exit_code, 0);
  const std::string half =
    write_prm("half.prm", replace(good, "set Quiet = true", "set Quiet = true\n  set Keep checkpoint = true"));
  ASSERT_EQ(run("run " + half + " --output " + dir() + "half").exit_code, 0);
  const std::string rest =
    write_prm("rest.prm", replace(replace(good, "set End time = 20", "set End time = 40"), "set Quiet = true",
                                  "set Quiet = true\n  set Restart from = " + dir() + "half/checkpoint.bin"));
  const Result r = run("run " + rest + " --output " + dir() + "rest");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto key = summary_line;
  for (const char *name : {"collisions", "events", "simulated_time", "granular_temperature", "pressure", "sonine_a2",
                           "energy_injected", "energy_dissipated"})
    EXPECT_EQ(key("full", name), key("rest", name)) << name;
  // the statistics file, written as the run goes, of the continued run is the uninterrupted run's
  // (its lines up to the checkpoint come from the file beside it), but for the wall-clock columns
  const auto statistics = [](const std::string &run_dir) {
    std::ifstream in(dir() + run_dir + "/statistics.txt");
    std::vector<std::string> rows;
    std::string line;
    int columns = 0;
    while (std::getline(in, line))
      {
        if (line.rfind("# ", 0) == 0)
          {
            ++columns;
            continue;
          }
        std::istringstream fields(line);
        std::string field, kept;
        for (int c = 0; c < columns - 2 && fields >> field; ++c)
          kept += field + " ";
        EXPECT_EQ(std::count(line.begin(), line.end(), ' '), columns - 1) << run_dir << ": " << line;
        rows.push_back(kept);
      }
    EXPECT_EQ(columns, 17) << run_dir;
    return rows;
  };
  const auto full_rows = statistics("full"), rest_rows = statistics("rest");
  EXPECT_EQ(full_rows.size(), 40u); // one line per unit sample window to t = 40
  EXPECT_EQ(full_rows, rest_rows);
  // parameters.prm names the directory the run wrote (--output), so that it repeats the run there
  std::ifstream parameters(dir() + "rest/parameters.prm");
  std::stringstream text;
  text << parameters.rdbuf();
  EXPECT_NE(text.str().find("set Output directory = " + dir() + "rest"), std::string::npos);
  // a checkpoint whose bytes are not the ones written (one byte altered, the end cut off) is refused
  // with one line before any of it is read, as bad input (exit code 2)
  {
    std::ifstream in(dir() + "half/checkpoint.bin", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 1000u);
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x10;
    const std::pair<const char *, std::string> corrupt[] = {{"flipped", flipped},
                                                            {"truncated", bytes.substr(0, bytes.size() - 100)},
                                                            {"appended", bytes + std::string(700, 'x')},
                                                            {"empty", ""}};
    for (const auto &[name, content] : corrupt)
      {
        const std::string path = dir() + name + "_checkpoint.bin";
        std::ofstream(path, std::ios::binary) << content;
        const Result c = run("run " +
                             write_prm(std::string(name) + ".prm",
                                       replace(replace(good, "set End time = 20", "set End time = 40"),
                                               "set Quiet = true", "set Quiet = true\n  set Restart from = " + path)) +
                             " --output " + dir() + name);
        EXPECT_EQ(c.exit_code, 2) << name << ": " << c.stderr_text;
        EXPECT_NE(c.stderr_text.find("is corrupt"), std::string::npos) << name << ": " << c.stderr_text;
        EXPECT_NE(c.stderr_text.find("entry 'Run/Restart from'"), std::string::npos) << name << ": " << c.stderr_text;
        EXPECT_EQ(std::count(c.stderr_text.begin(), c.stderr_text.end(), '\n'), 1) << name << ": " << c.stderr_text;
      }
    // a directory given as the checkpoint is named as such
    const Result d = run("run " +
                         write_prm("dir_restart.prm", replace(replace(good, "set End time = 20", "set End time = 40"),
                                                              "set Quiet = true",
                                                              "set Quiet = true\n  set Restart from = " + dir() + "half")) +
                         " --output " + dir() + "dir_restart");
    EXPECT_EQ(d.exit_code, 2);
    EXPECT_NE(d.stderr_text.find("is a directory"), std::string::npos) << d.stderr_text;
  }
  // a continued run must end later than its checkpoint (t = 20 here): an earlier end is bad input
  expect_refused("rest_too_short.prm",
                 replace(replace(good, "set End time = 20", "set End time = 10"), "set Quiet = true",
                         "set Quiet = true\n  set Restart from = " + dir() + "half/checkpoint.bin"),
                 "Run/Restart from");
}

// The same with the TC model at work (a dense, strongly inelastic driven gas, t_c = 0.05, near a
// mean free time): the times of the particles' last collisions must come back from the checkpoint,
// or the continued run treats other collisions as elastic and parts from the uninterrupted one.
TEST_F(CliTest, RestartWithTheTcModelMatchesUninterruptedRun)
{
  const std::string tc =
    replace(replace(replace(good, "set Packing fraction = 0.1", "set Packing fraction = 0.3"), "set Restitution = 0.9",
                    "set Restitution = 0.5\n  set Collapse time = 0.05"),
            "set Quiet = true", "set Quiet = true\n  set Keep checkpoint = true") +
    // the seed's statistics with the local tails ride in the checkpoint too
    "subsection Statistics\n  set Cluster cells = 2\n  set Local tails from = 20\nend\n";
  const std::string full = write_prm("tc_full.prm", replace(tc, "set End time = 20", "set End time = 40"));
  ASSERT_EQ(run("run " + full + " --output " + dir() + "tc_full").exit_code, 0);
  ASSERT_EQ(run("run " + write_prm("tc_half.prm", tc) + " --output " + dir() + "tc_half").exit_code, 0);
  const std::string rest =
    write_prm("tc_rest.prm", replace(replace(tc, "set End time = 20", "set End time = 40"), "set Quiet = true",
                                     "set Quiet = true\n  set Restart from = " + dir() + "tc_half/checkpoint.bin"));
  const Result r = run("run " + rest + " --output " + dir() + "tc_rest");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  for (const char *name : {"collisions", "events", "granular_temperature", "pressure", "energy_dissipated", "beta",
                           "tail_exponent", "tail_exponent_local", "tail_exponent_local_null", "tail_local_fraction"})
    EXPECT_EQ(summary_line("tc_full", name), summary_line("tc_rest", name)) << name;
  EXPECT_EQ(summary_line("tc_full", "tail_exponent_local").find("null"), std::string::npos);
}

// A dilute gas (200 disks at packing 1e-6): placing it costs memory in proportion to N, not to the
// box, so the run fits into 1 GB of address space (its placement grid of diameter-sized cells once
// took 3.8 GB and ended in std::bad_alloc under this limit).
TEST_F(CliTest, DiluteGasPlacementFitsInMemory)
{
  const std::string dilute = write_prm(
    "dilute.prm", replace(replace(replace(good, "set Packing fraction = 0.1", "set Packing fraction = 1e-6"),
                                  "set Restitution = 0.9", "set Restitution = 0.9\n  set Melting collisions per particle = 0"),
                          "set End time = 20", "set End time = 8"));
  const Result r = run("run " + dilute + " --output " + dir() + "dilute", "ulimit -v 1000000; ");
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
}

// SIGTERM (what a batch scheduler sends) two seconds into a run that would last for hours: the run
// ends at the end of its sampling window, writes its checkpoint, output.h5 and summary.json
// ("interrupted": true) and exits with 128 + 15; continued from that checkpoint to a later end time
// it matches a run that went there uninterrupted, key by key. (The two seconds are when the signal
// is sent, not an assertion on any run time.)
TEST_F(CliTest, SigtermEndsTheRunWithItsOutputsAndItContinuesExactly)
{
  const std::string endless = write_prm("endless.prm", replace(good, "set End time = 20", "set End time = 1e7"));
  const Result r = run("run " + endless + " --output " + dir() + "stopped", "timeout --foreground --preserve-status -s TERM 2 ");
  ASSERT_EQ(r.exit_code, 128 + 15) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("Restart from"), std::string::npos) << r.stderr_text;
  EXPECT_NE(summary_line("stopped", "interrupted").find("true"), std::string::npos);
  for (const char *file : {"checkpoint.bin", "output.h5", "parameters.prm"})
    EXPECT_TRUE(std::ifstream(dir() + "stopped/" + file).good()) << file;
  const std::string line = summary_line("stopped", "simulated_time");
  ASSERT_EQ(line.find("missing"), std::string::npos);
  const double stopped_at = std::stod(line.substr(line.find(':') + 1));
  ASSERT_GT(stopped_at, 0.0);
  // on, to ten sample intervals later, from the checkpoint and without the interruption
  const std::string end = "set End time = " + std::to_string(stopped_at + 10);
  const std::string rest = write_prm(
    "rest_after_signal.prm", replace(replace(good, "set End time = 20", end), "set Quiet = true",
                                     "set Quiet = true\n  set Restart from = " + dir() + "stopped/checkpoint.bin"));
  const Result continued = run("run " + rest + " --output " + dir() + "continued");
  ASSERT_EQ(continued.exit_code, 0) << continued.stderr_text;
  EXPECT_NE(summary_line("continued", "interrupted").find("false"), std::string::npos);
  const std::string straight = write_prm("straight.prm", replace(good, "set End time = 20", end));
  ASSERT_EQ(run("run " + straight + " --output " + dir() + "straight").exit_code, 0);
  for (const char *name : {"collisions", "events", "simulated_time", "granular_temperature", "pressure", "sonine_a2",
                           "energy_injected", "energy_dissipated"})
    EXPECT_EQ(summary_line("straight", name), summary_line("continued", name)) << name;
}

// kill -9 (which no program can catch) at three moments of a run that writes a checkpoint every
// 0.05 s of wall time: what is on disk is each time a whole checkpoint (a restart reads it: the
// write goes to a temporary file renamed into place), it lies within the run (at most a checkpoint
// interval lost), and the run continued from the last one repeats the uninterrupted run exactly.
// (The kill times only decide how far the run got; nothing asserts a run time.)
TEST_F(CliTest, KillNineLeavesAWholeCheckpointAndItContinuesExactly)
{
  const std::string endless =
    write_prm("killed.prm", replace(replace(good, "set End time = 20", "set End time = 1e7"), "set Quiet = true",
                                    "set Quiet = true\n  set Checkpoint interval = 0.05"));
  const std::string checkpoint = dir() + "killed/checkpoint.bin";
  double at = 0.0;
  for (const char *after : {"1.5", "2.1", "2.6"})
    {
      std::remove(checkpoint.c_str());
      const Result r = run("run " + endless + " --output " + dir() + "killed", std::string("timeout -s KILL ") + after + " ");
      ASSERT_EQ(r.exit_code, 128 + 9) << after << ": " << r.stderr_text;
      EXPECT_FALSE(std::ifstream(dir() + "killed/summary.json").good()) << "the killed run did not finish";
      // what it had sampled is on disk as it went: lines of the statistics file (flushed each second)
      std::ifstream lines(dir() + "killed/statistics.txt");
      std::string line;
      int samples = 0;
      while (std::getline(lines, line))
        samples += line.rfind('#', 0) != 0;
      EXPECT_GT(samples, 0) << after;
      // the checkpoint is whole (its checksum holds, its state loads) and says its time: a restart
      // asked to end before it is refused with the checkpoint's time in the message
      const Result probe = run("run " +
                               write_prm("probe.prm", replace(replace(good, "set End time = 20", "set End time = 6"),
                                                              "set Quiet = true",
                                                              "set Quiet = true\n  set Restart from = " + checkpoint)) +
                               " --output " + dir() + "probe");
      ASSERT_EQ(probe.exit_code, 2) << probe.stderr_text;
      const auto t = probe.stderr_text.find("is at t = ");
      ASSERT_NE(t, std::string::npos) << after << ": " << probe.stderr_text;
      at = std::stod(probe.stderr_text.substr(t + 10));
      std::printf("[ measured ] killed after %s s: the checkpoint on disk is at t = %g\n", after, at);
      EXPECT_GT(at, 0.0) << after;
    }
  const std::string end = "set End time = " + std::to_string(at + 10);
  const Result continued = run("run " +
                               write_prm("after_kill.prm", replace(replace(good, "set End time = 20", end),
                                                                   "set Quiet = true",
                                                                   "set Quiet = true\n  set Restart from = " + checkpoint)) +
                               " --output " + dir() + "after_kill");
  ASSERT_EQ(continued.exit_code, 0) << continued.stderr_text;
  ASSERT_EQ(run("run " + write_prm("unkilled.prm", replace(good, "set End time = 20", end)) + " --output " + dir() +
                "unkilled")
              .exit_code,
            0);
  for (const char *name : {"collisions", "events", "simulated_time", "granular_temperature", "pressure", "sonine_a2",
                           "energy_injected", "energy_dissipated"})
    EXPECT_EQ(summary_line("unkilled", name), summary_line("after_kill", name)) << name;
}

// Two runs into one output directory would leave a mix of both (the summary of one, the parameters
// of the other): while one runs, a second is refused with one line and exit code 2, and once the
// first has ended (by kill -9 here, which runs no clean-up) the directory is free again.
TEST_F(CliTest, TwoRunsCannotShareAnOutputDirectory)
{
  const std::string out = dir() + "busy";
  const std::string endless = write_prm("busy.prm", replace(good, "set End time = 20", "set End time = 1e7"));
  const std::string first = "timeout -s KILL 4 " + std::string(GRANSCALE_BINARY) + " run " + endless + " --output " +
                            out + " >/dev/null 2>&1 & while [ ! -e " + out + "/parameters.prm ]; do sleep 0.05; done; ";
  const Result second = run("run " + write_prm("second.prm", good) + " --output " + out, first);
  EXPECT_EQ(second.exit_code, 2) << second.stderr_text;
  EXPECT_NE(second.stderr_text.find("is in use by another granscale run"), std::string::npos) << second.stderr_text;
  EXPECT_EQ(std::count(second.stderr_text.begin(), second.stderr_text.end(), '\n'), 1) << second.stderr_text;
  EXPECT_FALSE(std::ifstream(out + "/summary.json").good());
  const Result after = run("run " + write_prm("after.prm", good) + " --output " + out,
                           "while ! flock -n " + out + "/.granscale.lock true; do sleep 0.1; done; ");
  EXPECT_EQ(after.exit_code, 0) << after.stderr_text;
  EXPECT_TRUE(std::ifstream(out + "/summary.json").good());
}

namespace
{
  /// The number of `run_dir`/summary.json's entry `name` (NaN if missing).
  double summary_number(const std::string &run_dir, const std::string &name)
  {
    const std::string line = summary_line(run_dir, name);
    const auto colon = line.find(':');
    if (line.rfind("missing", 0) == 0 || colon == std::string::npos)
      return std::nan("");
    return std::stod(line.substr(colon + 1));
  }
} // namespace

// The periodic box (2D Navier-Stokes, p4est and PETSc): the shipped file runs, measures the shear mode's
// growth within 1 % of the dispersion relation and writes its VTU series; on two MPI ranks it gives the
// same rate; bad input names the entry.
TEST_F(CliTest, PeriodicBoxRunsOnOneAndTwoRanksAndChecksItsInput)
{
  const std::string prm = std::string(GRANSCALE_SOURCE_DIR) + "/continuum/prm/periodic_box_2d.prm";
  const Result one = run("run " + prm + " --output " + dir() + "box1");
  ASSERT_EQ(one.exit_code, 0) << one.stderr_text;
  EXPECT_NE(summary_line("box1", "completed").find("true"), std::string::npos);
  EXPECT_LT(std::abs(summary_number("box1", "rate_relative_difference")), 0.01);
  EXPECT_LT(summary_number("box1", "mass_drift"), 1e-8);
  for (const char *file : {"/output.h5", "/fields/fields.pvd", "/fields/fields_0000.pvtu", "/parameters.prm"})
    EXPECT_TRUE(std::ifstream(dir() + "box1" + file).good()) << file;
  const Result two = run("run " + prm + " --output " + dir() + "box2",
                         "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 ");
  ASSERT_EQ(two.exit_code, 0) << two.stderr_text;
  EXPECT_EQ(summary_number("box2", "ranks"), 2.0);
  EXPECT_NEAR(summary_number("box2", "measured_rate"), summary_number("box1", "measured_rate"),
              1e-6 * std::abs(summary_number("box1", "measured_rate")));
  // one line of stdout, from rank 0
  EXPECT_EQ(std::count(two.stdout_text.begin(), two.stdout_text.end(), '\n'), 1) << two.stdout_text;

  const std::string base = "set Scene = periodic_box\n";
  expect_refused("box_lengths.prm", base + "subsection Box\n  set Lengths = 10, 10, 10\nend\n", "Box/Lengths");
  expect_refused("box_cells.prm", base + "subsection Box\n  set Cells = 4, 4, 4\nend\n", "Box/Cells");
  expect_refused("box_sonine3d.prm",
                 base + "set Dimension = 3\nsubsection Box\n  set Lengths = 10, 10, 10\n  set Cells = 2, 2, 2\nend\n"
                        "subsection Closure\n  set Kind = sonine\nend\n",
                 "Closure/Kind");
  expect_refused("box_dense.prm", base + "subsection State\n  set Packing fraction = 1\nend\n",
                 "State/Packing fraction");
  expect_refused("box_outputs.prm", base + "subsection Run\n  set Output interval = 1e-9\nend\n",
                 "Run/Output interval");
  // at k = 2 pi 4 / 60 the longitudinal modes are a sound pair: no real mode to seed
  const Result sound = run("run " +
                           write_prm("box_sound.prm", base + "subsection Perturbation\n  set Kind = longitudinal_mode\n"
                                                             "  set Mode = 4\nend\n") +
                           " --output " + dir() + "box_sound");
  EXPECT_EQ(sound.exit_code, 2) << sound.stderr_text;
  EXPECT_NE(sound.stderr_text.find("sound pair"), std::string::npos) << sound.stderr_text;
}

// The bed as a 2D Navier-Stokes problem (the shipped file on a small mesh and a short run): it runs on
// one and on two ranks alike, conserves mass, keeps its energy balance, and its floor input and
// laterally averaged profiles stay near the 1D solution it started from; bad input is refused.
TEST_F(CliTest, BedNavierStokesRunsOnOneAndTwoRanksAndChecksItsInput)
{
  std::ifstream shipped(std::string(GRANSCALE_SOURCE_DIR) + "/continuum/prm/vibrated_bed_navier_stokes.prm");
  const std::string text((std::istreambuf_iterator<char>(shipped)), std::istreambuf_iterator<char>());
  std::string small = replace(text, "set Width = 50", "set Width = 20");
  small = replace(small, "set Cells = 16, 32", "set Cells = 4, 24");
  small = replace(small, "set End time = 4000", "set End time = 200");
  const std::string prm = write_prm("bed_ns.prm", small);
  const Result one = run("run " + prm + " --output " + dir() + "bed_ns1");
  ASSERT_EQ(one.exit_code, 0) << one.stderr_text;
  EXPECT_NE(summary_line("bed_ns1", "completed").find("true"), std::string::npos);
  EXPECT_LT(summary_number("bed_ns1", "mass_drift"), 1e-7);
  EXPECT_LT(summary_number("bed_ns1", "energy_balance"), 1e-5);
  EXPECT_NEAR(summary_number("bed_ns1", "floor_input_per_width"),
              summary_number("bed_ns1", "steady_1d_floor_input_per_width"),
              0.02 * summary_number("bed_ns1", "steady_1d_floor_input_per_width"));
  EXPECT_LT(summary_number("bed_ns1", "profile_rms_relative_difference_T"), 0.05);
  for (const char *file : {"/output.h5", "/fields/fields.pvd", "/checkpoint/checkpoint.json", "/parameters.prm"})
    EXPECT_TRUE(std::ifstream(dir() + "bed_ns1" + file).good()) << file;
  const Result two = run("run " + prm + " --output " + dir() + "bed_ns2",
                         "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 ");
  ASSERT_EQ(two.exit_code, 0) << two.stderr_text;
  EXPECT_EQ(summary_number("bed_ns2", "ranks"), 2.0);
  for (const char *key : {"floor_input_per_width", "final_flow_kinetic_ratio", "profile_rms_relative_difference_n"})
    EXPECT_NEAR(summary_number("bed_ns2", key), summary_number("bed_ns1", key),
                1e-4 * std::abs(summary_number("bed_ns1", key)))
      << key;

  const std::string base = "set Scene = vibrated_bed_navier_stokes\n";
  expect_refused("bed_ns_cells.prm", base + "subsection Box\n  set Cells = 4, 4, 4\nend\n", "entry named Cells");
  expect_refused("bed_ns_width.prm", base + "subsection Box\n  set Width = 0\nend\n", "Box/Width");
  expect_refused("bed_ns_start.prm", base + "subsection Initial state\n  set Kind = sideways\nend\n",
                 "steady_1d|isothermal");
  expect_refused("bed_ns_dense.prm", base + "subsection Bed\n  set Mass per width = 100\nend\n",
                 "Bed/Mass per width");
  expect_refused("bed_ns_steady.prm", base + "subsection Run\n  set Steady tolerance = 0\nend\n",
                 "Run/Steady tolerance");
  expect_refused("bed_ns_profile.prm", base + "subsection Profile 1D\n  subsection Numerics\n    set Cells = 1\n  end\nend\n",
                 "entry named Cells");
}

// A continuum run started from a particle snapshot (400 disks, r = 0.9, nu = 0.1, below the critical
// size) and compared with the later snapshots: at the start the two agree to the interpolation onto the
// mesh (rms below 1 %), later they part; the wider kernel parts later (velocity: measured after 4 time
// units at w = 4, 16 at w = 8). A snapshot of another restitution, a wrong box and a missing snapshot
// are refused naming the entry.
TEST_F(CliTest, PeriodicBoxPairedWithParticlesPartsLaterAtWiderKernels)
{
  const std::string particles = R"(set Scene = homogeneous_cooling
subsection Particles
  set Number of particles = 400
  set Packing fraction = 0.1
  set Restitution = 0.9
end
subsection Run
  set End time = 40
  set Transient = 0
  set Snapshot interval = 4
  set Quiet = true
end
)";
  ASSERT_EQ(run("run " + write_prm("pair_particles.prm", particles) + " --output " + dir() + "pair_p").exit_code, 0);
  const std::string line = summary_line("pair_p", "box_length");
  std::string L = line.substr(line.find(':') + 1);
  L = L.substr(L.find_first_not_of(' '));
  if (!L.empty() && L.back() == ',')
    L.pop_back();
  auto box = [&](const std::string &width, const std::string &restitution, const std::string &length,
                 const std::string &snapshot) {
    return "set Scene = periodic_box\nsubsection Closure\n  set Kind = sonine\n  set Restitution = " + restitution +
           "\nend\nsubsection Perturbation\n  set Kind = particles\n  set Snapshot = " + snapshot +
           "\n  set Width = " + width + "\nend\nsubsection Box\n  set Lengths = " + length + ", " + length +
           "\n  set Cells = 16, 16\nend\nsubsection Run\n  set End time = 32\n  set Output interval = 4\n"
           "  set Write fields = false\nend\n";
  };
  const std::string snapshot = dir() + "pair_p/snapshot_000001.h5";
  double parting[2];
  int i = 0;
  for (const char *w : {"4", "8"})
    {
      const std::string name = std::string("pair_w") + w;
      const Result r = run("run " + write_prm(name + ".prm", box(w, "0.9", L, snapshot)) + " --output " + dir() + name);
      ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
      EXPECT_EQ(summary_number(name, "pairing_compared_times"), 9.0);
      for (const char *field : {"density", "velocity", "temperature"})
        {
          const double first = summary_number(name, std::string("pairing_initial_rms_") + field),
                       last = summary_number(name, std::string("pairing_final_rms_") + field);
          EXPECT_LT(first, 0.01) << name << " " << field;
          EXPECT_GT(last, 3 * first) << name << " " << field;
        }
      parting[i++] = summary_number(name, "parting_time_velocity");
    }
  EXPECT_GT(parting[1], parting[0]);
  expect_refused("pair_r2.prm", box("4", "0.8", L, snapshot), "Closure/Restitution");
  expect_refused("pair_box.prm", box("4", "0.9", "50", snapshot), "Box/Lengths");
  expect_refused("pair_none.prm", box("4", "0.9", L, dir() + "nowhere.h5"), "Perturbation/Snapshot");
}

namespace
{
  /// The seed's bed of 200 disks on its vibrating floor (width 25, height 60, r = r_w = 0.9, A = 0.1,
  /// w = 20) at gravity `acceleration`, with `run` as the entries of its Run section (quiet).
  std::string seed_bed_of_200_disks(const std::string &acceleration, const std::string &run)
  {
    return "set Scene = vibrated_bed\nset Dimension = 2\nsubsection Particles\n  set Number of particles = 200\n"
           "  set Restitution = 0.9\nend\nsubsection Box\n  set Width = 25\n  set Height = 60\nend\n"
           "subsection Gravity\n  set Acceleration = " + acceleration + "\nend\nsubsection Floor\n"
           "  set Kind = vibrating\n  set Amplitude = 0.1\n  set Frequency = 20\n  set Restitution = 0.9\nend\n"
           "subsection Run\n" + run + "  set Quiet = true\nend\n";
  }
} // namespace

// The 2D bed started from a walled particle bed's fields (Initial state/Kind = particles, the mean over
// a window of 5 snapshots at w = 4): at the start the two agree in the hydrodynamic band to the mesh's
// representation of the fields (measured 0.3-0.4 %), and so do their rolls; within 20 time units the
// temperature parts (the closure's bed is 30 % off in T, docs/validation.md), the density rms grows.
// A snapshot or a run that does not fit the bed is refused, naming the entry.
TEST_F(CliTest, BedPairedWithParticlesStartsFromTheirFieldsAndPartsInTime)
{
  const std::string particles = seed_bed_of_200_disks("0.1", "  set End time = 340\n  set Transient = 300\n"
                                                              "  set Snapshot interval = 2\n");
  ASSERT_EQ(run("run " + write_prm("bedpair_particles.prm", particles) + " --output " + dir() + "bedpair_p").exit_code, 0);
  const std::string snapshot = dir() + "bedpair_p/snapshot_000150.h5";
  auto bed = [&](const std::string &change_from, const std::string &change_to) {
    const std::string text = "set Scene = vibrated_bed_navier_stokes\nsubsection Closure\n  set Kind = sonine\n"
                             "  set Restitution = 0.9\nend\nsubsection Bed\n  set Height = 60\n  set Mass per width = 8\n"
                             "  set Acceleration = 0.1\nend\nsubsection Floor\n  set Kind = vibrating\n  set Amplitude = 0.1\n"
                             "  set Frequency = 20\n  set Restitution = 0.9\nend\nsubsection Lid\n  set Kind = flat\n"
                             "  set Restitution = 0.9\nend\nsubsection Box\n  set Width = 25\n  set Cells = 8, 32\nend\n"
                             "subsection Initial state\n  set Kind = particles\n  set Snapshot = " + snapshot +
                             "\n  set Width = 4\n  set Averaging window = 8\nend\nsubsection Run\n  set End time = 20\n"
                             "  set Output interval = 2\n  set Write fields = false\nend\n";
    return change_from.empty() ? text : replace(text, change_from, change_to);
  };
  const Result r = run("run " + write_prm("bedpair.prm", bed("", "")) + " --output " + dir() + "bedpair");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_EQ(summary_number("bedpair", "pairing_compared_times"), 11.0);
  EXPECT_EQ(summary_number("bedpair", "pairing_window_snapshots"), 5.0);
  for (const char *field : {"density", "velocity", "temperature"})
    {
      const double first = summary_number("bedpair", std::string("pairing_initial_rms_") + field + "_hydrodynamic");
      EXPECT_LT(first, 0.02) << field;
      EXPECT_GT(summary_number("bedpair", std::string("pairing_final_rms_") + field + "_hydrodynamic"), 3 * first)
        << field;
    }
  EXPECT_NEAR(summary_number("bedpair", "pairing_initial_roll_amplitude_continuum") /
                summary_number("bedpair", "pairing_initial_roll_amplitude_particles"),
              1.0, 0.05);
  const double parted = summary_number("bedpair", "parting_time_temperature");
  EXPECT_GT(parted, 0.0);
  EXPECT_LE(parted, 20.0);
  // one snapshot at w = 2: its dilute top (a particle or none per cell) is no start for a continuum;
  // above the particles' kinetic band's edge the start is the continuum's own 1D profile scaled to the
  // row below (with the raw fields this run ran away at t = 1e-4, with an isothermal hydrostatic top
  // at t = 4e-7)
  const std::string one = bed("set Averaging window = 8", "set Averaging window = 0");
  const Result single = run("run " + write_prm("bedpair_one.prm", replace(replace(one, "set Width = 4", "set Width = 2"),
                                                                        "set End time = 20", "set End time = 4")) +
                            " --output " + dir() + "bedpair_one");
  ASSERT_EQ(single.exit_code, 0) << single.stderr_text;
  EXPECT_EQ(summary_number("bedpair_one", "pairing_window_snapshots"), 1.0);
  EXPECT_GT(summary_number("bedpair_one", "pairing_extended_rows"), 10.0);
  EXPECT_NE(summary_line("bedpair_one", "pairing_extension").find("steady_1d"), std::string::npos);
  EXPECT_LT(summary_number("bedpair_one", "pairing_initial_rms_density_hydrodynamic"), 0.02);
  expect_refused("bedpair_width.prm", bed("set Width = 25", "set Width = 30"), "Box/Width");
  expect_refused("bedpair_mass.prm", bed("set Mass per width = 8", "set Mass per width = 9"), "Bed/Mass per width");
  expect_refused("bedpair_r.prm", bed("  set Restitution = 0.9\nend\nsubsection Bed", "  set Restitution = 0.8\nend\nsubsection Bed"),
                 "Closure/Restitution");
  expect_refused("bedpair_g.prm", bed("set Acceleration = 0.1", "set Acceleration = 0.2"), "Bed/Acceleration");
  expect_refused("bedpair_grid.prm", bed("set Output interval = 2", "set Output interval = 2\n  set Field grid cells = 4, 4"),
                 "Run/Field grid cells");
  expect_refused("bedpair_none.prm", bed(snapshot, dir() + "nowhere.h5"), "Initial state/Snapshot");
  const std::string periodic = R"(set Scene = homogeneous_cooling
subsection Particles
  set Number of particles = 100
  set Restitution = 0.9
end
subsection Run
  set End time = 1
  set Transient = 0
  set Snapshot interval = 1
  set Quiet = true
end
)";
  ASSERT_EQ(run("run " + write_prm("bedpair_periodic.prm", periodic) + " --output " + dir() + "bedpair_periodic").exit_code, 0);
  expect_refused("bedpair_periodic_snapshot.prm", bed(snapshot, dir() + "bedpair_periodic/snapshot_000000.h5"),
                 "Initial state/Snapshot");
}

// The work watchdog: a bed at g = 1 packs into a layer far denser than its box's mean density, so
// the estimate it is admitted with (Enskog at the mean density, the floor's (A w)^2: 2.3e11 events up
// to t = 2e9) is 9 times short of what it does (measured 1.07e3 collisions per time unit, 2.1e12 up
// to the end). The first window's rate projects beyond the 1e12 that can be simulated: the run
// stops at its end with its outputs and checkpoint, summary.json says why ("stopped"), exit 1, and
// the checkpoint continues the run to a reachable end time. A run that stays within its estimate
// (the same bed to t = 1200) is not stopped.
TEST_F(CliTest, TheWorkWatchdogStopsARunWhoseRateOutgrowsItsEstimate)
{
  const std::string bed =
    seed_bed_of_200_disks("1", "  set End time = 2e9\n  set Transient = 0\n  set Sample interval = 400\n");
  const Result r = run("run " + write_prm("watched.prm", bed) + " --output " + dir() + "watched", "timeout -s KILL 60 ");
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("the work watchdog: at t = 400 the gas did "), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("beyond the 1e+12 that can be simulated"), std::string::npos) << r.stderr_text;
  EXPECT_NE(summary_line("watched", "stopped").find("the work watchdog"), std::string::npos);
  EXPECT_NE(summary_line("watched", "interrupted").find("false"), std::string::npos);
  EXPECT_EQ(summary_number("watched", "simulated_time"), 400.0);
  ASSERT_TRUE(std::ifstream(dir() + "watched/checkpoint.bin").good());
  const std::string more = replace(bed, "set End time = 2e9", "set End time = 1200\n  set Restart from = " + dir() +
                                                                 "watched/checkpoint.bin");
  const Result continued = run("run " + write_prm("continued.prm", more) + " --output " + dir() + "continued");
  ASSERT_EQ(continued.exit_code, 0) << continued.stderr_text;
  EXPECT_EQ(summary_number("continued", "simulated_time"), 1200.0);
  EXPECT_EQ(summary_line("continued", "stopped"), "missing stopped");
}

// Disks at packing 0.4 and r = 0.3 without the TC model collapse inelastically: their collisions pile
// up at one instant and the window never ends (the run used to spin there for ever, deaf to SIGTERM,
// which is read between windows). The loop looks between pieces of 2^22 collisions: a window whose
// clock stood still over a piece is a collapse, one line and exit code 1 (measured: at t = 15.2,
// 1.6 s). A signal inside a long window that is not collapsing stops the run at the next piece with
// 128 + 15, no checkpoint of the cut window.
TEST_F(CliTest, AnInelasticCollapseOrASignalInsideAWindowEndsTheRun)
{
  const std::string collapse = R"(set Scene = homogeneous_cooling
subsection Particles
  set Number of particles = 400
  set Packing fraction = 0.4
  set Restitution = 0.3
  set Collapse time = 0
end
subsection Run
  set End time = 1000
  set Transient = 0
  set Quiet = true
end
)";
  const Result r = run("run " + write_prm("collapse.prm", collapse) + " --output " + dir() + "collapse",
                       "timeout -s KILL 120 ");
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("inelastic collapse at t = "), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("Particles/Collapse time"), std::string::npos) << r.stderr_text;
  // one window of 1e6 time units (about 4e9 collisions), SIGTERM after 1 s
  const std::string long_window = R"(set Scene = homogeneous_cooling
subsection Particles
  set Number of particles = 2000
  set Packing fraction = 0.2
  set Restitution = 1
end
subsection Run
  set End time = 1000000
  set Transient = 0
  set Sample interval = 1000000
  set Quiet = true
end
)";
  const Result s = run("run " + write_prm("long_window.prm", long_window) + " --output " + dir() + "long_window",
                       "timeout -s KILL 120 timeout --foreground --preserve-status -s TERM 1 ");
  EXPECT_EQ(s.exit_code, 128 + 15) << s.stderr_text;
  EXPECT_NE(s.stderr_text.find("inside a sampling window"), std::string::npos) << s.stderr_text;
}

// SIGTERM stops a periodic-box run at its next output with its checkpoint and summary written (exit code
// 143); Run/Restart from continues it to the end of the run straight there, to the tolerance.
TEST_F(CliTest, SigtermStopsThePeriodicBoxAndItsCheckpointContinuesIt)
{
  const std::string base = std::string(GRANSCALE_SOURCE_DIR) + "/continuum/prm/periodic_box_2d.prm";
  std::ifstream in(base);
  std::stringstream text;
  text << in.rdbuf();
  const std::string shipped = text.str();
  const std::string endless = replace(replace(shipped, "set End time = 100", "set End time = 1e6"),
                                      "set Output interval = 5", "set Output interval = 2\n  set Write fields = false");
  const Result r = run("run " + write_prm("box_endless.prm", endless) + " --output " + dir() + "box_stopped",
                       "timeout --foreground --preserve-status -s TERM 3 ");
  ASSERT_EQ(r.exit_code, 128 + 15) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("Restart from"), std::string::npos) << r.stderr_text;
  EXPECT_NE(summary_line("box_stopped", "interrupted").find("true"), std::string::npos);
  const double stopped_at = summary_number("box_stopped", "final_time");
  ASSERT_GT(stopped_at, 0.0);
  const std::string end = "set End time = " + std::to_string(stopped_at + 10);
  const std::string rest = replace(replace(endless, "set End time = 1e6", end), "set Write fields = false",
                                   "set Write fields = false\n  set Restart from = " + dir() + "box_stopped/checkpoint");
  const Result continued = run("run " + write_prm("box_rest.prm", rest) + " --output " + dir() + "box_continued");
  ASSERT_EQ(continued.exit_code, 0) << continued.stderr_text;
  EXPECT_EQ(summary_number("box_continued", "start_time"), stopped_at);
  const Result straight = run("run " + write_prm("box_straight.prm", replace(endless, "set End time = 1e6", end)) +
                              " --output " + dir() + "box_straight");
  ASSERT_EQ(straight.exit_code, 0) << straight.stderr_text;
  EXPECT_NEAR(summary_number("box_continued", "final_mean_temperature") / summary_number("box_straight", "final_mean_temperature"),
              1.0, 1e-6);
  expect_refused("box_bad_restart.prm", replace(rest, "set Cells = 16, 4", "set Cells = 8, 4"), "another discretisation");
}

// The cooling scene predicts the critical box sizes of the linear stability analysis and warns when its
// box exceeds the shear mode's (4000 disks at nu = 0.05, r = 0.9: L = 251 against 126), not below it
// (nor with Run/Quiet, as in the studies that cross the critical size on purpose).
TEST_F(CliTest, CoolingSceneWarnsWhenItsBoxExceedsTheCriticalSize)
{
  const std::string base = R"(set Scene = homogeneous_cooling
subsection Particles
  set Number of particles = @N@
  set Packing fraction = 0.05
  set Restitution = 0.9
end
subsection Run
  set End time = 4
  set Transient = 1
end
)";
  const Result small = run("run " + write_prm("hcs_small.prm", replace(base, "@N@", "1000")) + " --output " + dir() + "hcs_small");
  ASSERT_EQ(small.exit_code, 0) << small.stderr_text;
  EXPECT_EQ(small.stderr_text.find("critical size"), std::string::npos) << small.stderr_text;
  EXPECT_NE(summary_line("hcs_small", "box_exceeds_critical_size").find("false"), std::string::npos);
  const Result large = run("run " + write_prm("hcs_large.prm", replace(base, "@N@", "4000")) + " --output " + dir() + "hcs_large");
  ASSERT_EQ(large.exit_code, 0) << large.stderr_text;
  EXPECT_NE(large.stderr_text.find("exceeds the critical size of the shear mode"), std::string::npos) << large.stderr_text;
  EXPECT_NE(summary_line("hcs_large", "box_exceeds_critical_size").find("true"), std::string::npos);
  EXPECT_NEAR(summary_number("hcs_large", "critical_box_size_shear"), 125.776, 0.01);
  const Result quiet = run("run " + write_prm("hcs_quiet.prm", replace(base, "@N@", "4000") + "subsection Run\n  set Quiet = true\nend\n") +
                           " --output " + dir() + "hcs_quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.stderr_text;
  EXPECT_EQ(quiet.stderr_text.find("critical size"), std::string::npos) << quiet.stderr_text;
}

// The continuum problems: every shipped .prm solves; bad values are input errors naming the entry;
// a state the model cannot hold is a run-time failure with a message, not a crash or NaN.
TEST_F(CliTest, ContinuumScenesRunAndCheckTheirInput)
{
  const std::string prm = std::string(GRANSCALE_SOURCE_DIR) + "/continuum/prm/";
  for (const char *name : {"homogeneous_0d", "vibrated_bed_1d", "vibrated_bed_1d_open", "inclined_channel_1d"})
    {
      const Result r = run("run " + prm + name + ".prm --output " + dir() + name);
      ASSERT_EQ(r.exit_code, 0) << name << ": " << r.stderr_text;
      EXPECT_NE(summary_line(name, "model").find("continuum"), std::string::npos) << name;
      std::ifstream parameters(dir() + name + "/parameters.prm");
      EXPECT_TRUE(parameters.good()) << name;
    }
  for (const char *name : {"vibrated_bed_1d", "vibrated_bed_1d_open", "inclined_channel_1d"})
    {
      EXPECT_NE(summary_line(name, "converged").find("true"), std::string::npos) << name;
      for (const char *key : {"newton_iterations", "final_residual", "dofs", "wall_seconds", "temperature_minimum"})
        EXPECT_EQ(summary_line(name, key).find("missing"), std::string::npos) << name << " " << key;
      std::ifstream h5(dir() + name + "/profiles.h5"), vtu(dir() + name + "/profiles.vtu");
      EXPECT_TRUE(h5.good() && vtu.good()) << name;
    }
  EXPECT_EQ(summary_line("inclined_channel_1d", "slip_velocity").find("missing"), std::string::npos);
  EXPECT_EQ(summary_line("homogeneous_0d", "steady_temperature").find("missing"), std::string::npos);

  const std::string bed = R"(set Scene = vibrated_bed_1d
subsection Bed
  set Mass per width = 8
end
subsection Numerics
  set Quiet = true
end
)";
  struct Bad
  {
    std::string from, to, entry;
  };
  const std::vector<Bad> bad = {
    {"set Mass per width = 8", "set Mass per width = 80", "Bed/Mass per width"},
    {"set Mass per width = 8", "set Mass per width = 8\n  set Inclination = 0", "Bed/Inclination"},
    {"subsection Bed", "subsection Floor\n  set Amplitude = 0\nend\nsubsection Bed", "Floor/Amplitude"},
    {"subsection Bed", "subsection Closure\n  set Kind = enskog\nend\nsubsection Bed", "Kind"},
    {"subsection Bed", "subsection Closure\n  set Restitution = 0\nend\nsubsection Bed", "Closure/Restitution"},
    {"subsection Bed", "subsection Floor\n  set Kind = sinusoidal\nend\nsubsection Bed", "Kind"},
    {"subsection Numerics", "subsection Numerics\n  set Element degree = 7", "Element degree"},
  };
  for (const Bad &b : bad)
    {
      const Result r = expect_refused("c_bad.prm", replace(bed, b.from, b.to), b.entry);
      EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
    }
  expect_refused("h_bad.prm", "set Scene = homogeneous_0d\nset Dimension = 3\nsubsection Closure\n  set Radial distribution = henderson\nend\n", "Closure/Radial distribution");
  // A floor too weak to hold a dense bed below close packing: the solver says so and exits with 1.
  const Result collapsed =
    run("run " +
        write_prm("c_weak.prm", replace(bed, "subsection Bed", "subsection Floor\n  set Amplitude = 0.005\nend\nsubsection "
                                                               "Closure\n  set Restitution = 0.5\nend\nsubsection Bed")) +
        " --output " + dir() + "c_weak");
  EXPECT_EQ(collapsed.exit_code, 1) << collapsed.stderr_text;
  EXPECT_NE(collapsed.stderr_text.find("did not converge"), std::string::npos) << collapsed.stderr_text;
  EXPECT_NE(summary_line("c_weak", "converged").find("false"), std::string::npos);
  // the channel on a flat floor: it needs r_t < 1 (a smooth floor takes up no shear)
  const std::string flat = "set Scene = inclined_channel_1d\nsubsection Floor\n  set Kind = flat\n"
                           "  set Tangential restitution = 0.5\nend\nsubsection Numerics\n  set Quiet = true\nend\n";
  ASSERT_EQ(run("run " + write_prm("c_flat.prm", flat) + " --output " + dir() + "c_flat").exit_code, 0);
  EXPECT_NE(summary_line("c_flat", "converged").find("true"), std::string::npos);
  expect_refused("c_smooth.prm", replace(flat, "= 0.5", "= 1"), "Floor/Tangential restitution");
}

// The layers of docs/design.md hold: no folder includes one above it, and deal.II stays in the
// continuum solvers and app/ (scripts/check_layers.sh, which prints each offending include).
TEST(Layers, NoFolderIncludesOneAboveItAndDealIiStaysInTheSolvers)
{
  const std::string source = GRANSCALE_SOURCE_DIR;
  const std::string cmd = "bash " + source + "/scripts/check_layers.sh " + source + " 2>&1";
  FILE *pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe))
    out += buffer.data();
  const int status = pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_EQ(out, "");
}
