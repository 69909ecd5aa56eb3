#pragma once
// Internal pieces of the COLLADA importer, shared by its modules. Nothing here
// is public: the plugin's only public surface is collada_importer.hpp.
//
// Every function takes the per-import Doc explicitly; the importer keeps no
// state between imports.
#include <pugixml.hpp>

#include <cstdint>
#include <cstring>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <span>
#include <thread>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "ossa/assets/importer.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/assets/skin_influences.hpp"
#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"
#include "parse_numbers.hpp"

namespace ossa::collada {

/// True when the NUL-terminated `s` equals `lit` (inline: with a literal the
/// compiler unrolls it, where pugixml's lookups call strcmp per candidate).
inline bool nameIs(const char* s, std::string_view lit) {
  for (std::size_t i = 0; i < lit.size(); ++i)
    if (s[i] != lit[i]) return false;  // also stops at the end of a shorter s
  return s[lit.size()] == '\0';
}
/// The attribute `name` of `node`, or an empty attribute.
inline pugi::xml_attribute attr(pugi::xml_node node, std::string_view name) {
  for (pugi::xml_attribute a = node.first_attribute(); a; a = a.next_attribute())
    if (nameIs(a.name(), name)) return a;
  return {};
}
/// The value of attribute `name` of `node` ("" when absent).
inline const char* attrValue(pugi::xml_node node, std::string_view name) { return attr(node, name).value(); }
/// The first child element named `name`, or an empty node.
inline pugi::xml_node childNamed(pugi::xml_node node, std::string_view name) {
  for (pugi::xml_node c = node.first_child(); c; c = c.next_sibling())
    if (nameIs(c.name(), name)) return c;
  return {};
}
/// The next sibling named `name`, or an empty node.
inline pugi::xml_node nextNamed(pugi::xml_node node, std::string_view name) {
  for (pugi::xml_node c = node.next_sibling(); c; c = c.next_sibling())
    if (nameIs(c.name(), name)) return c;
  return {};
}
/// Children named `name`: for (pugi::xml_node c : childrenNamed(node, "input")).
class ChildrenNamed {
public:
  class iterator {
  public:
    iterator(pugi::xml_node n, std::string_view name) : n_(n), name_(name) {}
    pugi::xml_node operator*() const { return n_; }
    iterator& operator++() {
      n_ = nextNamed(n_, name_);
      return *this;
    }
    bool operator!=(const iterator& o) const { return n_ != o.n_; }

  private:
    pugi::xml_node n_;
    std::string_view name_;
  };
  ChildrenNamed(pugi::xml_node parent, std::string_view name) : first_(childNamed(parent, name)), name_(name) {}
  iterator begin() const { return {first_, name_}; }
  iterator end() const { return {pugi::xml_node(), name_}; }

private:
  pugi::xml_node first_;
  std::string_view name_;
};
inline ChildrenNamed childrenNamed(pugi::xml_node parent, std::string_view name) { return {parent, name}; }

/// The first NaN or infinite value of a data array: where it is written, and its text.
struct NonFinite {
  const char* at = nullptr;  ///< nullptr: every value is finite
  std::string text;          ///< quoted, for messages
};

/// A <source>: a float_array or a Name_array/IDREF_array read through its accessor.
struct Source {
  pugi::xml_node node;                 ///< the <source> element
  pugi::xml_node array;                ///< its data array (its own, or the one its accessor names)
  NonFinite nonfinite;                 ///< the array's first NaN or infinite value, if any
  std::span<const float> floats;            ///< float_array values (whole array; in Doc::float_store)
  std::span<const std::string_view> names;  ///< Name_array / IDREF_array values (in Doc::name_store)
  std::size_t count = 0;               ///< accessor count (elements)
  std::size_t stride = 1;              ///< accessor stride
  std::size_t offset = 0;              ///< accessor offset
  std::size_t length = 0;               ///< values in the whole array
  std::size_t params = 0;               ///< <param> children of the accessor
  bool is_names = false;

  /// True when every element has `width` readable values.
  bool fits(std::size_t width) const {
    return count == 0 || (width <= stride && offset + (count - 1) * stride + width <= length);
  }

