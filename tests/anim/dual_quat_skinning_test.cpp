// Dual-quaternion skinning: DualQuatPaletteJob and DualQuatSkinningJob
// against linear blending, the candy-wrapper tube, Blender's scale split and
// the fallbacks for degenerate palettes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "ossa/anim/dual_quat_palette_job.hpp"
#include "ossa/anim/dual_quat_skinning_job.hpp"
#include "ossa/anim/palette_job.hpp"
#include "ossa/anim/skinning_job.hpp"

namespace ossa {
namespace {

constexpr float kPi = 3.14159265358979f;

/// A skin whose joint i is skeleton node i, bound at `bind[i]` (mesh space).
SkinData makeSkin(const std::vector<mat4>& bind) {
  SkinData s;
  for (std::size_t i = 0; i < bind.size(); ++i) {
    s.joints.push_back(std::int32_t(i));
    s.inverse_bind.push_back(glm::inverse(bind[i]));
  }
  return s;
}

/// Linear and DQ palettes of `model` for `skin`.
struct Palettes {
  std::vector<mat4> linear, scale;
  std::vector<DualQuat> dq;
  bool scaled = false;
};

Palettes palettes(const std::vector<mat4>& model, const SkinData& skin) {
  Palettes p;
  p.linear.resize(skin.joints.size());
  p.dq.resize(skin.joints.size());
  p.scale.resize(skin.joints.size());
  EXPECT_TRUE((anim::PaletteJob{model, &skin, p.linear}.run()));
  EXPECT_TRUE((anim::DualQuatPaletteJob{model, &skin, p.linear, p.dq, p.scale, &p.scaled}.run()));
  return p;
}

struct Mesh {
  std::vector<vec3> pos, nrm;
  std::vector<u16vec4> joints;
  std::vector<vec4> weights;
};

std::vector<vec3> skinLinear(const Mesh& m, const Palettes& p, std::vector<vec3>* normals = nullptr) {
  std::vector<vec3> out(m.pos.size()), out_n(m.nrm.size());
  anim::SkinningJob job{{m.pos, m.nrm, m.joints, m.weights, out, out_n}, p.linear};
  EXPECT_TRUE(job.run());
  if (normals) *normals = out_n;
  return out;
}

std::vector<vec3> skinDq(const Mesh& m, const Palettes& p, std::vector<vec3>* normals = nullptr) {
  std::vector<vec3> out(m.pos.size()), out_n(m.nrm.size());
  anim::DualQuatSkinningJob job;
  job.palette = p.dq;
  if (p.scaled) job.scale = p.scale;
  job.positions = m.pos;
  job.normals = m.nrm;
  job.joints = m.joints;
  job.weights = m.weights;
  job.out_positions = out;
  job.out_normals = out_n;
  EXPECT_TRUE(job.run());
  if (normals) *normals = out_n;
  return out;
}

/// Random rigid (scale = 1) or scaled (per-axis scale in [0.3, 3]) joint matrices.
std::vector<mat4> randomModel(std::mt19937& rng, std::size_t n, bool scaled) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), s(0.3f, 3.0f);
  std::vector<mat4> m(n);
  for (mat4& x : m) {
    const quat q = glm::normalize(quat(u(rng), u(rng), u(rng), u(rng)));
    x = toMatrix(Trs{vec3(u(rng), u(rng), u(rng)), q, scaled ? vec3(s(rng), s(rng), s(rng)) : vec3(1.0f)});
  }
  return m;
}

Mesh randomMesh(std::mt19937& rng, std::size_t n, std::uint16_t joints, bool single) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), w01(0.05f, 1.0f);
  std::uniform_int_distribution<int> ji(0, joints - 1);
  Mesh m;
  for (std::size_t i = 0; i < n; ++i) {
    m.pos.push_back(vec3(u(rng), u(rng), u(rng)));
    m.nrm.push_back(glm::normalize(vec3(u(rng), u(rng), u(rng)) + vec3(0.0f, 0.0f, 0.01f)));
    m.joints.push_back(u16vec4(ji(rng), ji(rng), ji(rng), ji(rng)));
    const vec4 w = single ? vec4(1.0f, 0.0f, 0.0f, 0.0f) : vec4(w01(rng), w01(rng), w01(rng), w01(rng));
    m.weights.push_back(w / (w.x + w.y + w.z + w.w));
  }
  return m;
}

