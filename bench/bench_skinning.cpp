// Skinning and frames.
//
//   BM_CpuSkinning/V         SkinningJob over V vertices, 4 influences each, positions + normals,
//                            one core; items_per_second = vertices/s
//   BM_Frame/C/S             C characters of the ~10k-vertex sample (density 2), each at its own
//                            time, 1280x720 offscreen on the Vulkan device (lavapipe here).
//                            S = 1: animated + GPU-skinned frame (updateScene + build + render);
//                            S = 0: the same meshes drawn static (RenderSettings::skinning =
//                            false, no animation), the baseline. Real time, GPU work included
//                            (Gpu::waitIdle after each frame).
//   BM_Crowd/clip:K/msaa:M   1000 sample characters (assets/character.dae) on a 32x32 grid, the
//                            whole grid in view, 1280x720, M samples per pixel (set explicitly),
//                            lit by the key light and the studio environment (set explicitly),
//                            every character playing clip K (0 idle, 1 walk, 2 wave: the clip that
//                            moves most) or, K = 3, a mixed crowd (character i plays clip i % 3).
//                            Every iteration renders the same animated frame twice, with culling
//                            + LOD on (1.2 px) and with both off; counters on_ms, off_ms, ratio =
//                            on / off (target <= 1/3), the error between the two images: near_mae
//                            (mean absolute error, RGB 0..1, over the nearest row's pixels; target
//                            <= 0.02), frame_mae (the same over the whole frame), near_p99 and
//                            frame_p99 (the 99th percentile of the per-pixel largest channel
//                            difference, 0..1), and the characters drawn per level; cpu_ratio (the
//                            same ratio in process CPU time, every thread: steadier than the wall
//                            clock on a shared machine) and tri_ratio (triangles submitted).
//   BM_Look/C/L              the skinned frame with shadows + ground + 4x MSAA (L = 1) against
//                            all three off (L = 0), C = 1, 16, 64 characters, 1280x720; at 16 also
//                            the parts: L = 2 shadows + ground, 3 MSAA, 4 shadows, 5 ground.
//   BM_FirstFrame/dq:D       Gpu::create + model upload + the first default-look frame, linear (D = 0)
//                            or dual-quaternion (D = 1): the pipelines are built on first use.
//   BM_Frame/C/1/dq:1        the skinned frame with SkinningMethod::dual_quaternion:
//                            palette + dual-quaternion palette jobs, half the palette bytes,
//                            skinned.vert's SKINNING = 1 variant; compare with BM_Frame/C/1/dq:0
//   BM_CpuDualQuatSkinning/V DualQuatSkinningJob, as BM_CpuSkinning
//   BM_MorphFrame/C/M        the skinned frame of BM_Frame at C characters; M = 1: the sample with
//                            8 morph targets, each touching 10 % of its vertices (spread over the
//                            mesh), 4 of them at non-zero weights; M = 0: the same frame without
//                            morphs, the baseline (target: M = 1 within 1.1x of M = 0).
// Counters of BM_Frame: anim_ms (updateScene), build_ms (SceneRenderer::build: world x palette
// into the frame array), upload_ms (memcpy of the frame's palettes, the bytes uploadFrameData
// copies into the mapped storage buffer), palette_share = (build + upload) / frame,
// palette_bytes (the frame's palette upload).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <random>
#include <vector>

#include "ossa/core/memory.hpp"
#include "ossa/anim/dual_quat_skinning_job.hpp"
#include "ossa/anim/skinning_job.hpp"
#include "ossa/assets/importer.hpp"
#include "ossa/collada/collada_importer.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/gpu/gpu.hpp"
#include "ossa/assets/image_io.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/culling.hpp"
#include "ossa/render/environment.hpp"
#include "ossa/render/lod_build.hpp"
#include "ossa/render/model_resources.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "ossa/render/skin_palette.hpp"

