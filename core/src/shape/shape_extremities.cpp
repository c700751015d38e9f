// The extremities of a shape: local maxima of the average geodesic distance (AGD), and
// each one's branch, the rings of equal geodesic distance from the tip.

#include <algorithm>
#include <cmath>
#include <numeric>

#include "posemls/base/errors.h"
#include "shape/shape_internal.h"

namespace posemls::shape_detail {

std::vector<char> mainComponent(const ShapeGraph& graph) {
  const std::size_t n = graph.nodeCount();
  std::vector<int> label(n, -1);
  std::vector<std::uint64_t> weightOf;
  std::vector<std::uint32_t> stack;
  for (std::uint32_t start = 0; start < n; ++start) {
    if (label[start] >= 0) continue;
    const int id = int(weightOf.size());
    weightOf.push_back(0);
    label[start] = id;
    stack.assign(1, start);
    while (!stack.empty()) {
      const std::uint32_t u = stack.back();
      stack.pop_back();
      weightOf[std::size_t(id)] += graph.weight[u];
      for (std::uint32_t v : graph.neighboursOf(u))
        if (label[v] < 0) label[v] = id, stack.push_back(v);
    }
  }
  std::vector<char> inBody(n, 0);
  if (weightOf.empty()) return inBody;
  const int main = int(std::max_element(weightOf.begin(), weightOf.end()) - weightOf.begin());
  for (std::size_t i = 0; i < n; ++i) inBody[i] = label[i] == main;
  return inBody;
}

std::vector<float> averageGeodesicDistance(const ShapeGraph& graph, const std::vector<char>& inBody, int sources,
                                           float& diameter, const ProgressCallback& progress) {
  const std::size_t n = graph.nodeCount();
  std::vector<float> sum(n, 0.0f), nearest(n, std::numeric_limits<float>::infinity());
  diameter = 0.0f;
  std::uint32_t next = std::uint32_t(std::find(inBody.begin(), inBody.end(), 1) - inBody.begin());
  if (next >= n) return sum;
  const int count = std::max(sources, 1);
  for (int s = 0; s < count; ++s) {
    const std::uint32_t source = next;
    const std::vector<float> d = graphDistances(graph, std::span(&source, 1));
    float farthest = -1.0f;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (!inBody[i]) continue;
      sum[i] += d[i];
      diameter = std::max(diameter, d[i]);
      nearest[i] = std::min(nearest[i], d[i]);
      if (nearest[i] > farthest) farthest = nearest[i], next = i;  // farthest-point sampling
    }
    if (progress && !progress(0.1 + 0.5 * double(s + 1) / double(count))) throw Cancelled();
  }
  for (float& value : sum) value /= float(count);
  return sum;
}

std::vector<Extremity> findExtremities(const ShapeAnalysis& shape, std::uint32_t centreNode, const ShapeOptions& options) {
  const ShapeGraph& graph = shape.graph;
  const std::vector<float>& agd = shape.agd;
  const std::size_t n = graph.nodeCount();
  float low = std::numeric_limits<float>::infinity(), high = 0.0f;
  for (std::size_t i = 0; i < n; ++i)
    if (shape.inBody[i]) low = std::min(low, agd[i]), high = std::max(high, agd[i]);
  if (!(high > low)) return {};
  // Candidates: nodes at least as far (on average) as every neighbour, farthest first.
  std::vector<std::uint32_t> candidates;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!shape.inBody[i]) continue;
    bool peak = true;
    for (std::uint32_t j : graph.neighboursOf(i)) peak = peak && agd[i] >= agd[j];
    if (peak) candidates.push_back(i);
  }
  std::sort(candidates.begin(), candidates.end(), [&](std::uint32_t a, std::uint32_t b) { return agd[a] > agd[b]; });
  // A tip is the farthest within its geodesic ball: accepted tips suppress their balls.
  const float radius = options.tipRadius * shape.diameter;
  std::vector<char> suppressed(n, 0);
  std::vector<Extremity> tips;
  for (std::uint32_t c : candidates) {
    const float strength = (agd[c] - low) / (high - low);
    if (strength < options.minStrength || agd[c] < options.minProtrusion * low) break;
    if (suppressed[c]) continue;
    const std::vector<float> ball = graphDistances(graph, std::span(&c, 1), nullptr, radius);
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(ball[i])) suppressed[i] = 1;
    Extremity tip;
    tip.node = c;
    tip.position = graph.positions[c];
    tip.strength = strength;
    tip.branch = traceBranch(shape, c, centreNode);
    tips.push_back(std::move(tip));
    if (tips.size() >= 32) break;  // a spiky ball is not a character
  }
  // Tips of one limb (two claws of a foot, a heel, the fingers of a hand, ears beside a
  // nose): geodesically closer to a stronger tip than half their limbs' length, or than a
  // 0.45 of their way to the body's centre (a heel's branch may end early, at the foot).
  // The stronger one stands for the limb.
  std::vector<Extremity> limbs;
  std::vector<float> toCentre;
  for (Extremity& tip : tips) {
    const std::vector<float> d = graphDistances(graph, std::span(&tip.node, 1));
    const float mine = centreNode < d.size() ? d[centreNode] : 0.0f;
    bool sameLimb = false;
    for (std::size_t k = 0; k < limbs.size() && !sameLimb; ++k)
      sameLimb = d[limbs[k].node] < 0.5f * std::min(limbs[k].length(), tip.length()) ||
                 d[limbs[k].node] < 0.45f * std::min(toCentre[k], mine);
    if (sameLimb) continue;
    limbs.push_back(std::move(tip));
    toCentre.push_back(mine);
  }
  return limbs;
}

