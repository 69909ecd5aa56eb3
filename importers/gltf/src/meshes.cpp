// Mesh primitives into MeshData (one per primitive of every mesh instance):
// modes, indices, attributes, skin influences, morph targets.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "gltf_internal.hpp"

namespace ossa::gltf {
namespace {

std::optional<std::size_t> attribute(const Doc& doc, const json& attrs, const Ptr& at, const char* key) {
  const std::int64_t i = indexOf(doc, attrs, at, key, topArray(doc, "accessors").size(), "accessor", false);
  if (i < 0) return std::nullopt;
  return static_cast<std::size_t>(i);
}

/// Triangle list from a strip, a fan or a list (counter-clockwise kept per the spec's winding).
std::vector<std::uint32_t> triangulate(const std::vector<std::uint32_t>& idx, std::uint64_t mode) {
  std::vector<std::uint32_t> out;
  if (mode == 4) {
    out.assign(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(idx.size() / 3 * 3));
  } else if (mode == 5) {
    for (std::size_t i = 2; i < idx.size(); ++i) {
      if (i % 2 == 0) out.insert(out.end(), {idx[i - 2], idx[i - 1], idx[i]});
      else out.insert(out.end(), {idx[i - 1], idx[i - 2], idx[i]});
    }
  } else {
    for (std::size_t i = 2; i < idx.size(); ++i) out.insert(out.end(), {idx[0], idx[i - 1], idx[i]});
  }
  return out;
}

std::vector<std::uint32_t> readIndices(Doc& doc, const json& prim, const Ptr& at, std::size_t vertices, std::uint64_t mode) {
  std::vector<std::uint32_t> idx;
  const std::int64_t ia = indexOf(doc, prim, at, "indices", topArray(doc, "accessors").size(), "accessor", false);
  if (ia < 0) {
    idx.resize(vertices);
    for (std::size_t i = 0; i < vertices; ++i) idx[i] = static_cast<std::uint32_t>(i);
  } else {
    idx = readUints(doc, static_cast<std::size_t>(ia), at / "indices", {"SCALAR"}).values;
    for (std::size_t k = 0; k < idx.size(); ++k)
      if (idx[k] >= vertices)
        fail(doc, at / "indices", "index " + std::to_string(idx[k]) + " (element " + std::to_string(k) +
                                      ") is out of range (" + std::to_string(vertices) + " vertices)");
  }
  if (mode == 4 && idx.size() % 3 != 0) doc.warn(at.str() + ": " + std::to_string(idx.size() % 3) + " trailing indices are dropped");
  return triangulate(idx, mode);
}

template <class V>
std::vector<V> readAttribute(const Doc& doc, std::size_t index, const Ptr& at, std::string_view type, std::size_t count) {
  std::vector<V> out = readVectors<V>(doc, index, at, type);
  if (out.size() != count)
    fail(doc, at, "has " + std::to_string(out.size()) + " elements, POSITION has " + std::to_string(count));
  return out;
}

/// Every JOINTS_n/WEIGHTS_n set of a primitive, per file vertex, checked.
InfluenceData readInfluences(const Doc& doc, const json& attrs, const Ptr& at, std::size_t count, std::size_t skin_joints) {
  InfluenceData d;
  std::vector<UintData>& joints = d.joints;
  std::vector<FloatData>& weights = d.weights;
  for (int set = 0;; ++set) {
    const std::string jn = "JOINTS_" + std::to_string(set), wn = "WEIGHTS_" + std::to_string(set);
    const auto ja = attribute(doc, attrs, at, jn.c_str());
    const auto wa = attribute(doc, attrs, at, wn.c_str());
    if (!ja && !wa) break;
    if (!ja || !wa) fail(doc, at / (ja ? wn : jn), "is missing (" + (ja ? jn : wn) + " is present)");
    joints.push_back(readUints(doc, *ja, at / jn, {"VEC4"}));
    weights.push_back(readFloats(doc, *wa, at / wn, {"VEC4"}));
    if (joints.back().count != count || weights.back().count != count)
      fail(doc, at / jn, "joint/weight counts differ from POSITION's " + std::to_string(count));
    const std::vector<std::uint32_t>& jv = joints.back().values;
    const std::vector<float>& wv = weights.back().values;
    bool named = true;  // reduced without a branch per value; searched only when it fails
    for (std::size_t k = 0; k < jv.size(); ++k) named &= (wv[k] == 0.0f) | (jv[k] < skin_joints);
    for (std::size_t k = 0; !named && k < jv.size(); ++k)
      if (wv[k] != 0.0f && jv[k] >= skin_joints)
        fail(doc, at / jn, "vertex " + std::to_string(k / 4) + " names joint " + std::to_string(jv[k]) + " of a skin with " +
                               std::to_string(skin_joints) + " joints");
  }
  return d;
}

/// TANGENT: xyz normalised (a zero one is left for generateTangents' fallback), w taken as its sign.
std::vector<vec4> readTangents(const Doc& doc, std::size_t index, const Ptr& at, std::size_t count) {
  const FloatData t = readFloats(doc, index, at, {"VEC4"});
  if (t.count != count) fail(doc, at, "has " + std::to_string(t.count) + " elements, POSITION has " + std::to_string(count));
  std::vector<vec4> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    const vec3 xyz(t.values[4 * i], t.values[4 * i + 1], t.values[4 * i + 2]);
    const float len = std::sqrt(glm::dot(xyz, xyz));
    out[i] = vec4(len > 1e-20f ? xyz * (1.0f / len) : vec3(1, 0, 0), t.values[4 * i + 3] < 0.0f ? -1.0f : 1.0f);
  }
  return out;
}

void readAttributes(Doc& doc, const json& attrs, const Ptr& at, MeshData& m) {
  const auto pa = attribute(doc, attrs, at, "POSITION");
  if (!pa) fail(doc, at / "POSITION", "is missing");
  checkLimit(doc, "vertices", doc.vertices + accessorCount(doc, *pa, at / "POSITION"), "max_vertices", doc.options->limits.max_vertices);
  m.positions = readVectors<vec3>(doc, *pa, at / "POSITION", "VEC3");
  const std::size_t count = m.positions.size();
  doc.vertices += count;
  if (const auto na = attribute(doc, attrs, at, "NORMAL")) {
    m.normals = readAttribute<vec3>(doc, *na, at / "NORMAL", "VEC3", count);
    for (vec3& n : m.normals) {  // glm::normalize's arithmetic (v * (1 / sqrt(dot))), the root taken once
      const float len = std::sqrt(glm::dot(n, n));
      n = len > 1e-20f ? n * (1.0f / len) : vec3(0, 1, 0);
    }
  }
  if (const auto ta = attribute(doc, attrs, at, "TEXCOORD_0")) m.uvs = readAttribute<vec2>(doc, *ta, at / "TEXCOORD_0", "VEC2", count);
  if (const auto ta = attribute(doc, attrs, at, "TEXCOORD_1")) m.uvs1 = readAttribute<vec2>(doc, *ta, at / "TEXCOORD_1", "VEC2", count);
  if (const auto ta = attribute(doc, attrs, at, "TANGENT")) m.tangents = readTangents(doc, *ta, at / "TANGENT", count);
  if (const auto ca = attribute(doc, attrs, at, "COLOR_0")) {
    const FloatData c = readFloats(doc, *ca, at / "COLOR_0", {"VEC3", "VEC4"});
    if (c.count != count) fail(doc, at / "COLOR_0", "has " + std::to_string(c.count) + " elements, POSITION has " + std::to_string(count));
    m.colors.resize(count, vec4(1.0f));
    for (std::size_t i = 0; i < count; ++i)
      for (int k = 0; k < c.components; ++k) m.colors[i][k] = c.values[i * static_cast<std::size_t>(c.components) + static_cast<std::size_t>(k)];
  }
  m.source_positions = static_cast<std::uint32_t>(count);
  m.source_index.resize(count);
  for (std::size_t i = 0; i < count; ++i) m.source_index[i] = static_cast<std::uint32_t>(i);
}

/// One primitive; false when it is skipped (points, lines).
bool readPrimitive(Doc& doc, const json& prim, const Ptr& at, const SkinData* skin, const std::vector<std::int32_t>& channels,
                   std::int32_t node, MeshData& m) {
  const std::uint64_t mode = uintOf(doc, prim, at, "mode", 4);
  if (mode > 6) fail(doc, at / "mode", "mode " + std::to_string(mode) + " is not a glTF primitive mode");
  if (mode < 4) {
    doc.warn(at.str() + ": a primitive of points or lines (mode " + std::to_string(mode) + ") is skipped");
    return false;
  }
  const json* attrs = member(doc, prim, at, "attributes");
  if (!attrs || !attrs->is_object()) fail(doc, at / "attributes", "is missing or not an object");
  readAttributes(doc, *attrs, at / "attributes", m);
  m.indices = readIndices(doc, prim, at, m.positions.size(), mode);
  checkLimit(doc, "triangles", doc.triangles += m.indices.size() / 3, "max_triangles", doc.options->limits.max_triangles);
  if (m.normals.empty()) flatNormals(m);  // (drops the file's tangents, as the specification asks)
  if (m.tangents.empty()) normalMapTangents(doc, at, m);
  if (!channels.empty()) readMorphTargets(doc, prim, at, channels, m);
  const std::size_t skin_joints = skin ? skin->joints.size() : 0;
  if (skin && attrs->contains("JOINTS_0")) {
    m.skin = *skin;
    packInfluences(doc, m, readInfluences(doc, *attrs, at / "attributes", m.source_positions, skin_joints));
  } else {
    bindRigid(m, node);  // the shared layer (skin_influences.hpp)
  }
  return true;
}

/// The morph channels of one mesh instance: one per target, weights from the node, else the mesh.
std::vector<std::int32_t> makeChannels(Doc& doc, const json& node, const Ptr& np, const json& mesh, const Ptr& mp) {
  const json* prims = member(doc, mesh, mp, "primitives");
  const json* targets = prims && prims->is_array() && !prims->empty() ? member(doc, (*prims)[0], mp / "primitives" / 0, "targets") : nullptr;
  if (!targets || !targets->is_array() || targets->empty()) return {};
  const std::size_t n = targets->size();
  std::vector<double> w = numbersOf(doc, mesh, mp, "weights", std::vector<double>(n, 0.0), n);
  w = numbersOf(doc, node, np, "weights", w, n);
  const json* extras = member(doc, mesh, mp, "extras");
  const json* names = extras && extras->is_object() && extras->contains("targetNames") ? &(*extras)["targetNames"] : nullptr;
  std::vector<std::int32_t> channels;
  for (std::size_t t = 0; t < n; ++t) {
    std::string name = names && names->is_array() && t < names->size() && (*names)[t].is_string() ? (*names)[t].get<std::string>()
                                                                                                   : "target" + std::to_string(t);
    for (const MorphChannel& c : doc.asset->morph_channels)
      if (c.name == name) name += "@" + stringOf(doc, node, np, "name", np.str());
    channels.push_back(static_cast<std::int32_t>(doc.asset->morph_channels.size()));
    doc.asset->morph_channels.push_back({name, static_cast<float>(w[t])});
  }
  return channels;
}

void readInstance(Doc& doc, std::size_t node_index, std::map<std::size_t, SkinData>& skins) {
  const json& node = topArray(doc, "nodes")[node_index];
  const Ptr np = Ptr{} / "nodes" / node_index;
  const json& meshes = topArray(doc, "meshes");
  const auto mi = static_cast<std::size_t>(indexOf(doc, node, np, "mesh", meshes.size(), "mesh"));
  const Ptr mp = Ptr{} / "meshes" / mi;
  const std::int64_t si = indexOf(doc, node, np, "skin", topArray(doc, "skins").size(), "skin", false);
  const SkinData* skin = nullptr;
  if (si >= 0) {
    auto it = skins.find(static_cast<std::size_t>(si));
    if (it == skins.end()) it = skins.emplace(si, readSkin(doc, static_cast<std::size_t>(si), Ptr{} / "skins" / static_cast<std::size_t>(si))).first;
    skin = &it->second;
  }
  const std::vector<std::int32_t> channels = makeChannels(doc, node, np, meshes[mi], mp);
  doc.node_morph_channels[node_index] = channels;
  const json* prims = member(doc, meshes[mi], mp, "primitives");
  if (!prims || !prims->is_array() || prims->empty()) fail(doc, mp / "primitives", "a mesh needs a non-empty primitives array");
  const std::string base = stringOf(doc, meshes[mi], mp, "name", "mesh" + std::to_string(mi));
  for (std::size_t p = 0; p < prims->size(); ++p) {
    MeshData m;
    m.name = prims->size() > 1 ? base + "/" + std::to_string(p) : base;
    const Ptr pp = mp / "primitives" / p;
    m.material = static_cast<std::int32_t>(indexOf(doc, (*prims)[p], pp, "material", topArray(doc, "materials").size(), "material", false));
    if (!readPrimitive(doc, (*prims)[p], pp, skin, channels, doc.node_to_skeleton[node_index], m)) continue;
    doc.asset->meshes.push_back(std::move(m));
    checkDeadline(doc);
  }
}

}  // namespace

void readMeshes(Doc& doc) {
  doc.node_morph_channels.assign(topArray(doc, "nodes").size(), {});
  std::map<std::size_t, SkinData> skins;
  for (std::size_t n : sceneMeshNodes(doc)) readInstance(doc, n, skins);
  std::uint64_t joints = 0;
  for (bool j : doc.asset->skeleton.is_joint) joints += j ? 1 : 0;
  checkLimit(doc, "joints", joints, "max_joints", doc.options->limits.max_joints);
}

}  // namespace ossa::gltf
