#include "ossa/anim/sampling_job.hpp"

#include <algorithm>

#include "clip_sampler.hpp"

namespace ossa::anim {
namespace detail {

// A key grid's group of skeleton joints. When every animated joint of it sits in one grid
// group at its own lane (a clip that animates a run of joints from a multiple of four: a
// full-body clip), that group is interpolated in place and the other lanes take the rest;
// else each joint's lane is taken from its grid group's (each group interpolated once).
void ClipSampler::gridLanes(std::size_t first, std::size_t count, int need, std::span<const Trs> rest,
                            F4 (&out)[kComponents]) const {
  const std::int32_t* slot = k_->slot.data() + first;
  int animated = 0;  // bit per lane
  std::int32_t group = -1;
  bool aligned = true;
  for (std::size_t l = 0; l < count; ++l) {
    if (slot[l] < 0) continue;
    animated |= 1 << l;
    aligned = aligned && slot[l] % 4 == std::int32_t(l) && (group < 0 || slot[l] / 4 == group);
    group = slot[l] / 4;
  }
  if (animated == 0) return loadLanes(rest.data() + first, count, out);
  if (aligned) {
    gridGroup(static_cast<std::size_t>(group), out);
    if (animated == 0xF) return;
    F4 r[kComponents];
    loadLanes(rest.data() + first, count, r);
    auto bit = [&](int l) { return (animated >> l) & 1 ? 1.0f : 0.0f; };
    const F4 mask = simd::equalMask(simd::set(bit(0), bit(1), bit(2), bit(3)), simd::splat(1.0f));
    for (std::size_t e = 0; e < kComponents; ++e) out[e] = simd::select(mask, out[e], r[e]);
    return;
  }
  // Each lane from its grid group's components or rest's. The groups interpolated are kept
  // (the last kLanes of them): a run of joints off the lanes straddles two grid groups, each
  // also read by the next group of joints.
  const Trs identity;
  const float* p[kLanes];
  std::size_t stride[kLanes];
  int used = 0;  // the kept groups this call reads (not to be replaced)
  for (std::size_t l = 0; l < kLanes; ++l) {
    p[l] = reinterpret_cast<const float*>(l < count ? &rest[first + l] : &identity);
    stride[l] = 1;
    if (l >= count || !((need >> l) & 1) || slot[l] < 0) continue;
    p[l] = &kept(slot[l] / 4, used)[0][slot[l] % 4];
    stride[l] = kLanes;
  }
  gatherLanes(p, stride, out);
}

ClipSampler::Kept& ClipSampler::kept(std::int32_t group, int& used) const {
  for (std::size_t k = 0; k < kLanes; ++k)
    if (kept_group_[k] == group) {
      used |= 1 << k;
      return kept_[k];
    }
  std::size_t k = next_kept_;  // the oldest, unless this call reads it
  while ((used >> k) & 1) k = (k + 1) % kLanes;
  next_kept_ = (k + 1) % kLanes;
  used |= 1 << k;
  kept_group_[k] = group;
  F4 g[kComponents];
  gridGroup(static_cast<std::size_t>(group), g);
  for (std::size_t e = 0; e < kComponents; ++e) simd::store(kept_[k][e], g[e]);
  return kept_[k];
}

void ClipSampler::lanes(std::size_t first, std::size_t count, int need, std::span<const Trs> rest,
                        F4 (&out)[kComponents]) const {
  if (grid()) return gridLanes(first, count, need, rest, out);
  const std::int32_t* slot = k_->slot.data() + first;
  Trs t[kLanes];
  for (std::size_t l = 0; l < count; ++l) {
    if (!((need >> l) & 1)) continue;
    if (slot[l] < 0)
      t[l] = rest[first + l];
    else
      joint(static_cast<std::size_t>(slot[l]), rest[first + l], t[l]);
  }
  const float* p[kLanes];
  for (std::size_t l = 0; l < kLanes; ++l) p[l] = reinterpret_cast<const float*>(&t[l]);
  gatherLanes(p, {1, 1, 1, 1}, out);
}

}  // namespace detail

bool SamplingJob::validate() const {
  if (clip == nullptr || rest.size() != clip->jointCount() || (!joints.empty() && joints.size() != rest.size()))
    return false;
  return (output.size() == rest.size() && soa_output.empty()) ||
         (output.empty() && soa_output.size() == soaGroups(rest.size()));
}

namespace {

// Where SamplingJob::run writes: its AoS output, or its SoA output (the same floats, each
// joint at its lane).
struct PoseSink {
  std::span<Trs> aos;
  std::span<SoaTrs> soa;

