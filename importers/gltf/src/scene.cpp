// Nodes (TRS or matrix) into SkeletonData parent before child, with cycles and
// two-parent nodes refused without recursion; the scene shown; skins.
#include <algorithm>
#include <unordered_set>

#include "gltf_internal.hpp"

namespace ossa::gltf {
namespace {

/// parent[i] of every node, checking the children lists.
std::vector<std::int64_t> parentsOf(const Doc& doc, const json& nodes) {
  std::vector<std::int64_t> parent(nodes.size(), -1);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Ptr at = Ptr{} / "nodes" / i;
    const json* children = member(doc, nodes[i], at, "children");
    if (!children) continue;
    if (!children->is_array()) fail(doc, at / "children", "is not an array");
    for (std::size_t k = 0; k < children->size(); ++k) {
      const json& c = (*children)[k];
      if (!c.is_number_unsigned() || c.get<std::uint64_t>() >= nodes.size())
        fail(doc, at / "children" / k, "is not the index of a node (" + std::to_string(nodes.size()) + " nodes)");
      const auto child = c.get<std::size_t>();
      if (child == i) fail(doc, at / "children" / k, "node " + std::to_string(i) + " is its own child (a node cycle)");
      if (parent[child] >= 0)
        fail(doc, at / "children" / k, "node " + std::to_string(child) + " has two parents (nodes " +
                                           std::to_string(parent[child]) + " and " + std::to_string(i) + ")");
      parent[child] = static_cast<std::int64_t>(i);
    }
  }
  return parent;
}

/// Fails when following parents from some node comes back to it (iterative, O(n)).
void checkCycles(const Doc& doc, const std::vector<std::int64_t>& parent) {
  std::vector<std::uint8_t> state(parent.size(), 0);  // 0 unvisited, 1 on this walk, 2 done
  std::vector<std::size_t> path;
  for (std::size_t start = 0; start < parent.size(); ++start) {
    path.clear();
    std::int64_t n = static_cast<std::int64_t>(start);
    while (n >= 0 && state[static_cast<std::size_t>(n)] == 0) {
      state[static_cast<std::size_t>(n)] = 1;
      path.push_back(static_cast<std::size_t>(n));
      n = parent[static_cast<std::size_t>(n)];
    }
    if (n >= 0 && state[static_cast<std::size_t>(n)] == 1)
      fail(doc, Ptr{} / "nodes" / static_cast<std::size_t>(n), "node " + std::to_string(n) + " is its own ancestor (a node cycle)");
    for (std::size_t p : path) state[p] = 2;
  }
}

Trs restOf(const Doc& doc, const json& node, const Ptr& at, mat4& matrix) {
  if (member(doc, node, at, "matrix")) {
    const std::vector<double> m = numbersOf(doc, node, at, "matrix", {}, 16);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) matrix[c][r] = static_cast<float>(m[static_cast<std::size_t>(c * 4 + r)]);
    return decompose(matrix);
  }
  Trs t;
  const auto tr = numbersOf(doc, node, at, "translation", {0, 0, 0}, 3);
  const auto ro = numbersOf(doc, node, at, "rotation", {0, 0, 0, 1}, 4);
  const auto sc = numbersOf(doc, node, at, "scale", {1, 1, 1}, 3);
  t.translation = vec3(tr[0], tr[1], tr[2]);
  t.rotation = quat(static_cast<float>(ro[3]), static_cast<float>(ro[0]), static_cast<float>(ro[1]), static_cast<float>(ro[2]));
  if (glm::length(t.rotation) < 1e-6f) fail(doc, at / "rotation", "rotation is a zero quaternion");
  t.rotation = glm::normalize(t.rotation);
  t.scale = vec3(sc[0], sc[1], sc[2]);
  matrix = toMatrix(t);
  return t;
}

/// Node order: roots in file order, then breadth-first, so parents come first.
std::vector<std::size_t> parentFirstOrder(const json& nodes, const std::vector<std::int64_t>& parent) {
  std::vector<std::vector<std::size_t>> kids(nodes.size());
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (parent[i] < 0) order.push_back(i);
    else kids[static_cast<std::size_t>(parent[i])].push_back(i);
  }
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t c : kids[order[k]]) order.push_back(c);
  return order;
}

}  // namespace

