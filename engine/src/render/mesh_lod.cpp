// Levels of detail with meshoptimizer (see the header for the choices).
#include "ossa/render/mesh_lod.hpp"

#include <meshoptimizer.h>

#include "render/lod_error.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <system_error>
#include <thread>
#include <tuple>
#include <unordered_map>

namespace ossa {
namespace {

/// Per vertex, the skin joint with the largest weight (0 for a mesh without a skin).
std::vector<std::uint32_t> dominantJoints(const MeshData& mesh) {
  std::vector<std::uint32_t> d(mesh.positions.size(), 0);
  if (mesh.joints.size() != d.size() || mesh.weights.size() != d.size()) return d;
  for (std::size_t i = 0; i < d.size(); ++i) {
    int best = 0;
    for (int k = 1; k < 4; ++k)
      if (mesh.weights[i][k] > mesh.weights[i][best]) best = k;
    d[i] = mesh.joints[i][best];
  }
  return d;
}

/// Per vertex, its skin influences (the joints it has weight on and their weights, each
/// weight rounded to a multiple of `step`) as a dense number: two vertices with the same number
/// move alike in every pose, under either skinning method. 0 for every vertex of a mesh without
/// a skin.
std::vector<std::uint32_t> influenceSets(const MeshData& mesh, float step) {
  std::vector<std::uint32_t> out(mesh.positions.size(), 0);
  if (mesh.joints.size() != out.size() || mesh.weights.size() != out.size()) return out;
  std::vector<std::pair<std::array<std::uint32_t, 4>, std::uint32_t>> keyed(out.size());  // (influences, vertex)
  for (std::uint32_t v = 0; v < out.size(); ++v) {
    std::array<std::uint32_t, 4> key{};  // (joint << 16 | quantised weight), largest first; 0: none
    for (int k = 0; k < 4; ++k) {
      const auto q = static_cast<std::uint32_t>(std::lround(mesh.weights[v][k] / step));
      if (q > 0) key[std::size_t(k)] = (std::uint32_t(mesh.joints[v][k]) << 16) | std::min(q, 0xffffu);
    }
    std::sort(key.begin(), key.end(), std::greater<>());
    keyed[v] = {key, v};
  }
  std::sort(keyed.begin(), keyed.end());
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i > 0 && keyed[i].first != keyed[i - 1].first) ++id;
    out[keyed[i].second] = id;
  }
  return out;
}

/// A triangle's region in a partition of the vertices (`key`, per vertex): the key most of its
/// corners share (ties: the first corner's).
std::uint32_t regionOf(const std::vector<std::uint32_t>& key, const std::uint32_t* corners) {
  const std::uint32_t a = key[corners[0]], b = key[corners[1]], c = key[corners[2]];
  return (b == c && a != b) ? b : a;
}

/// A partition of a mesh's triangles into skin regions: per vertex its key, and the regions of
/// the mesh's triangles that use it. With `outer` keys too, a triangle's region is the pair of
/// its regions in both (dense), so that the partition nests in the outer one.
struct Partition {
  std::vector<std::uint32_t> key, outer;
  std::uint32_t keys = 0;  ///< 1 + the largest key
  lod::VertexRegions regions;

  Partition() = default;
  Partition(const MeshData& mesh, std::vector<std::uint32_t> keys_, std::vector<std::uint32_t> outer_ = {})
      : key(std::move(keys_)), outer(std::move(outer_)) {
    for (std::uint32_t k : key) keys = std::max(keys, k + 1);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (vertex, region)
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
      for (int k = 0; k < 3; ++k) pairs.emplace_back(mesh.indices[t + std::size_t(k)], regionOf(&mesh.indices[t]));
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    regions.first.assign(mesh.positions.size() + 1, 0);
    for (const auto& [v, r] : pairs) ++regions.first[v + 1], regions.regions.push_back(r);
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) regions.first[v + 1] += regions.first[v];
  }

  /// The region of the triangle with these corners.
  std::uint32_t regionOf(const std::uint32_t* corners) const {
    const std::uint32_t inner = ossa::regionOf(key, corners);
    return outer.empty() ? inner : ossa::regionOf(outer, corners) * keys + inner;
  }
};

