// The key grid (keyed clips), its 16-bit form and the SIMD
// local->model pass, each against the frozen pre-issue-17 jobs
// (bench/baseline_anim.hpp) on random clips and poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "anim/fixtures.hpp"
#include "baseline_anim.hpp"
#include "ossa/anim/blend_job.hpp"
#include "ossa/anim/clip.hpp"
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/playback.hpp"
#include "ossa/anim/sampling_job.hpp"

namespace ossa {
namespace {

/// Rotation error in radians between two quaternions (q and -q are equal),
/// well conditioned near 0: 4 atan2(|a - b|, |a + b|) of the normalized pair.
double angleRad(const quat& a, const quat& b) {
  const glm::dquat da = glm::normalize(glm::dquat(a));
  glm::dquat db = glm::normalize(glm::dquat(b));
  if (glm::dot(da, db) < 0.0) db = -db;
  const glm::dquat d = da - db, s = da + db;
  return 4.0 * std::atan2(std::sqrt(glm::dot(d, d)), std::sqrt(glm::dot(s, s)));
}

std::string sci(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

/// A random tree of `n` joints (parent before child) with random rest poses.
SkeletonData randomSkeleton(int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> off(-0.3f, 0.3f);
  std::vector<std::string> names;
  std::vector<std::int32_t> parents;
  std::vector<Trs> rest;
  for (int i = 0; i < n; ++i) {
    names.push_back("j" + std::to_string(i));
    parents.push_back(i == 0 ? -1 : std::int32_t(rng() % unsigned(i)));
    rest.push_back(test::trs({off(rng), 0.2f + off(rng), off(rng)}));
  }
  return test::makeSkeletonData(names, parents, rest);
}

quat randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  return glm::normalize(quat(g(rng), g(rng), g(rng), g(rng)));
}

struct KeyedOptions {
  int keys = 23;
  bool uneven = true;        ///< random key spacing (else even)
  float max_step_rad = 0.6f; ///< rotation change from key to key; large values give far keys
  bool flip_signs = true;    ///< random q / -q per key (the same rotation)
  bool constant_scale = false;
  float translation_range = 0.5f;
};

/// A clip keying T, R and S of every joint but `skip` at the same times.
ClipData keyedClip(const SkeletonData& s, std::mt19937& rng, const KeyedOptions& o, int skip = -1) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ClipData c;
  c.name = "keyed";
  c.start = 0.25f;
  std::vector<float> times = {c.start};
  for (int k = 1; k < o.keys; ++k) times.push_back(times.back() + (o.uneven ? 0.01f + 0.1f * u(rng) : 1.0f / 30.0f));
  c.end = times.back();
  for (std::size_t j = 0; j < s.size(); ++j) {
    if (int(j) == skip) continue;
    JointTrack t;
    t.name = s.names[j];
    t.translation.times = t.rotation.times = times;
    quat q = randomUnit(rng);
    for (int k = 0; k < o.keys; ++k) {
      t.translation.values.push_back(s.rest[j].translation + o.translation_range * vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f));
      const quat dq = glm::angleAxis(o.max_step_rad * u(rng), glm::normalize(vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f + 1e-3f)));
      q = glm::normalize(dq * q);
      t.rotation.values.push_back(o.flip_signs && (rng() & 1) ? -q : q);
    }
    if (o.constant_scale) {
      t.scale.times = {times[0]};
      t.scale.values = {vec3(1.5f, 1.0f, 0.5f)};
    } else {
      t.scale.times = times;
      for (int k = 0; k < o.keys; ++k) t.scale.values.push_back(vec3(0.8f + 0.4f * u(rng), 0.8f + 0.4f * u(rng), 0.8f + 0.4f * u(rng)));
    }
    c.tracks.push_back(std::move(t));
  }
  return c;
}

