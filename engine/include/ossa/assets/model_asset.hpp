#pragma once
// Plain asset data: what an importer returns. No GPU objects, no behaviour
// beyond validate(). Everything is in engine space (right-handed, +Y up,
// metres): importers convert up axis and units once, at import.
//
// The node hierarchy and the skeleton are one thing: SkeletonData holds every
// node an importer keeps (joints of skins, nodes that carry meshes, animated
// nodes), parent before child. A skinned mesh names the nodes it is bound to
// through SkinData::joints; a static mesh is "skinned" rigidly to its own node
// (one joint, identity inverse bind, weight 1), so one pipeline draws both and
// an animated node moves its static mesh too.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ossa/core/handles.hpp"
#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"
#include "ossa/core/shared_array.hpp"

namespace ossa {

/// Maximum joint influences per vertex, in the vertex format and the shader.
inline constexpr int kMaxInfluences = 4;

/// How a mesh's vertices are bound to skeleton nodes.
struct SkinData {
  std::vector<std::int32_t> joints;  ///< skin joint i -> SkeletonData node index
  std::vector<mat4> inverse_bind;    ///< per skin joint, engine space; size == joints.size()
  mat4 bind_shape{1.0f};             ///< applied to positions before the inverse binds
  bool rigid = false;                ///< true for a static mesh bound to its node only
};

/// One morph target (blend shape) of a mesh, as sparse deltas from the base:
/// morphed = base + sum_i w_i * (target_i - base) over the mesh's targets, for
/// positions and normals (normals renormalised after skinning). Both COLLADA
/// methods (NORMALIZED, RELATIVE) are stored this way. Only the vertices the
/// target moves are listed, in increasing engine vertex order.
struct MorphTarget {
  std::string name;                     ///< the target geometry's name (else id)
  std::int32_t channel = -1;            ///< index into ModelAsset::morph_channels: the weight that drives it
  std::vector<std::uint32_t> vertices;  ///< engine vertex indices (after dedupe), strictly increasing
  std::vector<vec3> delta_positions;    ///< per listed vertex: target - base, mesh space (before bind_shape)
  std::vector<vec3> delta_normals;      ///< per listed vertex: target normal - base normal
};

/// A morph weight: one value per character, shared by every mesh whose target
/// names it (one COLLADA <morph> target, possibly split over material groups).
struct MorphChannel {
  std::string name;            ///< the target's name (what `--morph NAME=W` and the HUD use)
  float default_weight = 0.0f; ///< MORPH_WEIGHT as the file gives it (any finite value; outside [0, 1] extrapolates)
};

/// One indexed triangle mesh (one geometry x material group).
struct MeshData {
  std::string name;                      ///< geometry name/id, with the material group when split
  std::int32_t material = -1;            ///< index into ModelAsset::materials, -1 = default material
  std::vector<vec3> positions;           ///< bind-pose positions, mesh space (before bind_shape)
  std::vector<vec3> normals;             ///< unit normals, same size as positions
  std::vector<vec2> uvs;                 ///< empty or same size as positions; v down (Vulkan)
  std::vector<vec2> uvs1;                ///< second UV set (glTF TEXCOORD_1): empty or same size as positions; v down
  std::vector<vec4> tangents;            ///< empty or same size as positions: unit xyz orthogonal to the normal, in the
                                         ///< direction of increasing u; w = +1 or -1, bitangent = w x cross(normal, xyz)
                                         ///< (from the file, else generated for a normal-mapped material: tangents.hpp)
  std::vector<vec4> colors;              ///< empty or same size as positions: linear RGBA vertex colours
                                         ///< (glTF COLOR_0, COLLADA COLOR); drawn times the base colour
  std::vector<u16vec4> joints;           ///< skin joint indices (into SkinData::joints), same size
  std::vector<vec4> weights;             ///< sum to 1; unused slots have weight 0 and joint 0
  std::vector<std::uint32_t> indices;    ///< triangle list, counter-clockwise front faces
  std::vector<std::uint32_t> source_index;  ///< per vertex: index into the file's POSITION source
  std::uint32_t source_positions = 0;    ///< how many positions the file's POSITION source has
  int max_influences = 0;                ///< the largest number of non-zero weights of a vertex (after the 4-limit)
  SkinData skin;                         ///< always present; rigid for static meshes
  std::vector<MorphTarget> morph_targets;  ///< blend shapes applied before skinning (empty: none)

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return indices.size() / 3; }
  bool skinned() const { return !skin.rigid; }
};

