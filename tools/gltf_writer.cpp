// glTF 2.0 writer for ModelAsset (gltf_writer.hpp).
#include "gltf_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

#include "ossa/assets/image_io.hpp"

namespace ossa::tools {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr int kFloat = 5126, kU16 = 5123, kU32 = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

json vecJson(const vec3& v) { return json::array({v.x, v.y, v.z}); }

bool isIdentity(const mat4& m) { return m == mat4(1.0f); }

/// One glTF mesh: the ModelAsset meshes drawn as its primitives, on one node.
struct Group {
  std::vector<std::size_t> meshes;
  std::int32_t node = -1;  ///< skeleton node, or -1: a new root node
  bool skinned = false;
};

class Writer {
 public:
  explicit Writer(const ModelAsset& a) : a_(a) {}

  json build(const fs::path& out, const std::string& bin_uri);
  std::string& bin() { return bin_; }
  std::vector<std::string>& warnings() { return warnings_; }

 private:
  int view(const void* data, std::size_t bytes, int target);
  int accessor(int view, int component, std::size_t count, const char* type, json min = nullptr, json max = nullptr);
  template <class T>
  int floats(const std::vector<T>& v, const char* type, int target) {
    return accessor(view(v.data(), v.size() * sizeof(T), target), kFloat, v.size(), type);
  }
  void writeNodes();
  void groupMeshes();
  json primitive(const MeshData& m);
  void morphs(const MeshData& m, json& prim, json& mesh);
  int skin(const MeshData& m);
  void writeMeshes();
  void writeClip(const ClipData& c);
  void writeWeights(const ClipData& c, json& anim);
  void writeMaterials(const fs::path& out);

