#pragma once
// Internal pieces of the glTF importer, shared by its modules. Nothing here is
// public: the plugin's only public surface is gltf_importer.hpp.
//
// Every function takes the per-import Doc explicitly; the importer keeps no
// state between imports. Helpers report bad input by throwing Fail (an Error
// with a JSON pointer); import() catches it at its boundary, so nothing ever
// leaves the plugin as an exception.
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "ossa/assets/importer.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/assets/skin_influences.hpp"
#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"
#include "json_value.hpp"

namespace ossa::gltf {

using json = JsonValue;

/// An import error on its way to import()'s boundary.
struct Fail {
  Error error;
};

/// A JSON pointer, built as the walker descends: Ptr{} / "meshes" / 0 / "primitives".
/// One is made for nearly every member read, so it lives inline, not on the heap.
/// Its keys are the importer's own names and the indices at most 20 digits, so real
/// pointers stay far below the capacity; one that would not fit ends in "...".
class Ptr {
 public:
  Ptr() = default;
  Ptr operator/(std::string_view key) const { return Ptr(*this, key); }
  Ptr operator/(std::size_t index) const {
    char digits[24];
    const auto [end, ec] = std::to_chars(digits, digits + sizeof digits, index);
    return Ptr(*this, std::string_view(digits, static_cast<std::size_t>(end - digits)));
  }
  std::string_view view() const { return {text_, len_}; }
  std::string str() const { return std::string(view()); }

 private:
  static constexpr std::size_t kCapacity = 240;
  Ptr(const Ptr& parent, std::string_view key) : len_(parent.len_), full_(parent.full_) {
    std::memcpy(text_, parent.text_, len_);
    if (full_) return;
    if (len_ + 1 + key.size() + 3 > kCapacity) {  // room for "..." is always kept
      std::memcpy(text_ + len_, "...", 3);
      len_ += 3;
      full_ = true;
      return;
    }
    text_[len_++] = '/';
    std::memcpy(text_ + len_, key.data(), key.size());
    len_ += static_cast<std::uint16_t>(key.size());
  }
  std::uint16_t len_ = 0;
  bool full_ = false;  ///< truncated: nothing more is appended
  char text_[kCapacity];
};

/// One buffer: at least byteLength bytes, held in `storage` (a file, a data URI)
/// or in Doc::file_bytes (the .glb BIN chunk, not copied).
struct Buffer {
  std::unique_ptr<std::uint8_t[]> storage;  ///< new[]: a buffer file is read into it without being zero-filled first
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::uint64_t byte_length = 0;
};

/// Per-import state.
struct Doc {
  std::filesystem::path file;
  const ImportOptions* options = nullptr;
  Deadline deadline;
  JsonDocument tree;  ///< the parsed JSON (strings point into file_bytes)
  JsonValue root;     ///< tree.root(), an object
  std::unique_ptr<char[]> file_bytes;  ///< the whole file
  std::size_t file_size = 0;
  std::string_view glb_bin;            ///< the .glb BIN chunk, inside file_bytes
  bool has_glb_bin = false;
  std::vector<Buffer> buffers;
  ModelAsset* asset = nullptr;
  std::vector<std::int32_t> node_to_skeleton;  ///< glTF node -> SkeletonData index
  std::vector<std::vector<std::int32_t>> node_morph_channels;  ///< glTF node -> its morph channels
  std::uint64_t vertices = 0, triangles = 0, keys = 0;  ///< running totals, for the limits
  std::unordered_map<std::size_t, SharedArray<float>> key_times;  ///< animation input accessor -> its checked times
  /// Animation samplers decoded so far, by (input, output, interpolation, components per key):
  /// channels and animations that name the same accessors share one track's keys.
  using SamplerKey = std::tuple<std::size_t, std::size_t, std::string, int>;
  std::map<SamplerKey, Track<vec3>> vector_tracks;          ///< translation and scale
  std::map<SamplerKey, Track<quat>> rotation_tracks;        ///< normalised, on one hemisphere
  std::map<SamplerKey, std::vector<Track<float>>> weight_tracks;  ///< one per morph weight of the node

