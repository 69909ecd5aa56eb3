// animations[] into clips: translation, rotation, scale and weights channels;
// LINEAR (rotation: slerp, kept on one hemisphere), STEP, and CUBICSPLINE
// baked to dense linear keys at ImportOptions::bake_rate with the
// specification's Hermite formula (values at the key times exact).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_set>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include "gltf_internal.hpp"
#include "ossa/core/bulk_checks.hpp"

namespace ossa::gltf {
namespace {

/// Keys of one sampler: `k` floats per key, linear or step after baking.
struct Curve {
  SharedArray<float> times;
  std::vector<float> values;
  int k = 0;
  Interpolation interpolation = Interpolation::linear;
};

/// A sampler's accessors and interpolation, checked, and the floats per key of its target.
struct SamplerRef {
  std::size_t input = 0, output = 0;
  std::string interpolation;
  int k = 0;
  Doc::SamplerKey key() const { return {input, output, interpolation, k}; }
};

/// The spec's cubic Hermite spline between keys i and i+1 at s in [0, 1], per component.
void hermite(const std::vector<float>& out, int k, std::size_t i, float s, float td, std::vector<float>& dst) {
  const float s2 = s * s, s3 = s2 * s;
  const auto K = static_cast<std::size_t>(k);
  const float* v0 = &out[(i * 3 + 1) * K];
  const float* b0 = &out[(i * 3 + 2) * K];
  const float* a1 = &out[((i + 1) * 3) * K];
  const float* v1 = &out[((i + 1) * 3 + 1) * K];
  for (std::size_t c = 0; c < K; ++c)
    dst.push_back((2 * s3 - 3 * s2 + 1) * v0[c] + td * (s3 - 2 * s2 + s) * b0[c] + (-2 * s3 + 3 * s2) * v1[c] +
                  td * (s3 - s2) * a1[c]);
}

Curve bakeCubic(Doc& doc, const std::vector<float>& times, const std::vector<float>& out, int k) {
  Curve c;
  c.k = k;
  std::vector<float> baked;
  const auto K = static_cast<std::size_t>(k);
  const double rate = std::max(1.0f, doc.options->bake_rate);
  double samples = 1.0;  // the baked keys, counted against max_keys before any is made
  for (std::size_t i = 0; i + 1 < times.size(); ++i) samples += std::clamp(std::ceil((times[i + 1] - times[i]) * rate), 1.0, 1e6);
  checkLimit(doc, "baked keys", static_cast<std::uint64_t>(std::min(samples, 1e18)), "max_keys", doc.options->limits.max_keys);
  for (std::size_t i = 0; i + 1 < times.size(); ++i) {
    const float t0 = times[i], td = times[i + 1] - t0;
    const auto steps = static_cast<std::size_t>(std::clamp(std::ceil(td * rate), 1.0, 1e6));
    baked.push_back(t0);
    c.values.insert(c.values.end(), out.begin() + static_cast<std::ptrdiff_t>((i * 3 + 1) * K),
                    out.begin() + static_cast<std::ptrdiff_t>((i * 3 + 2) * K));
    for (std::size_t j = 1; j < steps; ++j) {
      const float s = static_cast<float>(j) / static_cast<float>(steps), t = t0 + s * td;
      if (t <= baked.back() || t >= times[i + 1]) continue;
      baked.push_back(t);
      hermite(out, k, i, s, td, c.values);
    }
  }
  const std::size_t last = times.size() - 1;
  baked.push_back(times[last]);
  c.values.insert(c.values.end(), out.begin() + static_cast<std::ptrdiff_t>((last * 3 + 1) * K),
                  out.begin() + static_cast<std::ptrdiff_t>((last * 3 + 2) * K));
  c.times = std::move(baked);
  return c;
}

/// The key times of input accessor `index`, read and checked (finite, strictly
/// increasing) once per import: exporters share one input among many samplers.
const SharedArray<float>& keyTimes(Doc& doc, std::size_t index, const Ptr& at) {
  if (auto it = doc.key_times.find(index); it != doc.key_times.end()) return it->second;
  FloatData t = readFloats(doc, index, at, {"SCALAR"}, false);
  if (const std::size_t i = firstNotIncreasing(t.values.data(), t.values.size()); i != t.values.size())
    fail(doc, at, "key times are not strictly increasing at key " + std::to_string(i));
  return doc.key_times.emplace(index, std::move(t.values)).first->second;
}

SamplerRef samplerRef(Doc& doc, const json& sampler, const Ptr& at, int k) {
  const std::size_t naccessors = topArray(doc, "accessors").size();
  SamplerRef ref;
  ref.input = static_cast<std::size_t>(indexOf(doc, sampler, at, "input", naccessors, "accessor"));
  ref.output = static_cast<std::size_t>(indexOf(doc, sampler, at, "output", naccessors, "accessor"));
  ref.interpolation = stringOf(doc, sampler, at, "interpolation", "LINEAR");
  if (ref.interpolation != "LINEAR" && ref.interpolation != "STEP" && ref.interpolation != "CUBICSPLINE")
    fail(doc, at / "interpolation", "interpolation '" + ref.interpolation + "' is not LINEAR, STEP or CUBICSPLINE");
  ref.k = k;
  return ref;
}

/// The sampler's keys (its input's key count counted against max_keys).
Curve readCurve(Doc& doc, const SamplerRef& ref, const Ptr& at) {
  const SharedArray<float>& times = keyTimes(doc, ref.input, at / "input");
  FloatData o = readFloats(doc, ref.output, at / "output", {"SCALAR", "VEC3", "VEC4"});
  const bool cubic = ref.interpolation == "CUBICSPLINE";
  const std::size_t per_key = static_cast<std::size_t>(ref.k) * (cubic ? 3 : 1);
  if (o.values.size() != times.size() * per_key)
    fail(doc, at / "output", "has " + std::to_string(o.values.size()) + " values for " + std::to_string(times.size()) +
                                 " keys (" + std::to_string(per_key) + " each expected)");
  checkLimit(doc, "keys", doc.keys += times.size(), "max_keys", doc.options->limits.max_keys);
  if (cubic) return bakeCubic(doc, times, o.values, ref.k);
  return Curve{times, std::move(o.values), ref.k, ref.interpolation == "STEP" ? Interpolation::step : Interpolation::linear};
}

/// The track `make` makes of sampler `ref`'s curve, decoded once per import and then shared
/// (the keys count against max_keys at every use, as checkImportLimits counts them).
template <class T, class Make>
const T& pooled(Doc& doc, std::map<Doc::SamplerKey, T>& pool, const SamplerRef& ref, const Ptr& at, Make make) {
  if (auto it = pool.find(ref.key()); it != pool.end()) {
    checkLimit(doc, "keys", doc.keys += doc.key_times.at(ref.input).size(), "max_keys", doc.options->limits.max_keys);
    return it->second;
  }
  return pool.emplace(ref.key(), make(readCurve(doc, ref, at))).first->second;
}

Track<vec3> vectorTrack(Curve&& c) {
  Track<vec3> tr;
  tr.interpolation = c.interpolation;
  std::vector<vec3> values(c.times.size());
  std::memcpy(values.data(), c.values.data(), c.times.size() * sizeof(vec3));  // k is 3: the floats as they are
  tr.values = std::move(values);
  tr.times = std::move(c.times);
  return tr;
}

#if defined(__SSE2__)
#if defined(GLM_FORCE_QUAT_DATA_WXYZ)
#error "normaliseFour stores quaternions as x, y, z, w"
#endif
/// Four rotation keys (x, y, z, w each, as glTF stores them) normalised at once,
/// one per SSE lane, with glm::length's and glm::normalize's arithmetic in their
/// order ((w*w + x*x) + (y*y + z*z), a square root, 1 / length, four products):
/// the same bits as the loop below. True when one of them is (nearly) zero.
bool normaliseFour(const float* in, quat* out) {
  static_assert(sizeof(quat) == 4 * sizeof(float));
  __m128 x = _mm_loadu_ps(in), y = _mm_loadu_ps(in + 4), z = _mm_loadu_ps(in + 8), w = _mm_loadu_ps(in + 12);
  _MM_TRANSPOSE4_PS(x, y, z, w);  // now x holds the four keys' x, and so on
  const __m128 len = _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(w, w), _mm_mul_ps(x, x)), _mm_add_ps(_mm_mul_ps(y, y), _mm_mul_ps(z, z))));
  const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), len);
  x = _mm_mul_ps(x, inv), y = _mm_mul_ps(y, inv), z = _mm_mul_ps(z, inv), w = _mm_mul_ps(w, inv);
  _MM_TRANSPOSE4_PS(x, y, z, w);  // back to one key per register, x y z w
  _mm_storeu_ps(&out[0].x, x), _mm_storeu_ps(&out[1].x, y), _mm_storeu_ps(&out[2].x, z), _mm_storeu_ps(&out[3].x, w);
  return _mm_movemask_ps(_mm_cmplt_ps(len, _mm_set1_ps(1e-6f))) != 0;
}
#endif

