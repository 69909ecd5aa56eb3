#include "ossa/assets/model_asset.hpp"

#include "ossa/core/bulk_checks.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <string>

namespace ossa {
namespace {

bool finite(float v) { return std::isfinite(v); }
bool finite(const vec3& v) { return finite(v.x) && finite(v.y) && finite(v.z); }
bool finite(const vec4& v) { return finite(v.x) && finite(v.y) && finite(v.z) && finite(v.w); }
bool finite(const quat& q) { return finite(q.x) && finite(q.y) && finite(q.z) && finite(q.w); }
bool finite(const mat4& m) { return finite(m[0]) && finite(m[1]) && finite(m[2]) && finite(m[3]); }
bool finite(const Trs& t) { return finite(t.translation) && finite(t.rotation) && finite(t.scale); }

Error bad(std::string message) { return makeError(Errc::invalid_data, std::move(message)); }

std::string meshLabel(std::size_t i, const MeshData& m) {
  return "mesh " + std::to_string(i) + " '" + m.name + "'";
}

template <class T>
Status checkSize(const std::vector<T>& v, std::size_t n, bool may_be_empty, const std::string& what, const std::string& label) {
  if (v.size() == n || (may_be_empty && v.empty())) return {};
  return bad(label + ": " + what + " has " + std::to_string(v.size()) + " entries, expected " + std::to_string(n));
}

/// Vectors of floats, glm vectors and matrices: scanned as their floats in one pass.
template <class T>
Status checkFinite(const std::vector<T>& v, const std::string& what, const std::string& label) {
  static_assert(sizeof(T) % sizeof(float) == 0 && alignof(T) == alignof(float), "T is made of floats");
  constexpr std::size_t kFloats = sizeof(T) / sizeof(float);
  if (v.empty()) return {};
  const std::size_t bad_float = firstNonFinite(reinterpret_cast<const float*>(v.data()), v.size() * kFloats);
  if (bad_float == v.size() * kFloats) return {};
  return bad(label + ": " + what + "[" + std::to_string(bad_float / kFloats) + "] is not a finite number");
}

/// An index list checked against a bound: "what[i] = x is ...".
Status checkBelow(const std::vector<std::uint32_t>& v, std::uint32_t limit, const std::string& what, const std::string& label,
                  const std::string& why) {
  const std::size_t i = firstNotBelow(v.data(), v.size(), limit);
  if (i == v.size()) return {};
  return bad(label + ": " + what + "[" + std::to_string(i) + "] = " + std::to_string(v[i]) + " " + why);
}

Status validateMorphs(const std::string& label, const MeshData& m, const ModelAsset& a);
Status checkInfluences(const std::string& label, const MeshData& m, std::size_t skin_joints);

Status validateMesh(std::size_t mi, const MeshData& m, const ModelAsset& a) {
  const std::string label = meshLabel(mi, m);
  const std::size_t n = m.positions.size();
  OSSA_TRY(checkSize(m.normals, n, false, "normals", label));
  OSSA_TRY(checkSize(m.uvs, n, true, "uvs", label));
  OSSA_TRY(checkSize(m.uvs1, n, true, "uvs1", label));
  OSSA_TRY(checkSize(m.colors, n, true, "colors", label));
  OSSA_TRY(checkSize(m.tangents, n, true, "tangents", label));
  OSSA_TRY(checkSize(m.joints, n, false, "joints", label));
  OSSA_TRY(checkSize(m.weights, n, false, "weights", label));
  OSSA_TRY(checkSize(m.source_index, n, true, "source_index", label));
  OSSA_TRY(checkFinite(m.positions, "positions", label));
  OSSA_TRY(checkFinite(m.normals, "normals", label));
  OSSA_TRY(checkFinite(m.uvs, "uvs", label));
  OSSA_TRY(checkFinite(m.uvs1, "uvs1", label));
  OSSA_TRY(checkFinite(m.colors, "colors", label));
  OSSA_TRY(checkFinite(m.tangents, "tangents", label));
  for (std::size_t v = 0; v < m.tangents.size(); ++v)
    if (m.tangents[v].w != 1.0f && m.tangents[v].w != -1.0f)
      return bad(label + ": tangents[" + std::to_string(v) + "].w is not +1 or -1");
  OSSA_TRY(checkFinite(m.weights, "weights", label));
  OSSA_TRY(checkBelow(m.source_index, m.source_positions, "source_index", label,
                      "is not below source_positions " + std::to_string(m.source_positions)));
  if (m.indices.size() % 3 != 0)
    return bad(label + ": " + std::to_string(m.indices.size()) + " indices is not a multiple of 3");
  if (n > UINT32_MAX) return bad(label + ": " + std::to_string(n) + " vertices is more than 32-bit indices reach");
  OSSA_TRY(checkBelow(m.indices, static_cast<std::uint32_t>(n), "index", label,
                      "is out of range (" + std::to_string(n) + " vertices)"));
  if (m.material < -1 || m.material >= static_cast<std::int32_t>(a.materials.size()))
    return bad(label + ": material " + std::to_string(m.material) + " is out of range (" +
               std::to_string(a.materials.size()) + " materials)");
  if (m.max_influences < 0 || m.max_influences > kMaxInfluences)
    return bad(label + ": max_influences " + std::to_string(m.max_influences) + " is outside 0.." +
               std::to_string(kMaxInfluences));

  OSSA_TRY(validateMorphs(label, m, a));
  const SkinData& s = m.skin;
  if (s.inverse_bind.size() != s.joints.size())
    return bad(label + ": skin has " + std::to_string(s.joints.size()) + " joints but " +
               std::to_string(s.inverse_bind.size()) + " inverse bind matrices");
  if (n > 0 && s.joints.empty()) return bad(label + ": skin has no joints");
  for (std::size_t j = 0; j < s.joints.size(); ++j)
    if (s.joints[j] < 0 || s.joints[j] >= static_cast<std::int32_t>(a.skeleton.size()))
      return bad(label + ": skin joint " + std::to_string(j) + " names node " + std::to_string(s.joints[j]) +
                 ", outside the skeleton (" + std::to_string(a.skeleton.size()) + " nodes)");
  OSSA_TRY(checkFinite(s.inverse_bind, "inverse_bind", label));
  if (!finite(s.bind_shape)) return bad(label + ": bind_shape matrix is not finite");
  return checkInfluences(label, m, s.joints.size());
}

/// Every joint slot names a skin joint and no weight is negative; the vertices
/// are reduced without a branch each and searched only when something fails.
Status checkInfluences(const std::string& label, const MeshData& m, std::size_t skin_joints) {
  bool ok = true;
  for (std::size_t v = 0; v < m.joints.size(); ++v)
    for (int k = 0; k < kMaxInfluences; ++k) ok &= (m.joints[v][k] < skin_joints) & !(m.weights[v][k] < 0.0f);
  if (ok) return {};
  const SkinData& s = m.skin;
  for (std::size_t v = 0; v < m.joints.size(); ++v) {
    for (int k = 0; k < kMaxInfluences; ++k) {
      if (m.joints[v][k] >= s.joints.size())
        return bad(label + ": vertex " + std::to_string(v) + " joint slot " + std::to_string(k) + " = " +
                   std::to_string(m.joints[v][k]) + " is out of range (" + std::to_string(s.joints.size()) +
                   " skin joints)");
      if (m.weights[v][k] < 0.0f)
        return bad(label + ": vertex " + std::to_string(v) + " has a negative weight in slot " + std::to_string(k));
    }
  }
  return {};
}

Status validateMorphs(const std::string& label, const MeshData& m, const ModelAsset& a) {
  for (std::size_t t = 0; t < m.morph_targets.size(); ++t) {
    const MorphTarget& mt = m.morph_targets[t];
    const std::string tl = label + ": morph target " + std::to_string(t) + " '" + mt.name + "'";
    if (mt.channel < 0 || mt.channel >= static_cast<std::int32_t>(a.morph_channels.size()))
      return bad(tl + ": channel " + std::to_string(mt.channel) + " is out of range (" +
                 std::to_string(a.morph_channels.size()) + " morph channels)");
    OSSA_TRY(checkSize(mt.delta_positions, mt.vertices.size(), false, "delta_positions", tl));
    OSSA_TRY(checkSize(mt.delta_normals, mt.vertices.size(), false, "delta_normals", tl));
    OSSA_TRY(checkFinite(mt.delta_positions, "delta_positions", tl));
    OSSA_TRY(checkFinite(mt.delta_normals, "delta_normals", tl));
    for (std::size_t i = 0; i < mt.vertices.size(); ++i) {
      if (mt.vertices[i] >= m.positions.size())
        return bad(tl + ": vertex " + std::to_string(mt.vertices[i]) + " is out of range (" +
                   std::to_string(m.positions.size()) + " vertices)");
      if (i > 0 && mt.vertices[i] <= mt.vertices[i - 1])
        return bad(tl + ": vertices are not strictly increasing at entry " + std::to_string(i));
    }
  }
  return {};
}

Status validateSkeleton(const SkeletonData& s) {
  const std::size_t n = s.names.size();
  const std::string label = "skeleton";
  OSSA_TRY(checkSize(s.parents, n, false, "parents", label));
  OSSA_TRY(checkSize(s.rest, n, false, "rest", label));
  OSSA_TRY(checkSize(s.rest_matrix, n, false, "rest_matrix", label));
  if (s.is_joint.size() != n)
    return bad("skeleton: is_joint has " + std::to_string(s.is_joint.size()) + " entries, expected " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t p = s.parents[i];
    if (p < -1 || p >= static_cast<std::int32_t>(i))
      return bad("skeleton: joint " + std::to_string(i) + " '" + s.names[i] + "' has parent " + std::to_string(p) +
                 ", which does not come before it");
    if (!finite(s.rest[i])) return bad("skeleton: joint " + std::to_string(i) + " '" + s.names[i] + "' rest transform is not finite");
    if (!finite(s.rest_matrix[i]))
      return bad("skeleton: joint " + std::to_string(i) + " '" + s.names[i] + "' rest matrix is not finite");
  }
  return {};
}

/// The (times, values) buffers of the tracks checked so far: a track sharing both with one
/// checked already (clips of one file that share their keys) is sound too.
using CheckedKeys = std::set<std::pair<const void*, const void*>>;

/// A track's sizes, finite times and values, and strictly increasing times.
/// `label()` makes the message's subject, only when something is wrong.
template <class T, class Label>
Status validateTrack(const Track<T>& t, const Label& label, CheckedKeys& checked) {
  static_assert(sizeof(T) % sizeof(float) == 0 && alignof(T) == alignof(float), "T is made of floats");
  constexpr std::size_t kFloats = sizeof(T) / sizeof(float);
  if (t.times.buffer() && t.values.buffer() && !checked.emplace(t.times.buffer(), t.values.buffer()).second) return {};
  const std::size_t n = t.times.size();
  if (t.values.size() != n) return bad(label() + " has " + std::to_string(n) + " times but " + std::to_string(t.values.size()) + " values");
  if (n == 0) return {};
  if (const std::size_t k = firstNonFinite(t.times.data(), n); k != n)
    return bad(label() + " time " + std::to_string(k) + " is not finite");
  if (const std::size_t k = firstNonFinite(reinterpret_cast<const float*>(t.values.data()), n * kFloats); k != n * kFloats)
    return bad(label() + " value " + std::to_string(k / kFloats) + " is not finite");
  if (const std::size_t k = firstNotIncreasing(t.times.data(), n); k != n)
    return bad(label() + " times are not strictly increasing at key " + std::to_string(k) + " (" +
               std::to_string(t.times[k - 1]) + " then " + std::to_string(t.times[k]) + ")");
  return {};
}

Status validateClip(std::size_t ci, const ClipData& c, const SkeletonData& s, std::size_t morph_channels,
                    CheckedKeys& checked) {
  const auto label = [&] { return "clip " + std::to_string(ci) + " '" + c.name + "'"; };
  if (!finite(c.start) || !finite(c.end)) return bad(label() + ": start/end is not finite");
  if (c.start > c.end)
    return bad(label() + ": start " + std::to_string(c.start) + " is after end " + std::to_string(c.end));
  for (std::size_t ti = 0; ti < c.tracks.size(); ++ti) {
    const JointTrack& t = c.tracks[ti];
    const auto track = [&](const char* part) { return label() + " track " + std::to_string(ti) + " ('" + t.name + "')" + part; };
    if (t.node < 0 || t.node >= static_cast<std::int32_t>(s.size()))
      return bad(track("") + ": node " + std::to_string(t.node) + " is out of range (" + std::to_string(s.size()) + " nodes)");
    OSSA_TRY(validateTrack(t.translation, [&] { return track(" translation"); }, checked));
    OSSA_TRY(validateTrack(t.rotation, [&] { return track(" rotation"); }, checked));
    OSSA_TRY(validateTrack(t.scale, [&] { return track(" scale"); }, checked));
  }
  for (std::size_t wi = 0; wi < c.weight_tracks.size(); ++wi) {
    const WeightTrack& w = c.weight_tracks[wi];
    const auto wl = [&] { return label() + " weight track " + std::to_string(wi) + " ('" + w.name + "')"; };
    if (w.channel < 0 || static_cast<std::size_t>(w.channel) >= morph_channels)
      return bad(wl() + ": channel " + std::to_string(w.channel) + " is out of range (" + std::to_string(morph_channels) +
                 " morph channels)");
    OSSA_TRY(validateTrack(w.weights, wl, checked));
  }
  return {};
}

std::string num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(v));
  return buf;
}

