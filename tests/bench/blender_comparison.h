#pragma once
// The quality benchmark's side-by-side table against Blender's automatic weights (issue 33):
// per character and pose, each compared setting and Blender's LBS and DQS with weight-free
// metrics (follow as posemls-cli rigidity, edge p95/p99, folds, collapsed triangles), and
// whether the setting is at least as good as both on every one.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/rig.h"
#include "standard_poses.h"

namespace posemls::bench {

struct PoseScore {
  double meanFollow = 0, worstFollow = 1;
  std::string worstPart;
  double edgeP95 = 0, edgeP99 = 0;
  std::size_t folds = 0, collapsed = 0;
};

/// The scores of `deformed` (the rest mesh's vertex order) posed by `pose`; `owners` (any
/// deformer of the same mesh and rig) says which handle owns each vertex, the same for
/// every method scored.
PoseScore scorePose(const Mesh& mesh, const Rig& rig, const Pose& pose, const std::vector<Eigen::Vector3f>& deformed,
                    const Deformer& owners);

/// Whether `a` is at least as good as `b` on every metric.
bool atLeastAsGood(const PoseScore& a, const PoseScore& b);

struct ComparedRow {
  std::string method;  ///< a setting's label, "Blender LBS" or "Blender DQS"
  PoseScore score;
};

struct ComparedPose {
  std::string character, pose;
  std::vector<ComparedRow> rows;  ///< the settings, then Blender LBS and DQS
};

/// Prints the table, then per setting how many poses it is at least as good as Blender on
/// (LBS and DQS both) and on which metrics it loses.
void printBlenderComparison(const std::vector<ComparedPose>& poses, const std::vector<std::string>& settings);

}  // namespace posemls::bench