Track<quat> rotationTrack(const Doc& doc, Curve&& c, const Ptr& at) {
  Track<quat> tr;
  tr.interpolation = c.interpolation;
  const std::size_t n = c.times.size();
  std::vector<quat> values(n);
  // Two passes: the keys are normalised independently of each other (the square
  // roots and divisions overlap), then each is put on its predecessor's hemisphere.
  bool zero = false;
  std::size_t i = 0;
#if defined(__SSE2__)
  for (; i + 4 <= n; i += 4) zero |= normaliseFour(&c.values[i * 4], &values[i]);
#endif
  for (; i < n; ++i) {
    const float* v = &c.values[i * 4];
    const quat raw(v[3], v[0], v[1], v[2]);
    const float len = glm::length(raw);
    zero |= len < 1e-6f;
    const float inv = 1.0f / len;  // glm::normalize's arithmetic
    values[i] = quat(raw.w * inv, raw.x * inv, raw.y * inv, raw.z * inv);
  }
  for (std::size_t k = 0; zero && k < n; ++k)
    if (glm::length(quat(c.values[k * 4 + 3], c.values[k * 4], c.values[k * 4 + 1], c.values[k * 4 + 2])) < 1e-6f)
      fail(doc, at, "rotation key " + std::to_string(k) + " is a zero quaternion");
  for (std::size_t k = 1; k < n; ++k)
    if (glm::dot(values[k - 1], values[k]) < 0.0f) values[k] = -values[k];
  tr.values = std::move(values);
  tr.times = std::move(c.times);
  return tr;
}