Status checkColor(const vec3& c, const char* what, const std::string& label) {
  if (!finite(c)) return bad(label + ": " + what + " is not finite");
  for (int k = 0; k < 3; ++k)
    if (c[k] < 0.0f || c[k] > kMaxColorComponent)
      return bad(label + ": " + what + " component " + std::to_string(k) + " = " + num(c[k]) + " is outside 0.." +
                 num(kMaxColorComponent));
  return {};
}

Status checkRange(float v, float lo, float hi, const char* what, const std::string& label) {
  if (!finite(v)) return bad(label + ": " + what + " is not finite");
  if (v < lo || v > hi)
    return bad(label + ": " + what + " " + num(v) + " is outside " + num(lo) + ".." + num(hi));
  return {};
}

/// A texture's image index (or -1), UV set (0 or 1) and finite transform; `what` names the image ("emission image").
Status checkTexture(std::int32_t image, const TextureMapping& uv, std::size_t images, const char* what, const std::string& label) {
  if (image < -1 || image >= static_cast<std::int32_t>(images))
    return bad(label + ": " + what + " " + std::to_string(image) + " is out of range (" + std::to_string(images) + " images)");
  if (uv.tex_coord != 0 && uv.tex_coord != 1)
    return bad(label + ": " + what + "'s texture coordinate set " + std::to_string(uv.tex_coord) + " is not 0 or 1");
  const TextureTransform& t = uv.transform;
  if (!finite(t.offset.x) || !finite(t.offset.y) || !finite(t.rotation) || !finite(t.scale.x) || !finite(t.scale.y))
    return bad(label + ": " + what + "'s texture transform is not finite");
  return {};
}

