#pragma once
// A pass: one step of the frame. Its setup() declares where it draws, what it
// reads, creates and writes and the set 0 bindings of what it made; the frame
// recorder and the frame slots go by those declarations. It then records its
// commands. The recorder runs the same ordered list of passes (pass_list.cpp)
// into any render target. docs/rendering.md shows how to add one.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gpu/frame_slots.hpp"
#include "gpu/pipeline_cache.hpp"
#include "gpu/resource_tables.hpp"
#include "ossa/gpu/gpu_types.hpp"

namespace ossa::gpu {

/// Where a pass draws.
enum class PassAttachments : std::uint8_t {
  target,  ///< the target's colour + depth, inside the frame's render pass (begun once for all such passes)
  own,     ///< images the pass creates; it begins and ends its own render pass, before the target's
};

/// The frame data every frame has (FrameDesc and the slot's buffers): what a pass may read
/// without another pass writing it. Images and buffers made by passes have the names their
/// passes give them (PassBuilder::creates, writes).
inline constexpr const char* kFrameDraws = "draws";        ///< FrameDesc::draws, the DrawData table, their meshes and textures
inline constexpr const char* kFramePalettes = "palettes";  ///< the joint palette storage buffer
inline constexpr const char* kFrameLines = "lines";        ///< FrameDesc::lines in the slot's line vertex buffer
inline constexpr const char* kFrameOverlay = "overlay";    ///< the Dear ImGui draw data of the frame
inline constexpr const char* kFrameData[] = {kFrameDraws, kFramePalettes, kFrameLines, kFrameOverlay};

/// What a pass declared in setup().
struct PassDecl {
  std::string name;
  PassAttachments attachments = PassAttachments::target;
  std::vector<std::string> creates;  ///< images it makes and owns (its own attachments); it writes them each frame
  std::vector<std::string> reads;    ///< frame data (kFrameData) or what an earlier pass creates or writes
  std::vector<std::string> writes;   ///< buffers or images it produces for later passes or the caller
  std::vector<SlotImageBinding> bindings;  ///< set 0 bindings of the images it made
};

/// What setup() declares a pass with, and the device and pipeline cache it makes its own
/// images, render passes and pipeline sets with. One builder sets up one pass list.
class PassBuilder {
 public:
  PassBuilder(Device& dev, PipelineCache& pipes) : dev_(dev), pipes_(pipes) {}
  Device& device() const { return dev_; }
  PipelineCache& pipelines() const { return pipes_; }

  void name(const char* n) { current().name = n; }
  void drawsInto(PassAttachments a) { current().attachments = a; }
  void creates(const char* image) { current().creates.emplace_back(image); }
  void reads(const char* resource) { current().reads.emplace_back(resource); }
  void writes(const char* resource) { current().writes.emplace_back(resource); }
  /// Binds an image the pass made at `binding` of every frame slot's set 0 (frame_slots.cpp writes it).
  void bindsImage(std::uint32_t binding, VkDescriptorImageInfo image) { current().bindings.push_back({binding, image}); }

  /// Starts the declarations of the next pass (setupPasses calls it).
  void next() { decls_.emplace_back(); }
  /// The declarations so far; the builder starts over.
  std::vector<PassDecl> take() {
    std::vector<PassDecl> d = std::move(decls_);
    decls_.clear();
    return d;
  }

