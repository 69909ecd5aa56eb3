// LayerBlendJob (override and additive layers, masks) and buildJointMask.
#include "ossa/anim/layers.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <span>

#include "anim/fixtures.hpp"
#include "ossa/anim/blend_job.hpp"
#include "ossa/anim/clip.hpp"
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/sampling_job.hpp"
#include "ossa/anim/soa_pose.hpp"

namespace ossa {
namespace {

// root - spine - {armL - handL, armR - handR, head}: 7 joints (a group of four and a tail of three).
SkeletonData body() {
  std::vector<Trs> rest;
  for (int i = 0; i < 7; ++i) rest.push_back(test::trs({0.1f * float(i), 0.2f, -0.05f * float(i)}));
  return test::makeSkeletonData({"root", "spine", "armL", "handL", "armR", "handR", "head"}, {-1, 0, 1, 2, 1, 4, 1},
                                rest);
}

std::vector<Trs> randomPose(unsigned seed, std::size_t n = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), s(0.8f, 1.2f);
  std::vector<Trs> p(n);
  for (Trs& t : p) {
    t.translation = {u(rng), u(rng), u(rng)};
    t.rotation = glm::normalize(quat(u(rng), u(rng), u(rng), u(rng)));
    t.scale = {s(rng), s(rng), s(rng)};
  }
  return p;
}

bool sameBits(const Trs& a, const Trs& b) { return std::memcmp(&a, &b, sizeof(Trs)) == 0; }

float distance(const Trs& a, const Trs& b) {
  const float dq = std::min(glm::length(vec4(a.rotation.x - b.rotation.x, a.rotation.y - b.rotation.y,
                                             a.rotation.z - b.rotation.z, a.rotation.w - b.rotation.w)),
                            glm::length(vec4(a.rotation.x + b.rotation.x, a.rotation.y + b.rotation.y,
                                             a.rotation.z + b.rotation.z, a.rotation.w + b.rotation.w)));
  return std::max({glm::length(a.translation - b.translation), dq, glm::length(a.scale - b.scale)});
}

std::vector<Trs> blend(const SkeletonData& s, std::vector<anim::OverrideLayer> o, std::vector<anim::AdditiveLayer> a = {}) {
  std::vector<Trs> out(s.size());
  anim::LayerBlendJob job;
  job.overrides = o;
  job.additives = a;
  job.rest = s.rest;
  job.output = out;
  EXPECT_TRUE(job.run());
  return out;
}

TEST(JointMask, IsTheSubtreeMinusExclusions) {
  const SkeletonData s = body();
  const std::vector<float> arm = anim::buildJointMask(s, "armL").value();
  EXPECT_EQ(arm, (std::vector<float>{0, 0, 1, 1, 0, 0, 0}));
  const std::vector<std::string> ex = {"armR", "head"};
  EXPECT_EQ(anim::buildJointMask(s, "spine", ex).value(), (std::vector<float>{0, 1, 1, 1, 0, 0, 0}));
  const auto bad = anim::buildJointMask(s, "tail");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, Errc::not_found);
  EXPECT_NE(bad.error().message.find("'tail'"), std::string::npos);
  const std::vector<std::string> bad_ex = {"wing"};
  EXPECT_NE(anim::buildJointMask(s, "spine", bad_ex).error().message.find("'wing'"), std::string::npos);
}

TEST(LayerBlend, AMaskChangesExactlyItsSubtree) {
  const SkeletonData s = body();
  const std::vector<Trs> base = randomPose(1), arm = randomPose(2);
  const std::vector<float> mask = anim::buildJointMask(s, "armL").value();
  for (float w : {0.3f, 1.0f}) {
    const std::vector<Trs> out = blend(s, {{base, 1.0f, {}}, {arm, w, mask}});
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (mask[i] > 0.0f)
        EXPECT_GT(distance(out[i], base[i]), 1e-3f) << "joint " << i << " weight " << w;
      else
        EXPECT_TRUE(sameBits(out[i], base[i])) << "joint " << i << " weight " << w;
    }
  }
}