  // One key-grid group's lanes to their joints `node[l]` (skipped where write[l] is false).
  void group(simd::F4 (&out)[detail::kComponents], const std::int32_t* node, const bool (&write)[detail::kLanes]) const {
    constexpr std::size_t kLanes = detail::kLanes;
    if (soa.empty()) {
      Trs* dst[kLanes];
      for (std::size_t l = 0; l < kLanes; ++l) dst[l] = write[l] ? &aos[static_cast<std::size_t>(node[l])] : nullptr;
      return simd::storeTrs4(out, dst);
    }
    bool whole = node[0] >= 0 && node[0] % 4 == 0;  // the four lanes are one SoA group's, all written
    for (std::size_t l = 0; l < kLanes; ++l) whole = whole && write[l] && node[l] == node[0] + std::int32_t(l);
    if (whole) {
      float(&c)[detail::kComponents][kLanes] = soa[static_cast<std::size_t>(node[0]) / kLanes].c;
      for (std::size_t e = 0; e < detail::kComponents; ++e) simd::store(c[e], out[e]);
      return;
    }
    alignas(16) float lanes[detail::kComponents][kLanes];
    for (std::size_t e = 0; e < detail::kComponents; ++e) simd::store(lanes[e], out[e]);
    for (std::size_t l = 0; l < kLanes; ++l) {
      if (!write[l]) continue;
      const std::size_t i = static_cast<std::size_t>(node[l]);
      for (std::size_t e = 0; e < detail::kComponents; ++e) soa[i / kLanes].c[e][i % kLanes] = lanes[e][l];
    }
  }
};

}  // namespace

bool SamplingJob::run() const {
  if (!validate()) return false;
  const AnimationClip::Keys& c = *clip->keys_;
  const PoseSink sink{output, soa_output};
  const std::size_t n = rest.size();
  if (c.joints.size() != n && soa_output.empty()) {
    if (joints.empty())
      std::copy(rest.begin(), rest.end(), output.begin());
    else
      for (std::size_t i = 0; i < n; ++i)
        if (joints[i]) output[i] = rest[i];
  } else if (c.joints.size() != n) {  // SoA: rest only where the clip writes nothing
    const std::span<const std::uint8_t> animated = clip->animated();
    for (std::size_t i = 0; i < n; ++i)
      if ((joints.empty() || joints[i]) && !animated[i]) setSoaJoint(soa_output, i, rest[i]);
  }
  const detail::ClipSampler sampler(*clip, time);
  if (clip->keyGrid()) {
    // Each group's real lanes to their joints; a group with none selected is skipped.
    const AnimationClip::Grid& g = c.grid;
    for (std::size_t gi = 0; gi < g.groups; ++gi) {
      const std::int32_t* nodes = g.nodes.data() + gi * detail::kLanes;
      bool write[detail::kLanes];
      bool any = false;
      for (std::size_t l = 0; l < detail::kLanes; ++l) {
        write[l] = nodes[l] >= 0 && (joints.empty() || joints[static_cast<std::size_t>(nodes[l])]);
        any = any || write[l];
      }
      if (!any) continue;
      simd::F4 out[detail::kComponents];
      sampler.gridGroup(gi, out);
      sink.group(out, nodes, write);
    }
    return true;
  }
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    const std::size_t node = static_cast<std::size_t>(c.joints[j].node);
    if (!joints.empty() && !joints[node]) continue;
    if (soa_output.empty())
      sampler.joint(j, rest[node], output[node]);
    else
      sampler.joint(j, rest[node], soa_output[node / detail::kLanes], node % detail::kLanes);
  }
  return true;
}

}  // namespace ossa::anim
