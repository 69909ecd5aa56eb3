#include <charconv>
#include <cstdio>
#include <cstdlib>

#include "anim_args.hpp"
#include "app.hpp"
#include "retarget_clips.hpp"
#include "ossa/gpu/gpu_testing.hpp"
#include "ossa/render/environment.hpp"
#include "ossa/render/lod_build.hpp"
#include "ossa/collada/collada_importer.hpp"
#include "ossa/gltf/gltf_importer.hpp"

namespace ossa::app {

int fail(const std::string& message) {
  std::fprintf(stderr, "ossa: error: %s\n", message.c_str());
  return 1;
}

std::string describe(const Error& e) { return e.str(); }

RenderSettings renderSettings(const RenderArgs& args) {
  RenderSettings settings;
  settings.draw_skeleton = args.skeleton;
  args.look.apply(settings);
  settings.lod = args.load.lodOn();
  applyGroundPlane(args.anim, settings);
  return settings;
}

LodCacheOptions lodCacheOptions(const LoadArgs& load) {
  LodCacheOptions o;
  if (load.cache == "off") return o;
  if (!load.cache.empty()) {
    o.dir = load.cache;
  } else if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg == '/') {
    o.dir = std::filesystem::path(xdg) / "ossa";
  } else if (const char* home = std::getenv("HOME"); home && *home == '/') {
    o.dir = std::filesystem::path(home) / ".cache" / "ossa";
  }
  return o;
}

void printLodWarnings(const ModelResources& model) {
  if (model.lod_build)
    for (const std::string& w : model.lod_build->warnings()) std::fprintf(stderr, "ossa: warning: %s\n", w.c_str());
}

Status applyFailureInjection(gpu::Gpu& gpu) {
  const char* spec = std::getenv("OSSA_INJECT_FAILURE");
  if (!spec || !*spec) return {};
  return gpu::testing::injectFailure(gpu, spec);
}

gpu::GpuOptions gpuOptionsFromEnvironment() {
  gpu::GpuOptions o;
  if (const char* device = std::getenv("OSSA_DEVICE"); device && *device) o.device = device;
  return o;
}

gpu::GpuOptions drawingGpuOptions(const LoadArgs& load, const LookArgs& look) {
  gpu::GpuOptions go = gpuOptionsFromEnvironment();
  go.validation = load.validate;
  go.require_validation = load.validate;
  if (look.msaa > 0) go.msaa = look.msaa;  // else GpuOptions' 4: a rendered file is not a live frame
  return go;
}

Result<std::unique_ptr<gpu::Gpu>> createRenderGpu(const RenderArgs& args) {
  auto g = gpu::Gpu::create(drawingGpuOptions(args.load, args.look));
  if (!g) return makeError(g.error().code, describe(g.error()));
  if (auto st = applyFailureInjection(**g); !st) return st.error();
  if (auto st = applyEnvironment(**g, args.look); !st) return st.error();
  return g;
}

Status applyEnvironment(gpu::Gpu& gpu, const LookArgs& look) {
  gpu::FloatImage radiance;
  if (look.environment == "studio") {
    radiance = studioRadiance();
  } else {
    auto file = loadRadiance(look.environment);
    if (!file) return makeError(file.error().code, "--environment " + describe(file.error()));
    radiance = std::move(*file);
  }
  if (auto st = gpu.setEnvironment(environmentMaps(radiance)); !st)
    return makeError(st.error().code, "--environment " + look.environment + ": " + describe(st.error()));
  return {};
}

gpu::Tonemap tonemapFromName(const std::string& name) {
  if (name == "aces") return gpu::Tonemap::aces;
  if (name == "none") return gpu::Tonemap::none;
  return gpu::Tonemap::neutral;
}

const char* tonemapName(gpu::Tonemap t) {
  switch (t) {
    case gpu::Tonemap::none: return "none";
    case gpu::Tonemap::aces: return "aces";
    case gpu::Tonemap::neutral: break;
  }
  return "neutral";
}

