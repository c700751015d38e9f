#pragma once
// The gltf_scene fuzz target's input (issue 36): not the file's bytes but the choices that
// build a glTF from valid parts, so that the fuzzer explores structure, which byte
// mutations of JSON almost never reach (byte 0 picks the graph's shape, byte 1 the buffer's
// URI; a 0 is the valid choice everywhere, so all zeros is a one-node mesh): node graphs (children lists with repeats, cycles,
// chains thousands deep, roots listed twice), scenes, skins (joints, inverse bind
// matrices), animations (channels aimed anywhere, samplers, interpolations), buffer and
// image URIs (data:, beside the file, missing, `..` out of the folder, absolute, a FIFO, a
// symlink out), accessors and buffer views (counts, types, offsets, strides) and special
// float values patched into the binary data. Every byte read past the input is 0, so any
// input builds a file.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace posemls::fuzz {

/// The input's bytes as a stream of choices.
class Choices {
 public:
  explicit Choices(std::string_view bytes) : bytes_(bytes) {}
  unsigned byte() { return at_ < bytes_.size() ? static_cast<unsigned char>(bytes_[at_++]) : 0u; }
  /// 0 .. n-1 (0 for n = 0).
  unsigned below(unsigned n) { return n ? byte() % n : 0u; }
  bool coin() { return byte() & 1u; }
  /// One of `options`.
  template <class T, std::size_t N>
  const T& pick(const std::array<T, N>& options) { return options[below(unsigned(N))]; }
  /// A node index: any of the `count` nodes, or one just outside (-1, count).
  int index(int count) { return int(below(unsigned(count) + 2u)) - 1; }

 private:
  std::string_view bytes_;
  std::size_t at_ = 0;
};

/// The binary data every accessor reads (`data:` URI, or input.bin beside the file).
struct SceneBlob {
  static constexpr std::size_t kPositions = 0, kIndices = 48, kInverseBind = 64, kTimes = 576, kRotations = 592, kTranslations = 784,
                               kSize = 928;
  std::vector<unsigned char> bytes = std::vector<unsigned char>(kSize, 0);

  SceneBlob() {
    const float positions[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    std::memcpy(bytes.data() + kPositions, positions, sizeof positions);
    const std::uint16_t indices[6] = {0, 1, 2, 0, 2, 3};
    std::memcpy(bytes.data() + kIndices, indices, sizeof indices);
    for (int m = 0; m < 8; ++m)
      for (int d = 0; d < 4; ++d) put(kInverseBind + std::size_t(m * 16 + d * 5) * 4, 1.0f);
    for (int k = 0; k < 4; ++k) put(kTimes + std::size_t(k) * 4, 0.5f * float(k));
    for (int k = 0; k < 12; ++k) put(kRotations + std::size_t(k * 4 + 3) * 4, 1.0f);  // identity quaternions
    for (int k = 0; k < 36; ++k) put(kTranslations + std::size_t(k) * 4, 0.1f * float(k % 7));
  }
  void put(std::size_t at, float value) { std::memcpy(bytes.data() + at, &value, sizeof value); }
  std::string base64() const {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
      const unsigned n = (unsigned(bytes[i]) << 16) | (i + 1 < bytes.size() ? unsigned(bytes[i + 1]) << 8 : 0u) |
                         (i + 2 < bytes.size() ? unsigned(bytes[i + 2]) : 0u);
      out += digits[(n >> 18) & 63];
      out += digits[(n >> 12) & 63];
      out += i + 1 < bytes.size() ? digits[(n >> 6) & 63] : '=';
      out += i + 2 < bytes.size() ? digits[n & 63] : '=';
    }
    return out;
  }
};

