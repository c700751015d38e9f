// The rig fit on characters nobody made for this project (the shared horse, camel, koala,
// penguin, human and armadillo) and the figure, each as found, turned Z-up and X-up,
// mirrored, scaled by 1000 and 0.001, far from the origin, with holes, split in pieces,
// as quads read back from OBJ, and posed by the program itself (a leg raised, the spine
// bent, then fitted again). Landmarks marked once per mesh (tests/data/
// character_landmarks.json) follow each variant; every limb chain the fit calls placed
// must end within 0.05 of the diagonal of the landmark of its kind (the head chain at the
// head, arms at hands or forefeet, legs at feet, the tail at the tail tip). A chain that
// cannot must be reported failed, with its reason. The variants a user's file commonly
// comes as (turned, mirrored, scaled, moved, quads) must fit with no chain failed. The
// variants the fit does not get right yet are listed, each with why, in the file's
// knownMisses: printed, and checked still to miss (one that fits must leave the list).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "hard_meshes.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "test_paths.h"

namespace posemls {
namespace {

using Vec3 = Eigen::Vector3f;
using PointMap = std::function<Vec3(const Vec3&)>;

struct Landmarks {
  std::string templateFile;
  std::map<std::string, std::vector<Vec3>> points;  ///< "head", "hand", "foot", "tail" -> marks
  float tolerance = 0.05f;
};

nlohmann::json landmarksFile() { return nlohmann::json::parse(std::ifstream(test::dataDir() / "character_landmarks.json")); }

/// Why the fit misses this variant, from the file's knownMisses, or empty.
std::string knownMiss(const std::string& variant) {
  const nlohmann::json doc = landmarksFile();
  return doc.at("knownMisses").contains(variant) ? doc.at("knownMisses").at(variant).get<std::string>() : std::string();
}

Landmarks landmarksFor(const std::string& mesh) {
  const nlohmann::json doc = landmarksFile();
  const nlohmann::json& entry = doc.at("meshes").at(mesh);
  Landmarks marks;
  marks.templateFile = entry.at("template");
  marks.tolerance = doc.at("tolerance");
  for (const char* kind : {"head", "hand", "foot", "tail"})
    if (entry.contains(kind))
      for (const auto& p : entry.at(kind)) marks.points[kind].emplace_back(p.at(0), p.at(1), p.at(2));
  return marks;
}

/// The kind of landmark a limb chain ends at ("" for a body chain).
std::string landmarkKind(const ChainReport& chain, bool quadruped) {
  switch (chain.role) {
    case ChainRole::Head: return "head";
    case ChainRole::Tail: return "tail";
    case ChainRole::Arm: return quadruped ? "foot" : "hand";
    case ChainRole::Leg: return "foot";
    default: return "";
  }
}

struct Variant {
  std::string name;
  Mesh mesh;
  PointMap map;         ///< where a point of the original lands
  bool mustFit = true;  ///< no chain may fail
};

/// The original posed by a fit of its own: the left leg raised at the hip, the spine bent
/// forward; landmarks go with their nearest vertex.
Variant posedVariant(const std::string& name, const Mesh& base, const Rig& templ) {
  const Rig rig = fitRig(templ, base).rig;
  Pose pose = Pose::rest(rig.handles.size());
  const Vec3 side = rig.symmetry.normal;
  if (const int thigh = rig.find("thigh.L"); thigh >= 0) pose.locals[std::size_t(thigh)].rotation = Eigen::AngleAxisf(-0.5f, side);
  if (const int spine = rig.find("spine"); spine >= 0) pose.locals[std::size_t(spine)].rotation = Eigen::AngleAxisf(0.25f, side);
  Mesh posed = base;
  posed.positions = deformMesh(base, rig, pose);
  const auto nearestVertex = [&base](const Vec3& p) {
    std::size_t best = 0;
    for (std::size_t v = 1; v < base.positions.size(); ++v)
      if ((base.positions[v] - p).squaredNorm() < (base.positions[best] - p).squaredNorm()) best = v;
    return best;
  };
  const std::vector<Vec3> moved = posed.positions;
  return {name + " posed", std::move(posed),
          [&base, moved, nearestVertex](const Vec3& p) {
            const std::size_t v = nearestVertex(p);
            return Vec3(moved[v] + (p - base.positions[v]));
          },
          false};
}

std::vector<Variant> variantsOf(const std::string& name, const Mesh& base, const Rig& templ) {
  const BoundingBox box = boundingBox(base.positions);
  const Vec3 size = box.max - box.min, centre = box.center();
  const auto turn = [](const Vec3& up) {
    const Eigen::Matrix3f r = Eigen::Quaternionf::FromTwoVectors(Vec3::UnitY(), up).toRotationMatrix();
    return PointMap([r](const Vec3& p) { return Vec3(r * p); });
  };
  const PointMap same = [](const Vec3& p) { return p; };
  const PointMap mirror = [](const Vec3& p) { return Vec3(-p.x(), p.y(), p.z()); };
  const PointMap large = [](const Vec3& p) { return Vec3(1000.0f * p); };
  const PointMap small = [](const Vec3& p) { return Vec3(0.001f * p); };
  const Vec3 offset = 1000.0f * size.maxCoeff() * Vec3(1.0f, -0.5f, 0.25f);
  const PointMap far = [offset](const Vec3& p) { return Vec3(p + offset); };
  std::vector<Variant> out;
  out.push_back({name, base, same});
  for (const Vec3& up : {Vec3(Vec3::UnitZ()), Vec3(Vec3::UnitX())})
    out.push_back({name + (up.z() > 0.0f ? " z-up" : " x-up"), test::transformed(base, turn(up)), turn(up)});
  out.push_back({name + " mirrored", test::transformed(base, mirror), mirror});
  out.push_back({name + " x1000", test::transformed(base, large), large});
  out.push_back({name + " x0.001", test::transformed(base, small), small});
  out.push_back({name + " far", test::transformed(base, far), far});
  out.push_back({name + " quads", test::quadMeshThroughObj(base, name), same});
  const float r = 0.04f * size.maxCoeff();
  out.push_back({name + " holes",
                 test::withHoles(base, {centre + Vec3(0, 0, 0.5f * size.z()), centre - Vec3(0, 0, 0.5f * size.z()),
                                        centre + Vec3(0, 0.2f * size.y(), 0.5f * size.z())}, r),
                 same, false});
  out.push_back({name + " split", test::splitByPlane(base, Vec3::UnitY(), centre.y()), same, false});
  out.push_back(posedVariant(name, base, templ));
  return out;
}

/// Fits every variant and checks each placed limb chain against the landmarks.
void checkCorpus(const std::string& meshName) {
  const Landmarks marks = landmarksFor(meshName);
  const Rig templ = loadRig(test::sourceDir() / "rigs" / marks.templateFile);
  const Mesh base = meshName == "figure" ? makeFigure() : loadMesh(test::sharedMesh(meshName));
  const bool quadruped = marks.templateFile == "quadruped.json";
  for (const Variant& variant : variantsOf(meshName, base, templ)) {
    SCOPED_TRACE(variant.name);
    const FitResult fit = fitRig(templ, variant.mesh);
    if (const char* dump = std::getenv("POSEMLS_CORPUS_DIR")) {  // to look at a variant and its rig in the window
      std::string file = variant.name;
      std::replace(file.begin(), file.end(), ' ', '_');
      saveMesh(variant.mesh, std::filesystem::path(dump) / (file + ".obj"));
      saveRig(fit.rig, std::filesystem::path(dump) / (file + ".rig.json"));
    }
    const float diagonal = boundingBox(variant.mesh.positions).diagonal();
    float worst = 0.0f;
    int checked = 0;
    std::vector<std::string> misses;
    for (const ChainReport& chain : fit.chains) {
      if (chain.status == ChainStatus::Failed) {
        EXPECT_FALSE(chain.problems.empty()) << chain.name << " failed without a reason";
        if (variant.mustFit) misses.push_back(chain.name + " failed: " + chain.problems.front());
        continue;
      }
      const std::string kind = landmarkKind(chain, quadruped);
      const auto found = marks.points.find(kind);
      if (kind.empty() || found == marks.points.end()) continue;
      const Vec3 end = fit.rig.handles[std::size_t(chain.handles.back())].tail;
      float nearest = std::numeric_limits<float>::infinity();
      for (const Vec3& mark : found->second) nearest = std::min(nearest, (variant.map(mark) - end).norm() / diagonal);
      worst = std::max(worst, nearest);
      ++checked;
      if (nearest >= marks.tolerance)
        misses.push_back(chain.name + " (" + chainRoleName(chain.role) + ") ends " + std::to_string(nearest) +
                         " of the diagonal from the nearest " + kind + " mark, reported " +
                         chainStatusName(chain.status));
    }
    // A known miss is still fitted and checked: one that now fits must leave the list.
    if (const std::string why = knownMiss(variant.name); !why.empty()) {
      std::printf("[ corpus   ] %-26s known miss: %s\n", variant.name.c_str(), why.c_str());
      EXPECT_FALSE(misses.empty()) << variant.name << " now fits: remove it from knownMisses";
      continue;
    }
    for (const std::string& miss : misses) ADD_FAILURE() << miss;
    std::printf("[ corpus   ] %-26s %d placed, %d warn, %d failed; %d limb ends checked, worst %.3f of the diagonal\n",
                variant.name.c_str(), int(fit.chains.size()) - fit.failedChains() - fit.warningChains(), fit.warningChains(),
                fit.failedChains(), checked, double(worst));
  }
}

class CharacterCorpus : public ::testing::TestWithParam<const char*> {};

TEST_P(CharacterCorpus, LimbEndsAtTheMarkedTipsOrReportedFailed) { checkCorpus(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Shared, CharacterCorpus,
                         ::testing::Values("human_man.obj", "armadillo.obj", "penguin.obj", "figure", "horse_sumner.obj",
                                           "camel_sumner.obj", "koala.obj"),
                         [](const auto& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('.'));
                         });

}  // namespace
}  // namespace posemls
