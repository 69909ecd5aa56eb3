// AnimationClip binding and SamplingJob.
#include "ossa/anim/clip.hpp"
#include "ossa/anim/interpolate.hpp"
#include "ossa/anim/sampling_job.hpp"

#include <gtest/gtest.h>

#include "anim/fixtures.hpp"

namespace ossa {
namespace {

using test::axisAngle;
using test::trs;

SkeletonData chain3() {
  return test::makeSkeletonData({"root", "mid", "tip"}, {-1, 0, 1},
                                {trs({0, 0, 0}), trs({0, 1, 0}), trs({0, 1, 0}, quat(1, 0, 0, 0), vec3(2))});
}

ClipData translationClip(Interpolation interp) {
  ClipData c;
  c.name = "move";
  c.start = 0;
  c.end = 2;
  JointTrack j;
  j.name = "mid";
  j.translation.times = {0, 1, 2};
  j.translation.values = {{0, 0, 0}, {1, 0, 0}, {3, 0, 0}};
  j.translation.interpolation = interp;
  c.tracks.push_back(j);
  return c;
}

std::vector<Trs> sample(const AnimationClip& clip, const SkeletonData& s, float t) {
  std::vector<Trs> out(s.size());
  EXPECT_TRUE((anim::SamplingJob{&clip, t, s.rest, out}.run()));
  return out;
}

TEST(Sampling, LinearHoldsEndsAndInterpolates) {
  const SkeletonData s = chain3();
  auto clip = AnimationClip::bind(translationClip(Interpolation::linear), s);
  ASSERT_TRUE(clip.ok()) << clip.error().str();
  EXPECT_EQ(clip->name(), "move");
  EXPECT_EQ(clip->duration(), 2.0f);
  EXPECT_EQ(sample(*clip, s, -1.0f)[1].translation, vec3(0, 0, 0));  // before first key: first
  EXPECT_EQ(sample(*clip, s, 0.5f)[1].translation, vec3(0.5f, 0, 0));
  EXPECT_EQ(sample(*clip, s, 1.0f)[1].translation, vec3(1, 0, 0));
  EXPECT_EQ(sample(*clip, s, 1.5f)[1].translation, vec3(2, 0, 0));
  EXPECT_EQ(sample(*clip, s, 9.0f)[1].translation, vec3(3, 0, 0));   // after last key: last
  // Channels and joints the clip leaves alone keep the rest pose.
  const auto p = sample(*clip, s, 0.5f);
  EXPECT_EQ(p[1].rotation, s.rest[1].rotation);
  EXPECT_EQ(p[2].scale, vec3(2));
  EXPECT_EQ(p[0].translation, s.rest[0].translation);
}

TEST(Sampling, StepHoldsTheEarlierKey) {
  const SkeletonData s = chain3();
  auto clip = AnimationClip::bind(translationClip(Interpolation::step), s);
  ASSERT_TRUE(clip.ok());
  EXPECT_EQ(sample(*clip, s, 0.99f)[1].translation, vec3(0, 0, 0));
  EXPECT_EQ(sample(*clip, s, 1.0f)[1].translation, vec3(1, 0, 0));
  EXPECT_EQ(sample(*clip, s, 1.7f)[1].translation, vec3(1, 0, 0));
  EXPECT_EQ(sample(*clip, s, 2.5f)[1].translation, vec3(3, 0, 0));
}

TEST(Sampling, RotationSlerpsShortestPath) {
  const SkeletonData s = chain3();
  ClipData c;
  c.name = "turn";
  c.end = 1;
  Track<quat> r;
  r.times = {0, 1};
  r.values = {axisAngle(0, {0, 0, 1}), -axisAngle(120, {0, 0, 1})};  // second key on the far hemisphere
  c.tracks.push_back(test::rotationTrack("tip", r));
  auto clip = AnimationClip::bind(c, s);
  ASSERT_TRUE(clip.ok());
  const quat q = sample(*clip, s, 0.25f)[2].rotation;
  EXPECT_NEAR(test::angleBetween(q, axisAngle(30, {0, 0, 1})), 0.0f, 1e-3f);
  EXPECT_NEAR(glm::length(q), 1.0f, 1e-6f);
}

TEST(Sampling, ValidateRejectsMismatchedSpans) {
  const SkeletonData s = chain3();
  auto clip = AnimationClip::bind(translationClip(Interpolation::linear), s);
  std::vector<Trs> small(2);
  EXPECT_FALSE((anim::SamplingJob{&*clip, 0.0f, s.rest, small}.run()));
  EXPECT_FALSE((anim::SamplingJob{nullptr, 0.0f, s.rest, small}.validate()));
}

// A clip from another file binds by joint name to a skeleton with other
// indices; joints it does not name keep their bind (rest) pose.
TEST(ClipBinding, ByNameToADifferentSkeleton) {
  ClipData c;
  c.name = "wave";
  c.end = 1;
  c.tracks.push_back(test::rotationTrack("arm", test::rotations({0, 1}, {0, 90}, {0, 0, 1})));
  c.tracks.back().node = 0;  // index in the source file: must be ignored when a name is present
  c.tracks.push_back(test::rotationTrack("tail", test::rotations({0, 1}, {0, 90}, {1, 0, 0})));  // not in target
  const SkeletonData target = test::makeSkeletonData({"hips", "spine", "arm"}, {-1, 0, 1},
                                                     {trs({0, 1, 0}), trs({0, 0.5f, 0}), trs({0.3f, 0, 0})});
  auto clip = AnimationClip::bind(c, target);
  ASSERT_TRUE(clip.ok()) << clip.error().str();
  EXPECT_EQ(clip->animatedCount(), 1u);
  EXPECT_EQ(std::vector<std::uint8_t>(clip->animated().begin(), clip->animated().end()),
            (std::vector<std::uint8_t>{0, 0, 1}));
  const auto p = sample(*clip, target, 1.0f);
  EXPECT_NEAR(test::angleBetween(p[2].rotation, axisAngle(90, {0, 0, 1})), 0.0f, 1e-3f);
  EXPECT_EQ(p[2].translation, vec3(0.3f, 0, 0));
  EXPECT_EQ(p[0].rotation, target.rest[0].rotation);
  EXPECT_EQ(p[1].translation, target.rest[1].translation);
}

TEST(ClipBinding, NoMatchingJointIsNotFound) {
  ClipData c;
  c.name = "alien";
  c.tracks.push_back(test::rotationTrack("tentacle", test::rotations({0}, {0}, {0, 0, 1})));
  auto r = AnimationClip::bind(c, chain3());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::not_found);
  EXPECT_NE(r.error().message.find("alien"), std::string::npos);
  auto lib = bindClips({translationClip(Interpolation::linear), c}, chain3());
  ASSERT_FALSE(lib.ok());
  EXPECT_EQ(lib.error().code, Errc::not_found);
  auto good = bindClips({translationClip(Interpolation::linear)}, chain3());
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(good->size(), 1u);
}

TEST(ClipBinding, ClipsWithTheSameKeysAreBoundOnceAndAnEditedCopyApart) {
  const ClipData move = translationClip(Interpolation::linear);
  ClipData again = move;  // a copy shares the keys' buffers
  again.name = "again";
  again.end = 1;          // its own span: it shares the keys, yet does not play alike
  ClipData edited = move;
  edited.name = "edited";
  edited.tracks[0].translation.values.edit()[2] = vec3(5, 0, 0);  // copied before it is written
  ASSERT_TRUE(sameKeys(move, again));
  ASSERT_FALSE(sameKeys(move, edited));
  EXPECT_EQ(move.tracks[0].translation.values[2], vec3(3, 0, 0)) << "the edit leaves the original alone";
  auto lib = bindClips({move, again, edited}, chain3());
  ASSERT_TRUE(lib.ok()) << lib.error().str();
  const AnimationClip &a = *(*lib)[0], &b = *(*lib)[1], &c = *(*lib)[2];
  EXPECT_TRUE(b.sharesKeys(a));
  EXPECT_FALSE(b.playsLike(a));
  EXPECT_EQ(b.name(), "again");
  EXPECT_EQ(b.end(), 1.0f);
  EXPECT_FALSE(c.sharesKeys(a));
  EXPECT_EQ(sample(b, chain3(), 1.5f)[1].translation, sample(a, chain3(), 1.5f)[1].translation);
  EXPECT_EQ(sample(c, chain3(), 2.0f)[1].translation, vec3(5, 0, 0));
  EXPECT_EQ(sample(a, chain3(), 2.0f)[1].translation, vec3(3, 0, 0));
}

TEST(ClipBinding, ALibraryNamesTheClipThatFails) {
  ClipData bad = translationClip(Interpolation::linear);
  bad.name = "broken";
  bad.tracks[0].translation.times = {0, 2, 1};
  auto lib = bindClips({translationClip(Interpolation::linear), bad}, chain3());
  ASSERT_FALSE(lib.ok());
  EXPECT_EQ(lib.error().code, Errc::invalid_data);
  EXPECT_EQ(lib.error().message.rfind("clip 'broken': ", 0), 0u) << lib.error().message;
}

TEST(ClipBinding, EmptyNamesFallBackToNodeIndex) {
  ClipData c;
  JointTrack j = test::rotationTrack("", test::rotations({0}, {45}, {0, 1, 0}));
  j.node = 2;
  c.tracks.push_back(j);
  auto clip = AnimationClip::bind(c, chain3());
  ASSERT_TRUE(clip.ok());
  EXPECT_EQ(clip->animated()[2], 1);
}

TEST(ClipBinding, MalformedTrackIsInvalidData) {
  ClipData c = translationClip(Interpolation::linear);
  c.tracks[0].translation.times = {0, 2, 1};
  auto r = AnimationClip::bind(c, chain3());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::invalid_data);
  c.tracks[0].translation.times = {0, 1};
  EXPECT_EQ(AnimationClip::bind(c, chain3()).error().code, Errc::invalid_data);
}

}  // namespace
}  // namespace ossa
