#pragma once
// The engine's components: plain structs, no base class, no behaviour.
// Systems (free functions in anim/ and render/) read and write them.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/dual_quat.hpp"
#include "ossa/core/math.hpp"
#include "ossa/ecs/entity.hpp"
#include "ossa/core/handles.hpp"

namespace ossa {

class AnimationClip;  // anim/clip.hpp: a ClipData bound to one skeleton

/// Placement of an entity. `world` is written by updateTransforms() from the
/// local TRS and the parent's world matrix (parent may be null).
struct Transform {
  vec3 translation{0.0f};
  quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  vec3 scale{1.0f};
  Entity parent{};       ///< null = root
  mat4 world{1.0f};      ///< computed; do not write
};

/// A posed skeleton: the shared immutable hierarchy plus this entity's pose.
struct Skeleton {
  std::shared_ptr<const SkeletonData> asset;  ///< shared by every character of a model
  std::vector<Trs> local;    ///< current local pose (written by the animation system)
  std::vector<mat4> model;   ///< current model-space matrices (written by the animation system)
};

/// How a SkinnedMesh blends its joints (docs/animation.md says when to pick which).
enum class SkinningMethod : std::uint8_t {
  linear,           ///< linear blend of the palette matrices (the default)
  dual_quaternion,  ///< dual quaternions, Blender's "Preserve Volume" (no candy wrapper)
};

/// One drawable mesh bound to a skeleton entity (often the same entity).
struct SkinnedMesh {
  MeshHandle mesh{};                          ///< GPU vertex/index buffers
  TextureHandle texture{};                    ///< none = base colour only
  TextureHandle emission_texture{};           ///< none = Shading::emission alone
  MaterialMaps maps{};                        ///< metallic-roughness, normal, occlusion textures; every slot's UVs
  vec4 base_color{1.0f};                      ///< material colour (linear rgb; alpha = coverage, the material's opacity)
  Shading shading{};                          ///< the rest of the material: specular, emission, alpha mode
  std::shared_ptr<const MeshData> data;       ///< the CPU mesh (skin, bind pose) for palettes and CPU skinning
  Entity skeleton{};                          ///< entity holding the Skeleton this mesh follows
  std::vector<mat4> palette;                  ///< model * inverse_bind * bind_shape per skin joint (computed)
  SkinningMethod skinning = SkinningMethod::linear;  ///< linear, or dual quaternions from dq_palette
  std::vector<DualQuat> dq_palette;           ///< dual_quaternion: rigid part per skin joint (computed)
  std::vector<mat4> dq_scale;                 ///< dual_quaternion: scale/shear part per skin joint (computed)
  bool dq_scaled = false;                     ///< dual_quaternion: some dq_scale is not identity (computed)
};

/// Most levels of detail a mesh has (level 0 = full detail).
inline constexpr int kMaxLodLevels = 6;

/// A model's simplification error per level while it plays `clip` (null: the rest pose).
struct ClipLodError {
  const AnimationClip* clip = nullptr;
  std::array<float, kMaxLodLevels> error{};  ///< model units, per level, non-decreasing
};

/// The per-clip errors of a model as measured so far (render/lod_build.hpp measures them).
struct ClipLodErrors {
  std::vector<ClipLodError> clips;           ///< the rest pose (clip null) and each clip measured
  std::array<float, kMaxLodLevels> bound{};  ///< per level, the largest error over `clips`
  bool any_clip = false;                     ///< some entry of `clips` is a clip, not only the rest pose
};

/// Where a character's per-clip level errors come from: a model's levels of detail, measured
/// clip by clip when a clip first plays (render/lod_build.hpp). Thread-safe.
class ClipLodFeed {
 public:
  virtual ~ClipLodFeed() = default;
  /// The errors measured so far (never null once the levels exist).
  virtual std::shared_ptr<const ClipLodErrors> measured() const = 0;
  /// Asks for `clip`'s errors; a later measured() lists them. Allocates only the first time
  /// a clip is asked for.
  virtual void request(const std::shared_ptr<const AnimationClip>& clip) = 0;
};

/// Culling bounds and level of detail of a character, on its Skeleton entity.
/// spawnCharacter fills the model's figures; SceneRenderer::build writes `level`.
/// A Skeleton entity without one is never culled and drawn at full detail.
struct CharacterLod {
  float skin_margin = 0.0f;                        ///< model units: how far the skin reaches past its joints (mesh_lod.hpp)
  std::array<float, kMaxLodLevels> error{};        ///< model units, per level: the largest simplification error of the model's meshes, any pose
  /// The per-clip errors (null: `error` for every pose). The renderer uses the errors of the
  /// clips the character's AnimationPlayer plays; a clip not measured yet is asked for and,
  /// until it is, drawn with the bound over the clips measured, or at level 0 when no clip is.
  std::shared_ptr<ClipLodFeed> feed;
  std::uint8_t levels = 1;                         ///< levels the model's meshes have (1: full detail only)
  std::uint8_t color_levels = kMaxLodLevels;      ///< the levels before the first with UV seams welded: what the colour passes may draw
  std::uint8_t level = 0;                          ///< the level drawn last frame (for hysteresis)
};

/// Plays clips on the Skeleton of the same entity.
struct AnimationPlayer {
  std::shared_ptr<const AnimationClip> clip;      ///< current clip (null = rest pose)
  float time = 0.0f;                              ///< document time in seconds within the clip
  float speed = 1.0f;                             ///< multiplier on dt; may be negative
  bool loop = true;                               ///< wrap over [start, end] (else clamp)
  bool playing = true;                            ///< paused players keep their time
  std::shared_ptr<const AnimationClip> previous;  ///< clip being faded out (null = none)
  float previous_time = 0.0f;                     ///< its time, advancing like `time`
  float fade_duration = 0.0f;                     ///< seconds for the crossfade
  float fade_elapsed = 0.0f;                      ///< seconds since the crossfade began
  /// Clip seconds the last advance moved `time`, signed and before wrapping or clamping is
  /// undone (dt * speed for a looping clip; the clamped move for one that does not loop).
  /// Root motion integrates the clip's motion over it, so whoever sets `time` directly
  /// (an animation graph) sets this too. `previous_advanced` is the same for `previous`.
  /// advancePlayers writes both for playing players (paused ones keep theirs); when root
  /// motion applies, animateSkeletons consumes them (sets them to 0 after use).
  float advanced = 0.0f;
  float previous_advanced = 0.0f;
};

/// How a layer combines with the others (anim/layers.hpp states the math). The override
/// layers, the base included, blend first as one weighted, normalised mean (their order does
/// not matter); the additive layers then apply on that result, bottom to top.
enum class LayerMode : std::uint8_t {
  override,  ///< a weighted, normalised blend with the other override layers (per joint)
  additive,  ///< applies its clip's difference from a reference pose, scaled by the weight
};

/// One layer of a character's stack, above the base layer (the entity's AnimationPlayer).
struct AnimationLayer {
  AnimationPlayer player;              ///< clip, time, speed, loop and crossfade, advanced like the base
  float weight = 1.0f;                 ///< in [0, 1]; a layer of weight 0 is not sampled
  LayerMode mode = LayerMode::override;
  std::vector<float> mask;             ///< per skeleton joint, in [0, 1]; empty = every joint at 1 (anim/layers.hpp builds one)
  /// additive: the pose the delta is taken from. Null = player.clip's first key; else this
  /// clip at reference_time (document seconds).
  std::shared_ptr<const AnimationClip> reference_clip;
  float reference_time = 0.0f;
};

/// A character's layer stack (on the entity with its AnimationPlayer and Skeleton). The base
/// layer is the entity's AnimationPlayer: override, weight `base_weight`, no mask. An entity
/// without this component, or whose layers all have weight 0, animates exactly as the base alone.
struct AnimationLayers {
  float base_weight = 1.0f;
  std::vector<AnimationLayer> layers;  ///< bottom to top; at least 8 are supported
};

/// Root motion of a character (on the entity with its AnimationPlayer and Transform): the
/// animation system takes the root-motion joint's motion out of the pose each frame and
/// moves the entity's Transform by it instead (docs/animation.md, "Root motion").
struct RootMotion {
  bool enabled = true;
  bool full_translation = false;  ///< false: horizontal translation and yaw; true: all of the translation, and yaw
  std::string joint;              ///< the root-motion joint's name; empty = per clip, the topmost joint with translation keys
};

/// Morph weights of one character (on the entity with its AnimationPlayer):
/// one per ModelAsset::morph_channels. animateMorphs() writes `weights` each
/// frame: the defaults, then the clip's weight tracks (crossfaded like the
/// joints), then every overridden channel's value.
struct MorphWeights {
  std::vector<float> defaults;             ///< the file's MORPH_WEIGHT values
  std::vector<float> weights;              ///< current weights (computed; read by the renderer and pose)
  std::vector<float> overrides;            ///< per channel: the value used when `overridden`
  std::vector<std::uint8_t> overridden;    ///< per channel: 1 = the clip does not drive it, `overrides` does
  std::vector<float> previous;             ///< scratch: the fading-out clip's weights
  /// Drives channel `i` from code (a face, a slider, `--morph`); no effect when out of range.
  void set(std::size_t i, float value) {
    if (i >= overrides.size()) return;
    overrides[i] = value;
    overridden[i] = 1;
  }
  /// Gives channel `i` back to the clip.
  void clear(std::size_t i) {
    if (i < overridden.size()) overridden[i] = 0;
  }
};

/// A perspective camera looking from `eye` at `target`.
struct Camera {
  vec3 eye{0.0f, 1.0f, 3.0f};
  vec3 target{0.0f, 1.0f, 0.0f};
  vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y = 0.8f;     ///< radians
  float near_z = 0.01f;
  float far_z = 100.0f;
};

}  // namespace ossa
