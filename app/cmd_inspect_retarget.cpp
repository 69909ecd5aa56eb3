// ossa inspect MODEL --retarget OTHER [--retarget-map auto|MAP.json] [--json]:
// how OTHER's clips would be retargeted onto MODEL.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app.hpp"
#include "retarget_clips.hpp"

namespace ossa::app {
namespace {

/// Per source node: 1 when some target node follows it.
std::vector<std::uint8_t> usedSources(const anim::JointMap& map, std::size_t source_nodes) {
  std::vector<std::uint8_t> used(source_nodes, 0);
  for (std::int32_t s : map.source)
    if (s >= 0) used[static_cast<std::size_t>(s)] = 1;
  return used;
}

std::string boneName(std::int32_t bone) {
  return bone < 0 ? std::string() : std::string(anim::humanoidBones()[static_cast<std::size_t>(bone)]);
}

nlohmann::json mapJson(const ModelAsset& target, const ModelAsset& source, const anim::JointMap& map) {
  using nlohmann::json;
  json j;
  j["model"] = target.path.string();
  j["clips_from"] = source.path.string();
  j["target_names"] = map.target_names;
  j["source_names"] = map.source_names;
  j["root"] = map.root < 0 ? json(nullptr) : json(target.skeleton.names[static_cast<std::size_t>(map.root)]);
  j["pairs"] = json::array();
  j["unmapped_target"] = json::array();
  for (std::size_t i = 0; i < map.source.size(); ++i) {
    const std::int32_t s = map.source[i];
    if (s < 0) {
      j["unmapped_target"].push_back(target.skeleton.names[i]);
      continue;
    }
    const std::string bone = boneName(map.bone[i]);
    j["pairs"].push_back({{"target", target.skeleton.names[i]},
                          {"source", source.skeleton.names[static_cast<std::size_t>(s)]},
                          {"bone", bone.empty() ? json(nullptr) : json(bone)}});
  }
  j["unmapped_source"] = json::array();
  const auto used = usedSources(map, source.skeleton.size());
  for (std::size_t i = 0; i < used.size(); ++i)
    if (!used[i]) j["unmapped_source"].push_back(source.skeleton.names[i]);
  return j;
}

void printList(const char* title, const nlohmann::json& names) {
  std::printf("%s: %zu\n", title, names.size());
  for (const auto& n : names) std::printf("  %s\n", n.get<std::string>().c_str());
}

void printMap(const nlohmann::json& j) {
  std::printf("clips of %s retargeted onto %s\n", j["clips_from"].get<std::string>().c_str(),
              j["model"].get<std::string>().c_str());
  std::printf("names: target %s, source %s; root (translation): %s\n", j["target_names"].get<std::string>().c_str(),
              j["source_names"].get<std::string>().c_str(),
              j["root"].is_null() ? "none" : j["root"].get<std::string>().c_str());
  std::printf("mapped: %zu (target <- source, humanoid bone)\n", j["pairs"].size());
  for (const auto& p : j["pairs"])
    std::printf("  %-28s <- %-28s %s\n", p["target"].get<std::string>().c_str(), p["source"].get<std::string>().c_str(),
                p["bone"].is_null() ? "" : p["bone"].get<std::string>().c_str());
  printList("unmapped target nodes (rest pose)", j["unmapped_target"]);
  printList("unused source nodes", j["unmapped_source"]);
}

}  // namespace

int runInspectRetarget(const std::string& model, const std::string& other, const std::string& map_choice, bool json,
                       const ImportOptions& options) {
  ImportOptions o = options;
  o.decode_images = false;
  auto target = importModel(model, o);
  if (!target) return fail(describe(target.error()));
  auto source = importModel(other, o);
  if (!source) return fail(describe(source.error()));
  auto spec = retargetSpec(map_choice, model, other);
  if (!spec) return fail(describe(spec.error()));
  auto map = anim::mapJoints(source->skeleton, target->skeleton, spec->map);
  if (!map) return fail(describe(map.error()));
  const nlohmann::json j = mapJson(*target, *source, *map);
  if (json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    printMap(j);
  }
  return 0;
}

}  // namespace ossa::app
