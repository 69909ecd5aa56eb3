#pragma once
// Levels of detail of a mesh, made once at upload with meshoptimizer
// (docs/rendering.md, "Level of detail"):
//  - level 0 is the mesh's own triangles; each further level asks
//    meshopt_simplify for about 0.65 of the triangles of the one before, from the
//    full mesh (or, when that stops short, from the level before), until a level
//    stops shrinking or kMaxLodLevels is reached;
//  - errors: the largest distance of a vertex of the full mesh from the level's
//    surface, in the bind pose and in LodOptions::pose_sets (the model's clips,
//    posed): a limb's rings that are collinear only at rest cost what they cost
//    when it twists (render/lod_error.hpp);
//  - skin boundaries: each triangle belongs to the influence set (joints and
//    weights, rounded to LodOptions::influence_step) most of its corners share,
//    and a vertex on the boundary between two sets' regions is given one copy per
//    region, at the same position, for the simplifier. meshopt's seam handling
//    (which pairs vertices at equal positions) then keeps those boundaries as
//    seams: it may shorten them but never collapses an edge across one. A level
//    that stops short of its target is made with a coarser step, and last with
//    regions by dominant joint. UV and normal seams, already split vertices in
//    the mesh, are kept the same way. (0.18 has no per-vertex lock;
//    meshopt_SimplifyLockBorder per region froze the whole boundary and stopped
//    the sample at a third of its triangles.)
//  - the simplifier sees the mesh in a bent test pose made from its skin
//    (LodOptions::skin_bend), so that a limb's rings, collinear at rest but not
//    once it bends, are not removed for free;
//  - refinement: a seam-kept level is made again, up to refine_rounds times,
//    with the vertices farthest from it (bind pose) locked; the level with the
//    smallest largest distance is kept (bind pose only: poses change a level's
//    errors, not its triangles).
//    0.18 has no per-vertex lock: a position three vertices share is locked, so
//    two unused copies of a vertex lock it;
//  - depth-only levels: on the sample the UV seams stop meshopt at about a fifth
//    of the triangles. Once the seam-kept chain stops shrinking, it goes on with
//    vertices at equal positions welded (meshopt_generateShadowIndexBuffer): one
//    of them stands for all, so its UV is used on both sides of the seam. Skin
//    boundaries are still kept. Only the shadow pass draws these (first_welded;
//    LodOptions::weld_far_levels = false turns them off);
//  - every level is vertex-cache optimised, then one vertex order for all
//    levels is made vertex-fetch optimal for the coarsest level first (the
//    vertices it uses come first, then what the next finer level adds, ...).
//    The GPU buffer uses that order; Gpu::skinOnGpu maps it back, so `pose`
//    and every CPU-vs-GPU comparison still see the MeshData's numbering.
// CPU only: no GPU here, testable on its own.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/gpu/gpu.hpp"
#include "ossa/scene/components.hpp"

namespace ossa {

struct LodOptions {
  int max_levels = kMaxLodLevels;  ///< 1..kMaxLodLevels; 1: the full mesh only
  float ratio = 0.65f;             ///< triangles of level k+1 / level k asked of the simplifier
  float min_shrink = 0.85f;        ///< a level keeping more than this share of the previous one's triangles ends the chain
  bool weld_far_levels = true;     ///< once the seams stop the chain, go on with vertices at equal positions welded (depth-only levels)
  /// Error-driven refinement of each seam-kept level: rounds of locking the vertices farthest
  /// from the level's surface and simplifying again; the best level is kept (0: none). A
  /// large mesh gets fewer rounds (about 2^17 vertex-rounds per level).
  int refine_rounds = 6;
  /// Skin boundaries by influence set: the simplifier keeps apart vertices whose joints and
  /// weights (rounded to multiples of this) differ, then, for the levels that such seams stop
  /// short of their target, of twice the step, ..., and last by dominant joint only. 0: by
  /// dominant joint only.
  float influence_step = 0.25f;
  /// The simplifier sees the mesh in a test pose made from its skin: each joint turned by this
  /// many radians about its bind origin (each around an axis of its own), blended by the
  /// weights, so that it keeps what skinning bends; 0: the bind pose. The errors are measured
  /// in the bind pose and the clips' poses either way.
  float skin_bend = 1.0f;
  /// Posed copies of the mesh's positions (model space: after the bind-shape matrix, MeshData
  /// numbering) in sets, e.g. one set per clip of its model, each clip sampled a few times:
  /// each level's error is also taken over them (the largest distance of a vertex from the
  /// level's posed surface), over all and per set (MeshLod::set_error).
  std::vector<std::vector<std::vector<vec3>>> pose_sets;
  /// Set (by another thread) to stop early: the chain ends after the level being made, and
  /// the result is incomplete (a worker that is being shut down discards it). May be null.
  const std::atomic<bool>* cancel = nullptr;
};

/// A mesh's levels for the GPU and what each level costs in accuracy.
struct MeshLod {
  gpu::MeshLevels gpu;                        ///< index ranges per level and the GPU vertex order
  /// Per level, model units (level 0: 0), non-decreasing: the larger of meshopt's bound and the
  /// largest distance of a vertex from the level's surface, in the bind pose and in every pose of LodOptions::pose_sets.
  std::array<float, kMaxLodLevels> error{};
  /// Per set of LodOptions::pose_sets, the same error over the bind pose and that set's poses only.
  std::vector<std::array<float, kMaxLodLevels>> set_error;
  /// The same error over the bind pose only.
  std::array<float, kMaxLodLevels> bind_error{};
  int levels = 1;
  int first_welded = kMaxLodLevels;           ///< the first level made with UV seams welded (kMaxLodLevels: none); depth only
  /// How far the skin reaches from the joints that move it, model units (bind pose): the
  /// largest distance of a vertex from any joint it has weight on. A posed vertex is a blend
  /// of rigid motions of itself about those joints, so it lies within this distance of the
  /// box around the posed joints: the culling margin.
  float skin_margin = 0.0f;
};

/// Builds the levels of `mesh` (positions after the skin's bind-shape matrix).
/// A mesh without triangles gets one empty level.
MeshLod buildMeshLod(const MeshData& mesh, const LodOptions& options = {});

/// Measures the levels of a MeshLod against posed copies of its mesh's positions, one pose at
/// a time, so that no pose need be kept: per level, the largest distance of a vertex of the
/// full mesh from the level's posed surface (as buildMeshLod measures LodOptions::pose_sets).
/// What does not depend on the pose is made once, at construction. `mesh` must outlive it.
class LodMeter {
 public:
  LodMeter(const MeshData& mesh, const MeshLod& lod);
  ~LodMeter();
  LodMeter(LodMeter&&) noexcept;
  LodMeter& operator=(LodMeter&&) noexcept;
  /// Raises error[k] (k >= 1) to level k's distance with the mesh's vertices at `posed`
  /// (model space, MeshData numbering). A pose of another size is skipped.
  void add(std::span<const vec3> posed, std::array<float, kMaxLodLevels>& error);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The skin margin alone (see MeshLod::skin_margin).
float skinMargin(const MeshData& mesh);

/// The level to draw: the coarsest whose error, in pixels, stays within `max_pixels`,
/// with hysteresis around the level drawn last (`current`): a coarser level is taken only
/// once its error is below max_pixels x (1 - hysteresis), and the current one is kept while
/// its error stays below max_pixels x (1 + hysteresis). `error_px[k]` must not decrease with k.
int chooseLodLevel(std::span<const float> error_px, int current, float max_pixels, float hysteresis);

}  // namespace ossa
