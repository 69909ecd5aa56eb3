// Morph controllers: <morph method="NORMALIZED|RELATIVE"> with MORPH_TARGET
// (an IDREF_array of <geometry> ids) and MORPH_WEIGHT inputs, alone, under a
// <skin>, or nested (a morph whose source is another morph). Each target
// becomes sparse per-vertex deltas (target - base) in the base's engine
// vertex numbering; both methods are stored as base + sum w_i (target_i - base).
#include "collada_internal.hpp"

#include "ossa/assets/mesh_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ossa::collada {
namespace {

constexpr int kMaxMorphNesting = 8;

/// The controllers of a morph chain, outermost first, and its base geometry.
struct MorphChain {
  std::vector<pugi::xml_node> controllers;  ///< the <morph> controllers
  pugi::xml_node skin;                      ///< a <skin> controller the chain passes through (a morph of a skinned mesh)
  pugi::xml_node base;
};

/// The element a <morph> or <skin> controller `node` deforms: its source.
Result<pugi::xml_node> deformedSource(Doc& doc, pugi::xml_node node, MorphChain& chain) {
  Doc& d = docOf(doc, node);
  pugi::xml_node morph = node.child("morph");
  if (morph) {
    chain.controllers.push_back(node);
    return d.ref(morph, "source");
  }
  pugi::xml_node skin = node.child("skin");
  if (!skin || chain.skin) return d.error(node, Errc::unsupported, "the morph's source is a controller that is not a <morph> or one <skin>");
  chain.skin = node;
  return d.ref(skin, "source");
}

Result<MorphChain> readChain(Doc& doc, pugi::xml_node controller) {
  MorphChain chain;
  pugi::xml_node node = controller;
  for (int hops = 0; hops < kMaxMorphNesting; ++hops) {
    auto src = deformedSource(doc, node, chain);
    if (!src) return src.error();
    if (std::strcmp(src->name(), "geometry") == 0) {
      chain.base = *src;
      return chain;
    }
    if (std::strcmp(src->name(), "controller") != 0)
      return docOf(doc, node).error(node, Errc::invalid_data, std::string("the morph's source is a <") + src->name() + ">, not a <geometry>");
    node = *src;
  }
  return doc.error(controller, Errc::unsupported,
                   "morphs nested more than " + std::to_string(kMaxMorphNesting) + " deep are not supported");
}

/// The targets and weights of one <morph>.
struct MorphInputs {
  std::vector<pugi::xml_node> targets;  ///< <geometry> elements
  std::vector<float> weights;
  const Source* weight_source = nullptr;
};

Result<MorphInputs> readInputs(Doc& doc, pugi::xml_node morph) {
  const std::string_view method = attrValue(morph, "method");
  if (!method.empty() && method != "NORMALIZED" && method != "RELATIVE")
    return doc.error(morph, Errc::unsupported, "morph method '" + std::string(method) + "' is not NORMALIZED or RELATIVE");
  auto targets = requireChild(doc, morph, "targets");
  if (!targets) return targets.error();
  const Source* ids = nullptr;
  MorphInputs in;
  for (pugi::xml_node i : childrenNamed(*targets, "input")) {
    const std::string_view sem = attrValue(i, "semantic");
    if (sem != "MORPH_TARGET" && sem != "MORPH_WEIGHT") continue;
    auto s = getSource(doc, i, attrValue(i, "source"), 1);
    if (!s) return s.error();
    if (sem == "MORPH_TARGET") ids = *s;
    else in.weight_source = *s;
  }
  if (!ids && !in.weight_source) return in;  // no targets: the base alone
  if (!ids || !in.weight_source) return doc.error(*targets, Errc::invalid_data, "<targets> needs a MORPH_TARGET and a MORPH_WEIGHT input");
  if (!ids->is_names) return doc.error(ids->node, Errc::invalid_data, "the MORPH_TARGET source is not an IDREF_array");
  if (in.weight_source->is_names) return doc.error(in.weight_source->node, Errc::invalid_data, "the MORPH_WEIGHT source is not a float_array");
  OSSA_TRY(requireWidth(doc, ids, 1));
  OSSA_TRY(requireWidth(doc, in.weight_source, 1));
  if (ids->count != in.weight_source->count)
    return doc.error(in.weight_source->node, Errc::invalid_data,
                     "MORPH_WEIGHT has " + std::to_string(in.weight_source->count) + " weights for " +
                         std::to_string(ids->count) + " targets");
  for (std::size_t t = 0; t < ids->count; ++t) {
    const std::string_view id = ids->name(t);
    pugi::xml_node g = doc.byId(id);
    if (!g || std::strcmp(g.name(), "geometry") != 0)
      return doc.error(ids->node, Errc::not_found, "morph target '" + std::string(id) + "' names no <geometry> in the file");
    in.targets.push_back(g);
    const float w = in.weight_source->at(t, 0);
    if (!std::isfinite(w)) return doc.error(in.weight_source->node, Errc::invalid_data, "MORPH_WEIGHT " + std::to_string(t) + " is not a finite number");
    in.weights.push_back(w);
  }
  return in;
}

std::string geometryName(pugi::xml_node g) {
  std::string n = attrValue(g, "name");
  return n.empty() ? std::string(attrValue(g, "id")) : n;
}

/// The POSITION source of a geometry's <vertices>.
Result<const Source*> targetPositions(Doc& doc, pugi::xml_node g) {
  pugi::xml_node vertices = g.child("mesh").child("vertices");
  if (!vertices) return doc.error(g, Errc::invalid_data, "morph target '" + geometryName(g) + "' has no <mesh> with <vertices>");
  for (pugi::xml_node in : childrenNamed(vertices, "input"))
    if (std::strcmp(attrValue(in, "semantic"), "POSITION") == 0) {
      auto s = positionSource(doc, in);
      if (s && (*s)->nonfinite.at) return nonfiniteError(doc, (*s)->array, (*s)->nonfinite);
      return s;
    }
  return doc.error(vertices, Errc::invalid_data, "<vertices> has no POSITION input");
}

/// True when a target built into the same parts as the base (same vertex numbering).
bool sameNumbering(const std::vector<GeometryPart>& a, const std::vector<GeometryPart>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].mesh.source_index != b[i].mesh.source_index) return false;
  return true;
}