TEST(LayerBlend, AJointNoLayerReachesIsTheRestPose) {
  const SkeletonData s = body();
  const std::vector<Trs> arm = randomPose(2);
  const std::vector<float> mask = anim::buildJointMask(s, "armL").value();
  const std::vector<Trs> out = blend(s, {{arm, 1.0f, mask}});
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (mask[i] > 0.0f)
      EXPECT_TRUE(sameBits(out[i], arm[i])) << i;  // weight 1 >= threshold: the layer alone
    else
      EXPECT_TRUE(sameBits(out[i], s.rest[i])) << i;
  }
  // Below the threshold the rest pose fills in: weight 0.05 of 0.1 is half the layer.
  const std::vector<Trs> faint = blend(s, {{arm, 0.05f, {}}});
  std::vector<Trs> half(s.size());
  ASSERT_TRUE((anim::BlendJob{s.rest, arm, 0.5f, half}.run()));
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_LT(distance(faint[i], half[i]), 1e-6f) << i;
}

// Two override layers (1 - f, f) are BlendJob's crossfade mix(a, b, f): translation and
// scale the same lerp (to float rounding of f / ((1 - f) + f)), rotation nlerp against its
// slerp: equal at f = 1/2, within 0.27 degrees for rotations up to 60 degrees apart.
TEST(LayerBlend, TwoOverrideLayersAreTheCrossfade) {
  const SkeletonData s = body();
  const std::vector<Trs> a = randomPose(3);
  std::vector<Trs> b = randomPose(4);
  for (std::size_t i = 0; i < b.size(); ++i)  // 60 degrees from a's, about some axis
    b[i].rotation = a[i].rotation * test::axisAngle(60, b[i].translation);
  for (float f : {0.0f, 0.1f, 0.25f, 0.5f, 0.7f, 0.93f, 1.0f}) {
    const std::vector<Trs> out = blend(s, {{a, 1.0f - f, {}}, {b, f, {}}});
    std::vector<Trs> fade(s.size());
    ASSERT_TRUE((anim::BlendJob{a, b, f, fade}.run()));
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_LT(glm::length(out[i].translation - fade[i].translation), 1e-6f) << "f " << f << " joint " << i;
      EXPECT_LT(glm::length(out[i].scale - fade[i].scale), 1e-6f) << "f " << f << " joint " << i;
      const float tolerance = (f == 0.0f || f == 0.5f || f == 1.0f) ? 0.01f : 0.27f;
      EXPECT_LT(test::angleBetween(out[i].rotation, fade[i].rotation), tolerance) << "f " << f << " joint " << i;
    }
  }
}

TEST(LayerBlend, AnAdditiveClipEqualToItsReferenceIsTheIdentity) {
  const SkeletonData s = body();
  const std::vector<Trs> base = randomPose(5), ref = randomPose(6);
  for (float w : {0.5f, 1.0f}) {
    const std::vector<Trs> out = blend(s, {{base, 1.0f, {}}}, {{ref, ref, w, {}}});
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_EQ(out[i].translation, base[i].translation) << i;
      EXPECT_EQ(out[i].scale, base[i].scale) << i;
      EXPECT_LT(distance(out[i], base[i]), 1e-6f) << i;  // conj(q) q = identity to rounding
    }
  }
}

TEST(LayerBlend, AnAdditiveDeltaIsTheClipsDifferenceFromItsReference) {
  const SkeletonData s = body();
  const std::vector<Trs> base = randomPose(7), ref = randomPose(8);
  std::vector<Trs> pose = ref;
  const quat turn = test::axisAngle(40, {0, 1, 0});
  for (Trs& t : pose) {
    t.translation += vec3(0, 0.5f, 0);
    t.rotation = t.rotation * turn;  // q = q_ref d: the delta d on the right
    t.scale *= 1.5f;
  }
  const std::vector<Trs> out = blend(s, {{base, 1.0f, {}}}, {{pose, ref, 1.0f, {}}});
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Trs want{base[i].translation + vec3(0, 0.5f, 0), base[i].rotation * turn, base[i].scale * 1.5f};
    EXPECT_LT(distance(out[i], want), 1e-5f) << i;
  }
}

