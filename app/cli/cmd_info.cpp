// posemls-cli info MESH [--json]: the validation report of a mesh file.

#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_report.h"

namespace posemls::cli {

int runInfo(Args& args) {
  const bool json = args.flag("--json");
  const std::string path = args.positional("MESH");
  args.finish();

  const MeshReport report = reportMesh(loadMesh(path));
  if (json) {
    const auto counts = nlohmann::ordered_json::parse(reportToJson(report));
    nlohmann::ordered_json out;
    out["file"] = path;
    for (const auto& [key, value] : counts.items()) out[key] = value;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "file: " << path << "\n" << formatReport(report);
  }
  return 0;
}

}  // namespace posemls::cli