namespace {

/// A band of geodesic distance from the tip: its largest piece's centroid and mean radius
/// (past a fork the band also crosses the other limbs: the body's ring is the largest),
/// and the whole band's mean radius about its own centroid.
struct Band {
  BranchSample ring;
  float bandRadius = 0.0f;
};

float meanRadius(const ShapeGraph& graph, std::span<const std::uint32_t> nodes, Eigen::Vector3f& centre) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::uint32_t u : nodes) sum += graph.positions[u].cast<double>();
  centre = (sum / double(nodes.size())).cast<float>();
  double spread = 0.0;
  for (std::uint32_t u : nodes) spread += (graph.positions[u] - centre).norm();
  return float(spread / double(nodes.size()));
}

Band bandOf(const ShapeGraph& graph, const std::vector<std::uint32_t>& order, std::size_t begin, std::size_t end,
            const std::vector<float>& d, std::vector<int>& mark, int stamp) {
  for (std::size_t k = begin; k < end; ++k) mark[order[k]] = stamp;
  std::vector<std::uint32_t> piece, largest, stack;
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t start = order[k];
    if (mark[start] != stamp) continue;
    piece.clear();
    mark[start] = -stamp;
    stack.assign(1, start);
    while (!stack.empty()) {
      const std::uint32_t u = stack.back();
      stack.pop_back();
      piece.push_back(u);
      for (std::uint32_t v : graph.neighboursOf(u))
        if (mark[v] == stamp) mark[v] = -stamp, stack.push_back(v);
    }
    if (piece.size() > largest.size()) largest.swap(piece);
  }
  Band band;
  double distance = 0.0;
  for (std::uint32_t u : largest) distance += d[u];
  band.ring.distance = float(distance / double(largest.size()));
  band.ring.radius = meanRadius(graph, largest, band.ring.centre);
  Eigen::Vector3f whole;
  band.bandRadius = meanRadius(graph, std::span(order).subspan(begin, end - begin), whole);
  return band;
}

}  // namespace

std::vector<BranchSample> traceBranch(const ShapeAnalysis& shape, std::uint32_t tip, std::uint32_t centreNode) {
  const ShapeGraph& graph = shape.graph;
  const std::vector<float> d = graphDistances(graph, std::span(&tip, 1));
  const float toCentre = centreNode < d.size() ? d[centreNode] : 0.0f;
  // A little past the centre, so the body's rings there are whole.
  std::vector<std::uint32_t> order;
  for (std::uint32_t i = 0; i < graph.nodeCount(); ++i)
    if (shape.inBody[i] && std::isfinite(d[i]) && d[i] <= 1.3f * toCentre) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return d[a] < d[b]; });
  // Rings about three cells wide from the tip to the body's centre.
  const float width = std::max(3.0f * graph.cellSize, shape.diameter / 100.0f);
  std::vector<int> mark(graph.nodeCount(), 0);
  std::vector<BranchSample> rings;
  std::vector<float> bandRadii;
  int stamp = 1;
  for (std::size_t begin = 0; begin < order.size();) {
    const float top = d[order[begin]] + width;
    std::size_t end = begin;
    while (end < order.size() && d[order[end]] < top) ++end;
    const Band band = bandOf(graph, order, begin, end, d, mark, ++stamp);
    rings.push_back(band.ring);
    bandRadii.push_back(band.bandRadius);
    begin = end;
  }
  std::size_t centre = rings.size();
  while (centre > 0 && rings[centre - 1].distance > toCentre) --centre;
  if (centre < 3) {
    rings.resize(centre);
    return rings;
  }
  // The limb meets the body where, coming out from the centre, the bands first narrow to
  // under half the body's own (the median of those round the centre) two bands in a row:
  // a hand's fingers or a foot's heel do not end it early, a thick upper arm still
  // belongs to the arm. Whole bands: past the fork a band's largest piece may be small.
  std::vector<float> body;
  for (std::size_t k = 0; k < rings.size(); ++k)
    if (rings[k].distance > 0.8f * toCentre) body.push_back(bandRadii[k]);
  std::nth_element(body.begin(), body.begin() + std::ptrdiff_t(body.size() / 2), body.end());
  const float bodyRadius = body.empty() ? bandRadii[centre - 1] : body[body.size() / 2];
  std::size_t root = centre - 1;
  while (root > 0 && !(bandRadii[root] < 0.5f * bodyRadius && bandRadii[root - 1] < 0.5f * bodyRadius)) --root;
  // A thin limb leaving a broad body (a tail at the rump) ends where its ring's radius
  // jumps: rings past that are crescents on the body, their centres outside it. Only in
  // the branch's outer half, so a hand's thumb does not cut the arm at the palm.
  for (std::size_t k = 1; k <= root; ++k)
    if (rings[k].distance > 0.5f * rings[root].distance && rings[k].radius > 1.6f * rings[k - 1].radius) {
      root = k - 1;
      break;
    }
  rings.resize(root + 1);
  return rings;
}

}  // namespace posemls::shape_detail
