// ossa_make_sample: writes the sample character of docs/sample.md.
//
// A 1.8 m humanoid (14 joints), one smooth skinned mesh made of tapered
// capsules, a 256x256 texture and three looping clips (idle, walk, wave),
// plus a run clip in a file of its own (STEM_run.dae, the armature and the clip),
// as COLLADA 1.4.1 in the layout Blender's exporter uses: once with
// <triangles> and once with <polylist> (quads and pole triangles). Output is
// deterministic: no clock, no random device, floats in shortest round-trip form.
//
//   ossa_make_sample --out DIR [--name STEM] [--density N] [--only-triangles]
//
// Writes DIR/STEM.dae, DIR/STEM_polylist.dae, DIR/STEM_run.dae and DIR/STEM.png (STEM defaults
// to "character"). --density scales the tessellation: positions grow with N^2
// (N=1: ~2.8k positions; N=7: ~145k, ~35 MB as triangles, for the import benchmark).
#include <CLI/CLI.hpp>
#include <pugixml.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "ossa/assets/image_io.hpp"
#include "ossa/core/math.hpp"

namespace {

using ossa::mat4;
using ossa::quat;
using ossa::vec2;
using ossa::vec3;

constexpr float kPi = std::numbers::pi_v<float>;
constexpr int kTexSize = 256;
constexpr float kFps = 30.0f;

// ---------------------------------------------------------------------------
// Skeleton

struct Joint {
  const char* name;
  int parent;  ///< index into kJoints, -1 for the root
  vec3 head;   ///< bind-pose position, engine space (Y up, metres, facing +Z)
};

// Parent before child. "_L" is the character's left, on +X.
const std::array<Joint, 14> kJoints = {{
    {"root", -1, {0.0f, 1.00f, 0.0f}},  // hips (body bone 1)
    {"chest", 0, {0.0f, 1.14f, 0.0f}},  // body bone 2
    {"neck", 1, {0.0f, 1.50f, 0.0f}},
    {"head", 2, {0.0f, 1.60f, 0.0f}},
    {"upperarm_L", 1, {0.20f, 1.46f, 0.0f}},
    {"lowerarm_L", 4, {0.22f, 1.16f, 0.0f}},
    {"upperarm_R", 1, {-0.20f, 1.46f, 0.0f}},
    {"lowerarm_R", 6, {-0.22f, 1.16f, 0.0f}},
    {"thigh_L", 0, {0.10f, 0.95f, 0.0f}},
    {"shin_L", 8, {0.10f, 0.52f, 0.0f}},
    {"foot_L", 9, {0.10f, 0.08f, 0.0f}},
    {"thigh_R", 0, {-0.10f, 0.95f, 0.0f}},
    {"shin_R", 11, {-0.10f, 0.52f, 0.0f}},
    {"foot_R", 12, {-0.10f, 0.08f, 0.0f}},
}};
constexpr int kJointCount = static_cast<int>(kJoints.size());

int jointIndex(std::string_view name) {
  for (int i = 0; i < kJointCount; ++i)
    if (name == kJoints[i].name) return i;
  return -1;
}

vec3 bindLocal(int j) {
  const int p = kJoints[j].parent;
  return p < 0 ? kJoints[j].head : kJoints[j].head - kJoints[p].head;
}

// ---------------------------------------------------------------------------
// Texture: four regions, row 0 at the top.

struct Region {
  int x0, y0, w, h;
};
constexpr Region kFace{0, 0, 128, 64};       // head: skin, hair, eyes, mouth
constexpr Region kSkin{128, 0, 128, 64};     // neck, forearms and hands
constexpr Region kShirt{0, 64, 256, 64};     // chest, upper arms
constexpr Region kTrousers{0, 128, 256, 64}; // pelvis, thighs, shins
constexpr Region kShoes{0, 192, 256, 64};    // feet

std::uint32_t hash2(int x, int y) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^ static_cast<std::uint32_t>(y) * 0xd8163841u;
  h ^= h >> 13;
  h *= 0x85ebca6bu;
  h ^= h >> 16;
  return h;
}

std::vector<std::uint8_t> makeTexture() {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(kTexSize) * kTexSize * 4);
  auto inside = [](const Region& r, int x, int y) { return x >= r.x0 && x < r.x0 + r.w && y >= r.y0 && y < r.y0 + r.h; };
  for (int y = 0; y < kTexSize; ++y) {
    for (int x = 0; x < kTexSize; ++x) {
      vec3 c(1.0f, 0.0f, 1.0f);
      const float noise = static_cast<float>(hash2(x, y) % 13) / 255.0f - 6.0f / 255.0f;
      const vec3 skin(0.88f, 0.68f, 0.55f);
      if (inside(kFace, x, y)) {
        const float u = (static_cast<float>(x - kFace.x0) + 0.5f) / static_cast<float>(kFace.w);
        const float v = 1.0f - (static_cast<float>(y - kFace.y0) + 0.5f) / static_cast<float>(kFace.h);  // 0 chin, 1 crown
        c = skin;
        const float back = std::abs(u - 0.75f);
        if (v > 0.80f || (v > 0.42f && back < 0.22f)) c = vec3(0.28f, 0.17f, 0.09f);  // hair
        for (float eu : {0.25f - 0.045f, 0.25f + 0.045f}) {
          const float du = (u - eu) * static_cast<float>(kFace.w), dv = (v - 0.60f) * static_cast<float>(kFace.h);
          const float d2 = du * du + dv * dv;
          if (d2 < 9.0f) c = vec3(0.97f);
          if (d2 < 2.5f) c = vec3(0.10f, 0.25f, 0.55f);
        }
        if (std::abs(u - 0.25f) < 0.04f && std::abs(v - 0.36f) < 0.025f) c = vec3(0.70f, 0.15f, 0.15f);  // mouth
      } else if (inside(kSkin, x, y)) {
        c = skin;
      } else if (inside(kShirt, x, y)) {
        c = ((y / 6) % 2 == 0) ? vec3(0.80f, 0.16f, 0.14f) : vec3(0.92f, 0.90f, 0.84f);  // striped shirt
      } else if (inside(kTrousers, x, y)) {
        c = vec3(0.16f, 0.24f, 0.48f);
        if (((x / 16) + (y / 16)) % 2 == 0) c *= 0.85f;  // faint check
        if (x % 32 == 0) c = vec3(0.75f, 0.60f, 0.20f);   // seams
      } else if (inside(kShoes, x, y)) {
        c = (y > kShoes.y0 + kShoes.h - 14) ? vec3(0.12f, 0.10f, 0.08f) : vec3(0.40f, 0.24f, 0.12f);
      }
      c = glm::clamp(c + vec3(noise), vec3(0.0f), vec3(1.0f));
      std::uint8_t* p = &px[(static_cast<std::size_t>(y) * kTexSize + x) * 4];
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(c[k] * 255.0f));
      p[3] = 255;
    }
  }
  return px;
}