// Weight 0 is the base bit for bit; sweeping the weight moves the result continuously.
TEST(LayerBlend, WeightZeroIsTheBaseAndTheSweepIsContinuous) {
  const SkeletonData s = body();
  const std::vector<Trs> base = randomPose(9), layer = randomPose(10), ref = randomPose(11);
  const std::vector<float> mask = anim::buildJointMask(s, "spine").value();
  for (const bool additive : {false, true}) {
    auto at = [&](float w) {
      if (additive) return blend(s, {{base, 1.0f, {}}}, {{layer, ref, w, mask}});
      return blend(s, {{base, 1.0f, {}}, {layer, w, mask}});
    };
    const std::vector<Trs> zero = at(0.0f);
    for (std::size_t i = 0; i < s.size(); ++i) EXPECT_TRUE(sameBits(zero[i], base[i])) << i;
    std::vector<Trs> last = zero;
    float largest = 0.0f;
    for (int k = 1; k <= 1000; ++k) {
      const std::vector<Trs> now = at(float(k) / 1000.0f);
      for (std::size_t i = 0; i < s.size(); ++i) largest = std::max(largest, distance(now[i], last[i]));
      last = now;
    }
    EXPECT_LT(largest, 0.02f) << (additive ? "additive" : "override");  // steps of 1/1000: no jump
    EXPECT_GT(largest, 0.0f);
  }
}

// Four joints at a time (masks, weights and AdditiveLayer::joints read four at once) give
// each joint the floats the job gives it alone (a one-joint pose, the tail path): a group's
// lanes do not depend on each other, whichever lanes a layer reaches.
TEST(LayerBlend, GroupsOfFourAreEachJointAlone) {
  const std::size_t n = 9;  // two groups of four and a tail of one
  const std::vector<Trs> rest = randomPose(20, n), a = randomPose(21, n), b = randomPose(22, n), c = randomPose(23, n),
                         d = randomPose(24, n), ref = randomPose(25, n);
  const std::vector<float> mask = {1.0f, 0.0f, 0.5f, 1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.25f};
  const std::vector<float> half = {0.0f, 0.05f, 0.0f, 0.02f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};  // W < threshold: rest fill
  const std::vector<std::uint8_t> joints = {1, 1, 0, 1, 0, 1, 1, 0, 1};
  auto run = [&](std::size_t first, std::size_t count, std::span<Trs> out) {
    auto at = [&](const auto& v) { return std::span(v.data() + first, count); };
    const anim::OverrideLayer overrides[] = {{at(a), 1.0f, at(half)}, {at(b), 0.4f, {}}, {at(c), 0.8f, at(mask)}};
    const anim::AdditiveLayer additives[] = {{at(d), at(ref), 0.6f, at(mask), at(joints)}, {at(c), at(ref), 0.3f, {}, at(joints)}};
    for (const bool only_half : {true, false}) {  // with the base layer (W >= threshold) and without
      anim::LayerBlendJob job;
      job.overrides = only_half ? std::span(overrides, 1) : std::span(overrides);
      job.additives = additives;
      job.rest = at(rest);
      job.output = only_half ? out.subspan(0, count) : out.subspan(count, count);
      EXPECT_TRUE(job.run());
    }
  };
  std::vector<Trs> both(2 * n);
  run(0, n, both);  // [0, n): half alone, [n, 2n): all three
  for (std::size_t i = 0; i < n; ++i) {
    Trs one[2];
    run(i, 1, one);
    EXPECT_TRUE(sameBits(one[0], both[i])) << i;
    EXPECT_TRUE(sameBits(one[1], both[n + i])) << i;
  }
  EXPECT_FALSE(sameBits(both[1], both[n + 1]));  // the cases differ
}