 private:
  PassDecl& current() { return decls_.back(); }
  Device& dev_;
  PipelineCache& pipes_;
  std::vector<PassDecl> decls_;
};

/// Everything a pass may use while recording one frame. Valid during prepare() and record() only.
struct PassContext {
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  const FrameDesc* frame = nullptr;
  const FrameSlot* slot = nullptr;       ///< the frame's buffers and set 0
  const PipelineSet* pipelines = nullptr;  ///< for the target's render pass
  const PipelineCache* cache = nullptr;  ///< the shared pipeline layout
  const MeshTable* meshes = nullptr;
  const TextureTable* textures = nullptr;
  VkExtent2D extent{0, 0};
  bool overlay = false;                  ///< the ImGui overlay is to be drawn into this target
};

class Pass {
 public:
  virtual ~Pass() = default;
  /// Once, at Gpu::create: declares the pass (name, where it draws, what it reads, creates and
  /// writes, its set 0 bindings) and makes the images, render passes and pipeline sets it owns.
  virtual Status setup(PassBuilder& b) = 0;
  /// Each frame, before it is recorded: the pass's part of the frame's uniforms.
  virtual void writeUniforms(const FrameDesc& frame, FrameUniforms& u) const {
    (void)frame;
    (void)u;
  }
  /// Builds the pipelines record() will look up for this frame (PipelineCache::require), before
  /// anything is recorded: recording then only finds them.
  virtual Status prepare(const PassContext& ctx, PipelineCache& cache) const {
    (void)ctx;
    (void)cache;
    return {};
  }
  /// Records the pass's commands (inside the target's render pass for PassAttachments::target).
  virtual void record(const PassContext& ctx) const = 0;
};

/// Records draw `index` of the frame with the bound pipeline: its index as the push
/// constant (the shaders read the rest from the draw table), its mesh's vertex and
/// index buffers, and one instanced indexed draw. Shared by every pass that draws meshes.
/// `depth_only` (a depth-only pass) draws the level the renderer chose for the light's view instead of its lod.
void recordDraw(const PassContext& ctx, std::uint32_t index, bool depth_only = false);
/// Pushes `index` as the draw's push constant (DrawConstants: the shaders read the rest from the draw table).
void pushDrawIndex(const PassContext& ctx, std::uint32_t index);
/// Binds a pass's own program (PipelineCache::addProgram, built by its prepare()) and pushes draw index 0:
/// the start of the ground, background and skeleton passes' records.
void bindProgram(const PassContext& ctx, PipelineKey key);

/// The pipeline key a pass draws `d` with; false leaves the draw out.
using PickKey = bool (*)(const FrameDesc& frame, const DrawItem& d, PipelineKey& key);

/// Builds the pipelines of `set` that `pick` gives the frame's draws (a mesh pass's prepare()).
Status prepareMeshDraws(const PassContext& ctx, PipelineCache& cache, const PipelineSet& set, PickKey pick);
/// Records every draw of the frame that `pick` gives a key, in FrameDesc::draws order, with
/// the key's pipeline of `set`: binds the pipeline when it changes, the draw's material set
/// (set 1), then recordDraw. Shared by the passes that draw meshes (`depth_only`: see recordDraw).
void recordMeshDraws(const PassContext& ctx, const PipelineSet& set, PickKey pick, bool depth_only = false);

/// A pass that draws the frame's meshes that `pick` keys into the target, reading the draws,
/// the palettes and the shadow map: the scene and blend passes, which differ in their pick.
class MeshDrawPass : public Pass {
 public:
  MeshDrawPass(const char* name, PickKey pick) : name_(name), pick_(pick) {}
  Status setup(PassBuilder& b) override;
  Status prepare(const PassContext& ctx, PipelineCache& cache) const override {
    return prepareMeshDraws(ctx, cache, *ctx.pipelines, pick_);
  }
  void record(const PassContext& ctx) const override { recordMeshDraws(ctx, *ctx.pipelines, pick_); }

 private:
  const char* name_;
  PickKey pick_;
};

/// An ordered list of passes, recorded front to back, with what each declared.
struct PassList {
  std::vector<std::unique_ptr<Pass>> passes;
  std::vector<PassDecl> decls;  ///< decls[i] is passes[i]'s
  /// Every set 0 image binding the passes declared.
  std::vector<SlotImageBinding> imageBindings() const;
};

/// Sets `passes` up in order (Pass::setup) and checks their order (checkPassOrder).
Result<PassList> setupPasses(std::vector<std::unique_ptr<Pass>> passes, PassBuilder& b);
/// The frame's passes, in order (pass_list.cpp: one entry per pass), not set up.
std::vector<std::unique_ptr<Pass>> makeFramePasses();
/// The passes of a GPU skinning read-back (skinOnGpu): the write-back pass alone.
std::vector<std::unique_ptr<Pass>> makeWriteBackPasses();
/// Checks that everything a pass reads is frame data (kFrameData) or made by an earlier pass:
/// the error names the pass and what it reads, and the later pass that makes it if one does.
Status checkPassOrder(std::span<const PassDecl> passes);

}  // namespace ossa::gpu