namespace {

using namespace ossa;
namespace fs = std::filesystem;

constexpr int kWidth = 1280, kHeight = 720;

/// The CPU skinning benchmarks' input: `n` random vertices with 4 influences each over 64
/// random rigid joints (one random sequence: the joints first, then the vertices).
struct SyntheticSkin {
  std::vector<mat4> palette;
  std::vector<vec3> pos, nrm;
  std::vector<u16vec4> joints;
  std::vector<vec4> weights;
};

SyntheticSkin syntheticSkin(std::size_t n) {
  constexpr int kJoints = 64;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), w01(0.05f, 1.0f);
  std::uniform_int_distribution<int> ji(0, kJoints - 1);
  SyntheticSkin s;
  s.palette.resize(kJoints);
  for (mat4& m : s.palette) {
    const quat q = glm::normalize(quat(u(rng), u(rng), u(rng), u(rng)));
    m = toMatrix(Trs{vec3(u(rng), u(rng), u(rng)), q, vec3(1.0f)});
  }
  s.pos.resize(n), s.nrm.resize(n), s.joints.resize(n), s.weights.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.pos[i] = vec3(u(rng), u(rng), u(rng));
    s.nrm[i] = glm::normalize(vec3(u(rng), u(rng), u(rng)) + vec3(0, 0, 0.01f));
    s.joints[i] = u16vec4(ji(rng), ji(rng), ji(rng), ji(rng));
    vec4 w(w01(rng), w01(rng), w01(rng), w01(rng));
    s.weights[i] = w / (w.x + w.y + w.z + w.w);
  }
  return s;
}