/// The node hierarchy, parent before child (parents[i] < i).
struct SkeletonData {
  std::vector<std::string> names;     ///< node name (sid, else id, else name as the file has it)
  std::vector<std::int32_t> parents;  ///< -1 for roots
  std::vector<Trs> rest;              ///< rest-pose local transform, decomposed
  std::vector<mat4> rest_matrix;      ///< rest-pose local transform as the file composes it (may hold shear)
  std::vector<bool> is_joint;         ///< true if some skin names this node as a joint

  std::size_t size() const { return names.size(); }
  /// Index of the node named `name`, or -1.
  std::int32_t find(std::string_view name) const;
};

/// Interpolation of a track between keys. Bezier and Hermite curves are
/// evaluated by the importer and stored as dense linear keys (see docs).
enum class Interpolation : std::uint8_t { linear, step };

/// Keyframes of one value over time; times strictly increasing, in seconds.
/// The keys are shared, immutable once imported: tracks (of one clip or of
/// several) that an importer read from the same file data hold one buffer
/// (SharedArray), so a clip costs its own data once, however many clips name it.
template <class T>
struct Track {
  SharedArray<float> times;
  SharedArray<T> values;
  Interpolation interpolation = Interpolation::linear;
  bool empty() const { return times.empty(); }
};

/// The animated transform of one node. An empty track means "the node's rest value".
struct JointTrack {
  std::int32_t node = -1;  ///< SkeletonData index in the model the clip was imported with
  std::string name;        ///< node name, for binding clips to other skeletons by name
  Track<vec3> translation;
  Track<quat> rotation;    ///< unit quaternions, consecutive keys on the same hemisphere
  Track<vec3> scale;
};

/// The animated value of one morph weight. Sampled like a joint channel
/// (clamped at the ends, linear or step between keys).
struct WeightTrack {
  std::int32_t channel = -1;  ///< index into ModelAsset::morph_channels
  std::string name;           ///< the channel's name
  Track<float> weights;
};

/// A named animation over [start, end] seconds of document time.
struct ClipData {
  std::string name;
  float start = 0.0f;
  float end = 0.0f;
  std::vector<JointTrack> tracks;
  std::vector<WeightTrack> weight_tracks;  ///< animated morph weights (may be the only tracks)
  float duration() const { return end - start; }
};

/// True when `a` and `b` animate the same nodes from the same shared keys (every track's
/// buffers the same, SharedArray::sameBuffer, with the same names, nodes and interpolation),
/// so that they pose a skeleton alike at every time. Compares identities, not values: two
/// clips with equal keys in separate buffers are not "the same". Names and spans may differ.
bool sameKeys(const ClipData& a, const ClipData& b);

/// Decoded RGBA8 pixels (or nothing when the file was missing / refused).
struct ImageData {
  std::string name;                 ///< image id in the file
  std::string uri;                  ///< as written in the file
  std::filesystem::path resolved;   ///< the file that was (or would be) read
  bool found = false;               ///< decoded successfully
  int width = 0, height = 0;        ///< pixels; 0 when not found
  int source_width = 0, source_height = 0;  ///< as the file declares it (larger when downscaled); 0 when not decoded
  std::uint64_t file_bytes = 0;     ///< size of the file read; 0 when not decoded
  std::vector<std::uint8_t> rgba;   ///< width * height * 4 bytes, row 0 at the top; empty when header_only
  /// Read from the header only (ImportOptions::decode_images false): width,
  /// height and source size are set, `rgba` is empty. Cannot be drawn.
  bool header_only = false;
  /// The RGBA8 bytes the image takes decoded: rgba.size(), or width * height * 4 when header_only.
  std::uint64_t decodedBytes() const {
    return header_only && found ? std::uint64_t(width) * std::uint64_t(height) * 4 : rgba.size();
  }
};

/// How a surface is lit: COLLADA's profile_COMMON techniques.
///   constant: unlit, colour = base_color x texture (COLLADA <constant> has no
///             diffuse: the importer fills base_color/image from its <emission>).
///   lambert:  emission + diffuse x N.L.
///   phong, blinn: lambert + specular x (N.H)^shininess (both drawn as
///             Blinn-Phong; `shininess` is already converted, see below).
enum class ShadingModel : std::uint8_t { constant, lambert, phong, blinn };

/// How a surface's alpha (texture alpha x opacity) is used.
///   opaque: alpha is ignored, the surface is drawn fully covering.
///   mask:   alpha-tested (cutout): texels with alpha < alpha_cutoff are
///           discarded, the rest drawn opaque; no sorting needed.
///   blend:  alpha-blended over what is behind, drawn back to front after the opaque pass.
enum class AlphaMode : std::uint8_t { opaque, mask, blend };

