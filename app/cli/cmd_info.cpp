// posemls-cli info MESH [--json]: the validation report of a mesh file, its orientation,
// the character's up and forward axes and the extremities its shape has (the shape
// analysis), and the warnings a user should read before rigging it.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_report.h"
#include "posemls/shape/character_axes.h"

namespace posemls::cli {

namespace {

double rounded(double value, double step = 1e-3) { return std::round(value / step) * step; }

nlohmann::ordered_json vectorJson(const Eigen::Vector3f& v) {
  return nlohmann::ordered_json::array({rounded(v.x(), 1e-4), rounded(v.y(), 1e-4), rounded(v.z(), 1e-4)});
}

const char* sideName(int side) { return side > 0 ? "left" : side < 0 ? "right" : "centre"; }

std::string vectorText(const Eigen::Vector3f& v) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3g, %.3g, %.3g)", double(v.x()), double(v.y()), double(v.z()));
  return text;
}

}  // namespace

int runInfo(Args& args) {
  const bool json = args.flag("--json");
  const std::string path = args.positional("MESH");
  args.finish();

  const Mesh mesh = loadMesh(path);
  const MeshReport report = reportMesh(mesh);
  const ShapeAnalysis shape = analyseShape(mesh);
  const CharacterAxes axes = characterAxes(mesh, shape);
  const std::vector<std::string> warnings = reportWarnings(report);
  if (json) {
    const auto counts = nlohmann::ordered_json::parse(reportToJson(report));
    nlohmann::ordered_json out;
    out["file"] = path;
    for (const auto& [key, value] : counts.items()) out[key] = value;
    out["upAxis"] = upAxisName(axes.up);
    out["upAxisConfidence"] = rounded(axes.upConfidence);
    out["forwardAxis"] = upAxisName(axes.forward);
    out["forwardAxisConfidence"] = rounded(axes.forwardConfidence);
    out["up"] = vectorJson(shape.frame.up);
    out["forward"] = vectorJson(shape.frame.forward);
    nlohmann::ordered_json tips = nlohmann::ordered_json::array();
    for (const Extremity& e : shape.extremities)
      tips.push_back({{"role", extremityRoleName(e.role)},
                      {"side", sideName(e.side)},
                      {"front", e.front},
                      {"position", vectorJson(e.position)},
                      {"length", rounded(e.length(), 1e-4)},
                      {"thickness", rounded(e.thickness(), 1e-4)}});
    out["extremities"] = tips;
    if (!shape.problem.empty()) out["shapeProblem"] = shape.problem;
    out["warnings"] = warnings;
    std::cout << out.dump(2) << "\n";
  } else {
    char line[160];
    std::cout << "file: " << path << "\n" << formatReport(report);
    std::snprintf(line, sizeof line, "up axis: %s (%s, confidence %.2f)\nforward axis: %s (confidence %.2f)\n",
                  upAxisName(axes.up), axes.fromStructure ? "the feet's ground" : "the flat side: no feet found",
                  double(axes.upConfidence), upAxisName(axes.forward), double(axes.forwardConfidence));
    std::cout << line;
    std::cout << "extremities: " << shape.extremities.size() << "\n";
    for (const Extremity& e : shape.extremities) {
      std::snprintf(line, sizeof line, "  %-5s %-6s%s at %s, branch %.3g long, %.3g thick\n", extremityRoleName(e.role),
                    sideName(e.side), e.role == ExtremityRole::Foot && e.front ? " front" : "", vectorText(e.position).c_str(),
                    double(e.length()), double(e.thickness()));
      std::cout << line;
    }
    if (!shape.problem.empty()) std::cout << shape.problem << "\n";
    for (const std::string& w : warnings) std::cout << "warning: " << w << "\n";
  }
  return 0;
}

}  // namespace posemls::cli