/// What measuring any level of a mesh needs: the vertices its triangles use and its regions by
/// dominant joint (where a vertex's nearest point is sought); and, for simplifying, its regions
/// by influence set, finest first (influence_step, doubled until it reaches 1), which
/// splitBySkin keeps apart.
struct ErrorInputs {
  std::vector<std::uint32_t> used;
  Partition joints;
  std::vector<Partition> influences;

  ErrorInputs() = default;  // for a mesh that gets no levels
  ErrorInputs(const MeshData& mesh, float influence_step) : used(mesh.indices), joints(mesh, dominantJoints(mesh)) {
    const bool skinned = mesh.joints.size() == mesh.positions.size() && mesh.weights.size() == mesh.positions.size();
    for (float step = influence_step; skinned && step > 0.0f && step < 1.0f; step *= 2.0f)
      influences.emplace_back(mesh, influenceSets(mesh, step), joints.key);  // nested in the joints' regions
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
  }

  /// How many partitions the simplifier may keep: the influence sets', then the dominant joints'.
  std::size_t splits() const { return influences.size() + 1; }
  /// Partition `i` of splits(): finest first, the dominant joints' last.
  const Partition& split(std::size_t i) const { return i < influences.size() ? influences[i] : joints; }
};

/// A level triangle's region in `part`: regionOf its corners where all three corners are used
/// by level-0 triangles of that region, else the first region all three share (a triangle of a
/// seam-kept level lies in one region of level 0, but its corners' keys may point to a
/// neighbour: they are that region's boundary), else regionOf.
std::uint32_t levelRegionOf(const Partition& part, const std::uint32_t* corners) {
  auto has = [&](std::uint32_t v, std::uint32_t r) {
    const auto mine = part.regions.of(v);
    return std::find(mine.begin(), mine.end(), r) != mine.end();
  };
  auto shared = [&](std::uint32_t r) { return has(corners[0], r) && has(corners[1], r) && has(corners[2], r); };
  const std::uint32_t guess = part.regionOf(corners);
  if (shared(guess)) return guess;
  for (const std::uint32_t r : part.regions.of(corners[0]))
    if (shared(r)) return r;
  return guess;
}

/// The mesh split along its skin boundaries: each triangle belongs to the dominant joint most
/// of its corners share (ties: the first corner's), and a vertex used by triangles of several
/// joints gets one copy per joint, at the same position. meshopt_simplify treats such copies
/// as a seam: it may shorten the boundary but never collapses an edge across it, so no
/// triangle of a coarser level spans two joints' regions.
struct SkinSplit {
  std::vector<std::uint32_t> indices;  ///< the triangles, in copy numbering
  std::vector<vec3> positions;         ///< per copy
  std::vector<std::uint32_t> original; ///< per copy: the mesh's vertex
};

/// How splitBySkin gives a triangle its region: regionOf (the mesh and its welded copy: level
/// 0 defines the regions), or levelRegionOf (the triangles of a level, which keep level 0's).
enum class RegionRule { dominant, level };

SkinSplit splitBySkin(const Partition& part, const std::vector<std::uint32_t>& indices, const std::vector<vec3>& positions,
                      RegionRule rule) {
  SkinSplit split;
  split.indices.reserve(indices.size());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> first(positions.size(), {~0u, 0u});  // (joint, copy) seen first
  std::unordered_map<std::uint64_t, std::uint32_t> more;  // (vertex << 32 | joint) -> copy, past the first
  auto copyOf = [&](std::uint32_t v, std::uint32_t joint) {
    auto& f = first[v];
    if (f.first == joint) return f.second;
    const std::uint64_t key = (std::uint64_t(v) << 32) | joint;
    if (auto it = more.find(key); it != more.end()) return it->second;
    const auto c = static_cast<std::uint32_t>(split.original.size());
    split.original.push_back(v);
    split.positions.push_back(positions[v]);
    if (f.first == ~0u) f = {joint, c};
    else more.emplace(key, c);
    return c;
  };
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const std::uint32_t joint = rule == RegionRule::level ? levelRegionOf(part, &indices[t]) : part.regionOf(&indices[t]);
    for (int k = 0; k < 3; ++k) split.indices.push_back(copyOf(indices[t + std::size_t(k)], joint));
  }
  return split;
}

