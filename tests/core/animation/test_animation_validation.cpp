// Clip checks: edits rejecting bad values, validateClip naming the problem, and the exact
// comparison clipsEqual.

#include <gtest/gtest.h>

#include <limits>
#include <utility>

#include "animation_fixtures.h"
#include "posemls/animation/animation.h"
#include "posemls/base/errors.h"
#include "test_handles.h"

namespace posemls {
namespace {

using namespace test::animation_fixtures;
using test::errorOf;

using Eigen::Quaternionf;
using Eigen::Vector2f;
using Eigen::Vector3f;

TEST(Clip, EditsRejectBadValuesAndLeaveTheClipAlone) {
  Clip clip;
  clip.name = "bad";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errorOf([&] {
              insertKey(clip, "a", TranslationKey{nan, Vector3f::Zero()});
            }),
            "clip 'bad': track 'a': translation key: frame is not finite");
  EXPECT_EQ(errorOf([&] {
              insertKey(clip, "a", RotationKey{0, Quaternionf(0, 0, 0, 0)});
            }),
            "clip 'bad': track 'a': rotation key: quaternion has zero length");
  EXPECT_EQ(errorOf([&] {
              insertKey(clip, "a", ScaleKey{0, Vector2f(1, 0)});
            }),
            "clip 'bad': track 'a': scale key: scale must be positive");
  EXPECT_EQ(errorOf([&] {
              insertKey(clip, "a", TranslationKey{0, Vector3f(0, static_cast<float>(nan), 0)});
            }),
            "clip 'bad': track 'a': translation key: value is not finite (NaN or Inf)");
  EXPECT_EQ(errorOf([&] {
              insertKey(clip, "", TranslationKey{0, Vector3f::Zero()});
            }),
            "clip 'bad': track '': handle name is empty");
  EXPECT_TRUE(clip.tracks.empty());
  EXPECT_EQ(errorOf([&] { moveKeys(clip, {}, nan); }), "clip 'bad': move offset is not finite");
  EXPECT_EQ(errorOf([&] { pasteKeys(clip, {}, nan); }), "clip 'bad': paste offset is not finite");
}

TEST(Clip, ValidateClipNamesTheProblem) {
  Clip clip = clipWith(Interpolation::Bezier);
  EXPECT_NO_THROW(validateClip(clip, "project 'p.posemls'"));
  Clip bad = clip;
  bad.fps = 0;
  EXPECT_EQ(errorOf([&] { validateClip(bad, "project 'p.posemls'"); }),
            "project 'p.posemls': clip 'test': fps must be from 0.1 to 1000, got 0");
  bad.fps = 1e300;  // every frame at time 0 in a glTF's float seconds
  EXPECT_EQ(errorOf([&] { validateClip(bad, "project 'p.posemls'"); }),
            "project 'p.posemls': clip 'test': fps must be from 0.1 to 1000, got 1e+300");
  bad.fps = 1e-300;
  EXPECT_NE(errorOf([&] { validateClip(bad, ""); }).find("fps must be from 0.1 to 1000"), std::string::npos);
  bad = clip;
  bad.endFrame = -1;
  EXPECT_EQ(errorOf([&] { validateClip(bad, "project 'p.posemls'"); }),
            "project 'p.posemls': clip 'test': end frame -1 is before the start frame 0");
  bad = clip;
  std::swap(bad.tracks.at("upper").scale[1], bad.tracks.at("upper").scale[2]);
  EXPECT_EQ(errorOf([&] { validateClip(bad, "project 'p.posemls'"); }),
            "project 'p.posemls': clip 'test': track 'upper': scale key 2: frame 7.5 is not after the previous key's "
            "frame 20");
  bad = clip;
  bad.tracks.at("upper").rotation[3].value = Quaternionf(0, 0, 0, 0);
  EXPECT_EQ(errorOf([&] { validateClip(bad, "project 'p.posemls'"); }),
            "project 'p.posemls': clip 'test': track 'upper': rotation key 3: quaternion has zero length");
}

TEST(Clip, ClipsEqualComparesEveryFieldExactly) {
  const Clip clip = clipWith(Interpolation::Bezier);
  Clip other = clip;
  EXPECT_TRUE(clipsEqual(clip, other));
  other.tracks.at("upper").rotation[1].value.coeffs() *= -1.0f;  // the same rotation, other coefficients
  EXPECT_FALSE(clipsEqual(clip, other));
  other = clip;
  other.tracks.at("upper").translation[2].interpolation = Interpolation::Constant;
  EXPECT_FALSE(clipsEqual(clip, other));
  other = clip;
  other.tracks.at("upper").scale[0].frame += 1e-9;
  EXPECT_FALSE(clipsEqual(clip, other));
  other = clip;
  other.loop = !other.loop;
  EXPECT_FALSE(clipsEqual(clip, other));
  other = clip;
  other.tracks["extra"];
  EXPECT_FALSE(clipsEqual(clip, other));
}

}  // namespace
}  // namespace posemls