/// Times to sample: forward 1/60 s steps over three loops, a backwards pass,
/// random seeks, every key time, and outside the clip.
std::vector<float> sampleTimes(const ClipData& c, std::mt19937& rng) {
  std::vector<float> t;
  float x = c.start;
  for (int i = 0; i < 3 * int((c.end - c.start) * 60.0f) + 7; ++i) t.push_back(x = anim::advanceTime(x, 1.0f / 60.0f, 1.0f, true, c.start, c.end));
  for (int i = 0; i < 90; ++i) t.push_back(x = anim::advanceTime(x, 1.0f / 60.0f, -1.3f, true, c.start, c.end));
  std::uniform_real_distribution<float> u(c.start - 0.5f, c.end + 0.5f);
  for (int i = 0; i < 200; ++i) t.push_back(u(rng));
  for (const JointTrack& j : c.tracks)
    for (float k : j.rotation.times) t.push_back(k);
  for (float e : {c.start, c.end, c.start - 1.0f, c.end + 1.0f, std::nextafter(c.end, 0.0f)}) t.push_back(e);
  return t;
}

struct Errors {
  double rotation = 0, translation = 0, scale = 0;
};

/// Largest differences between the new sampler and the baseline over `times`.
Errors compareWithBaseline(const AnimationClip& clip, const ClipData& data, const SkeletonData& s,
                           const std::vector<float>& times) {
  const baseline::Clip base = baseline::bind(data, s);
  std::vector<Trs> mine(s.size()), theirs(s.size());
  Errors e;
  for (float t : times) {
    EXPECT_TRUE((anim::SamplingJob{&clip, t, s.rest, mine}.run()));
    baseline::sample(base, t, s.rest, theirs);
    for (std::size_t j = 0; j < s.size(); ++j) {
      e.rotation = std::max(e.rotation, angleRad(mine[j].rotation, theirs[j].rotation));
      e.translation = std::max(e.translation, double(glm::length(mine[j].translation - theirs[j].translation)));
      e.scale = std::max(e.scale, double(glm::length(mine[j].scale - theirs[j].scale)));
      EXPECT_NEAR(glm::length(mine[j].rotation), 1.0f, 2e-6f);
    }
  }
  return e;
}

TEST(KeyedSampling, GridEqualsTheBaselineAtManyTimes) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    const SkeletonData s = randomSkeleton(int(5 + seed * 3), rng);  // 8..23 joints: partial lane groups
    KeyedOptions o;
    o.uneven = seed % 2 == 0;
    o.max_step_rad = seed <= 3 ? 0.6f : 2.5f;  // 2.5 rad: some key pairs over 120 degrees apart (scalar lanes)
    o.constant_scale = seed % 3 == 0;
    const ClipData data = keyedClip(s, rng, o, seed == 5 ? 2 : -1);  // seed 5: a joint without tracks
    auto clip = AnimationClip::bind(data, s);
    ASSERT_TRUE(clip.ok()) << clip.error().str();
    EXPECT_TRUE(clip->keyGrid());
    EXPECT_FALSE(clip->quantized());
    const Errors e = compareWithBaseline(*clip, data, s, sampleTimes(data, rng));
    RecordProperty("max_rotation_rad_seed" + std::to_string(seed), sci(e.rotation));
    EXPECT_LT(e.rotation, 5e-6) << "seed " << seed;  // float noise of two slerp forms, in radians (measured <= 1.3e-6)
    EXPECT_LT(e.translation, 1e-6) << "seed " << seed;
    EXPECT_LT(e.scale, 1e-6) << "seed " << seed;
  }
}

TEST(KeyedSampling, EndsHoldTheEndKeysExactly) {
  std::mt19937 rng(9);
  const SkeletonData s = randomSkeleton(6, rng);
  const ClipData data = keyedClip(s, rng, KeyedOptions{});
  auto clip = AnimationClip::bind(data, s);
  ASSERT_TRUE(clip.ok() && clip->keyGrid());
  std::vector<Trs> out(s.size());
  for (float t : {data.start - 3.0f, data.start, data.end, data.end + 3.0f}) {
    ASSERT_TRUE((anim::SamplingJob{&*clip, t, s.rest, out}.run()));
    const std::size_t k = t <= data.start ? 0 : data.tracks[0].translation.times.size() - 1;
    for (std::size_t j = 0; j < s.size(); ++j) {
      EXPECT_EQ(out[j].translation, data.tracks[j].translation.values[k]);
      EXPECT_EQ(out[j].scale, data.tracks[j].scale.values[k]);
      EXPECT_LT(angleRad(out[j].rotation, data.tracks[j].rotation.values[k]), 1e-6);
    }
  }
}