/// Keeps the vertices the target moves (position or normal) as sparse deltas.
void addSparse(MorphTarget& mt, const std::vector<vec3>& dp, const std::vector<vec3>& dn, float tolerance) {
  for (std::size_t v = 0; v < dp.size(); ++v) {
    const vec3 a = glm::abs(dp[v]), b = glm::abs(dn[v]);
    if (std::max({a.x, a.y, a.z}) <= tolerance && std::max({b.x, b.y, b.z}) <= 1e-6f) continue;
    mt.vertices.push_back(static_cast<std::uint32_t>(v));
    mt.delta_positions.push_back(dp[v]);
    mt.delta_normals.push_back(dn[v]);
  }
}

/// Deltas of one target geometry for every base part.
Status addTarget(Doc& doc, pugi::xml_node target, std::int32_t channel, const MaterialBinding& binding,
                 std::vector<GeometryPart>& parts) {
  auto pos = targetPositions(doc, target);
  if (!pos) return pos.error();
  const Source& tp = **pos;
  const std::size_t want = parts.front().mesh.source_positions;
  if (tp.count != want)
    return doc.error(tp.node, Errc::invalid_data,
                     "morph target '" + geometryName(target) + "' has " + std::to_string(tp.count) +
                         " positions but its base geometry has " + std::to_string(want));
  auto built = buildGeometry(doc, target, binding);  // for its normals, when it numbers vertices as the base does
  if (!built) return built.error();
  const bool same = sameNumbering(parts, *built);
  std::vector<vec3> dp, dn;
  for (std::size_t pi = 0; pi < parts.size(); ++pi) {
    MeshData& m = parts[pi].mesh;
    const std::size_t n = m.positions.size();
    dp.resize(n);
    dn.resize(n);
    float scale = 0.0f;
    for (std::size_t v = 0; v < n; ++v) {
      const std::uint32_t s = m.source_index[v];
      dp[v] = doc.position(vec3(tp.at(s, 0), tp.at(s, 1), tp.at(s, 2))) - m.positions[v];
      scale = std::max(scale, std::max({std::abs(m.positions[v].x), std::abs(m.positions[v].y), std::abs(m.positions[v].z)}));
    }
    if (same) {
      for (std::size_t v = 0; v < n; ++v) dn[v] = (*built)[pi].mesh.normals[v] - m.normals[v];
    } else {  // no usable target normals: the change of the smooth normals of the shapes
      MeshData base = m, shape = m;
      for (std::size_t v = 0; v < n; ++v) shape.positions[v] += dp[v];
      smoothNormals(base);
      smoothNormals(shape);
      for (std::size_t v = 0; v < n; ++v) dn[v] = shape.normals[v] - base.normals[v];
    }
    MorphTarget mt;
    mt.name = geometryName(target);
    mt.channel = channel;
    addSparse(mt, dp, dn, 1e-7f * std::max(scale, 1e-6f));
    m.morph_targets.push_back(std::move(mt));
  }
  return {};
}