// A clip keying T, R and S of the joints in `keyed` (empty = every joint): on one key grid,
// or each track at its own times (off_grid: the channel layout), rotations only with
// `rotation_only` (the other channels keep the rest).
ClipData layerClip(const SkeletonData& s, unsigned seed, std::vector<std::size_t> keyed, bool off_grid,
                   bool rotation_only = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  if (keyed.empty())
    for (std::size_t j = 0; j < s.size(); ++j) keyed.push_back(j);
  ClipData c;
  c.name = "layer" + std::to_string(seed);
  c.start = 0.1f;
  c.end = 1.1f;
  for (std::size_t j : keyed) {
    JointTrack t;
    t.name = s.names[j];
    const int keys = off_grid ? 5 + int(j % 4) : 11;
    for (int k = 0; k < keys; ++k) {
      const float time = c.start + (c.end - c.start) * float(k) / float(keys - 1);
      t.rotation.times.push_back(time);
      t.rotation.values.push_back(glm::normalize(quat(1.0f + u(rng), 0.6f * u(rng), 0.6f * u(rng), 0.6f * u(rng))));
      if (rotation_only) continue;
      t.translation.times.push_back(time);
      t.translation.values.push_back(s.rest[j].translation + 0.2f * vec3(u(rng), u(rng), u(rng)));
      t.scale.times.push_back(time);
      t.scale.values.push_back(vec3(1.0f) + 0.1f * vec3(u(rng), u(rng), u(rng)));
    }
    c.tracks.push_back(std::move(t));
  }
  return c;
}

std::vector<anim::SoaTrs> soa(std::span<const Trs> pose) {
  std::vector<anim::SoaTrs> out(anim::soaGroups(pose.size()));
  EXPECT_TRUE(anim::toSoa(pose, out));
  return out;
}

// A chain of 11 joints (two groups of four and a tail of three), its rest pose random.
SkeletonData chain11() {
  std::vector<std::string> names;
  std::vector<std::int32_t> parents;
  for (std::size_t i = 0; i < 11; ++i) {
    names.push_back("j" + std::to_string(i));
    parents.push_back(std::int32_t(i) - 1);
  }
  return test::makeSkeletonData(names, parents, randomPose(30, 11));
}