// ---------------------------------------------------------------------------
// Mesh: one capsule per part, merged; positions shared by the faces around
// them (a ring's seam and the poles have one position but several UVs).

struct Part {
  const char* bone;
  vec3 a, b;         ///< axis end points, world space
  float ra, rb;      ///< radius at a and b
  float sx = 1.0f;   ///< cross-section scale along the first radial axis
  float sz = 1.0f;   ///< cross-section scale along the second radial axis
  Region region;
};

const Part kParts[] = {
    {"root", {-0.09f, 0.96f, 0.0f}, {0.09f, 0.96f, 0.0f}, 0.125f, 0.125f, 1.0f, 0.85f, kTrousers},
    {"chest", {0.0f, 1.12f, 0.0f}, {0.0f, 1.42f, 0.0f}, 0.125f, 0.14f, 1.25f, 0.8f, kShirt},
    {"neck", {0.0f, 1.48f, 0.0f}, {0.0f, 1.60f, 0.0f}, 0.05f, 0.045f, 1.0f, 1.0f, kSkin},
    {"head", {0.0f, 1.67f, 0.01f}, {0.0f, 1.70f, 0.01f}, 0.10f, 0.10f, 0.9f, 1.0f, kFace},
    {"upperarm_L", {0.20f, 1.46f, 0.0f}, {0.22f, 1.16f, 0.0f}, 0.055f, 0.045f, 1.0f, 1.0f, kShirt},
    {"lowerarm_L", {0.22f, 1.16f, 0.0f}, {0.24f, 0.90f, 0.0f}, 0.045f, 0.035f, 1.0f, 1.0f, kSkin},
    {"upperarm_R", {-0.20f, 1.46f, 0.0f}, {-0.22f, 1.16f, 0.0f}, 0.055f, 0.045f, 1.0f, 1.0f, kShirt},
    {"lowerarm_R", {-0.22f, 1.16f, 0.0f}, {-0.24f, 0.90f, 0.0f}, 0.045f, 0.035f, 1.0f, 1.0f, kSkin},
    {"thigh_L", {0.10f, 0.95f, 0.0f}, {0.10f, 0.52f, 0.0f}, 0.08f, 0.06f, 1.0f, 1.0f, kTrousers},
    {"shin_L", {0.10f, 0.52f, 0.0f}, {0.10f, 0.10f, 0.0f}, 0.058f, 0.045f, 1.0f, 1.0f, kTrousers},
    {"foot_L", {0.10f, 0.05f, -0.02f}, {0.10f, 0.04f, 0.15f}, 0.045f, 0.04f, 1.0f, 1.0f, kShoes},
    {"thigh_R", {-0.10f, 0.95f, 0.0f}, {-0.10f, 0.52f, 0.0f}, 0.08f, 0.06f, 1.0f, 1.0f, kTrousers},
    {"shin_R", {-0.10f, 0.52f, 0.0f}, {-0.10f, 0.10f, 0.0f}, 0.058f, 0.045f, 1.0f, 1.0f, kTrousers},
    {"foot_R", {-0.10f, 0.05f, -0.02f}, {-0.10f, 0.04f, 0.15f}, 0.045f, 0.04f, 1.0f, 1.0f, kShoes},
};

struct Corner {
  std::uint32_t p, n, t;  ///< position, normal and texcoord index
};

struct Influence {
  int joint;
  float weight;
};

struct Mesh {
  std::vector<vec3> positions;
  std::vector<vec3> normals;  ///< one per position (smooth), its own index stream
  std::vector<vec2> uvs;      ///< COLLADA convention: t up
  std::vector<std::vector<Influence>> weights;  ///< per position, sum 1, at most 4
  std::vector<std::vector<Corner>> faces;       ///< triangles and quads, counter-clockwise
};

float smoothstep01(float s) {
  s = std::clamp(s, 0.0f, 1.0f);
  return s * s * (3.0f - 2.0f * s);
}

float distanceToSegment(vec3 p, vec3 a, vec3 b) {
  const vec3 ab = b - a;
  const float t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
  return glm::length(p - (a + ab * t));
}

