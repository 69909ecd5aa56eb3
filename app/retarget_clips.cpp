#include "retarget_clips.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ossa/anim/retarget.hpp"
#include "ossa/anim/tpose.hpp"

namespace ossa::app {
namespace {

using Json = nlohmann::ordered_json;

Error fileError(const std::string& path, Errc code, const std::string& element, std::string message) {
  Error e = makeError(code, std::move(message));
  e.file = path;
  e.element = element;
  return e;
}

/// nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: ..." without its tag.
std::string withoutTag(const char* what) {
  std::string s = what;
  const auto end = s.find("] ");
  return s[0] == '[' && end != std::string::npos ? s.substr(end + 2) : s;
}

/// One object of names: {"KEY": "VALUE", ...}; null values (as "") when `nulls`.
Status readSection(const std::string& path, const Json& v, const std::string& name, bool nulls,
                   std::vector<anim::JointMapEntry>& out) {
  const Json::json_pointer at = Json::json_pointer("/" + name);
  if (!v.is_object())
    return fileError(path, Errc::invalid_data, at.to_string(), "must be an object of joint names");
  for (const auto& [key, value] : v.items()) {
    const std::string where = (at / key).to_string();
    if (value.is_string()) {
      out.push_back({key, value.get<std::string>(), where});
    } else if (nulls && value.is_null()) {
      out.push_back({key, std::string(), where});
    } else {
      return fileError(path, Errc::invalid_data, where, nulls ? "must be a joint name or null" : "must be a joint name");
    }
  }
  return {};
}

Result<Json> parseFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fileError(path, Errc::io, "", "cannot read the map file");
  try {
    return Json::parse(in);
  } catch (const Json::parse_error& e) {
    return fileError(path, Errc::parse, "", withoutTag(e.what()));
  }
}

std::vector<const SkinData*> skinsOf(const ModelResources& model) {
  std::vector<const SkinData*> out;
  for (const ModelResources::Part& p : model.parts)
    if (p.mesh) out.push_back(&p.mesh->skin);
  return out;
}

}  // namespace

Result<RetargetSpec> readJointMapFile(const std::string& path) {
  auto j = parseFile(path);
  if (!j) return j.error();
  if (!j->is_object()) return fileError(path, Errc::invalid_data, "", "a map file is a JSON object");
  RetargetSpec spec;
  spec.map.file = path;
  bool any = false;
  for (const auto& [key, value] : j->items()) {
    const std::string at = (Json::json_pointer() / key).to_string();
    if (key == "humanoid") {
      OSSA_TRY(readSection(path, value, key, false, spec.map.humanoids.emplace_back()));
      if (spec.map.humanoids.back().empty()) return fileError(path, Errc::invalid_data, at, "names no bone");
    } else if (key == "map") {
      OSSA_TRY(readSection(path, value, key, true, spec.map.pairs));
    } else if (key == "reference") {
      if (!value.is_string() || (value != "tpose" && value != "bind"))
        return fileError(path, Errc::invalid_data, at, "must be \"tpose\" or \"bind\"");
      spec.reference = value.get<std::string>();
    } else if (key != "comment") {
      return fileError(path, Errc::invalid_data, at,
                       "unknown key (a map file has \"humanoid\", \"map\", \"reference\" and \"comment\")");
    }
    any = any || key == "humanoid" || key == "map";
  }
  if (!any) return fileError(path, Errc::invalid_data, "", "the map file has neither \"humanoid\" nor \"map\"");
  return spec;
}

std::string sidecarMapFile(const std::string& path) {
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + ".retarget.json")).string();
}

Result<RetargetSpec> retargetSpec(const std::string& retarget, const std::string& model_path,
                                  const std::string& clips_path) {
  if (retarget != "auto") return readJointMapFile(retarget);
  RetargetSpec spec;
  for (const std::string& f : {sidecarMapFile(model_path), sidecarMapFile(clips_path)}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(f, ec)) continue;
    auto side = readJointMapFile(f);
    if (!side) return side.error();
    for (auto& h : side->map.humanoids) spec.map.humanoids.push_back(std::move(h));
    if (spec.map.file.empty()) spec.map.file = f;
  }
  return spec;
}

RetargetPair retargetPair(const ModelResources& target, const ModelAsset& source, const anim::JointMap& map,
                          const std::string& reference) {
  RetargetPair p;
  p.source = &source.skeleton;
  p.source_reference = anim::referencePose(source.skeleton, anim::skinsOf(source.meshes));
  p.target = target.skeleton.get();
  p.target_reference = anim::referencePose(*target.skeleton, skinsOf(target));
  if (reference == "tpose") {
    p.source_reference = anim::tposeReference(source.skeleton, p.source_reference, map.source_bone);
    p.target_reference = anim::tposeReference(*target.skeleton, p.target_reference, map.bone);
  }
  return p;
}

Result<std::vector<ClipData>> clipsFor(const ModelResources& target, const std::string& model_path,
                                       const ModelAsset& source, const std::string& clips_path,
                                       const std::string& retarget, bool ik) {
  if (retarget == "off" || retarget.empty()) return source.clips;
  auto spec = retargetSpec(retarget, model_path, clips_path);
  if (!spec) return spec.error();
  auto map = anim::mapJoints(source.skeleton, *target.skeleton, spec->map);
  if (!map) return map.error();
  const RetargetPair pair = retargetPair(target, source, *map, spec->reference);
  anim::RetargetOptions options;
  options.ik = ik;
  std::vector<ClipData> out;
  for (const ClipData& c : source.clips) {
    auto r = anim::retargetClip(c, {pair.source, pair.source_reference}, {pair.target, pair.target_reference}, *map,
                                options);
    if (!r) {
      Error e = r.error();
      if (e.file.empty()) e.file = clips_path;
      e.message = "retargeting clip '" + c.name + "': " + e.message;
      return e;
    }
    out.push_back(std::move(*r));
  }
  return out;
}

}  // namespace ossa::app
