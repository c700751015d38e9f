#pragma once
// Plays an exported glTF in three.js (tools/three-sample.mjs: GLTFLoader, AnimationMixer,
// the mesh's morph targets and skeleton, as a viewer draws it) and reads back where every
// vertex is at the given times, with what three.js made of the file.

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "test_paths.h"

namespace posemls::test {

struct ThreePlayback {
  int exitCode = -1;                                    ///< 0: played; otherwise the script's output says why
  std::string output;                                   ///< its JSON summary (or error text)
  nlohmann::json summary;                               ///< type, vertices, morphTargets, bones, boneNames, animations, duration
  std::vector<std::vector<Eigen::Vector3f>> positions;  ///< per time: every vertex, world space
};

inline ThreePlayback playInThree(const std::filesystem::path& file, const std::vector<double>& times) {
  ThreePlayback result;
  const auto out = std::filesystem::path(file).replace_extension(".three.bin");
  std::string command =
      "node '" + (sourceDir() / "tools" / "three-sample.mjs").string() + "' '" + file.string() + "' '" + out.string() + "'";
  for (double t : times) command += " " + std::to_string(t);
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (result.exitCode != 0) return result;
  result.summary = nlohmann::json::parse(result.output, nullptr, false);
  const std::size_t vertices = result.summary.value("vertices", std::size_t(0));
  std::ifstream in(out, std::ios::binary);
  for (std::size_t t = 0; t < times.size(); ++t) {
    std::vector<Eigen::Vector3f> frame(vertices);
    in.read(reinterpret_cast<char*>(frame.data()), std::streamsize(vertices * sizeof(Eigen::Vector3f)));
    result.positions.push_back(std::move(frame));
  }
  if (!in) result.exitCode = 3;  // fewer positions than asked for
  return result;
}

}  // namespace posemls::test
