// Every input a fuzz run crashed on (tests/data/fuzz_regressions/<target>/) and the whole
// seed corpus (tests/fuzz/corpus/<target>/), fed to its loader through the fuzz targets'
// own code (tests/fuzz/fuzz_loaders.h): each must load, or be rejected with
// posemls::Error; a FILE.expect beside a regression input holds text its message must
// contain. So the fuzzers' findings stay fixed in every build, sanitizers or not.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "fuzz/fuzz_loaders.h"
#include "test_paths.h"

namespace posemls {
namespace {

namespace fs = std::filesystem;

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

/// The files of `folder`, sorted, without the .expect files.
std::vector<fs::path> inputsIn(const fs::path& folder) {
  std::vector<fs::path> files;
  if (!fs::is_directory(folder)) return files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && entry.path().extension() != ".expect") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

struct Outcome {
  bool loaded = false;
  std::string error;  ///< posemls::Error's message when rejected
};

/// Runs one input; a failure other than posemls::Error fails the test.
Outcome replay(const fuzz::InputFolder& folder, const std::string& target, const fs::path& input) {
  Outcome outcome;
  try {
    fuzz::runTarget(folder, target, readBytes(input));
    outcome.loaded = true;
  } catch (const Error& e) {
    outcome.error = e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << target << ": " << input << ": not a posemls::Error: " << e.what();
  }
  return outcome;
}

TEST(FuzzRegressions, EveryKeptCrashInputIsLoadedOrRejectedWithItsMessage) {
  const fuzz::InputFolder folder(test::scratchDir("fuzz_regressions"));
  std::size_t inputs = 0;
  for (const std::string& target : fuzz::targetNames()) {
    for (const fs::path& input : inputsIn(test::dataDir() / "fuzz_regressions" / target)) {
      ++inputs;
      const Outcome outcome = replay(folder, target, input);
      fs::path expectFile = input;
      expectFile += ".expect";
      if (!fs::exists(expectFile)) continue;
      std::string expected;
      std::getline(std::ifstream(expectFile), expected);
      EXPECT_FALSE(outcome.loaded) << input << " loaded; expected the error '" << expected << "'";
      EXPECT_NE(outcome.error.find(expected), std::string::npos)
          << input << "\n  got: " << outcome.error << "\n  expected: " << expected;
    }
  }
  EXPECT_GT(inputs, 0u) << "no inputs under " << test::dataDir() / "fuzz_regressions";
}

TEST(FuzzRegressions, SeedCorpusIsLoadedOrRejectedCleanly) {
  const fuzz::InputFolder folder(test::scratchDir("fuzz_seed_corpus"));
  for (const std::string& target : fuzz::targetNames()) {
    const auto inputs = inputsIn(test::sourceDir() / "tests" / "fuzz" / "corpus" / target);
    EXPECT_GE(inputs.size(), 3u) << "target " << target << " has too few seeds";
    std::size_t loaded = 0;
    for (const fs::path& input : inputs) loaded += replay(folder, target, input).loaded;
    // Each target's seeds hold valid files (and broken ones): some must load.
    EXPECT_GT(loaded, 0u) << "no seed of target " << target << " loads";
  }
}

/// The seeds named after a problem are rejected, the others load: the corpus is what it
/// says it is (a seed that stopped loading would starve the fuzzer of valid structure).
TEST(FuzzRegressions, SeedCorpusNamesSayWhetherTheyLoad) {
  const fuzz::InputFolder folder(test::scratchDir("fuzz_seed_names"));
  const std::vector<std::string> broken = {"bad",     "nan",  "cut",  "short",   "wrong",  "huge",     "no_end",   "cycle",
                                           "missing", "deep", "zero", "unknown", "out_of", "not_json", "truncated"};
  for (const std::string& target : fuzz::targetNames())
    for (const fs::path& input : inputsIn(test::sourceDir() / "tests" / "fuzz" / "corpus" / target)) {
      const std::string name = input.filename().string();
      const bool shouldFail =
          std::any_of(broken.begin(), broken.end(), [&](const std::string& b) { return name.find(b) != std::string::npos; });
      const Outcome outcome = replay(folder, target, input);
      EXPECT_EQ(outcome.loaded, !shouldFail) << target << "/" << name << ": " << outcome.error;
    }
}

}  // namespace
}  // namespace posemls