/// Per vertex, its UV chart: the connected piece of `indices` it belongs to (its root in a
/// union-find over the triangles' corners).
std::vector<std::uint32_t> uvCharts(const std::vector<std::uint32_t>& indices, std::size_t vertices) {
  std::vector<std::uint32_t> parent(vertices);
  for (std::uint32_t v = 0; v < vertices; ++v) parent[v] = v;
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
    for (std::size_t k = 1; k < 3; ++k) parent[find(indices[t + k])] = find(indices[t]);
  for (std::uint32_t v = 0; v < vertices; ++v) parent[v] = find(v);
  return parent;
}

/// Whether the vertices `copies` (three or more at one position) are the copies of a UV pole:
/// all in one chart, with one normal, and UVs that differ but lie on one line (the mapping's
/// pole row, e.g. v = 1 of a UV sphere). A chart corner (copies in several charts), a hard
/// corner (several normals) or a branch of cuts inside one chart (copies at unrelated UVs)
/// is not one.
bool isUvPole(const MeshData& mesh, const std::vector<std::uint32_t>& chart, std::span<const std::uint32_t> copies) {
  const std::uint32_t a = copies[0];
  std::uint32_t far = a;
  for (std::uint32_t v : copies) {
    if (chart[v] != chart[a] || mesh.normals[v] != mesh.normals[a]) return false;
    if (glm::length(mesh.uvs[v] - mesh.uvs[a]) > glm::length(mesh.uvs[far] - mesh.uvs[a])) far = v;
  }
  const vec2 along = mesh.uvs[far] - mesh.uvs[a];
  const float spread = glm::length(along);
  if (!(spread > 0.0f)) return false;
  for (std::uint32_t v : copies) {
    const vec2 d = mesh.uvs[v] - mesh.uvs[a];
    if (std::abs(d.x * along.y - d.y * along.x) / spread > 1e-3f * spread) return false;  // off the line
  }
  return true;
}

/// The mesh's triangles with the copies of each UV pole welded into one (the first stands for
/// all). At a pole (isUvPole: the apex of a spherical or cylindrical mapping) each triangle of
/// the fan has its own copy of the apex, with its own u. That is not a seam between charts,
/// but meshopt 0.18 locks any position of three or more vertices, and the fan's ring with it
/// (the ring's edges to the copies are open): on the sample, 28 poles of 16 copies each
/// stopped every seam-kept level near 1120 triangles. Welded, the fan's triangles take one
/// copy's u at the apex, on the pole row; every seam and every other position stays split.
std::vector<std::uint32_t> weldPoles(const MeshData& mesh, const std::vector<vec3>& positions) {
  std::vector<std::uint32_t> out = mesh.indices;
  if (mesh.uvs.size() != positions.size() || mesh.normals.size() != positions.size()) return out;
  const std::vector<std::uint32_t> chart = uvCharts(mesh.indices, positions.size());
  std::vector<std::uint32_t> by_position(positions.size());
  for (std::uint32_t v = 0; v < by_position.size(); ++v) by_position[v] = v;
  std::sort(by_position.begin(), by_position.end(), [&](std::uint32_t a, std::uint32_t b) {
    const vec3 &p = positions[a], &q = positions[b];
    return std::tie(p.x, p.y, p.z, a) < std::tie(q.x, q.y, q.z, b);
  });
  std::vector<std::uint32_t> stand_in(positions.size());
  for (std::uint32_t v = 0; v < stand_in.size(); ++v) stand_in[v] = v;
  for (std::size_t i = 0, j = 0; i < by_position.size(); i = j) {
    for (j = i + 1; j < by_position.size() && positions[by_position[j]] == positions[by_position[i]];) ++j;
    const std::span<const std::uint32_t> copies(&by_position[i], j - i);
    if (copies.size() >= 3 && isUvPole(mesh, chart, copies))
      for (std::uint32_t v : copies) stand_in[v] = copies[0];
  }
  for (std::uint32_t& i : out) i = stand_in[i];
  return out;
}

