// Mesh validation report: counts from one sort of the edge list and one union-find pass.

#include "posemls/mesh/mesh_report.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cfloat>
#include <charconv>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "mesh/disjoint_sets.h"
#include "posemls/base/errors.h"
#include "posemls/mesh/weld.h"

namespace posemls {
namespace {

using mesh_detail::DisjointSets;

/// A face is degenerate when two of its indices are equal, or when twice its area,
/// |(b - a) x (c - a)| computed in double, is at most FLT_EPSILON times the square of
/// its longest edge: its height is then below float resolution relative to its size
/// (exactly collinear corners give 0). A face whose corners coincide is degenerate too.
bool isDegenerate(const Mesh& mesh, const Triangle& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>();
  const Eigen::Vector3d b = mesh.positions[t[1]].cast<double>();
  const Eigen::Vector3d c = mesh.positions[t[2]].cast<double>();
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  const double twiceArea = (b - a).cross(c - a).norm();
  return twiceArea <= static_cast<double>(FLT_EPSILON) * longest;
}

/// "43243" -> "43,243".
std::string withThousands(std::size_t value) {
  const std::string digits = std::to_string(value);
  std::string text;
  text.reserve(digits.size() + digits.size() / 3);
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) text.push_back(',');
    text.push_back(digits[i]);
  }
  return text;
}

/// The shortest text that reads back as `value` ("0.4", not "0.4000000059604645").
std::string shortest(float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// `value` as the double nearest its shortest decimal text, so JSON prints "0.4".
/// (from_chars, not strtod: the GUI runs under the user's C locale.)
double asJsonNumber(float value) {
  const std::string text = shortest(value);
  double result = value;
  std::from_chars(text.data(), text.data() + text.size(), result);
  return result;
}

std::string vectorText(const Eigen::Vector3f& v) {
  std::string text(1, '[');
  text.append(shortest(v.x())).append(", ").append(shortest(v.y())).append(", ").append(shortest(v.z())).append("]");
  return text;
}

}  // namespace