// A layer given as its clip (LayerClip, sampled inside the blend) gives the floats of the
// same layer sampled by SamplingJob into a pose first, bit for bit: clips on a key grid
// (float and 16-bit, keying every joint or joints that do not start a group of four) and
// in channels (a rotation-only one too), a masked layer, an additive one, the tail group,
// times before, inside and after the keys.
TEST(LayerBlend, ASampledLayerIsItsPoseSampledFirst) {
  const SkeletonData s = chain11();
  const std::size_t n = s.size();
  std::vector<float> mask(n, 0.0f);
  for (std::size_t i = 3; i < 9; ++i) mask[i] = i == 5 ? 0.5f : 1.0f;
  const std::vector<std::size_t> upper = {1, 2, 3, 5, 6, 7, 9};  // grid lanes off the skeleton's groups
  const std::vector<std::size_t> most = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};   // on them, the last lane not keyed
  for (const bool off_grid : {false, true}) {
    for (const bool quantize : {false, true}) {
      const BindOptions o{quantize};
      const AnimationClip a = AnimationClip::bind(layerClip(s, 1, {}, off_grid), s, o).value();
      const AnimationClip b = AnimationClip::bind(layerClip(s, 2, upper, off_grid, true), s, o).value();
      const AnimationClip c = AnimationClip::bind(layerClip(s, 3, most, off_grid), s, o).value();
      const AnimationClip d = AnimationClip::bind(layerClip(s, 4, upper, off_grid), s, o).value();
      ASSERT_EQ(a.keyGrid(), !off_grid);
      ASSERT_EQ(d.keyGrid(), !off_grid);
      std::vector<Trs> ref(n), pa(n), pb(n), pc(n), pd(n), separate(n), fused(n);
      ASSERT_TRUE((anim::SamplingJob{&d, d.start(), s.rest, ref}.run()));
      for (const float t : {0.0f, 0.1f, 0.37f, 0.6f, 0.93f, 1.1f, 2.0f}) {
        const AnimationClip* clips[] = {&a, &b, &c, &d};
        std::vector<Trs>* poses[] = {&pa, &pb, &pc, &pd};
        for (int k = 0; k < 4; ++k) ASSERT_TRUE((anim::SamplingJob{clips[k], t + 0.1f * float(k), s.rest, *poses[k]}.run()));
        std::vector<anim::OverrideLayer> over = {{pa, 1.0f, {}}, {pb, 0.4f, {}}, {pc, 0.8f, mask}};
        std::vector<anim::AdditiveLayer> add = {{pd, ref, 0.6f, mask, d.animated()}};
        separate = blend(s, over, add);
        for (int k = 0; k < 3; ++k) over[std::size_t(k)].sampled = {clips[k], t + 0.1f * float(k)};
        add[0].sampled = {&d, t + 0.3f};
        over[1].pose = {};  // a sampled layer needs no pose
        fused = blend(s, over, add);
        for (std::size_t i = 0; i < n; ++i)
          EXPECT_TRUE(sameBits(fused[i], separate[i])) << "joint " << i << " t " << t << " off grid " << off_grid
                                                       << " quantized " << quantize;
      }
      EXPECT_GT(distance(separate[4], pa[4]), 1e-3f);  // the layers above the base moved it
      // Past the samplers a job builds once (8 layers), each layer's own, per group: the same.
      std::vector<anim::OverrideLayer> many, many_sampled;
      for (int k = 0; k < 11; ++k) {
        const AnimationClip& clip = k % 2 ? c : a;
        many.push_back({k % 2 ? pc : pa, 0.1f + 0.05f * float(k), k % 3 ? std::span<const float>() : mask});
        many_sampled.push_back(many.back());
        many_sampled.back().sampled = {&clip, k % 2 ? 0.7f : 0.5f};
      }
      ASSERT_TRUE((anim::SamplingJob{&a, 0.5f, s.rest, pa}.run()));
      ASSERT_TRUE((anim::SamplingJob{&c, 0.7f, s.rest, pc}.run()));
      separate = blend(s, many);
      fused = blend(s, many_sampled);
      for (std::size_t i = 0; i < n; ++i) EXPECT_TRUE(sameBits(fused[i], separate[i])) << "11 layers, joint " << i;
    }
  }
}

TEST(LayerBlend, ValidateRejectsMismatchedInputs) {
  const SkeletonData s = body();
  const std::vector<Trs> base = randomPose(1), shorter = randomPose(2, 6);
  const std::vector<float> bad_mask(3, 1.0f);
  std::vector<Trs> out(s.size());
  anim::LayerBlendJob job;
  job.rest = s.rest;
  job.output = out;
  const anim::OverrideLayer short_layer[] = {{shorter, 1.0f, {}}};
  job.overrides = short_layer;
  EXPECT_FALSE(job.run());
  const anim::OverrideLayer masked[] = {{base, 1.0f, bad_mask}};
  job.overrides = masked;
  EXPECT_FALSE(job.validate());
  const anim::OverrideLayer heavy[] = {{base, 1.5f, {}}};
  job.overrides = heavy;
  EXPECT_FALSE(job.validate());
  const SkeletonData other = test::makeSkeletonData({"a", "b"}, {-1, 0}, randomPose(3, 2));
  const AnimationClip elsewhere = AnimationClip::bind(layerClip(other, 5, {}, false), other).value();
  const anim::OverrideLayer sampled[] = {{{}, 1.0f, {}, {&elsewhere, 0.5f}}};
  job.overrides = sampled;
  EXPECT_FALSE(job.validate());  // its clip is bound to a skeleton of 2 joints, not 7
  const anim::OverrideLayer fine[] = {{base, 1.0f, {}}};
  job.overrides = fine;
  EXPECT_TRUE(job.validate());
  job.threshold = 0.0f;
  EXPECT_FALSE(job.validate());
}


