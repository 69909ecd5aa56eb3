// ossa pose MODEL --time T [--clip NAME] [--gpu] [--out FILE]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "anim_args.hpp"
#include "app.hpp"
#include "ossa/anim/morph_job.hpp"
#include "ossa/anim/playback.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/assets/image_io.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/render/skin_palette.hpp"

namespace ossa::app {
namespace {

/// Morphs the mesh on the CPU when it has targets and the character weights them; false on bad data.
bool morphOnCpu(const MeshData& m, const MorphWeights* mw, std::vector<vec3>& positions, std::vector<vec3>& normals) {
  positions.resize(m.positions.size());
  normals.resize(m.normals.size());
  anim::MorphJob mj = anim::MorphJob::forMesh(m);
  mj.weights = mw->weights;
  mj.out_positions = positions;
  mj.out_normals = normals;
  return mj.run();
}

/// The mesh's morphed, then skinned positions under its method: the real shader (gpu), or the CPU reference jobs.
Result<std::vector<vec3>> skinMesh(const SkinnedMesh& mesh, const MorphWeights* mw, gpu::Gpu* gpu) {
  const MeshData& m = *mesh.data;
  if (gpu) {
    std::vector<mat4> palette;
    const gpu::PaletteLayout layout = appendGpuPalette(mesh, mat4(1.0f), palette);
    return gpu->skinOnGpu(mesh.mesh, palette, layout, mw ? std::span<const float>(mw->weights) : std::span<const float>());
  }
  const auto bad = [&] { return makeError(Errc::invalid_data, "mesh '" + m.name + "' has inconsistent skinning or morph data"); };
  std::vector<vec3> morphed_p, morphed_n;
  const bool morphed = mw && !m.morph_targets.empty();
  if (morphed && !morphOnCpu(m, mw, morphed_p, morphed_n)) return bad();
  std::vector<vec3> positions(m.positions.size()), normals(m.normals.size());
  anim::SkinningSpans spans = anim::SkinningSpans::forMesh(m);
  if (morphed) spans.positions = morphed_p, spans.normals = morphed_n;
  spans.out_positions = positions;
  spans.out_normals = normals;
  if (!skinOnCpu(mesh, spans)) return bad();
  return positions;
}

/// A matrix as 16 numbers, column-major (the JSON contract of docs/cli.md).
nlohmann::json matrixJson(const mat4& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) a.push_back(m[c][r]);
  return a;
}

/// Every joint's world matrix: the entity's world times the joint's model-space matrix.
nlohmann::json jointsJson(const Skeleton& skel, const mat4& world) {
  nlohmann::json joints = nlohmann::json::array();
  for (std::size_t i = 0; i < skel.model.size(); ++i)
    joints.push_back({{"name", skel.asset->names[i]}, {"world", matrixJson(world * skel.model[i])}});
  return joints;
}

/// `positions` moved by the entity's world matrix (untouched when it is the identity).
void toWorld(std::vector<vec3>& positions, const mat4& world) {
  if (world == mat4(1.0f)) return;
  for (vec3& p : positions) p = vec3(world * vec4(p, 1.0f));
}

/// Every player paused at document time `time` of the base clip; each layer at the base's
/// playback time (time since its first key) looped to its own length. One frame.
void poseAt(World& world, Entity root, float time) {
  AnimationPlayer& player = world.get<AnimationPlayer>(root);
  player.time = time;
  player.playing = false;
  if (auto* layers = world.try_get<AnimationLayers>(root)) {
    const float playback = player.clip ? time - player.clip->start() : time;
    for (AnimationLayer& l : layers->layers) {
      l.player.playing = false;
      if (l.player.clip)
        l.player.time = anim::advanceTime(l.player.clip->start(), playback, 1.0f, true, l.player.clip->start(), l.player.clip->end());
    }
  }
  updateScene(world, 0.0f);
}

/// With root motion or a graph: the character plays from its clips' starts and steps by
/// `step` seconds until playback time `time`, so accumulated motion is real.
Status simulate(World& world, double time, double step) {
  if (time < 0.0) return makeError(Errc::invalid_argument, "--time: with root motion or a graph, T is playback time from 0 (not negative)");
  if (time / step > 1e6) return makeError(Errc::invalid_argument, "--time / --step: more than a million steps");
  updateScene(world, 0.0f);
  for (double t = 0.0; t < time;) {
    const double dt = std::min(step, time - t);
    updateScene(world, static_cast<float>(dt));
    t += dt;
  }
  return {};
}

/// One mesh of pose's output: its positions skinned (and moved by the entity's world
/// matrix), its bind pose and the file's position index of each vertex.
Result<nlohmann::json> meshJson(const SkinnedMesh& mesh, const MorphWeights* mw, gpu::Gpu* gpu, const Skeleton& rest_skeleton,
                                const mat4& entity_world) {
  using nlohmann::json;
  const MeshData& m = *mesh.data;
  auto skinned = skinMesh(mesh, mw, gpu);
  if (!skinned) return skinned.error();
  toWorld(*skinned, entity_world);
  json pos = json::array(), rest = json::array();
  for (const vec3& p : *skinned) pos.push_back({p.x, p.y, p.z});
  // Bind pose (the base mesh, before morphs): a skin's bind-shape positions; a static mesh sits at its node's rest transform.
  const mat4 rest_m = m.skin.rigid && !m.skin.joints.empty() ? rest_skeleton.model[static_cast<std::size_t>(m.skin.joints[0])]
                                                             : m.skin.bind_shape;
  for (const vec3& p : m.positions) {
    const vec3 r = vec3(rest_m * vec4(p, 1.0f));
    rest.push_back({r.x, r.y, r.z});
  }
  json mj;
  mj["name"] = m.name;
  mj["positions"] = std::move(pos);
  mj["rest"] = std::move(rest);
  mj["source_index"] = m.source_index;
  return mj;
}

}  // namespace