  float at(std::size_t i, std::size_t k) const { return floats[offset + i * stride + k]; }
  std::string_view name(std::size_t i) const { return names[offset + i * stride]; }
};

/// A file's bytes, owned; allocated without zero-filling (the read fills it),
/// followed by kPadding zero bytes, so that number parsing may read whole
/// 8-byte words up to the end of the file. Large buffers are mapped in
/// transparent huge pages where the kernel offers them (one page fault per
/// 2 MiB instead of per 4 KiB: page faults were a third of a large import).
class FileBuffer {
public:
  static constexpr std::size_t kPadding = 8;
  FileBuffer() = default;
  FileBuffer(const FileBuffer&) = delete;
  FileBuffer& operator=(const FileBuffer&) = delete;
  ~FileBuffer() { release(); }
  void allocate(std::size_t size);
  char* data() { return bytes_; }
  const char* data() const { return bytes_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  /// True when p lies in the bytes or their padding.
  bool holds(const char* p) const { return bytes_ && p >= bytes_ && p <= bytes_ + size_ + kPadding; }
  /// Hands the whole pages inside [begin, end) back to the kernel once nothing will
  /// read them again (a parsed number text); they read as zeros afterwards. Only a
  /// mapped buffer (2 MiB or more) does so; otherwise, and for short ranges, nothing.
  void discard(const char* begin, const char* end);

private:
  void release();
  char* bytes_ = nullptr;
  std::size_t size_ = 0;
  std::size_t mapped_ = 0;  ///< bytes mapped with mmap (0: new[])
};

/// Parsed floats: room allocated once and never zero-filled (the parse writes
/// every value it keeps), so pages past the values are never touched.
class FloatArray {
public:
  void allocate(std::size_t capacity) {
    values_.reset(new float[capacity]);
    size_ = 0;
  }
  float* data() { return values_.get(); }
  const float* data() const { return values_.get(); }
  std::size_t size() const { return size_; }
  /// At most the capacity given to allocate().
  void resize(std::size_t n) { size_ = n; }
  operator std::span<const float>() const { return {values_.get(), size_}; }

private:
  std::unique_ptr<float[]> values_;
  std::size_t size_ = 0;
};

/// The morph weights read so far (morph.cpp): each instanced <morph>
/// controller's channels, and the ids animations may target them by.
struct MorphRegistry {
  struct Ids {
    std::string_view id;        ///< the controller, its MORPH_WEIGHT <source> or its float_array
    std::int32_t first = 0;     ///< first ModelAsset::morph_channels entry
    std::int32_t count = 0;     ///< targets of the morph
  };
  std::vector<Ids> ids;
  std::unordered_map<const void*, std::int32_t> first_channel;  ///< <controller> -> first channel
};

struct DocSet;

/// One document's state: the owned, in-place parsed buffer, id index, conversion.
/// An import reads the model's Doc and one for each external document its
/// references reach (DocSet); warnings of them all go to the model's.
struct Doc {
  std::filesystem::path file;
  Doc* model = nullptr;                ///< the model's document (nullptr: this is it)
  DocSet* set = nullptr;               ///< the import's documents (nullptr: no external references)
  /// How references reached this document: canonical paths, the model first, this one last.
  std::vector<std::filesystem::path> chain;
  Doc& top() { return model ? *model : *this; }
  const Doc& top() const { return model ? *model : *this; }
  /// The error for NaN or infinite positions when faces were dropped for them
  /// (the import fails with it when nothing drawable is left); on the model's Doc.
  std::optional<Error> nonfinite_faces;
  FileBuffer buffer;                   ///< the file's bytes, parsed in place by pugixml
  /// Offsets of '\n' in the file, for line numbers in messages. Indexed on
  /// the first use (an error), from the file: pugixml rewrites the buffer in place.
  mutable std::vector<std::size_t> newlines;
  mutable bool newlines_indexed = false;
  bool converted = false;              ///< UTF-16: pugixml parsed a UTF-8 copy (messages carry no line)
  pugi::xml_document xml;
  pugi::xml_node root;                 ///< <COLLADA>
  const ImportOptions* options = nullptr;
  Deadline deadline;                   ///< options->limits.import_seconds from the start of the import
  /// Threads for one large number text (ImportOptions::parse_threads, resolved).
  unsigned threads = 1;
  std::vector<std::string> warnings;
  /// Every element with an id (the first one wins), in document order, and an
  /// open-addressing index into it (power-of-two size, kept at most half full).
  std::vector<std::pair<std::string_view, pugi::xml_node>> ids;
  std::vector<std::uint32_t> id_slots;
  /// Builds id_slots from ids.
  void indexIds();
  /// The values of the data arrays Sources view (stable addresses).
  std::deque<FloatArray> float_store;
  std::deque<std::vector<std::string_view>> name_store;
  /// The last few short data arrays parsed, by their text: exporters repeat
  /// the same array over and over (3ds Max and Maya write every animation
  /// channel's key times and interpolations again), and comparing text is far
  /// cheaper than parsing it. A repeat views the first one's values.
  struct ParsedArray {
    std::string_view text;
    bool is_names = false;
    std::span<const float> floats;
    std::span<const std::string_view> names;
    std::size_t size() const { return is_names ? names.size() : floats.size(); }
  };
  static constexpr std::size_t kArrayCacheBytes = 4096;  ///< longer texts are not kept
  static constexpr std::size_t kArrayCacheEntries = 8;
  std::vector<ParsedArray> array_cache;                  ///< round robin
  std::size_t array_cache_next = 0;
  /// A recent array of this kind with this text and `count` values (any when
  /// count < 0), or nullptr.
  const ParsedArray* findArray(std::string_view text, bool is_names, std::int64_t count) const;
  /// Remembers a parsed array (short, non-empty ones only).
  void rememberArray(const ParsedArray& array);
  /// Long float arrays whose text went back to the kernel once parsed (FileBuffer::discard),
  /// by element: another <source> whose accessor names one views these values.
  struct DiscardedArray {
    std::span<const float> floats;
    NonFinite nonfinite;
  };
  std::unordered_map<const void*, DiscardedArray> discarded_arrays;
  /// Sources read so far: source_of_id[i] is the Source of element ids[i]
  /// (sized on first use); the Sources live in source_store (stable addresses).
  std::vector<const Source*> source_of_id;
  std::deque<Source> source_store;
  /// 2-D position sources widened to 3-D (positionSource): the source -> its widened copy.
  std::unordered_map<const Source*, const Source*> widened;
  MorphRegistry morphs;                ///< morph weights of the instanced controllers (morph.cpp)