float worst(const std::vector<vec3>& a, const std::vector<vec3>& b) {
  float d = 0.0f;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, glm::length(a[i] - b[i]));
  return d;
}

bool allFinite(const std::vector<vec3>& v) {
  for (const vec3& p : v)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
  return true;
}

TEST(DualQuatSkinning, SingleInfluenceEqualsLinear) {
  std::mt19937 rng(14);
  for (bool scaled : {false, true}) {
    const SkinData skin = makeSkin(randomModel(rng, 16, false));
    const Palettes p = palettes(randomModel(rng, 16, scaled), skin);
    EXPECT_EQ(p.scaled, scaled);
    const Mesh m = randomMesh(rng, 2000, 16, true);
    std::vector<vec3> nl, nd;
    const auto lin = skinLinear(m, p, &nl), dq = skinDq(m, p, &nd);
    EXPECT_LE(worst(lin, dq), 1e-5f) << (scaled ? "scaled" : "rigid") << " palette";
    if (!scaled) {  // scaled: both use the matrix, not its inverse transpose, but in another order
      EXPECT_LE(worst(nl, nd), 1e-5f) << "normals";
    }
  }
}

TEST(DualQuatSkinning, ScaledJointSplitsIntoRigidTimesScale) {
  // Blender's split: P = R * S exactly, R rigid, and R's Y axis is the posed joint's Y axis.
  std::mt19937 rng(7);
  const SkinData skin = makeSkin(randomModel(rng, 32, false));
  const std::vector<mat4> model = randomModel(rng, 32, true);
  const Palettes p = palettes(model, skin);
  ASSERT_TRUE(p.scaled);
  for (std::size_t i = 0; i < model.size(); ++i) {
    const mat4 r = rigidFromDualQuat(p.dq[i]);
    EXPECT_TRUE(isRigid(r));
    const mat4 back = r * p.scale[i];
    for (int c = 0; c < 4; ++c) EXPECT_LE(glm::length(back[c] - p.linear[i][c]), 2e-5f) << "joint " << i;
    // Rigid bind: R = rot(M) * bind^-1, so R * bind has M's unit Y axis.
    const vec3 y = vec3((r * glm::inverse(skin.inverse_bind[i]))[1]);
    EXPECT_LE(glm::length(y - glm::normalize(vec3(model[i][1]))), 1e-5f);
  }
}

/// Area of a closed polygon projected on the XZ plane (shoelace).
float areaXZ(const std::vector<vec3>& ring) {
  float a = 0.0f;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const vec3& p = ring[i];
    const vec3& q = ring[(i + 1) % ring.size()];
    a += p.x * q.z - q.x * p.z;
  }
  return 0.5f * std::abs(a);
}

TEST(DualQuatSkinning, TwistedTubeKeepsItsCrossSection) {
  // A tube along +Y, radius 0.1, joint 0 at y = 0 and joint 1 at y = 1 (the
  // "elbow"); weights go from joint 0 to joint 1 over y in [0.5, 1.5], so the
  // ring at the joint is 50/50. Joint 1 twists 180 degrees about the bone axis.
  const SkinData skin = makeSkin({mat4(1.0f), glm::translate(mat4(1.0f), vec3(0, 1, 0))});
  Mesh ring;
  constexpr int kSides = 64;
  for (int i = 0; i < kSides; ++i) {
    const float a = 2.0f * kPi * float(i) / kSides;
    ring.pos.push_back(vec3(0.1f * std::cos(a), 1.0f, 0.1f * std::sin(a)));
    ring.nrm.push_back(vec3(std::cos(a), 0.0f, std::sin(a)));
    ring.joints.push_back(u16vec4(0, 1, 0, 0));
    ring.weights.push_back(vec4(0.5f, 0.5f, 0.0f, 0.0f));
  }
  const mat4 twist = glm::translate(mat4(1.0f), vec3(0, 1, 0)) * glm::rotate(mat4(1.0f), kPi, vec3(0, 1, 0));
  const Palettes p = palettes({mat4(1.0f), twist}, skin);
  EXPECT_FALSE(p.scaled);
  const float rest = areaXZ(ring.pos);
  const float lin = areaXZ(skinLinear(ring, p)) / rest;
  const float dq = areaXZ(skinDq(ring, p)) / rest;
  std::printf("twisted tube, 180 deg: cross-section at the joint keeps %.1f %% (dual quaternions), %.1f %% (linear)\n",
              100.0 * dq, 100.0 * lin);
  EXPECT_GE(dq, 0.95f);  // measured: 100 %
  EXPECT_LE(lin, 0.05f);  // measured: 0 % (the ring collapses to the bone axis: the candy wrapper)
}

