#include "ossa/anim/layers.hpp"

#include <algorithm>
#include <new>
#include <type_traits>

#include "clip_sampler.hpp"
#include "simd4.hpp"

namespace ossa::anim {
namespace {

using detail::ClipSampler;
using detail::loadLanes;
using simd::F4;
using simd::splat;
constexpr std::size_t kLanes = 4;

// Per lane: weight * mask[first + lane] (mask empty = 1), 0 where joints[first + lane] is 0
// (joints empty = all); lanes past `count` get 0.
OSSA_F4_INLINE F4 laneWeights(float weight, std::span<const float> mask, std::size_t first, std::size_t count,
                              std::span<const std::uint8_t> joints = {}) {
  if (count == kLanes) {  // the same products as below, four lanes at once
    if (mask.empty() && joints.empty()) return splat(weight);
    F4 m = mask.empty() ? splat(1.0f) : simd::load(mask.data() + first);
    if (!joints.empty()) m = simd::select(simd::nonZeroU8(joints.data() + first), m, splat(0.0f));
    return splat(weight) * m;
  }
  alignas(16) float m[kLanes] = {0.0f, 0.0f, 0.0f, 0.0f};
  for (std::size_t l = 0; l < count; ++l)
    m[l] = (joints.empty() || joints[first + l]) ? (mask.empty() ? 1.0f : mask[first + l]) : 0.0f;
  return splat(weight) * simd::load(m);
}

OSSA_F4_INLINE bool allZero(F4 w) { return simd::bits(simd::equalMask(w, splat(0.0f))) == 0xF; }
OSSA_F4_INLINE bool noZero(F4 w) { return simd::bits(simd::equalMask(w, splat(0.0f))) == 0; }

// Step 1 for one layer: acc moves to the running weighted mean, acc + (layer - acc) u with
// u = w / (W + w) per lane, the layer's rotation first put on acc's hemisphere; a lane with
// w = 0 keeps acc, a lane reached first (W = 0) takes the layer exactly, and a lane reached
// again is marked in `mixed` (its rotation is normalised at the end). W += w.
OSSA_F4_INLINE void accumulate(F4 (&acc)[10], F4& W, F4& mixed, const F4 (&layer)[10], F4 w) {
  const F4 zero = splat(0.0f);
  const F4 skip = simd::equalMask(w, zero);
  const F4 copy = simd::select(skip, zero, simd::equalMask(W, zero));
  const F4 W1 = W + w;
  W = W1;
  if (simd::bits(copy) == 0xF) {
    OSSA_F4_UNROLL
    for (int e = 0; e < 10; ++e) acc[e] = layer[e];
    return;
  }
  const F4 u = w * simd::rcp(simd::select(skip, splat(1.0f), W1));
  const F4 d = simd::dot4(acc + 3, layer + 3);
  F4 mean[10];
  OSSA_F4_UNROLL
  for (int e = 0; e < 10; ++e) {
    const F4 x = e >= 3 && e < 7 ? simd::flipSign(layer[e], d) : layer[e];  // one hemisphere
    mean[e] = acc[e] + (x - acc[e]) * u;
  }
  const F4 all = simd::equalMask(zero, zero);
  if ((simd::bits(skip) | simd::bits(copy)) == 0) {  // every lane blends: no selects
    OSSA_F4_UNROLL
    for (int e = 0; e < 10; ++e) acc[e] = mean[e];
    mixed = all;
    return;
  }
  OSSA_F4_UNROLL
  for (int e = 0; e < 10; ++e) acc[e] = simd::select(copy, layer[e], simd::select(skip, acc[e], mean[e]));
  mixed = simd::select(copy, mixed, simd::select(skip, mixed, all));
}

// The rotation of the lanes in `mixed`, normalised (the others are one layer's, exactly).
OSSA_F4_INLINE void normalizeMixed(F4 (&acc)[10], F4 mixed) {
  const int lanes = simd::bits(mixed);
  if (lanes == 0) return;
  const F4 inv = simd::invSqrt(simd::dot4(acc + 3, acc + 3));
  OSSA_F4_UNROLL
  for (int e = 3; e < 7; ++e) acc[e] = lanes == 0xF ? acc[e] * inv : simd::select(mixed, acc[e] * inv, acc[e]);
}

// Step 3 for one layer: the delta of `pose` from `ref`, scaled by w per lane, applied to acc.
OSSA_F4_INLINE void addDelta(F4 (&acc)[10], const F4 (&pose)[10], const F4 (&ref)[10], F4 w) {
  const F4 one = splat(1.0f);
  const F4 keep = simd::equalMask(w, splat(0.0f));
  F4 out[10];
  OSSA_F4_UNROLL
  for (int e = 0; e < 3; ++e) out[e] = acc[e] + w * (pose[e] - ref[e]);
  OSSA_F4_UNROLL
  for (int e = 7; e < 10; ++e) out[e] = acc[e] * (one + (pose[e] / ref[e] - one) * w);
  // d = conj(ref) * pose (x y z w in lanes 3..6), on pose's shortest arc from ref.
  const F4 ax = ref[3], ay = ref[4], az = ref[5], aw = ref[6];
  const F4 bx = pose[3], by = pose[4], bz = pose[5], bw = pose[6];
  F4 d[4] = {aw * bx - ax * bw - ay * bz + az * by, aw * by + ax * bz - ay * bw - az * bx,
             aw * bz - ax * by + ay * bx - az * bw, aw * bw + ax * bx + ay * by + az * bz};
  OSSA_F4_UNROLL
  for (F4& c : d) c = simd::flipSign(c, d[3]);  // d[3] is read after its own flip: >= 0 either way
  // nlerp(identity, d, w), then acc.R * it.
  F4 n[4] = {w * d[0], w * d[1], w * d[2], (one - w) + w * d[3]};
  const F4 inv = simd::invSqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] + n[3] * n[3]);
  OSSA_F4_UNROLL
  for (F4& c : n) c = c * inv;
  const F4 qx = acc[3], qy = acc[4], qz = acc[5], qw = acc[6];
  out[3] = qw * n[0] + qx * n[3] + qy * n[2] - qz * n[1];
  out[4] = qw * n[1] - qx * n[2] + qy * n[3] + qz * n[0];
  out[5] = qw * n[2] + qx * n[1] - qy * n[0] + qz * n[3];
  out[6] = qw * n[3] - qx * n[0] - qy * n[1] - qz * n[2];
  const bool all = simd::bits(keep) == 0;
  OSSA_F4_UNROLL
  for (int e = 0; e < 10; ++e) acc[e] = all ? out[e] : simd::select(keep, acc[e], out[e]);
}

