#include "ossa/anim/clip.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace

Result<AnimationClip> AnimationClip::bind(const ClipData& clip, const SkeletonData& skeleton) {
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
  if (!any)
    return makeError(Errc::not_found, "clip '" + clip.name + "' animates no joint of the skeleton (" +
                                          std::to_string(clip.tracks.size()) + " tracks, none matches a node name)");

  AnimationClip out;
  out.name_ = clip.name;
  out.start_ = clip.start;
  out.end_ = clip.end;
  out.animated_.assign(skeleton.size(), 0);
  for (std::size_t n = 0; n < skeleton.size(); ++n) {
    const Source& s = sources[n];
    if (!s.t && !s.r && !s.s) continue;  // matched with empty tracks only: rest
    Joint j;
    j.node = static_cast<std::int32_t>(n);
    if (s.t) append(*s.t, out.t_times_, out.t_values_, j.translation.first, j.translation.count, j.translation.inv_step, j.translation.interpolation);
    if (s.r) {
      append(*s.r, out.r_times_, out.r_values_, j.rotation.first, j.rotation.count, j.rotation.inv_step, j.rotation.interpolation);
      for (std::uint32_t k = j.rotation.first; k < j.rotation.first + j.rotation.count; ++k)
        out.r_values_[k] = glm::normalize(out.r_values_[k]);
      out.r_ortho_.resize(out.r_values_.size(), quat(0.0f, 0.0f, 0.0f, 0.0f));
      out.r_angle_.resize(out.r_values_.size(), 0.0f);
      for (std::uint32_t k = j.rotation.first; k + 1 < j.rotation.first + j.rotation.count; ++k)
        slerpPlane(out.r_values_[k], out.r_values_[k + 1], out.r_ortho_[k], out.r_angle_[k]);
    }
    if (s.s) append(*s.s, out.s_times_, out.s_values_, j.scale.first, j.scale.count, j.scale.inv_step, j.scale.interpolation);
    out.joints_.push_back(j);
    out.animated_[n] = 1;
  }
  return out;
}

Result<std::vector<std::shared_ptr<const AnimationClip>>> bindClips(const std::vector<ClipData>& clips,
                                                                   const SkeletonData& skeleton) {
  std::vector<std::shared_ptr<const AnimationClip>> out;
  out.reserve(clips.size());
  for (const ClipData& c : clips) {
    Result<AnimationClip> r = AnimationClip::bind(c, skeleton);
    if (!r) return r.error();
    out.push_back(std::make_shared<const AnimationClip>(std::move(r).value()));
  }
  return out;
}

}  // namespace ossa
