#include "blender_comparison.h"

#include <cstdio>
#include <map>

#include "posemls/mls/deformation_metrics.h"
#include "posemls/mls/rigidity_report.h"
#include "posemls/rig/pose.h"

namespace posemls::bench {

PoseScore scorePose(const Mesh& mesh, const Rig& rig, const Pose& pose, const std::vector<Eigen::Vector3f>& deformed,
                    const Deformer& owners) {
  const RigidityReport report =
      rigidityReport(mesh, deformed, owners.handles(), globalTransforms(rig, pose), owners.weights());
  PoseScore s;
  s.meanFollow = report.meanFollow();
  for (const PartRigidity& p : report.parts)
    if (p.follow < s.worstFollow) s.worstFollow = p.follow, s.worstPart = p.handle;
  s.edgeP95 = report.edgeChangeP95;
  s.edgeP99 = report.edgeChangeP99;
  const TriangleDamage damage = triangleDamage(mesh.positions, deformed, mesh.triangles);
  s.folds = damage.folded;
  s.collapsed = damage.collapsed;
  return s;
}

namespace {

// The metrics on which `a` is worse than `b` (follow to a tenth of a percent, edges to 1e-4).
std::vector<std::string> losses(const PoseScore& a, const PoseScore& b) {
  std::vector<std::string> out;
  if (a.meanFollow < b.meanFollow - 5e-4) out.push_back("mean follow");
  if (a.worstFollow < b.worstFollow - 5e-4) out.push_back("worst part");
  if (a.edgeP95 > b.edgeP95 + 1e-4) out.push_back("edge p95");
  if (a.edgeP99 > b.edgeP99 + 1e-4) out.push_back("edge p99");
  if (a.folds > b.folds) out.push_back("folds");
  if (a.collapsed > b.collapsed) out.push_back("collapsed");
  return out;
}

}  // namespace

bool atLeastAsGood(const PoseScore& a, const PoseScore& b) { return losses(a, b).empty(); }

void printBlenderComparison(const std::vector<ComparedPose>& poses, const std::vector<std::string>& settings) {
  std::printf(
      "\nAgainst Blender's automatic weights (bone heat; the same bones, poses and vertex order; follow over\n"
      "the parts PoseMLS's default assigns; folds and collapsed need no weights)\n"
      "| character | pose | method | mean follow | worst part | edge p95 | edge p99 | folds | collapsed |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  for (const ComparedPose& p : poses)
    for (const ComparedRow& r : p.rows)
      std::printf("| %s | %s | %s | %.1f%% | %.1f%% (%s) | %.3f | %.3f | %zu | %zu |\n", p.character.c_str(), p.pose.c_str(),
                  r.method.c_str(), 100 * r.score.meanFollow, 100 * r.score.worstFollow, r.score.worstPart.c_str(),
                  r.score.edgeP95, r.score.edgeP99, r.score.folds, r.score.collapsed);
  std::printf("\n| setting | poses at least as good as Blender LBS and DQS | losses (metric: poses) |\n|---|---|---|\n");
  for (std::size_t s = 0; s < settings.size(); ++s) {
    std::size_t wins = 0;
    std::map<std::string, int> lost;
    for (const ComparedPose& p : poses) {
      const std::size_t n = p.rows.size();
      std::vector<std::string> l = losses(p.rows[s].score, p.rows[n - 2].score);
      for (const std::string& m : losses(p.rows[s].score, p.rows[n - 1].score)) l.push_back(m);
      std::map<std::string, int> once;
      for (const std::string& m : l) once[m] = 1;
      for (const auto& [m, one] : once) lost[m] += one;
      wins += l.empty();
    }
    std::string list;
    for (const auto& [m, count] : lost) list += (list.empty() ? "" : ", ") + m + ": " + std::to_string(count);
    std::printf("| %s | %zu of %zu | %s |\n", settings[s].c_str(), wins, poses.size(), list.empty() ? "none" : list.c_str());
  }
}

}  // namespace posemls::bench
