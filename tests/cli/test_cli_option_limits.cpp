// Option values and what is said (issue 37): integers beyond their range are refused, not
// wrapped (4294967300 is not 4); options a mode does not use are errors; a warning names
// the limit that held; a key whose save is refused prints no "keyed"; a save through a
// symlinked project writes its target and keeps the link.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "posemls/project/project.h"
#include "test_paths.h"

namespace fs = std::filesystem;

namespace posemls {
namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

const fs::path& waveProject() {
  static const auto path = test::sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls";
  return path;
}

TEST(CliOptionLimits, IntegersOutOfRangeAreRefusedNotWrapped) {
  const auto out = test::scratchDir("cli_option_limits") / "x.glb";
  const struct {
    const char* args;
    const char* expected;
  } cases[] = {
      {"--skin --influences 4294967300", "option --influences: 4294967300 is out of range (expected 4 to 8)"},
      {"--frame-step 4294967297", "option --frame-step: 4294967297 is out of range (expected 1 to 20000000)"},
      {"--frame-step 99999999999999999999999", "option --frame-step: 99999999999999999999999 is out of range"},
      {"--max-targets -1", "option --max-targets: -1 is out of range (expected 0 to 1000000)"},
      {"--frame-step 2.5", "option --frame-step: '2.5' is not an integer"},
      {"--skin --targets per-frame", "option --targets: not with --skin"},
      {"--skin --handles", "option --handles: not with --skin"},
  };
  for (const auto& c : cases) {
    const auto r = test::runCli("export " + quoted(waveProject()) + " -o " + quoted(out) + " " + c.args);
    EXPECT_EQ(r.exitCode, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  const auto figure = test::runCli("figure -o " + quoted(out.parent_path() / "f.obj") + " --resolution 4294967360");
  EXPECT_EQ(figure.exitCode, 2);
  EXPECT_NE(figure.output.find("4294967360 is out of range (expected 64 to 400)"), std::string::npos) << figure.output;
  const auto scale = test::runCli("key " + quoted(waveProject()) + " --handle upper_arm.L --frame 3 --scale 1e39");
  EXPECT_EQ(scale.exitCode, 2);
  EXPECT_NE(scale.output.find("beyond the range of a float"), std::string::npos) << scale.output;
}

TEST(CliOptionLimits, ABoundWarningNamesTheLimitThatHeld) {
  const auto dir = test::scratchDir("cli_option_warning");
  // Every baked frame a corrective, and still above a 1e-30 bound: the frames are the limit.
  const auto frames = test::runCli("export " + quoted(waveProject()) + " -o " + quoted(dir / "a.glb") +
                                   " --skin --correctives compressed --max-error 1e-30 --frame-step 4");
  ASSERT_EQ(frames.exitCode, 0) << frames.output;
  EXPECT_NE(frames.output.find("as many as the"), std::string::npos) << frames.output;
  EXPECT_EQ(frames.output.find("the limit of 256"), std::string::npos) << "256 is not what held\n" << frames.output;
  // A small --max-targets is the limit that holds, and the warning says so.
  const auto capped = test::runCli("export " + quoted(waveProject()) + " -o " + quoted(dir / "b.glb") +
                                   " --skin --correctives compressed --max-error 1e-30 --max-targets 3");
  ASSERT_EQ(capped.exitCode, 0) << capped.output;
  EXPECT_NE(capped.output.find("the limit of 3 corrective targets (--max-targets)"), std::string::npos) << capped.output;
}

TEST(CliOptionLimits, SavingThroughASymlinkWritesItsTargetAndKeepsTheLink) {
  const auto dir = test::scratchDir("cli_symlink_save");
  fs::copy_file(waveProject(), dir / "real.posemls", fs::copy_options::overwrite_existing);
  fs::remove(dir / "link.posemls");
  fs::create_symlink("real.posemls", dir / "link.posemls");
  const auto r = test::runCli("key " + quoted(dir / "link.posemls") + " --handle upper_arm.L --frame 7 --rotate-deg 0 0 30");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_TRUE(fs::is_symlink(dir / "link.posemls")) << "the link stays a link";
  const Project real = loadProject(dir / "real.posemls");
  EXPECT_TRUE(real.clip().tracks.count("upper_arm.L")) << "the target has the key";
  EXPECT_NE(findKey(real.clip().tracks.at("upper_arm.L").rotation, 7.0), -1);

  // A save that is refused prints no "keyed": a folder where the save's lock file goes
  // makes it fail (for root too), after the key was made in memory.
  fs::copy_file(dir / "real.posemls", dir / "p.posemls", fs::copy_options::overwrite_existing);
  fs::create_directories(dir / ".p.posemls.lock");
  const auto refused = test::runCli("key " + quoted(dir / "p.posemls") + " --handle upper_arm.L --frame 9 --rotate-deg 0 0 30");
  EXPECT_NE(refused.exitCode, 0);
  EXPECT_NE(refused.output.find("cannot create the lock file"), std::string::npos) << refused.output;
  EXPECT_EQ(refused.output.find("keyed"), std::string::npos) << "nothing said done before it is\n" << refused.output;
  fs::remove_all(dir / ".p.posemls.lock");
}

TEST(CliOptionLimits, AFrameRateBeyondFloatTimesIsRefusedNamingTheFile) {
  const auto dir = test::scratchDir("cli_fps_extremes");
  std::ifstream in(waveProject());
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  for (const char* fps : {"1e300", "1e-300"}) {
    std::string changed = text;
    const auto at = changed.find("\"fps\": ");
    ASSERT_NE(at, std::string::npos);
    changed.replace(at, changed.find_first_of(",}", at) - at, std::string("\"fps\": ") + fps);
    std::ofstream(dir / "p.posemls") << changed;
    const auto r = test::runCli("export " + quoted(dir / "p.posemls") + " -o " + quoted(dir / "p.glb"));
    EXPECT_EQ(r.exitCode, 1) << fps << "\n" << r.output;
    EXPECT_NE(r.output.find("p.posemls"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("must be from 0.1 to 1000"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "p.glb"));
  }
}

TEST(CliOptionLimits, ResultsBeyondWhatAFloatMeasuresAreRefused) {
  const auto dir = test::scratchDir("cli_beyond_float");
  fs::copy_file(waveProject(), dir / "p.posemls", fs::copy_options::overwrite_existing);
  // 3e38 is a float, but the posed arm's coordinates then overflow every length.
  const auto keyed = test::runCli("key " + quoted(dir / "p.posemls") + " --handle upper_arm.L --frame 0 --scale 3e38");
  ASSERT_EQ(keyed.exitCode, 0) << keyed.output;
  const auto sampled = test::runCli("sample " + quoted(dir / "p.posemls") + " --frame 0 -o " + quoted(dir / "out.obj"));
  EXPECT_EQ(sampled.exitCode, 1) << sampled.output;
  EXPECT_NE(sampled.output.find("deform: "), std::string::npos) << sampled.output;
  EXPECT_FALSE(fs::exists(dir / "out.obj"));
  const auto exported = test::runCli("export " + quoted(dir / "p.posemls") + " -o " + quoted(dir / "out.glb"));
  EXPECT_EQ(exported.exitCode, 1) << exported.output;
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

}  // namespace
}  // namespace posemls