/// The PBR parameters and texture slots.
Status validatePbr(const MaterialData& m, std::size_t images, const std::string& label) {
  OSSA_TRY(checkTexture(m.image, m.image_uv, images, "image", label));
  OSSA_TRY(checkTexture(m.emission_image, m.emission_uv, images, "emission image", label));
  OSSA_TRY(checkTexture(m.metallic_roughness.image, m.metallic_roughness.uv, images, "metallic-roughness image", label));
  OSSA_TRY(checkTexture(m.normal.image, m.normal.uv, images, "normal image", label));
  OSSA_TRY(checkTexture(m.occlusion.image, m.occlusion.uv, images, "occlusion image", label));
  OSSA_TRY(checkRange(m.metallic, 0.0f, 1.0f, "metallic", label));
  OSSA_TRY(checkRange(m.roughness, 0.0f, 1.0f, "roughness", label));
  for (int c = 0; c < 3; ++c) OSSA_TRY(checkRange(m.f0[c], 0.0f, 1.0f, "f0", label));
  if (!finite(m.normal_scale)) return bad(label + ": normal_scale is not finite");
  return checkRange(m.occlusion_strength, 0.0f, 1.0f, "occlusion_strength", label);
}

Status validateMaterial(std::size_t i, const MaterialData& m, std::size_t images) {
  const std::string label = "material " + std::to_string(i) + " '" + m.name + "'";
  OSSA_TRY(validatePbr(m, images, label));
  if (!finite(m.base_color)) return bad(label + ": base_color is not finite");
  if (static_cast<unsigned>(m.model) > static_cast<unsigned>(ShadingModel::blinn))
    return bad(label + ": shading model " + std::to_string(static_cast<unsigned>(m.model)) + " is not a ShadingModel");
  if (static_cast<unsigned>(m.alpha_mode) > static_cast<unsigned>(AlphaMode::blend))
    return bad(label + ": alpha mode " + std::to_string(static_cast<unsigned>(m.alpha_mode)) + " is not an AlphaMode");
  OSSA_TRY(checkColor(m.specular, "specular", label));
  OSSA_TRY(checkColor(m.emission, "emission", label));
  OSSA_TRY(checkRange(m.shininess, 0.0f, kMaxShininess, "shininess", label));
  OSSA_TRY(checkRange(m.opacity, 0.0f, 1.0f, "opacity", label));
  OSSA_TRY(checkRange(m.alpha_cutoff, 0.0f, 1.0f, "alpha_cutoff", label));
  return {};
}

}  // namespace