int runPose(const PoseArgs& args) {
  if (!std::isfinite(args.time)) return fail("--time must be a finite number of seconds");
  std::unique_ptr<gpu::Gpu> gpu;
  if (args.gpu) {
    gpu::GpuOptions o = gpuOptionsFromEnvironment();
    o.validation = o.require_validation = args.load.validate;
    auto g = gpu::Gpu::create(o);
    if (!g) return fail(describe(g.error()));
    gpu = std::move(*g);
  }
  UploadOptions upload;
  upload.lod = false;  // --gpu skins every vertex at full detail: no level is drawn
  auto model = loadResources(args.model, args.load.clip_files, gpu.get(), nullptr, args.textures.importOptions(), upload,
                            args.load.retarget, args.load.retarget_ik == "on");
  if (!model) return fail(describe(model.error()));
  auto clip = pickClip(**model, args.clip);
  if (!clip) return fail(args.model + ": " + clip.error().message);

  auto morphs = parseMorphOverrides(**model, args.morphs);
  if (!morphs) return fail(morphs.error().message);

  auto setup = parseCharacterSetup(**model, args.anim, false);
  if (!setup) return fail(setupError(args.model, setup.error()));

  World world;
  Entity root = spawnCharacter(world, *model, Trs{}, *clip);
  applyMorphOverrides(world, *morphs);
  addCharacterSetup(world, {root}, *setup);
  SkinningMethod method = SkinningMethod::linear;
  parseSkinningMethod(args.skinning, method);  // CLI11 checked the spelling
  setSkinningMethod(world, method);
  const auto* rm = world.try_get<RootMotion>(root);
  if ((rm && rm->enabled) || world.try_get<AnimGraphInstance>(root)) {
    if (auto st = simulate(world, args.time, args.anim.step); !st) return fail(st.error().message);
  } else {
    poseAt(world, root, static_cast<float>(args.time));
  }

  const Skeleton rest_skeleton = makeSkeleton((*model)->skeleton);
  using nlohmann::json;
  json j;
  j["model"] = args.model;
  j["clip"] = *clip ? json((*clip)->name()) : json(nullptr);
  j["time"] = args.time;
  j["skinning"] = args.gpu ? "gpu" : "cpu";
  j["method"] = skinningMethodName(method);
  j["space"] = "engine";
  const mat4 entity_world = world.get<Transform>(root).world;
  j["transform"] = matrixJson(entity_world);
  j["joints"] = jointsJson(world.get<Skeleton>(root), entity_world);
  const MorphWeights* mw = world.try_get<MorphWeights>(root);
  j["meshes"] = json::array();
  for (auto [e, mesh] : world.view<const SkinnedMesh>()) {
    auto mj = meshJson(mesh, mw, gpu.get(), rest_skeleton, entity_world);
    if (!mj) return fail(mj.error().code == Errc::invalid_data ? args.model + ": " + mj.error().message : describe(mj.error()));
    j["meshes"].push_back(std::move(*mj));
  }
  if (gpu && args.load.validate)
    if (const int rc = failOnValidationMessages(*gpu); rc != 0) return rc;  // nothing written
  const std::string text = j.dump() + "\n";
  if (args.out.empty() || args.out == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return 0;
  }
  if (auto st = writeFileAtomic(args.out, text); !st) return fail(describe(st.error()));
  return 0;
}

}  // namespace ossa::app
