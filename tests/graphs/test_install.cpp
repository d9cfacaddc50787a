// A user installs freehoi and runs it anywhere: `cmake --install` puts the binary in P/bin and
// its data in P/share/freehoi; the installed binary, started from an empty directory, finds
// them (no source tree, no data/ beside it) and runs `synth-clips`, `construct` and `demo`.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;

TEST(Install, InstalledBinaryRunsFromAnEmptyDirectory) {
  test::TempDir dir;
  const std::string prefix = dir / "prefix", work = dir / "work";
  std::string out;
  ASSERT_EQ(test::run_command("cmake --install " + test::build_dir() + " --prefix " + prefix, &out),
            0)
      << out;
  ASSERT_TRUE(fs::exists(prefix + "/bin/freehoi"));
  ASSERT_TRUE(fs::exists(prefix + "/bin/freehoi-touch"));  // train and generate run there
  ASSERT_TRUE(fs::exists(prefix + "/share/freehoi/action_groups.json"));
  ASSERT_TRUE(fs::exists(prefix + "/share/freehoi/open/hand/right.glb"));
  fs::create_directories(work);
  const std::string run = "cd " + work + " && env -u FREEHOI_DATA_DIR " + prefix + "/bin/freehoi ";
  ASSERT_EQ(test::run_command(run + "synth-clips --out clips --clips 2 --frames 24", &out), 0)
      << out;
  ASSERT_EQ(test::run_command(run + "construct clips --out constructed --no-progress", &out), 0)
      << out;
  EXPECT_NE(out.find("2 labelled clips"), std::string::npos) << out;
  // The demo takes ~15 min under AddressSanitizer (the release suite runs it; its code is
  // covered there by the import, HOI-demo and evaluate tests).
  if (!FREEHOI_SANITIZED) {
    ASSERT_EQ(test::run_command(run + "demo --no-progress", &out), 0) << out;
    EXPECT_NE(out.find("rendered 21 samples"), std::string::npos) << out;
    EXPECT_TRUE(fs::exists(work + "/out/demo-store-png/hand_parts.png"));
  }
  ASSERT_EQ(test::run_command(run + "generate --help", &out), 0) << out;  // in freehoi-touch
  EXPECT_NE(out.find("--tta-iterations"), std::string::npos) << out;
  // The shipped model by its name, from the installed share/freehoi/models (the generation
  // in the release suite only: under AddressSanitizer it adds 12 s, and the TouchDefault and
  // LibtorchProcess tests run generate's code there).
  ASSERT_TRUE(fs::exists(prefix + "/share/freehoi/models/touch-default/config.json"));
  ASSERT_EQ(test::run_command(run + "synth-objects --out objects --count 1 --no-progress", &out), 0)
      << out;
  if (!FREEHOI_SANITIZED) {
    ASSERT_EQ(
        test::run_command(run + "generate --model touch-default --objects objects --text 'lift "
                                "it with the palm' --no-tta --no-push-out --no-contact-closing "
                                "--out gen --no-progress",
                          &out),
        0)
        << out;
    EXPECT_NE(out.find("generate: 1 samples written (0 failed)"), std::string::npos) << out;
  }
  EXPECT_NE(test::run_command(run + "generate --model no-such-model --objects objects --text "
                                    "'lift it' --out gen2 --no-progress",
                              &out),
            0);
  EXPECT_NE(out.find("no such run directory, nor a model shipped as"), std::string::npos) << out;
  // The data came from the installed share/freehoi, not from the source tree.
  ASSERT_EQ(test::run_command(run + "data-dir", &out), 0) << out;
  EXPECT_EQ(out, fs::canonical(prefix).string() + "/share/freehoi\n");
}

}  // namespace
}  // namespace freehoi
