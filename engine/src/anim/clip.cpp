#include "ossa/anim/clip.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace ossa {
namespace {

template <class T>
Status checkTrack(const Track<T>& track, const std::string& joint, const char* what) {
  if (track.times.size() != track.values.size())
    return makeError(Errc::invalid_data, "joint '" + joint + "' " + what + ": " + std::to_string(track.times.size()) +
                                             " times but " + std::to_string(track.values.size()) + " values");
  for (std::size_t i = 0; i < track.times.size(); ++i) {
    if (!std::isfinite(track.times[i]))
      return makeError(Errc::invalid_data, "joint '" + joint + "' " + what + ": key time is not finite");
    if (i > 0 && !(track.times[i] > track.times[i - 1]))
      return makeError(Errc::invalid_data, "joint '" + joint + "' " + what + ": key times are not strictly increasing");
  }
  return {};
}

template <class T>
void append(const Track<T>& track, std::vector<float>& times, std::vector<T>& values,
            std::uint32_t& first, std::uint32_t& count, float& inv_step, Interpolation& interpolation) {
  first = static_cast<std::uint32_t>(times.size());
  count = static_cast<std::uint32_t>(track.times.size());
  interpolation = track.interpolation;
  inv_step = count > 1 ? static_cast<float>(double(count - 1) / (double(track.times.back()) - track.times.front())) : 0.0f;
  times.insert(times.end(), track.times.begin(), track.times.end());
  values.insert(values.end(), track.values.begin(), track.values.end());
}

// The plane of slerp(a, b, u) on the shortest arc: c, the unit quaternion
// orthogonal to a towards b (or -b), and the angle theta, so that
// slerp(a, b, u) = a cos(u theta) + c sin(u theta). In double: c is a small
// difference when the keys are close.
void slerpPlane(const quat& a, const quat& b, quat& c, float& theta) {
  const glm::dquat da(a), db0(b);
  double x = glm::dot(da, db0);
  const glm::dquat db = x < 0.0 ? -db0 : db0;
  x = std::min(std::fabs(x), 1.0);
  const glm::dquat d = db - da * x;
  const double len = std::sqrt(glm::dot(d, d));
  if (len < 1e-12) {  // equal keys: a constant interval
    c = quat(0.0f, 0.0f, 0.0f, 0.0f);
    theta = 0.0f;
    return;
  }
  c = quat(d * (1.0 / len));
  theta = static_cast<float>(std::atan2(len, x));
}

// True when a channel fits the grid `times`: held at one key, or keyed
// linearly at exactly those times.
bool onGrid(const std::vector<float>& all, std::uint32_t first, std::uint32_t count, Interpolation interp,
            const std::vector<float>& times) {
  if (count == 1) return true;
  if (count != times.size() || interp != Interpolation::linear) return false;
  return std::equal(times.begin(), times.end(), all.begin() + first);
}

// Value of component c (T xyz, R xyzw, S xyz) of one joint at grid key k; a
// channel held at one key repeats it.
template <class T>
const T& keyValue(const std::vector<T>& values, std::uint32_t first, std::uint32_t count, std::size_t k) {
  return values[first + (count == 1 ? 0 : k)];
}

// 16-bit codes of one component over its keys: offset = min, step = range / 65535.
void quantizeLane(const float* v, std::size_t stride, std::size_t n, std::uint16_t* q, float& offset, float& step) {
  float lo = v[0], hi = v[0];
  for (std::size_t k = 1; k < n; ++k) {
    lo = std::min(lo, v[k * stride]);
    hi = std::max(hi, v[k * stride]);
  }
  offset = lo;
  step = (hi - lo) / 65535.0f;
  for (std::size_t k = 0; k < n; ++k) {
    const float u = step > 0.0f ? (v[k * stride] - lo) / step : 0.0f;
    q[k * stride] = static_cast<std::uint16_t>(std::clamp(std::lround(u), 0L, 65535L));
  }
}

}  // namespace

std::size_t AnimationClip::keyBytes() const {
  const Keys& k = *keys_;
  const std::size_t floats = k.t_times.size() + k.r_times.size() + k.s_times.size() + k.r_angle.size() +
                             k.grid.times.size() + k.grid.values.size() + k.grid.offset.size() + k.grid.step.size();
  return sizeof(float) * floats + sizeof(vec3) * (k.t_values.size() + k.s_values.size()) +
         sizeof(quat) * (k.r_values.size() + k.r_ortho.size()) + sizeof(std::uint16_t) * k.grid.qvalues.size();
}

std::size_t AnimationClip::translationKeys(std::size_t node) const {
  const std::vector<Joint>& joints = keys_->joints;
  const auto it = std::lower_bound(joints.begin(), joints.end(), node,
                                   [](const Joint& j, std::size_t n) { return static_cast<std::size_t>(j.node) < n; });
  return it != joints.end() && static_cast<std::size_t>(it->node) == node ? it->translation.count : 0;
}

