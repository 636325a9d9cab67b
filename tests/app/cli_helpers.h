// Helpers of the command-line tests: run the granscale executable, capture
// its output and exit code, write scratch parameter files.
#pragma once

#include <gtest/gtest.h>

#include "tests/scratch.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#ifndef GRANSCALE_BINARY
#  error "GRANSCALE_BINARY must name the granscale executable"
#endif

namespace
{
  struct Result
  {
    int exit_code;
    std::string stderr_text, stdout_text;
  };

  /// A scratch directory of this process: ctest runs the tests of this file
  /// in parallel processes, which must not share files.
  std::string dir() { return granscale_test::scratch_root(); }

  /// Run `prefix` granscale `arguments` (prefix: e.g. an mpirun command line).
  Result run(const std::string &arguments, const std::string &prefix = "")
  {
    const std::string err = dir() + "stderr.txt";
    const std::string cmd = prefix + std::string(GRANSCALE_BINARY) + " " + arguments + " 2>" + err;
    Result r;
    FILE *pipe = popen(cmd.c_str(), "r");
    std::array<char, 4096> buffer;
    while (std::fgets(buffer.data(), buffer.size(), pipe))
      r.stdout_text += buffer.data();
    const int status = pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err);
    std::stringstream s;
    s << in.rdbuf();
    r.stderr_text = s.str();
    return r;
  }

  std::string write_prm(const std::string &name, const std::string &content)
  {
    const std::string path = dir() + name;
    std::ofstream(path) << content;
    return path;
  }

} // namespace
