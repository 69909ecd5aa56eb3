// Morph targets (POSITION and NORMAL deltas) as sparse MorphTargets, the path
// COLLADA morphs take (docs/collada.md "Morph targets").
#include "gltf_internal.hpp"

namespace ossa::gltf {
namespace {

std::vector<vec3> deltas(const Doc& doc, const json& target, const Ptr& at, const char* key, std::size_t count) {
  const std::int64_t a = indexOf(doc, target, at, key, topArray(doc, "accessors").size(), "accessor", false);
  if (a < 0) return {};
  const FloatData d = readFloats(doc, static_cast<std::size_t>(a), at / key, {"VEC3"});
  if (d.count != count)
    fail(doc, at / key, "has " + std::to_string(d.count) + " elements, POSITION has " + std::to_string(count));
  std::vector<vec3> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = vec3(d.values[i * 3], d.values[i * 3 + 1], d.values[i * 3 + 2]);
  return out;
}

}  // namespace

void readMorphTargets(const Doc& doc, const json& prim, const Ptr& at, const std::vector<std::int32_t>& channels,
                      MeshData& mesh) {
  const json* targets = member(doc, prim, at, "targets");
  if (!targets) return;
  if (!targets->is_array() || targets->size() != channels.size())
    fail(doc, at / "targets", "has " + std::to_string(targets->is_array() ? targets->size() : 0) +
                                  " targets; the mesh's first primitive has " + std::to_string(channels.size()));
  const std::size_t n = mesh.source_positions;  // deltas are per file vertex; engine vertex v is file vertex source_index[v]
  for (std::size_t t = 0; t < channels.size(); ++t) {
    const Ptr tp = at / "targets" / t;
    const std::vector<vec3> dp = deltas(doc, (*targets)[t], tp, "POSITION", n);
    const std::vector<vec3> dn = deltas(doc, (*targets)[t], tp, "NORMAL", n);
    MorphTarget mt;
    mt.name = doc.asset->morph_channels[static_cast<std::size_t>(channels[t])].name;
    mt.channel = channels[t];
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const std::uint32_t f = mesh.source_index[v];
      const vec3 p = dp.empty() ? vec3(0.0f) : dp[f], q = dn.empty() ? vec3(0.0f) : dn[f];
      if (p == vec3(0.0f) && q == vec3(0.0f)) continue;
      mt.vertices.push_back(static_cast<std::uint32_t>(v));
      mt.delta_positions.push_back(p);
      mt.delta_normals.push_back(q);
    }
    mesh.morph_targets.push_back(std::move(mt));
  }
}

}  // namespace ossa::gltf