/// Smooth weights by distance from the joints that connect `bone` to its
/// parent and children: 1/2 each at a joint, fading to 0 over `kBlend` metres
/// beyond the surface. Joints shared by several bones (hips, shoulders) give
/// 3 or 4 influences.
std::vector<Influence> weightsFor(vec3 p, int bone, const Part& part) {
  constexpr float kBlend = 0.11f;
  const float surface = distanceToSegment(p, part.a, part.b);
  std::vector<Influence> w{{bone, 1.0f}};
  auto blend = [&](int other, vec3 at) {
    const float d = std::max(0.0f, glm::length(p - at) - surface);
    const float f = 1.0f - smoothstep01(d / kBlend);
    if (f > 1e-3f) w.push_back({other, f});
  };
  if (kJoints[bone].parent >= 0) blend(kJoints[bone].parent, kJoints[bone].head);
  for (int c = 0; c < kJointCount; ++c)
    if (kJoints[c].parent == bone) blend(c, kJoints[c].head);
  std::stable_sort(w.begin(), w.end(), [](const Influence& x, const Influence& y) { return x.weight > y.weight; });
  if (w.size() > 4) w.resize(4);
  float sum = 0.0f;
  for (const auto& i : w) sum += i.weight;
  for (auto& i : w) i.weight /= sum;
  // Make the written values sum to 1 exactly (in float) by giving the rest to the largest.
  float rest = 1.0f;
  for (std::size_t k = 1; k < w.size(); ++k) rest -= w[k].weight;
  w[0].weight = rest;
  return w;
}

void addCapsule(Mesh& mesh, const Part& part, int density) {
  const int bone = jointIndex(part.bone);
  const float len = glm::length(part.b - part.a);
  const vec3 d = (part.b - part.a) / len;
  vec3 ref = std::abs(d.x) < 0.9f ? vec3(1, 0, 0) : vec3(0, 0, 1);
  const vec3 e1 = glm::normalize(ref - d * glm::dot(ref, d));
  const vec3 e2 = glm::cross(e1, d);

  const int segments = 16 * density;
  const int cap = 4 * density;
  const int body = std::max(2, static_cast<int>(std::lround(len / 0.05f))) * density;

  // The profile from pole a to pole b: axial offset along d from the centre point,
  // radius, and the unit normal in (radial, axial) terms.
  struct Ring {
    vec3 centre;
    float radius;
    float n_radial, n_axial;
  };
  std::vector<Ring> rings;
  for (int i = 1; i <= cap; ++i) {  // bottom hemisphere, ending at the equator
    const float th = -kPi / 2 + kPi / 2 * static_cast<float>(i) / static_cast<float>(cap);
    rings.push_back({part.a + d * (part.ra * std::sin(th)), part.ra * std::cos(th), std::cos(th), std::sin(th)});
  }
  const float slope = (part.rb - part.ra) / len;
  const float nr = 1.0f / std::sqrt(1.0f + slope * slope);
  for (int j = 1; j < body; ++j) {
    const float t = static_cast<float>(j) / static_cast<float>(body);
    rings.push_back({part.a + d * (len * t), part.ra + (part.rb - part.ra) * t, nr, -slope * nr});
  }
  for (int i = 0; i < cap; ++i) {  // top hemisphere, from the equator
    const float th = kPi / 2 * static_cast<float>(i) / static_cast<float>(cap);
    rings.push_back({part.b + d * (part.rb * std::sin(th)), part.rb * std::cos(th), std::cos(th), std::sin(th)});
  }
  const int ring_count = static_cast<int>(rings.size());

  auto emit = [&](vec3 pos, vec3 local_normal_radial, float n_axial) {
    // Elliptic cross-section: scale offsets along e1/e2, normals by the inverse.
    vec3 n = e1 * (glm::dot(local_normal_radial, e1) / part.sx) + e2 * (glm::dot(local_normal_radial, e2) / part.sz) +
             d * n_axial;
    mesh.positions.push_back(pos);
    mesh.normals.push_back(glm::normalize(n));
    mesh.weights.push_back(weightsFor(pos, bone, part));
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
  };
  auto uvAt = [&](float u, float v) {  // u around, v from pole a (0) to pole b (1)
    const Region& r = part.region;
    const float x = static_cast<float>(r.x0) + 1.0f + u * static_cast<float>(r.w - 2);
    const float y = static_cast<float>(r.y0) + 1.0f + (1.0f - v) * static_cast<float>(r.h - 2);
    mesh.uvs.emplace_back(x / kTexSize, 1.0f - y / kTexSize);
    return static_cast<std::uint32_t>(mesh.uvs.size() - 1);
  };

  const std::uint32_t pole_a = emit(part.a - d * part.ra, vec3(0.0f), -1.0f);
  std::vector<std::uint32_t> ring_pos(static_cast<std::size_t>(ring_count) * segments);
  std::vector<std::uint32_t> ring_uv(static_cast<std::size_t>(ring_count) * (segments + 1));
  for (int k = 0; k < ring_count; ++k) {
    const Ring& r = rings[k];
    const float v = static_cast<float>(k + 1) / static_cast<float>(ring_count + 1);
    for (int s = 0; s <= segments; ++s) {
      const float u = static_cast<float>(s) / static_cast<float>(segments);
      if (s < segments) {
        const float phi = 2.0f * kPi * u;
        const vec3 radial = e1 * std::cos(phi) + e2 * std::sin(phi);
        const vec3 offset = e1 * (std::cos(phi) * part.sx) + e2 * (std::sin(phi) * part.sz);
        ring_pos[static_cast<std::size_t>(k) * segments + s] = emit(r.centre + offset * r.radius, radial * r.n_radial, r.n_axial);
      }
      ring_uv[static_cast<std::size_t>(k) * (segments + 1) + s] = uvAt(u, v);
    }
  }
  const std::uint32_t pole_b = emit(part.b + d * part.rb, vec3(0.0f), 1.0f);

  auto P = [&](int k, int s) { return ring_pos[static_cast<std::size_t>(k) * segments + (s % segments)]; };
  auto T = [&](int k, int s) { return ring_uv[static_cast<std::size_t>(k) * (segments + 1) + s]; };
  auto addFace = [&](std::vector<Corner> f) {
    // Counter-clockwise seen from outside: agree with the vertex normals.
    const vec3 a = mesh.positions[f[0].p], b = mesh.positions[f[1].p], c = mesh.positions[f[2].p];
    vec3 avg(0.0f);
    for (const auto& corner : f) avg += mesh.normals[corner.n];
    if (glm::dot(glm::cross(b - a, c - a), avg) < 0.0f) std::reverse(f.begin() + 1, f.end());
    mesh.faces.push_back(std::move(f));
  };
  for (int s = 0; s < segments; ++s) {
    const float um = (static_cast<float>(s) + 0.5f) / static_cast<float>(segments);
    addFace({{pole_a, pole_a, uvAt(um, 0.0f)}, {P(0, s + 1), P(0, s + 1), T(0, s + 1)}, {P(0, s), P(0, s), T(0, s)}});
  }
  for (int k = 0; k + 1 < ring_count; ++k)
    for (int s = 0; s < segments; ++s)
      addFace({{P(k, s), P(k, s), T(k, s)},
               {P(k, s + 1), P(k, s + 1), T(k, s + 1)},
               {P(k + 1, s + 1), P(k + 1, s + 1), T(k + 1, s + 1)},
               {P(k + 1, s), P(k + 1, s), T(k + 1, s)}});
  const int last = ring_count - 1;
  for (int s = 0; s < segments; ++s) {
    const float um = (static_cast<float>(s) + 0.5f) / static_cast<float>(segments);
    addFace({{pole_b, pole_b, uvAt(um, 1.0f)}, {P(last, s), P(last, s), T(last, s)}, {P(last, s + 1), P(last, s + 1), T(last, s + 1)}});
  }
}

