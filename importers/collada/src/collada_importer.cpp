// The importer: reads <asset> (up axis, unit), materials, the scene graph,
// geometry and skin instances, animations; assembles the ModelAsset.
#include "ossa/collada/collada_importer.hpp"

#include <glm/gtc/matrix_access.hpp>

#include <algorithm>
#include <cstring>

#include "collada_internal.hpp"
#include "ossa/assets/mesh_builder.hpp"

namespace ossa {

std::string_view ColladaImporter::name() const { return "collada"; }

std::vector<std::string> ColladaImporter::extensions() const { return {".dae"}; }

bool ColladaImporter::sniff(std::string_view head) const { return head.find("<COLLADA") != std::string_view::npos; }

std::unique_ptr<Importer> makeColladaImporter() { return std::make_unique<ColladaImporter>(); }

namespace collada {
namespace {

Error withFile(const Doc& doc, Error e) {
  e.file = doc.file.string();
  return e;
}

mat4 affine(mat4 m) { return glm::row(m, 3, vec4(0, 0, 0, 1)); }

}  // namespace

std::string readConversion(Doc& doc) {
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
  if (pugi::xml_attribute m = a.child("unit").attribute("meter")) {
    float v = 1.0f;
    if (parseLooseFloat(m.value(), v) && v > 0.0f) {
      doc.unit = v;
    } else {
      doc.warn(std::string("unit meter='") + m.value() + "' is not a positive number; 1 is assumed");
    }
  }
  doc.A = glm::scale(mat4(1.0f), vec3(doc.unit)) * mat4(doc.C);
  doc.A_inv = glm::inverse(doc.A);
  return up;
}

namespace {

void readAsset(Doc& doc, ModelAsset& asset) {
  asset.up_axis = readConversion(doc);
  asset.unit_meter = doc.unit;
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

/// The state of assembling one ModelAsset from a document's scene.
struct Assembly {
  Doc& doc;
  Scene& scene;
  ModelAsset& asset;
  std::unordered_map<const void*, std::int32_t> materials;  ///< <material> -> ModelAsset::materials index
  JointResolver resolver;
  MeshBudget budget;         ///< instancing can multiply geometry: checked as each instance is built
  std::vector<mat4> world;   ///< per node: rest-pose world transform, engine space
  std::vector<bool> named;   ///< per node: a skin has given it its joint name
  std::vector<const Doc*> material_docs;  ///< documents whose materials are in `materials`
};

/// The ModelAsset material a primitive's symbol binds to (-1: the default). The
/// materials of an external document are read when one of them is first bound.
std::int32_t materialIndex(Assembly& as, const MaterialBinding& binding, std::string_view symbol) {
  const MaterialBinding::Entry* e = binding.find(symbol);
  if (!e || !e->material) return -1;
  Doc& owner = docOf(as.doc, e->material);
  if (std::find(as.material_docs.begin(), as.material_docs.end(), &owner) == as.material_docs.end()) {
    as.material_docs.push_back(&owner);
    as.materials.merge(readMaterials(owner, as.asset));
  }
  auto it = as.materials.find(e->material.internal_object());
  return it == as.materials.end() ? -1 : it->second;
}

/// No visual scene: every geometry hangs from one synthetic root node.
bool addSyntheticRoot(Doc& doc, Scene& scene) {
  if (!scene.nodes.empty()) return false;
  for (pugi::xml_node lib : childrenNamed(doc.root, "library_geometries"))
    for (pugi::xml_node g : childrenNamed(lib, "geometry")) scene.instances.push_back({g, 0});
  if (!scene.instances.empty()) {
    scene.nodes.push_back(SceneNode{});
    doc.warn("the document has no visual scene; its geometries are placed at the origin");
  }
  return true;
}

/// The skeleton (every scene node, engine space) and the nodes' rest world transforms.
std::vector<mat4> buildSkeleton(const Doc& doc, const Scene& scene, bool synthetic, SkeletonData& sk) {
  const std::size_t n = scene.nodes.size();
  sk.names.resize(n);
  sk.parents.resize(n);
  sk.rest.resize(n);
  sk.rest_matrix.resize(n);
  sk.is_joint.assign(n, false);
  std::vector<mat4> world(n);
  for (std::size_t i = 0; i < n; ++i) {
    const SceneNode& sn = scene.nodes[i];
    sk.names[i] = std::string(!sn.sid.empty() ? sn.sid : !sn.id.empty() ? sn.id : !sn.name.empty() ? sn.name : std::string_view(synthetic ? "root" : ""));
    if (sk.names[i].empty()) sk.names[i] = "node" + std::to_string(i);
    sk.parents[i] = sn.parent;
    sk.rest_matrix[i] = doc.matrix(affine(sn.local));
    sk.rest[i] = decompose(sk.rest_matrix[i]);
    world[i] = sn.parent >= 0 ? world[static_cast<std::size_t>(sn.parent)] * sk.rest_matrix[i] : sk.rest_matrix[i];
  }
  return world;
}

/// Counts built parts against the budget and the deadline; `where` is an element of `doc`.
Status account(Assembly& as, const Doc& doc, const std::vector<GeometryPart>& parts, pugi::xml_node where) {
  std::uint64_t vertices = 0, triangles = 0;
  for (const GeometryPart& p : parts) {
    vertices += p.mesh.positions.size();
    triangles += p.mesh.indices.size() / 3;
  }
  if (Status st = as.budget.add(vertices, triangles); !st) {
    if (st.error().code == Errc::limit) return withFile(as.doc, st.error());
    return doc.error(where, st.error().code, st.error().message);
  }
  if (as.doc.deadline.expired()) return importTimeError(as.doc.file, as.doc.options->limits.import_seconds);
  return {};
}

/// Builds a geometry's parts (in the geometry's own document) and counts them;
/// `where` is the instance, an element of `doc`.
Result<std::vector<GeometryPart>> buildCounted(Assembly& as, const Doc& doc, pugi::xml_node geometry, const MaterialBinding& binding,
                                               pugi::xml_node where) {
  auto parts = buildGeometry(docOf(as.doc, geometry), geometry, binding);
  if (!parts) return parts.error();
  OSSA_TRY(account(as, doc, *parts, where));
  return parts;
}

/// Static meshes: each part bound rigidly to the instance's node.
void addRigidParts(Assembly& as, std::vector<GeometryPart>& parts, const MaterialBinding& binding, std::int32_t node) {
  for (GeometryPart& part : parts) {
    part.mesh.material = materialIndex(as, binding, part.symbol);
    bindRigid(part.mesh, node);
    as.asset.meshes.push_back(std::move(part.mesh));
  }
}

/// <geometry> (synthetic root) or <instance_geometry>.
Status addGeometryInstance(Assembly& as, const SceneInstance& inst) {
  Doc& doc = docOf(as.doc, inst.xml);
  pugi::xml_node geometry = inst.xml;
  MaterialBinding binding;
  if (nameIs(inst.xml.name(), "instance_geometry")) {
    auto g = doc.ref(inst.xml, "url");
    if (!g) return g.error();
    geometry = *g;
    if (std::strcmp(geometry.name(), "geometry") != 0)
      return doc.error(inst.xml, Errc::invalid_data, std::string("instance_geometry refers to a <") + geometry.name() + ">");
    binding = readBinding(doc, inst.xml);
  }
  auto parts = buildCounted(as, doc, geometry, binding, inst.xml);
  if (!parts) return parts.error();
  addRigidParts(as, *parts, binding, inst.node);
  return {};
}

/// The skeleton roots an <instance_controller> names (<skeleton>#id</skeleton>).
std::vector<std::int32_t> skeletonRoots(Assembly& as, pugi::xml_node inst) {
  std::vector<std::int32_t> roots;
  for (pugi::xml_node s : childrenNamed(inst, "skeleton")) {
    std::string r = s.child_value();
    r.erase(0, r.find_first_not_of(" \t\r\n"));
    r.erase(r.find_last_not_of(" \t\r\n") + 1);
    // "#id", "id", or "file.dae#id" (a node instanced from another document)
    std::int32_t idx = as.resolver.pick(as.scene.by_id, std::string_view(r).substr(r.find('#') + 1), {}, true);
    if (idx < 0) as.doc.warn("instance_controller skeleton root '" + r + "' names no node; joints are searched in the whole scene");
    else roots.push_back(idx);
  }
  return roots;
}

/// The skeleton node of each skin joint; marks them as joints and names them.
/// `doc` holds the skin.
Result<std::vector<std::int32_t>> resolveJoints(Assembly& as, const Doc& doc, pugi::xml_node inst, const SkinInfo& skin) {
  const std::vector<std::int32_t> roots = skeletonRoots(as, inst);
  SkeletonData& sk = as.asset.skeleton;
  std::vector<std::int32_t> jointNodes(skin.joint_names.size());
  for (std::size_t j = 0; j < skin.joint_names.size(); ++j) {
    std::int32_t node = as.resolver.resolve(skin.joint_names[j], skin.idrefs, roots);
    if (node < 0)
      return doc.error(skin.skin.child("joints"), Errc::not_found,
                          "skin joint '" + std::string(skin.joint_names[j]) +
                              "' names no node (looked up by sid under the skeleton roots, then by id and by name)");
    jointNodes[j] = node;
    auto u = static_cast<std::size_t>(node);
    sk.is_joint[u] = true;
    if (!as.named[u]) {
      sk.names[u] = std::string(skin.joint_names[j]);
      as.named[u] = true;
    }
  }
  return jointNodes;
}

/// The SkinData of a controller instance (the skin in `doc`); `fallback` is the joint unweighted
/// vertices use (a joint on the controller's node, added when some vertex needs it).
Result<SkinData> skinData(Assembly& as, Doc& doc, const SkinInfo& skin, const PackedSkin& packed, std::vector<std::int32_t> joints,
                          std::int32_t node, const std::string& ctrlId, std::uint16_t& fallback) {
  SkinData sd;
  sd.joints = std::move(joints);
  for (const mat4& ib : skin.inverse_bind) sd.inverse_bind.push_back(doc.matrix(affine(ib)));
  sd.bind_shape = doc.matrix(affine(skin.bind_shape));
  fallback = 0;
  if (packed.unweighted > 0) {
    // Unweighted vertices stay at their bind-shape position and follow the
    // controller's node: a joint on that node whose inverse bind undoes its rest transform.
    fallback = static_cast<std::uint16_t>(sd.joints.size());
    sd.joints.push_back(node);
    sd.inverse_bind.push_back(glm::inverse(as.world[static_cast<std::size_t>(node)]));
    doc.warn("controller '" + ctrlId + "': " + std::to_string(packed.unweighted) +
                " vertices have no joint weight; they do not deform (bound rigidly to the controller's node)");
  }
  if (sd.joints.size() > 65535)
    return doc.error(skin.skin.child("joints"), Errc::unsupported, "a skin with more than 65535 joints is not supported");
  return sd;
}

/// A <skin> controller instance (inst in `idoc`): joints, the geometry (and its morph), packed influences.
Status addSkinInstance(Assembly& as, Doc& idoc, const SceneInstance& inst, pugi::xml_node controller, const SkinInfo& skin) {
  Doc& doc = docOf(as.doc, skin.skin);
  auto jointNodes = resolveJoints(as, doc, inst.xml, skin);
  if (!jointNodes) return jointNodes.error();
  MaterialBinding binding = readBinding(idoc, inst.xml);
  auto parts = buildCounted(as, idoc, skin.geometry, binding, inst.xml);
  if (!parts) return parts.error();
  if (skin.morph) OSSA_TRY(applyMorph(docOf(as.doc, skin.morph), skin.morph, binding, *parts, as.asset));
  const std::string ctrlId = controller.attribute("id").value();
  const std::size_t positions = parts->empty() ? 0 : parts->front().mesh.source_positions;
  if (!parts->empty() && skin.influences.vertexCount() != positions)
    return doc.error(skin.skin.child("vertex_weights"), Errc::invalid_data,
                        "<vertex_weights count=" + std::to_string(skin.influences.vertexCount()) + "> but the geometry has " +
                            std::to_string(positions) + " positions");
  // Per POSITION: the 4 largest influences, renormalised; or none (the fallback joint).
  const PackedSkin packed = packSkin(skin.influences);
  if (std::string w = influenceWarning("controller '" + ctrlId + "'", packed); !w.empty()) doc.warn(std::move(w));
  std::uint16_t fallback = 0;
  auto sd = skinData(as, doc, skin, packed, std::move(*jointNodes), inst.node, ctrlId, fallback);
  if (!sd) return sd.error();
  for (GeometryPart& part : *parts) {
    MeshData& m = part.mesh;
    m.material = materialIndex(as, binding, part.symbol);
    m.skin = *sd;
    applySkin(m, packed, fallback);
    as.asset.meshes.push_back(std::move(m));
  }
  return {};
}

/// <instance_controller>: a skin, or a <morph> on its own (a rigid mesh with blend shapes).
Status addControllerInstance(Assembly& as, const SceneInstance& inst) {
  Doc& doc = docOf(as.doc, inst.xml);
  auto c = doc.ref(inst.xml, "url");
  if (!c) return c.error();
  if (std::strcmp(c->name(), "controller") != 0)
    return doc.error(inst.xml, Errc::invalid_data, std::string("instance_controller refers to a <") + c->name() + ">");
  auto skin = readController(docOf(doc, *c), *c);
  if (!skin) return skin.error();
  if (skin->skin) return addSkinInstance(as, doc, inst, *c, *skin);
  MaterialBinding binding = readBinding(doc, inst.xml);
  auto parts = buildCounted(as, doc, skin->geometry, binding, inst.xml);
  if (!parts) return parts.error();
  OSSA_TRY(applyMorph(docOf(doc, skin->morph), skin->morph, binding, *parts, as.asset));
  addRigidParts(as, *parts, binding, inst.node);
  return {};
}

/// The last checks: the deadline and the asset's invariants.
Status finishAsset(Doc& doc, ModelAsset& asset) {
  if (doc.deadline.expired()) return importTimeError(doc.file, doc.options->limits.import_seconds);
  asset.warnings = std::move(doc.warnings);
  if (Status v = asset.validate(); !v) {
    Error e = v.error();
    e.file = doc.file.string();
    e.message = "imported data is inconsistent: " + e.message;
    return e;
  }
  return {};
}

/// True when some mesh has a triangle.
bool drawable(const ModelAsset& asset) {
  return std::any_of(asset.meshes.begin(), asset.meshes.end(), [](const MeshData& m) { return !m.indices.empty(); });
}

Result<ModelAsset> importDocument(Doc& doc) {
  ModelAsset asset;
  asset.format = "collada";
  asset.path = doc.file;
  readAsset(doc, asset);
  auto materials = readMaterials(doc, asset);

  if (doc.deadline.expired()) return importTimeError(doc.file, doc.options->limits.import_seconds);
  auto scene = buildScene(doc);
  if (!scene) return scene.error();
  const bool synthetic = addSyntheticRoot(doc, *scene);
  std::vector<mat4> world = buildSkeleton(doc, *scene, synthetic, asset.skeleton);
  Assembly as{doc,   *scene, asset, std::move(materials), JointResolver(*scene), MeshBudget(doc.options->limits),
              std::move(world), std::vector<bool>(scene->nodes.size(), false), {&doc}};
  for (const SceneInstance& inst : scene->instances) {
    if (nameIs(inst.xml.name(), "instance_controller")) OSSA_TRY(addControllerInstance(as, inst));
    else OSSA_TRY(addGeometryInstance(as, inst));
  }
  if (doc.deadline.expired()) return importTimeError(doc.file, doc.options->limits.import_seconds);
  if (doc.nonfinite_faces && !drawable(asset)) return *doc.nonfinite_faces;
  OSSA_TRY(readAnimations(doc, *scene, asset.skeleton, asset));
  OSSA_TRY(finishAsset(doc, asset));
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
  collada::DocSet documents;  // the external documents its references reach; outlives the import
  documents.addModel(doc);
  return collada::importDocument(doc);
}

}  // namespace ossa