  const ModelAsset& a_;
  json doc_;
  std::string bin_;
  std::vector<std::string> warnings_;
  std::vector<Group> groups_;
  std::vector<std::size_t> group_node_;  ///< per group: the glTF node its mesh is on
};

int Writer::view(const void* data, std::size_t bytes, int target) {
  while (bin_.size() % 4) bin_.push_back('\0');
  json v{{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
  if (target) v["target"] = target;
  bin_.append(static_cast<const char*>(data), bytes);
  doc_["bufferViews"].push_back(v);
  return static_cast<int>(doc_["bufferViews"].size()) - 1;
}

int Writer::accessor(int view, int component, std::size_t count, const char* type, json min, json max) {
  json acc{{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}};
  if (!min.is_null()) acc["min"] = std::move(min);
  if (!max.is_null()) acc["max"] = std::move(max);
  doc_["accessors"].push_back(acc);
  return static_cast<int>(doc_["accessors"].size()) - 1;
}

/// True when `m` is not T * R * S of its decomposition (shear, to 1e-6).
bool hasShear(const mat4& m, const Trs& trs) {
  const mat4 back = toMatrix(trs);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (std::abs(m[c][r] - back[c][r]) > 1e-6f) return true;
  return false;
}

void Writer::writeNodes() {
  const SkeletonData& s = a_.skeleton;
  doc_["scenes"] = json::array({json{{"nodes", json::array()}}});
  doc_["scene"] = 0;
  std::vector<bool> animated(s.size(), false);
  for (const ClipData& c : a_.clips)
    for (const JointTrack& t : c.tracks)
      if (t.node >= 0 && static_cast<std::size_t>(t.node) < s.size()) animated[static_cast<std::size_t>(t.node)] = true;
  for (std::size_t i = 0; i < s.size(); ++i) {
    json n{{"name", s.names[i]}};
    const Trs& t = s.rest[i];
    if (!animated[i] && i < s.rest_matrix.size() && hasShear(s.rest_matrix[i], t)) {
      // A matrix keeps the shear TRS cannot hold (only a node no clip animates may have one).
      const float* m = &s.rest_matrix[i][0][0];
      n["matrix"] = std::vector<float>(m, m + 16);
    } else {
      if (t.translation != vec3(0.0f)) n["translation"] = vecJson(t.translation);
      if (t.rotation != quat(1.0f, 0.0f, 0.0f, 0.0f)) n["rotation"] = {t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w};
      if (t.scale != vec3(1.0f)) n["scale"] = vecJson(t.scale);
    }
    doc_["nodes"].push_back(n);
    if (s.parents[i] < 0) doc_["scenes"][0]["nodes"].push_back(i);
    else doc_["nodes"][static_cast<std::size_t>(s.parents[i])]["children"].push_back(i);
  }
}

bool sameSkin(const SkinData& a, const SkinData& b) {
  return a.joints == b.joints && a.inverse_bind == b.inverse_bind && a.bind_shape == b.bind_shape;
}

void Writer::groupMeshes() {
  const SkeletonData& s = a_.skeleton;
  for (std::size_t i = 0; i < a_.meshes.size(); ++i) {
    const MeshData& m = a_.meshes[i];
    // glTF: every primitive of a mesh has the same morph targets; a mesh with targets is a group of its own.
    auto it = std::find_if(groups_.begin(), groups_.end(), [&](const Group& g) {
      const MeshData& f = a_.meshes[g.meshes[0]];
      if (!m.morph_targets.empty() || !f.morph_targets.empty() || g.skinned != m.skinned()) return false;
      return m.skinned() ? sameSkin(f.skin, m.skin) : f.skin.joints == m.skin.joints;
    });
    if (it != groups_.end()) {
      it->meshes.push_back(i);
      continue;
    }
    Group g{{i}, -1, m.skinned()};
    if (!g.skinned && !m.skin.joints.empty()) g.node = m.skin.joints[0];
    if (g.skinned) {
      const std::int32_t n = s.find(m.name);
      const bool taken = std::any_of(groups_.begin(), groups_.end(), [&](const Group& o) { return o.node == n; });
      if (n >= 0 && !s.is_joint[static_cast<std::size_t>(n)] && !taken) g.node = n;
    }
    groups_.push_back(g);
  }
}

json Writer::primitive(const MeshData& m) {
  const mat4 bs = m.skinned() ? m.skin.bind_shape : mat4(1.0f);
  std::vector<vec3> pos = m.positions, nrm = m.normals;
  if (!isIdentity(bs)) {
    const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(bs)));
    for (vec3& p : pos) p = vec3(bs * vec4(p, 1.0f));
    for (vec3& n : nrm) n = glm::normalize(nm * n);
  }
  Aabb box;
  for (const vec3& p : pos) box.add(p);
  json attr;
  attr["POSITION"] = accessor(view(pos.data(), pos.size() * sizeof(vec3), kArrayBuffer), kFloat, pos.size(), "VEC3",
                              vecJson(box.min), vecJson(box.max));
  if (!nrm.empty()) attr["NORMAL"] = floats(nrm, "VEC3", kArrayBuffer);
  if (!m.uvs.empty()) attr["TEXCOORD_0"] = floats(m.uvs, "VEC2", kArrayBuffer);
  if (m.skinned()) {
    attr["JOINTS_0"] = accessor(view(m.joints.data(), m.joints.size() * sizeof(u16vec4), kArrayBuffer), kU16, m.joints.size(), "VEC4");
    attr["WEIGHTS_0"] = floats(m.weights, "VEC4", kArrayBuffer);
  }
  json prim{{"attributes", attr}, {"mode", 4}};
  if (m.positions.size() <= 65535) {
    std::vector<std::uint16_t> idx(m.indices.begin(), m.indices.end());
    prim["indices"] = accessor(view(idx.data(), idx.size() * 2, kElementArrayBuffer), kU16, idx.size(), "SCALAR");
  } else {
    prim["indices"] = accessor(view(m.indices.data(), m.indices.size() * 4, kElementArrayBuffer), kU32, m.indices.size(), "SCALAR");
  }
  if (m.material >= 0) prim["material"] = m.material;
  return prim;
}

void Writer::morphs(const MeshData& m, json& prim, json& mesh) {
  const glm::mat3 bs = m.skinned() ? glm::mat3(m.skin.bind_shape) : glm::mat3(1.0f);
  for (const MorphTarget& t : m.morph_targets) {
    std::vector<vec3> dp(m.positions.size(), vec3(0.0f)), dn(m.positions.size(), vec3(0.0f));
    for (std::size_t k = 0; k < t.vertices.size(); ++k) {
      dp[t.vertices[k]] = bs * t.delta_positions[k];
      if (k < t.delta_normals.size()) dn[t.vertices[k]] = t.delta_normals[k];
    }
    Aabb box;
    for (const vec3& d : dp) box.add(d);
    json target;
    target["POSITION"] = accessor(view(dp.data(), dp.size() * sizeof(vec3), kArrayBuffer), kFloat, dp.size(), "VEC3",
                                  vecJson(box.min), vecJson(box.max));
    if (!t.delta_normals.empty()) target["NORMAL"] = floats(dn, "VEC3", kArrayBuffer);
    prim["targets"].push_back(target);
    const bool has = t.channel >= 0 && static_cast<std::size_t>(t.channel) < a_.morph_channels.size();
    mesh["weights"].push_back(has ? a_.morph_channels[static_cast<std::size_t>(t.channel)].default_weight : 0.0f);
    mesh["extras"]["targetNames"].push_back(has ? a_.morph_channels[static_cast<std::size_t>(t.channel)].name : t.name);
  }
}

int Writer::skin(const MeshData& m) {
  std::vector<mat4> ibm = m.skin.inverse_bind;  // glm is column-major, as glTF's MAT4
  json s{{"joints", m.skin.joints}, {"inverseBindMatrices", floats(ibm, "MAT4", 0)}};
  doc_["skins"].push_back(s);
  return static_cast<int>(doc_["skins"].size()) - 1;
}

void Writer::writeMeshes() {
  groupMeshes();
  for (const Group& g : groups_) {
    const MeshData& first = a_.meshes[g.meshes[0]];
    json mesh{{"name", first.name}, {"primitives", json::array()}};
    for (std::size_t i : g.meshes) {
      json prim = primitive(a_.meshes[i]);
      morphs(a_.meshes[i], prim, mesh);
      mesh["primitives"].push_back(prim);
    }
    doc_["meshes"].push_back(mesh);
    std::size_t node = static_cast<std::size_t>(g.node);
    if (g.node < 0) {
      node = doc_["nodes"].size();
      doc_["nodes"].push_back(json{{"name", first.name}});
      doc_["scenes"][0]["nodes"].push_back(node);
    }
    doc_["nodes"][node]["mesh"] = doc_["meshes"].size() - 1;
    group_node_.push_back(node);
    if (g.skinned) doc_["nodes"][node]["skin"] = skin(first);
  }
}

void Writer::writeClip(const ClipData& c) {
  json anim{{"name", c.name}, {"samplers", json::array()}, {"channels", json::array()}};
  auto channel = [&](std::int32_t node, const char* path, const auto& track, const char* type) {
    if (track.empty() || node < 0) return;
    const auto& times = track.times;
    const auto lo = *std::min_element(times.begin(), times.end()), hi = *std::max_element(times.begin(), times.end());
    const int in = accessor(view(times.data(), times.size() * 4, 0), kFloat, times.size(), "SCALAR", json::array({lo}),
                            json::array({hi}));
    std::vector<float> values;
    for (const auto& v : track.values)
      for (int k = 0; k < static_cast<int>(sizeof(v) / sizeof(float)); ++k) values.push_back(v[k]);
    const int comps = static_cast<int>(sizeof(track.values[0]) / sizeof(float));
    const int out = accessor(view(values.data(), values.size() * 4, 0), kFloat, values.size() / static_cast<std::size_t>(comps), type);
    anim["samplers"].push_back(
        {{"input", in}, {"output", out}, {"interpolation", track.interpolation == Interpolation::step ? "STEP" : "LINEAR"}});
    anim["channels"].push_back({{"sampler", anim["samplers"].size() - 1}, {"target", {{"node", node}, {"path", path}}}});
  };
  for (const JointTrack& t : c.tracks) {
    channel(t.node, "translation", t.translation, "VEC3");
    channel(t.node, "scale", t.scale, "VEC3");
    if (t.rotation.empty()) continue;
    Track<vec4> r;  // glTF's (x, y, z, w)
    r.times = t.rotation.times;
    r.interpolation = t.rotation.interpolation;
    for (const quat& q : t.rotation.values) r.values.emplace_back(q.x, q.y, q.z, q.w);
    channel(t.node, "rotation", r, "VEC4");
  }
  writeWeights(c, anim);
  if (!anim["channels"].empty()) doc_["animations"].push_back(anim);
}

/// A weight track's value at `t`: clamped at the ends, linear or step between keys.
float sampleWeight(const Track<float>& track, float t) {
  const auto& ts = track.times;
  if (t <= ts.front()) return track.values.front();
  if (t >= ts.back()) return track.values.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin()) - 1;
  if (track.interpolation == Interpolation::step) return track.values[i];
  const float u = (t - ts[i]) / (ts[i + 1] - ts[i]);
  return track.values[i] + u * (track.values[i + 1] - track.values[i]);
}