/// Registers a morph's weights (once per controller) and returns its first channel.
std::int32_t registerChannels(Doc& doc, pugi::xml_node controller, const MorphInputs& in, ModelAsset& asset) {
  MorphRegistry& morphs = doc.top().morphs;  // one per import: animations of the model target them
  auto it = morphs.first_channel.find(controller.internal_object());
  if (it != morphs.first_channel.end()) return it->second;
  const auto first = static_cast<std::int32_t>(asset.morph_channels.size());
  for (std::size_t t = 0; t < in.targets.size(); ++t) asset.morph_channels.push_back({geometryName(in.targets[t]), in.weights[t]});
  morphs.first_channel.emplace(controller.internal_object(), first);
  const auto count = static_cast<std::int32_t>(in.targets.size());
  morphs.ids.push_back({attrValue(controller, "id"), first, count});
  if (in.weight_source) {
    morphs.ids.push_back({attrValue(in.weight_source->node, "id"), first, count});
    pugi::xml_node array = in.weight_source->node.child("float_array");
    if (array) morphs.ids.push_back({attrValue(array, "id"), first, count});
  }
  return first;
}

}  // namespace

Result<pugi::xml_node> morphBase(Doc& doc, pugi::xml_node controller) {
  auto chain = readChain(doc, controller);
  if (!chain) return chain.error();
  return chain->base;
}

Result<pugi::xml_node> morphSkin(Doc& doc, pugi::xml_node controller) {
  auto chain = readChain(doc, controller);
  if (!chain) return chain.error();
  return chain->skin;
}

Status applyMorph(Doc& doc, pugi::xml_node controller, const MaterialBinding& binding, std::vector<GeometryPart>& parts,
                  ModelAsset& asset) {
  auto chain = readChain(doc, controller);
  if (!chain) return chain.error();
  // Innermost first: a nested morph's targets are deltas from the same base geometry.
  for (auto c = chain->controllers.rbegin(); c != chain->controllers.rend(); ++c) {
    Doc& cdoc = docOf(doc, *c);
    auto in = readInputs(cdoc, c->child("morph"));
    if (!in) return in.error();
    if (parts.empty() || in->targets.empty()) continue;
    const std::int32_t first = registerChannels(cdoc, *c, *in, asset);
    for (std::size_t t = 0; t < in->targets.size(); ++t)
      OSSA_TRY(addTarget(cdoc, in->targets[t], first + static_cast<std::int32_t>(t), binding, parts));
  }
  return {};
}

std::int32_t morphWeightChannel(const Doc& doc, std::string_view target) {
  const MorphRegistry& morphs = doc.top().morphs;
  if (morphs.ids.empty()) return -1;
  // "ID(i)", "ID/NAME(i)" or "ID.NAME(i)"; "(i)" may be left out for a single weight.
  std::size_t open = target.find('(');
  std::string_view head = target.substr(0, open);
  std::int64_t index = -1;
  if (open != std::string_view::npos) {
    const std::size_t close = target.find(')', open);
    if (close != target.size() - 1 || close == open + 1) return -1;
    index = 0;
    for (char ch : target.substr(open + 1, close - open - 1)) {
      if (ch < '0' || ch > '9' || index > (1 << 24)) return -1;
      index = index * 10 + (ch - '0');
    }
  }
  const std::size_t sep = head.find_first_of("/.");
  const std::string_view id = head.substr(0, sep);
  for (const MorphRegistry::Ids& m : morphs.ids) {
    if (m.id.empty() || m.id != id) continue;
    if (index < 0 && m.count == 1) index = 0;
    if (index < 0 || index >= m.count) return -1;
    return m.first + static_cast<std::int32_t>(index);
  }
  return -1;
}

}  // namespace ossa::collada