/// Largest shininess an importer produces and validate() accepts.
inline constexpr float kMaxShininess = 4096.0f;
/// Largest colour component of specular/emission (half-float max) validate() accepts.
inline constexpr float kMaxColorComponent = 65504.0f;

/// KHR_texture_transform of a texture's coordinates: uv' = T(offset) x R(rotation) x S(scale) x uv,
/// with R = [cos sin; -sin cos] (rows) as the extension defines it. Identity by default.
struct TextureTransform {
  vec2 offset{0.0f};
  float rotation = 0.0f;  ///< radians
  vec2 scale{1.0f};
  bool operator==(const TextureTransform&) const = default;
  bool identity() const { return offset == vec2(0.0f) && rotation == 0.0f && scale == vec2(1.0f); }
  /// The 3x3 matrix T x R x S (glm, column-major), for a shader's uniform.
  mat3 matrix() const;
  /// The transformed coordinate of `uv`.
  vec2 apply(vec2 uv) const { return vec2(matrix() * vec3(uv, 1.0f)); }
};

/// Which coordinates a texture reads: the UV set and its transform.
struct TextureMapping {
  int tex_coord = 0;           ///< 0: MeshData::uvs, 1: MeshData::uvs1
  TextureTransform transform;  ///< applied to that set's coordinates
  bool operator==(const TextureMapping&) const = default;
};

/// One texture of a material: its image and the coordinates it reads.
struct TextureSlot {
  std::int32_t image = -1;     ///< index into ModelAsset::images, -1 = none
  TextureMapping uv;
  bool present() const { return image >= 0; }
};

/// A surface: base colour times an optional texture, lit by `model`.
/// Fragment colour (what a renderer draws):
///   albedo = base_color.rgb x texture.rgb
///   colour = emission + (model == constant ? albedo : lit(albedo, specular, shininess))
///   alpha  = texture.a x opacity, used as `alpha_mode` says.
struct MaterialData {
  std::string name;
  vec4 base_color{1.0f};        ///< linear RGBA diffuse (constant: emission) colour; its alpha is
                                ///< the file's and is not coverage (COLLADA's is `opacity`)
  std::int32_t image = -1;      ///< index into ModelAsset::images, -1 = none
  std::string texture;          ///< the texture's image name or file, for inspect
  ShadingModel model = ShadingModel::lambert;  ///< the technique; default lambert (also when the file has none)
  vec3 specular{0.0f};          ///< linear RGB specular colour, each in [0, kMaxColorComponent];
                                ///< default black (no highlight; constant and lambert keep it black)
  float shininess = 32.0f;      ///< Blinn-Phong exponent (N.H)^shininess, in [0, kMaxShininess];
                                ///< COLLADA <blinn> as written, <phong> (R.V)^s as 4s (a similar
                                ///< highlight size with the half vector); default 32 (unused while specular is black)
  float metallic = 0.0f;        ///< glTF metallicFactor in [0, 1]; COLLADA: 0
  float roughness = 1.0f;       ///< glTF roughnessFactor in [0, 1]; COLLADA: from shininess
  vec3 f0{0.04f};               ///< dielectric reflectance at normal incidence (glTF: 0.04; COLLADA: from specular)
  TextureMapping image_uv;      ///< the coordinates `image` (the base colour texture) reads
  TextureMapping emission_uv;   ///< the coordinates `emission_image` reads
  TextureSlot metallic_roughness;  ///< linear: G x roughness, B x metallic (glTF metallicRoughnessTexture)
  TextureSlot normal;           ///< tangent-space normal map, linear, +Y up in the image (needs MeshData::tangents)
  float normal_scale = 1.0f;    ///< scales the map's X and Y (glTF normalTexture.scale); finite
  TextureSlot occlusion;        ///< linear: R is ambient occlusion (glTF occlusionTexture)
  float occlusion_strength = 1.0f;  ///< mix(1, occlusion, strength), in [0, 1]
  vec3 emission{0.0f};          ///< linear RGB emitted colour, added unlit, each in [0, kMaxColorComponent];
                                ///< default black (and black for constant, whose emission is base_color)
  float opacity = 1.0f;         ///< coverage in [0, 1] from <transparent> x <transparency> per the
                                ///< opaque mode (1 = opaque); multiplies texture alpha; default 1
  AlphaMode alpha_mode = AlphaMode::opaque;  ///< default opaque; see docs/collada.md for the rules
  float alpha_cutoff = 0.5f;    ///< mask: alpha below this is discarded; in [0, 1], default 0.5
  bool double_sided = false;    ///< drawn from both sides (no back-face culling, back faces lit with the flipped normal)
  std::int32_t emission_image = -1;  ///< index into ModelAsset::images: emission x this texture (sRGB); -1 = none
};