TEST(KeyedSampling, ClipsOffTheGridKeepTheChannelsAndTheirResults) {
  std::mt19937 rng(4);
  const SkeletonData s = randomSkeleton(7, rng);
  ClipData data = keyedClip(s, rng, KeyedOptions{});
  ClipData step = data;
  step.tracks[3].translation.interpolation = Interpolation::step;  // a step channel
  ClipData missing = data;
  missing.tracks[1].scale = {};  // a channel with no key: the rest pose
  ClipData other_times = data;
  other_times.tracks[5].rotation.times.edit().back() += 0.01f;
  other_times.end += 0.01f;
  for (const ClipData* c : {&step, &missing, &other_times}) {
    auto clip = AnimationClip::bind(*c, s);
    ASSERT_TRUE(clip.ok());
    EXPECT_FALSE(clip->keyGrid());
    const Errors e = compareWithBaseline(*clip, *c, s, sampleTimes(*c, rng));
    EXPECT_EQ(e.rotation, 0.0);  // the same code as before
    EXPECT_EQ(e.translation, 0.0);
    EXPECT_EQ(e.scale, 0.0);
  }
  std::vector<Trs> out(s.size());
  auto clip = AnimationClip::bind(step, s);
  const auto& tr = step.tracks[3].translation;
  ASSERT_TRUE((anim::SamplingJob{&*clip, 0.5f * (tr.times[4] + tr.times[5]), s.rest, out}.run()));
  EXPECT_EQ(out[3].translation, tr.values[4]);  // step holds the earlier key
}

// The error bound of BindOptions::quantize: rotation <= 1e-4 rad for any unit
// keys (here random rotations over the whole sphere with big steps: component
// ranges near [-1, 1], the worst case), translation and scale <= range / 131070
// per component, i.e. <= 1e-5 of the model's size for this clip.
TEST(KeyedSampling, QuantizedKeysStayWithinTheDocumentedBound) {
  for (unsigned seed = 11; seed <= 14; ++seed) {
    std::mt19937 rng(seed);
    const SkeletonData s = randomSkeleton(20, rng);  // five full lane groups
    KeyedOptions o;
    o.keys = 61;
    o.uneven = false;
    o.max_step_rad = seed == 14 ? 2.5f : 0.5f;
    o.translation_range = 0.2f;
    const ClipData data = keyedClip(s, rng, o);
    BindOptions q;
    q.quantize = true;
    auto clip = AnimationClip::bind(data, s, q);
    ASSERT_TRUE(clip.ok());
    ASSERT_TRUE(clip->quantized());
    // The model's size: the extent of the rest pose's joints in model space.
    std::vector<mat4> model(s.size());
    ASSERT_TRUE((anim::LocalToModelJob{s.parents, s.rest, s.rest_matrix, {}, mat4(1.0f), model}.run()));
    Aabb box;
    for (const mat4& m : model) box.add(vec3(m[3]));
    const double size = glm::length(box.extent());
    const Errors e = compareWithBaseline(*clip, data, s, sampleTimes(data, rng));
    RecordProperty("max_rotation_rad_seed" + std::to_string(seed), sci(e.rotation));
    RecordProperty("max_translation_over_size_seed" + std::to_string(seed), sci(e.translation / size));
    EXPECT_LT(e.rotation, 1e-4) << "seed " << seed;
    // Per component range 0.2 (translation) and 0.4 (scale): <= sqrt(3) * range / 131070 + float rounding.
    EXPECT_LT(e.translation, std::sqrt(3.0) * 0.2 / 131070 + 1e-6) << "seed " << seed;
    EXPECT_LT(e.translation, 1e-5 * size) << "seed " << seed;
    EXPECT_LT(e.scale, std::sqrt(3.0) * 0.4 / 131070 + 1e-6) << "seed " << seed;
    // Half the bytes of the float grid, under ozz's ~9 bytes per key (docs/performance.md).
    EXPECT_LT(double(clip->keyBytes()) / double(clip->keyCount()), 7.5);
  }
}