  void warn(std::string message) { asset->warnings.push_back(std::move(message)); }
  std::filesystem::path dir() const { return file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path(); }
};

/// Throws Fail at `where` with `message`.
[[noreturn]] void fail(const Doc& doc, const Ptr& where, std::string message, Errc code = Errc::invalid_data);
/// Throws the import-time error when the deadline has passed.
void checkDeadline(const Doc& doc);
/// Throws the limit error when `count` passes `limit` (0: no limit).
void checkLimit(const Doc& doc, std::string_view what, std::uint64_t count, std::string_view name, std::uint64_t limit);

// ---- JSON access (json_access.cpp): typed reads that fail with the pointer ----
/// The top-level array `key` ("meshes"), or an empty array when absent.
const json& topArray(const Doc& doc, const char* key);
/// obj[key] when present, else nullptr; fails when obj is not an object.
const json* member(const Doc& doc, const json& obj, const Ptr& at, const char* key);
/// An index member in [0, count): fails when missing (required), not an integer or out of range.
std::int64_t indexOf(const Doc& doc, const json& obj, const Ptr& at, const char* key, std::size_t count,
                     std::string_view what, bool required = true);
/// A non-negative integer member, or `def` when absent.
std::uint64_t uintOf(const Doc& doc, const json& obj, const Ptr& at, const char* key, std::uint64_t def);
/// A finite number member, or `def` when absent.
double numberOf(const Doc& doc, const json& obj, const Ptr& at, const char* key, double def);
/// A string member, or `def` when absent.
std::string stringOf(const Doc& doc, const json& obj, const Ptr& at, const char* key, std::string def = {});
/// A boolean member, or `def` when absent.
bool boolOf(const Doc& doc, const json& obj, const Ptr& at, const char* key, bool def);
/// A fixed-size array of finite numbers, or `def` when absent.
std::vector<double> numbersOf(const Doc& doc, const json& obj, const Ptr& at, const char* key,
                              std::vector<double> def, std::size_t size);

// ---- document.cpp: the file, .glb chunks, JSON, version, extensions, buffers ----
/// Reads the file into doc.root (and doc.glb_bin), checks asset.version and the extensions.
void readDocument(Doc& doc);
/// Loads every buffers[] entry (data URI, file beside the model, or the GLB chunk).
void loadBuffers(Doc& doc);
/// Decodes base64 (the payload of a data URI); fails on a bad character.
std::vector<std::uint8_t> decodeBase64(const Doc& doc, const Ptr& at, std::string_view text);
/// A URI resolved against the model's folder; `refused` (with `why`) when it is
/// absolute or leaves the folder and options.allow_outside_paths is off.
struct ResolvedUri {
  std::filesystem::path path;
  bool refused = false;
  std::string why;
};
ResolvedUri resolveUri(const Doc& doc, const std::string& uri);
/// True when `uri` is a data: URI; then `mime` and `payload` are set (base64 only).
bool splitDataUri(std::string_view uri, std::string& mime, std::string_view& payload, bool& base64);

// ---- accessors.cpp: bufferViews and accessors, bounds checked before reads ----
/// An accessor read as floats (normalized integers mapped per the spec), `components` per element.
struct FloatData {
  std::vector<float> values;
  std::size_t count = 0;
  int components = 0;
};
/// Reads accessor `index`, referenced from `at`. `types` lists the accepted
/// types ("VEC3"); `allow_int` permits non-float component types.
FloatData readFloats(const Doc& doc, std::size_t index, const Ptr& at, std::initializer_list<std::string_view> types,
                     bool allow_int = true);
/// Reads a VEC2 or VEC3 accessor (`type`) straight into vectors: a float accessor
/// without a sparse part is copied as it is (vec2 and vec3 are instantiated).
template <class V>
std::vector<V> readVectors(const Doc& doc, std::size_t index, const Ptr& at, std::string_view type);
/// Reads an unsigned-integer accessor (indices, joints), `components` per element.
struct UintData {
  std::vector<std::uint32_t> values;
  std::size_t count = 0;
  int components = 0;
};
UintData readUints(const Doc& doc, std::size_t index, const Ptr& at, std::initializer_list<std::string_view> types);
/// The `count` of accessor `index`, its layout and bounds checked against its bufferView first.
std::size_t accessorCount(const Doc& doc, std::size_t index, const Ptr& at);

// ---- scene.cpp / skins.cpp ----
/// Fills asset.skeleton with every node, parent before child; fails on cycles
/// and on a node with two parents.
void readNodes(Doc& doc);
/// The nodes of the scene that is shown (scene, else scenes[0], else every root), with a mesh.
std::vector<std::size_t> sceneMeshNodes(const Doc& doc);
/// Builds the SkinData of skin `index` (joints, inverse binds) and marks its joints.
SkinData readSkin(Doc& doc, std::size_t index, const Ptr& at);

// ---- meshes.cpp / morph.cpp ----
/// One MeshData per primitive of every mesh instance of the scene.
void readMeshes(Doc& doc);
/// Reads the morph targets of a primitive into `mesh` (channels already made).
void readMorphTargets(const Doc& doc, const json& prim, const Ptr& at, const std::vector<std::int32_t>& channels,
                      MeshData& mesh);

// ---- animation.cpp ----
/// One ClipData per animations[] entry.
void readAnimations(Doc& doc);

// ---- materials.cpp / images.cpp ----
/// Fills asset.images (decoded through Ossa's codecs) and asset.materials.
void readMaterials(Doc& doc);
void readImages(Doc& doc);

// ---- spec_gloss.cpp: KHR_materials_pbrSpecularGlossiness onto metallic-roughness ----
struct MetalRough {
  vec3 base{1.0f};  ///< linear base colour
  float metallic = 0.0f, roughness = 1.0f;
};
/// The extension's conversion of one (linear) diffuse, specular and glossiness.
MetalRough specularGlossinessToMetalRough(const vec3& diffuse, const vec3& specular, float glossiness);
struct SpecGlossFactors {
  vec4 diffuse{1.0f};
  vec3 specular{1.0f};
  float glossiness = 1.0f;
};
/// Converts texel by texel: two new images (base colour, sRGB, with the diffuse alpha;
/// metallic-roughness) into `m`, whose factors become 1. False, `m` untouched, when the
/// specular-glossiness image is not decoded, the diffuse texture is not decoded, of
/// another size or read through other coordinates, or the new images would pass
/// max_texture_memory.
bool bakeSpecularGlossiness(Doc& doc, const SpecGlossFactors& f, const TextureSlot& diffuse, const TextureSlot& sg, MaterialData& m);

// ---- mesh_build.cpp: the one place that uses the shared mesh-building layer ----
/// A primitive's JOINTS_n and WEIGHTS_n accessors, as read (4 values per file vertex each).
struct InfluenceData {
  std::vector<UintData> joints;
  std::vector<FloatData> weights;
};
/// Packs them into the 4-slot format (packSkinSets); warns once per mesh.
/// (vertex v takes the file vertex mesh.source_index[v]; mesh.source_positions file vertices).
void packInfluences(Doc& doc, MeshData& mesh, const InfluenceData& raw);
/// Flat normals for a primitive without them, as the glTF specification asks:
/// every triangle corner becomes its own vertex (source_index keeps the file vertex).
void flatNormals(MeshData& mesh);
/// Tangents for a primitive (at `at`) whose material has a normal map and that has
/// none: generated from the map's UV set (generateTangents); warned when the set is missing.
void normalMapTangents(Doc& doc, const Ptr& at, MeshData& mesh);

}  // namespace ossa::gltf
