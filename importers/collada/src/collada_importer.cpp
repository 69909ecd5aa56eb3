// The importer: reads <asset> (up axis, unit), materials, the scene graph,
// geometry and skin instances, animations; assembles the ModelAsset.
#include "ossa/collada/collada_importer.hpp"

#include <glm/gtc/matrix_access.hpp>

#include <algorithm>
#include <cstring>

#include "collada_internal.hpp"

namespace ossa {

std::string_view ColladaImporter::name() const { return "collada"; }

std::vector<std::string> ColladaImporter::extensions() const { return {".dae"}; }

bool ColladaImporter::sniff(std::string_view head) const { return head.find("<COLLADA") != std::string_view::npos; }

std::unique_ptr<Importer> makeColladaImporter() { return std::make_unique<ColladaImporter>(); }

namespace collada {
namespace {

/// A vertex's few influences, sorted stably in place: insertion sort, which
/// neither allocates nor calls out (std::stable_sort takes a temporary buffer
/// from the heap on every call); std::stable_sort above 16 (a hostile file).
template <class T, class Less>
void smallStableSort(std::vector<T>& v, Less less) {
  if (v.size() > 16) {
    std::stable_sort(v.begin(), v.end(), less);
    return;
  }
  for (std::size_t i = 1; i < v.size(); ++i) {
    T x = v[i];
    std::size_t j = i;
    for (; j > 0 && less(x, v[j - 1]); --j) v[j] = v[j - 1];
    v[j] = x;
  }
}

Error withFile(const Doc& doc, Error e) {
  e.file = doc.file.string();
  return e;
}

mat4 affine(mat4 m) { return glm::row(m, 3, vec4(0, 0, 0, 1)); }

void readAsset(Doc& doc, ModelAsset& asset) {
  pugi::xml_node a = doc.root.child("asset");
  std::string up = a.child("up_axis").child_value();
  up.erase(0, up.find_first_not_of(" \t\r\n"));
  up.erase(up.find_last_not_of(" \t\r\n") + 1);
  if (up.empty()) up = "Y_UP";
  if (up == "Z_UP") {
    doc.C = mat3(vec3(1, 0, 0), vec3(0, 0, -1), vec3(0, 1, 0));  // (x, y, z) -> (x, z, -y)
  } else if (up == "X_UP") {
    doc.C = mat3(vec3(0, 1, 0), vec3(-1, 0, 0), vec3(0, 0, 1));  // (x, y, z) -> (-y, x, z)
  } else if (up != "Y_UP") {
    doc.warn("unknown up_axis '" + up + "'; Y_UP is assumed");
    up = "Y_UP";
  }
  asset.up_axis = up;
  if (pugi::xml_attribute m = a.child("unit").attribute("meter")) {
    float v = 1.0f;
    if (parseLooseFloat(m.value(), v) && v > 0.0f) {
      doc.unit = v;
    } else {
      doc.warn(std::string("unit meter='") + m.value() + "' is not a positive number; 1 is assumed");
    }
  }
  asset.unit_meter = doc.unit;
  doc.A = glm::scale(mat4(1.0f), vec3(doc.unit)) * mat4(doc.C);
  doc.A_inv = glm::inverse(doc.A);
}

/// Finds skeleton nodes for the joint names of a skin.
struct JointResolver {
  const Scene& scene;
  std::vector<std::int32_t> subtree_end;
  std::unordered_multimap<std::string_view, std::int32_t> by_sid, by_name;