Mesh makeMesh(int density) {
  Mesh m;
  for (const Part& p : kParts) addCapsule(m, p, density);
  return m;
}

// ---------------------------------------------------------------------------
// Clips: each a function of the local time tau in [0, duration] that returns a
// local rotation and a translation offset per joint; every one is periodic over
// its duration, so the first and last keys are the same pose and the clip loops.

struct Pose {
  std::array<quat, kJointCount> rotation;
  std::array<vec3, kJointCount> offset;
  Pose() {
    rotation.fill(quat(1, 0, 0, 0));
    offset.fill(vec3(0.0f));
  }
  void rotate(const char* joint, vec3 axis, float angle) {
    const int j = jointIndex(joint);
    rotation[j] = rotation[j] * glm::angleAxis(angle, axis);
  }
};

const vec3 kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);

/// Idle, 2 s: breathing, a slight sway, the head looking around a little.
Pose idle(float tau) {
  const float w = 2.0f * kPi * tau / 2.0f;
  Pose p;
  p.offset[0] = vec3(0.012f * std::sin(w), -0.004f * (1.0f - std::cos(2.0f * w)), 0.0f);
  p.rotate("root", kY, 0.03f * std::sin(w));
  p.rotate("chest", kZ, -0.015f * std::sin(w));
  p.rotate("chest", kX, -0.03f * (0.5f - 0.5f * std::cos(w)));  // breathing
  p.rotate("head", kY, 0.08f * std::sin(w));
  p.rotate("head", kX, 0.03f * std::sin(2.0f * w));
  p.rotate("upperarm_L", kZ, 0.06f + 0.02f * std::sin(w));
  p.rotate("upperarm_R", kZ, -0.06f - 0.02f * std::sin(w));
  p.rotate("lowerarm_L", kX, -0.12f);
  p.rotate("lowerarm_R", kX, -0.12f);
  p.rotate("thigh_L", kZ, -0.012f * std::sin(w));
  p.rotate("thigh_R", kZ, -0.012f * std::sin(w));
  return p;
}

/// A gait's legs and upper arms at phase angle ph: the legs swing in opposition
/// (the left one forward as sin(ph) rises), each knee bends in its swing, the arms
/// swing against the legs.
struct Gait {
  float thigh_lean, thigh_swing;  ///< radians: the thighs' mean and amplitude
  float shin_bend, shin_knee;     ///< radians: the knees' least bend and the bend added in the swing
  float foot_swing;               ///< radians
  float arm_out, arm_swing;       ///< radians: the upper arms' spread from the body and their swing
};

void gait(Pose& p, float ph, const Gait& g) {
  const float knee_l = 0.5f + 0.5f * std::cos(ph), knee_r = 0.5f - 0.5f * std::cos(ph);
  p.rotate("thigh_L", kX, g.thigh_lean - g.thigh_swing * std::sin(ph));
  p.rotate("thigh_R", kX, g.thigh_lean + g.thigh_swing * std::sin(ph));
  p.rotate("shin_L", kX, g.shin_bend + g.shin_knee * knee_l * knee_l);
  p.rotate("shin_R", kX, g.shin_bend + g.shin_knee * knee_r * knee_r);
  p.rotate("foot_L", kX, g.foot_swing * std::sin(ph));
  p.rotate("foot_R", kX, -g.foot_swing * std::sin(ph));
  p.rotate("upperarm_L", kZ, g.arm_out);
  p.rotate("upperarm_R", kZ, -g.arm_out);
  p.rotate("upperarm_L", kX, g.arm_swing * std::sin(ph));
  p.rotate("upperarm_R", kX, -g.arm_swing * std::sin(ph));
}

