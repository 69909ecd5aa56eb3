// Skin controllers: bind-shape matrix, joint names (Name_array / IDREF_array),
// inverse bind matrices and the per-position influences of <vertex_weights>.
#include "collada_internal.hpp"

#include <cmath>
#include <cstring>

namespace ossa::collada {

namespace {

/// The geometry a <skin> deforms, through a <morph> when its source is one.
Status readSkinSource(Doc& doc, pugi::xml_node skin, SkinInfo& info) {
  auto src = doc.ref(skin, "source");
  if (!src) return src.error();
  pugi::xml_node geometry = *src;
  if (std::strcmp(geometry.name(), "controller") == 0) {  // a skin over a morph
    if (!geometry.child("morph")) return doc.error(skin, Errc::unsupported, "the skin's source is a controller that is not a <morph>");
    info.morph = geometry;
    auto base = morphBase(docOf(doc, geometry), geometry);
    if (!base) return base.error();
    geometry = *base;
  }
  if (std::strcmp(geometry.name(), "geometry") != 0)
    return doc.error(skin, Errc::invalid_data, std::string("the skin's source is a <") + geometry.name() + ">, not a <geometry>");
  info.geometry = geometry;
  if (pugi::xml_node bsm = skin.child("bind_shape_matrix")) {
    std::vector<float> v;
    OSSA_TRY(parseFloats(doc, bsm, 16, v));
    info.bind_shape = rowMajor(v.data());
  }
  return {};
}

/// <joints>: the joint names and their inverse bind matrices; returns the JOINT source.
Result<const Source*> readJoints(Doc& doc, pugi::xml_node controller, pugi::xml_node skin, SkinInfo& info) {
  auto joints = requireChild(doc, skin, "joints");
  if (!joints) return joints.error();
  const Source* jointSrc = nullptr;
  const Source* ibmSrc = nullptr;
  for (pugi::xml_node in : joints->children("input")) {
    std::string_view sem = attr(in, "semantic").value();
    if (sem != "JOINT" && sem != "INV_BIND_MATRIX") continue;
    auto s = getSource(doc, in, attr(in, "source").value(), sem == "JOINT" ? 1 : 16);
    if (!s) return s.error();
    (sem == "JOINT" ? jointSrc : ibmSrc) = *s;
  }
  if (!jointSrc) return doc.error(*joints, Errc::invalid_data, "<joints> has no JOINT input");
  if (!jointSrc->is_names) return doc.error(jointSrc->node, Errc::invalid_data, "the JOINT source is not a Name_array or IDREF_array");
  info.idrefs = jointSrc->node.child("IDREF_array") != pugi::xml_node();
  for (std::size_t i = 0; i < jointSrc->count; ++i) info.joint_names.push_back(jointSrc->name(i));
  info.inverse_bind.assign(info.joint_names.size(), mat4(1.0f));
  if (!ibmSrc) {
    doc.warn("controller '" + std::string(attr(controller, "id").value()) + "' has no INV_BIND_MATRIX; identity is used");
    return jointSrc;
  }
  if (ibmSrc->count != info.joint_names.size())
    return doc.error(ibmSrc->node, Errc::invalid_data,
                     "INV_BIND_MATRIX has " + std::to_string(ibmSrc->count) + " matrices for " +
                         std::to_string(info.joint_names.size()) + " joints");
  for (std::size_t i = 0; i < ibmSrc->count; ++i) info.inverse_bind[i] = rowMajor(&ibmSrc->floats[ibmSrc->offset + i * ibmSrc->stride]);
  return jointSrc;
}

/// The inputs of <vertex_weights>: where JOINT and WEIGHT sit in each index group.
struct WeightInputs {
  std::size_t stride = 0, joint = SIZE_MAX, weight = SIZE_MAX;
  const Source* weights = nullptr;
};

Result<WeightInputs> readWeightInputs(Doc& doc, pugi::xml_node controller, pugi::xml_node vw, const Source* jointSrc) {
  WeightInputs w;
  for (pugi::xml_node in : vw.children("input")) {
    auto off = countAttr(doc, in, "offset", 0, 1 << 20);
    if (!off) return off.error();
    w.stride = std::max<std::size_t>(w.stride, static_cast<std::size_t>(*off) + 1);
    std::string_view sem = attr(in, "semantic").value();
    if (sem != "JOINT" && sem != "WEIGHT") continue;
    auto s = getSource(doc, in, attr(in, "source").value(), 1, sem == "WEIGHT");
    if (!s) return s.error();
    if (sem == "JOINT") {
      if (*s != jointSrc)
        doc.warn("controller '" + std::string(attr(controller, "id").value()) +
                 "': <vertex_weights> names a different JOINT source than <joints>; indices are read as <joints> indices");
      w.joint = static_cast<std::size_t>(*off);
    } else {
      if (s.value()->is_names) return doc.error(in, Errc::invalid_data, "the WEIGHT source is not a float_array");
      w.weights = *s;
      w.weight = static_cast<std::size_t>(*off);
    }
  }
  if (w.joint == SIZE_MAX || !w.weights) return doc.error(vw, Errc::invalid_data, "<vertex_weights> needs a JOINT and a WEIGHT input");
  return w;
}

/// <vcount> and <v> into info.influences (per position), every index checked.
Status readInfluenceLists(Doc& doc, pugi::xml_node vw, std::int64_t count, const WeightInputs& w, SkinInfo& info) {
  std::vector<std::int64_t> vcount, v;
  pugi::xml_node vcNode = vw.child("vcount"), vNode = vw.child("v");
  if (count > 0 && (!vcNode || !vNode)) return doc.error(vw, Errc::invalid_data, "<vertex_weights> needs <vcount> and <v>");
  if (vcNode) OSSA_TRY(parseInts(doc, vcNode, count, vcount));
  if (vNode) OSSA_TRY(parseInts(doc, vNode, -1, v));
  std::uint64_t sum = 0;
  for (std::int64_t c : vcount) {
    if (c < 0) return doc.error(vcNode, Errc::invalid_data, "negative influence count " + std::to_string(c) + " in <vcount>");
    sum += static_cast<std::uint64_t>(c);
    if (sum > v.size()) break;
  }
  if (sum * w.stride != v.size())
    return doc.error(vNode ? vNode : vw, Errc::invalid_data,
                     "<vcount> sums to " + std::to_string(sum) + " influences (" + std::to_string(sum * w.stride) +
                         " indices) but <v> holds " + std::to_string(v.size()) + " indices");
  RawInfluences& raw = info.influences;
  raw.first.reserve(vcount.size() + 1);
  raw.first.push_back(0);
  raw.influences.reserve(static_cast<std::size_t>(sum));
  const auto joints = static_cast<std::int64_t>(info.joint_names.size());
  std::size_t at = 0, nonfinite = 0;
  for (std::int64_t c : vcount) {
    for (std::int64_t k = 0; k < c; ++k, at += w.stride) {
      const std::int64_t j = v[at + w.joint], wi = v[at + w.weight];
      if (j < -1 || j >= joints)
        return doc.error(vNode, Errc::invalid_data,
                         "joint index " + std::to_string(j) + " in <v> is out of range (the skin has " + std::to_string(joints) + " joints)");
      if (wi < 0 || static_cast<std::uint64_t>(wi) >= w.weights->count)
        return doc.error(vNode, Errc::invalid_data,
                         "weight index " + std::to_string(wi) + " in <v> is out of range (the WEIGHT source has " +
                             std::to_string(w.weights->count) + " values)");
      const float weight = w.weights->at(static_cast<std::size_t>(wi), 0);
      nonfinite += std::isfinite(weight) ? 0 : 1;
      raw.influences.push_back({static_cast<std::int32_t>(j), std::isfinite(weight) ? weight : 0.0f});
    }
    raw.first.push_back(static_cast<std::uint32_t>(raw.influences.size()));
  }
  if (nonfinite > 0)
    doc.warn("controller '" + std::string(attrValue(info.controller, "id")) + "': " + std::to_string(nonfinite) +
             " joint weights are NaN or infinite (" + w.weights->nonfinite.text + "); they are read as 0");
  return {};
}

}  // namespace

namespace {
/// A <morph> whose chain passes through a <skin> controller (a morph of a skinned
/// mesh): the skin, with every morph of the chain applied to its geometry first.
Result<SkinInfo> readMorphOfSkin(Doc& doc, pugi::xml_node morph, pugi::xml_node skinController) {
  auto info = readController(docOf(doc, skinController), skinController);
  if (!info) return info;
  info->morph = morph;  // applyMorph walks the whole chain, through the skin, to the base geometry
  return info;
}
}  // namespace

Result<SkinInfo> readController(Doc& doc, pugi::xml_node controller) {
  SkinInfo info;
  info.controller = controller;
  pugi::xml_node skin = controller.child("skin");
  if (!skin) {
    if (!controller.child("morph")) return doc.error(controller, Errc::invalid_data, "the <controller> has no <skin>");
    auto under = morphSkin(doc, controller);
    if (!under) return under.error();
    if (*under) return readMorphOfSkin(doc, controller, *under);
    auto base = morphBase(doc, controller);  // a morph on its own: a rigid mesh with blend shapes
    if (!base) return base.error();
    info.morph = controller;
    info.geometry = *base;
    return info;
  }
  info.skin = skin;
  OSSA_TRY(readSkinSource(doc, skin, info));
  auto jointSrc = readJoints(doc, controller, skin, info);
  if (!jointSrc) return jointSrc.error();
  auto vw = requireChild(doc, skin, "vertex_weights");
  if (!vw) return vw.error();
  auto count = countAttr(doc, *vw, "count", -1, static_cast<std::int64_t>(doc.buffer.size()));
  if (!count) return count.error();
  auto inputs = readWeightInputs(doc, controller, *vw, *jointSrc);
  if (!inputs) return inputs.error();
  OSSA_TRY(readInfluenceLists(doc, *vw, *count, *inputs, info));
  return info;
}

}  // namespace ossa::collada