/// One track per morph weight of the node (`k` of them), the curve's keys split by weight.
std::vector<Track<float>> weightTracks(Curve&& c) {
  std::vector<Track<float>> out(static_cast<std::size_t>(c.k));
  for (std::size_t t = 0; t < out.size(); ++t) {
    std::vector<float> values(c.times.size());
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = c.values[i * out.size() + t];
    out[t] = {c.times, std::move(values), c.interpolation};
  }
  return out;
}

void addWeights(Doc& doc, ClipData& clip, const std::vector<Track<float>>& tracks, std::size_t node, const Ptr& at) {
  const std::vector<std::int32_t>& ch = doc.node_morph_channels[node];
  if (ch.empty()) {
    doc.warn(at.str() + ": weights of node " + std::to_string(node) + ", which shows no morph targets, are ignored");
    return;
  }
  for (std::size_t t = 0; t < ch.size(); ++t) {
    WeightTrack w;
    w.channel = ch[t];
    w.name = doc.asset->morph_channels[static_cast<std::size_t>(ch[t])].name;
    w.weights = tracks[t];
    clip.weight_tracks.push_back(std::move(w));
  }
}

void readChannel(Doc& doc, const json& anim, const Ptr& ap, std::size_t ci, ClipData& clip, std::map<std::size_t, std::size_t>& tracks) {
  const json& channel = (*member(doc, anim, ap, "channels"))[ci];
  const Ptr cp = ap / "channels" / ci;
  const json* samplers = member(doc, anim, ap, "samplers");
  if (!samplers || !samplers->is_array()) fail(doc, ap / "samplers", "is missing or not an array");
  const auto si = static_cast<std::size_t>(indexOf(doc, channel, cp, "sampler", samplers->size(), "sampler"));
  const json* target = member(doc, channel, cp, "target");
  if (!target) fail(doc, cp / "target", "is missing");
  const std::int64_t node = indexOf(doc, *target, cp / "target", "node", topArray(doc, "nodes").size(), "node", false);
  const std::string path = stringOf(doc, *target, cp / "target", "path");
  if (node < 0) return;  // the spec allows a channel without a node (an extension targets something else)
  const auto n = static_cast<std::size_t>(node);
  const Ptr sp = ap / "samplers" / si;
  if (path == "weights") {
    const std::size_t k = doc.node_morph_channels[n].size();
    if (k == 0) return addWeights(doc, clip, {}, n, cp);
    const SamplerRef ref = samplerRef(doc, (*samplers)[si], sp, static_cast<int>(k));
    return addWeights(doc, clip, pooled(doc, doc.weight_tracks, ref, sp, weightTracks), n, cp);
  }
  if (path != "translation" && path != "rotation" && path != "scale") {
    doc.warn(cp.str() + ": target path '" + path + "' is not supported; the channel is ignored");
    return;
  }
  auto [it, fresh] = tracks.emplace(n, clip.tracks.size());
  if (fresh) {
    JointTrack jt;
    jt.node = doc.node_to_skeleton[n];
    jt.name = doc.asset->skeleton.names[static_cast<std::size_t>(jt.node)];
    clip.tracks.push_back(std::move(jt));
  }
  JointTrack& jt = clip.tracks[it->second];
  const SamplerRef ref = samplerRef(doc, (*samplers)[si], sp, path == "rotation" ? 4 : 3);
  if (path == "translation") jt.translation = pooled(doc, doc.vector_tracks, ref, sp, vectorTrack);
  else if (path == "scale") jt.scale = pooled(doc, doc.vector_tracks, ref, sp, vectorTrack);
  else jt.rotation = pooled(doc, doc.rotation_tracks, ref, sp, [&](Curve&& c) { return rotationTrack(doc, std::move(c), sp / "output"); });
}