bool maskFits(std::span<const float> mask, std::size_t n) { return mask.empty() || mask.size() == n; }
bool weightOk(float w) { return w >= 0.0f && w <= 1.0f; }
bool soaFits(std::span<const SoaTrs> soa, std::size_t n) { return soa.empty() || soa.size() == soaGroups(n); }
template <class Layer>
bool poseFits(const Layer& l, std::size_t n) {
  if (l.sampled.clip) return l.sampled.clip->jointCount() == n;
  return l.soa_pose.empty() ? l.pose.size() == n : soaFits(l.soa_pose, n);
}

// Joints [first, first + count) as lanes from an AoS pose, or from its SoA pose when not
// empty (one load per component).
OSSA_F4_INLINE void poseLanes(std::span<const Trs> aos, std::span<const SoaTrs> soa, std::size_t first,
                              std::size_t count, F4 (&out)[10]) {
  if (soa.empty()) return loadLanes(aos.data() + first, count, out);
  const float(&c)[10][4] = soa[first / kLanes].c;
  OSSA_F4_UNROLL
  for (int e = 0; e < 10; ++e) out[e] = simd::load(c[e]);
}

// The samplers of a job's sampled layers (overrides, then additives, by index), built once per
// run; a layer past kSamplers builds its own per group.
// A slot is constructed only for a layer that needs it: a run with no sampled layer writes
// nothing here.
constexpr std::size_t kSamplers = 8;
static_assert(std::is_trivially_destructible_v<ClipSampler>);
struct Samplers {
  union Slot {
    Slot() {}
    ClipSampler sampler;
  };
  Slot at[kSamplers];
  bool set[kSamplers] = {};
  void emplace(std::size_t layer, const LayerClip& c) {
    new (&at[layer].sampler) ClipSampler(*c.clip, c.time);
    set[layer] = true;
  }
  const ClipSampler* get(std::size_t layer) const {
    return layer < kSamplers && set[layer] ? &at[layer].sampler : nullptr;
  }
};

// Joints [first, first + count) of a layer's pose as lanes: its span's, or its clip sampled
// (the lanes of weight w > 0 only: the others are not read).
template <class Layer>
OSSA_F4_INLINE void layerLanes(const Layer& layer, const ClipSampler* sampler, std::span<const Trs> rest,
                               std::size_t first, std::size_t count, F4 w, F4 (&out)[10]) {
  const LayerClip& c = layer.sampled;
  if (!c.clip) return poseLanes(layer.pose, layer.soa_pose, first, count, out);
  const int need = simd::bits(simd::equalMask(w, splat(0.0f))) ^ 0xF;
  if (sampler) return sampler->lanes(first, count, need, rest, out);
  ClipSampler(*c.clip, c.time).lanes(first, count, need, rest, out);
}