/// Walk in place, one 1 s cycle: legs and arms swing in opposition, knees bend in the swing.
Pose walk(float tau) {
  const float ph = 2.0f * kPi * tau;
  Pose p;
  p.offset[0] = vec3(0.0f, 0.02f * std::cos(2.0f * ph) - 0.02f, 0.0f);
  p.rotate("root", kY, 0.08f * std::sin(ph));
  p.rotate("chest", kY, -0.06f * std::sin(ph));
  p.rotate("chest", kX, 0.04f);
  p.rotate("head", kY, -0.02f * std::sin(ph));
  gait(p, ph, {0.0f, 0.45f, 0.08f, 0.6f, 0.15f, 0.07f, 0.35f});
  p.rotate("lowerarm_L", kX, -0.3f - 0.15f * (0.5f - 0.5f * std::sin(ph)));
  p.rotate("lowerarm_R", kX, -0.3f - 0.15f * (0.5f + 0.5f * std::sin(ph)));
  return p;
}

/// Wave, 2 s: the right arm raised, the forearm waving twice a second.
Pose wave(float tau) {
  const float w = 2.0f * kPi * tau / 2.0f;
  const float ph = 2.0f * kPi * 2.0f * tau;
  Pose p;
  p.offset[0] = vec3(0.008f * std::sin(w), 0.0f, 0.0f);
  p.rotate("chest", kZ, 0.04f);
  p.rotate("chest", kX, -0.02f * (0.5f - 0.5f * std::cos(w)));
  p.rotate("head", kZ, 0.06f * std::sin(w));
  p.rotate("head", kY, -0.15f);
  p.rotate("upperarm_R", kZ, -2.5f);
  p.rotate("upperarm_R", kX, -0.25f + 0.05f * std::sin(w));
  p.rotate("lowerarm_R", kZ, -0.35f + 0.45f * std::sin(ph));
  p.rotate("upperarm_L", kZ, 0.07f);
  p.rotate("lowerarm_L", kX, -0.15f);
  return p;
}

/// Run in place, one 0.7 s cycle: the walk's pattern with a forward lean, longer
/// strides, high knees, bent arms and a bounce; the left leg leads at the same
/// phase as in the walk, so a phase-synchronised blend keeps the feet together.
Pose run(float tau) {
  const float ph = 2.0f * kPi * tau / 0.7f;
  Pose p;
  p.offset[0] = vec3(0.0f, 0.04f * std::cos(2.0f * ph) - 0.05f, 0.0f);
  p.rotate("root", kY, 0.1f * std::sin(ph));
  p.rotate("chest", kY, -0.1f * std::sin(ph));
  p.rotate("chest", kX, 0.18f);
  p.rotate("head", kX, -0.1f);
  gait(p, ph, {-0.15f, 0.7f, 0.2f, 1.3f, 0.25f, 0.12f, 0.7f});
  p.rotate("lowerarm_L", kX, -1.3f);
  p.rotate("lowerarm_R", kX, -1.3f);
  return p;
}

struct Clip {
  const char* name;
  float start, end;  ///< document time, seconds
  Pose (*pose)(float tau);
};

// Separate, non-overlapping time ranges; each clip has its own animations.
const Clip kClips[] = {
    {"idle", 0.0f, 2.0f, idle},
    {"walk", 2.5f, 3.5f, walk},
    {"wave", 4.0f, 6.0f, wave},
};

// Clips written to files of their own (STEM_NAME.dae: the armature and the clip, no
// mesh), the way Blender exports one action per file; they bind by joint name.
const Clip kClipFiles[] = {
    {"run", 0.0f, 0.7f, run},
};

mat4 localMatrix(const Pose& pose, int j) {
  return glm::translate(mat4(1.0f), bindLocal(j) + pose.offset[j]) * glm::mat4_cast(pose.rotation[j]);
}

// ---------------------------------------------------------------------------
// Writing

void appendFloat(std::string& s, float v) {
  if (v == 0.0f) v = 0.0f;  // no "-0"
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, end);
}

template <class T>
void appendInt(std::string& s, T v) {
  char buf[24];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, end);
}

/// Row-major, as COLLADA writes matrices (glm is column-major).
void appendMatrix(std::string& s, const mat4& m) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      if (!s.empty() && s.back() != ' ' && s.back() != '\n') s += ' ';
      appendFloat(s, m[c][r]);
    }
}

pugi::xml_node child(pugi::xml_node parent, const char* name, std::initializer_list<std::pair<const char*, std::string>> attrs = {}) {
  pugi::xml_node n = parent.append_child(name);
  for (const auto& [k, v] : attrs) n.append_attribute(k).set_value(v.c_str());
  return n;
}

void text(pugi::xml_node n, const std::string& s) { n.append_child(pugi::node_pcdata).set_value(s.c_str()); }

/// <source> with a float_array and an accessor of the given params.
void floatSource(pugi::xml_node parent, const std::string& id, const std::string& values, std::size_t count,
                 std::initializer_list<std::pair<const char*, const char*>> params) {
  const std::size_t stride = params.size() == 1 && std::string(params.begin()->second) == "float4x4" ? 16 : params.size();
  auto src = child(parent, "source", {{"id", id}});
  auto arr = child(src, "float_array", {{"id", id + "-array"}, {"count", std::to_string(count * stride)}});
  text(arr, values);
  auto acc = child(child(src, "technique_common"), "accessor",
                   {{"source", "#" + id + "-array"}, {"count", std::to_string(count)}, {"stride", std::to_string(stride)}});
  for (const auto& [name, type] : params) child(acc, "param", {{"name", name}, {"type", type}});
}