void AnimationClip::sampleWeights(float time, std::span<float> weights) const {
  for (const WeightTrack& w : keys_->weight_tracks) {
    if (static_cast<std::size_t>(w.channel) >= weights.size()) continue;
    const std::vector<float>& t = w.weights.times;
    const std::vector<float>& v = w.weights.values;
    float value;
    if (time <= t.front()) {
      value = v.front();
    } else if (time >= t.back()) {
      value = v.back();
    } else {
      const std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
      const float u = (time - t[i]) / (t[i + 1] - t[i]);
      value = w.weights.interpolation == Interpolation::step ? v[i] : v[i] + (v[i + 1] - v[i]) * u;
    }
    weights[static_cast<std::size_t>(w.channel)] = value;
  }
}

std::vector<float> AnimationClip::Keys::gridTimes() const {
  // The candidate: the times of the first channel with more than one key.
  const std::vector<float>* kinds[3] = {&t_times, &r_times, &s_times};
  std::vector<float> times;
  for (const Joint& j : joints) {
    const Channel* ch[3] = {&j.translation, &j.rotation, &j.scale};
    for (int c = 0; c < 3 && times.empty(); ++c)
      if (ch[c]->count > 1) times.assign(kinds[c]->begin() + ch[c]->first, kinds[c]->begin() + ch[c]->first + ch[c]->count);
  }
  for (const Joint& j : joints) {
    if (!onGrid(t_times, j.translation.first, j.translation.count, j.translation.interpolation, times) ||
        !onGrid(r_times, j.rotation.first, j.rotation.count, j.rotation.interpolation, times) ||
        !onGrid(s_times, j.scale.first, j.scale.count, j.scale.interpolation, times))
      return {};  // also a channel with no key: it samples the rest pose
  }
  return times;  // empty when every channel is constant: the channels are as fast then
}

void AnimationClip::Keys::fillGrid(std::size_t n) {
  Grid& g = grid;
  constexpr std::size_t L = Grid::kLanes, B = Grid::kBlock;
  g.groups = (joints.size() + L - 1) / L;
  g.nodes.assign(g.groups * L, -1);
  g.values.assign(n * g.groups * B, 0.0f);
  for (std::size_t i = 0; i < g.groups * L; ++i) {
    const Joint* j = i < joints.size() ? &joints[i] : nullptr;  // else a padding lane: identity
    if (j) g.nodes[i] = j->node;
    quat prev(1.0f, 0.0f, 0.0f, 0.0f);
    for (std::size_t k = 0; k < n; ++k) {
      float* v = g.values.data() + (k * g.groups + i / L) * B + i % L;
      const vec3 t = j ? keyValue(t_values, j->translation.first, j->translation.count, k) : vec3(0.0f);
      quat r = j ? keyValue(r_values, j->rotation.first, j->rotation.count, k) : prev;
      const vec3 s = j ? keyValue(s_values, j->scale.first, j->scale.count, k) : vec3(1.0f);
      if (k > 0 && glm::dot(r, prev) < 0.0f) r = -r;  // one hemisphere: every interval is the shortest arc
      prev = r;
      const float c[Grid::kComponents] = {t.x, t.y, t.z, r.x, r.y, r.z, r.w, s.x, s.y, s.z};
      for (std::size_t e = 0; e < Grid::kComponents; ++e) v[e * L] = c[e];
    }
  }
}

void AnimationClip::Keys::quantizeGrid() {
  Grid& g = grid;
  const std::size_t stride = g.groups * Grid::kBlock;  // values per key
  const std::size_t n = g.values.size() / stride;
  g.qvalues.assign(g.values.size(), 0);
  g.offset.assign(stride, 0.0f);
  g.step.assign(stride, 0.0f);
  for (std::size_t e = 0; e < stride; ++e)
    quantizeLane(g.values.data() + e, stride, n, g.qvalues.data() + e, g.offset[e], g.step[e]);
  std::vector<float>().swap(g.values);
}

bool AnimationClip::Keys::buildGrid(bool quantize) {
  std::vector<float> times = gridTimes();
  if (times.empty()) return false;
  fillGrid(times.size());
  if (quantize) quantizeGrid();
  grid.inv_step = static_cast<float>(double(times.size() - 1) / (double(times.back()) - times.front()));
  grid.times = std::move(times);
  // The channels are not sampled any more: keep only the joint table.
  for (auto* v : {&t_times, &r_times, &s_times, &r_angle}) std::vector<float>().swap(*v);
  std::vector<vec3>().swap(t_values);
  std::vector<vec3>().swap(s_values);
  std::vector<quat>().swap(r_values);
  std::vector<quat>().swap(r_ortho);
  return true;
}