/// The mesh in a test pose made from its skin alone, for the simplifier to see what skinning
/// does: each joint turned by `angle` about its own bind origin, around an axis of its own (so
/// that any two joints' turns differ and every skin boundary bends), blended linearly by the
/// weights. Vertices of one influence set move as one, so collapses among them cost what they
/// cost at rest; a ring whose weights differ from its neighbours' no longer lies between them.
/// `model` itself for a mesh without a skin.
std::vector<vec3> bentPose(const MeshData& mesh, const std::vector<vec3>& model, float angle) {
  const SkinData& skin = mesh.skin;
  if (!(angle > 0.0f) || mesh.joints.size() != model.size() || mesh.weights.size() != model.size() ||
      skin.inverse_bind.empty())
    return model;
  std::vector<mat4> turn(skin.inverse_bind.size());
  for (std::size_t j = 0; j < turn.size(); ++j) {
    const float t = float(j);
    const vec3 axis = glm::normalize(vec3(std::sin(1.7f * t + 0.3f), std::cos(2.3f * t + 1.1f), std::sin(0.9f * t + 2.0f)));
    const vec3 origin = vec3(glm::inverse(skin.inverse_bind[j])[3]);
    turn[j] = glm::translate(mat4(1.0f), origin) * glm::rotate(mat4(1.0f), angle, axis) * glm::translate(mat4(1.0f), -origin);
  }
  std::vector<vec3> out(model.size(), vec3(0.0f));
  for (std::size_t v = 0; v < model.size(); ++v)
    for (int k = 0; k < 4; ++k) {
      const float w = mesh.weights[v][k];
      const std::size_t j = mesh.joints[v][k];
      out[v] += w * (j < turn.size() ? vec3(turn[j] * vec4(model[v], 1.0f)) : model[v]);
    }
  return out;
}

/// One simplified level of at most about `target` indices, in the mesh's vertex numbering;
/// `error` gets meshopt's relative error.
std::vector<std::uint32_t> simplifyLevel(const SkinSplit& split, std::size_t target, float& error) {
  std::vector<std::uint32_t> out(split.indices.size());
  target = target / 3 * 3;
  error = 0.0f;
  const std::size_t n = meshopt_simplify(out.data(), split.indices.data(), split.indices.size(), &split.positions[0].x,
                                         split.positions.size(), sizeof(vec3), target, 1.0f, 0, &error);
  out.resize(n);
  for (std::uint32_t& i : out) i = split.original[i];
  return out;
}

/// The distance of the mesh's vertices from `level`'s surface (lod_error.hpp); `level` must outlive it.
lod::LevelDistance levelDistance(const ErrorInputs& in, const std::vector<std::uint32_t>& level) {
  std::vector<std::uint32_t> tri_region(level.size() / 3);
  for (std::size_t t = 0; t < tri_region.size(); ++t) tri_region[t] = levelRegionOf(in.joints, &level[3 * t]);
  return lod::LevelDistance(level, in.joints.regions, tri_region, in.used);
}

/// `split` with the mesh's vertices marked in `locked` made immovable for meshopt_simplify.
/// 0.18 has no per-vertex lock (0.20's is not in Debian 12), but it classifies a position
/// that three or more vertices share as locked: it can neither pair them as a seam nor call
/// them manifold. Two more copies of the position, which no triangle uses, lock it and add
/// nothing to the level.
SkinSplit withLocks(SkinSplit split, const std::vector<std::uint8_t>& locked, const std::vector<vec3>& model) {
  for (std::uint32_t v = 0; v < locked.size(); ++v)
    if (locked[v])
      for (int k = 0; k < 2; ++k) split.positions.push_back(model[v]), split.original.push_back(v);
  return split;
}

/// What refining a level needs (see refinedLevel): the mesh's error inputs, its bind pose and
/// how many rounds.
struct Refine {
  const ErrorInputs& in;
  const std::vector<vec3>& model;
  const std::vector<vec3>& shape;  ///< the positions the simplifier sees (bentPose)
  int rounds = 0;
  const std::atomic<bool>* cancel = nullptr;  ///< LodOptions::cancel
  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
};

