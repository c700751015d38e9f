#include "posemls/import/bvh.h"

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

#include "posemls/base/errors.h"
#include "posemls/base/input_file.h"

namespace posemls {

namespace {

/// The file's words, each with its line, read one after another.
class Words {
 public:
  Words(std::string text, std::string label) : text_(std::move(text)), label_(std::move(label)) {}

  bool done() {
    skipSpace();
    return at_ >= text_.size();
  }
  std::string_view next(const char* expected) {
    skipSpace();
    if (at_ >= text_.size()) fail(std::string("the file ends where ") + expected + " was expected");
    const std::size_t start = at_;
    while (at_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
    return std::string_view(text_).substr(start, at_ - start);
  }
  void expect(std::string_view word) {
    const std::string_view got = next(std::string(word).c_str());
    if (got != word) fail("expected '" + std::string(word) + "', found '" + std::string(got) + "'");
  }
  float number(const char* what) {
    const std::string_view word = next(what);
    float value = 0.0f;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc() || end != word.data() + word.size() || !std::isfinite(value))
      fail(std::string(what) + ": '" + std::string(word) + "' is not a finite number");
    return value;
  }
  /// The rest of the current line, trimmed (a joint's name may hold spaces).
  std::string restOfLine() {
    while (at_ < text_.size() && (text_[at_] == ' ' || text_[at_] == '\t')) ++at_;
    const std::size_t start = at_;
    while (at_ < text_.size() && text_[at_] != '\n' && text_[at_] != '\r') ++at_;
    std::string line = text_.substr(start, at_ - start);
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    return line;
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw ProjectError(label_ + ": line " + std::to_string(line()) + ": " + problem);
  }
  std::size_t line() const { return 1 + std::size_t(std::count(text_.begin(), text_.begin() + std::ptrdiff_t(at_), '\n')); }
  std::size_t remaining() const { return text_.size() - at_; }

 private:
  void skipSpace() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
  }
  std::string text_, label_;
  std::size_t at_ = 0;
};

BvhChannel channelNamed(std::string_view name, const Words& words) {
  if (name == "Xposition") return BvhChannel::Xposition;
  if (name == "Yposition") return BvhChannel::Yposition;
  if (name == "Zposition") return BvhChannel::Zposition;
  if (name == "Xrotation") return BvhChannel::Xrotation;
  if (name == "Yrotation") return BvhChannel::Yrotation;
  if (name == "Zrotation") return BvhChannel::Zrotation;
  words.fail("unknown channel '" + std::string(name) + "' (expected Xposition ... Zrotation)");
}

}  // namespace

