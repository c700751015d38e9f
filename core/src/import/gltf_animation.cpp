// A glTF file's animations as clips of an imported skin's rig: every channel sampled at
// each frame (linear, step or cubic spline, as the glTF spec defines them), the joints'
// world transforms composed down the scene, and each bone's skinning transform turned
// into the rig's local transform at that frame.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "import/gltf_scene.h"
#include "posemls/base/errors.h"
#include "posemls/import/gltf_skin.h"
#include "posemls/mesh/geometry.h"

namespace posemls::import_detail {

namespace {

[[noreturn]] void fail(const SkinnedScene& scene, const std::string& problem) { throw MeshIoError(scene.context + ": " + problem); }

enum class Path { Translation, Rotation, Scale };

/// One sampler with its times and values (VEC3, or VEC4 for rotations).
struct Sampler {
  std::vector<float> times;
  std::vector<float> values;  ///< per key: width values; for a cubic spline: in-tangent, value, out-tangent
  int width = 3;
  enum { Linear, Step, Cubic } mode = Linear;

  const float* at(std::size_t key, int part) const {
    return values.data() + (mode == Cubic ? (3 * key + std::size_t(part)) : key) * std::size_t(width);
  }

  /// The value at time t: held before the first key and after the last.
  Eigen::Vector4d sample(double t) const {
    Eigen::Vector4d out = Eigen::Vector4d::Zero();
    const auto load = [&](const float* p) {
      Eigen::Vector4d v = Eigen::Vector4d::Zero();
      for (int c = 0; c < width; ++c) v[c] = p[c];
      return v;
    };
    const std::size_t n = times.size();
    if (t <= times.front() || n == 1) return load(at(0, 1));
    if (t >= times.back()) return load(at(n - 1, 1));
    const std::size_t k = std::size_t(std::upper_bound(times.begin(), times.end(), float(t)) - times.begin()) - 1;
    const double t0 = times[k], t1 = times[k + 1], dt = t1 - t0;
    const double s = dt > 0.0 ? (t - t0) / dt : 0.0;
    const Eigen::Vector4d v0 = load(at(k, 1)), v1 = load(at(k + 1, 1));
    if (mode == Step) return v0;
    if (mode == Cubic) {
      const Eigen::Vector4d b0 = load(at(k, 2)), a1 = load(at(k + 1, 0));
      const double s2 = s * s, s3 = s2 * s;
      out = (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * dt * b0 + (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * dt * a1;
      return out;
    }
    if (width == 4) {  // rotations: slerp the short way
      const Eigen::Quaterniond q0(v0[3], v0[0], v0[1], v0[2]), q1(v1[3], v1[0], v1[1], v1[2]);
      const Eigen::Quaterniond q = q0.normalized().slerp(s, q1.normalized());
      return {q.x(), q.y(), q.z(), q.w()};
    }
    return (1.0 - s) * v0 + s * v1;
  }
};

struct Channel {
  int node;
  Path path;
  Sampler sampler;
};

Sampler readSampler(const SkinnedScene& scene, const tinygltf::AnimationSampler& source, int width, const std::string& what) {
  const tinygltf::Model& model = *scene.model;
  Sampler s;
  s.width = width;
  if (source.interpolation == "STEP") s.mode = Sampler::Step;
  else if (source.interpolation == "CUBICSPLINE")
    s.mode = Sampler::Cubic;
  else if (!source.interpolation.empty() && source.interpolation != "LINEAR")
    fail(scene, what + ": interpolation '" + source.interpolation + "' (expected LINEAR, STEP or CUBICSPLINE)");
  s.times = detail::readFloatAccessor(model, source.input, TINYGLTF_TYPE_SCALAR, what + " input", scene.context);
  if (s.times.empty()) fail(scene, what + ": no keys");
  for (std::size_t k = 0; k < s.times.size(); ++k)
    if (!std::isfinite(s.times[k]) || s.times[k] < 0.0f || (k > 0 && !(s.times[k] > s.times[k - 1])))
      fail(scene, what + ": key time " + std::to_string(k) + " is not finite, >= 0 and after the one before");
  s.values = detail::readFloatAccessor(model, source.output, width == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                                       what + " output", scene.context);
  const std::size_t expected = s.times.size() * std::size_t(width) * (s.mode == Sampler::Cubic ? 3 : 1);
  if (s.values.size() != expected)
    fail(scene, what + ": " + std::to_string(s.values.size() / std::size_t(width)) + " output values for " +
                    std::to_string(s.times.size()) + " key times");
  for (float v : s.values)
    if (!std::isfinite(v)) fail(scene, what + ": a value is not finite");
  return s;
}

/// The node's rest local transform as translation, rotation and scale (a matrix node
/// cannot be animated: its matrix stays whole).
struct Trs {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  bool matrix = false;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d compose() const {
    if (matrix) return m;
    Eigen::Affine3d a = Eigen::Affine3d::Identity();
    a.translate(t).rotate(r.normalized()).scale(s);
    return a.matrix();
  }
};

Trs restTrs(const tinygltf::Node& node, const Eigen::Matrix4d& local) {
  Trs trs;
  if (!node.matrix.empty()) {
    trs.matrix = true;
    trs.m = local;
    return trs;
  }
  if (node.translation.size() == 3) trs.t = {node.translation[0], node.translation[1], node.translation[2]};
  if (node.rotation.size() == 4) trs.r = Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized();
  if (node.scale.size() == 3) trs.s = {node.scale[0], node.scale[1], node.scale[2]};
  return trs;
}

std::string uniqueClipName(const std::string& base, std::set<std::string>& taken) {
  std::string name = base;
  for (int k = 2; !taken.insert(name).second; ++k) name = base + "." + std::to_string(k);
  return name;
}

}  // namespace

bool forEachAnimationFrame(const SkinnedScene& scene, std::size_t a, double fps, std::vector<std::string>& notes,
                           const FrameVisitor& atFrame) {
  const tinygltf::Model& model = *scene.model;
  std::vector<Trs> rest(model.nodes.size());
  for (const auto& n : scene.order)
    rest[std::size_t(n.node)] = restTrs(model.nodes[std::size_t(n.node)], detail::nodeLocalTransform(model, n.node, scene.context));
  const tinygltf::Animation& animation = model.animations.at(a);
  const std::string label = "animation " + std::to_string(a);
  std::vector<Channel> channels;
  std::size_t weights = 0;
  for (std::size_t c = 0; c < animation.channels.size(); ++c) {
    const tinygltf::AnimationChannel& channel = animation.channels[c];
    const std::string what = label + " channel " + std::to_string(c);
    if (channel.target_node < 0 || channel.target_node >= int(model.nodes.size()))
      fail(scene, what + " aims at node " + std::to_string(channel.target_node) + ", which does not exist");
    if (channel.sampler < 0 || channel.sampler >= int(animation.samplers.size()))
      fail(scene, what + " uses sampler " + std::to_string(channel.sampler) + ", which does not exist");
    Path path;
    if (channel.target_path == "translation") path = Path::Translation;
    else if (channel.target_path == "rotation")
      path = Path::Rotation;
    else if (channel.target_path == "scale")
      path = Path::Scale;
    else {
      ++weights;  // "weights": morph targets, which the rig does not have
      continue;
    }
    if (!scene.inScene[std::size_t(channel.target_node)]) continue;  // moves nothing that is drawn
    channels.push_back({channel.target_node, path,
                        readSampler(scene, animation.samplers[std::size_t(channel.sampler)], path == Path::Rotation ? 4 : 3, what)});
  }
  if (weights > 0) notes.push_back(label + ": " + std::to_string(weights) + " morph-weight channels left out");
  if (channels.empty()) {
    notes.push_back(label + ": no channel moves the scene; no clip");
    return false;
  }
  double end = 0.0;
  for (const Channel& c : channels) end = std::max(end, double(c.sampler.times.back()));
  const double frames = std::ceil(end * fps - 1e-6);
  if (frames > kMaxImportedFrames)
    fail(scene, label + " lasts " + std::to_string(end) + " s: more than " + std::to_string(std::size_t(kMaxImportedFrames)) +
                    " frames at " + std::to_string(fps) + " fps");
  const double endFrame = std::max(frames, 1.0);
  std::vector<Eigen::Matrix4d> world(model.nodes.size(), Eigen::Matrix4d::Identity());
  for (double frame = 0.0; frame <= endFrame; frame += 1.0) {
    std::vector<Trs> now = rest;
    const double t = frame / fps;
    for (const Channel& c : channels) {
      const Eigen::Vector4d v = c.sampler.sample(t);
      Trs& trs = now[std::size_t(c.node)];
      if (trs.matrix) continue;  // the spec forbids animating a matrix node
      if (c.path == Path::Translation) trs.t = v.head<3>();
      else if (c.path == Path::Scale)
        trs.s = v.head<3>();
      else
        trs.r = Eigen::Quaterniond(v[3], v[0], v[1], v[2]).normalized();
    }
    for (const auto& n : scene.order)
      world[std::size_t(n.node)] = (n.parent >= 0 ? world[std::size_t(n.parent)] : Eigen::Matrix4d::Identity()) * now[std::size_t(n.node)].compose();
    atFrame(frame, endFrame, world);
  }
  return true;
}

std::vector<Clip> sampleAnimations(const SkinnedScene& scene, const Rig& rig, double fps, std::vector<std::string>& notes) {
  const tinygltf::Model& model = *scene.model;
  // Skinning maps in the working frame: S_j = F W_j IBM_j M^-1 F^-1.
  const Eigen::Matrix4d toMesh = scene.meshWorld.inverse() * scene.frame.inverse();
  std::vector<Clip> clips;
  std::set<std::string> names;
  for (std::size_t a = 0; a < model.animations.size(); ++a) {
    const tinygltf::Animation& animation = model.animations[a];
    Clip clip;
    clip.name = animation.name.empty() ? "animation_" + std::to_string(a) : animation.name;
    clip.fps = fps;
    clip.startFrame = 0.0;
    clip.loop = true;
    std::vector<Eigen::Affine3f> globals(rig.handles.size());
    Pose pose = Pose::rest(rig.handles.size());
    const bool sampled = forEachAnimationFrame(scene, a, fps, notes, [&](double frame, double endFrame, const std::vector<Eigen::Matrix4d>& world) {
      clip.endFrame = endFrame;
      for (std::size_t j = 0; j < rig.handles.size(); ++j)
        globals[j] = Eigen::Affine3f((scene.frame * world[std::size_t(scene.joints[j])] * scene.inverseBind[j] * toMesh).cast<float>());
      for (std::size_t j = 0; j < rig.handles.size(); ++j) {
        const int parent = rig.handles[j].parent;
        const Eigen::Affine3f local = parent >= 0 ? globals[std::size_t(parent)].inverse() * globals[j] : globals[j];
        pose.locals[j] = localTransformOf(rig.handles[j], local);
      }
      insertPoseKeys(clip, rig, pose, frame, {}, ChannelSet{}, Interpolation::Linear);
    });
    if (!sampled) continue;
    clip.name = uniqueClipName(clip.name, names);
    clips.push_back(std::move(clip));
  }
  return clips;
}

}  // namespace posemls::import_detail
