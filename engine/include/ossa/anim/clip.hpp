#pragma once
// AnimationClip: a ClipData bound to one SkeletonData, stored for fast sampling.
//
// Binding matches each JointTrack to a skeleton node by JointTrack::name
// (SkeletonData::find); only a track with an empty name falls back to its node
// index. So a clip imported from another file (Blender writes one action per
// file) plays on any skeleton whose joints have the same names. Tracks naming
// no node are dropped; joints no track animates keep their rest pose. A clip
// that matches no joint at all is an Errc::not_found error.
//
// Layout: per animated joint, three channels (translation, rotation, scale),
// each a range into one contiguous times array and one contiguous values array
// per channel kind (structure of arrays), so sampling a joint touches a few
// adjacent cache lines. For each rotation key interval bind() also stores the
// slerp's plane: the unit quaternion c orthogonal to the first key a in the
// plane of (a, b) and the angle theta between them (computed in double), so
// that slerp(a, b, u) = a cos(u theta) + c sin(u theta) costs two short
// polynomials at sampling time. Immutable after bind(); shared between players
// as std::shared_ptr<const AnimationClip>. Morph weight tracks are kept as
// imported (bound by channel index) and sampled by sampleWeights(); a clip
// that animates only weights binds too.
//
// Keyed clips (the usual import: Blender's sampled COLLADA, Mixamo, 3ds Max)
// get a second layout, the key grid, when every animated joint keys its
// translation, rotation and scale at the same times, linearly, or holds a
// channel at one key (a channel with no key, or a step channel, keeps the
// layout above). The grid stores the shared times once and, per key, the ten
// components (T xyz, R xyzw, S xyz) of four joints at a time in lanes
// (key-major, structure of arrays of 4), so sampling locates the key interval
// once per clip and interpolates four joints per SIMD operation. Rotations
// are stored on one hemisphere from key to key (q and -q are the same
// rotation), so every interval is already the shortest arc. Values are floats,
// or 16-bit integers over each component's range when BindOptions::quantize
// is set (see keyBytes() and docs/animation.md for the error bound).
//
// The bound keys are held apart from the clip's name and span, behind a
// shared pointer: bindClips binds each distinct set of keys once (clips of
// one file that share their tracks' buffers, sameKeys in model_asset.hpp),
// and the clips bound from it share it (sharesKeys()).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"

namespace ossa {

namespace anim {
struct SamplingJob;
namespace detail { class ClipSampler; }
}  // namespace anim

/// How AnimationClip::bind stores a clip.
struct BindOptions {
  /// Key-grid clips only: store each key component as a 16-bit integer over
  /// that component's range in the track (value = offset + step * q), 20
  /// bytes per joint and key instead of 40. Error per component <= step / 2
  /// (plus float rounding): the range / 131070. Rotation error <= 1e-4 rad
  /// for any unit keys; docs/animation.md gives the bound and its test.
  bool quantize = false;
};

class AnimationClip {
 public:
  /// Binds `clip` to `skeleton`. Errors: Errc::not_found when no track names a
  /// node of the skeleton; Errc::invalid_data when a matched track is
  /// malformed (times/values sizes differ, times not strictly increasing or
  /// not finite). Nothing is kept on failure.
  static Result<AnimationClip> bind(const ClipData& clip, const SkeletonData& skeleton,
                                    const BindOptions& options = {});
  /// `clip` bound by sharing the keys of `bound`, which was bound (to the same skeleton, with
  /// the same options) from a clip with the same keys (sameKeys(clip, that clip)): `clip`'s name
  /// and span, `bound`'s keys (shared, not copied).
  static AnimationClip sharing(const AnimationClip& bound, const ClipData& clip);

