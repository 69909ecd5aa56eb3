#include "view_reload.hpp"

#include <algorithm>
#include <cstdio>

#include "anim_args.hpp"
#include "app.hpp"
#include "ossa/anim/anim_graph_json.hpp"
#include "retarget_clips.hpp"
#include "ossa/render/skin_palette.hpp"
#include "scene_setup.hpp"

namespace ossa::app {
namespace {

namespace fs = std::filesystem;

struct Loaded {
  std::vector<std::shared_ptr<const ModelResources>> models;
  std::vector<std::shared_ptr<const AnimationClip>> first_clips;
  std::vector<std::string> names, warnings, materials;
  std::vector<CharacterSetup> setups;  ///< per model: the Animation option group against its skeleton
};

bool anyRootMotion(World& world) {
  for (auto [e, rm] : world.view<const RootMotion>()) {
    (void)e;
    if (rm.enabled) return true;
  }
  return false;
}

/// The Animation option group against each model's skeleton (an error names the model's file).
Status parseAnimation(const ViewSource& src, Loaded& in) {
  for (std::size_t i = 0; i < in.models.size(); ++i) {
    auto setup = parseCharacterSetup(*in.models[i], src.anim, true);
    if (!setup) return makeError(setup.error().code, setupError(in.names[i], setup.error()));
    in.setups.push_back(std::move(*setup));
  }
  return {};
}

std::pair<fs::file_time_type, std::uintmax_t> stampOf(const std::string& path) {
  std::error_code ec, ec2;
  const auto t = fs::last_write_time(path, ec);
  const auto size = fs::file_size(path, ec2);
  return {ec ? fs::file_time_type::min() : t, ec2 ? 0 : size};
}

void listMaterials(const ModelAsset& asset, const std::string& name, std::vector<std::string>& out) {
  for (const MaterialData& m : asset.materials) {
    char pbr[64];
    std::snprintf(pbr, sizeof pbr, ", metallic %.2f, roughness %.2f", double(m.metallic), double(m.roughness));
    std::string line = name + ": " + m.name + " (" + shadingModelName(m.model) + pbr;
    if (m.image >= 0 && static_cast<std::size_t>(m.image) < asset.images.size()) {
      const ImageData& img = asset.images[static_cast<std::size_t>(m.image)];
      line += ", " + (img.uri.empty() ? img.name : img.uri) + (img.found ? "" : " not found");
    }
    // The other textures it draws (docs/rendering.md, "Materials").
    const std::pair<const char*, bool> maps[] = {{"metallic-roughness", m.metallic_roughness.present()},
                                                 {"normal", m.normal.present()},
                                                 {"occlusion", m.occlusion.present()},
                                                 {"emission", m.emission_image >= 0}};
    for (const auto& [slot, present] : maps)
      if (present) line += std::string(", ") + slot + " map";
    out.push_back(line + ")");
  }
}

Status importModels(const ViewSource& src, Loaded& out) {
  for (const std::string& path : src.models) {
    auto asset = importModel(path, src.options);
    if (!asset) return asset.error();
    printWarnings(*asset);
    out.warnings.insert(out.warnings.end(), asset->warnings.begin(), asset->warnings.end());
    const std::string name = fs::path(path).filename().string();
    listMaterials(*asset, name, out.materials);
    UploadOptions upload;
    upload.lod = src.lod;
    upload.lod_cache = src.lod_cache;
    upload.lod_in_background = true;  // the first frame draws level 0; adoptReadyLod takes the chain
    auto res = src.gpu ? createModelResources(*src.gpu, std::move(*asset), upload)
                       : createModelResourcesCpu(std::move(*asset));
    if (!res) {
      Error e = res.error();
      if (e.file.empty()) e.file = path;
      return e;
    }
    out.models.push_back(*res);
    out.names.push_back(name);
  }
  if (out.models.empty()) return makeError(Errc::invalid_argument, "no model to show");
  return {};
}

/// Binds each clip file to every model whose joint names it matches.
Status bindClipFiles(const ViewSource& src, Loaded& out) {
  for (const std::string& f : src.clip_files) {
    auto extra = importModel(f, src.options);
    if (!extra) return extra.error();
    printWarnings(*extra);
    out.warnings.insert(out.warnings.end(), extra->warnings.begin(), extra->warnings.end());
    bool bound = false;
    Status why;  // with --retarget: why the last model took none (a bad map file, nothing mapped)
    for (std::size_t i = 0; i < out.models.size(); ++i) {
      auto& m = out.models[i];
      auto clips = clipsFor(*m, i < src.models.size() ? src.models[i] : std::string(), *extra, f, src.retarget, src.retarget_ik);
      if (!clips) {
        why = clips.error();
        continue;
      }
      if (auto merged = withClips(*m, *clips)) {
        m = *merged;
        bound = true;
      }
    }
    if (!bound && !why) return why.error();
    if (!bound) return makeError(Errc::not_found, f + ": its clips match no joint of the models shown");
  }
  return {};
}

/// The first model plays `name` (else its first clip); the others the clip of the same name, else their first.
Status pickFirstClips(const std::string& name, bool strict, Loaded& out) {
  const bool known = !name.empty() && out.models[0]->findClip(name);
  auto first = pickClip(*out.models[0], known || strict ? name : std::string());
  if (!first) return makeError(first.error().code, out.names[0] + ": " + first.error().message);
  for (const auto& m : out.models) {
    std::shared_ptr<const AnimationClip> c = *first ? m->findClip((*first)->name()) : nullptr;
    out.first_clips.push_back(c ? c : (m->clips.empty() ? nullptr : m->clips.front()));
  }
  return {};
}

void replaceScene(ViewSource& src, ViewState& s, Loaded&& in, bool keep_view, float time) {
  if (src.gpu) src.gpu->waitIdle();  // frames in flight may still draw the old meshes
  s.characters.clear();
  s.look_at_camera = false;
  s.world = World{};
  s.models = std::move(in.models);
  s.model_names = std::move(in.names);
  s.warnings = std::move(in.warnings);
  s.materials = std::move(in.materials);
  s.warning_groups = groupWarnings(s.warnings);
  SpawnedGrid grid = spawnGrid(s.world, s.models, in.first_clips, src.instances);
  if (s.ground_fixed) {
    s.ground_where = kGroundThroughOrigin;
  } else {
    s.settings.ground_height = grid.ground.height;
    s.ground_where = groundWhere(grid.ground);
  }
  for (std::size_t i = 0; i < grid.roots.size(); ++i) {
    ViewCharacter c;
    c.root = grid.roots[i];
    c.model = i / std::size_t(src.instances);
    const auto& p = s.world.get<AnimationPlayer>(c.root);
    c.time_offset = p.clip ? p.time - p.clip->start() : 0.0f;
    const Transform& t = s.world.get<Transform>(c.root);
    c.home = Trs{t.translation, t.rotation, t.scale};
    s.characters.push_back(c);
    addCharacterSetup(s.world, {c.root}, in.setups[c.model]);
    s.look_at_camera = s.look_at_camera || in.setups[c.model].look_at_camera;
  }
  setFollow(s, keep_view ? s.follow : anyRootMotion(s.world));  // follow a character that walks away
  s.bounds = grid.bounds;
  s.home = Orbit::framing(grid.bounds);
  if (!keep_view) s.orbit = s.home;
  s.clip = in.first_clips[0] ? s.models[0]->clipIndex(in.first_clips[0]->name()) : -1;
  setSpeed(s, s.speed);
  setLoop(s, s.loop);
  setPlaying(s, s.playing);
  if (keep_view && time >= 0.0f) setTime(s, time);
  src.stamps.clear();
  for (const auto* list : {&src.models, &src.clip_files})
    for (const std::string& f : *list) src.stamps.emplace_back(f, stampOf(f));
  if (!src.anim.graph.empty()) src.stamps.emplace_back(src.anim.graph, stampOf(src.anim.graph));  // the last stamp
}

void report(ViewState& s, const std::string& what, const Error& e) {
  s.reload_error = what + ": " + describe(e);
  std::fprintf(stderr, "ossa: warning: %s; the last good scene stays\n", s.reload_error.c_str());
}

}  // namespace

Status loadView(ViewSource& src, ViewState& s, bool keep_view) {
  Loaded in;
  OSSA_TRY(importModels(src, in));
  OSSA_TRY(bindClipFiles(src, in));
  auto clip = currentClip(s);
  const bool keep_clip = keep_view && clip != nullptr;
  OSSA_TRY(pickFirstClips(keep_clip ? clip->name() : src.clip, !keep_view, in));
  OSSA_TRY(parseAnimation(src, in));
  replaceScene(src, s, std::move(in), keep_view, keep_clip ? currentTime(s) : -1.0f);
  setSkinningMethod(s.world, s.skinning);  // the new characters skin as the viewer does (--skinning, D)
  return {};
}

bool dropFiles(ViewSource& src, ViewState& s, const std::vector<std::string>& paths) {
  ViewSource next = src;
  std::vector<std::string> models, clips;
  ImportOptions peek = src.options;
  peek.load_images = false;  // only to tell models from clip files
  for (const std::string& p : paths) {
    auto a = importModel(p, peek);
    if (!a) {
      report(s, "drop", a.error());
      return false;
    }
    (a->meshes.empty() && !a->clips.empty() ? clips : models).push_back(p);
  }
  const bool keep_view = models.empty();
  if (keep_view) {
    next.clip_files.insert(next.clip_files.end(), clips.begin(), clips.end());
  } else {
    next.models = models;
    next.clip_files = clips;
    next.clip.clear();
  }
  if (Status st = loadView(next, s, keep_view); !st) {
    report(s, "drop", st.error());
    return false;
  }
  src = std::move(next);
  s.reload_error.clear();
  std::printf("ossa: dropped %zu model file(s) and %zu clip file(s); showing %zu model(s), %zu clip(s)\n", models.size(),
              clips.size(), s.models.size(), s.models[0]->clips.size());
  std::fflush(stdout);
  return true;
}

bool shownFilesChanged(const ViewSource& src) {
  for (const auto& [path, stamp] : src.stamps)
    if (stampOf(path) != stamp) return true;
  return false;
}

namespace {
/// --watch on the graph file alone: each model's characters take the new graph, keeping
/// their state and parameters by name (replaceAnimGraph). A bad edit is one warning line and
/// the last good graph keeps playing.
void reloadGraph(ViewSource& src, ViewState& s) {
  std::vector<std::shared_ptr<const AnimGraph>> graphs;
  for (const auto& m : s.models) {
    auto g = loadAnimGraph(src.anim.graph, m->clips, *m->skeleton);
    if (!g) return report(s, "graph", g.error());
    graphs.push_back(*g);
  }
  for (const ViewCharacter& c : s.characters)
    if (auto* inst = s.world.try_get<AnimGraphInstance>(c.root)) replaceAnimGraph(*inst, graphs[c.model]);
  s.reload_error.clear();
  std::printf("ossa: reloaded %s\n", src.anim.graph.c_str());
  std::fflush(stdout);
}

/// True when only the graph file (the last stamp) changed.
bool onlyGraphChanged(const ViewSource& src) {
  if (src.anim.graph.empty() || src.stamps.empty()) return false;
  for (std::size_t i = 0; i + 1 < src.stamps.size(); ++i)
    if (stampOf(src.stamps[i].first) != src.stamps[i].second) return false;
  return true;
}
}  // namespace

bool reloadIfChanged(ViewSource& src, ViewState& s) {
  if (!shownFilesChanged(src)) return false;
  if (onlyGraphChanged(src)) {
    src.stamps.back().second = stampOf(src.stamps.back().first);
    reloadGraph(src, s);
    return true;
  }
  if (Status st = loadView(src, s, true); !st) {
    for (auto& [path, stamp] : src.stamps) stamp = stampOf(path);  // retried on the next change
    report(s, "re-import", st.error());
    return false;
  }
  s.reload_error.clear();
  std::printf("ossa: reloaded %s\n", src.models.front().c_str());
  std::fflush(stdout);
  return true;
}

std::vector<std::pair<std::string, int>> groupWarnings(const std::vector<std::string>& warnings) {
  std::vector<std::pair<std::string, int>> out;
  for (const std::string& w : warnings) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& p) { return p.first == w; });
    if (it == out.end()) out.emplace_back(w, 1);
    else ++it->second;
  }
  return out;
}

void adoptReadyLod(ViewSource& src, ViewState& s) {
  if (!src.gpu) return;
  for (std::size_t i = 0; i < s.models.size(); ++i) {
    auto next = adoptLod(*src.gpu, s.world, s.models[i]);
    if (next) {
      if (next->get() != s.models[i].get()) printLodWarnings(**next);  // once, when the chain is taken
      s.models[i] = *next;
      continue;
    }
    // Drawn at full detail from now on: the model without its failed build.
    const std::string name = i < s.model_names.size() ? s.model_names[i] : std::string("model");
    std::fprintf(stderr, "ossa: warning: %s: %s; drawing it at full detail\n", name.c_str(), describe(next.error()).c_str());
    auto full = std::make_shared<ModelResources>(*s.models[i]);
    full->lod_pending = false;
    full->lod_build.reset();
    s.models[i] = std::move(full);
  }
}

}  // namespace ossa::app
