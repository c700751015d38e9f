// posemls-cli info MESH [--json]: the validation report of a mesh file, its orientation,
// its detected up axis and the warnings a user should read before rigging it.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_report.h"
#include "posemls/mesh/mesh_up_axis.h"

namespace posemls::cli {

int runInfo(Args& args) {
  const bool json = args.flag("--json");
  const std::string path = args.positional("MESH");
  args.finish();

  const Mesh mesh = loadMesh(path);
  const MeshReport report = reportMesh(mesh);
  const UpAxisGuess up = detectUpAxis(mesh);
  const std::vector<std::string> warnings = reportWarnings(report);
  if (json) {
    const auto counts = nlohmann::ordered_json::parse(reportToJson(report));
    nlohmann::ordered_json out;
    out["file"] = path;
    for (const auto& [key, value] : counts.items()) out[key] = value;
    out["upAxis"] = upAxisName(up.axis);
    out["upAxisConfidence"] = std::round(double(up.confidence) * 1000.0) / 1000.0;
    out["warnings"] = warnings;
    std::cout << out.dump(2) << "\n";
  } else {
    char confidence[32];
    std::snprintf(confidence, sizeof confidence, "%.2f", double(up.confidence));
    std::cout << "file: " << path << "\n"
              << formatReport(report) << "up axis: " << upAxisName(up.axis) << " (detected from the flat ground side, confidence "
              << confidence << ")\n";
    for (const std::string& w : warnings) std::cout << "warning: " << w << "\n";
  }
  return 0;
}

}  // namespace posemls::cli
