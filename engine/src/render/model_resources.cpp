#include "ossa/render/model_resources.hpp"

#include <algorithm>

#include "ossa/anim/dual_quat_skinning_job.hpp"
#include "ossa/anim/morph_job.hpp"
#include "ossa/anim/skinning_job.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/render/mesh_lod.hpp"
#include "ossa/render/skin_palette.hpp"

namespace ossa {

std::shared_ptr<const AnimationClip> ModelResources::findClip(std::string_view name) const {
  int i = clipIndex(name);
  return i < 0 ? nullptr : clips[static_cast<std::size_t>(i)];
}

int ModelResources::clipIndex(std::string_view name) const {
  for (std::size_t i = 0; i < clips.size(); ++i)
    if (clips[i]->name() == name) return static_cast<int>(i);
  return -1;
}

int ModelResources::morphIndex(std::string_view name) const {
  for (std::size_t i = 0; i < morph_channels.size(); ++i)
    if (morph_channels[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

Result<std::shared_ptr<ModelResources>> buildCpu(ModelAsset& asset) {
  auto res = std::make_shared<ModelResources>();
  res->skeleton = std::make_shared<const SkeletonData>(std::move(asset.skeleton));
  res->morph_channels = asset.morph_channels;
  for (MeshData& m : asset.meshes) {
    ModelResources::Part part;
    if (m.material >= 0 && static_cast<std::size_t>(m.material) < asset.materials.size()) {
      const MaterialData& mat = asset.materials[static_cast<std::size_t>(m.material)];
      part.base_color = vec4(vec3(mat.base_color), mat.opacity);
      part.shading = shadingOf(mat);
    }
    for (const vec3& p : m.positions) res->bind_bounds.add(vec3(m.skin.bind_shape * vec4(p, 1.0f)));
    res->lod.skin_margin = std::max(res->lod.skin_margin, skinMargin(m));
    part.mesh = std::make_shared<const MeshData>(std::move(m));
    res->parts.push_back(std::move(part));
  }
  for (const ClipData& c : asset.clips) {
    auto bound = AnimationClip::bind(c, *res->skeleton);
    if (!bound) {
      Error e = bound.error();
      e.message = "clip '" + c.name + "': " + e.message;
      return e;
    }
    res->clips.push_back(std::make_shared<const AnimationClip>(std::move(*bound)));
  }
  return res;
}

/// Positions of `mesh` as `sm` is posed now, model space (linear or dual-quaternion skinning).
std::vector<vec3> posedPositions(const SkinnedMesh& sm) {
  const MeshData& m = *sm.data;
  std::vector<vec3> out(m.positions.size());
  bool ok = false;
  if (sm.skinning == SkinningMethod::dual_quaternion) {
    anim::DualQuatSkinningJob job = anim::DualQuatSkinningJob::forMesh(m);
    job.normals = {};
    job.palette = sm.dq_palette;
    if (sm.dq_scaled) job.scale = sm.dq_scale;
    job.out_positions = out;
    ok = job.run();
  } else {
    anim::SkinningJob job = anim::SkinningJob::forMesh(m);
    job.normals = {};
    job.palette = sm.palette;
    job.out_positions = out;
    ok = job.run();
  }
  if (!ok) out.clear();
  return out;
}

/// Per part, per clip of the model, the part's positions in poses of that clip (sampled at
/// kSamples times from start to end, under linear and dual-quaternion skinning): what the
/// levels of detail are measured against (LodOptions::pose_sets). Not `sampled`: every
/// clip's set empty.
std::vector<std::vector<std::vector<std::vector<vec3>>>> clipPoses(const std::shared_ptr<const ModelResources>& res,
                                                                    bool sampled) {
  constexpr int kSamples = 5;
  std::vector<std::vector<std::vector<std::vector<vec3>>>> poses(res->parts.size());
  for (auto& p : poses) p.resize(res->clips.size());
  if (res->clips.empty() || !sampled) return poses;
  World world;
  const Entity root = spawnCharacter(world, res, Trs{}, res->clips.front());
  AnimationPlayer& player = world.get<AnimationPlayer>(root);
  player.loop = false;
  for (std::size_t c = 0; c < res->clips.size(); ++c)
    for (SkinningMethod method : {SkinningMethod::linear, SkinningMethod::dual_quaternion})
      for (int i = 0; i < kSamples; ++i) {
        player.clip = res->clips[c];
        player.time = player.clip->start() + player.clip->duration() * float(i) / float(kSamples - 1);
        setSkinningMethod(world, method);
        updateScene(world, 0.0f);
        for (auto [e, sm] : world.view<const SkinnedMesh>()) {
          (void)e;
          for (std::size_t p = 0; p < res->parts.size(); ++p)
            if (sm.data == res->parts[p].mesh) poses[p][c].push_back(posedPositions(sm));
        }
      }
  return poses;
}

/// An asset built by hand (not through ImporterRegistry, which validates) is checked before
/// anything reads it: NaN positions or out-of-range indices would otherwise reach the levels
/// of detail and the GPU buffers.
Status validated(const ModelAsset& asset) {
  if (Status v = asset.validate(); !v) {
    Error e = v.error();
    e.message = "the model is inconsistent: " + e.message;
    return e;
  }
  return {};
}

}  // namespace

Result<std::shared_ptr<const ModelResources>> createModelResourcesCpu(ModelAsset asset) {
  OSSA_TRY(validated(asset));
  auto r = buildCpu(asset);
  if (!r) return r.error();
  return std::shared_ptr<const ModelResources>(std::move(*r));
}

Result<std::shared_ptr<const ModelResources>> createModelResources(gpu::Gpu& gpu, ModelAsset asset,
                                                                   const UploadOptions& upload) {
  OSSA_TRY(validated(asset));
  std::vector<MaterialData> materials = asset.materials;
  std::vector<ImageData> images = std::move(asset.images);
  auto r = buildCpu(asset);
  if (!r) return r.error();
  ModelResources& res = **r;
  // Owns what is created from here on: a failure half-way releases it.
  res.gpu_resources = std::make_shared<gpu::GpuResources>(gpu);
  std::vector<TextureHandle> textures(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (!images[i].found) continue;
    if (images[i].header_only)
      return makeError(Errc::invalid_argument, "image " + std::to_string(i) + " '" + images[i].name +
                                                   "' was read without its pixels (ImportOptions::decode_images false) and cannot be drawn");
    auto t = gpu.createTexture(images[i]);
    if (!t) return t.error();
    res.gpu_resources->own(*t);
    textures[i] = *t;
  }
  auto poses = clipPoses(*r, upload.lod);
  // Per clip (and the rest pose, clip null, last), the largest error of the parts.
  std::vector<ClipLodError> clip_error(res.clips.size() + 1);
  for (std::size_t c = 0; c < res.clips.size(); ++c) clip_error[c].clip = res.clips[c].get();
  for (std::size_t p = 0; p < res.parts.size(); ++p) {
    ModelResources::Part& part = res.parts[p];
    LodOptions options;
    options.pose_sets = std::move(poses[p]);  // each part's poses are used once
    if (!upload.lod) options.max_levels = 1;
    const MeshLod lod = buildMeshLod(*part.mesh, options);
    for (std::size_t c = 0; c < clip_error.size(); ++c)
      for (int k = 0; k < lod.levels; ++k) {
        const float e = c < res.clips.size() ? lod.set_error[c][std::size_t(k)] : lod.bind_error[std::size_t(k)];
        clip_error[c].error[std::size_t(k)] = std::max(clip_error[c].error[std::size_t(k)], e);
      }
    part.lod_levels = lod.levels;
    // From its last level on, a part draws its last: welded if that one is.
    res.lod.colour_levels = static_cast<std::uint8_t>(std::min(int(res.lod.colour_levels), lod.first_welded));
    res.lod.levels = static_cast<std::uint8_t>(std::max<int>(res.lod.levels, lod.levels));
    for (int k = 0; k < lod.levels; ++k)
      res.lod.error[std::size_t(k)] = std::max(res.lod.error[std::size_t(k)], lod.error[std::size_t(k)]);
    auto h = gpu.createMesh(*part.mesh, {}, &lod.gpu);
    if (!h) return h.error();
    res.gpu_resources->own(*h);
    part.gpu_mesh = *h;
    const int mat = part.mesh->material;
    if (mat >= 0 && static_cast<std::size_t>(mat) < materials.size()) {
      auto texture = [&](int img) {
        return img >= 0 && std::size_t(img) < textures.size() ? textures[std::size_t(img)] : TextureHandle{};
      };
      const MaterialData& m = materials[static_cast<std::size_t>(mat)];
      part.texture = texture(m.image);
      part.emission_texture = texture(m.emission_image);
    }
  }
  // A part without level k draws its last, coarser-or-equal one: keep the errors non-decreasing.
  for (std::size_t k = 1; k < res.lod.error.size(); ++k) res.lod.error[k] = std::max(res.lod.error[k], res.lod.error[k - 1]);
  for (ClipLodError& c : clip_error)
    for (std::size_t k = 1; k < c.error.size(); ++k) c.error[k] = std::max(c.error[k], c.error[k - 1]);
  res.lod.clip_error = std::make_shared<const std::vector<ClipLodError>>(std::move(clip_error));
  return std::shared_ptr<const ModelResources>(std::move(*r));
}

Result<std::shared_ptr<const ModelResources>> withClips(const ModelResources& model, const std::vector<ClipData>& clips) {
  auto res = std::make_shared<ModelResources>(model);
  for (const ClipData& c : clips) {
    auto bound = AnimationClip::bind(c, *model.skeleton);
    if (!bound) {
      Error e = bound.error();
      e.message = "clip '" + c.name + "': " + e.message;
      return e;
    }
    res->clips.push_back(std::make_shared<const AnimationClip>(std::move(*bound)));
  }
  return std::shared_ptr<const ModelResources>(std::move(res));
}

Entity spawnCharacter(World& world, const std::shared_ptr<const ModelResources>& model, const Trs& placement,
                      std::shared_ptr<const AnimationClip> clip) {
  Entity root = world.create();
  Transform& t = world.add<Transform>(root);
  t.translation = placement.translation;
  t.rotation = placement.rotation;
  t.scale = placement.scale;
  world.add<Skeleton>(root, makeSkeleton(model->skeleton));
  if (!model->morph_channels.empty()) world.add<MorphWeights>(root, makeMorphWeights(model->morph_channels));
  world.add<CharacterLod>(root, model->lod);
  AnimationPlayer& player = world.add<AnimationPlayer>(root);
  if (clip) {
    player.time = clip->start();
    player.clip = std::move(clip);
  }
  for (const ModelResources::Part& part : model->parts) {
    Entity e = world.create();
    SkinnedMesh& sm = world.add<SkinnedMesh>(e);
    sm.mesh = part.gpu_mesh;
    sm.texture = part.texture;
    sm.emission_texture = part.emission_texture;
    sm.base_color = part.base_color;
    sm.shading = part.shading;
    sm.data = part.mesh;
    sm.skeleton = root;
    sm.palette.assign(part.mesh->skin.joints.size(), mat4(1.0f));
  }
  return root;
}

Aabb posedBounds(World& world) {
  Aabb b;
  std::vector<vec3> pos, morphed;
  for (auto [e, mesh] : world.view<const SkinnedMesh>()) {
    if (!mesh.data || mesh.palette.empty()) continue;
    const MeshData& m = *mesh.data;
    pos.resize(m.positions.size());
    anim::SkinningJob job = anim::SkinningJob::forMesh(m);
    const MorphWeights* mw = world.alive(mesh.skeleton) ? world.try_get<MorphWeights>(mesh.skeleton) : nullptr;
    if (mw && !m.morph_targets.empty()) {
      morphed.resize(m.positions.size());
      anim::MorphJob mj = anim::MorphJob::forMesh(m);
      mj.normals = {};
      mj.weights = mw->weights;
      mj.out_positions = morphed;
      if (mj.run()) job.positions = morphed;
    }
    job.normals = {};  // positions only
    job.palette = mesh.palette;
    job.out_positions = pos;
    if (!job.run()) continue;
    const Transform* t = world.try_get<Transform>(mesh.skeleton);
    const mat4 w = t ? t->world : mat4(1.0f);
    for (const vec3& p : pos) b.add(vec3(w * vec4(p, 1.0f)));
  }
  return b;
}

void updateScene(World& world, float dt) {
  advancePlayers(world, dt);
  animateSkeletons(world);
  animateMorphs(world);
  updateTransforms(world);
  updatePalettes(world);
}

}  // namespace ossa