mat3 TextureTransform::matrix() const {
  const float c = std::cos(rotation), s = std::sin(rotation);
  return mat3(vec3(c * scale.x, -s * scale.x, 0.0f), vec3(s * scale.y, c * scale.y, 0.0f), vec3(offset, 1.0f));
}

const char* shadingModelName(ShadingModel model) {
  switch (model) {
    case ShadingModel::constant: return "constant";
    case ShadingModel::lambert: return "lambert";
    case ShadingModel::phong: return "phong";
    case ShadingModel::blinn: return "blinn";
  }
  return "unknown";
}

const char* alphaModeName(AlphaMode mode) {
  switch (mode) {
    case AlphaMode::opaque: return "opaque";
    case AlphaMode::mask: return "mask";
    case AlphaMode::blend: return "blend";
  }
  return "unknown";
}

namespace {

template <class T>
bool sameBuffers(const Track<T>& a, const Track<T>& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  return a.times.sameBuffer(b.times) && a.values.sameBuffer(b.values) && a.interpolation == b.interpolation;
}

}  // namespace

bool sameKeys(const ClipData& a, const ClipData& b) {
  if (a.tracks.size() != b.tracks.size() || a.weight_tracks.size() != b.weight_tracks.size()) return false;
  for (std::size_t i = 0; i < a.tracks.size(); ++i) {
    const JointTrack &s = a.tracks[i], &t = b.tracks[i];
    if (s.node != t.node || s.name != t.name || !sameBuffers(s.translation, t.translation) ||
        !sameBuffers(s.rotation, t.rotation) || !sameBuffers(s.scale, t.scale))
      return false;
  }
  for (std::size_t i = 0; i < a.weight_tracks.size(); ++i) {
    const WeightTrack &s = a.weight_tracks[i], &t = b.weight_tracks[i];
    if (s.channel != t.channel || s.name != t.name || !sameBuffers(s.weights, t.weights)) return false;
  }
  return true;
}