// Joints [first, first + count) of the job's output, count <= 4. Inlined at two calls, the
// full groups' (count the constant 4: no tail branches left) and the tail's.
OSSA_F4_INLINE void blendGroup(const LayerBlendJob& job, const Samplers& samplers, std::size_t first,
                               std::size_t count) {
  F4 acc[10], lane[10], ref[10];  // acc: a lane no layer reaches is filled below
  OSSA_F4_UNROLL
  for (F4& c : acc) c = splat(0.0f);
  F4 W = splat(0.0f), mixed = splat(0.0f);
  std::size_t index = 0;
  for (const OverrideLayer& l : job.overrides) {
    const ClipSampler* sampler = samplers.get(index++);
    if (l.weight == 0.0f) continue;
    const F4 w = laneWeights(l.weight, l.mask, first, count);
    if (allZero(w)) continue;
    if (allZero(W) && noZero(w)) {  // accumulate()'s copy of every lane, loaded in place
      layerLanes(l, sampler, job.rest, first, count, w, acc);
      W = w;
      continue;
    }
    layerLanes(l, sampler, job.rest, first, count, w, lane);
    accumulate(acc, W, mixed, lane, w);
  }
  const F4 fill = simd::max(splat(0.0f), splat(job.threshold) - W);
  if (!allZero(fill)) {
    poseLanes(job.rest, job.soa_rest, first, count, lane);
    accumulate(acc, W, mixed, lane, fill);
  }
  normalizeMixed(acc, mixed);
  for (const AdditiveLayer& l : job.additives) {
    const ClipSampler* sampler = samplers.get(index++);
    if (l.weight == 0.0f) continue;
    const F4 w = laneWeights(l.weight, l.mask, first, count, l.joints);
    if (allZero(w)) continue;
    layerLanes(l, sampler, job.rest, first, count, w, lane);
    poseLanes(l.reference, l.soa_reference, first, count, ref);
    addDelta(acc, lane, ref, w);
  }
  if (!job.soa_output.empty()) {
    float(&c)[10][4] = job.soa_output[first / kLanes].c;
    OSSA_F4_UNROLL
    for (int e = 0; e < 10; ++e) simd::store(c[e], acc[e]);
  }
  if (job.output.empty()) return;
  Trs* dst[kLanes];
  for (std::size_t l = 0; l < kLanes; ++l) dst[l] = l < count ? job.output.data() + first + l : nullptr;
  simd::storeTrs4(acc, dst);
}

}  // namespace

bool LayerBlendJob::validate() const {
  const std::size_t n = rest.size();
  if (!(output.size() == n || (output.empty() && !soa_output.empty())) || !soaFits(soa_output, n) ||
      !soaFits(soa_rest, n) || !(threshold > 0.0f && threshold <= 1.0f))
    return false;
  for (const OverrideLayer& l : overrides)
    if (!poseFits(l, n) || !weightOk(l.weight) || !maskFits(l.mask, n)) return false;
  for (const AdditiveLayer& l : additives)
    if (!poseFits(l, n) || !(l.soa_reference.empty() ? l.reference.size() == n : soaFits(l.soa_reference, n)) ||
        !weightOk(l.weight) || !maskFits(l.mask, n) || (!l.joints.empty() && l.joints.size() != n))
      return false;
  return true;
}

bool LayerBlendJob::run() const {
  if (!validate()) return false;
  Samplers samplers;  // the sampled layers of weight > 0 (a layer of weight 0 costs nothing)
  std::size_t index = 0;
  auto prepare = [&](const LayerClip& c, float weight) {
    if (c.clip && weight != 0.0f && index < kSamplers) samplers.emplace(index, c);
    ++index;
  };
  for (const OverrideLayer& l : overrides) prepare(l.sampled, l.weight);
  for (const AdditiveLayer& l : additives) prepare(l.sampled, l.weight);
  const std::size_t n = rest.size(), full = n - n % kLanes;
  for (std::size_t first = 0; first < full; first += kLanes) blendGroup(*this, samplers, first, kLanes);
  if (full < n) blendGroup(*this, samplers, full, n - full);
  return true;
}

Result<std::vector<float>> buildJointMask(const SkeletonData& skeleton, std::string_view joint,
                                          std::span<const std::string> exclude) {
  const std::int32_t root = skeleton.find(joint);
  if (root < 0) return makeError(Errc::not_found, "joint mask: the skeleton has no joint named '" + std::string(joint) + "'");
  std::vector<std::uint8_t> excluded(skeleton.size(), 0);
  for (const std::string& name : exclude) {
    const std::int32_t e = skeleton.find(name);
    if (e < 0) return makeError(Errc::not_found, "joint mask: the skeleton has no joint named '" + name + "' (excluded)");
    excluded[static_cast<std::size_t>(e)] = 1;
  }
  std::vector<float> mask(skeleton.size(), 0.0f);
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    // Up the parent chain: an exclusion met first wins, else reaching `joint` puts i in.
    // Bounded by the joint count, so a malformed cycle cannot loop.
    std::int32_t p = static_cast<std::int32_t>(i);
    for (std::size_t steps = 0; p >= 0 && steps <= skeleton.size(); ++steps) {
      if (excluded[static_cast<std::size_t>(p)]) break;
      if (p == root) {
        mask[i] = 1.0f;
        break;
      }
      p = skeleton.parents[static_cast<std::size_t>(p)];
    }
  }
  return mask;
}

}  // namespace ossa::anim
