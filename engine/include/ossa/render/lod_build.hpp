#pragma once
// LodBuild: the levels of detail of one model's meshes, made off the thread that
// loads and draws (docs/rendering.md, "Level of detail"):
//  - on a worker thread, each part's chain (buildMeshLod, bind pose only), then
//    the rest pose's errors: ready() turns true and adoptLod (model_resources.hpp)
//    uploads the chain; until then the model's characters draw level 0;
//  - then, clip by clip as each clip first plays (ClipLodFeed::request, which the
//    renderer calls), that clip's errors: its poses (5 times over the clip, linear
//    and dual-quaternion skinning) are made and measured one at a time (LodMeter),
//    so memory does not grow with the number of clips;
//  - with a LodCache folder, each part's chain is read from it when an entry is there and
//    sound, and written to it after it is built; a corrupt or stale entry is a warning
//    (warnings()) and the chain is built anew;
//  - a failure on the worker (std::bad_alloc, ...) is kept and reported by status();
//  - the destructor stops the worker (within the level or pose being made) and joins it.
// Synchronous (Mode::wait), the constructor makes everything, every clip included,
// on the calling thread: frames that must be deterministic (render --instances).
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "ossa/core/result.hpp"
#include "ossa/render/lod_cache.hpp"
#include "ossa/render/mesh_lod.hpp"

namespace ossa {

struct ModelResources;

class LodBuild final : public ClipLodFeed {
 public:
  enum class Mode {
    background,  ///< a worker thread; clips measured when first asked for
    wait,        ///< everything on the calling thread before the constructor returns
  };
  /// How a part's levels are made (buildMeshLod; a test may pass its own).
  using BuildFn = std::function<MeshLod(const MeshData&, const LodOptions&)>;

  /// `model`: the parts, skeleton and clips to measure (a CPU-only copy is fine; the
  /// GPU handles are not used). `options.pose_sets` and `options.cancel` are ignored.
  LodBuild(std::shared_ptr<const ModelResources> model, Mode mode, LodOptions options = {}, BuildFn build = {},
           LodCacheOptions cache = {});
  ~LodBuild() override;
  LodBuild(const LodBuild&) = delete;
  LodBuild& operator=(const LodBuild&) = delete;

  /// The levels are made (or the build failed): adoptLod may take them.
  bool ready() const;
  /// Blocks until ready().
  void waitReady() const;
  /// The first failure of the worker, if any.
  Status status() const;
  /// Per part of the model, its levels (only once ready() and status() is ok).
  const std::vector<MeshLod>& parts() const { return parts_; }
  /// Blocks until every clip asked for so far is measured (tests, benchmarks).
  void waitIdle() const;
  /// What the build met and got past: a cache entry it could not use or write.
  std::vector<std::string> warnings() const;
  /// Parts whose chain came from the cache.
  int cacheHits() const;

  std::shared_ptr<const ClipLodErrors> measured() const override;
  void request(const std::shared_ptr<const AnimationClip>& clip) override;

 private:
  void run();
  void buildLevels();
  MeshLod levelsOf(const MeshData& mesh, const LodCache& cache);
  void warn(std::string message);
  /// Keeps the first failure as status() and ends the wait for ready().
  void fail(const std::exception& e);
  ClipLodError measureClip(const std::shared_ptr<const AnimationClip>& clip);
  void publish(const ClipLodError& e);
  bool cancelled() const { return stop_.load(std::memory_order_relaxed); }

  std::shared_ptr<const ModelResources> model_;
  LodOptions options_;
  BuildFn build_;
  LodCacheOptions cache_;
  std::vector<MeshLod> parts_;      ///< written by the worker before ready_, read-only after
  std::vector<LodMeter> meters_;    ///< the worker's alone

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  bool ready_ = false;
  bool busy_ = false;  ///< the worker is measuring a clip
  Status status_;
  std::vector<std::string> warnings_;
  int cache_hits_ = 0;
  std::shared_ptr<const ClipLodErrors> measured_;
  std::vector<std::shared_ptr<const AnimationClip>> asked_;    ///< every clip asked for (kept alive: measured_ points at them)
  std::vector<std::shared_ptr<const AnimationClip>> pending_;  ///< asked for, not yet measured
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

}  // namespace ossa
