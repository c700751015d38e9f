// posemls-cli figure end to end: writes the bundled figure as OBJ or PLY; bad options fail.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.h"
#include "posemls/figure/figure.h"

namespace posemls {
namespace {

std::size_t countLinesStartingWith(const std::filesystem::path& path, const std::string& prefix) {
  std::ifstream in(path);
  std::size_t count = 0;
  for (std::string line; std::getline(in, line);) count += line.rfind(prefix, 0) == 0;
  return count;
}

TEST(CliFigure, WritesAnObjWithOneVertexLinePerFigureVertex) {
  const auto dir = test::scratchDir("cli_figure_obj");
  const auto out = dir / "figure.obj";
  const auto r = test::runCli("figure -o '" + out.string() + "' --resolution 64");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(out));
  const Mesh expected = makeFigure({.resolution = 64});
  EXPECT_EQ(countLinesStartingWith(out, "v "), expected.vertexCount());
  EXPECT_EQ(countLinesStartingWith(out, "f "), expected.faceCount());
  EXPECT_NE(r.output.find(std::to_string(expected.vertexCount()) + " vertices"), std::string::npos) << r.output;
}

TEST(CliFigure, WritesAPlyAtTheDefaultResolution) {
  const auto dir = test::scratchDir("cli_figure_ply");
  const auto out = dir / "figure.PLY";  // the extension is matched without case
  const auto r = test::runCli("figure -o '" + out.string() + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::ifstream in(out, std::ios::binary);
  std::string header;
  for (std::string line; std::getline(in, line) && line != "end_header";) header += line + "\n";
  EXPECT_NE(header.find("element vertex " + std::to_string(makeFigure().vertexCount())), std::string::npos) << header;
}

TEST(CliFigure, RejectsAnUnsupportedExtensionWithoutWriting) {
  const auto dir = test::scratchDir("cli_figure_bad_extension");
  const auto out = dir / "figure.stl";
  const auto r = test::runCli("figure -o '" + out.string() + "'");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find(".obj or .ply"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliFigure, RejectsMissingOutputBadResolutionAndStrayArguments) {
  const auto dir = test::scratchDir("cli_figure_bad_options");
  const auto out = "'" + (dir / "figure.obj").string() + "'";
  auto r = test::runCli("figure");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("-o"), std::string::npos) << r.output;
  r = test::runCli("figure -o " + out + " --resolution 10");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--resolution"), std::string::npos) << r.output;
  r = test::runCli("figure -o " + out + " --resolution many");
  EXPECT_EQ(r.exitCode, 2);
  r = test::runCli("figure -o " + out + " --colour red");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--colour"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "figure.obj"));
}

}  // namespace
}  // namespace posemls
