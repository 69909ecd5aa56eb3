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
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"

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

/// One indexed triangle mesh (one geometry x material group).
struct MeshData {
  std::string name;                      ///< geometry name/id, with the material group when split
  std::int32_t material = -1;            ///< index into ModelAsset::materials, -1 = default material
  std::vector<vec3> positions;           ///< bind-pose positions, mesh space (before bind_shape)
  std::vector<vec3> normals;             ///< unit normals, same size as positions
  std::vector<vec2> uvs;                 ///< empty or same size as positions; v down (Vulkan)
  std::vector<u16vec4> joints;           ///< skin joint indices (into SkinData::joints), same size
  std::vector<vec4> weights;             ///< sum to 1; unused slots have weight 0 and joint 0
  std::vector<std::uint32_t> indices;    ///< triangle list, counter-clockwise front faces
  std::vector<std::uint32_t> source_index;  ///< per vertex: index into the file's POSITION source
  std::uint32_t source_positions = 0;    ///< how many positions the file's POSITION source has
  int max_influences = 0;                ///< the largest number of non-zero weights of a vertex (after the 4-limit)
  SkinData skin;                         ///< always present; rigid for static meshes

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
template <class T>
struct Track {
  std::vector<float> times;
  std::vector<T> values;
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

/// A named animation over [start, end] seconds of document time.
struct ClipData {
  std::string name;
  float start = 0.0f;
  float end = 0.0f;
  std::vector<JointTrack> tracks;
  float duration() const { return end - start; }
};

/// Decoded RGBA8 pixels (or nothing when the file was missing / refused).
struct ImageData {
  std::string name;                 ///< image id in the file
  std::string uri;                  ///< as written in the file
  std::filesystem::path resolved;   ///< the file that was (or would be) read
  bool found = false;               ///< decoded successfully
  int width = 0, height = 0;        ///< pixels; 0 when not found
  std::vector<std::uint8_t> rgba;   ///< width * height * 4 bytes, row 0 at the top
};

/// A surface: base colour times an optional texture.
struct MaterialData {
  std::string name;
  vec4 base_color{1.0f};        ///< linear RGBA
  std::int32_t image = -1;      ///< index into ModelAsset::images, -1 = none
  std::string texture;          ///< the texture's image name or file, for inspect
};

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
  std::vector<std::string> warnings;  ///< human-readable, one line each

  /// Checks the invariants above (sizes, index ranges, parent order, finite
  /// numbers). Importers call it before returning; returns the first violation.
  Status validate() const;
};

}  // namespace ossa