void nameSource(pugi::xml_node parent, const std::string& id, const std::string& values, std::size_t count, const char* param) {
  auto src = child(parent, "source", {{"id", id}});
  text(child(src, "Name_array", {{"id", id + "-array"}, {"count", std::to_string(count)}}), values);
  auto acc = child(child(src, "technique_common"), "accessor",
                   {{"source", "#" + id + "-array"}, {"count", std::to_string(count)}, {"stride", "1"}});
  child(acc, "param", {{"name", param}, {"type", "name"}});
}

struct Stats {
  std::size_t positions = 0, faces = 0, triangles = 0, weights = 0;
  int max_influences = 0;
};

/// The XML declaration, <COLLADA> and its <asset>; returns <COLLADA>.
pugi::xml_node beginDocument(pugi::xml_document& doc) {
  auto decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "utf-8";
  auto root = child(doc, "COLLADA", {{"xmlns", "http://www.collada.org/2005/11/COLLADASchema"}, {"version", "1.4.1"}});

  auto asset = child(root, "asset");
  auto contributor = child(asset, "contributor");
  text(child(contributor, "author"), "Ossa");
  text(child(contributor, "authoring_tool"), "ossa_make_sample (tools/make_sample.cpp)");
  text(child(asset, "created"), "2024-01-01T00:00:00");
  text(child(asset, "modified"), "2024-01-01T00:00:00");
  child(asset, "unit", {{"name", "meter"}, {"meter", "1"}});
  text(child(asset, "up_axis"), "Y_UP");
  return root;
}

/// <library_animations> and <library_animation_clips> for `clips`.
void writeAnimations(pugi::xml_node root, std::span<const Clip> clips) {
  // Animations: per clip, one <animation> per joint with a LINEAR matrix channel.
  auto animations = child(root, "library_animations");
  std::string s;
  for (const Clip& clip : clips) {
    const int keys = static_cast<int>(std::lround((clip.end - clip.start) * kFps)) + 1;
    std::vector<Pose> poses;
    std::string times, interp;
    for (int k = 0; k < keys; ++k) {
      const float tau = static_cast<float>(k) / kFps;
      poses.push_back(clip.pose(tau));
      if (!times.empty()) times += ' ';
      appendFloat(times, clip.start + tau);
      if (!interp.empty()) interp += ' ';
      interp += "LINEAR";
    }
    for (int j = 0; j < kJointCount; ++j) {
      const std::string id = std::string(clip.name) + "-" + kJoints[j].name;
      auto anim = child(animations, "animation", {{"id", id}, {"name", id}});
      floatSource(anim, id + "-input", times, static_cast<std::size_t>(keys), {{"TIME", "float"}});
      s.clear();
      for (const Pose& p : poses) appendMatrix(s, localMatrix(p, j));
      floatSource(anim, id + "-output", s, static_cast<std::size_t>(keys), {{"TRANSFORM", "float4x4"}});
      nameSource(anim, id + "-interpolation", interp, static_cast<std::size_t>(keys), "INTERPOLATION");
      auto sampler = child(anim, "sampler", {{"id", id + "-sampler"}});
      child(sampler, "input", {{"semantic", "INPUT"}, {"source", "#" + id + "-input"}});
      child(sampler, "input", {{"semantic", "OUTPUT"}, {"source", "#" + id + "-output"}});
      child(sampler, "input", {{"semantic", "INTERPOLATION"}, {"source", "#" + id + "-interpolation"}});
      child(anim, "channel", {{"source", "#" + id + "-sampler"}, {"target", std::string(kJoints[j].name) + "/transform"}});
    }
  }
  auto library = child(root, "library_animation_clips");
  for (const Clip& clip : clips) {
    std::string start, end;
    appendFloat(start, clip.start);
    appendFloat(end, clip.end);
    auto c = child(library, "animation_clip", {{"id", clip.name}, {"name", clip.name}, {"start", start}, {"end", end}});
    for (const Joint& j : kJoints) child(c, "instance_animation", {{"url", "#" + std::string(clip.name) + "-" + j.name}});
  }
}

/// <library_visual_scenes> with the Armature > joints; returns the visual scene.
pugi::xml_node writeArmature(pugi::xml_node root) {
  auto scenes = child(root, "library_visual_scenes");
  auto scene = child(scenes, "visual_scene", {{"id", "Scene"}, {"name", "Scene"}});
  auto armature = child(scene, "node", {{"id", "Armature"}, {"name", "Armature"}, {"type", "NODE"}});
  std::string ident;
  appendMatrix(ident, mat4(1.0f));
  text(child(armature, "matrix", {{"sid", "transform"}}), ident);
  std::vector<pugi::xml_node> nodes(kJointCount);
  for (int j = 0; j < kJointCount; ++j) {
    pugi::xml_node parent = kJoints[j].parent < 0 ? armature : nodes[kJoints[j].parent];
    nodes[j] = child(parent, "node", {{"id", kJoints[j].name}, {"name", kJoints[j].name}, {"sid", kJoints[j].name}, {"type", "JOINT"}});
    std::string mtx;
    appendMatrix(mtx, glm::translate(mat4(1.0f), bindLocal(j)));
    text(child(nodes[j], "matrix", {{"sid", "transform"}}), mtx);
  }
  return scene;
}

