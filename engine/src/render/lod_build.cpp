// LodBuild: levels of detail off the critical path (ossa/render/lod_build.hpp).
#include "ossa/render/lod_build.hpp"

#include <algorithm>
#include <new>
#include <system_error>

#include "ossa/anim/skinning_spans.hpp"
#include "ossa/render/model_resources.hpp"
#include "ossa/render/skin_palette.hpp"

namespace ossa {
namespace {

using Levels = std::array<float, kMaxLodLevels>;

/// Positions of `sm`'s mesh as it is posed now, model space (its skinning method), into `out`;
/// empty when the skin does not fit the palette.
void posedPositions(const SkinnedMesh& sm, std::vector<vec3>& out) {
  out.resize(sm.data->positions.size());
  anim::SkinningSpans spans = anim::SkinningSpans::forMesh(*sm.data);
  spans.normals = {};  // positions only
  spans.out_positions = out;
  if (!skinOnCpu(sm, spans)) out.clear();
}

/// The model's error per level in one set of poses: per part, the larger of its bind-pose error
/// (meshopt's bound included) and `posed[part]`, non-decreasing over its levels; then the
/// largest over the parts that have the level, non-decreasing (a part without level k draws
/// its last, coarser-or-equal one).
Levels combine(const std::vector<MeshLod>& parts, const std::vector<Levels>& posed) {
  Levels out{};
  for (std::size_t p = 0; p < parts.size(); ++p) {
    float running = 0.0f;
    for (int k = 0; k < parts[p].levels; ++k) {
      const auto ks = std::size_t(k);
      running = std::max({running, parts[p].bind_error[ks], posed[p][ks]});
      out[ks] = std::max(out[ks], running);
    }
  }
  for (std::size_t k = 1; k < out.size(); ++k) out[k] = std::max(out[k], out[k - 1]);
  return out;
}


}  // namespace

LodBuild::LodBuild(std::shared_ptr<const ModelResources> model, Mode mode, LodOptions options, BuildFn build,
                   LodCacheOptions cache)
    : model_(std::move(model)),
      options_(std::move(options)),
      build_(build ? std::move(build) : BuildFn(buildMeshLod)),
      cache_(std::move(cache)) {
  options_.pose_sets.clear();
  options_.cancel = &stop_;
  if (mode == Mode::background) {
    try {
      worker_ = std::thread([this] { run(); });
      return;
    } catch (const std::system_error&) {
      // no thread to be had: build here, as Mode::wait does
    }
  }
  try {
    buildLevels();
  } catch (const std::exception& e) {
    fail(e);
    return;
  }
  for (const auto& clip : model_->clips) request(clip);
}

LodBuild::~LodBuild() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
}

bool LodBuild::ready() const {
  std::lock_guard lock(mutex_);
  return ready_;
}

void LodBuild::waitReady() const {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return ready_; });
}

Status LodBuild::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void LodBuild::waitIdle() const {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return ready_ && ((pending_.empty() && !busy_) || !status_ || stop_); });
}

std::shared_ptr<const ClipLodErrors> LodBuild::measured() const {
  std::lock_guard lock(mutex_);
  return measured_;
}

void LodBuild::request(const std::shared_ptr<const AnimationClip>& clip) {
  if (!clip) return;
  {
    std::lock_guard lock(mutex_);
    const auto same = [&](const std::shared_ptr<const AnimationClip>& c) { return c.get() == clip.get(); };
    if (!status_ || std::any_of(asked_.begin(), asked_.end(), same)) return;
    asked_.push_back(clip);
    if (worker_.joinable()) {
      pending_.push_back(clip);
      changed_.notify_all();
      return;
    }
  }
  try {  // no worker: measured now, on the caller's thread
    publish(measureClip(clip));
  } catch (const std::exception& e) {
    fail(e);
  }
}

void LodBuild::run() {
  try {
    buildLevels();
    for (;;) {
      std::shared_ptr<const AnimationClip> clip;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return stop_ || !pending_.empty(); });
        if (stop_) return;
        clip = pending_.front();
        pending_.erase(pending_.begin());
        busy_ = true;
      }
      const ClipLodError e = measureClip(clip);
      if (cancelled()) return;
      publish(e);
    }
  } catch (const std::exception& e) {
    fail(e);
  }
}

std::vector<std::string> LodBuild::warnings() const {
  std::lock_guard lock(mutex_);
  return warnings_;
}