/// Runs a CPU skinning job (linear or dual-quaternion) over the synthetic skin with `palette`.
template <class Job, class Palette>
void runSkinningJob(benchmark::State& state, const SyntheticSkin& skin, const std::vector<Palette>& palette, const char* name) {
  const std::size_t n = skin.pos.size();
  std::vector<vec3> out_p(n), out_n(n);
  Job job;
  job.palette = palette;
  job.positions = skin.pos;
  job.normals = skin.nrm;
  job.joints = skin.joints;
  job.weights = skin.weights;
  job.out_positions = out_p;
  job.out_normals = out_n;
  for (auto _ : state) {
    if (!job.run()) {
      state.SkipWithError((std::string(name) + " rejected the mesh").c_str());
      return;
    }
    benchmark::DoNotOptimize(out_p.data());
    benchmark::DoNotOptimize(out_n.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(std::int64_t(n) * state.iterations());
  state.counters["Mvertices_per_s"] =
      benchmark::Counter(double(n) * double(state.iterations()) * 1e-6, benchmark::Counter::kIsRate);
}

void BM_CpuSkinning(benchmark::State& state) {
  const SyntheticSkin skin = syntheticSkin(std::size_t(state.range(0)));
  runSkinningJob<anim::SkinningJob>(state, skin, skin.palette, "SkinningJob");
}
BENCHMARK(BM_CpuSkinning)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

void BM_CpuDualQuatSkinning(benchmark::State& state) {
  const SyntheticSkin skin = syntheticSkin(std::size_t(state.range(0)));
  std::vector<DualQuat> palette(skin.palette.size());
  for (std::size_t j = 0; j < palette.size(); ++j) palette[j] = dualQuatFromRigid(skin.palette[j]);
  runSkinningJob<anim::DualQuatSkinningJob>(state, skin, palette, "DualQuatSkinningJob");
}
BENCHMARK(BM_CpuDualQuatSkinning)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

/// One Gpu and one imported model for the whole run.
struct Device {
  std::unique_ptr<gpu::Gpu> gpu;
  std::shared_ptr<const ModelResources> model;
  std::shared_ptr<const ModelResources> morphed;  ///< the same with 8 sparse morph targets
  std::string error;
  std::uint32_t vertices = 0;
};

/// `asset` with `count` targets, each moving every (1 / share)-th vertex of every mesh.
ModelAsset withTargets(const ModelAsset& asset, int count, float share) {
  ModelAsset a = asset;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> d(-0.01f, 0.01f);
  const auto step = static_cast<std::uint32_t>(1.0f / share);
  for (int t = 0; t < count; ++t) {
    a.morph_channels.push_back({"t" + std::to_string(t), 0.0f});
    for (MeshData& m : a.meshes) {
      MorphTarget mt;
      mt.name = a.morph_channels.back().name;
      mt.channel = t;
      for (std::uint32_t v = std::uint32_t(t) % step; v < m.positions.size(); v += step) {
        mt.vertices.push_back(v);
        mt.delta_positions.push_back({d(rng), d(rng), d(rng)});
        mt.delta_normals.push_back({d(rng), d(rng), d(rng)});
      }
      m.morph_targets.push_back(std::move(mt));
    }
  }
  return a;
}

Device& device() {
  static Device d = [] {
    Device r;
    if (!gpu::Gpu::available()) {
      r.error = "no Vulkan device";
      return r;
    }
    gpu::GpuOptions o;
    o.validation = false;  // measure the driver, not the layer
    auto g = gpu::Gpu::create(o);
    if (!g) {
      r.error = g.error().str();
      return r;
    }
    r.gpu = std::move(*g);
    ImporterRegistry reg;
    reg.add(makeColladaImporter());
    auto asset = reg.import(fs::path(OSSA_BENCH_DATA_DIR) / "char10k.dae");
    if (!asset) {
      r.error = asset.error().str();
      return r;
    }
    for (const MeshData& m : asset->meshes) r.vertices += std::uint32_t(m.vertexCount());
    auto morphed = createModelResources(*r.gpu, withTargets(*asset, 8, 0.1f));
    if (!morphed) {
      r.error = morphed.error().str();
      return r;
    }
    r.morphed = *morphed;
    auto model = createModelResources(*r.gpu, std::move(*asset));
    if (!model) {
      r.error = model.error().str();
      return r;
    }
    r.model = *model;
    return r;
  }();
  return d;
}

/// How spawnCrowd lays a crowd out.
struct CrowdLayout {
  int side = 0;                ///< characters per row (0: the square root, rounded up)
  float spacing = 0.9f;        ///< metres between neighbours
  bool centred = false;        ///< the grid centred on the origin (else from it along +x and -z)
  bool stagger = true;         ///< each character at its own time in the clip
  const char* clip = "walk";   ///< the clip played (null or not found: the model's first)
  bool dq = false;             ///< dual-quaternion skinning
};

/// `characters` of `model` on a grid, row by row (row 0 at the largest z), posed
/// (updateScene(0)); returns their roots.
std::vector<Entity> spawnCrowd(const std::shared_ptr<const ModelResources>& model, World& world, int characters,
                               const CrowdLayout& layout = {}) {
  auto clip = layout.clip ? model->findClip(layout.clip) : nullptr;
  if (!clip && !model->clips.empty()) clip = model->clips.front();
  const int side = layout.side > 0 ? layout.side : int(std::ceil(std::sqrt(double(characters))));
  const float centre = layout.centred ? 0.5f * float(side - 1) : 0.0f;
  std::vector<Entity> roots;
  for (int i = 0; i < characters; ++i) {
    Trs place;
    place.translation = vec3((float(i % side) - centre) * layout.spacing, 0.0f, (centre - float(i / side)) * layout.spacing);
    Entity root = spawnCharacter(world, model, place, clip);
    auto& p = world.get<AnimationPlayer>(root);
    if (p.clip && layout.stagger) p.time = p.clip->start() + std::fmod(float(i) * 0.377f, p.clip->duration());
    roots.push_back(root);
  }
  if (layout.dq) setSkinningMethod(world, SkinningMethod::dual_quaternion);
  updateScene(world, 0.0f);
  return roots;
}

/// The camera BM_Frame, BM_Look and BM_MorphFrame frame their crowd with.
Camera framingCamera(World& world) { return Orbit::framing(posedBounds(world), 0.8f, 0.5f, 0.3f).camera(); }

void BM_Frame(benchmark::State& state) {
  Device& dev = device();
  if (!dev.gpu || !dev.model) {
    state.SkipWithError(dev.error.c_str());
    return;
  }
  const int characters = int(state.range(0));
  const bool skinned = state.range(1) != 0;
  const bool dq = state.range(2) != 0;
  dev.gpu->setMsaa(1);  // the skinning comparison, without the look (BM_Look has that)
  World world;
  CrowdLayout layout;
  layout.dq = dq;
  spawnCrowd(dev.model, world, characters, layout);
  const Camera camera = framingCamera(world);
  RenderSettings settings;
  settings.skinning = skinned;
  SceneRenderer renderer;
  std::vector<mat4> upload_scratch;
  // Warm-up: targets, palette buffers and pipelines are created on first use.
  for (int i = 0; i < 3; ++i) {
    if (!renderer.renderOffscreen(*dev.gpu, world, camera, kWidth, kHeight, nullptr, settings).ok()) {
      state.SkipWithError("renderOffscreen failed");
      return;
    }
  }
  dev.gpu->waitIdle();
  using clock = std::chrono::steady_clock;
  double anim_ns = 0, build_ns = 0, upload_ns = 0, frame_ns = 0;
  const float aspect = float(kWidth) / float(kHeight);
  for (auto _ : state) {
    const auto t0 = clock::now();
    if (skinned) updateScene(world, 1.0f / 60.0f);
    const auto t1 = clock::now();
    const gpu::FrameDesc& frame = renderer.build(world, camera, aspect, settings);
    const auto t2 = clock::now();
    // The host write of the palettes (what uploadFrameData memcpy's into the mapped buffer).
    upload_scratch.resize(frame.palettes.size());
    std::memcpy(upload_scratch.data(), frame.palettes.data(), frame.palettes.size_bytes());
    benchmark::ClobberMemory();
    const auto t3 = clock::now();
    if (!dev.gpu->renderOffscreen(frame, kWidth, kHeight, nullptr).ok()) {
      state.SkipWithError("renderOffscreen failed");
      return;
    }
    dev.gpu->waitIdle();
    const auto t4 = clock::now();
    auto ns = [](auto a, auto b) { return std::chrono::duration<double, std::nano>(b - a).count(); };
    anim_ns += ns(t0, t1);
    build_ns += ns(t1, t2);
    upload_ns += ns(t2, t3);
    // The frame as it would run: the copy above is a measurement only, not part of it.
    frame_ns += ns(t0, t4) - ns(t2, t3);
  }
  const double it = double(state.iterations());
  state.counters["anim_ms"] = anim_ns / it * 1e-6;
  state.counters["build_ms"] = build_ns / it * 1e-6;
  state.counters["upload_ms"] = upload_ns / it * 1e-6;
  state.counters["frame_ms"] = frame_ns / it * 1e-6;
  state.counters["palette_share"] = frame_ns > 0 ? (build_ns + upload_ns) / frame_ns : 0.0;
  state.counters["vertices"] = double(dev.vertices) * characters;
  state.counters["palette_kb"] = double(renderer.paletteCount() * sizeof(mat4)) / 1024.0;
  state.counters["palette_bytes"] = double(renderer.paletteCount() * sizeof(mat4));
}
BENCHMARK(BM_Frame)
    ->ArgsProduct({{1, 16, 64}, {0, 1}, {0}})
    ->Args({16, 1, 1})
    ->Args({64, 1, 1})
    ->ArgNames({"chars", "skinned", "dq"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// The nearest row of a crowd on screen: the pixel box around the characters of row `row`.
struct PixelBox {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};

/// How two images differ within `box`: the mean absolute error (RGB, 0..1) and the 99th
/// percentile of each pixel's largest channel difference (0..1).
struct ImageError {
  double mae = 0.0, p99 = 0.0;
};

ImageError imageError(const gpu::ImageRgba8& a, const gpu::ImageRgba8& b, const PixelBox& box) {
  double sum = 0.0;
  std::vector<int> worst;
  for (int y = std::max(box.y0, 0); y <= std::min(box.y1, a.height - 1); ++y)
    for (int x = std::max(box.x0, 0); x <= std::min(box.x1, a.width - 1); ++x) {
      int w = 0;
      for (int c = 0; c < 3; ++c) {
        const int d = std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c]));
        sum += d / 255.0;
        w = std::max(w, d);
      }
      worst.push_back(w);
    }
  if (worst.empty()) return {};
  const auto k = worst.begin() + std::ptrdiff_t(worst.size() * 99 / 100);
  std::nth_element(worst.begin(), k, worst.end());
  return {sum / (3.0 * double(worst.size())), *k / 255.0};
}

/// The studio environment on the device, set once (BM_Crowd and BM_Look light with it).
bool studioEnvironment(Device& dev) {
  static const bool ok = dev.gpu->setEnvironment(environmentMaps(studioRadiance())).ok();
  return ok;
}

/// The crowd of BM_Crowd: 1000 sample characters on a 32 x 32 grid playing clip K (3: mixed),
/// the camera that fits the grid's width, and the renderer that draws it.
struct CrowdScene {
  std::shared_ptr<const ModelResources> sample;
  World world;
  std::vector<Entity> roots;
  Camera camera;
  SceneRenderer renderer;
  RenderSettings on, off;  // on: culling + LOD at the defaults (1.2 px); off: both off
};

/// The sample, imported and uploaded once (its levels built before it returns), or null with `error`.
std::shared_ptr<const ModelResources> crowdSample(Device& dev, std::string& error) {
  static std::shared_ptr<const ModelResources> sample;
  if (sample) return sample;
  ImporterRegistry reg;
  reg.add(makeColladaImporter());
  auto asset = reg.import(fs::path(OSSA_SOURCE_DIR) / "assets/character.dae");
  if (!asset) return error = asset.error().str(), nullptr;
  auto model = createModelResources(*dev.gpu, std::move(*asset));
  if (!model) return error = model.error().str(), nullptr;
  return sample = *model;
}

constexpr int kCrowdSide = 32, kCrowdCount = 1000;

void spawnCrowdScene(CrowdScene& c, int clip) {
  constexpr const char* kClips[] = {"idle", "walk", "wave"};
  constexpr float kCloser = 0.62f;  // Orbit::framing fits the bounding sphere; this fits the grid's width
  CrowdLayout layout;
  layout.side = kCrowdSide;
  layout.spacing = std::max(c.sample->bind_bounds.extent().x, c.sample->bind_bounds.extent().z) * 1.3f;
  layout.centred = true;
  layout.clip = clip < 3 ? kClips[clip] : kClips[0];
  c.roots = spawnCrowd(c.sample, c.world, kCrowdCount, layout);
  if (clip == 3)  // a mixed crowd: character i plays clip i % 3, each at its own time
    for (std::size_t i = 0; i < c.roots.size(); ++i) {
      auto& p = c.world.get<AnimationPlayer>(c.roots[i]);
      p.clip = c.sample->findClip(kClips[i % 3]);
      if (p.clip) p.time = p.clip->start() + std::fmod(float(i) * 0.377f, p.clip->duration());
    }
  updateScene(c.world, 0.0f);
  // Looking down -Z (yaw 0): row 0, at the largest z, is the nearest.
  Orbit orbit = Orbit::framing(posedBounds(c.world), 0.8f, 0.0f, 0.35f);
  orbit.distance *= kCloser;
  c.camera = orbit.camera();
  c.off.culling = c.off.lod = false;
  c.on.viewport_height = c.off.viewport_height = kHeight;
}

/// Both frames' times over the benchmark's iterations: wall clock, the process's CPU time over
/// the render and the wait for it (every thread: lavapipe's raster threads included; steadier
/// than the wall clock on a shared machine) and the triangles the draws submit (before
/// back-face culling).
struct CrowdTimes {
  double on_ns = 0, off_ns = 0, on_cpu_ns = 0, off_cpu_ns = 0, on_tris = 0, off_tris = 0;
};

double processCpuNs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e9 + double(t.tv_nsec);
}