// glTF animates all of a mesh's weights in one channel: the keys are the union
// of the times of the tracks that drive its targets, each track sampled there.
void Writer::writeWeights(const ClipData& c, json& anim) {
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const MeshData& m = a_.meshes[groups_[g].meshes[0]];
    std::vector<const Track<float>*> driven;
    std::vector<float> times;
    bool step = true;
    for (const MorphTarget& t : m.morph_targets) {
      const auto it = std::find_if(c.weight_tracks.begin(), c.weight_tracks.end(),
                                   [&](const WeightTrack& w) { return w.channel == t.channel && !w.weights.empty(); });
      driven.push_back(it == c.weight_tracks.end() ? nullptr : &it->weights);
      if (!driven.back()) continue;
      times.insert(times.end(), it->weights.times.begin(), it->weights.times.end());
      step = step && it->weights.interpolation == Interpolation::step;
    }
    if (times.empty()) continue;
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    std::vector<float> values;
    for (float t : times)
      for (std::size_t k = 0; k < driven.size(); ++k) {
        const MorphTarget& target = m.morph_targets[k];
        const bool has = target.channel >= 0 && static_cast<std::size_t>(target.channel) < a_.morph_channels.size();
        values.push_back(driven[k] ? sampleWeight(*driven[k], t)
                                   : has ? a_.morph_channels[static_cast<std::size_t>(target.channel)].default_weight : 0.0f);
      }
    const int in = accessor(view(times.data(), times.size() * 4, 0), kFloat, times.size(), "SCALAR", json::array({times.front()}),
                            json::array({times.back()}));
    const int out = accessor(view(values.data(), values.size() * 4, 0), kFloat, values.size(), "SCALAR");
    anim["samplers"].push_back({{"input", in}, {"output", out}, {"interpolation", step ? "STEP" : "LINEAR"}});
    anim["channels"].push_back({{"sampler", anim["samplers"].size() - 1}, {"target", {{"node", group_node_[g]}, {"path", "weights"}}}});
  }
}

