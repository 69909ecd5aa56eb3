// The scene graph: the instanced <visual_scene>, <node> transforms composed in
// document order, library_nodes reached through <instance_node> (cycles are an
// error). Traversal uses an explicit stack: depth never touches the C++ stack.
#include "collada_internal.hpp"

#include <cmath>
#include <cstring>

namespace ossa::collada {
namespace {

constexpr std::size_t kMaxNodes = 1'000'000;
constexpr std::size_t kMaxInstances = 100'000;

mat4 skewMatrix(float angleDeg, vec3 a, vec3 b) {
  // RenderMan/COLLADA skew: shifts along `b` proportionally to the distance along `a`.
  float lb = glm::length(b);
  if (!(lb > 0.0f)) return mat4(1.0f);
  vec3 n2 = b / lb;
  vec3 a1 = n2 * glm::dot(a, n2);
  vec3 a2 = a - a1;
  float la2 = glm::length(a2);
  if (!(la2 > 0.0f)) return mat4(1.0f);
  vec3 n1 = a2 / la2;
  float an1 = glm::dot(a, n1), an2 = glm::dot(a, n2);
  float ang = glm::radians(angleDeg);
  float rx = an1 * std::cos(ang) - an2 * std::sin(ang);
  float ry = an1 * std::sin(ang) + an2 * std::cos(ang);
  float alpha = (rx <= 0.0f || an1 == 0.0f) ? 0.0f : ry / rx - an2 / an1;
  mat4 m(1.0f);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[c][r] += alpha * n2[r] * n1[c];
  return m;
}

mat4 opMatrix(const TransformOp& op) {
  const float* v = op.v;
  switch (op.kind) {
    case OpKind::matrix: return rowMajor(v);
    case OpKind::translate: return glm::translate(mat4(1.0f), vec3(v[0], v[1], v[2]));
    case OpKind::scale: return glm::scale(mat4(1.0f), vec3(v[0], v[1], v[2]));
    case OpKind::rotate: {
      vec3 axis(v[0], v[1], v[2]);
      float l = glm::length(axis);
      if (!(l > 0.0f)) return mat4(1.0f);
      return glm::rotate(mat4(1.0f), glm::radians(v[3]), axis / l);
    }
    case OpKind::lookat: {
      vec3 eye(v[0], v[1], v[2]), at(v[3], v[4], v[5]), up(v[6], v[7], v[8]);
      if (glm::length(at - eye) <= 0.0f || glm::length(glm::cross(at - eye, up)) <= 0.0f)
        return glm::translate(mat4(1.0f), eye);
      return glm::inverse(glm::lookAt(eye, at, up));
    }
    case OpKind::skew: return skewMatrix(v[0], vec3(v[1], v[2], v[3]), vec3(v[4], v[5], v[6]));
  }
  return mat4(1.0f);
}

}  // namespace

mat4 composeOps(const std::vector<TransformOp>& ops) {
  mat4 m(1.0f);
  for (const TransformOp& op : ops) m = m * opMatrix(op);
  return m;
}

namespace {
Status readOps(Doc& doc, pugi::xml_node node, std::vector<TransformOp>& ops) {
  std::vector<float> vals;
  for (pugi::xml_node c : node.children()) {
    std::string_view n = c.name();
    OpKind kind;
    int size;
    if (n == "matrix") { kind = OpKind::matrix; size = 16; }
    else if (n == "translate") { kind = OpKind::translate; size = 3; }
    else if (n == "rotate") { kind = OpKind::rotate; size = 4; }
    else if (n == "scale") { kind = OpKind::scale; size = 3; }
    else if (n == "lookat") { kind = OpKind::lookat; size = 9; }
    else if (n == "skew") { kind = OpKind::skew; size = 7; }
    else continue;
    OSSA_TRY(parseFloats(doc, c, size, vals));
    TransformOp op{};
    op.kind = kind;
    op.sid = attr(c, "sid").value();
    op.size = size;
    std::copy(vals.begin(), vals.end(), op.v);
    ops.push_back(op);
  }
  return {};
}
}  // namespace

namespace {

/// A node still to be read, and its parent's index.
struct PendingNode {
  pugi::xml_node xml;
  std::int32_t parent;
};

/// The <visual_scene> the <scene> instantiates, else the first one (empty: none).
Result<pugi::xml_node> visualScene(Doc& doc) {
  if (pugi::xml_node ivs = doc.root.child("scene").child("instance_visual_scene")) return doc.ref(ivs, "url");
  return doc.root.child("library_visual_scenes").child("visual_scene");
}

/// Pushes the <node> and <instance_node> children of `parentXml` onto `stack`
/// (so they pop in document order); an instance_node of an ancestor is a cycle.
/// The children may be in another document (an external <node> or <visual_scene>).
Status pushChildren(Doc& model, const Scene& scene, pugi::xml_node parentXml, std::int32_t parentIndex,
                    std::vector<PendingNode>& stack, std::vector<pugi::xml_node>& kids) {
  Doc& doc = docOf(model, parentXml);
  kids.clear();
  for (pugi::xml_node c : parentXml.children()) {
    std::string_view n = c.name();
    if (n == "node") {
      kids.push_back(c);
    } else if (n == "instance_node") {
      auto target = doc.ref(c, "url");
      if (!target) return target.error();
      if (std::strcmp(target->name(), "node") != 0)
        return doc.error(c, Errc::invalid_data, std::string("instance_node refers to a <") + target->name() + ">, not a <node>");
      for (std::int32_t p = parentIndex; p >= 0; p = scene.nodes[static_cast<std::size_t>(p)].parent)
        if (scene.nodes[static_cast<std::size_t>(p)].xml == *target)
          return doc.error(c, Errc::invalid_data,
                           std::string("instance_node '") + attr(c, "url").value() + "' instantiates one of its own ancestors (a cycle)");
      kids.push_back(*target);
    }
  }
  for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back({*it, parentIndex});
  return {};
}

/// One node: its transform stack, rest transforms, id and the meshes it instantiates.
Status addNode(Doc& model, Scene& scene, const PendingNode& item) {
  Doc& doc = docOf(model, item.xml);
  if (scene.nodes.size() >= kMaxNodes)
    return doc.error(item.xml, Errc::invalid_data, "the scene instantiates more than " + std::to_string(kMaxNodes) + " nodes");
  SceneNode sn;
  sn.xml = item.xml;
  sn.parent = item.parent;
  sn.id = item.xml.attribute("id").value();
  sn.sid = item.xml.attribute("sid").value();
  sn.name = item.xml.attribute("name").value();
  OSSA_TRY(readOps(doc, item.xml, sn.ops));
  sn.local = composeOps(sn.ops);
  // An external document's node in the model's file space (its own unit and up axis).
  if (&doc != &model && doc.A != model.A) sn.local = model.A_inv * doc.A * sn.local * doc.A_inv * model.A;
  sn.world = item.parent >= 0 ? scene.nodes[static_cast<std::size_t>(item.parent)].world * sn.local : sn.local;
  const auto index = static_cast<std::int32_t>(scene.nodes.size());
  if (!sn.id.empty()) scene.by_id.emplace(sn.id, index);
  scene.nodes.push_back(std::move(sn));
  for (pugi::xml_node c : item.xml.children()) {
    std::string_view n = c.name();
    if (n != "instance_geometry" && n != "instance_controller") continue;
    if (scene.instances.size() >= kMaxInstances)
      return doc.error(c, Errc::invalid_data, "the scene instantiates more than " + std::to_string(kMaxInstances) + " meshes");
    scene.instances.push_back({c, index});
  }
  return {};
}

}  // namespace

Result<Scene> buildScene(Doc& doc) {
  Scene scene;
  auto vs = visualScene(doc);
  if (!vs) return vs.error();
  if (!*vs) return scene;
  std::vector<PendingNode> stack;  // explicit: deep hierarchies must not overflow the call stack
  std::vector<pugi::xml_node> kids;
  OSSA_TRY(pushChildren(doc, scene, *vs, -1, stack, kids));
  while (!stack.empty()) {
    const PendingNode item = stack.back();
    stack.pop_back();
    OSSA_TRY(addNode(doc, scene, item));
    OSSA_TRY(pushChildren(doc, scene, item.xml, static_cast<std::int32_t>(scene.nodes.size() - 1), stack, kids));
  }
  return scene;
}

}  // namespace ossa::collada
