// The one place the glTF importer builds mesh data that every importer needs
// (influence packing, rigid binding, smooth normals). These move onto the
// shared mesh-building layer in engine/assets once it lands (issue 15 §1).
#include <algorithm>

#include "gltf_internal.hpp"

namespace ossa::gltf {

void packInfluences(Doc& doc, MeshData& mesh, const std::vector<std::vector<std::pair<std::uint32_t, float>>>& influences) {
  const std::size_t n = mesh.positions.size();
  mesh.joints.assign(n, u16vec4(0));
  mesh.weights.assign(n, vec4(0.0f));
  mesh.max_influences = 0;
  std::size_t over = 0, empty = 0;
  std::vector<std::pair<std::uint32_t, float>> inf;
  for (std::size_t v = 0; v < n; ++v) {
    inf.clear();
    for (const auto& [j, w] : influences[v]) {  // merge duplicate joints
      auto it = std::find_if(inf.begin(), inf.end(), [&](const auto& p) { return p.first == j; });
      if (it == inf.end()) inf.emplace_back(j, w);
      else it->second += w;
    }
    std::sort(inf.begin(), inf.end(), [](const auto& a, const auto& b) { return a.second > b.second || (a.second == b.second && a.first < b.first); });
    if (inf.size() > 4) ++over, inf.resize(4);
    float sum = 0.0f;
    for (const auto& p : inf) sum += p.second;
    if (inf.empty() || sum <= 0.0f) {
      ++empty;
      inf.assign(1, {0u, 1.0f});
      sum = 1.0f;
    }
    for (std::size_t k = 0; k < inf.size(); ++k) {
      mesh.joints[v][static_cast<int>(k)] = static_cast<std::uint16_t>(inf[k].first);
      mesh.weights[v][static_cast<int>(k)] = inf[k].second / sum;
    }
    mesh.max_influences = std::max(mesh.max_influences, static_cast<int>(inf.size()));
  }
  if (over) doc.warn("mesh '" + mesh.name + "': " + std::to_string(over) + " vertices have more than 4 influences; the 4 largest are kept, renormalised");
  if (empty) doc.warn("mesh '" + mesh.name + "': " + std::to_string(empty) + " vertices have no weight; bound to the skin's first joint");
}

void bindRigid(MeshData& mesh, std::int32_t node) {
  mesh.skin = SkinData{};
  mesh.skin.joints = {node};
  mesh.skin.inverse_bind = {mat4{1.0f}};
  mesh.skin.rigid = true;
  mesh.joints.assign(mesh.positions.size(), u16vec4(0));
  mesh.weights.assign(mesh.positions.size(), vec4(1.0f, 0.0f, 0.0f, 0.0f));
  mesh.max_influences = 1;
}

void smoothNormals(MeshData& mesh) {
  mesh.normals.assign(mesh.positions.size(), vec3(0.0f));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    const vec3 n = glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    mesh.normals[a] += n, mesh.normals[b] += n, mesh.normals[c] += n;
  }
  for (vec3& n : mesh.normals) n = glm::length(n) > 1e-30f ? glm::normalize(n) : vec3(0.0f, 1.0f, 0.0f);
}

}  // namespace ossa::gltf