std::string save(const pugi::xml_document& doc) {
  struct Writer : pugi::xml_writer {
    std::string out;
    void write(const void* data, std::size_t size) override { out.append(static_cast<const char*>(data), size); }
  } writer;
  doc.save(writer, "  ", pugi::format_indent, pugi::encoding_utf8);
  return std::move(writer.out);
}

std::string makeDocument(const Mesh& mesh, const std::string& stem, bool polylist, Stats& stats) {
  pugi::xml_document doc;
  auto root = beginDocument(doc);

  const std::string image_id = stem + "_png";
  auto images = child(root, "library_images");
  text(child(child(images, "image", {{"id", image_id}, {"name", image_id}}), "init_from"), stem + ".png");

  auto effects = child(root, "library_effects");
  auto profile = child(child(effects, "effect", {{"id", "character-effect"}}), "profile_COMMON");
  text(child(child(child(profile, "newparam", {{"sid", image_id + "-surface"}}), "surface", {{"type", "2D"}}), "init_from"), image_id);
  text(child(child(child(profile, "newparam", {{"sid", image_id + "-sampler"}}), "sampler2D"), "source"), image_id + "-surface");
  auto lambert = child(child(profile, "technique", {{"sid", "common"}}), "lambert");
  text(child(child(lambert, "emission"), "color", {{"sid", "emission"}}), "0 0 0 1");
  child(child(lambert, "diffuse"), "texture", {{"texture", image_id + "-sampler"}, {"texcoord", "UVMap"}});
  text(child(child(lambert, "index_of_refraction"), "float", {{"sid", "ior"}}), "1.45");

  auto materials = child(root, "library_materials");
  child(child(materials, "material", {{"id", "character-material"}, {"name", "character"}}), "instance_effect",
        {{"url", "#character-effect"}});

  // Geometry
  auto geometries = child(root, "library_geometries");
  auto m = child(child(geometries, "geometry", {{"id", "character-mesh"}, {"name", "character"}}), "mesh");
  std::string s;
  s.reserve(mesh.positions.size() * 36);
  for (const vec3& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) {
      if (!s.empty()) s += ' ';
      appendFloat(s, p[k]);
    }
  }
  floatSource(m, "character-mesh-positions", s, mesh.positions.size(), {{"X", "float"}, {"Y", "float"}, {"Z", "float"}});
  s.clear();
  for (const vec3& n : mesh.normals) {
    for (int k = 0; k < 3; ++k) {
      if (!s.empty()) s += ' ';
      appendFloat(s, n[k]);
    }
  }
  floatSource(m, "character-mesh-normals", s, mesh.normals.size(), {{"X", "float"}, {"Y", "float"}, {"Z", "float"}});
  s.clear();
  for (const vec2& t : mesh.uvs) {
    for (int k = 0; k < 2; ++k) {
      if (!s.empty()) s += ' ';
      appendFloat(s, t[k]);
    }
  }
  floatSource(m, "character-mesh-map-0", s, mesh.uvs.size(), {{"S", "float"}, {"T", "float"}});
  child(child(m, "vertices", {{"id", "character-mesh-vertices"}}), "input",
        {{"semantic", "POSITION"}, {"source", "#character-mesh-positions"}});

  std::size_t triangles = 0;
  for (const auto& f : mesh.faces) triangles += f.size() - 2;
  const std::size_t prim_count = polylist ? mesh.faces.size() : triangles;
  auto prim = child(m, polylist ? "polylist" : "triangles", {{"material", "material0"}, {"count", std::to_string(prim_count)}});
  child(prim, "input", {{"semantic", "VERTEX"}, {"source", "#character-mesh-vertices"}, {"offset", "0"}});
  child(prim, "input", {{"semantic", "NORMAL"}, {"source", "#character-mesh-normals"}, {"offset", "1"}});
  child(prim, "input", {{"semantic", "TEXCOORD"}, {"source", "#character-mesh-map-0"}, {"offset", "2"}, {"set", "0"}});
  s.clear();
  auto corner = [&s](const Corner& c) {
    for (std::uint32_t v : {c.p, c.n, c.t}) {
      if (!s.empty()) s += ' ';
      appendInt(s, v);
    }
  };
  if (polylist) {
    std::string vc;
    for (const auto& f : mesh.faces) {
      if (!vc.empty()) vc += ' ';
      appendInt(vc, f.size());
    }
    text(child(prim, "vcount"), vc);
    for (const auto& f : mesh.faces)
      for (const auto& c : f) corner(c);
  } else {
    for (const auto& f : mesh.faces)  // fan triangulation, the split an importer makes of the polylist's quads
      for (std::size_t k = 1; k + 1 < f.size(); ++k) {
        corner(f[0]);
        corner(f[k]);
        corner(f[k + 1]);
      }
  }
  text(child(prim, "p"), s);

  // Skin
  auto controllers = child(root, "library_controllers");
  auto skin = child(child(controllers, "controller", {{"id", "character-skin"}, {"name", "Armature"}}), "skin",
                    {{"source", "#character-mesh"}});
  std::string bsm;
  appendMatrix(bsm, mat4(1.0f));
  text(child(skin, "bind_shape_matrix"), bsm);
  std::string names;
  for (const Joint& j : kJoints) {
    if (!names.empty()) names += ' ';
    names += j.name;
  }
  nameSource(skin, "character-skin-joints", names, kJointCount, "JOINT");
  s.clear();
  for (const Joint& j : kJoints) appendMatrix(s, glm::translate(mat4(1.0f), -j.head));  // inverse of the bind world matrix
  floatSource(skin, "character-skin-bind_poses", s, kJointCount, {{"TRANSFORM", "float4x4"}});
  std::string wv, vcount, v;
  std::size_t wi = 0;
  for (const auto& inf : mesh.weights) {
    if (!vcount.empty()) vcount += ' ';
    appendInt(vcount, inf.size());
    stats.max_influences = std::max(stats.max_influences, static_cast<int>(inf.size()));
    for (const auto& i : inf) {
      if (!wv.empty()) wv += ' ';
      appendFloat(wv, i.weight);
      if (!v.empty()) v += ' ';
      appendInt(v, i.joint);
      v += ' ';
      appendInt(v, wi++);
    }
  }
  floatSource(skin, "character-skin-weights", wv, wi, {{"WEIGHT", "float"}});
  auto joints = child(skin, "joints");
  child(joints, "input", {{"semantic", "JOINT"}, {"source", "#character-skin-joints"}});
  child(joints, "input", {{"semantic", "INV_BIND_MATRIX"}, {"source", "#character-skin-bind_poses"}});
  auto vw = child(skin, "vertex_weights", {{"count", std::to_string(mesh.weights.size())}});
  child(vw, "input", {{"semantic", "JOINT"}, {"source", "#character-skin-joints"}, {"offset", "0"}});
  child(vw, "input", {{"semantic", "WEIGHT"}, {"source", "#character-skin-weights"}, {"offset", "1"}});
  text(child(vw, "vcount"), vcount);
  text(child(vw, "v"), v);

  writeAnimations(root, kClips);

  // Scene: Armature > joints, and the skinned mesh's node beside it.
  auto scene = writeArmature(root);
  std::string ident;
  appendMatrix(ident, mat4(1.0f));
  auto body = child(scene, "node", {{"id", "character"}, {"name", "character"}, {"type", "NODE"}});
  text(child(body, "matrix", {{"sid", "transform"}}), ident);
  auto ic = child(body, "instance_controller", {{"url", "#character-skin"}});
  text(child(ic, "skeleton"), "#root");
  auto im = child(child(child(ic, "bind_material"), "technique_common"), "instance_material",
                  {{"symbol", "material0"}, {"target", "#character-material"}});
  child(im, "bind_vertex_input", {{"semantic", "UVMap"}, {"input_semantic", "TEXCOORD"}, {"input_set", "0"}});
  child(child(root, "scene"), "instance_visual_scene", {{"url", "#Scene"}});

  stats.positions = mesh.positions.size();
  stats.faces = mesh.faces.size();
  stats.triangles = triangles;
  stats.weights = wi;
  return save(doc);
}