MeshReport reportMesh(const Mesh& mesh) {
  MeshReport report;
  report.vertices = mesh.positions.size();
  report.faces = mesh.triangles.size();
  report.bounds = boundingBox(mesh.positions);
  if (mesh.positions.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error("mesh report: " + std::to_string(mesh.positions.size()) + " vertices is more than 32-bit indices allow");
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (const std::uint32_t v : mesh.triangles[f])
      if (v >= mesh.positions.size())
        throw Error("mesh report: triangle " + std::to_string(f) + " uses vertex " + std::to_string(v) + ", the mesh has " +
                    std::to_string(mesh.positions.size()));

  // Unused vertices in the file; components (faces joined through shared vertices) and
  // edges in the welded topology, where a seam's two copies of a vertex are one.
  const Weld weld = findCoincidentVertices(mesh);
  report.weldedVertices = weld.welded;
  Mesh storage;
  const Mesh& topology = weldedTopology(mesh, weld, storage);
  std::vector<char> used(mesh.positions.size(), 0);
  for (const Triangle& t : mesh.triangles) {
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
    if (isDegenerate(mesh, t)) ++report.degenerateFaces;
  }
  for (std::uint32_t v = 0; v < mesh.positions.size(); ++v)
    if (!used[v]) ++report.unusedVertices;
  std::vector<char> usedWelded(mesh.positions.size(), 0);
  DisjointSets sets(mesh.positions.size());
  for (const Triangle& t : topology.triangles) {
    usedWelded[t[0]] = usedWelded[t[1]] = usedWelded[t[2]] = 1;
    sets.unite(t[0], t[1]);
    sets.unite(t[0], t[2]);
  }
  for (std::uint32_t v = 0; v < mesh.positions.size(); ++v)
    if (usedWelded[v] && sets.find(v) == v) ++report.components;

  // Undirected edges as sorted 64-bit keys; a run of equal keys is one edge and its length
  // the number of incident faces. A face's edge from a vertex to itself is not an edge.
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const Triangle& t : topology.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[static_cast<std::size_t>(k)];
      const std::uint32_t b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (a == b) continue;
      edges.push_back((std::uint64_t{std::min(a, b)} << 32) | std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    const std::size_t incident = j - i;
    if (incident == 1) ++report.boundaryEdges;
    else if (incident >= 3)
      ++report.nonManifoldEdges;
    i = j;
  }
  report.orientation = analyzeWeldedOrientation(topology);
  return report;
}

std::vector<std::string> reportWarnings(const MeshReport& r) {
  std::vector<std::string> lines;
  const auto count = [](std::size_t n, const char* one, const char* many) {
    return withThousands(n) + " " + (n == 1 ? one : many);
  };
  if (r.faces == 0) lines.push_back("no faces: nothing to deform or rig (a point cloud?)");
  if (r.boundaryEdges > 0)
    lines.push_back(count(r.boundaryEdges, "boundary edge", "boundary edges") +
                    ": the surface has holes or is cut open (was the file cut short?)");
  if (r.unusedVertices > 0) lines.push_back(count(r.unusedVertices, "vertex no face uses", "vertices no face uses"));
  if (r.nonManifoldEdges > 0)
    lines.push_back(count(r.nonManifoldEdges, "non-manifold edge", "non-manifold edges") + " (three or more faces)");
  if (r.degenerateFaces > 0) lines.push_back(count(r.degenerateFaces, "degenerate face", "degenerate faces") + " (zero area)");
  if (r.components > 1) lines.push_back(count(r.components, "separate piece", "separate pieces"));
  const SurfaceOrientation o = r.orientation.orientation;
  if (o == SurfaceOrientation::InsideOut || o == SurfaceOrientation::Mixed)
    lines.push_back("orientation " + describeOrientation(r.orientation) + ": flip it to face outward");
  else if (o == SurfaceOrientation::Undetermined && r.faces > 0)
    lines.push_back("the surface encloses no volume (a flat sheet?): a rig needs a solid body");
  return lines;
}

std::string formatReport(const MeshReport& report) {
  std::string text;
  const auto line = [&](const char* name, std::size_t value) {
    text += name;
    text += ": ";
    text += withThousands(value);
    text += '\n';
  };
  line("vertices", report.vertices);
  line("faces", report.faces);
  line("components", report.components);
  line("boundary edges", report.boundaryEdges);
  line("non-manifold edges", report.nonManifoldEdges);
  line("degenerate faces", report.degenerateFaces);
  line("unused vertices", report.unusedVertices);
  line("welded vertices", report.weldedVertices);
  const BoundingBox& box = report.bounds;
  if (box.min.x() <= box.max.x()) {
    text += "bounding box: " + vectorText(box.min) + " .. " + vectorText(box.max) + "\n";
    const Eigen::Vector3f size = box.max - box.min;
    text += "size: " + shortest(size.x()) + " x " + shortest(size.y()) + " x " + shortest(size.z()) + " (diagonal " +
            shortest(box.diagonal()) + ")\n";
  } else {
    text += "bounding box: empty\n";
  }
  text += std::string("closed: ") + (report.faces > 0 && report.boundaryEdges == 0 ? "yes" : "no") + "\n";
  text += "orientation: " + describeOrientation(report.orientation) + "\n";
  return text;
}

std::string reportToJson(const MeshReport& report) {
  nlohmann::ordered_json json;
  json["vertices"] = report.vertices;
  json["faces"] = report.faces;
  json["components"] = report.components;
  json["boundaryEdges"] = report.boundaryEdges;
  json["nonManifoldEdges"] = report.nonManifoldEdges;
  json["degenerateFaces"] = report.degenerateFaces;
  json["unusedVertices"] = report.unusedVertices;
  json["weldedVertices"] = report.weldedVertices;
  const BoundingBox& box = report.bounds;
  if (box.min.x() <= box.max.x()) {
    const auto array = [](const Eigen::Vector3f& v) {
      return nlohmann::ordered_json::array({asJsonNumber(v.x()), asJsonNumber(v.y()), asJsonNumber(v.z())});
    };
    json["bounds"] = {{"min", array(box.min)}, {"max", array(box.max)}};
  } else {
    json["bounds"] = nullptr;
  }
  const OrientationReport& o = report.orientation;
  json["orientation"] = orientationName(o.orientation);
  json["orientationPieces"] = {{"outward", o.outwardPieces},
                               {"insideOut", o.insideOutPieces},
                               {"inconsistent", o.mixedPieces},
                               {"flat", o.flatPieces},
                               {"disagreeingEdges", o.disagreeingEdges}};
  return json.dump(2);
}

}  // namespace posemls
