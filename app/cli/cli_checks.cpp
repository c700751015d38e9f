#include "cli_checks.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "posemls/base/errors.h"

namespace posemls::cli {

namespace {

namespace fs = std::filesystem;

std::string numberText(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

bool sameFile(const fs::path& a, const fs::path& b) {
  std::error_code error;
  if (fs::equivalent(a, b, error)) return true;
  return fs::weakly_canonical(fs::absolute(a), error) == fs::weakly_canonical(fs::absolute(b), error);
}

}  // namespace

double frameNumber(const std::string& text, const std::string& option) {
  const double frame = toNumber(text, option);
  if (!(std::abs(frame) <= kMaxFrame))
    throw UsageError("option " + option + ": expected a frame from " + numberText(-kMaxFrame) + " to " + numberText(kMaxFrame) +
                     ", got " + text);
  return frame;
}

double fpsNumber(const std::string& text) {
  const double fps = toNumber(text, "--fps");
  if (!(fps >= kMinFps && fps <= kMaxFps))
    throw UsageError("option --fps: expected a frame rate from " + numberText(kMinFps) + " to " + numberText(kMaxFps) + ", got " +
                     text);
  return fps;
}

void refuseProjectInput(const std::string& out, const Project& project, const std::string& projectPath) {
  std::vector<std::pair<fs::path, std::string>> inputs = {{projectPath, "the project file"}};
  if (!project.mesh.builtinFigure) {
    fs::path mesh = project.mesh.path;
    if (mesh.is_relative()) mesh = fs::absolute(projectPath).parent_path() / mesh;
    inputs.push_back({mesh, "the project's mesh"});
  }
  std::vector<fs::path> outputs = {out};
  if (fs::path(out).extension() == ".gltf") {  // its buffer is written beside it
    fs::path bin = out, alternate = out;
    outputs.push_back(bin.replace_extension(".bin"));
    outputs.push_back(alternate.replace_extension(".1.bin"));
  }
  for (const fs::path& output : outputs)
    for (const auto& [input, what] : inputs)
      if (sameFile(output, input))
        throw Error("cannot write '" + output.string() + "': it is " + what +
                    " (an input of the project); choose another output");
}

void checkExportSize(const std::vector<const Clip*>& clips, std::size_t vertices, const GltfExportOptions& options) {
  double frames = 0;
  for (const Clip* clip : clips) frames += std::floor((clip->endFrame - clip->startFrame) / std::max(1, options.frameStep)) + 1;
  const double bytes = frames * double(vertices) * 12.0;  // one float3 per vertex and frame while baking
  constexpr double kLimit = 4294967295.0;                 // GLB's 32-bit length
  if (bytes > kLimit)
    throw ExportError("the export would hold about " + numberText(bytes) + " bytes (" + numberText(frames) + " frames x " +
                      std::to_string(vertices) +
                      " vertices), more than GLB's limit of 4 GiB: shorten the clips or give --frame-step");
}

}  // namespace posemls::cli