  // Coordinate conversion: engine = A * file, A = unit * C (C a rotation).
  mat3 C{1.0f};
  float unit = 1.0f;
  mat4 A{1.0f};
  mat4 A_inv{1.0f};

  /// Fills `newlines` (once).
  void indexNewlines() const;
  /// 1-based line of a byte offset into the buffer.
  int lineOfOffset(std::ptrdiff_t offset) const;
  /// 1-based line of an element (0 when unknown).
  int line(pugi::xml_node node) const;
  /// 1-based line of a pointer into the buffer (e.g. inside an element's text).
  int lineOfPointer(const char* p) const;
  /// An error at `node` with file, line and element path.
  Error error(pugi::xml_node node, Errc code, std::string message) const;
  /// Same, but with the line of `p` (a pointer into the text of `node`).
  Error errorAt(pugi::xml_node node, const char* p, Errc code, std::string message) const;
  void warn(std::string message);
  /// How far bytes may be read from `p` (a pointer into an element's text that
  /// ends at `end`): past the text to the buffer's padding, when p is in the buffer.
  const char* readableEnd(const char* p, const char* end) const;
  /// Element with this id ("#x" or "x"), or an empty node.
  pugi::xml_node byId(std::string_view ref) const;
  /// The data array (float_array, Name_array, ...) with this id, or an empty node:
  /// arrays are not in `ids`; they are indexed by a walk on the first call.
  pugi::xml_node arrayById(std::string_view ref);
  std::unordered_map<std::string_view, pugi::xml_node> array_ids;
  bool array_ids_indexed = false;
  /// Index into `ids` of the element with this id ("#x" or "x"), or kNoId.
  std::uint32_t idIndex(std::string_view ref) const;
  static constexpr std::uint32_t kNoId = UINT32_MAX;
  /// Element referenced by `attr` of `node` ("#id", or "file.dae#id" in an external
  /// document: resolveUrl), or a not_found/invalid_data error.
  Result<pugi::xml_node> ref(pugi::xml_node node, const char* attr);

