#pragma once
// Offline skin building, shared by every importer (part of the mesh-building
// layer, see mesh_builder.hpp and docs/architecture.md "Mesh building"):
// a file's per-vertex (joint, weight) lists in, the vertex format's four
// packed influences out; and the rigid binding of a static mesh to its node.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"

namespace ossa {

/// One (joint, weight) pair as a file gives it.
struct RawInfluence {
  std::int32_t joint = -1;  ///< skin joint index (into SkinData::joints); < 0 or > 65535 is ignored
                            ///< (COLLADA's -1 is "the bind shape")
  float weight = 0.0f;      ///< any value; weights that are not positive and finite are ignored
};

/// One vertex's influences as the vertex format holds them.
struct PackedInfluences {
  u16vec4 joints{0};   ///< skin joint indices, largest weight first; unused slots 0
  vec4 weights{0.0f};  ///< sum to 1; unused slots 0
  int count = 0;       ///< non-zero weights, 0..kMaxInfluences; 0: no usable weight (the caller's fallback)
};

/// Packs one vertex: merges repeated joints (summing their weights), ignores
/// the pairs RawInfluence says are ignored, keeps the kMaxInfluences largest
/// (equal weights: the lower joint first), divides by their sum. count is 0
/// when nothing usable is left (no pairs, zero, negative or NaN weights, or a
/// sum that is not finite). `scratch` is reused storage (no allocation once it
/// has grown); `dropped` (optional) is set to whether more than 4 were left.
PackedInfluences packInfluences(std::span<const RawInfluence> in, std::vector<RawInfluence>& scratch,
                                bool* dropped = nullptr);

/// A mesh's raw influences, per source vertex (the file's POSITION index, or
/// whatever index the importer gives corners as Corner::influence):
/// vertex v's pairs are influences[first[v] .. first[v + 1]).
struct RawInfluences {
  std::vector<std::uint32_t> first;      ///< size vertices + 1, non-decreasing, first[0] = 0
  std::vector<RawInfluence> influences;  ///< every vertex's pairs, in vertex order
  std::size_t vertexCount() const { return first.empty() ? 0 : first.size() - 1; }
  /// Appends one vertex's pairs (first must hold its leading 0 already, or be empty).
  void addVertex(std::span<const RawInfluence> pairs);
};

/// What packing a whole mesh's influences gave.
struct PackedSkin {
  std::vector<PackedInfluences> vertices;  ///< per source vertex of the RawInfluences
  std::size_t over_limit = 0;              ///< vertices that had more than kMaxInfluences (smallest dropped)
  std::size_t unweighted = 0;              ///< vertices with no usable weight (count 0)
};

/// packInfluences() for every vertex of `raw`.
PackedSkin packSkin(const RawInfluences& raw);

/// One set of four (joint, weight) pairs per vertex, as glTF's JOINTS_n and
/// WEIGHTS_n accessors hold them (4 values per vertex in each span).
struct InfluenceSet {
  std::span<const std::uint32_t> joints;  ///< above 65535: ignored, as RawInfluence says
  std::span<const float> weights;
};

/// packSkin() of `count` vertices whose pairs are the four of each set in turn:
/// the same result as packSkin of a RawInfluences holding them, without making it.
PackedSkin packSkinSets(std::span<const InfluenceSet> sets, std::size_t count);

/// The one warning per mesh when influences were dropped, "SUBJECT: N vertices
/// have more than 4 influences; the 4 largest are kept and renormalised", or
/// "" when none were. `subject` names the mesh or controller ("controller 'x'").
std::string influenceWarning(std::string_view subject, const PackedSkin& packed);

/// Writes m.joints, m.weights and m.max_influences from `packed`, vertex v
/// taking packed.vertices[index[v]] (index: m.source_index, or the builder's
/// influence indices). A vertex whose packed count is 0 gets weight 1 on
/// `fallback_joint` (a joint the caller provides: COLLADA adds one on the
/// controller's node). The skin (m.skin) is the caller's to fill.
/// Precondition: every index[v] < packed.vertices.size(), index.size() == vertices.
void applySkin(MeshData& m, const PackedSkin& packed, std::span<const std::uint32_t> index, std::uint16_t fallback_joint);
/// Same with index = m.source_index.
void applySkin(MeshData& m, const PackedSkin& packed, std::uint16_t fallback_joint);

/// Binds a static mesh rigidly to skeleton node `node`: one joint, identity
/// inverse bind, weight 1 on joint 0 for every vertex; replaces m.skin.
void bindRigid(MeshData& m, std::int32_t node);

}  // namespace ossa