/// Error-driven refinement of a seam-kept level (docs/rendering.md, "Refined levels"):
/// round after round, the vertices within kLockShare of the largest distance from the level's
/// surface are locked, and the level is made again at the same target. The level with the
/// smallest largest distance is kept; once the locks hold meshopt 5 % above the target, the
/// search ends. Only the bind pose is used, so that a level depends on the mesh alone (the
/// poses change its measured error, not its triangles).
std::vector<std::uint32_t> refinedLevel(const Refine& r, const SkinSplit& seams, std::size_t target,
                                        std::vector<std::uint32_t> level, float& error) {
  constexpr float kLockShare = 0.8f;
  std::vector<std::uint8_t> locked(r.model.size(), 0);
  std::vector<std::uint32_t> best = level;
  float best_top = std::numeric_limits<float>::max(), level_error = error;
  std::vector<float> distance(r.model.size());
  for (int round = 0;; ++round) {
    std::fill(distance.begin(), distance.end(), 0.0f);
    levelDistance(r.in, level).raiseDistances(r.model, distance);
    const float top = distance.empty() ? 0.0f : *std::max_element(distance.begin(), distance.end());
    if (top < best_top) best_top = top, best = level, error = level_error;
    if (round == r.rounds || top <= 0.0f || r.cancelled()) break;
    for (std::size_t v = 0; v < distance.size(); ++v)
      if (distance[v] >= kLockShare * top) locked[v] = 1;
    level = simplifyLevel(withLocks(seams, locked, r.shape), target, level_error);
    if (level.size() * 20 > target * 21) break;
  }
  return best;
}

/// The levels in the mesh's numbering (level 0: the mesh) and meshopt's errors (model units).
struct Chain {
  std::vector<std::vector<std::uint32_t>> levels;
  std::vector<float> error;
  int first_welded = kMaxLodLevels;
};

/// The seams the simplifier keeps with partition `part` of ErrorInputs::split.
struct Seams {
  const Partition* part = nullptr;
  SkinSplit split;
  bool last = true;  ///< the coarsest partition (else a level that stops short is left to the next)
};

/// The next level with `seams` kept: from the full mesh, or, when that stops more than 10 %
/// above the target, from the level before (meshopt then starts from its collapses and
/// often gets further). Empty when neither shrinks the previous level enough, or when a
/// partition that is not the last stops more than 10 % above the target or passes `max_error`
/// (meshopt's, relative).
std::vector<std::uint32_t> seamLevel(const std::vector<vec3>& model, const Seams& seams,
                                     const Chain& chain, float scale, std::size_t target, float min_shrink,
                                     const Refine& refine, float max_error, float& error) {
  std::vector<std::uint32_t> next = simplifyLevel(seams.split, target, error);
  const bool short_of_target = float(next.size()) > 1.1f * float(target);
  if (!seams.last && (short_of_target || error > max_error)) return {};
  if (short_of_target && chain.levels.size() > 1) {
    float e = 0.0f;
    std::vector<std::uint32_t> again =
        simplifyLevel(splitBySkin(*seams.part, chain.levels.back(), model, RegionRule::level), target, e);
    if (again.size() < next.size()) {
      next = std::move(again);
      error = chain.error.back() / scale + e;  // e is relative to the previous level: add its error
    }
  } else if (refine.rounds > 0) {
    next = refinedLevel(refine, seams.split, target, std::move(next), error);
  }
  if (next.empty() || float(next.size()) > min_shrink * float(chain.levels.back().size())) next.clear();
  return next;
}

/// The next seam-kept level from the finest partition, starting at `from`, that reaches its
/// target (the last takes what it gets); `from` moves to the partition used.
std::vector<std::uint32_t> partitionedLevel(const std::vector<vec3>& model, const std::vector<Seams>& seams,
                                            std::size_t& from, const Chain& chain, float scale, std::size_t target,
                                            float min_shrink, const Refine& refine, float& error) {
  // A finer partition that reaches the target only by collapses that cost more than twice what
  // the coarsest partition's cost (meshopt's error, in the pose it sees) is left too.
  float coarsest = 0.0f;
  if (from + 1 < seams.size()) (void)simplifyLevel(seams.back().split, target, coarsest);
  for (; from < seams.size(); ++from) {
    std::vector<std::uint32_t> next =
        seamLevel(model, seams[from], chain, scale, target, min_shrink, refine, 2.0f * coarsest, error);
    if (!next.empty() || seams[from].last) return next;
  }
  return {};
}