void readNodes(Doc& doc) {
  const json& nodes = topArray(doc, "nodes");
  const std::vector<std::int64_t> parent = parentsOf(doc, nodes);
  checkCycles(doc, parent);
  const std::vector<std::size_t> order = parentFirstOrder(nodes, parent);
  SkeletonData& s = doc.asset->skeleton;
  doc.node_to_skeleton.assign(nodes.size(), -1);
  std::unordered_set<std::string> names;
  for (std::size_t k = 0; k < order.size(); ++k) doc.node_to_skeleton[order[k]] = static_cast<std::int32_t>(k);
  for (std::size_t gi : order) {
    const Ptr at = Ptr{} / "nodes" / gi;
    std::string name = stringOf(doc, nodes[gi], at, "name");
    if (name.empty()) name = "node" + std::to_string(gi);
    if (!names.insert(name).second) names.insert(name += "_" + std::to_string(gi));
    mat4 m{1.0f};
    s.rest.push_back(restOf(doc, nodes[gi], at, m));
    s.rest_matrix.push_back(m);
    s.names.push_back(std::move(name));
    s.parents.push_back(parent[gi] < 0 ? -1 : doc.node_to_skeleton[static_cast<std::size_t>(parent[gi])]);
    s.is_joint.push_back(false);
  }
}

std::vector<std::size_t> sceneMeshNodes(const Doc& doc) {
  const json& nodes = topArray(doc, "nodes");
  const json& scenes = topArray(doc, "scenes");
  std::vector<std::size_t> stack;
  if (scenes.empty()) {
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (doc.asset->skeleton.parents[static_cast<std::size_t>(doc.node_to_skeleton[i])] < 0) stack.push_back(i);
  } else {
    const std::int64_t si = member(doc, doc.root, {}, "scene") ? indexOf(doc, doc.root, {}, "scene", scenes.size(), "scene") : 0;
    const Ptr sp = Ptr{} / "scenes" / static_cast<std::size_t>(si);
    const json* roots = member(doc, scenes[static_cast<std::size_t>(si)], sp, "nodes");
    for (std::size_t k = 0; roots && k < roots->size(); ++k) {
      const json& r = (*roots)[k];
      if (!r.is_number_unsigned() || r.get<std::uint64_t>() >= nodes.size()) fail(doc, sp / "nodes" / k, "is not the index of a node");
      stack.push_back(r.get<std::size_t>());
    }
  }
  std::vector<std::size_t> out;
  std::vector<bool> seen(nodes.size(), false);
  while (!stack.empty()) {
    const std::size_t n = stack.back();
    stack.pop_back();
    if (seen[n]) continue;
    seen[n] = true;
    if (nodes[n].contains("mesh")) out.push_back(n);
    if (const json* c = member(doc, nodes[n], Ptr{} / "nodes" / n, "children"))
      for (auto it = c->rbegin(); it != c->rend(); ++it) stack.push_back(it->get<std::size_t>());
  }
  std::sort(out.begin(), out.end());
  return out;
}

SkinData readSkin(Doc& doc, std::size_t index, const Ptr& at) {
  const json& skin = topArray(doc, "skins")[index];
  const json* joints = member(doc, skin, at, "joints");
  if (!joints || !joints->is_array() || joints->empty()) fail(doc, at / "joints", "a skin needs a non-empty joints array");
  const std::size_t nodes = topArray(doc, "nodes").size();
  SkinData s;
  for (std::size_t k = 0; k < joints->size(); ++k) {
    const json& j = (*joints)[k];
    if (!j.is_number_unsigned() || j.get<std::uint64_t>() >= nodes) fail(doc, at / "joints" / k, "is not the index of a node");
    const std::int32_t node = doc.node_to_skeleton[j.get<std::size_t>()];
    s.joints.push_back(node);
    doc.asset->skeleton.is_joint[static_cast<std::size_t>(node)] = true;
  }
  s.inverse_bind.assign(s.joints.size(), mat4{1.0f});
  const std::int64_t ibm = indexOf(doc, skin, at, "inverseBindMatrices", topArray(doc, "accessors").size(), "accessor", false);
  if (ibm >= 0) {
    const FloatData m = readFloats(doc, static_cast<std::size_t>(ibm), at / "inverseBindMatrices", {"MAT4"}, false);
    if (m.count < s.joints.size())
      fail(doc, at / "inverseBindMatrices", "has " + std::to_string(m.count) + " matrices for " + std::to_string(s.joints.size()) + " joints");
    for (std::size_t k = 0; k < s.joints.size(); ++k) s.inverse_bind[k] = glm::make_mat4(&m.values[k * 16]);
  }
  return s;
}

}  // namespace ossa::gltf