  explicit JointResolver(const Scene& s) : scene(s) {
    const auto n = static_cast<std::int32_t>(s.nodes.size());
    subtree_end.resize(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n; ++i) subtree_end[static_cast<std::size_t>(i)] = i + 1;
    for (std::int32_t i = n - 1; i >= 0; --i) {
      std::int32_t p = s.nodes[static_cast<std::size_t>(i)].parent;
      if (p >= 0) subtree_end[static_cast<std::size_t>(p)] = std::max(subtree_end[static_cast<std::size_t>(p)], subtree_end[static_cast<std::size_t>(i)]);
    }
    for (std::int32_t i = 0; i < n; ++i) {
      const SceneNode& sn = s.nodes[static_cast<std::size_t>(i)];
      if (!sn.sid.empty()) by_sid.emplace(sn.sid, i);
      if (!sn.name.empty()) by_name.emplace(sn.name, i);
    }
  }
  bool under(std::int32_t node, const std::vector<std::int32_t>& roots) const {
    if (roots.empty()) return true;
    for (std::int32_t r : roots)
      if (node >= r && node < subtree_end[static_cast<std::size_t>(r)]) return true;
    return false;
  }
  std::int32_t pick(const std::unordered_multimap<std::string_view, std::int32_t>& map, std::string_view key,
                    const std::vector<std::int32_t>& roots, bool anywhere) const {
    auto range = map.equal_range(key);
    std::int32_t best = -1, any = -1;
    for (auto it = range.first; it != range.second; ++it) {
      if (under(it->second, roots) && (best < 0 || it->second < best)) best = it->second;
      if (any < 0 || it->second < any) any = it->second;
    }
    return best >= 0 ? best : (anywhere ? any : -1);
  }
  std::int32_t resolve(std::string_view joint, bool idref, const std::vector<std::int32_t>& roots) const {
    if (idref) {
      if (std::int32_t i = pick(scene.by_id, joint, roots, true); i >= 0) return i;
    }
    if (std::int32_t i = pick(by_sid, joint, roots, false); i >= 0) return i;
    if (std::int32_t i = pick(scene.by_id, joint, roots, true); i >= 0) return i;
    if (std::int32_t i = pick(by_name, joint, roots, true); i >= 0) return i;
    return pick(by_sid, joint, roots, true);
  }
};

std::int32_t materialIndex(const MaterialBinding& binding, std::string_view symbol,
                           const std::unordered_map<const void*, std::int32_t>& materials) {
  const MaterialBinding::Entry* e = binding.find(symbol);
  if (!e || !e->material) return -1;
  auto it = materials.find(e->material.internal_object());
  return it == materials.end() ? -1 : it->second;
}

void makeRigid(MeshData& m, std::int32_t node) {
  m.skin = SkinData{};
  m.skin.joints = {node};
  m.skin.inverse_bind = {mat4(1.0f)};
  m.skin.rigid = true;
  m.joints.assign(m.positions.size(), u16vec4(0));
  m.weights.assign(m.positions.size(), vec4(1, 0, 0, 0));
  m.max_influences = m.positions.empty() ? 0 : 1;
}

Result<ModelAsset> importDocument(Doc& doc) {
  ModelAsset asset;
  asset.format = "collada";
  asset.path = doc.file;
  readAsset(doc, asset);
  auto materials = readMaterials(doc, asset);

  if (doc.deadline.expired()) return importTimeError(doc.file, doc.options->limits.import_seconds);
  auto sceneR = buildScene(doc);
  if (!sceneR) return sceneR.error();
  Scene& scene = *sceneR;
  // No visual scene: every geometry hangs from one synthetic root node.
  const bool synthetic = scene.nodes.empty();
  if (synthetic) {
    for (pugi::xml_node lib : childrenNamed(doc.root, "library_geometries"))
      for (pugi::xml_node g : childrenNamed(lib, "geometry")) scene.instances.push_back({g, 0});
    if (!scene.instances.empty()) {
      scene.nodes.push_back(SceneNode{});
      doc.warn("the document has no visual scene; its geometries are placed at the origin");
    }
  }

  SkeletonData& sk = asset.skeleton;
  const std::size_t n = scene.nodes.size();
  sk.names.resize(n);
  sk.parents.resize(n);
  sk.rest.resize(n);
  sk.rest_matrix.resize(n);
  sk.is_joint.assign(n, false);
  std::vector<mat4> worldEngine(n);
  for (std::size_t i = 0; i < n; ++i) {
    const SceneNode& sn = scene.nodes[i];
    sk.names[i] = std::string(!sn.sid.empty() ? sn.sid : !sn.id.empty() ? sn.id : !sn.name.empty() ? sn.name : std::string_view(synthetic ? "root" : ""));
    if (sk.names[i].empty()) sk.names[i] = "node" + std::to_string(i);
    sk.parents[i] = sn.parent;
    sk.rest_matrix[i] = doc.matrix(affine(sn.local));
    sk.rest[i] = decompose(sk.rest_matrix[i]);
    worldEngine[i] = sn.parent >= 0 ? worldEngine[static_cast<std::size_t>(sn.parent)] * sk.rest_matrix[i] : sk.rest_matrix[i];
  }
  std::vector<bool> named(n, false);

  JointResolver resolver(scene);
  // Instancing can multiply geometry: bound the output by what a sane model holds,
  // and by the caller's limits, as soon as each instance is built.
  constexpr std::size_t kMaxTotalVertices = 64'000'000;
  const ImportLimits& limits = doc.options->limits;
  std::size_t totalVertices = 0, vertices = 0, triangles = 0;
  auto account = [&](const std::vector<GeometryPart>& parts, pugi::xml_node where) -> Status {
    for (const GeometryPart& p : parts) {
      vertices += p.mesh.positions.size();
      triangles += p.mesh.indices.size() / 3;
    }
    totalVertices = vertices + triangles;
    if (totalVertices > kMaxTotalVertices)
      return doc.error(where, Errc::invalid_data,
                       "the scene instantiates more than " + std::to_string(kMaxTotalVertices) + " vertices and triangles in all");
    if (limits.max_vertices > 0 && vertices > limits.max_vertices)
      return withFile(doc, limitError("vertices (so far)", vertices, "max_vertices", limits.max_vertices));
    if (limits.max_triangles > 0 && triangles > limits.max_triangles)
      return withFile(doc, limitError("triangles (so far)", triangles, "max_triangles", limits.max_triangles));
    if (doc.deadline.expired()) return importTimeError(doc.file, limits.import_seconds);
    return {};
  };
  for (const SceneInstance& inst : scene.instances) {
    std::string_view kind = inst.xml.name();
    if (kind == "geometry" || kind == "instance_geometry") {
      pugi::xml_node geometry = inst.xml;
      MaterialBinding binding;
      if (kind == "instance_geometry") {
        auto g = doc.ref(inst.xml, "url");
        if (!g) return g.error();
        geometry = *g;
        if (std::strcmp(geometry.name(), "geometry") != 0)
          return doc.error(inst.xml, Errc::invalid_data, std::string("instance_geometry refers to a <") + geometry.name() + ">");
        binding = readBinding(doc, inst.xml);
      }
      auto parts = buildGeometry(doc, geometry, binding);
      if (!parts) return parts.error();
      OSSA_TRY(account(*parts, inst.xml));
      for (GeometryPart& part : *parts) {
        part.mesh.material = materialIndex(binding, part.symbol, materials);
        makeRigid(part.mesh, inst.node);
        asset.meshes.push_back(std::move(part.mesh));
      }
      continue;
    }

    // instance_controller
    auto c = doc.ref(inst.xml, "url");
    if (!c) return c.error();
    if (std::strcmp(c->name(), "controller") != 0)
      return doc.error(inst.xml, Errc::invalid_data, std::string("instance_controller refers to a <") + c->name() + ">");
    auto skinR = readController(doc, *c);
    if (!skinR) return skinR.error();
    SkinInfo& skin = *skinR;
    if (!skin.skin) {  // a <morph> on its own: a rigid mesh with blend shapes
      MaterialBinding binding = readBinding(doc, inst.xml);
      auto parts = buildGeometry(doc, skin.geometry, binding);
      if (!parts) return parts.error();
      OSSA_TRY(account(*parts, inst.xml));
      OSSA_TRY(applyMorph(doc, skin.morph, binding, *parts, asset));
      for (GeometryPart& part : *parts) {
        part.mesh.material = materialIndex(binding, part.symbol, materials);
        makeRigid(part.mesh, inst.node);
        asset.meshes.push_back(std::move(part.mesh));
      }
      continue;
    }
    std::vector<std::int32_t> roots;
    for (pugi::xml_node s : childrenNamed(inst.xml, "skeleton")) {
      std::string r = s.child_value();
      r.erase(0, r.find_first_not_of(" \t\r\n"));
      r.erase(r.find_last_not_of(" \t\r\n") + 1);
      std::int32_t idx = resolver.pick(scene.by_id, std::string_view(r).substr(r.starts_with('#') ? 1 : 0), {}, true);
      if (idx < 0) doc.warn("instance_controller skeleton root '" + r + "' names no node; joints are searched in the whole scene");
      else roots.push_back(idx);
    }
    std::vector<std::int32_t> jointNodes(skin.joint_names.size());
    pugi::xml_node jointsElem = skin.skin.child("joints");
    for (std::size_t j = 0; j < skin.joint_names.size(); ++j) {
      std::int32_t node = resolver.resolve(skin.joint_names[j], skin.idrefs, roots);
      if (node < 0)
        return doc.error(jointsElem, Errc::not_found,
                         "skin joint '" + std::string(skin.joint_names[j]) +
                             "' names no node (looked up by sid under the skeleton roots, then by id and by name)");
      jointNodes[j] = node;
      auto u = static_cast<std::size_t>(node);
      sk.is_joint[u] = true;
      if (!named[u]) {
        sk.names[u] = std::string(skin.joint_names[j]);
        named[u] = true;
      }
    }

    MaterialBinding binding = readBinding(doc, inst.xml);
    auto parts = buildGeometry(doc, skin.geometry, binding);
    if (!parts) return parts.error();
    OSSA_TRY(account(*parts, inst.xml));
    if (skin.morph) OSSA_TRY(applyMorph(doc, skin.morph, binding, *parts, asset));
    const std::string ctrlId = c->attribute("id").value();
    std::size_t positions = 0;
    if (!parts->empty()) positions = parts->front().mesh.source_positions;
    if (!parts->empty() && skin.first.size() - 1 != positions)
      return doc.error(skin.skin.child("vertex_weights"), Errc::invalid_data,
                       "<vertex_weights count=" + std::to_string(skin.first.size() - 1) + "> but the geometry has " +
                           std::to_string(positions) + " positions");
    std::size_t over4 = 0, unweighted = 0;
    // Per POSITION: the 4 largest influences, renormalised; or none (rigid).
    struct Packed {
      u16vec4 j{0};
      vec4 w{0.0f};
      int count = 0;
    };
    std::vector<Packed> packed(positions);
    std::vector<Influence> tmp, merged;  // reused for every position
    for (std::size_t p = 0; p < positions; ++p) {
      tmp.assign(skin.influences.begin() + skin.first[p], skin.influences.begin() + skin.first[p + 1]);
      // Merge repeated joints, drop non-positive weights and bind-shape (-1) entries.
      smallStableSort(tmp, [](const Influence& a, const Influence& b) { return a.joint < b.joint; });
      merged.clear();
      for (const Influence& in : tmp) {
        if (in.joint < 0 || !(in.weight > 0.0f)) continue;
        if (!merged.empty() && merged.back().joint == in.joint) merged.back().weight += in.weight;
        else merged.push_back(in);
      }
      smallStableSort(merged, [](const Influence& a, const Influence& b) { return a.weight > b.weight; });
      if (merged.size() > static_cast<std::size_t>(kMaxInfluences)) {
        ++over4;
        merged.resize(kMaxInfluences);
      }
      float sum = 0.0f;
      for (const Influence& in : merged) sum += in.weight;
      if (merged.empty() || !(sum > 0.0f)) {
        ++unweighted;
        continue;
      }
      Packed& pk = packed[p];
      pk.count = static_cast<int>(merged.size());
      for (std::size_t k = 0; k < merged.size(); ++k) {
        pk.j[static_cast<int>(k)] = static_cast<std::uint16_t>(merged[k].joint);
        pk.w[static_cast<int>(k)] = merged[k].weight / sum;
      }
    }
    if (over4 > 0)
      doc.warn("controller '" + ctrlId + "': " + std::to_string(over4) +
               " vertices have more than 4 influences; the 4 largest are kept and renormalised");
    SkinData sd;
    sd.joints = jointNodes;
    for (const mat4& ib : skin.inverse_bind) sd.inverse_bind.push_back(doc.matrix(affine(ib)));
    sd.bind_shape = doc.matrix(affine(skin.bind_shape));
    std::uint16_t rigidJoint = 0;
    if (unweighted > 0) {
      // Unweighted vertices stay at their bind-shape position and follow the
      // controller's node: a joint on that node whose inverse bind undoes its rest transform.
      rigidJoint = static_cast<std::uint16_t>(sd.joints.size());
      sd.joints.push_back(inst.node);
      sd.inverse_bind.push_back(glm::inverse(worldEngine[static_cast<std::size_t>(inst.node)]));
      doc.warn("controller '" + ctrlId + "': " + std::to_string(unweighted) +
               " vertices have no joint weight; they do not deform (bound rigidly to the controller's node)");
    }
    if (sd.joints.size() > 65535) return doc.error(jointsElem, Errc::unsupported, "a skin with more than 65535 joints is not supported");
    for (GeometryPart& part : *parts) {
      MeshData& m = part.mesh;
      m.material = materialIndex(binding, part.symbol, materials);
      m.skin = sd;
      m.joints.resize(m.positions.size());
      m.weights.resize(m.positions.size());
      m.max_influences = 0;
      for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const Packed& pk = packed[m.source_index[v]];
        if (pk.count == 0) {
          m.joints[v] = u16vec4(rigidJoint, 0, 0, 0);
          m.weights[v] = vec4(1, 0, 0, 0);
          m.max_influences = std::max(m.max_influences, 1);
        } else {
          m.joints[v] = pk.j;
          m.weights[v] = pk.w;
          m.max_influences = std::max(m.max_influences, pk.count);
        }
      }
      asset.meshes.push_back(std::move(m));
    }
  }

  if (doc.deadline.expired()) return importTimeError(doc.file, limits.import_seconds);
  OSSA_TRY(readAnimations(doc, scene, sk, asset));
  if (doc.deadline.expired()) return importTimeError(doc.file, limits.import_seconds);
  asset.warnings = std::move(doc.warnings);
  if (Status v = asset.validate(); !v) {
    Error e = v.error();
    e.file = doc.file.string();
    e.message = "imported data is inconsistent: " + e.message;
    return e;
  }
  return asset;
}

}  // namespace
}  // namespace collada

Result<ModelAsset> ColladaImporter::import(const std::filesystem::path& path, const ImportOptions& options) const {
  collada::Doc doc;
  doc.file = path;
  doc.options = &options;
  doc.deadline = Deadline::after(options.limits.import_seconds);
  OSSA_TRY(collada::loadDocument(doc));
  return collada::importDocument(doc);
}

}  // namespace ossa