/// Whether `mesh` gets levels past level 0 (else neither the chain nor its error inputs are made).
bool wantsChain(const MeshData& mesh, const LodOptions& options) {
  return options.max_levels > 1 && !mesh.positions.empty() && mesh.indices.size() >= 3;
}

Chain simplifyChain(const MeshData& mesh, const std::vector<vec3>& model, const LodOptions& options, const Refine& refine) {
  Chain chain;
  chain.levels.push_back(mesh.indices);
  chain.error.push_back(0.0f);
  if (!wantsChain(mesh, options)) return chain;
  const std::size_t vcount = model.size();
  const float scale = meshopt_simplifyScale(&model[0].x, vcount, sizeof(vec3));
  const std::vector<std::uint32_t> poles_welded = weldPoles(mesh, model);
  std::vector<Seams> seams(refine.in.splits());
  for (std::size_t i = 0; i < seams.size(); ++i)
    seams[i] = {&refine.in.split(i), splitBySkin(refine.in.split(i), poles_welded, refine.shape, RegionRule::dominant),
                i + 1 == seams.size()};
  std::size_t partition = 0;  // the finest partition that still reaches the targets
  SkinSplit far;  // vertices at equal positions welded (one of them stands for all, UVs included)
  const int max_levels = std::clamp(options.max_levels, 1, kMaxLodLevels);
  float ratio = 1.0f;
  for (int k = 1; k < max_levels; ++k) {
    if (refine.cancelled()) break;
    ratio *= options.ratio;
    const auto target = std::size_t(ratio * float(mesh.indices.size()));
    float e = 0.0f;
    std::vector<std::uint32_t> next;
    if (chain.first_welded == kMaxLodLevels) {
      next = partitionedLevel(refine.shape, seams, partition, chain, scale, target, options.min_shrink, refine, e);
      if (next.empty() && options.weld_far_levels) {
        std::vector<std::uint32_t> welded(mesh.indices.size());
        meshopt_generateShadowIndexBuffer(welded.data(), mesh.indices.data(), mesh.indices.size(), &model[0].x, vcount,
                                          sizeof(vec3), sizeof(vec3));
        far = splitBySkin(refine.in.joints, welded, model, RegionRule::dominant);
        chain.first_welded = k;
      }
    }
    if (chain.first_welded <= k) {
      next = simplifyLevel(far, target, e);
      if (float(next.size()) > options.min_shrink * float(chain.levels.back().size())) next.clear();
    }
    if (next.empty()) break;
    chain.levels.push_back(std::move(next));
    chain.error.push_back(std::max(e * scale, chain.error.back()));
  }
  if (chain.first_welded >= int(chain.levels.size())) chain.first_welded = kMaxLodLevels;
  return chain;
}

/// The largest distance of a vertex of `mesh` from level `level`'s surface: [0] in the bind
/// pose (`model`), [1 + s] in the poses of set s.
std::vector<float> measuredError(const ErrorInputs& in, const std::vector<vec3>& model, const std::vector<std::uint32_t>& level,
                                 const std::vector<std::vector<std::vector<vec3>>>& sets) {
  std::vector<float> e(sets.size() + 1, 0.0f);
  if (level.empty()) return e;
  lod::LevelDistance distance = levelDistance(in, level);
  e[0] = distance(model);
  for (std::size_t s = 0; s < sets.size(); ++s)
    for (const auto& p : sets[s])
      if (p.size() == model.size()) e[s + 1] = std::max(e[s + 1], distance(p));
  return e;
}

