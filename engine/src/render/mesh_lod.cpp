// Levels of detail with meshoptimizer (see the header for the choices).
#include "ossa/render/mesh_lod.hpp"

#include <meshoptimizer.h>

#include <algorithm>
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

SkinSplit splitBySkin(const MeshData& mesh, const std::vector<std::uint32_t>& indices, const std::vector<vec3>& positions) {
  const std::vector<std::uint32_t> dom = dominantJoints(mesh);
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
    const std::uint32_t a = dom[indices[t]], b = dom[indices[t + 1]], c = dom[indices[t + 2]];
    const std::uint32_t joint = (b == c && a != b) ? b : a;
    for (int k = 0; k < 3; ++k) split.indices.push_back(copyOf(indices[t + std::size_t(k)], joint));
  }
  return split;
}

/// One simplified level with about `ratio` of the triangles, in the mesh's vertex numbering;
/// `error` gets meshopt's relative error.
std::vector<std::uint32_t> simplifyLevel(const SkinSplit& split, float ratio, float& error) {
  std::vector<std::uint32_t> out(split.indices.size());
  const std::size_t target = std::size_t(float(split.indices.size() / 3) * ratio) * 3;
  error = 0.0f;
  const std::size_t n = meshopt_simplify(out.data(), split.indices.data(), split.indices.size(), &split.positions[0].x,
                                         split.positions.size(), sizeof(vec3), target, 1.0f, 0, &error);
  out.resize(n);
  for (std::uint32_t& i : out) i = split.original[i];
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
  std::vector<std::vector<std::uint32_t>> levels{mesh.indices};
  if (vcount > 0 && mesh.indices.size() >= 3) {
    const float scale = meshopt_simplifyScale(&model[0].x, vcount, sizeof(vec3));
    // First with the mesh's UV and normal seams; once that stops shrinking, the far levels
    // weld vertices at equal positions (one of them stands for all, UVs included).
    std::vector<std::uint32_t> welded(mesh.indices.size());
    meshopt_generateShadowIndexBuffer(welded.data(), mesh.indices.data(), mesh.indices.size(), &model[0].x, vcount,
                                      sizeof(vec3), sizeof(vec3));
    const SkinSplit seams = splitBySkin(mesh, mesh.indices, model);
    const SkinSplit far = options.weld_far_levels ? splitBySkin(mesh, welded, model) : seams;
    const int max_levels = std::clamp(options.max_levels, 1, kMaxLodLevels);
    float ratio = 1.0f;
    bool welding = false;
    for (int k = 1; k < max_levels; ++k) {
      ratio *= options.ratio;
      float e = 0.0f;
      std::vector<std::uint32_t> next = simplifyLevel(welding ? far : seams, ratio, e);
      // Seams kept, meshopt stops short of the target (it ends with large collapses): weld from here on.
      const float target = ratio * float(mesh.indices.size());
      if (!welding && options.weld_far_levels && float(next.size()) > 1.1f * target) {
        welding = true;
        lod.first_welded = k;
        next = simplifyLevel(far, ratio, e);
      }
      if (next.empty() || float(next.size()) > options.min_shrink * float(levels.back().size())) break;
      lod.error[std::size_t(k)] = std::max(e * scale, lod.error[std::size_t(k - 1)]);
      levels.push_back(std::move(next));
    }
    if (lod.first_welded >= int(levels.size())) lod.first_welded = kMaxLodLevels;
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
