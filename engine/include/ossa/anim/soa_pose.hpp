#pragma once
// SoaTrs: a local pose in groups of four joints, component by component (ozz's
// SoaTransform): group g holds joints 4g .. 4g + 3 as c[component][lane], components
// T xyz (0..2), R xyzw (3..6), S xyz (7..9): 40 floats, 16-byte aligned, each component
// of the four joints one aligned SIMD load. A pose of n joints is soaGroups(n) groups; the
// lanes past n (the last group's padding) hold the identity.
// SamplingJob writes it, LayerBlendJob reads it (its layers, references and rest) with no
// transposes, LocalToModelJob reads it; the floats are the AoS pose's, only moved.
#include <cstddef>
#include <span>

#include "ossa/core/math.hpp"

namespace ossa::anim {

struct alignas(16) SoaTrs {
  float c[10][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0},
                    {0, 0, 0, 0}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}};  ///< identity
};

/// Groups of four for n joints.
constexpr std::size_t soaGroups(std::size_t n) { return (n + 3) / 4; }

/// Joint i of a SoA pose.
inline Trs soaJoint(std::span<const SoaTrs> pose, std::size_t i) {
  const float(&c)[10][4] = pose[i / 4].c;
  const std::size_t l = i % 4;
  Trs t;
  t.translation = {c[0][l], c[1][l], c[2][l]};
  t.rotation.x = c[3][l];
  t.rotation.y = c[4][l];
  t.rotation.z = c[5][l];
  t.rotation.w = c[6][l];
  t.scale = {c[7][l], c[8][l], c[9][l]};
  return t;
}

/// Sets joint i of a SoA pose to t.
inline void setSoaJoint(std::span<SoaTrs> pose, std::size_t i, const Trs& t) {
  float(&c)[10][4] = pose[i / 4].c;
  const std::size_t l = i % 4;
  const float v[10] = {t.translation.x, t.translation.y, t.translation.z, t.rotation.x, t.rotation.y,
                       t.rotation.z,    t.rotation.w,    t.scale.x,       t.scale.y,    t.scale.z};
  for (std::size_t e = 0; e < 10; ++e) c[e][l] = v[e];
}

/// `aos` into `soa` (soa.size() == soaGroups(aos.size()); the padding lanes set to the
/// identity). Returns false, writing nothing, when the sizes do not agree.
inline bool toSoa(std::span<const Trs> aos, std::span<SoaTrs> soa) {
  if (soa.size() != soaGroups(aos.size())) return false;
  if (!soa.empty()) soa.back() = SoaTrs{};
  for (std::size_t i = 0; i < aos.size(); ++i) setSoaJoint(soa, i, aos[i]);
  return true;
}

/// `soa` into `aos` (the inverse of toSoa()); false, writing nothing, when the sizes do not agree.
inline bool fromSoa(std::span<const SoaTrs> soa, std::span<Trs> aos) {
  if (soa.size() != soaGroups(aos.size())) return false;
  for (std::size_t i = 0; i < aos.size(); ++i) aos[i] = soaJoint(soa, i);
  return true;
}

}  // namespace ossa::anim
