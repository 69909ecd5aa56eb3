// The one place the glTF importer calls the shared mesh-building layer
// (engine/assets: skin_influences.hpp, mesh_builder.hpp): influence packing
// with its one warning per mesh, rigid binding, normals for a primitive
// without them (flat, as the glTF specification asks: each corner its own vertex),
// and tangents for a normal-mapped primitive without them (tangents.hpp).
#include "gltf_internal.hpp"
#include "ossa/assets/skin_influences.hpp"
#include "ossa/assets/tangents.hpp"

namespace ossa::gltf {

void packInfluences(Doc& doc, MeshData& mesh, const InfluenceData& raw) {
  std::vector<InfluenceSet> sets;
  for (std::size_t s = 0; s < raw.joints.size(); ++s) sets.push_back({raw.joints[s].values, raw.weights[s].values});
  const PackedSkin packed = packSkinSets(sets, mesh.source_positions);
  applySkin(mesh, packed, 0);  // vertex v takes the file vertex mesh.source_index[v]
  if (std::string w = influenceWarning("mesh '" + mesh.name + "'", packed); !w.empty()) doc.warn(std::move(w));
  if (packed.unweighted)
    doc.warn("mesh '" + mesh.name + "': " + std::to_string(packed.unweighted) + " vertices have no weight; bound to the skin's first joint");
}

void normalMapTangents(Doc& doc, const Ptr& at, MeshData& mesh) {
  if (mesh.material < 0) return;
  const TextureSlot& normal = doc.asset->materials[static_cast<std::size_t>(mesh.material)].normal;
  if (!normal.present()) return;
  if (!generateTangents(mesh, normal.uv.tex_coord))
    doc.warn(at.str() + ": the material's normal map reads TEXCOORD_" + std::to_string(normal.uv.tex_coord) +
             ", which the primitive lacks; no tangents, the normal map is not drawn");
}

void flatNormals(MeshData& mesh) {
  MeshData flat;
  const std::size_t n = mesh.indices.size();
  flat.positions.resize(n);
  flat.normals.resize(n);
  flat.source_index.resize(n);
  if (!mesh.uvs.empty()) flat.uvs.resize(n);
  if (!mesh.uvs1.empty()) flat.uvs1.resize(n);
  if (!mesh.colors.empty()) flat.colors.resize(n);
  flat.indices.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t v = mesh.indices[c];
    flat.positions[c] = mesh.positions[v];
    flat.source_index[c] = mesh.source_index[v];
    if (!mesh.uvs.empty()) flat.uvs[c] = mesh.uvs[v];
    if (!mesh.uvs1.empty()) flat.uvs1[c] = mesh.uvs1[v];
    if (!mesh.colors.empty()) flat.colors[c] = mesh.colors[v];
    flat.indices[c] = static_cast<std::uint32_t>(c);
  }
  for (std::size_t t = 0; t + 2 < n; t += 3) {
    const vec3 e = glm::cross(flat.positions[t + 1] - flat.positions[t], flat.positions[t + 2] - flat.positions[t]);
    const vec3 nrm = glm::length(e) > 1e-30f ? glm::normalize(e) : vec3(0.0f, 1.0f, 0.0f);
    flat.normals[t] = flat.normals[t + 1] = flat.normals[t + 2] = nrm;
  }
  mesh.positions = std::move(flat.positions);
  mesh.normals = std::move(flat.normals);
  mesh.uvs = std::move(flat.uvs);
  mesh.uvs1 = std::move(flat.uvs1);
  mesh.tangents.clear();  // the file's tangents go with its normals
  mesh.colors = std::move(flat.colors);
  mesh.source_index = std::move(flat.source_index);
  mesh.indices = std::move(flat.indices);
}

}  // namespace ossa::gltf