/// The glTF JSON the choices build (the side files it may name are the harness's:
/// input.bin, pipe.bin a FIFO, link.bin a symlink out of the folder, ../outside.bin).
inline std::string buildGltfScene(std::string_view input) {
  Choices c(input);
  using nlohmann::json;
  static constexpr float kNan = std::numeric_limits<float>::quiet_NaN(), kInf = std::numeric_limits<float>::infinity();
  static const std::array<float, 10> values = {0.0f, 1.0f, -1.0f, 0.5f, 2.0f, 1e38f, -1e38f, kNan, kInf, 1e-40f};
  const auto number = [&] {
    const float v = c.pick(values);
    return std::isfinite(v) ? json(v) : json(v > 0 ? "inf" : "nan");  // JSON has no NaN: a string where a number goes
  };

  const unsigned shape = c.byte();
  static const std::array<const char*, 9> uris = {"data", "data", "input.bin", "missing.bin", "../outside.bin", "/etc/hostname",
                                                  "pipe.bin", "link.bin", "sub/../input.bin"};
  const std::string uri = c.pick(uris);
  // The binary data, with up to three floats patched to special values.
  SceneBlob blob;
  for (unsigned k = c.below(4); k > 0; --k) {
    // One choice after the other: a function's arguments are evaluated in an order
    // compilers differ on (GCC and clang built different files from one input).
    const std::size_t at = 4 * std::size_t(c.below(SceneBlob::kSize / 4));
    blob.put(at, c.pick(values));
  }

  json doc = {{"asset", {{"version", c.below(16) == 15 ? "1.0" : "2.0"}}}};
  // Buffers: where the data lives, and the length declared.
  static const std::array<long long, 5> lengths = {SceneBlob::kSize, SceneBlob::kSize, SceneBlob::kSize - 1, 1000000000000LL, 0};
  doc["buffers"] = json::array({{{"uri", uri == "data" ? "data:application/octet-stream;base64," + blob.base64() : uri},
                                 {"byteLength", c.pick(lengths)}}});
  // Buffer views and accessors: valid ones, one of each perhaps bent.
  struct View {
    std::size_t offset, length;
  };
  const View views[6] = {{SceneBlob::kPositions, 48}, {SceneBlob::kIndices, 12}, {SceneBlob::kInverseBind, 512},
                         {SceneBlob::kTimes, 16},     {SceneBlob::kRotations, 192}, {SceneBlob::kTranslations, 144}};
  json bufferViews = json::array();
  for (const View& v : views) bufferViews.push_back({{"buffer", 0}, {"byteOffset", v.offset}, {"byteLength", v.length}});
  if (c.coin()) {
    json& bent = bufferViews[c.below(6)];
    static const std::array<int, 7> strides = {0, 4, 12, -4, 3, 256, 16};
    switch (c.below(4)) {
      case 0: bent["byteStride"] = c.pick(strides); break;
      case 1: bent["byteOffset"] = c.pick(std::array<long long, 4>{1, 4, 1000000000, -8}); break;
      case 2: bent["byteLength"] = c.pick(std::array<long long, 4>{0, 7, 1000000000, -1}); break;
      default: bent["buffer"] = c.pick(std::array<int, 3>{1, -1, 7}); break;
    }
  }
  doc["bufferViews"] = bufferViews;
  const bool cubic = c.coin();
  json accessors = json::array({
      {{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 1}}},
      {{"bufferView", 1}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}},
      {{"bufferView", 2}, {"componentType", 5126}, {"count", 8}, {"type", "MAT4"}},
      {{"bufferView", 3}, {"componentType", 5126}, {"count", 4}, {"type", "SCALAR"}},
      {{"bufferView", 4}, {"componentType", 5126}, {"count", cubic ? 12 : 4}, {"type", "VEC4"}},
      {{"bufferView", 5}, {"componentType", 5126}, {"count", cubic ? 12 : 4}, {"type", "VEC3"}},
  });
  for (unsigned k = c.below(3); k > 0; --k) {
    json& bent = accessors[c.below(6)];
    switch (c.below(5)) {
      case 0: bent["count"] = c.pick(std::array<long long, 6>{0, 1, 3, 1000000000, -1, 5}); break;
      case 1: bent["componentType"] = c.pick(std::array<int, 6>{5126, 5123, 5125, 5121, 5120, 0}); break;
      case 2: bent["type"] = c.pick(std::array<const char*, 5>{"SCALAR", "VEC2", "VEC4", "MAT4", "BOGUS"}); break;
      case 3: bent["bufferView"] = c.pick(std::array<int, 3>{-1, 6, 99}); break;
      default: bent["byteOffset"] = c.pick(std::array<long long, 4>{2, 4, 1000000, -4}); break;
    }
  }
  doc["accessors"] = accessors;
  // The mesh.
  json primitive = {{"attributes", {{"POSITION", c.below(8) == 7 ? c.index(6) : 0}}}};
  if (c.below(4) != 3) primitive["indices"] = c.below(8) == 7 ? c.index(6) : 1;
  if (c.below(8) == 7) primitive["mode"] = c.pick(std::array<int, 5>{0, 1, 5, 6, 9});
  doc["meshes"] = json::array({{{"primitives", json::array({primitive})}}});
  if (c.below(4) == 3) doc["images"] = json::array({{{"uri", c.pick(uris) == std::string("data") ? "missing.png" : c.pick(uris)}}});

  // The node graph: usually a small random one; now and then a long chain, a DAG of
  // repeated children, a cycle or a root listed twice.
  json nodes = json::array();
  int count = 0;
  json roots = json::array({0});
  if (shape >= 248) {
    count = shape == 248 ? 100000 : shape == 249 ? 40 : int(500 + 20 * c.below(256));
    for (int i = 0; i < count; ++i) {
      json node = {{"name", "n" + std::to_string(i)}};
      if (i + 1 < count) node["children"] = shape == 249 ? json::array({i + 1, i + 1}) : json::array({i + 1});
      else if (shape == 250) node["children"] = json::array({0});  // a cycle back to the root
      if (i + 1 == count) node["mesh"] = 0;
      nodes.push_back(node);
    }
    if (shape == 251) roots = json::array({0, 0});
  } else {
    count = 1 + int(c.below(24));
    for (int i = 0; i < count; ++i) {
      json node = json::object();
      if (c.coin()) node["name"] = c.coin() ? "joint" : "j" + std::to_string(i);
      json children = json::array();
      for (unsigned k = c.below(4); k > 0; --k) children.push_back(c.index(count));
      if (!children.empty()) node["children"] = children;
      if (c.coin()) node["translation"] = {number(), number(), number()};
      if (c.coin()) node["rotation"] = {number(), number(), number(), number()};
      if (c.below(4) == 0) node["scale"] = {number(), number(), number()};
      if (c.below(16) == 0) {
        json m = json::array();
        for (int k = 0; k < 16; ++k) m.push_back(c.coin() ? json(k % 5 == 0 ? 1.0 : 0.0) : number());
        node["matrix"] = m;
      }
      if (!c.coin()) node["mesh"] = c.below(8) == 7 ? c.index(1) : 0;
      if (c.coin()) node["skin"] = c.below(8) == 7 ? c.index(2) : 0;
      nodes.push_back(node);
    }
    roots = json::array();
    for (unsigned k = 1 + c.below(3); k > 0; --k) roots.push_back(c.below(8) == 7 ? c.index(count) : int(c.below(unsigned(count))));
  }
  doc["nodes"] = nodes;
  json scenes = json::array({{{"nodes", roots}}});
  for (unsigned k = c.below(3); k > 0; --k) scenes.push_back({{"nodes", json::array({c.index(count)})}});
  doc["scenes"] = scenes;
  if (c.below(4) != 3) doc["scene"] = c.below(8) == 7 ? c.index(int(scenes.size())) : 0;

  // Skins and animations.
  json skins = json::array();
  for (unsigned s = c.below(3); s > 0; --s) {
    json joints = json::array();
    for (unsigned k = 1 + c.below(8); k > 0; --k) joints.push_back(c.below(4) == 3 ? c.index(count) : int(c.below(unsigned(count))));
    json skin = {{"joints", joints}};
    if (c.below(4) != 3) skin["inverseBindMatrices"] = c.below(4) == 3 ? c.index(6) : 2;
    skins.push_back(skin);
  }
  if (!skins.empty()) doc["skins"] = skins;
  json animations = json::array();
  static const std::array<const char*, 6> interpolations = {"LINEAR", "STEP", "CUBICSPLINE", "", "BOGUS", "LINEAR"};
  static const std::array<const char*, 5> paths = {"rotation", "translation", "scale", "weights", "bogus"};
  for (unsigned a = c.below(3); a > 0; --a) {
    json samplers = json::array(), channels = json::array();
    for (unsigned k = 1 + c.below(3); k > 0; --k) {
      const bool rotation = !c.coin();
      json sampler = {{"input", c.below(8) == 7 ? c.index(6) : 3}, {"output", c.below(8) == 7 ? c.index(6) : (rotation ? 4 : 5)}};
      const std::string interpolation = cubic && c.coin() ? "CUBICSPLINE" : c.pick(interpolations);
      if (!interpolation.empty()) sampler["interpolation"] = interpolation;
      samplers.push_back(sampler);
    }
    for (unsigned k = 1 + c.below(4); k > 0; --k)
      channels.push_back({{"sampler", c.below(8) == 7 ? c.index(int(samplers.size())) : int(c.below(unsigned(samplers.size())))},
                          {"target", {{"node", c.below(8) == 7 ? c.index(count) : int(c.below(unsigned(count)))}, {"path", c.pick(paths)}}}});
    json animation = {{"samplers", samplers}, {"channels", channels}};
    if (c.coin()) animation["name"] = c.coin() ? "walk" : "";
    animations.push_back(animation);
  }
  if (!animations.empty()) doc["animations"] = animations;
  return doc.dump();
}

}  // namespace posemls::fuzz