/// A material's shading as a draw carries it to the GPU (gpu::DrawItem, SkinnedMesh):
/// the metallic-roughness parameters of MaterialData (docs/rendering.md has the BRDF),
/// less its names, images and base colour (those travel on their own).
/// Plain values, copied per draw without allocating.
struct Shading {
  vec3 f0{0.04f};           ///< dielectric reflectance at normal incidence (metals use the base colour)
  float metallic = 0.0f;    ///< in [0, 1]: 0 dielectric, 1 metal
  float roughness = 1.0f;   ///< perceptual roughness in [0, 1] (GGX alpha = roughness^2)
  vec3 emission{0.0f};      ///< linear RGB, added unlit
  float alpha_cutoff = 0.5f;  ///< mask: alpha below it is discarded
  AlphaMode alpha_mode = AlphaMode::opaque;
  bool unlit = false;       ///< ShadingModel::constant: the albedo is drawn without lighting
  bool double_sided = false;  ///< MaterialData::double_sided: the scene pass does not cull its back faces
  bool operator==(const Shading&) const = default;
};

/// The Shading of `m` (its metallic, roughness and f0, emission, alpha mode and cutoff, sidedness;
/// the constant model is unlit).
inline Shading shadingOf(const MaterialData& m) {
  Shading s;
  s.f0 = m.f0;
  s.metallic = m.metallic;
  s.roughness = m.roughness;
  s.emission = m.emission;
  s.alpha_cutoff = m.alpha_cutoff;
  s.alpha_mode = m.alpha_mode;
  s.unlit = m.model == ShadingModel::constant;
  s.double_sided = m.double_sided;
  return s;
}

/// The five textures of a material, in the order the shaders number them (MaterialMaps::uv,
/// lit.frag's set 1 bindings).
enum class MaterialSlot : std::uint8_t { base_color, metallic_roughness, normal, occlusion, emission };
inline constexpr std::size_t kMaterialSlots = 5;

/// A material's textures as a draw carries them (gpu::DrawItem, SkinnedMesh) beyond the base
/// colour and emission handles (which travel on their own): the metallic-roughness, normal and
/// occlusion textures (each uploaded linear, gpu::Gpu::createTexture with TextureEncoding::linear),
/// the normal scale and occlusion strength, and the coordinates each of the five slots reads.
/// Plain values, copied per draw without allocating.
struct MaterialMaps {
  TextureHandle metallic_roughness{};  ///< none: the factors alone; else G x roughness, B x metallic
  TextureHandle normal{};              ///< none: the interpolated normal; else tangent space, x/y scaled by normal_scale
  TextureHandle occlusion{};           ///< none: 1; else mix(1, R, occlusion_strength), on indirect light only
  float normal_scale = 1.0f;
  float occlusion_strength = 1.0f;
  std::array<TextureMapping, kMaterialSlots> uv{};  ///< per MaterialSlot: UV set and KHR_texture_transform
  TextureMapping& at(MaterialSlot s) { return uv[static_cast<std::size_t>(s)]; }
  bool operator==(const MaterialMaps&) const = default;
};

/// Lower-case name of a shading model / alpha mode ("blinn", "mask"), for inspect and messages.
const char* shadingModelName(ShadingModel model);
const char* alphaModeName(AlphaMode mode);

/// Everything an importer read from one file.
struct ModelAsset {
  std::string format;            ///< importer name, e.g. "collada"
  std::filesystem::path path;    ///< the file
  std::string up_axis = "Y_UP";  ///< as the document declares it (Y_UP when absent)
  float unit_meter = 1.0f;       ///< as the document declares it
  std::vector<MeshData> meshes;
  SkeletonData skeleton;
  std::vector<ClipData> clips;
  std::vector<MaterialData> materials;
  std::vector<ImageData> images;
  std::vector<MorphChannel> morph_channels;  ///< every morph weight of the model (MorphTarget::channel)
  std::vector<std::string> warnings;  ///< human-readable, one line each

  /// Checks the invariants above (sizes, index ranges, parent order, finite
  /// numbers). Importers call it before returning; returns the first violation.
  Status validate() const;
};

}  // namespace ossa