/// A clip file: the armature and one clip, no mesh.
std::string makeClipDocument(const Clip& clip) {
  pugi::xml_document doc;
  auto root = beginDocument(doc);
  writeAnimations(root, std::span<const Clip>(&clip, 1));
  writeArmature(root);
  child(child(root, "scene"), "instance_visual_scene", {{"url", "#Scene"}});
  return save(doc);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes the Ossa sample character: STEM.dae (triangles), STEM_polylist.dae and STEM.png"};
  std::filesystem::path out;
  std::string stem = "character";
  int density = 1;
  bool only_triangles = false;
  app.add_option("--out", out, "output folder (created if missing)")->required();
  app.add_option("--name", stem, "file stem")->capture_default_str();
  app.add_option("--density", density, "tessellation factor; positions grow with its square (6 gives ~120k)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_flag("--only-triangles", only_triangles, "do not write the polylist version");
  CLI11_PARSE(app, argc, argv);
  if (stem.empty() || stem.find('/') != std::string::npos) {
    std::fprintf(stderr, "ossa_make_sample: error: --name must be a plain file stem\n");
    return 1;
  }

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "ossa_make_sample: error: cannot create %s: %s\n", out.c_str(), ec.message().c_str());
    return 1;
  }

  const Mesh mesh = makeMesh(density);
  auto fail = [](const ossa::Error& e) {
    std::fprintf(stderr, "ossa_make_sample: error: %s\n", e.str().c_str());
    return 1;
  };
  const auto tex = makeTexture();
  if (auto st = ossa::writePng(out / (stem + ".png"), kTexSize, kTexSize, tex); !st) return fail(st.error());
  Stats stats;
  for (bool poly : {false, true}) {
    if (poly && only_triangles) break;
    const std::string doc = makeDocument(mesh, stem, poly, stats);
    const auto path = out / (stem + (poly ? "_polylist.dae" : ".dae"));
    if (auto st = ossa::writeFileAtomic(path, doc); !st) return fail(st.error());
    std::printf("%s: %zu bytes\n", path.c_str(), doc.size());
  }
  for (const Clip& clip : kClipFiles) {
    const auto path = out / (stem + "_" + clip.name + ".dae");
    const std::string doc = makeClipDocument(clip);
    if (auto st = ossa::writeFileAtomic(path, doc); !st) return fail(st.error());
    std::printf("%s: %zu bytes\n", path.c_str(), doc.size());
  }
  std::printf("%d joints, %zu positions, %zu faces (%zu triangles), %zu weights, up to %d influences\n", kJointCount,
              stats.positions, stats.faces, stats.triangles, stats.weights, stats.max_influences);
  for (const Clip& c : kClipFiles) std::printf("clip %s (own file): %g..%g s\n", c.name, static_cast<double>(c.start), static_cast<double>(c.end));
  for (const Clip& c : kClips) std::printf("clip %s: %g..%g s\n", c.name, static_cast<double>(c.start), static_cast<double>(c.end));
  return 0;
}
