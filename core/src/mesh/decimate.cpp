#include "posemls/mesh/decimate.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/McDecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Decimater/Observer.hh>
#include <algorithm>
#include <string>

namespace posemls {

namespace {

using ProxyMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// Reports the decimater's steps as progress and stops it when the callback asks to.
class ProgressObserver : public OpenMesh::Decimater::Observer {
 public:
  /// `collapses` in all, `done` of them before this decimater's.
  ProgressObserver(const ProgressCallback& progress, std::size_t collapses, std::size_t done = 0)
      : Observer(std::max<std::size_t>(1, collapses / 100)), progress_(progress), collapses_(collapses), done_(done) {}
  void notify(std::size_t step) override {
    const double fraction = double(done_ + step) / double(std::max<std::size_t>(1, collapses_));
    if (progress_ && !progress_(0.1 + 0.85 * std::min(fraction, 1.0))) cancelled_ = true;
  }
  bool abort() const override { return cancelled_; }
  bool cancelled() const { return cancelled_; }

 private:
  const ProgressCallback& progress_;
  std::size_t collapses_, done_;
  bool cancelled_ = false;
};

}  // namespace

DecimatedMesh decimateMesh(const Mesh& rest, std::size_t targetVertices, const ProgressCallback& progress) {
  if (rest.triangles.empty()) throw Error("display proxy: the mesh has no triangles to simplify");
  if (targetVertices < 4) throw Error("display proxy: a target of " + std::to_string(targetVertices) + " vertices is too few");

  ProxyMesh mesh;
  // Kept for the whole function (each decimater requests and releases its own): the
  // garbage collection and the face walk below need them.
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_face_status();
  OpenMesh::VPropHandleT<std::uint32_t> source;
  mesh.add_property(source);
  std::vector<OpenMesh::VertexHandle> handles(rest.positions.size());
  std::vector<char> used(rest.positions.size(), 0);
  for (const Triangle& t : rest.triangles)
    for (std::uint32_t v : t) used[v] = 1;
  for (std::size_t v = 0; v < rest.positions.size(); ++v) {
    if (!used[v]) continue;
    const Eigen::Vector3f& p = rest.positions[v];
    handles[v] = mesh.add_vertex(ProxyMesh::Point(p.x(), p.y(), p.z()));
    mesh.property(source, handles[v]) = std::uint32_t(v);
  }
  {
    // A face the half-edge structure cannot take (a non-manifold edge) is left out of the
    // proxy: it only draws while interacting. OpenMesh says so on its error stream.
    for (const Triangle& t : rest.triangles) {
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
      mesh.add_face(handles[t[0]], handles[t[1]], handles[t[2]]);
    }
  }
  reportProgress(progress, 0.1);

  const std::size_t current = mesh.n_vertices();
  if (targetVertices < current) {
    // Multiple choice first (the best of a few random collapses each step, Wu and
    // Kobbelt 2002): 3-4x faster than the priority queue, much the same quadric error.
    // It gives up where few random collapses are legal; the queue takes it the rest.
    const std::size_t collapses = current - targetVertices;
    std::size_t done = 0;
    {
      ProgressObserver observer(progress, collapses);
      OpenMesh::Decimater::McDecimaterT<ProxyMesh> decimater(mesh);
      OpenMesh::Decimater::ModQuadricT<ProxyMesh>::Handle quadric;
      decimater.add(quadric);
      decimater.module(quadric).unset_max_err();
      decimater.initialize();
      decimater.set_samples(8);
      decimater.set_observer(&observer);
      done = decimater.decimate(collapses);
      decimater.set_observer(nullptr);
      if (observer.cancelled()) throw Cancelled();
    }
    if (done + targetVertices / 20 < collapses) {
      mesh.garbage_collection();  // the queue walks every edge: drop the collapsed ones first
      ProgressObserver observer(progress, collapses, done);
      OpenMesh::Decimater::DecimaterT<ProxyMesh> decimater(mesh);
      OpenMesh::Decimater::ModQuadricT<ProxyMesh>::Handle quadric;
      decimater.add(quadric);
      decimater.module(quadric).unset_max_err();
      decimater.initialize();
      decimater.set_observer(&observer);
      decimater.decimate(collapses - done);
      decimater.set_observer(nullptr);
      if (observer.cancelled()) throw Cancelled();
    }
    mesh.garbage_collection();
  }

  // Proxy vertices in rest order, so sourceVertex increases.
  std::vector<std::pair<std::uint32_t, int>> order;
  order.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices())
    if (!mesh.is_isolated(v)) order.emplace_back(mesh.property(source, v), v.idx());
  std::sort(order.begin(), order.end());
  std::vector<std::uint32_t> local(mesh.n_vertices(), 0);
  DecimatedMesh out;
  out.sourceVertex.reserve(order.size());
  out.mesh.positions.reserve(order.size());
  for (const auto& [restIndex, idx] : order) {
    local[std::size_t(idx)] = std::uint32_t(out.sourceVertex.size());
    out.sourceVertex.push_back(restIndex);
    out.mesh.positions.push_back(rest.positions[restIndex]);
  }
  out.mesh.triangles.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    Triangle t{};
    int corner = 0;
    for (auto v : f.vertices()) t[std::size_t(corner++)] = local[std::size_t(v.idx())];
    out.mesh.triangles.push_back(t);
  }
  reportProgress(progress, 1.0);
  return out;
}

}  // namespace posemls