int failOnValidationMessages(gpu::Gpu& gpu) {
  gpu.waitIdle();
  const gpu::ValidationStats v = gpu.validationStats();
  if (v.errors + v.warnings == 0) return 0;
  return fail("the Vulkan validation layer reported " + std::to_string(v.errors) + " errors and " +
              std::to_string(v.warnings) + " warnings");
}

void LookArgs::apply(RenderSettings& settings) const {
  settings.shadows = shadows == "on";
  settings.ground = ground == "on";
  settings.environment_background = background == "environment";
  settings.tonemap = tonemapFromName(tonemap);
  settings.exposure = static_cast<float>(exposure);
}

ImportOptions TextureArgs::importOptions() const {
  ImportOptions o;
  o.max_texture_size = max_size;
  o.texture_size_is_wanted = size_is_wanted;
  o.max_texture_memory = max_memory_mib << 20;
  o.limits = limits;
  return o;
}

ImporterRegistry makeRegistry() {
  ImporterRegistry r;
  r.add(makeColladaImporter());
  r.add(makeGltfImporter());
  return r;
}

Result<ModelAsset> importModel(const std::string& path, const ImportOptions& options) {
  return makeRegistry().import(path, options);
}

void printWarnings(const ModelAsset& asset) {
  for (const std::string& w : asset.warnings) std::fprintf(stderr, "ossa: warning: %s\n", w.c_str());
}

Result<std::pair<int, int>> parseSize(const std::string& s) {
  const auto x = s.find('x');
  int w = 0, h = 0;
  if (x != std::string::npos) {
    auto r1 = std::from_chars(s.data(), s.data() + x, w);
    auto r2 = std::from_chars(s.data() + x + 1, s.data() + s.size(), h);
    if (r1.ec == std::errc() && r2.ec == std::errc() && r1.ptr == s.data() + x && r2.ptr == s.data() + s.size() &&
        w >= 1 && h >= 1 && w <= 16384 && h <= 16384)
      return std::pair{w, h};
  }
  return makeError(Errc::invalid_argument, "--size must be WIDTHxHEIGHT with 1..16384 each, got '" + s + "'");
}

Result<std::shared_ptr<const ModelResources>> loadResources(const std::string& path,
                                                             const std::vector<std::string>& clip_files,
                                                             gpu::Gpu* gpu, std::vector<std::string>* warnings,
                                                             const ImportOptions& options, const UploadOptions& upload,
                                                             const std::string& retarget, bool retarget_ik) {
  auto asset = importModel(path, options);
  if (!asset) return asset.error();
  if (warnings) warnings->insert(warnings->end(), asset->warnings.begin(), asset->warnings.end());
  printWarnings(*asset);
  auto res = gpu ? createModelResources(*gpu, std::move(*asset), upload) : createModelResourcesCpu(std::move(*asset));
  if (!res) {
    Error e = res.error();
    if (e.file.empty()) e.file = path;
    return e;
  }
  std::shared_ptr<const ModelResources> model = *res;
  if (!upload.lod_in_background) printLodWarnings(*model);
  for (const std::string& f : clip_files) {
    auto extra = importModel(f, options);
    if (!extra) return extra.error();
    if (warnings) warnings->insert(warnings->end(), extra->warnings.begin(), extra->warnings.end());
    printWarnings(*extra);
    auto clips = clipsFor(*model, path, *extra, f, retarget, retarget_ik);
    if (!clips) return clips.error();
    auto merged = withClips(*model, *clips);
    if (!merged) {
      Error e = merged.error();
      e.file = f;
      return e;
    }
    model = *merged;
  }
  return model;
}

Result<std::shared_ptr<const AnimationClip>> pickClip(const ModelResources& model, const std::string& name) {
  if (name.empty()) return model.clips.empty() ? nullptr : model.clips.front();
  if (auto c = model.findClip(name)) return c;
  std::string names;
  for (const auto& c : model.clips) names += (names.empty() ? "" : ", ") + c->name();
  return makeError(Errc::not_found, "no clip named '" + name + "' (clips: " + (names.empty() ? "none" : names) + ")");
}

}  // namespace ossa::app
