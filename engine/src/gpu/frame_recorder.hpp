#pragma once
// FrameRecorder: the one place a frame is recorded and submitted. For any
// target and any pass list: wait for the frame slot, acquire the target's
// image, upload the frame's data (and each pass's uniforms), let the passes
// build the pipelines they will draw with, begin the command buffer, record the
// passes that declared their own attachments, then the target's render pass with
// every other pass in order, let the target finish, submit, present. Around each
// own-attachment pass it records the image transitions its declarations call for
// (PassList::transitions). The set-0 data every pass list shares — the joint palettes,
// the FrameUniforms, the per-draw table, the morph weights and the environment's images —
// is the recorder core's to declare (declare(), frame_data.cpp).
#include "gpu/environment_images.hpp"
#include "gpu/pass.hpp"
#include "gpu/render_target.hpp"

namespace ossa::gpu {

/// One frame to record.
struct FrameInput {
  const FrameDesc* frame = nullptr;
  bool overlay = false;      ///< draw the ImGui overlay where the target allows it
  FrameExtras extras;        ///< write-back size
};

class FrameRecorder {
 public:
  FrameRecorder(Device& dev, FrameSlots& slots, PipelineCache& pipes, const MeshTable& meshes,
                const TextureTable& textures)
      : dev_(dev), slots_(slots), pipes_(pipes), meshes_(meshes), textures_(textures) {}

  /// Declares the frame's shared set-0 data (bindings 0, 2, 3, 5, 6 and 7: frame_data.cpp), before
  /// any pass list is set up with `b`.
  void declare(PassBuilder& b, const EnvironmentImages& env);
  /// Puts the images `passes` create where they rest between frames (PassTransitions::initial),
  /// in the open upload batch: once, before the first frame.
  Status setUp(const PassList& passes);
  /// Records `passes` into `target` and submits. `submitted` (optional) receives
  /// the slot that was submitted, or nullptr when nothing was drawn.
  Status render(RenderTarget& target, const PassList& passes, const FrameInput& in, FrameSlot** submitted = nullptr);

 private:
  PassContext context(const FrameSlot& slot, const TargetFrame& tf, const FrameInput& in) const;
  Status record(const PassContext& ctx, const TargetFrame& tf, const PassList& passes);
  void recordPasses(const PassContext& ctx, const TargetFrame& tf, const PassList& passes);
  Status submit(FrameSlot& slot, const TargetFrame& tf);
  static void transition(VkCommandBuffer cmd, std::span<const ImageTransition> transitions);

  Device& dev_;
  FrameSlots& slots_;
  PipelineCache& pipes_;
  const MeshTable& meshes_;
  const TextureTable& textures_;
  FrameBufferHandle uniforms_;  ///< the FrameUniforms buffer (declare)
};

}  // namespace ossa::gpu