// SamplingJob's SoA output holds the floats of its AoS output, each joint at its lane, bit
// for bit: key grids (float and 16-bit; keying every joint, joints off the groups' lanes,
// the tail) and channels, with and without `joints`, at times before, inside and after the
// keys. Joints not selected keep what the SoA pose held.
TEST(Sampling, SoaOutputIsTheAosOutputTransposed) {
  const SkeletonData s = chain11();
  const std::size_t n = s.size();
  const std::vector<std::size_t> upper = {1, 2, 3, 5, 6, 7, 9};
  const std::vector<std::uint8_t> some = {0, 1, 1, 0, 1, 0, 0, 1, 1, 0, 1};
  for (const bool off_grid : {false, true})
    for (const bool quantize : {false, true})
      for (const bool part : {false, true}) {
        const AnimationClip all = AnimationClip::bind(layerClip(s, 1, {}, off_grid), s, {quantize}).value();
        const AnimationClip few = AnimationClip::bind(layerClip(s, 4, upper, off_grid), s, {quantize}).value();
        for (const AnimationClip* clip : {&all, &few})
          for (const float t : {0.0f, 0.37f, 0.93f, 2.0f}) {
            const std::vector<Trs> before = randomPose(40, n);
            std::vector<Trs> aos = before;
            std::vector<anim::SoaTrs> out = soa(before);
            const std::span<const std::uint8_t> joints = part ? std::span(some) : std::span<const std::uint8_t>();
            ASSERT_TRUE((anim::SamplingJob{clip, t, s.rest, aos, joints}.run()));
            anim::SamplingJob job{clip, t, s.rest, {}, joints};
            job.soa_output = out;
            ASSERT_TRUE(job.run());
            for (std::size_t i = 0; i < n; ++i)
              EXPECT_TRUE(sameBits(anim::soaJoint(out, i), aos[i]))
                  << "joint " << i << " t " << t << " off grid " << off_grid << " quantized " << quantize;
            if (part) {
              EXPECT_TRUE(sameBits(anim::soaJoint(out, 0), before[0]));  // not selected: kept
            }
          }
      }
  std::vector<anim::SoaTrs> wrong(2);
  const AnimationClip clip = AnimationClip::bind(layerClip(s, 1, {}, true), s).value();
  anim::SamplingJob job{&clip, 0.5f, s.rest, {}};
  job.soa_output = wrong;
  EXPECT_FALSE(job.validate());  // 11 joints are 3 groups
  std::vector<Trs> aos(n);
  job.output = aos;
  std::vector<anim::SoaTrs> right(3);
  job.soa_output = right;
  EXPECT_FALSE(job.validate());  // not both
}