BvhMotion loadBvh(const std::filesystem::path& path) {
  const std::string label = "motion '" + path.string() + "'";
  std::string text = withErrorType<ProjectError>([&] {
    return InputFile(path, label, std::numeric_limits<std::uintmax_t>::max()).readAll();
  });
  Words words(std::move(text), label);
  BvhMotion motion;
  words.expect("HIERARCHY");
  // The hierarchy with an explicit stack of open joints (no recursion: a file 10^5 deep
  // is an error, not a stack overflow).
  std::vector<int> open;
  bool rootRead = false;
  while (true) {
    const std::string_view word = words.next("ROOT, JOINT, End Site, '}' or MOTION");
    if (word == "MOTION") {
      if (!open.empty()) words.fail(std::to_string(open.size()) + " joints are not closed by '}'");
      break;
    }
    if (word == "}") {
      if (open.empty()) words.fail("'}' closes no joint");
      open.pop_back();
      continue;
    }
    BvhJoint joint;
    if (word == "ROOT") {
      if (rootRead) words.fail("a second ROOT (one skeleton is read)");
      rootRead = true;
      joint.name = words.restOfLine();
    } else if (word == "JOINT") {
      if (open.empty()) words.fail("JOINT outside ROOT");
      joint.name = words.restOfLine();
      joint.parent = open.back();
    } else if (word == "End") {
      words.expect("Site");
      if (open.empty()) words.fail("End Site outside ROOT");
      joint.parent = open.back();
      joint.name = motion.joints[std::size_t(joint.parent)].name + " end";
      joint.endSite = true;
    } else {
      words.fail("expected ROOT, JOINT, End Site, '}' or MOTION, found '" + std::string(word) + "'");
    }
    if (joint.name.empty()) words.fail("a joint without a name");
    if (open.size() >= kMaxBvhDepth) words.fail("the hierarchy is more than " + std::to_string(kMaxBvhDepth) + " joints deep");
    words.expect("{");
    words.expect("OFFSET");
    for (int k = 0; k < 3; ++k) joint.offset[k] = words.number("OFFSET");
    if (!joint.endSite) {
      words.expect("CHANNELS");
      const float count = words.number("the channel count");
      if (count < 0 || count > 6 || count != std::floor(count)) words.fail("CHANNELS takes 0 to 6 channels");
      for (int k = 0; k < int(count); ++k) joint.channels.push_back(channelNamed(words.next("a channel"), words));
      joint.firstChannel = motion.channelsPerFrame;
      motion.channelsPerFrame += joint.channels.size();
    }
    motion.joints.push_back(std::move(joint));
    open.push_back(int(motion.joints.size()) - 1);
  }
  if (motion.joints.empty()) words.fail("no ROOT");
  words.expect("Frames:");
  const float frames = words.number("Frames");
  if (!(frames > 0) || frames != std::floor(frames)) words.fail("Frames: expected a whole number > 0");
  words.expect("Frame");
  words.expect("Time:");
  motion.frameTime = words.number("Frame Time");
  if (!(motion.frameTime > 0.0)) words.fail("Frame Time: expected a number of seconds > 0");
  motion.frames = std::size_t(frames);
  const double total = double(motion.frames) * double(motion.channelsPerFrame);
  if (total > double(kMaxBvhValues))
    words.fail(std::to_string(motion.frames) + " frames of " + std::to_string(motion.channelsPerFrame) + " channels: more than " +
               std::to_string(kMaxBvhValues) + " values");
  // Each value takes two bytes at least: a declared count the file cannot hold reserves nothing.
  motion.values.reserve(std::min(std::size_t(total), words.remaining() / 2 + 1));
  for (std::size_t i = 0; i < std::size_t(total); ++i) {
    if (words.done())
      words.fail("frame " + std::to_string(i / std::max<std::size_t>(motion.channelsPerFrame, 1)) + " of " +
                 std::to_string(motion.frames) + " is cut short (" + std::to_string(motion.values.size()) + " of " +
                 std::to_string(std::size_t(total)) + " values)");
    motion.values.push_back(words.number("a channel value"));
  }
  if (!words.done()) words.fail("more values than " + std::to_string(motion.frames) + " frames of " + std::to_string(motion.channelsPerFrame));
  return motion;
}

Eigen::Matrix3f bvhRotation(const BvhMotion& motion, std::size_t joint, std::size_t f) {
  const BvhJoint& j = motion.joints[joint];
  const float* values = motion.frame(f) + j.firstChannel;
  Eigen::Matrix3f r = Eigen::Matrix3f::Identity();
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    const float radians = values[c] * float(M_PI) / 180.0f;
    switch (j.channels[c]) {
      case BvhChannel::Xrotation: r = r * Eigen::AngleAxisf(radians, Eigen::Vector3f::UnitX()).toRotationMatrix(); break;
      case BvhChannel::Yrotation: r = r * Eigen::AngleAxisf(radians, Eigen::Vector3f::UnitY()).toRotationMatrix(); break;
      case BvhChannel::Zrotation: r = r * Eigen::AngleAxisf(radians, Eigen::Vector3f::UnitZ()).toRotationMatrix(); break;
      default: break;
    }
  }
  return r;
}

Eigen::Vector3f bvhPosition(const BvhMotion& motion, std::size_t joint, std::size_t f) {
  const BvhJoint& j = motion.joints[joint];
  const float* values = motion.frame(f) + j.firstChannel;
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    if (j.channels[c] == BvhChannel::Xposition) p.x() = values[c];
    if (j.channels[c] == BvhChannel::Yposition) p.y() = values[c];
    if (j.channels[c] == BvhChannel::Zposition) p.z() = values[c];
  }
  return p;
}

}  // namespace posemls