  const std::string& name() const { return name_; }
  float start() const { return start_; }       ///< seconds, document time
  float end() const { return end_; }           ///< seconds, document time
  float duration() const { return end_ - start_; }
  /// Number of nodes of the skeleton the clip was bound to.
  std::size_t jointCount() const { return keys_->animated.size(); }
  /// Per skeleton node: 1 when some channel animates it, else 0.
  std::span<const std::uint8_t> animated() const { return keys_->animated; }
  /// Number of skeleton nodes the clip animates.
  std::size_t animatedCount() const { return keys_->joints.size(); }
  /// Keys of skeleton node `node`'s translation channel as bound (0: no translation track,
  /// or `node` not animated or out of range). Root motion picks its joint by it.
  std::size_t translationKeys(std::size_t node) const;
  /// True when the clip is stored as a key grid (see the top of this file).
  bool keyGrid() const { return !keys_->grid.times.empty(); }
  /// True when the key grid holds 16-bit values (BindOptions::quantize).
  bool quantized() const { return !keys_->grid.qvalues.empty(); }
  /// Number of keys over all channels as the source clip gave them (a channel
  /// held at one key counts one), the denominator of bytes per key.
  std::size_t keyCount() const { return keys_->key_count; }
  /// Bytes of key data the clip holds: times, values, slerp planes,
  /// quantisation ranges and lane padding (not the joint table); shared with
  /// the clips that share its keys.
  std::size_t keyBytes() const;
  /// True when both clips hold the same bound keys (one bind, see sharing()).
  bool sharesKeys(const AnimationClip& other) const { return keys_ == other.keys_; }
  /// True when both pose a skeleton alike at every time: the same keys and the same span.
  bool playsLike(const AnimationClip& other) const {
    return sharesKeys(other) && start_ == other.start_ && end_ == other.end_;
  }
  /// Writes each weight track's value at `time` (clamped to its keys, linear
  /// or step between them) into weights[channel]; tracks whose channel is
  /// outside `weights` are skipped, other entries are left as they are. Never allocates.
  void sampleWeights(float time, std::span<float> weights) const;

 private:
  friend struct anim::SamplingJob;
  friend class anim::detail::ClipSampler;
  /// The key grid: times shared by every channel, values [key][group][component][lane].
  struct Grid {
    static constexpr std::size_t kLanes = 4, kComponents = 10;  ///< T xyz, R xyzw, S xyz
    static constexpr std::size_t kBlock = kLanes * kComponents;  ///< values per group and key
    std::vector<float> times;              ///< >= 2 keys; empty = no grid
    float inv_step = 0.0f;                 ///< as Channel::inv_step
    std::size_t groups = 0;                ///< ceil(animated joints / 4)
    std::vector<std::int32_t> nodes;       ///< per lane (groups * 4): skeleton node, -1 = padding
    std::vector<float> values;             ///< float grid
    std::vector<std::uint16_t> qvalues;    ///< quantized grid (then values is empty)
    std::vector<float> offset, step;       ///< quantized: per [group][component][lane]
  };
  /// Keys [first, first + count) of one channel; count 0 = the rest value.
  struct Channel {
    std::uint32_t first = 0;
    std::uint32_t count = 0;
    float inv_step = 0.0f;  ///< (count - 1) / (last time - first time): guesses the key interval
    Interpolation interpolation = Interpolation::linear;
  };
  /// One animated skeleton node.
  struct Joint {
    std::int32_t node = 0;
    Channel translation, rotation, scale;
  };

  /// What bind() makes of a clip's tracks; immutable once made, shared by the clips bound from
  /// the same keys.
  struct Keys {
    std::vector<Joint> joints;                     ///< sorted by node
    std::vector<std::uint8_t> animated;            ///< per skeleton node
    std::vector<std::int32_t> slot;                ///< per skeleton node: its index in joints (= grid lane), -1 = none
    std::vector<float> t_times, r_times, s_times;  ///< key times per channel kind
    std::vector<vec3> t_values;                    ///< translations
    std::vector<quat> r_values;                    ///< unit rotations
    std::vector<quat> r_ortho;                     ///< per key k: c of the interval (k, k+1); last key unused
    std::vector<float> r_angle;                    ///< per key k: theta of the interval (k, k+1), in [0, pi/2]
    std::vector<vec3> s_values;                    ///< scales
    Grid grid;                                     ///< keyed clips: replaces the channels above
    std::vector<WeightTrack> weight_tracks;        ///< animated morph weights, as imported
    std::size_t key_count = 0;

    /// Stores the keys as a key grid when they are one (then drops the channels); false otherwise.
    bool buildGrid(bool quantize);
    std::vector<float> gridTimes() const;  ///< the shared key times, empty when the clip is no grid
    void fillGrid(std::size_t keys);       ///< grid.values (float) from the channels
    void quantizeGrid();                   ///< grid.values -> 16-bit codes and ranges
  };

  std::string name_;
  float start_ = 0.0f, end_ = 0.0f;
  std::shared_ptr<const Keys> keys_ = std::make_shared<const Keys>();
};

/// Binds every clip of a library to `skeleton`, each distinct set of keys once
/// (clips with sameKeys share one bind, AnimationClip::sharing); fails on the
/// first clip that fails ("clip 'NAME': ..."), returning nothing.
Result<std::vector<std::shared_ptr<const AnimationClip>>> bindClips(const std::vector<ClipData>& clips,
                                                                   const SkeletonData& skeleton);

}  // namespace ossa