int LodBuild::cacheHits() const {
  std::lock_guard lock(mutex_);
  return cache_hits_;
}

void LodBuild::fail(const std::exception& e) {
  {
    std::lock_guard lock(mutex_);
    const bool memory = dynamic_cast<const std::bad_alloc*>(&e) != nullptr;
    if (status_)
      status_ = makeError(memory ? Errc::out_of_memory : Errc::invalid_data,
                          std::string("levels of detail: ") + (memory ? "out of memory" : e.what()));
    ready_ = true;  // nothing more comes: waiters go on
  }
  changed_.notify_all();
}

void LodBuild::warn(std::string message) {
  std::lock_guard lock(mutex_);
  warnings_.push_back(std::move(message));
}

MeshLod LodBuild::levelsOf(const MeshData& mesh, const LodCache& cache) {
  const LodKey key = cache.enabled() ? lodKey(mesh, options_) : LodKey{};
  if (cache.enabled()) {
    auto hit = cache.load(key, mesh);
    if (!hit) {
      warn(hit.error().str() + "; building the levels anew");
    } else if (*hit) {
      std::lock_guard lock(mutex_);
      ++cache_hits_;
      return std::move(**hit);
    }
  }
  MeshLod lod = build_(mesh, options_);
  if (cache.enabled() && !cancelled())  // an incomplete (cancelled) chain is never kept
    if (Status st = cache.store(key, mesh, lod); !st) warn(st.error().str() + "; the levels are not cached");
  return lod;
}

void LodBuild::buildLevels() {
  const LodCache cache(cache_);
  std::vector<MeshLod> parts;
  parts.reserve(model_->parts.size());
  for (const ModelResources::Part& part : model_->parts) {
    if (cancelled()) return;
    parts.push_back(levelsOf(*part.mesh, cache));
  }
  std::vector<LodMeter> meters;
  meters.reserve(parts.size());
  for (std::size_t p = 0; p < parts.size(); ++p) meters.emplace_back(*model_->parts[p].mesh, parts[p]);
  auto rest = std::make_shared<ClipLodErrors>();
  rest->clips.push_back({nullptr, combine(parts, std::vector<Levels>(parts.size(), Levels{}))});
  rest->bound = rest->clips.back().error;
  {
    std::lock_guard lock(mutex_);
    parts_ = std::move(parts);
    meters_ = std::move(meters);
    measured_ = std::move(rest);
    ready_ = true;
  }
  changed_.notify_all();
}

ClipLodError LodBuild::measureClip(const std::shared_ptr<const AnimationClip>& clip) {
  {  // a clip that plays like one measured already (the same bound keys and span) has its errors
    std::lock_guard lock(mutex_);
    if (measured_)
      for (const ClipLodError& m : measured_->clips)
        if (m.clip && m.clip->playsLike(*clip)) return {clip.get(), m.error};
  }
  constexpr int kSamples = 5;
  std::vector<Levels> posed(parts_.size(), Levels{});
  World world;
  const Entity root = spawnCharacter(world, model_, Trs{}, clip);
  AnimationPlayer& player = world.get<AnimationPlayer>(root);
  player.loop = false;
  std::vector<vec3> positions;
  for (SkinningMethod method : {SkinningMethod::linear, SkinningMethod::dual_quaternion})
    for (int i = 0; i < kSamples && !cancelled(); ++i) {
      player.time = clip->start() + clip->duration() * float(i) / float(kSamples - 1);
      setSkinningMethod(world, method);
      updateScene(world, 0.0f);
      for (auto [e, sm] : world.view<const SkinnedMesh>()) {
        (void)e;
        for (std::size_t p = 0; p < parts_.size(); ++p)
          if (sm.data == model_->parts[p].mesh) {
            posedPositions(sm, positions);
            meters_[p].add(positions, posed[p]);
          }
      }
    }
  return {clip.get(), combine(parts_, posed)};
}

void LodBuild::publish(const ClipLodError& e) {
  {
    std::lock_guard lock(mutex_);
    busy_ = false;
    if (measured_) {
      auto next = std::make_shared<ClipLodErrors>(*measured_);
      next->clips.push_back(e);
      for (std::size_t k = 0; k < next->bound.size(); ++k) next->bound[k] = std::max(next->bound[k], e.error[k]);
      next->any_clip = true;
      measured_ = std::move(next);
    }
  }
  changed_.notify_all();
}

}  // namespace ossa
