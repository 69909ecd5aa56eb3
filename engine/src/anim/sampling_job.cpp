#include "ossa/anim/sampling_job.hpp"

#include <algorithm>

#include "clip_sampler.hpp"

namespace ossa::anim {
namespace detail {

Trs ClipSampler::joint(std::size_t j, const Trs& rest) const {
  const AnimationClip& c = *c_;
  const AnimationClip::Joint& jt = c.joints_[j];
  Trs o;
  o.translation = jt.translation.count
                      ? sampleVec(c.t_times_.data() + jt.translation.first, c.t_values_.data() + jt.translation.first,
                                  jt.translation.count, jt.translation.inv_step, time_, jt.translation.interpolation)
                      : rest.translation;
  o.rotation = jt.rotation.count
                   ? sampleQuat(c.r_times_.data() + jt.rotation.first, c.r_values_.data() + jt.rotation.first,
                                c.r_ortho_.data() + jt.rotation.first, c.r_angle_.data() + jt.rotation.first,
                                jt.rotation.count, jt.rotation.inv_step, time_, jt.rotation.interpolation)
                   : rest.rotation;
  o.scale = jt.scale.count ? sampleVec(c.s_times_.data() + jt.scale.first, c.s_values_.data() + jt.scale.first,
                                       jt.scale.count, jt.scale.inv_step, time_, jt.scale.interpolation)
                           : rest.scale;
  return o;
}

// A key grid's group of skeleton joints. When every animated joint of it sits in one grid
// group at its own lane (a clip that animates a run of joints from a multiple of four: a
// full-body clip), that group is interpolated in place and the other lanes take the rest;
// else each joint's lane is taken from its grid group's (each group interpolated once).
void ClipSampler::gridLanes(std::size_t first, std::size_t count, int need, std::span<const Trs> rest,
                            F4 (&out)[kComponents]) const {
  const std::int32_t* slot = c_->slot_.data() + first;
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
    alignas(16) float m[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) m[l] = (animated >> l) & 1 ? 1.0f : 0.0f;
    const F4 mask = simd::equalMask(simd::load(m), simd::splat(1.0f));
    for (std::size_t e = 0; e < kComponents; ++e) out[e] = simd::select(mask, out[e], r[e]);
    return;
  }
  Trs t[kLanes];
  F4 cached[kComponents];
  std::int32_t cached_group = -1;
  for (std::size_t l = 0; l < count; ++l) {
    if (!((need >> l) & 1)) continue;
    if (slot[l] < 0) {
      t[l] = rest[first + l];
      continue;
    }
    if (slot[l] / 4 != cached_group) {
      cached_group = slot[l] / 4;
      gridGroup(static_cast<std::size_t>(cached_group), cached);
    }
    F4 copy[kComponents];
    std::copy(cached, cached + kComponents, copy);
    Trs* dst[kLanes] = {nullptr, nullptr, nullptr, nullptr};
    dst[slot[l] % 4] = &t[l];
    simd::storeTrs4(copy, dst);
  }
  simd::loadTrs4(t, out);
}

void ClipSampler::lanes(std::size_t first, std::size_t count, int need, std::span<const Trs> rest,
                        F4 (&out)[kComponents]) const {
  if (grid()) return gridLanes(first, count, need, rest, out);
  const std::int32_t* slot = c_->slot_.data() + first;
  Trs t[kLanes];
  for (std::size_t l = 0; l < count; ++l)
    if ((need >> l) & 1)
      t[l] = slot[l] < 0 ? rest[first + l] : joint(static_cast<std::size_t>(slot[l]), rest[first + l]);
  simd::loadTrs4(t, out);
}

}  // namespace detail

bool SamplingJob::validate() const {
  return clip != nullptr && rest.size() == clip->jointCount() && output.size() == rest.size() &&
         (joints.empty() || joints.size() == rest.size());
}

bool SamplingJob::run() const {
  if (!validate()) return false;
  const AnimationClip& c = *clip;
  if (c.joints_.size() != output.size()) {
    if (joints.empty())
      std::copy(rest.begin(), rest.end(), output.begin());
    else
      for (std::size_t i = 0; i < output.size(); ++i)
        if (joints[i]) output[i] = rest[i];
  }
  const detail::ClipSampler sampler(c, time);
  if (c.keyGrid()) {
    // Each group's real lanes to output[node]; a group with none selected is skipped.
    const AnimationClip::Grid& g = c.grid_;
    for (std::size_t gi = 0; gi < g.groups; ++gi) {
      const std::int32_t* nodes = g.nodes.data() + gi * detail::kLanes;
      Trs* dst[detail::kLanes];
      bool any = false;
      for (std::size_t l = 0; l < detail::kLanes; ++l) {
        const bool write = nodes[l] >= 0 && (joints.empty() || joints[static_cast<std::size_t>(nodes[l])]);
        dst[l] = write ? &output[static_cast<std::size_t>(nodes[l])] : nullptr;
        any = any || write;
      }
      if (!any) continue;
      simd::F4 out[detail::kComponents];
      sampler.gridGroup(gi, out);
      simd::storeTrs4(out, dst);
    }
    return true;
  }
  for (std::size_t j = 0; j < c.joints_.size(); ++j) {
    const std::size_t node = static_cast<std::size_t>(c.joints_[j].node);
    if (joints.empty() || joints[node]) output[node] = sampler.joint(j, rest[node]);
  }
  return true;
}

}  // namespace ossa::anim