/// The triangles `frame`'s draws submit, from the levels of the sample's parts.
double drawnTriangles(const CrowdScene& c, const gpu::FrameDesc& frame) {
  double tris = 0;
  const auto& built = c.sample->lod_build->parts();
  for (const gpu::DrawItem& d : frame.draws)
    for (std::size_t p = 0; p < c.sample->parts.size() && p < built.size(); ++p)
      if (c.sample->parts[p].gpu_mesh.id == d.mesh.id && !built[p].gpu.levels.empty()) {
        const auto& levels = built[p].gpu.levels;
        tris += double(levels[std::min<std::size_t>(d.lod, levels.size() - 1)].count / 3) * d.instance_count;
      }
  return tris;
}

/// Times the animated frame with LOD off, then on, each iteration.
bool timeCrowd(benchmark::State& state, Device& dev, CrowdScene& c, CrowdTimes& t) {
  using clock = std::chrono::steady_clock;
  auto frame = [&](const RenderSettings& settings, double& ns, double& cpu_ns, double& tris) {
    const auto t0 = clock::now();
    updateScene(c.world, 1.0f / 60.0f);
    const gpu::FrameDesc& f = c.renderer.build(c.world, c.camera, float(kWidth) / float(kHeight), settings);
    const double c0 = processCpuNs();  // the device's work: lavapipe's threads (the rest is a few ms)
    const bool ok = dev.gpu->renderOffscreen(f, kWidth, kHeight, nullptr).ok();
    dev.gpu->waitIdle();
    cpu_ns += processCpuNs() - c0;
    ns += std::chrono::duration<double, std::nano>(clock::now() - t0).count();
    tris += drawnTriangles(c, f);
    return ok;
  };
  for (auto _ : state)
    if (!frame(c.off, t.off_ns, t.off_cpu_ns, t.off_tris) || !frame(c.on, t.on_ns, t.on_cpu_ns, t.on_tris)) return false;
  return true;
}