template <class T>
void span(const Track<T>& t, float& lo, float& hi) {
  if (t.empty()) return;
  lo = std::min(lo, t.times.front());
  hi = std::max(hi, t.times.back());
}

void clipSpan(ClipData& clip) {
  float lo = INFINITY, hi = -INFINITY;
  for (const JointTrack& t : clip.tracks) span(t.translation, lo, hi), span(t.rotation, lo, hi), span(t.scale, lo, hi);
  for (const WeightTrack& w : clip.weight_tracks) span(w.weights, lo, hi);
  clip.start = std::isfinite(lo) ? lo : 0.0f;
  clip.end = std::isfinite(hi) ? hi : 0.0f;
}

}  // namespace

void readAnimations(Doc& doc) {
  const json& anims = topArray(doc, "animations");
  checkLimit(doc, "clips", anims.size(), "max_clips", doc.options->limits.max_clips);
  std::unordered_set<std::string> names;
  for (std::size_t a = 0; a < anims.size(); ++a) {
    const Ptr ap = Ptr{} / "animations" / a;
    ClipData clip;
    clip.name = stringOf(doc, anims[a], ap, "name");
    if (clip.name.empty()) clip.name = "animation" + std::to_string(a);
    if (!names.insert(clip.name).second) names.insert(clip.name += "_" + std::to_string(a));
    const json* channels = member(doc, anims[a], ap, "channels");
    if (!channels || !channels->is_array()) fail(doc, ap / "channels", "is missing or not an array");
    std::map<std::size_t, std::size_t> tracks;
    for (std::size_t c = 0; c < channels->size(); ++c) {
      readChannel(doc, anims[a], ap, c, clip, tracks);
      checkDeadline(doc);
    }
    clipSpan(clip);
    doc.asset->clips.push_back(std::move(clip));
  }
}

}  // namespace ossa::gltf
