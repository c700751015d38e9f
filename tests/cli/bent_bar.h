#pragma once
// The CLI tests' two-bone bar: a rig of two ellipsoids along x and a pose that bends the
// right one by 90 degrees about z at its head, written as the files a user would pass.

#include <filesystem>
#include <fstream>
#include <string>

namespace posemls::test {

inline void writeText(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

inline constexpr const char* kBarRig = R"({"format": "posemls-rig", "version": 1, "name": "bar", "handles": [
  {"name": "left", "type": "ellipsoid", "head": [0,0,0], "tail": [2,0,0], "radius": 0.2, "parent": null},
  {"name": "right", "type": "ellipsoid", "head": [2,0,0], "tail": [4,0,0], "radius": 0.2, "parent": "left"}]})";

inline constexpr const char* kBend = R"({"format": "posemls-pose", "version": 1, "handles": {
  "right": {"rotation": [0, 0, 0.7071068, 0.7071068]}}})";

}  // namespace posemls::test