std::int32_t SkeletonData::find(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<std::int32_t>(i);
  return -1;
}

Status ModelAsset::validate() const {
  OSSA_TRY(validateSkeleton(skeleton));
  for (std::size_t i = 0; i < meshes.size(); ++i) OSSA_TRY(validateMesh(i, meshes[i], *this));
  for (std::size_t i = 0; i < materials.size(); ++i) OSSA_TRY(validateMaterial(i, materials[i], images.size()));
  for (std::size_t i = 0; i < images.size(); ++i) {
    const ImageData& im = images[i];
    if (im.found && im.header_only) {
      if (im.width <= 0 || im.height <= 0 || !im.rgba.empty())
        return bad("image " + std::to_string(i) + " '" + im.name + "': read from its header only, yet " +
                   std::to_string(im.width) + "x" + std::to_string(im.height) + " with " + std::to_string(im.rgba.size()) +
                   " bytes of pixels");
      continue;
    }
    if (im.found && (im.width <= 0 || im.height <= 0 ||
                     im.rgba.size() != static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 4))
      return bad("image " + std::to_string(i) + " '" + im.name + "': " + std::to_string(im.rgba.size()) +
                 " bytes do not match " + std::to_string(im.width) + "x" + std::to_string(im.height) + " RGBA8");
  }
  for (std::size_t i = 0; i < morph_channels.size(); ++i)
    if (!finite(morph_channels[i].default_weight))
      return bad("morph channel " + std::to_string(i) + " '" + morph_channels[i].name + "': default weight is not finite");
  CheckedKeys checked;
  for (std::size_t i = 0; i < clips.size(); ++i) OSSA_TRY(validateClip(i, clips[i], skeleton, morph_channels.size(), checked));
  return {};
}

}  // namespace ossa
