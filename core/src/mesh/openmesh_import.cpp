// readWithOpenMesh: OpenMesh's readers driven through an importer that keeps vertex order.

#include "mesh/openmesh_import.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "mesh/mesh_text.h"

namespace posemls::detail {
namespace {

/// Appends what a reader reports to a Mesh, in file order; keeps positions and faces only.
class ArrayImporter : public OpenMesh::IO::BaseImporter {
 public:
  using VertexHandle = OpenMesh::VertexHandle;
  using FaceHandle = OpenMesh::FaceHandle;
  using HalfedgeHandle = OpenMesh::HalfedgeHandle;
  using EdgeHandle = OpenMesh::EdgeHandle;
  using Vec2f = OpenMesh::Vec2f;
  using Vec3f = OpenMesh::Vec3f;
  using Vec3d = OpenMesh::Vec3d;
  using Vec3uc = OpenMesh::Vec3uc;
  using Vec4uc = OpenMesh::Vec4uc;
  using Vec4f = OpenMesh::Vec4f;
  using StatusInfo = OpenMesh::Attributes::StatusInfo;

  explicit ArrayImporter(Mesh& mesh) : mesh_(mesh) {}

  /// The first problem seen (an index out of range, a face with < 3 vertices), or empty.
  const std::string& error() const { return error_; }
  std::size_t polygons() const { return polygons_; }

  VertexHandle add_vertex(const Vec3f& p) override { return push(Eigen::Vector3f(p[0], p[1], p[2])); }
  VertexHandle add_vertex(const Vec3d& p) override { return push(Eigen::Vector3d(p[0], p[1], p[2]).cast<float>()); }
  VertexHandle add_vertex() override { return push(Eigen::Vector3f::Zero()); }
  void set_point(VertexHandle v, const Vec3f& p) override {
    if (v.idx() >= 0 && static_cast<std::size_t>(v.idx()) < mesh_.positions.size())
      mesh_.positions[static_cast<std::size_t>(v.idx())] = Eigen::Vector3f(p[0], p[1], p[2]);
    else
      record("a position was set for vertex " + std::to_string(v.idx()) + ", which does not exist");
  }

  /// Fan-triangulates the polygon (v0, vi, vi+1); indices are checked against the vertices so far.
  FaceHandle add_face(const VHandles& polygon) override {
    const std::size_t face = polygons_++;
    if (polygon.size() < 3) {
      record("face " + std::to_string(face) + " has " + std::to_string(polygon.size()) + " vertices; at least 3 are needed");
      return FaceHandle();
    }
    for (const VertexHandle& v : polygon) {
      if (v.idx() < 0 || static_cast<std::size_t>(v.idx()) >= mesh_.positions.size()) {
        record("face " + std::to_string(face) + ": vertex index " + std::to_string(v.idx()) + " is out of range (the file has " +
               std::to_string(mesh_.positions.size()) + " vertices so far)");
        return FaceHandle();
      }
    }
    const auto index = [&](std::size_t k) { return static_cast<std::uint32_t>(polygon[k].idx()); };
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) mesh_.triangles.push_back({index(0), index(k), index(k + 1)});
    return FaceHandle(static_cast<int>(mesh_.triangles.size() - 1));
  }

  void reserve(unsigned int vertices, unsigned int, unsigned int faces) override {
    // The counts come from a header the format checks have matched against the data.
    mesh_.positions.reserve(vertices);
    mesh_.triangles.reserve(faces);
  }
  std::size_t n_vertices() const override { return mesh_.positions.size(); }
  std::size_t n_faces() const override { return mesh_.triangles.size(); }
  std::size_t n_edges() const override { return 0; }

  // Everything else a reader may report (normals, colours, texture coordinates, status,
  // half-edge connectivity) is not kept.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override {
    record("the reader built faces from half-edges, which is not supported");
    return FaceHandle();
  }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const Vec3f&) override {}
  void set_normal(VertexHandle, const Vec3d&) override {}
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle, const Vec2f&) override {}
  void set_status(VertexHandle, const StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(VertexHandle, const Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const StatusInfo&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const StatusInfo&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  VertexHandle push(const Eigen::Vector3f& p) {
    mesh_.positions.push_back(p);
    return VertexHandle(static_cast<int>(mesh_.positions.size() - 1));
  }
  void record(std::string message) {
    if (error_.empty()) error_ = std::move(message);
  }

  Mesh& mesh_;
  std::string error_;
  std::size_t polygons_ = 0;
};

/// Silences OpenMesh's omerr/omlog/omout for one read and restores them after.
class QuietOpenMesh {
 public:
  QuietOpenMesh() : err_(::omerr().is_enabled()), log_(::omlog().is_enabled()), out_(::omout().is_enabled()) {
    ::omerr().disable();
    ::omlog().disable();
    ::omout().disable();
  }
  QuietOpenMesh(const QuietOpenMesh&) = delete;
  QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;
  ~QuietOpenMesh() {
    if (err_) ::omerr().enable();
    if (log_) ::omlog().enable();
    if (out_) ::omout().enable();
  }

 private:
  bool err_, log_, out_;
};

}  // namespace

namespace {

/// The OBJ text with every `mtllib` statement turned into a comment (lines kept, so the
/// reader's counts and any line numbers stay).
std::string withoutMaterialLibraries(const std::string& text) {
  std::string out = text;
  for (std::size_t line = 0; line < out.size();) {
    std::size_t at = line;
    while (at < out.size() && (out[at] == ' ' || out[at] == '\t')) ++at;
    if (out.compare(at, 6, "mtllib") == 0 && (at + 6 == out.size() || std::isspace(static_cast<unsigned char>(out[at + 6]))))
      out[at] = '#';
    const std::size_t next = out.find('\n', at);
    line = next == std::string::npos ? out.size() : next + 1;
  }
  return out;
}

}  // namespace

Mesh readWithOpenMesh(const std::filesystem::path& path, const Expected& expected, const std::string& bytes) {
  Mesh mesh;
  ArrayImporter importer(mesh);
  bool ok = false;
  {
    // OpenMesh's readers are singletons with per-read state, and the streams are global.
    static std::mutex openMeshMutex;
    std::lock_guard<std::mutex> lock(openMeshMutex);
    QuietOpenMesh quiet;
    OpenMesh::IO::Options options;  // positions and faces only
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (extension == ".obj") {
      std::istringstream text(withoutMaterialLibraries(bytes));
      ok = OpenMesh::IO::IOManager().read(text, "obj", importer, options);
    } else {
      ok = OpenMesh::IO::IOManager().read(path.string(), importer, options);
    }
  }
  if (!importer.error().empty()) fail(path, importer.error());
  // The ascii PLY reader reports an end of file before an empty face element; the
  // format checks are authoritative where they know the counts, and these match below.
  if (!ok && !expected.vertices) fail(path, "OpenMesh's reader could not read the file");
  if (expected.vertices && mesh.positions.size() != *expected.vertices)
    fail(path, "OpenMesh's reader returned " + std::to_string(mesh.positions.size()) + " vertices, the file has " +
                   std::to_string(*expected.vertices));
  if (expected.vertices && importer.polygons() != expected.polygons)
    fail(path, "OpenMesh's reader returned " + std::to_string(importer.polygons()) + " faces, the file has " +
                   std::to_string(expected.polygons));
  return mesh;
}

}  // namespace posemls::detail
