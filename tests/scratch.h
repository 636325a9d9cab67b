// The scratch files of a test process, all under one directory of its own (the pid keeps the
// parallel ctest processes apart): removed when every test of the process passed, kept and named on
// stderr when one failed, so that a failure can be looked at and a passing suite leaves nothing.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>

namespace granscale_test
{
  /// Where this process's scratch directory is, with its trailing slash.
  inline std::string scratch_path() { return testing::TempDir() + "granscale_test_" + std::to_string(getpid()) + "/"; }

  /// This process's scratch directory (created if need be).
  inline std::string scratch_root()
  {
    const std::string root = scratch_path();
    std::filesystem::create_directories(root);
    return root;
  }

  class ScratchCleanup : public testing::Environment
  {
  public:
    void TearDown() override
    {
      const std::string root = scratch_path();
      if (!std::filesystem::exists(root))
        return;
      if (testing::UnitTest::GetInstance()->Passed())
        std::filesystem::remove_all(root);
      else
        std::cerr << "scratch files of the failed test kept in " << root << "\n";
    }
  };

  /// Registered once per executable, whichever of its files include this header.
  inline testing::Environment *const scratch_cleanup = testing::AddGlobalTestEnvironment(new ScratchCleanup);
} // namespace granscale_test