/// measuredError of levels 1.. of `levels` (index 0 stays empty). A large mesh's levels are
/// measured on two threads at once; the results do not depend on it.
std::vector<std::vector<float>> measuredErrors(const ErrorInputs& in, const std::vector<vec3>& model,
                                               const std::vector<std::vector<std::uint32_t>>& levels,
                                               const std::vector<std::vector<std::vector<vec3>>>& sets) {
  std::vector<std::vector<float>> out(levels.size());
  if (levels.size() < 2) return out;
  std::atomic<std::size_t> next{1};
  auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < levels.size();) out[k] = measuredError(in, model, levels[k], sets);
  };
  std::size_t poses = 1;
  for (const auto& set : sets) poses += set.size();
  constexpr std::size_t kThreadedWork = 1u << 20;  // vertices x poses: below it a thread costs more than it saves
  // An exception (bad_alloc) on either thread stops both and reaches the caller; a thread
  // that cannot be started leaves all the levels to this one.
  std::exception_ptr helper_error;
  std::optional<std::thread> helper;
  if (levels.size() > 2 && model.size() * poses >= kThreadedWork && std::thread::hardware_concurrency() > 1) {
    try {
      helper.emplace([&] {
        try {
          work();
        } catch (...) {
          helper_error = std::current_exception();
          next = levels.size();
        }
      });
    } catch (const std::system_error&) {
    }
  }
  try {
    work();
  } catch (...) {
    next = levels.size();
    if (helper) helper->join();
    throw;
  }
  if (helper) helper->join();
  if (helper_error) std::rethrow_exception(helper_error);
  return out;
}

/// Renumbers the vertices so that the coarsest level's come first, then what each finer
/// level adds (meshopt_optimizeVertexFetchRemap over the levels coarsest first); vertices
/// no level uses go last. Rewrites `levels` and returns the order (new -> old).
std::vector<std::uint32_t> fetchOrder(std::vector<std::vector<std::uint32_t>>& levels, std::size_t vertices) {
  std::vector<std::uint32_t> all;
  for (auto it = levels.rbegin(); it != levels.rend(); ++it) all.insert(all.end(), it->begin(), it->end());
  std::vector<std::uint32_t> remap(vertices);
  std::size_t used = meshopt_optimizeVertexFetchRemap(remap.data(), all.data(), all.size(), vertices);
  for (std::uint32_t& r : remap)
    if (r == ~0u) r = static_cast<std::uint32_t>(used++);
  std::vector<std::uint32_t> order(vertices);
  for (std::size_t old = 0; old < vertices; ++old) order[remap[old]] = static_cast<std::uint32_t>(old);
  for (auto& l : levels)
    for (std::uint32_t& i : l) i = remap[i];
  return order;
}

/// The refinement of `options` for this mesh: its rounds within a budget of about 2^17
/// vertex-rounds per level (the sample gets them all; a 150 k-vertex mesh none).
Refine refinement(const ErrorInputs& in, const std::vector<vec3>& model, const std::vector<vec3>& shape,
                  const LodOptions& options) {
  constexpr std::size_t kBudget = std::size_t(1) << 17;
  const std::size_t affordable = model.empty() ? 0 : kBudget / model.size();
  return {in, model, shape, int(std::min<std::size_t>(std::size_t(std::max(options.refine_rounds, 0)), affordable)),
          options.cancel};
}

}  // namespace

float skinMargin(const MeshData& mesh) {
  const SkinData& skin = mesh.skin;
  const bool weighted = mesh.joints.size() == mesh.positions.size() && mesh.weights.size() == mesh.positions.size();
  float margin = 0.0f;
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const vec4 p = skin.bind_shape * vec4(mesh.positions[i], 1.0f);
    for (int k = 0; k < 4; ++k) {
      if (weighted ? mesh.weights[i][k] <= 0.0f : k > 0) continue;
      const std::size_t j = weighted ? mesh.joints[i][k] : 0;
      const mat4 inv = j < skin.inverse_bind.size() ? skin.inverse_bind[j] : mat4(1.0f);
      margin = std::max(margin, glm::length(vec3(inv * p)));  // the vertex in the joint's space
    }
  }
  return margin;
}

