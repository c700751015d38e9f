// The fit's per-chain report: the chains of a rig, the checks on each (inside, its own
// limb, reaching its limb's end) and the mirror retry of a failed chain.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "posemls/base/enum_names.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_ops.h"
#include "rig/rig_fit_internal.h"

namespace posemls {

using fit_detail::Vec3;

namespace {

std::vector<std::vector<int>> childrenOf(const Rig& rig) {
  std::vector<std::vector<int>> children(rig.handles.size());
  for (std::size_t h = 0; h < rig.handles.size(); ++h)
    if (rig.handles[h].parent >= 0) children[std::size_t(rig.handles[h].parent)].push_back(int(h));
  return children;
}

bool isAncestor(const Rig& rig, int ancestor, int h) {
  for (int at = rig.handles[std::size_t(h)].parent; at >= 0; at = rig.handles[std::size_t(at)].parent)
    if (at == ancestor) return true;
  return false;
}

/// One chain's own checks (inside, bones inside, reaching the limb's end), into `report`.
void checkOwn(const Rig& rig, const TriangleGrid& grid, float fraction, const std::vector<std::vector<int>>& children,
              ChainReport& report) {
  for (std::size_t i = 0; i < report.handles.size(); ++i) {
    const RigHandle& h = rig.handles[std::size_t(report.handles[i])];
    const bool point = h.type == HandleType::Point;
    if (i == 0 && !grid.contains(h.head)) report.failedJoints.push_back(h.name + (point ? "" : " head"));
    if (point) continue;
    if (!grid.contains(h.tail)) report.failedJoints.push_back(h.name + " tail");
    for (float f : {0.25f, 0.5f, 0.75f})
      if (!grid.contains(h.head + f * (h.tail - h.head))) {
        report.problems.push_back("bone " + h.name + " leaves the mesh between its joints");
        break;
      }
  }
  if (!report.failedJoints.empty()) {
    std::string joints;
    for (const std::string& j : report.failedJoints) joints += (joints.empty() ? "" : ", ") + j;
    report.problems.insert(report.problems.begin(),
                           "joint" + std::string(report.failedJoints.size() > 1 ? "s " : " ") + joints + " outside the mesh");
  }
  const RigHandle& last = rig.handles[std::size_t(report.handles.back())];
  if (children[std::size_t(report.handles.back())].empty() && last.type == HandleType::Ellipsoid && grid.contains(last.tail)) {
    const Vec3 d = last.tail - last.head;
    if (d.norm() > 0.0f) {
      const float length = d.norm(), expected = last.radius / fraction;
      const float limit = std::max(length, 3.0f * expected);
      const auto hit = grid.firstHit(last.tail, d.normalized(), 4.0f * limit);
      const float run = hit ? hit->t : 4.0f * limit;
      if (run > limit)
        report.problems.push_back("ends short of its limb's extremity (" + std::to_string(int(std::lround(run / length * 100))) +
                                  "% of " + last.name + "'s length more limb beyond it)");
    }
  }
}

/// Fails a leaf chain (an arm, a leg, a head, a tail) that lies in no limb: round the
/// middle of its longest bone the mesh reaches further than 0.6 of the chain's length in
/// most directions across the bone, as inside a ball or a block; a real limb, even a
/// bulky head, is narrower than that relative to its chain.
void checkInALimb(const Rig& rig, const TriangleGrid& grid, const std::vector<std::vector<int>>& children, ChainReport& report) {
  if (!children[std::size_t(report.handles.back())].empty()) return;
  float length = 0.0f, longest = 0.0f;
  const RigHandle* bone = nullptr;
  for (int h : report.handles) {
    const RigHandle& handle = rig.handles[std::size_t(h)];
    if (handle.type != HandleType::Ellipsoid) continue;
    const float l = (handle.tail - handle.head).norm();
    length += l;
    if (l > longest) longest = l, bone = &handle;
  }
  if (!bone || longest <= 0.0f) return;
  const Vec3 mid = 0.5f * (bone->head + bone->tail), axis = (bone->tail - bone->head) / longest;
  if (!grid.contains(mid)) return;  // reported as outside already
  const Vec3 u = axis.unitOrthogonal(), v = axis.cross(u);
  const float reach = 0.6f * length;
  int wide = 0;
  constexpr int kDirections = 8;
  for (int k = 0; k < kDirections; ++k) {
    const float angle = float(k) * 6.2831853f / float(kDirections);
    if (!grid.firstHit(mid, std::cos(angle) * u + std::sin(angle) * v, reach)) ++wide;
  }
  if (2 * wide <= kDirections) return;
  report.problems.insert(report.problems.begin(), "lies in no limb of its own: round " + bone->name +
                                                      " the mesh is wider than 0.6 of the chain's length "
                                                      "in " +
                                                      std::to_string(wide) + " of " + std::to_string(kDirections) +
                                                      " directions (a ball or a block?)");
  const std::string end = rig.handles[std::size_t(report.handles.back())].name + " tail";
  if (std::find(report.failedJoints.begin(), report.failedJoints.end(), end) == report.failedJoints.end())
    report.failedJoints.push_back(end);
}

/// Marks chains whose end joint lies in another chain's limb.
void checkSharing(const Rig& rig, float fraction, std::vector<ChainReport>& chains) {
  for (std::size_t a = 0; a < chains.size(); ++a) {
    const RigHandle& endA = rig.handles[std::size_t(chains[a].handles.back())];
    for (std::size_t b = 0; b < chains.size(); ++b) {
      if (a == b) continue;
      const int firstA = chains[a].handles.front(), firstB = chains[b].handles.front();
      if (isAncestor(rig, firstA, firstB) || isAncestor(rig, firstB, firstA)) continue;
      bool shares = false;
      const RigHandle& endB = rig.handles[std::size_t(chains[b].handles.back())];
      if ((endA.tail - endB.tail).norm() < 0.5f * (endA.radius + endB.radius)) shares = true;
      for (int hb : chains[b].handles) {
        const RigHandle& h = rig.handles[std::size_t(hb)];
        if (h.type == HandleType::Point) continue;
        // Inside the other bone's limb: nearer its axis than its expected cross-section radius.
        if (distanceToSegment(endA.tail, h.head, h.tail) < 0.8f * h.radius / fraction &&
            distanceToSegment(endA.tail, h.head, h.tail) < 0.8f * (endA.tail - endA.head).norm())
          shares = true;
      }
      if (shares)
        chains[a].problems.insert(chains[a].problems.begin(),
                                  "shares a limb with chain " + chains[b].name + ": its end " + endA.name + " tail lies in it");
      if (shares && std::find(chains[a].failedJoints.begin(), chains[a].failedJoints.end(), endA.name + " tail") ==
                        chains[a].failedJoints.end())
        chains[a].failedJoints.push_back(endA.name + " tail");
    }
  }
}

float chainLength(const Rig& rig, const ChainReport& chain) {
  float length = 0.0f;
  for (int h : chain.handles) length += (rig.handles[std::size_t(h)].tail - rig.handles[std::size_t(h)].head).norm();
  return length;
}

/// Compares each chain with its counterpart across the symmetry plane: one squeezed to
/// under half its counterpart's length ran into something else (an ear, the torso) and
/// fails; ends far from mirror images of each other only warn (a walking pose is asymmetric).
void checkCounterparts(const Rig& rig, std::vector<ChainReport>& chains) {
  for (ChainReport& chain : chains) {
    const std::string counterpart = counterpartName(rig, chain.handles.front());
    const auto other = std::find_if(chains.begin(), chains.end(), [&](const ChainReport& c) { return c.name == counterpart; });
    if (counterpart.empty() || other == chains.end() || &*other == &chain || other->handles.size() != chain.handles.size())
      continue;
    const float mine = chainLength(rig, chain), theirs = chainLength(rig, *other);
    const RigHandle& end = rig.handles[std::size_t(chain.handles.back())];
    if (mine < 0.5f * theirs) {
      chain.problems.insert(chain.problems.begin(), "squeezed to " + std::to_string(int(std::lround(100.0f * mine / theirs))) +
                                                        "% of the length of " + other->name +
                                                        ": it ran into another part of the mesh");
      if (std::find(chain.failedJoints.begin(), chain.failedJoints.end(), end.name + " tail") == chain.failedJoints.end())
        chain.failedJoints.push_back(end.name + " tail");
    } else if ((rig.symmetry.reflect(end.tail) - rig.handles[std::size_t(other->handles.back())].tail).norm() >
               0.5f * std::max(mine, theirs)) {
      chain.problems.push_back("not the mirror image of " + other->name + " (a pose, or a misplaced chain?)");
    }
  }
}

void settle(std::vector<ChainReport>& chains) {
  for (ChainReport& c : chains) {
    const bool failed = !c.failedJoints.empty();
    c.status = failed ? ChainStatus::Failed : c.problems.empty() ? ChainStatus::Placed : ChainStatus::Warnings;
  }
}

}  // namespace

namespace {
constexpr EnumName<ChainStatus> kChainStatusNames[] = {
    {ChainStatus::Failed, "failed"}, {ChainStatus::Placed, "placed"}, {ChainStatus::Warnings, "placed with warnings"}};
}  // namespace

const char* chainStatusName(ChainStatus status) { return enumName(kChainStatusNames, status); }

int FitResult::failedChains() const {
  return int(std::count_if(chains.begin(), chains.end(), [](const ChainReport& c) { return c.status == ChainStatus::Failed; }));
}
int FitResult::warningChains() const {
  return int(std::count_if(chains.begin(), chains.end(), [](const ChainReport& c) { return c.status == ChainStatus::Warnings; }));
}

std::vector<std::vector<int>> rigChains(const Rig& rig) {
  const auto children = childrenOf(rig);
  std::vector<std::vector<int>> chains;
  for (int h : parentFirstOrder(rig)) {
    const int parent = rig.handles[std::size_t(h)].parent;
    if (parent >= 0 && children[std::size_t(parent)].size() == 1) continue;  // continues its parent's chain
    std::vector<int> chain{h};
    while (children[std::size_t(chain.back())].size() == 1) chain.push_back(children[std::size_t(chain.back())].front());
    chains.push_back(std::move(chain));
  }
  return chains;
}

std::vector<ChainReport> checkRigChains(const Rig& rig, const TriangleGrid& grid, float radiusFraction) {
  const auto children = childrenOf(rig);
  std::vector<ChainReport> reports;
  for (auto& handles : rigChains(rig)) {
    ChainReport report;
    report.name = rig.handles[std::size_t(handles.front())].name;
    report.handles = std::move(handles);
    checkOwn(rig, grid, radiusFraction, children, report);
    checkInALimb(rig, grid, children, report);
    reports.push_back(std::move(report));
  }
  checkSharing(rig, radiusFraction, reports);
  checkCounterparts(rig, reports);
  settle(reports);
  return reports;
}

namespace fit_detail {

int mirrorFailedChains(Rig& rig, std::vector<ChainReport>& chains, const TriangleGrid& grid, float radiusFraction) {
  int fixed = 0;
  for (ChainReport& chain : chains) {
    if (chain.status != ChainStatus::Failed) continue;
    const std::string counterpart = counterpartName(rig, chain.handles.front());
    const auto other = std::find_if(chains.begin(), chains.end(), [&](const ChainReport& c) { return c.name == counterpart; });
    if (counterpart.empty() || other == chains.end() || other->status == ChainStatus::Failed ||
        other->handles.size() != chain.handles.size())
      continue;
    Rig trial = rig;
    for (std::size_t i = 0; i < chain.handles.size(); ++i) {
      const RigHandle& source = rig.handles[std::size_t(other->handles[i])];
      RigHandle& target = trial.handles[std::size_t(chain.handles[i])];
      target.head = rig.symmetry.reflect(source.head);
      target.tail = rig.symmetry.reflect(source.tail);
      target.radius = source.radius;
    }
    std::vector<ChainReport> checked = checkRigChains(trial, grid, radiusFraction);
    const auto mine = std::find_if(checked.begin(), checked.end(), [&](const ChainReport& c) { return c.name == chain.name; });
    if (mine == checked.end() || mine->status == ChainStatus::Failed) continue;
    rig = std::move(trial);
    for (ChainReport& c : checked) {
      const auto before = std::find_if(chains.begin(), chains.end(), [&](const ChainReport& b) { return b.name == c.name; });
      if (before != chains.end()) c.retry = before->retry;
    }
    mine->retry = "mirrored from " + other->name + " across the symmetry plane";
    chains = std::move(checked);
    ++fixed;
    return fixed + mirrorFailedChains(rig, chains, grid, radiusFraction);  // the list was replaced: start over
  }
  return fixed;
}

}  // namespace fit_detail
}  // namespace posemls