void Writer::writeMaterials(const fs::path& out) {
  for (const ImageData& img : a_.images) {
    std::string uri = img.uri;
    if (!img.resolved.empty()) uri = fs::relative(img.resolved, fs::absolute(out).parent_path()).generic_string();
    doc_["images"].push_back({{"name", img.name}, {"uri", uri}});
    doc_["textures"].push_back({{"source", doc_["images"].size() - 1}});
  }
  for (const MaterialData& m : a_.materials) {
    json pbr{{"baseColorFactor", {m.base_color.r, m.base_color.g, m.base_color.b, m.opacity}},
             {"metallicFactor", m.metallic},
             {"roughnessFactor", m.roughness}};  // the importer's own conversion (docs/collada.md)
    if (m.image >= 0) pbr["baseColorTexture"] = {{"index", m.image}};
    json mat{{"name", m.name}, {"pbrMetallicRoughness", pbr}};
    if (m.emission != vec3(0.0f)) mat["emissiveFactor"] = vecJson(glm::min(m.emission, vec3(1.0f)));
    if (glm::any(glm::greaterThan(m.emission, vec3(1.0f)))) warnings_.push_back("material '" + m.name + "': emission above 1 is clamped");
    if (m.alpha_mode == AlphaMode::mask) {
      mat["alphaMode"] = "MASK";
      mat["alphaCutoff"] = m.alpha_cutoff;
    }
    if (m.alpha_mode == AlphaMode::blend) mat["alphaMode"] = "BLEND";
    if (m.model == ShadingModel::constant) {
      mat["extensions"]["KHR_materials_unlit"] = json::object();
      doc_["extensionsUsed"] = json::array({"KHR_materials_unlit"});
    }
    doc_["materials"].push_back(mat);
  }
}

json Writer::build(const fs::path& out, const std::string& bin_uri) {
  doc_["asset"] = {{"version", "2.0"}, {"generator", "ossa_to_gltf (Ossa tools/gltf_writer.cpp)"}};
  writeNodes();
  writeMeshes();
  for (const ClipData& c : a_.clips) writeClip(c);
  writeMaterials(out);
  json buffer{{"byteLength", bin_.size()}};
  if (!bin_uri.empty()) buffer["uri"] = bin_uri;
  doc_["buffers"] = json::array({buffer});
  return doc_;
}

void put32(std::string& s, std::uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  s.append(b, 4);
}

/// A GLB: header, JSON chunk (padded with spaces), BIN chunk (padded with zeros).
std::string glb(std::string json_text, std::string bin) {
  while (json_text.size() % 4) json_text.push_back(' ');
  while (bin.size() % 4) bin.push_back('\0');
  std::string s;
  put32(s, 0x46546C67u);  // "glTF"
  put32(s, 2);
  put32(s, static_cast<std::uint32_t>(12 + 8 + json_text.size() + 8 + bin.size()));
  put32(s, static_cast<std::uint32_t>(json_text.size()));
  put32(s, 0x4E4F534Au);  // "JSON"
  s += json_text;
  put32(s, static_cast<std::uint32_t>(bin.size()));
  put32(s, 0x004E4942u);  // "BIN\0"
  s += bin;
  return s;
}

}  // namespace

Result<std::vector<std::string>> writeGltf(const ModelAsset& asset, const fs::path& out) {
  Writer w(asset);
  const bool binary = out.extension() == ".glb";
  const fs::path bin_path = fs::path(out).replace_extension(".bin");
  const json doc = w.build(out, binary ? "" : bin_path.filename().string());
  if (binary) {
    OSSA_TRY(writeFileAtomic(out, glb(doc.dump(), w.bin())));
    return w.warnings();
  }
  OSSA_TRY(writeFileAtomic(bin_path, w.bin()));
  OSSA_TRY(writeFileAtomic(out, doc.dump(1) + "\n"));
  return w.warnings();
}

}  // namespace ossa::tools