Result<AnimationClip> AnimationClip::bind(const ClipData& clip, const SkeletonData& skeleton,
                                          const BindOptions& options) {
  // Match tracks to nodes; per node and channel the first non-empty track wins.
  struct Source { const Track<vec3>* t = nullptr; const Track<quat>* r = nullptr; const Track<vec3>* s = nullptr; };
  std::vector<Source> sources(skeleton.size());
  bool any = false;
  for (const JointTrack& track : clip.tracks) {
    std::int32_t node = -1;
    if (!track.name.empty())
      node = skeleton.find(track.name);
    else if (track.node >= 0 && static_cast<std::size_t>(track.node) < skeleton.size())
      node = track.node;
    if (node < 0) continue;
    const std::string& label = track.name.empty() ? skeleton.names[node] : track.name;
    OSSA_TRY(checkTrack(track.translation, label, "translation"));
    OSSA_TRY(checkTrack(track.rotation, label, "rotation"));
    OSSA_TRY(checkTrack(track.scale, label, "scale"));
    any = true;
    Source& s = sources[node];
    if (!s.t && !track.translation.empty()) s.t = &track.translation;
    if (!s.r && !track.rotation.empty()) s.r = &track.rotation;
    if (!s.s && !track.scale.empty()) s.s = &track.scale;
  }
  for (const WeightTrack& w : clip.weight_tracks) {
    OSSA_TRY(checkTrack(w.weights, "morph weight '" + w.name + "'", "weights"));
    any = true;
  }
  if (!any)
    return makeError(Errc::not_found, "clip '" + clip.name + "' animates no joint of the skeleton (" +
                                          std::to_string(clip.tracks.size()) + " tracks, none matches a node name)");

  auto keys = std::make_shared<Keys>();
  Keys& k = *keys;
  k.animated.assign(skeleton.size(), 0);
  k.slot.assign(skeleton.size(), -1);
  for (std::size_t n = 0; n < skeleton.size(); ++n) {
    const Source& s = sources[n];
    if (!s.t && !s.r && !s.s) continue;  // matched with empty tracks only: rest
    Joint j;
    j.node = static_cast<std::int32_t>(n);
    if (s.t) append(*s.t, k.t_times, k.t_values, j.translation.first, j.translation.count, j.translation.inv_step, j.translation.interpolation);
    if (s.r) {
      append(*s.r, k.r_times, k.r_values, j.rotation.first, j.rotation.count, j.rotation.inv_step, j.rotation.interpolation);
      for (std::uint32_t i = j.rotation.first; i < j.rotation.first + j.rotation.count; ++i)
        k.r_values[i] = glm::normalize(k.r_values[i]);
      k.r_ortho.resize(k.r_values.size(), quat(0.0f, 0.0f, 0.0f, 0.0f));
      k.r_angle.resize(k.r_values.size(), 0.0f);
      for (std::uint32_t i = j.rotation.first; i + 1 < j.rotation.first + j.rotation.count; ++i)
        slerpPlane(k.r_values[i], k.r_values[i + 1], k.r_ortho[i], k.r_angle[i]);
    }
    if (s.s) append(*s.s, k.s_times, k.s_values, j.scale.first, j.scale.count, j.scale.inv_step, j.scale.interpolation);
    k.key_count += j.translation.count + j.rotation.count + j.scale.count;
    k.slot[n] = static_cast<std::int32_t>(k.joints.size());
    k.joints.push_back(j);
    k.animated[n] = 1;
  }
  for (const WeightTrack& w : clip.weight_tracks)
    if (w.channel >= 0 && !w.weights.empty()) k.weight_tracks.push_back(w);
  k.buildGrid(options.quantize);
  AnimationClip out;
  out.keys_ = std::move(keys);
  return sharing(out, clip);  // with the name and span of `clip`
}

AnimationClip AnimationClip::sharing(const AnimationClip& bound, const ClipData& clip) {
  AnimationClip out;
  out.name_ = clip.name;
  out.start_ = clip.start;
  out.end_ = clip.end;
  out.keys_ = bound.keys_;
  return out;
}

namespace {

/// The first key buffer of `clip`'s tracks (null when it has none): clips with the same keys
/// have the same one, so it finds the candidates for sameKeys.
const void* firstBuffer(const ClipData& clip) {
  for (const JointTrack& t : clip.tracks)
    for (const void* b : {t.translation.values.buffer(), t.rotation.values.buffer(), t.scale.values.buffer()})
      if (b) return b;
  for (const WeightTrack& w : clip.weight_tracks)
    if (const void* b = w.weights.values.buffer()) return b;
  return nullptr;
}

}  // namespace

Result<std::vector<std::shared_ptr<const AnimationClip>>> bindClips(const std::vector<ClipData>& clips,
                                                                   const SkeletonData& skeleton) {
  std::vector<std::shared_ptr<const AnimationClip>> out;
  out.reserve(clips.size());
  std::unordered_multimap<const void*, std::size_t> bound;  // first key buffer -> index of a clip bound from it
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const ClipData& c = clips[i];
    const void* first = firstBuffer(c);
    const auto [lo, hi] = bound.equal_range(first);
    const auto twin = std::find_if(lo, hi, [&](const auto& b) { return sameKeys(clips[b.second], c); });
    if (first && twin != hi) {
      out.push_back(std::make_shared<const AnimationClip>(AnimationClip::sharing(*out[twin->second], c)));
      continue;
    }
    Result<AnimationClip> r = AnimationClip::bind(c, skeleton);
    if (!r) {
      Error e = r.error();
      e.message = "clip '" + c.name + "': " + e.message;
      return e;
    }
    if (first) bound.emplace(first, i);
    out.push_back(std::make_shared<const AnimationClip>(std::move(r).value()));
  }
  return out;
}

}  // namespace ossa