void reportCrowdTimes(benchmark::State& state, const CrowdScene& c, const CrowdTimes& t) {
  const double it = double(state.iterations());
  state.counters["on_ms"] = t.on_ns / it * 1e-6;
  state.counters["off_ms"] = t.off_ns / it * 1e-6;
  state.counters["ratio"] = t.off_ns > 0 ? t.on_ns / t.off_ns : 0.0;
  state.counters["cpu_ratio"] = t.off_cpu_ns > 0 ? t.on_cpu_ns / t.off_cpu_ns : 0.0;
  state.counters["on_cpu_ms"] = t.on_cpu_ns / it * 1e-6;
  state.counters["off_cpu_ms"] = t.off_cpu_ns / it * 1e-6;
  state.counters["tri_ratio"] = t.off_tris > 0 ? t.on_tris / t.off_tris : 0.0;
  const CrowdStats stats = c.renderer.crowdStats();
  state.counters["culled"] = stats.culled;
  for (int k = 0; k < kMaxLodLevels; ++k)
    if (stats.per_level[std::size_t(k)]) state.counters["L" + std::to_string(k)] = stats.per_level[std::size_t(k)];
}

/// The set-up of BM_Crowd: the sample, MSAA M, the crowd; false: skipped.
bool setUpCrowd(benchmark::State& state, Device& dev, CrowdScene& c, int clip, int msaa) {
  if (!dev.gpu) return state.SkipWithError(dev.error.c_str()), false;
  std::string error;
  c.sample = crowdSample(dev, error);
  if (!c.sample) return state.SkipWithError(error.c_str()), false;
  if (!c.sample->lod_build) return state.SkipWithError("the sample has no levels of detail"), false;
  if (dev.gpu->setMsaa(msaa) != msaa) return state.SkipWithError("MSAA count not supported"), false;
  if (!studioEnvironment(dev)) return state.SkipWithError("setEnvironment failed"), false;
  spawnCrowdScene(c, clip);
  return true;
}

