#pragma once
// A pass: one step of the frame. Its setup() declares where it draws, what it
// reads, creates and writes and the set 0 bindings of what it made; the frame
// recorder and the frame slots go by those declarations. It then records its
// commands. The recorder runs the same ordered list of passes (pass_list.cpp)
// into any render target. docs/rendering.md shows how to add one.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gpu/frame_bindings.hpp"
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
inline constexpr const char* kFrameLines = "lines";        ///< FrameDesc::lines (the skeleton pass's vertex buffer)
inline constexpr const char* kFrameOverlay = "overlay";    ///< the Dear ImGui draw data of the frame
/// The write-back pass's output buffer (skinOnGpu reads it back: FrameSlots::find).
inline constexpr const char* kWriteBackOutput = "write_back";
inline constexpr const char* kFrameData[] = {kFrameDraws, kFramePalettes, kFrameLines, kFrameOverlay};

/// What a pass declared in setup().
struct PassDecl {
  std::string name;
  PassAttachments attachments = PassAttachments::target;
  std::vector<std::string> creates;  ///< images it makes and owns (its own attachments); it writes them each frame
  std::vector<std::string> reads;    ///< frame data (kFrameData) or what an earlier pass creates or writes
  std::vector<VkPipelineStageFlags> read_stages;  ///< read_stages[i]: where reads[i], if an image, is sampled
  std::vector<std::string> writes;   ///< buffers or images it produces for later passes or the caller
  std::vector<PassImage> images;     ///< the images of `creates` the recorder transitions (createsImage)
  /// The stages reads[i] is sampled in (the fragment shader unless the pass said otherwise).
  VkPipelineStageFlags readStages(std::size_t i) const {
    return i < read_stages.size() ? read_stages[i] : VkPipelineStageFlags(VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
  }
};

/// What setup() declares a pass with, and the device and pipeline cache it makes its own
/// images, render passes and pipeline sets with. One builder sets up every pass list of the
/// frame slots, and the recorder core's declarations before them (FrameRecorder::declare):
/// the set-0 bindings and per-frame buffers of all of them (frameDecls) make one set-0 layout.
class PassBuilder {
 public:
  PassBuilder(Device& dev, PipelineCache& pipes) : dev_(dev), pipes_(pipes) {}
  Device& device() const { return dev_; }
  PipelineCache& pipelines() const { return pipes_; }

  void name(const char* n) { current().name = n; }
  void drawsInto(PassAttachments a) { current().attachments = a; }
  void creates(const char* image) { current().creates.emplace_back(image); }
  /// Reads `resource`; an image is sampled in `stages` (its transition from the writer waits for them).
  void reads(const char* resource, VkPipelineStageFlags stages = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
  void writes(const char* resource) { current().writes.emplace_back(resource); }
  /// Creates image `name` (an attachment of the pass's own render pass, which keeps it in
  /// layoutOf(written_as)): the recorder transitions it from where its readers sample it to
  /// `written_as` before the pass, and back after (deriveTransitions).
  void createsImage(const char* name, VkImage image, const VkImageSubresourceRange& range, ImageUse written_as);
  /// Binds an image at `binding` of every frame slot's set 0, for `stages`; `image` is asked
  /// again whenever set 0 is written (FrameSlots::rewriteSets).
  void bindsImage(std::uint32_t binding, VkShaderStageFlags stages, std::function<VkDescriptorImageInfo()> image);
  /// Declares a per-frame buffer and binds it at `binding` of set 0 (`type`: a storage or uniform buffer).
  FrameBufferHandle bindsBuffer(std::uint32_t binding, VkDescriptorType type, VkShaderStageFlags stages,
                                FrameBufferDesc desc);
  /// Declares a per-frame buffer outside set 0 (a vertex buffer: `usage`).
  FrameBufferHandle createsBuffer(FrameBufferDesc desc, VkBufferUsageFlags usage);

  /// Starts the declarations of the next pass (setupPasses calls it).
  void next() { decls_.emplace_back(); }
  /// The pass declarations so far; the builder starts over (the frame declarations stay).
  std::vector<PassDecl> take() {
    std::vector<PassDecl> d = std::move(decls_);
    decls_.clear();
    return d;
  }
  /// Every set-0 binding and per-frame buffer declared so far, by every pass and the recorder core.
  const FrameDecls& frameDecls() const { return frame_; }

 private:
  PassDecl& current() { return decls_.back(); }
  /// Who declares now: the current pass, or "frame" (the recorder core, before any pass).
  std::string declarer() const { return decls_.empty() ? std::string("frame") : decls_.back().name; }
  Device& dev_;
  PipelineCache& pipes_;
  std::vector<PassDecl> decls_;
  FrameDecls frame_;
};

/// The layout changes of a pass list (deriveTransitions), recorded by the recorder.
struct PassTransitions {
  std::vector<std::vector<ImageTransition>> before, after;  ///< before[i], after[i]: around pass i
  std::vector<ImageTransition> initial;                     ///< once, at Gpu::create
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
  /// Whether the pass records anything this frame: an own-attachment pass that is not active is
  /// neither recorded nor transitioned (its images keep what they held).
  virtual bool active(const FrameDesc& frame) const {
    (void)frame;
    return true;
  }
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
/// the palettes and the images lit.frag samples: the scene and blend passes, which differ in their pick.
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
  PassTransitions transitions;  ///< deriveTransitions(decls)
};

/// Sets `passes` up in order (Pass::setup) and checks their order (checkPassOrder).
Result<PassList> setupPasses(std::vector<std::unique_ptr<Pass>> passes, PassBuilder& b);
/// The frame's passes, in order (pass_list.cpp: one entry per pass), not set up.
std::vector<std::unique_ptr<Pass>> makeFramePasses();
/// The passes of a GPU skinning read-back (skinOnGpu): the write-back pass alone.
std::vector<std::unique_ptr<Pass>> makeWriteBackPasses();
/// The image transitions of a pass list's declarations: for each image a pass creates
/// (createsImage), from where it rests between frames (sampled by its readers, or as written
/// when none reads it) to how the pass writes it before the pass, and back after it; `initial`
/// puts each image where it rests, once, before the first frame. An image created by a pass
/// that draws into the target is an error (no barrier may split the target's render pass).
Result<PassTransitions> deriveTransitions(std::span<const PassDecl> passes);
/// Checks that everything a pass reads is frame data (kFrameData) or made by an earlier pass:
/// the error names the pass and what it reads, and the later pass that makes it if one does.
Status checkPassOrder(std::span<const PassDecl> passes);

}  // namespace ossa::gpu