  vec3 position(const vec3& p) const { return vec3(A * vec4(p, 1.0f)); }
  vec3 direction(const vec3& n) const { return C * n; }
  mat4 matrix(const mat4& m) const { return A * m * A_inv; }
};

/// An element's text: its first PCDATA/CDATA (embedded in the element by parse_embed_pcdata).
inline const char* textOf(pugi::xml_node node) { return node.child_value(); }

/// Fills doc.ids with every element that has an id (data arrays excepted:
/// a <source> reads its own array) and builds the index (Doc::indexIds).
void indexDocumentIds(Doc& doc);

/// The documents of one import: the model and each external document that its
/// references reach, read and parsed once each (keyed by canonical path), within a
/// depth and a total-size budget (documents.cpp).
struct DocSet {
  static constexpr std::size_t kMaxDepth = 32;  ///< documents in one chain of references, the model included
  Doc* model = nullptr;                          ///< the model's document (addModel)
  std::vector<std::unique_ptr<Doc>> external;
  std::unordered_map<std::string, Doc*> by_path;      ///< canonical path -> document
  std::unordered_map<const void*, Doc*> by_tree;      ///< pugixml document node -> its Doc
  std::uint64_t bytes = 0;                            ///< sizes of the documents read so far
  /// Registers the model's (loaded) document.
  void addModel(Doc& doc);
};

/// The document that holds `node`: `doc` itself, or an external document of its set.
Doc& docOf(Doc& doc, pugi::xml_node node);
/// The element a URL names: "#id" in `doc`, or "file.dae#id" (relative to doc's
/// folder, inside the model's) in an external document, read on first use. `where`
/// is the referring element, for errors.
Result<pugi::xml_node> resolveUrl(Doc& doc, pugi::xml_node where, std::string_view url);
/// "a.dae -> b.dae -> c.dae": a chain of documents, for messages.
std::string chainText(const std::vector<std::filesystem::path>& chain);
/// Up axis and unit of a document's <asset> into its conversion (Doc::C, unit, A);
/// returns the up axis ("Y_UP" when unknown or absent).
std::string readConversion(Doc& doc);

/// A file reference resolved by the model-folder rule (images.cpp): `path` (empty:
/// none), or `refused` with the reason; a refused one may still name the file of
/// the same name beside the document.
struct ResolvedUri {
  std::filesystem::path path;
  bool refused = false;
  std::string why;  ///< "is absolute", "leaves the model's folder", ...
};
/// A URI of `doc` (file://, percent escapes, backslashes, case-insensitive
/// fallback) relative to doc's folder; refused outside the model's folder
/// (symbolic links resolved) unless ImportOptions::allow_outside_paths.
ResolvedUri resolveUri(const Doc& doc, const std::string& uri);

/// "library_controllers/controller[@id='x']/skin/vertex_weights" for an element.
std::string elementPath(pugi::xml_node node);

/// Reads and parses the file into `doc` (file, options must be set).
Status loadDocument(Doc& doc);

// ---- numbers -------------------------------------------------------------
/// Parses the whitespace-separated floats of node's text. `expected` (or -1)
/// is the count the file declares; a different number of values is an error.
Status parseFloats(Doc& doc, pugi::xml_node node, std::int64_t expected, std::vector<float>& out);
/// Same into a FloatArray (a data array's values; large texts on Doc::threads threads).
Status parseFloats(Doc& doc, pugi::xml_node node, std::int64_t expected, FloatArray& out);
/// A data array's floats. NaN and infinities are valid xs:float forms: they are
/// kept and the first one noted in `nonfinite` (users that cannot take them refuse
/// it with nonfiniteError). More values than `count`: the first `count` are read,
/// with a warning; fewer: an error.
Status parseArrayFloats(Doc& doc, pugi::xml_node node, std::int64_t count, FloatArray& out, NonFinite& nonfinite);
/// "NaN or infinite number 'x'" at the line of the value.
Error nonfiniteError(const Doc& doc, pugi::xml_node node, const NonFinite& nf);
/// Same for integers (may be negative).
Status parseInts(Doc& doc, pugi::xml_node node, std::int64_t expected, std::vector<std::int64_t>& out);
/// Streams the whitespace-separated integers of an element's text (a <p> of
/// millions of indices) without materialising them: malformed numbers are
/// errors with the line of the number. A large text's second half is parsed
/// ahead on a helper thread (Doc::threads > 1) while the first streams.
class IntReader {
public:
  IntReader(const Doc& doc, pugi::xml_node node);
  ~IntReader();
  IntReader(const IntReader&) = delete;
  IntReader& operator=(const IntReader&) = delete;
  /// Reads up to `n` integers into `out`; `got` < n only at the end of the text.
  Status read(std::int64_t* out, std::size_t n, std::size_t& got);
  /// Integers read so far.
  std::size_t consumed() const { return consumed_; }
  /// At most this many integers are left (each takes a digit and a separator).
  std::size_t maxRemaining() const { return static_cast<std::size_t>(end_ - p_) / 2 + 1; }
  /// Integers read so far plus those left (reads the rest; for error messages).
  Result<std::size_t> total();

private:
  const Doc* doc_;
  pugi::xml_node node_;
  const char* p_;
  const char* end_;
  const char* limit_;  ///< readable end (Doc::readableEnd)
  std::size_t consumed_ = 0;
  // Parse-ahead of [mid_, end_) (nullptr mid_: none).
  void startAhead();
  Status readAhead(std::int64_t* out, std::size_t n, std::size_t& got);
  const char* mid_ = nullptr;
  FileBuffer ahead_;
  numbers::Scan ahead_scan_;
  std::size_t ahead_used_ = 0;
  std::thread ahead_thread_;
};

/// Names (Name_array / IDREF_array), views into the buffer. More names than
/// `expected`: the first `expected` are kept, with a warning; fewer: an error.
Status parseNames(Doc& doc, pugi::xml_node node, std::int64_t expected, std::vector<std::string_view>& out);
/// A non-negative integer attribute; `fallback` when absent. Absurd values are errors.
Result<std::int64_t> countAttr(Doc& doc, pugi::xml_node node, std::string_view attr, std::int64_t fallback, std::int64_t max);
/// Same for an attribute already found (`a` may be empty: `fallback`); `name` is for messages.
Result<std::int64_t> countValue(Doc& doc, pugi::xml_node node, pugi::xml_attribute a, std::string_view name, std::int64_t fallback,
                                std::int64_t max);
/// A 4x4 matrix from 16 row-major numbers (COLLADA order) into glm's column-major.
mat4 rowMajor(const float* v);
/// Parses a float attribute-like string allowing a decimal comma ("0,01").
bool parseLooseFloat(std::string_view s, float& out);

/// The <source> at "#id" (with accessor), cached; needs `min_stride` components.
/// A source holding NaN or infinite values is an error unless `allow_nonfinite`
/// (the caller then drops or zeroes them: Source::nonfinite).
Result<const Source*> getSource(Doc& doc, pugi::xml_node referrer, std::string_view url, std::size_t min_stride,
                                bool allow_nonfinite = false);

/// The POSITION source an <input> names: 3 values per position, or 2-D ones (stride 2:
/// X, Y) widened with Z = 0 and a warning. NaN or infinite values are kept (Source::nonfinite).
Result<const Source*> positionSource(Doc& doc, pugi::xml_node input);

/// An error unless every element of `src` has `width` values inside its array.
Status requireWidth(const Doc& doc, const Source* src, std::size_t width);

/// Child named `name` of `node` or an error at `node`.
Result<pugi::xml_node> requireChild(const Doc& doc, pugi::xml_node node, const char* name);

// ---- geometry --------------------------------------------------------------
/// What an instance says about materials: symbol -> material element, TEXCOORD set.
struct MaterialBinding {
  struct Entry {
    std::string symbol;
    pugi::xml_node material;
    int texcoord_set = -1;  ///< -1: the first TEXCOORD
  };
  std::vector<Entry> entries;
  const Entry* find(std::string_view symbol) const;
};
MaterialBinding readBinding(Doc& doc, pugi::xml_node instance);

/// One material group of a geometry.
struct GeometryPart {
  MeshData mesh;        ///< positions/normals in engine space, joints/weights unset
  std::string symbol;   ///< the primitive's material symbol
};
/// Builds the meshes of a <geometry>.
Result<std::vector<GeometryPart>> buildGeometry(Doc& doc, pugi::xml_node geometry, const MaterialBinding& binding);

// Smooth normals and triangulation: ossa/assets/mesh_builder.hpp (the shared mesh-building layer).

// ---- skin ------------------------------------------------------------------
struct SkinInfo {
  pugi::xml_node controller;
  pugi::xml_node skin;
  pugi::xml_node geometry;
  mat4 bind_shape{1.0f};                  ///< file space
  std::vector<std::string_view> joint_names;
  bool idrefs = false;                    ///< IDREF_array (ids) rather than Name_array
  std::vector<mat4> inverse_bind;         ///< file space
  /// Per position: (index into joint_names, weight) pairs as <vertex_weights> lists them
  /// (joint -1 = the bind shape); packed by the shared layer (ossa/assets/skin_influences.hpp).
  RawInfluences influences;
  pugi::xml_node morph;                   ///< the <controller> holding the <morph> under the skin (or alone), if any
};
/// Reads a <controller> (skin, possibly over a morph). A <morph> on its own
/// gives a SkinInfo with no `skin` (a rigid mesh with blend shapes).
Result<SkinInfo> readController(Doc& doc, pugi::xml_node controller);

// ---- morph -----------------------------------------------------------------
/// The base <geometry> under a chain of <morph> controllers starting at `controller`.
Result<pugi::xml_node> morphBase(Doc& doc, pugi::xml_node controller);
/// The <skin> controller a chain of <morph> controllers passes through (a morph
/// of a skinned mesh), or an empty node.
Result<pugi::xml_node> morphSkin(Doc& doc, pugi::xml_node controller);
/// Adds the targets of the morph chain at `controller` to `parts` (the base
/// geometry's meshes) as sparse deltas, registering its weights in
/// asset.morph_channels (once per controller).
Status applyMorph(Doc& doc, pugi::xml_node controller, const MaterialBinding& binding, std::vector<GeometryPart>& parts,
                  ModelAsset& asset);
/// The morph channel an animation target names ("Body-weights(0)",
/// "Body-morph/MORPH_WEIGHT(1)"), or -1 when it names none.
std::int32_t morphWeightChannel(const Doc& doc, std::string_view target);

// ---- scene -----------------------------------------------------------------
enum class OpKind : std::uint8_t { matrix, translate, rotate, scale, lookat, skew };
struct TransformOp {
  OpKind kind;
  std::string_view sid;
  float v[16];
  int size;
};
mat4 composeOps(const std::vector<TransformOp>& ops);

struct SceneNode {
  pugi::xml_node xml;
  std::int32_t parent = -1;
  std::string_view id, sid, name;
  std::vector<TransformOp> ops;
  mat4 local{1.0f};   ///< file space
  mat4 world{1.0f};   ///< file space
};
struct SceneInstance {
  pugi::xml_node xml;     ///< instance_geometry / instance_controller
  std::int32_t node;
};
struct Scene {
  std::vector<SceneNode> nodes;  ///< parent before child
  std::vector<SceneInstance> instances;
  std::unordered_multimap<std::string_view, std::int32_t> by_id;
};
Result<Scene> buildScene(Doc& doc);

// ---- animation -------------------------------------------------------------
Status readAnimations(Doc& doc, const Scene& scene, const SkeletonData& skeleton, ModelAsset& asset);

// ---- materials and images ----------------------------------------------------
/// The text of an element without leading and trailing white space.
std::string trimmedText(pugi::xml_node node);
/// <image> element -> index into ModelAsset::images, for the images read so far.
using ImageIndex = std::unordered_map<const void*, std::int32_t>;
/// The index of `image` in asset.images, reading (and, with load_images,
/// decoding) it on first use. Missing or refused files are warnings: the
/// ImageData is kept with found = false.
std::int32_t imageFor(Doc& doc, pugi::xml_node image, ModelAsset& asset, ImageIndex& cache);
/// Reads every <material> (and the images they use) into the asset; returns
/// material element -> index.
std::unordered_map<const void*, std::int32_t> readMaterials(Doc& doc, ModelAsset& asset);

}  // namespace ossa::collada