/// Two warm-up frames of each kind, unanimated, the last ones read back into `on` and `off`.
bool warmUpCrowd(Device& dev, CrowdScene& c, gpu::ImageRgba8* on, gpu::ImageRgba8* off) {
  const float aspect = float(kWidth) / float(kHeight);
  for (int i = 0; i < 2; ++i)
    if (!dev.gpu->renderOffscreen(c.renderer.build(c.world, c.camera, aspect, c.off), kWidth, kHeight, i ? off : nullptr).ok() ||
        !dev.gpu->renderOffscreen(c.renderer.build(c.world, c.camera, aspect, c.on), kWidth, kHeight, i ? on : nullptr).ok())
      return false;
  return true;
}

/// The pixel box around the bounding spheres of the nearest row.
PixelBox nearestRowBox(const CrowdScene& c) {
  const mat4 vp = projectionMatrix(c.camera, float(kWidth) / float(kHeight)) * viewMatrix(c.camera);
  PixelBox box;
  for (std::size_t i = 0; i < std::size_t(kCrowdSide) && i < c.roots.size(); ++i) {
    const Entity e = c.roots[i];
    const Sphere s = characterBounds(c.world.get<Skeleton>(e), c.world.get<Transform>(e).world,
                                     c.world.get<CharacterLod>(e).skin_margin);
    for (int k = 0; k < 8; ++k) {
      const vec3 v = s.center + s.radius * vec3((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
      const vec2 px = projectToPixel(vp, v, kWidth, kHeight);
      box = {std::min(box.x0, int(px.x)), std::min(box.y0, int(px.y)), std::max(box.x1, int(px.x)), std::max(box.y1, int(px.y))};
    }
  }
  return box;
}

void BM_Crowd(benchmark::State& state) {
  Device& dev = device();
  CrowdScene c;
  const int clip = int(state.range(0)), msaa = int(state.range(1));
  if (!setUpCrowd(state, dev, c, clip, msaa)) return;
  gpu::ImageRgba8 img_on, img_off;
  if (!warmUpCrowd(dev, c, &img_on, &img_off)) return state.SkipWithError("renderOffscreen failed");
  const PixelBox box = nearestRowBox(c);
  const ImageError near = imageError(img_on, img_off, box);
  const ImageError whole = imageError(img_on, img_off, PixelBox{0, 0, kWidth - 1, kHeight - 1});
  CrowdTimes t;
  if (!timeCrowd(state, dev, c, t)) return state.SkipWithError("renderOffscreen failed");
  reportCrowdTimes(state, c, t);
  state.counters["near_mae"] = near.mae;
  state.counters["near_p99"] = near.p99;
  state.counters["frame_mae"] = whole.mae;
  state.counters["frame_p99"] = whole.p99;
  state.counters["near_px"] = double(box.x1 - box.x0 + 1) * double(box.y1 - box.y0 + 1);
  // The two frames, for a look (the current folder: bench-results/ when run by scripts/bench.sh).
  const std::string tag = "crowd_" + std::to_string(clip) + "_msaa" + std::to_string(msaa);
  (void)writePng(tag + "_lod_on.png", img_on.width, img_on.height, img_on.pixels);
  (void)writePng(tag + "_lod_off.png", img_off.width, img_off.height, img_off.pixels);
}
BENCHMARK(BM_Crowd)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 4}})
    ->ArgNames({"clip", "msaa"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// BM_Look/C/L: the animated, skinned frame of C characters with the default look
// (L = 1: shadows + ground + 4x MSAA, as `ossa view` and `ossa render` draw) against
// the same frame with all three off (L = 0: the baseline), 1280x720, GPU work included.
// At 16 characters also the parts: L = 2 shadows + ground at 1x, L = 3 4x MSAA alone.
void BM_Look(benchmark::State& state) {
  Device& dev = device();
  if (!dev.gpu || !dev.model) {
    state.SkipWithError(dev.error.c_str());
    return;
  }
  const int characters = int(state.range(0));
  // 1: all three (and the environment, tone mapped); 2: shadows + ground only; 3: 4x MSAA only; 4: shadows only; 5: ground only
  const int look = int(state.range(1));
  const int samples = dev.gpu->setMsaa(look == 1 || look == 3 ? 4 : 1);
  World world;
  spawnCrowd(dev.model, world, characters);
  const Camera camera = framingCamera(world);
  RenderSettings settings;
  settings.shadows = look == 1 || look == 2 || look == 4;
  settings.ground = look == 1 || look == 2 || look == 5;
  // 1 is `ossa view`'s and `render`'s look: the studio environment's light and PBR Neutral
  // tone mapping besides the three; every other look draws without the environment.
  if (!studioEnvironment(dev)) {
    state.SkipWithError("setEnvironment failed");
    return;
  }
  settings.environment_intensity = look == 1 ? 1.0f : 0.0f;
  settings.tonemap = look == 1 ? gpu::Tonemap::neutral : gpu::Tonemap::none;
  SceneRenderer renderer;
  for (int i = 0; i < 3; ++i) {  // warm-up: targets, buffers, pipelines
    if (!renderer.renderOffscreen(*dev.gpu, world, camera, kWidth, kHeight, nullptr, settings).ok()) {
      state.SkipWithError("renderOffscreen failed");
      return;
    }
  }
  dev.gpu->waitIdle();
  for (auto _ : state) {
    updateScene(world, 1.0f / 60.0f);
    if (!renderer.renderOffscreen(*dev.gpu, world, camera, kWidth, kHeight, nullptr, settings).ok()) {
      state.SkipWithError("renderOffscreen failed");
      return;
    }
    dev.gpu->waitIdle();
  }
  state.counters["msaa"] = samples;
}
BENCHMARK(BM_Look)
    ->ArgsProduct({{1, 16, 64}, {0, 1}})
    ->Args({16, 2})
    ->Args({16, 3})
    ->Args({16, 4})
    ->Args({16, 5})
    ->ArgNames({"chars", "look"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// One skinned frame (updateScene + build + render + wait), with or without morphs.
void BM_MorphFrame(benchmark::State& state) {
  Device& dev = device();
  if (!dev.gpu || !dev.model || !dev.morphed) {
    state.SkipWithError(dev.error.c_str());
    return;
  }
  const int characters = int(state.range(0));
  const auto& model = state.range(1) != 0 ? dev.morphed : dev.model;
  World world;
  CrowdLayout layout;
  layout.stagger = false;  // every character at the clip's start
  for (Entity root : spawnCrowd(model, world, characters, layout))
    if (auto* mw = world.try_get<MorphWeights>(root))
      for (std::size_t t = 0; t < 4; ++t) mw->set(t * 2, 0.25f + 0.1f * float(t));  // 4 of the 8 active
  updateScene(world, 0.0f);
  const Camera camera = framingCamera(world);
  SceneRenderer renderer;
  for (int i = 0; i < 3; ++i)
    if (!renderer.renderOffscreen(*dev.gpu, world, camera, kWidth, kHeight, nullptr).ok()) {
      state.SkipWithError("renderOffscreen failed");
      return;
    }
  dev.gpu->waitIdle();
  for (auto _ : state) {
    updateScene(world, 1.0f / 60.0f);
    if (!renderer.renderOffscreen(*dev.gpu, world, camera, kWidth, kHeight, nullptr).ok()) {
      state.SkipWithError("renderOffscreen failed");
      return;
    }
    dev.gpu->waitIdle();
  }
  state.counters["vertices"] = double(dev.vertices) * characters;
}
BENCHMARK(BM_MorphFrame)
    ->ArgsProduct({{64}, {0, 1}})
    ->ArgNames({"chars", "morphs"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// Gpu::create, the sample's resources and the first frame of one character with the default look
/// (shadows, ground, 4x MSAA), linear (dq = 0) or dual-quaternion (dq = 1) skinning: what
/// building the pipelines on first use saves (docs/performance.md). Counter create_ms: Gpu::create alone.
void BM_FirstFrame(benchmark::State& state) {
  Device& dev = device();  // the import, shared; each iteration builds its own Gpu
  if (!dev.gpu || !dev.model) {
    state.SkipWithError(dev.error.c_str());
    return;
  }
  const bool dq = state.range(0) != 0;
  ImporterRegistry reg;
  reg.add(makeColladaImporter());
  auto asset = reg.import(fs::path(OSSA_BENCH_DATA_DIR) / "char10k.dae");
  if (!asset) {
    state.SkipWithError(asset.error().str().c_str());
    return;
  }
  using clock = std::chrono::steady_clock;
  double create_ns = 0;
  for (auto _ : state) {
    gpu::GpuOptions o;
    o.validation = false;
    const auto t0 = clock::now();
    auto g = gpu::Gpu::create(o);
    create_ns += std::chrono::duration<double, std::nano>(clock::now() - t0).count();
    if (!g) {
      state.SkipWithError(g.error().str().c_str());
      return;
    }
    auto model = createModelResources(**g, *asset);
    if (!model) {
      state.SkipWithError(model.error().str().c_str());
      return;
    }
    World world;
    spawnCharacter(world, *model, Trs{}, (*model)->findClip("walk"));
    if (dq) setSkinningMethod(world, SkinningMethod::dual_quaternion);
    updateScene(world, 0.0f);
    const Camera camera = Orbit::framing(posedBounds(world), 0.8f, 0.5f, 0.3f).camera();
    RenderSettings settings;
    settings.shadows = settings.ground = true;
    SceneRenderer renderer;
    if (!renderer.renderOffscreen(**g, world, camera, kWidth, kHeight, nullptr, settings).ok()) {
      state.SkipWithError("renderOffscreen failed");
      return;
    }
    (*g)->waitIdle();
  }
  state.counters["create_ms"] = create_ns / double(state.iterations()) * 1e-6;
}
BENCHMARK(BM_FirstFrame)->Arg(0)->Arg(1)->ArgName("dq")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  ossa::keepFrameMemoryInHeap();  // as the ossa program does (docs/performance.md)
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