TEST(DualQuatSkinning, ZeroScaleFallsBackToTheLinearMatrix) {
  // A joint scaled to zero (a common way to hide a part) has no rotation to read:
  // the documented fallback deforms it with the linear matrix itself.
  std::mt19937 rng(3);
  const SkinData skin = makeSkin(randomModel(rng, 4, false));
  std::vector<mat4> model = randomModel(rng, 4, false);
  model[2] = model[2] * glm::scale(mat4(1.0f), vec3(0.0f));
  model[3] = model[3] * glm::scale(mat4(1.0f), vec3(1.0f, 0.0f, 1.0f));  // one axis
  const Palettes p = palettes(model, skin);
  EXPECT_TRUE(p.scaled);
  const Mesh single = randomMesh(rng, 500, 4, true);
  const auto dq = skinDq(single, p);
  EXPECT_TRUE(allFinite(dq));
  EXPECT_LE(worst(dq, skinLinear(single, p)), 1e-5f);
  std::vector<vec3> normals;
  const auto blended = skinDq(randomMesh(rng, 500, 4, false), p, &normals);
  EXPECT_TRUE(allFinite(blended));
  EXPECT_TRUE(allFinite(normals));
}

TEST(DualQuatSkinning, NanPaletteFallsBackToTheBindPose) {
  std::mt19937 rng(9);
  const SkinData skin = makeSkin(randomModel(rng, 3, false));
  std::vector<mat4> model = randomModel(rng, 3, false);
  model[1][0].x = std::numeric_limits<float>::quiet_NaN();
  model[2][3].y = std::numeric_limits<float>::infinity();
  const Palettes p = palettes(model, skin);
  Mesh m = randomMesh(rng, 300, 3, false);
  std::vector<vec3> normals;
  EXPECT_TRUE(allFinite(skinDq(m, p, &normals)));
  EXPECT_TRUE(allFinite(normals));
  // Documented fallback: a non-finite joint is the identity, so a vertex bound to it alone stays put.
  for (u16vec4& j : m.joints) j = u16vec4(1, 0, 0, 0);
  for (vec4& w : m.weights) w = vec4(1, 0, 0, 0);
  EXPECT_LE(worst(skinDq(m, p), m.pos), 1e-6f);
}

TEST(DualQuatSkinning, AntipodalQuaternionsBlendTheShortWay) {
  // The same rotation as q and -q: blending them must not cancel.
  Palettes p;
  const mat4 r = glm::rotate(mat4(1.0f), 0.7f, vec3(0, 0, 1));
  p.dq = {dualQuatFromRigid(r), dualQuatFromRigid(r)};
  p.dq[1].real = -p.dq[1].real;
  p.dq[1].dual = -p.dq[1].dual;
  p.linear = {r, r};
  Mesh m;
  m.pos = {vec3(1, 0, 0)};
  m.joints = {u16vec4(0, 1, 0, 0)};
  m.weights = {vec4(0.5f, 0.5f, 0, 0)};
  EXPECT_LE(worst(skinDq(m, p), skinLinear(m, p)), 1e-6f);
}

TEST(DualQuatSkinning, RejectsMismatchedSpans) {
  std::vector<DualQuat> dq(2);
  std::vector<mat4> scale(3);
  std::vector<vec3> pos(1), out(1);
  std::vector<u16vec4> joints{u16vec4(0, 1, 0, 2)};
  std::vector<vec4> w{vec4(1, 0, 0, 0)};
  anim::DualQuatSkinningJob job;
  job.palette = dq;
  job.positions = pos;
  job.joints = joints;
  job.weights = w;
  job.out_positions = out;
  EXPECT_FALSE(job.validate());  // joint 2 outside the palette
  joints[0] = u16vec4(0, 1, 0, 0);
  EXPECT_TRUE(job.validate());
  job.scale = scale;
  EXPECT_FALSE(job.validate());  // scale not the palette's size
}

}  // namespace
}  // namespace ossa
