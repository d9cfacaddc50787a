// Which allocator each freehoi command runs on (cli/allocator.hpp): the choice by command, the
// FREEHOI_ALLOCATOR override, and the binary running itself again with tcmalloc preloaded.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "cli/allocator.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

TEST(Allocator, LibtorchCommandsRunOnTcmallocTheRestOnGlibc) {
  EXPECT_EQ(allocator_for_command("train", nullptr), Allocator::kTcmalloc);
  EXPECT_EQ(allocator_for_command("generate", nullptr), Allocator::kTcmalloc);
  for (const char* command :
       {"build-dataset", "reconstruct", "construct", "split", "evaluate", "synth-hoi", "info", ""})
    EXPECT_EQ(allocator_for_command(command, nullptr), Allocator::kGlibc) << command;
  EXPECT_EQ(allocator_for_command("train", ""), Allocator::kTcmalloc);  // set but empty
  EXPECT_EQ(allocator_for_command("train", "glibc"), Allocator::kGlibc);
  EXPECT_EQ(allocator_for_command("build-dataset", "tcmalloc"), Allocator::kTcmalloc);
  try {
    allocator_for_command("train", "jemalloc");
    FAIL() << "an unknown allocator was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FREEHOI_ALLOCATOR is 'jemalloc'"), std::string::npos)
        << e.what();
  }
}

// `freehoi --version` says which allocator serves the process it runs in.
TEST(Allocator, TheBinaryRunsAgainOnTcmallocWhenAsked) {
  const std::string bin = test::freehoi_bin();
  std::string out;
  ASSERT_EQ(test::run_command("env -u FREEHOI_ALLOCATOR " + bin + " --version", &out), 0) << out;
  EXPECT_NE(out.find("allocator: glibc"), std::string::npos) << out;

  ASSERT_EQ(test::run_command("FREEHOI_ALLOCATOR=tcmalloc " + bin + " --version", &out), 0) << out;
#if FREEHOI_SANITIZED
  // No tcmalloc in a sanitizer build: a warning, and glibc (the sanitizer's allocator).
  EXPECT_NE(out.find("built without tcmalloc"), std::string::npos) << out;
  EXPECT_NE(out.find("allocator: glibc"), std::string::npos) << out;
#else
  EXPECT_NE(out.find("allocator: tcmalloc"), std::string::npos) << out;
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;
#endif

  EXPECT_EQ(test::run_command("FREEHOI_ALLOCATOR=jemalloc " + bin + " --version", &out), 2);
  EXPECT_NE(out.find("give glibc or tcmalloc"), std::string::npos) << out;
}

}  // namespace
}  // namespace freehoi
