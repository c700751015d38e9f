// posemls-cli's command dispatch: usage, unknown commands, bad options.

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace posemls {
namespace {

TEST(CliUsage, NoCommandPrintsUsageAndFails) {
  const auto r = test::runCli("");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("usage: posemls-cli COMMAND"), std::string::npos);
}

TEST(CliUsage, HelpSucceeds) {
  const auto r = test::runCli("--help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.output.find("commands:"), std::string::npos);
}

TEST(CliUsage, UnknownCommandIsNamed) {
  const auto r = test::runCli("frobnicate");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("unknown command 'frobnicate'"), std::string::npos);
}

}  // namespace
}  // namespace posemls