TEST(KeyedSampling, QuantizingOnlyChangesGridClips) {
  std::mt19937 rng(21);
  const SkeletonData s = randomSkeleton(5, rng);
  ClipData data = keyedClip(s, rng, KeyedOptions{});
  data.tracks[0].rotation.interpolation = Interpolation::step;
  BindOptions q;
  q.quantize = true;
  auto clip = AnimationClip::bind(data, s, q);
  ASSERT_TRUE(clip.ok());
  EXPECT_FALSE(clip->keyGrid());
  EXPECT_FALSE(clip->quantized());
}

// The SIMD local->model pass gives the same floats as the scalar one it replaced.
TEST(KeyedLocalToModel, SameFloatsAsTheBaseline) {
  for (int n : {1, 3, 4, 9, 64}) {
    std::mt19937 rng(static_cast<unsigned>(n));
    const SkeletonData s = randomSkeleton(n, rng);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<Trs> local(s.size());
    std::vector<std::uint8_t> animated(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      local[i] = test::trs({u(rng), u(rng), u(rng)}, randomUnit(rng), vec3(1.0f + 0.5f * u(rng), 1.0f, 0.7f));
      animated[i] = rng() % 4 != 0;
    }
    const mat4 root = glm::translate(mat4(1.0f), vec3(1, 2, 3)) * glm::mat4_cast(randomUnit(rng));
    std::vector<mat4> mine(s.size()), theirs(s.size());
    for (std::span<const std::uint8_t> mask : {std::span<const std::uint8_t>(animated), std::span<const std::uint8_t>()}) {
      ASSERT_TRUE((anim::LocalToModelJob{s.parents, local, s.rest_matrix, mask, root, mine}.run()));
      baseline::localToModel(s.parents, local, s.rest_matrix, mask, root, theirs);
      for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(mine[i], theirs[i]) << "joint " << i << " of " << n;
    }
  }
}

// BlendJob gives the baseline's floats: the same slerp, four joints at a time.
TEST(KeyedBlend, SameAsTheBaseline) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int n : {1, 4, 7, 33}) {
    const std::size_t m = static_cast<std::size_t>(n);
    std::vector<Trs> a(m), b(m), mine(m), theirs(m);
    for (int i = 0; i < n; ++i) {
      a[std::size_t(i)] = test::trs({u(rng), u(rng), u(rng)}, randomUnit(rng), vec3(1.0f + u(rng)));
      // Near and far pairs: within 120 degrees (polynomial) and beyond (trigonometric form).
      const quat q = i % 3 == 0 ? randomUnit(rng) : glm::normalize(a[std::size_t(i)].rotation * glm::angleAxis(0.3f * u(rng), glm::normalize(vec3(1, u(rng), 0.5f))));
      b[std::size_t(i)] = test::trs({u(rng), u(rng), u(rng)}, i % 2 ? -q : q, vec3(1.0f + u(rng)));
    }
    for (float w : {0.0f, 0.25f, 0.5f, 0.9f, 1.0f}) {
      ASSERT_TRUE((anim::BlendJob{a, b, w, mine}.run()));
      baseline::blend(a, b, w, theirs);
      for (std::size_t i = 0; i < std::size_t(n); ++i) {
        EXPECT_EQ(mine[i].translation, theirs[i].translation);
        EXPECT_EQ(mine[i].scale, theirs[i].scale);
        EXPECT_EQ(mine[i].rotation, theirs[i].rotation) << "w " << w << " joint " << i;
      }
    }
  }
}

}  // namespace
}  // namespace ossa