MeshLod buildMeshLod(const MeshData& mesh, const LodOptions& options) {
  MeshLod lod;
  lod.skin_margin = skinMargin(mesh);
  const std::size_t vcount = mesh.positions.size();
  std::vector<vec3> model(vcount);
  for (std::size_t i = 0; i < vcount; ++i) model[i] = vec3(mesh.skin.bind_shape * vec4(mesh.positions[i], 1.0f));
  const ErrorInputs in = wantsChain(mesh, options) ? ErrorInputs(mesh, options.influence_step) : ErrorInputs();
  const std::vector<vec3> shape = bentPose(mesh, model, options.skin_bend);
  const Refine refine = refinement(in, model, shape, options);
  Chain chain = simplifyChain(mesh, model, options, refine);
  std::vector<std::vector<std::uint32_t>>& levels = chain.levels;
  lod.first_welded = chain.first_welded;
  lod.set_error.assign(options.pose_sets.size(), {});
  if (refine.cancelled()) levels.resize(1);  // the caller discards an incomplete chain: measure nothing
  const std::vector<std::vector<float>> measured = measuredErrors(in, model, levels, options.pose_sets);
  for (std::size_t k = 1; k < levels.size(); ++k) {
    const std::vector<float>& e = measured[k];
    // meshopt's bound, kept where it is the larger; it bounds the bind pose only where meshopt saw that
    const float bind = shape == model ? std::max(chain.error[k], e[0]) : e[0];
    lod.bind_error[k] = std::max(bind, lod.bind_error[k - 1]);
    lod.error[k] = std::max({bind, *std::max_element(e.begin(), e.end()), lod.error[k - 1]});
    for (std::size_t s = 0; s < lod.set_error.size(); ++s)
      lod.set_error[s][k] = std::max({bind, e[s + 1], lod.set_error[s][k - 1]});
  }
  for (auto& l : levels) meshopt_optimizeVertexCache(l.data(), l.data(), l.size(), vcount);
  if (vcount > 0) lod.gpu.vertex_order = fetchOrder(levels, vcount);
  for (const auto& l : levels) {
    lod.gpu.levels.push_back({static_cast<std::uint32_t>(lod.gpu.indices.size()), static_cast<std::uint32_t>(l.size())});
    lod.gpu.indices.insert(lod.gpu.indices.end(), l.begin(), l.end());
  }
  lod.levels = static_cast<int>(levels.size());
  return lod;
}

struct LodMeter::Impl {
  ErrorInputs in;
  std::vector<std::vector<std::uint32_t>> levels;  ///< levels 1.., MeshData numbering
  std::vector<lod::LevelDistance> distance;        ///< per entry of `levels`; they point into it
  std::size_t vertices = 0;
};

LodMeter::LodMeter(const MeshData& mesh, const MeshLod& lod) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.vertices = mesh.positions.size();
  if (lod.levels < 2 || lod.gpu.vertex_order.size() != m.vertices) return;
  m.in = ErrorInputs(mesh, 0.0f);  // measuring only: no influence sets
  for (std::size_t k = 1; k < lod.gpu.levels.size(); ++k) {
    const auto range = lod.gpu.levels[k];
    if (std::size_t(range.first) + range.count > lod.gpu.indices.size()) break;
    std::vector<std::uint32_t> level(lod.gpu.indices.begin() + range.first,
                                     lod.gpu.indices.begin() + range.first + range.count);
    for (std::uint32_t& i : level) i = lod.gpu.vertex_order[i];  // GPU order -> the mesh's numbering
    m.levels.push_back(std::move(level));
  }
  m.distance.reserve(m.levels.size());
  for (const auto& level : m.levels) m.distance.push_back(levelDistance(m.in, level));
}

LodMeter::~LodMeter() = default;
LodMeter::LodMeter(LodMeter&&) noexcept = default;
LodMeter& LodMeter::operator=(LodMeter&&) noexcept = default;

void LodMeter::add(std::span<const vec3> posed, std::array<float, kMaxLodLevels>& error) {
  if (posed.size() != impl_->vertices) return;
  for (std::size_t k = 0; k < impl_->distance.size(); ++k)
    if (!impl_->levels[k].empty()) error[k + 1] = std::max(error[k + 1], impl_->distance[k](posed));
}

int chooseLodLevel(std::span<const float> error_px, int current, float max_pixels, float hysteresis) {
  const int n = static_cast<int>(error_px.size());
  if (n <= 1) return 0;
  auto err = [&](int k) { return error_px[std::size_t(k)]; };
  if (current >= 0 && current < n && err(current) <= max_pixels * (1.0f + hysteresis)) {
    int k = current;  // kept while good enough; a coarser one only with a margin
    while (k + 1 < n && err(k + 1) <= max_pixels * (1.0f - hysteresis)) ++k;
    return k;
  }
  int k = 0;
  while (k + 1 < n && err(k + 1) <= max_pixels) ++k;
  return k;
}

}  // namespace ossa
