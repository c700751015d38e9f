// A rig's chains, their roles (from the handles' names, else their place in the rig), and
// the fit's check of a placed rig against the mesh's structure.

#include <algorithm>
#include <cstdio>
#include <cctype>
#include <cmath>
#include <string>

#include "posemls/base/enum_names.h"
#include "posemls/mesh/geometry.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_ops.h"
#include "rig/fit_internal.h"

namespace posemls {

namespace {

constexpr EnumName<ChainStatus> kChainStatusNames[] = {
    {ChainStatus::Failed, "failed"}, {ChainStatus::Placed, "placed"}, {ChainStatus::Warnings, "placed with warnings"}};
constexpr EnumName<ChainRole> kChainRoleNames[] = {{ChainRole::Body, "body"}, {ChainRole::Head, "head"},
                                                   {ChainRole::Tail, "tail"}, {ChainRole::Arm, "arm"},
                                                   {ChainRole::Leg, "leg"},   {ChainRole::Other, "other"}};

std::vector<std::vector<int>> childrenOf(const Rig& rig) {
  std::vector<std::vector<int>> children(rig.handles.size());
  for (std::size_t h = 0; h < rig.handles.size(); ++h)
    if (rig.handles[h].parent >= 0) children[std::size_t(rig.handles[h].parent)].push_back(int(h));
  return children;
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool contains(const std::string& name, std::initializer_list<const char*> words) {
  return std::any_of(words.begin(), words.end(), [&](const char* w) { return name.find(w) != std::string::npos; });
}

/// The role the names say: the first handle naming a part decides, head before limbs.
std::optional<ChainRole> roleByName(const Rig& rig, const std::vector<int>& chain) {
  bool head = false, tail = false, arm = false, leg = false, body = false;
  for (int h : chain) {
    const std::string n = lower(rig.handles[std::size_t(h)].name);
    head = head || contains(n, {"head", "skull", "nose", "jaw", "snout"});
    tail = tail || contains(n, {"tail"});
    arm = arm || contains(n, {"arm", "hand", "wrist", "finger", "shoulder", "clavicle", "elbow", "forepaw"});
    leg = leg || contains(n, {"thigh", "shin", "foot", "leg", "calf", "knee", "toe", "hoof", "hindpaw", "ankle"});
    body = body || contains(n, {"hip", "spine", "chest", "pelvis", "torso", "neck", "root", "body", "belly"});
  }
  if (head) return ChainRole::Head;
  if (tail) return ChainRole::Tail;
  if (arm) return ChainRole::Arm;
  if (leg) return ChainRole::Leg;
  if (body) return ChainRole::Body;
  return std::nullopt;
}

/// A leaf chain's role from where its end lies in the rig's rest layout (Y up, +Z forward,
/// symmetric about the rig's plane): at the bottom a leg, off the plane an arm, at the top
/// the head, behind the tail.
ChainRole roleByPlace(const Rig& rig, const std::vector<int>& chain) {
  float low = std::numeric_limits<float>::infinity(), high = -low;
  for (const RigHandle& h : rig.handles) low = std::min({low, h.head.y(), h.tail.y()}), high = std::max({high, h.head.y(), h.tail.y()});
  const float height = std::max(high - low, 1e-6f);
  const Eigen::Vector3f end = rig.handles[std::size_t(chain.back())].tail;
  if (end.y() - low < 0.15f * height) return ChainRole::Leg;
  if (std::abs(rig.symmetry.signedDistance(end)) > 0.15f * height) return ChainRole::Arm;
  if (high - end.y() < 0.2f * height) return ChainRole::Head;
  return end.z() < 0.0f ? ChainRole::Tail : ChainRole::Other;
}

std::string joint(const RigHandle& h, bool tail) { return h.name + (h.type == HandleType::Point ? "" : tail ? " tail" : " head"); }

void fail(ChainReport& report, const std::string& problem) {
  report.status = ChainStatus::Failed;
  report.problems.push_back(problem);
}

void warn(ChainReport& report, const std::string& problem) {
  if (report.status == ChainStatus::Placed) report.status = ChainStatus::Warnings;
  report.problems.push_back(problem);
}

std::string percent(float share) { return std::to_string(int(std::lround(100.0f * share))) + "%"; }

/// Every bone inside the mesh along its length: five points each (a point handle: itself).
/// A bone whose joints are inside and whose middle only grazes the surface (outside by
/// less than its radius: a thigh across the crease of a penguin's belly, a straight bone
/// along a thin curved tail) warns.
void checkInside(const Rig& rig, const TriangleGrid& grid, ChainReport& report) {
  for (int h : report.handles) {
    const RigHandle& handle = rig.handles[std::size_t(h)];
    int outside = 0, samples = 0;
    float farthest = 0.0f;
    bool jointOutside = false;
    for (int k = 0; k <= 4; ++k, ++samples) {
      if (handle.type == HandleType::Point && k > 0) break;
      const Eigen::Vector3f p = handle.head + (float(k) / 4.0f) * (handle.tail - handle.head);
      if (grid.contains(p)) continue;
      ++outside;
      float distance = 0.0f;
      grid.closestPoint(p, &distance);
      farthest = std::max(farthest, distance);
      if (k == 0 || k == 4 || handle.type == HandleType::Point) jointOutside = true;
      if (k == 0) report.failedJoints.push_back(joint(handle, false));
      if (k == 4) report.failedJoints.push_back(joint(handle, true));
    }
    if (outside == 0) continue;
    char by[48];
    std::snprintf(by, sizeof by, " (by %.3g)", double(farthest));
    const std::string where =
        " at " + std::to_string(outside) + " of its " + std::to_string(samples) + (samples == 1 ? " point" : " points") + by;
    if (!jointOutside && farthest < handle.radius)
      warn(report, "'" + handle.name + "' grazes the surface" + where);
    else
      fail(report, "'" + handle.name + "' leaves the mesh" + where);
  }
}

/// The extremity whose branch's first third holds `end`, or -1; `distance` gets how far
/// `end` is from the nearest branch centre of any extremity.
int extremityAt(const ShapeAnalysis& shape, const Eigen::Vector3f& end, float& distance) {
  int found = -1;
  distance = std::numeric_limits<float>::infinity();
  float best = distance;
  for (std::size_t i = 0; i < shape.extremities.size(); ++i) {
    const Extremity& e = shape.extremities[i];
    float nearest = (end - e.position).norm(), along = 0.0f, radius = 0.0f;
    for (const BranchSample& s : e.branch)
      if ((end - s.centre).norm() < nearest) nearest = (end - s.centre).norm(), along = s.distance, radius = s.radius;
    distance = std::min(distance, nearest);
    const bool inFirstThird = along <= std::max(e.length() / 3.0f, 2.0f * radius);
    const bool onAxis = nearest <= std::max(2.5f * radius, 0.06f * shape.height);
    if (inFirstThird && onAxis && nearest < best) best = nearest, found = int(i);
  }
  return found;
}

}  // namespace

const char* chainStatusName(ChainStatus status) { return enumName(kChainStatusNames, status); }
const char* chainRoleName(ChainRole role) { return enumName(kChainRoleNames, role); }

int FitResult::failedChains() const {
  return int(std::count_if(chains.begin(), chains.end(), [](const ChainReport& c) { return c.status == ChainStatus::Failed; }));
}
int FitResult::warningChains() const {
  return int(std::count_if(chains.begin(), chains.end(), [](const ChainReport& c) { return c.status == ChainStatus::Warnings; }));
}
bool FitResult::wantsMarkers() const {
  return failedChains() > 0 || frame.upConfidence < 0.2f || frame.forwardConfidence < 0.2f || !shapeProblem.empty();
}

std::vector<ChainReport> rigChains(const Rig& rig) {
  const auto children = childrenOf(rig);
  std::vector<ChainReport> chains;
  for (int h : parentFirstOrder(rig)) {
    const int parent = rig.handles[std::size_t(h)].parent;
    if (parent >= 0 && children[std::size_t(parent)].size() == 1) continue;  // continues its parent's chain
    ChainReport report;
    report.handles = {h};
    while (children[std::size_t(report.handles.back())].size() == 1)
      report.handles.push_back(children[std::size_t(report.handles.back())].front());
    report.name = rig.handles[std::size_t(h)].name;
    const bool leaf = children[std::size_t(report.handles.back())].empty();
    const std::optional<ChainRole> named = roleByName(rig, report.handles);
    report.role = named ? *named : leaf ? roleByPlace(rig, report.handles) : ChainRole::Body;
    if (!leaf && report.role != ChainRole::Body) report.role = ChainRole::Body;  // limbs end in leaves
    const HandleSide side = handleSide(rig, report.handles.back());
    report.side = side == HandleSide::Left ? 1 : side == HandleSide::Right ? -1 : 0;
    chains.push_back(std::move(report));
  }
  return chains;
}

bool fit_detail::roleFits(ChainRole role, const Extremity& e, bool quadruped) {
  switch (role) {
    case ChainRole::Head: return e.role == ExtremityRole::Head;
    case ChainRole::Tail: return e.role == ExtremityRole::Tail;
    case ChainRole::Leg: return e.role == ExtremityRole::Foot && (!quadruped || !e.front);
    case ChainRole::Arm: return e.role == ExtremityRole::Hand || (quadruped && e.role == ExtremityRole::Foot && e.front);
    default: return false;
  }
}

std::string fit_detail::describe(const Extremity& e) {
  std::string text = extremityRoleName(e.role);
  if (e.side != 0) text += e.side > 0 ? ", left" : ", right";
  if (e.role == ExtremityRole::Foot && e.front) text += ", front";
  return text;
}

std::vector<ChainReport> checkRigChains(const Rig& rig, const ShapeAnalysis& shape, const TriangleGrid& grid) {
  std::vector<ChainReport> chains = rigChains(rig);
  const bool quadruped = fit_detail::isQuadruped(shape);
  const bool hasHead = std::any_of(shape.extremities.begin(), shape.extremities.end(),
                                   [](const Extremity& e) { return e.role == ExtremityRole::Head; });
  std::vector<int> endsAt(chains.size(), -1);
  for (std::size_t c = 0; c < chains.size(); ++c) {
    ChainReport& report = chains[c];
    checkInside(rig, grid, report);
    const bool limb = report.role == ChainRole::Head || report.role == ChainRole::Tail || report.role == ChainRole::Arm ||
                      report.role == ChainRole::Leg;
    if (limb && !shape.problem.empty()) {
      fail(report, shape.problem);
      continue;
    }
    if (limb) {
      const RigHandle& last = rig.handles[std::size_t(report.handles.back())];
      float distance = 0.0f;
      const int e = extremityAt(shape, last.tail, distance);
      if (e < 0 && report.role == ChainRole::Head && !hasHead) {
        warn(report, "the mesh shows no head of its own: laid up to the top of the body");
      } else if (e < 0) {
        fail(report, "ends at no extremity of the mesh (" + std::to_string(distance) + " from the nearest limb's axis)");
        report.failedJoints.push_back(joint(last, true));
      } else {
        endsAt[c] = e;
        const Extremity& tip = shape.extremities[std::size_t(e)];
        report.extremity = fit_detail::describe(tip);
        if (!fit_detail::roleFits(report.role, tip, quadruped))
          fail(report, std::string("ends at the ") + fit_detail::describe(tip) + ", not at a " + chainRoleName(report.role) +
                           "'s extremity");
      }
    }
    if (report.side != 0) {
      float mean = 0.0f;
      for (int h : report.handles) {
        const RigHandle& handle = rig.handles[std::size_t(h)];
        mean += 0.5f * (rig.symmetry.signedDistance(handle.head) + rig.symmetry.signedDistance(handle.tail));
      }
      mean /= float(report.handles.size());
      if (mean * float(report.side) < -0.01f * std::max(shape.height, 1e-6f))
        fail(report, std::string("lies on the ") + (report.side > 0 ? "right" : "left") + " side of the symmetry plane, though it is a " +
                         (report.side > 0 ? "left" : "right") + " chain");
    }
  }
  // No two chains at one extremity.
  for (std::size_t a = 0; a < chains.size(); ++a)
    for (std::size_t b = a + 1; b < chains.size(); ++b)
      if (endsAt[a] >= 0 && endsAt[a] == endsAt[b]) {
        fail(chains[a], "shares its extremity (" + chains[a].extremity + ") with '" + chains[b].name + "'");
        fail(chains[b], "shares its extremity (" + chains[b].extremity + ") with '" + chains[a].name + "'");
      }
  // Mirror counterparts of about the same length.
  for (ChainReport& report : chains) {
    if (report.side == 0) continue;
    const int other = rig.find(counterpartName(rig, report.handles.front()));
    const auto mirror = std::find_if(chains.begin(), chains.end(), [&](const ChainReport& c) { return c.handles.front() == other; });
    if (mirror == chains.end()) continue;
    const float mine = fit_detail::chainLength(rig, report.handles), theirs = fit_detail::chainLength(rig, mirror->handles);
    if (theirs > 0.0f && mine > 1.35f * theirs)
      warn(report, "is " + percent(mine / theirs - 1.0f) + " longer than its mirror '" + mirror->name + "'");
  }
  return chains;
}

}  // namespace posemls