// LayerBlendJob reading SoA layer poses, references and rest, and writing a SoA pose, gives
// the AoS job's floats bit for bit: clips in channels and on a grid, a masked layer, an
// additive one with its joints, the rest fill (the base at a weight below the threshold), the
// tail group.
TEST(LayerBlend, SoaPosesGiveTheAosFloats) {
  const SkeletonData s = chain11();
  const std::size_t n = s.size();
  std::vector<float> mask(n, 0.0f);
  for (std::size_t i = 3; i < 9; ++i) mask[i] = i == 5 ? 0.5f : 1.0f;
  const std::vector<std::size_t> upper = {1, 2, 3, 5, 6, 7, 9};
  for (const bool off_grid : {false, true}) {
    const AnimationClip a = AnimationClip::bind(layerClip(s, 1, {}, off_grid), s).value();
    const AnimationClip b = AnimationClip::bind(layerClip(s, 2, upper, off_grid, true), s).value();
    const AnimationClip d = AnimationClip::bind(layerClip(s, 4, upper, off_grid), s).value();
    const AnimationClip* clips[] = {&a, &b, &a, &d};
    std::vector<Trs> ref(n);
    ASSERT_TRUE((anim::SamplingJob{&d, d.start(), s.rest, ref}.run()));
    std::vector<Trs> poses[4];
    std::vector<anim::SoaTrs> soas[4];
    for (int k = 0; k < 4; ++k) {
      poses[k].resize(n);
      soas[k].resize(anim::soaGroups(n));
      anim::SamplingJob job{clips[k], 0.3f + 0.2f * float(k), s.rest, poses[k]};
      ASSERT_TRUE(job.run());
      job.output = {};
      job.soa_output = soas[k];
      ASSERT_TRUE(job.run());
    }
    const std::vector<anim::SoaTrs> soa_ref = soa(ref), soa_rest = soa(s.rest);
    for (const float base_weight : {1.0f, 0.05f}) {
      std::vector<anim::OverrideLayer> over = {{poses[0], base_weight, {}}, {poses[1], 0.4f, {}}, {poses[2], 0.8f, mask}};
      std::vector<anim::AdditiveLayer> add = {{poses[3], ref, 0.6f, mask, d.animated()}};
      const std::vector<Trs> want = blend(s, over, add);
      for (std::size_t k = 0; k < 3; ++k) over[k].soa_pose = soas[k];
      add[0].soa_pose = soas[3];
      add[0].soa_reference = soa_ref;
      std::vector<Trs> got(n);
      std::vector<anim::SoaTrs> got_soa(anim::soaGroups(n));
      anim::LayerBlendJob job;
      job.overrides = over;
      job.additives = add;
      job.rest = s.rest;
      job.soa_rest = soa_rest;
      job.output = got;
      job.soa_output = got_soa;
      ASSERT_TRUE(job.run());
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_TRUE(sameBits(got[i], want[i])) << "joint " << i << " off grid " << off_grid << " base " << base_weight;
        EXPECT_TRUE(sameBits(anim::soaJoint(got_soa, i), want[i])) << "joint " << i;
      }
      EXPECT_GT(distance(want[4], poses[0][4]), 1e-3f);  // the layers moved it
      job.output = {};  // the SoA pose alone
      ASSERT_TRUE(job.run());
      std::vector<anim::SoaTrs> short_soa(2);
      job.soa_output = short_soa;
      EXPECT_FALSE(job.validate());
      job.soa_output = got_soa;
      over[1].soa_pose = std::span(soas[1]).subspan(1);
      EXPECT_FALSE(job.validate());
    }
  }
}

// LocalToModelJob reading a SoA local pose gives the AoS job's matrices bit for bit (the
// same floats in the same operations), animated mask and tail group included.
TEST(LocalToModel, SoaLocalIsTheAosLocalBitForBit) {
  const SkeletonData s = body();
  const std::vector<Trs> local = randomPose(50);
  const std::vector<anim::SoaTrs> soa_local = soa(local);
  const std::vector<std::uint8_t> animated = {1, 1, 0, 1, 1, 0, 1};
  for (const bool all : {true, false}) {
    std::vector<mat4> want(s.size()), got(s.size());
    anim::LocalToModelJob job;
    job.parents = s.parents;
    job.local = local;
    job.rest_matrix = s.rest_matrix;
    if (!all) job.animated = animated;
    job.root = glm::translate(mat4(1.0f), vec3(0.5f, 0.0f, -1.0f));
    job.output = want;
    ASSERT_TRUE(job.run());
    job.local = {};
    job.soa_local = soa_local;
    job.output = got;
    ASSERT_TRUE(job.run());
    for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(std::memcmp(&got[i], &want[i], sizeof(mat4)), 0) << i;
    job.local = local;  // not both
    EXPECT_FALSE(job.validate());
    job.local = {};
    job.soa_local = std::span(soa_local).subspan(1);
    EXPECT_FALSE(job.validate());
  }
}

}  // namespace
}  // namespace ossa
