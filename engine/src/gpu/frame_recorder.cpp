// FrameRecorder: wait, acquire, upload, begin, record the passes, finish, submit, present.
#include "gpu/frame_recorder.hpp"

#include "gpu/staging_ring.hpp"

namespace ossa::gpu {

Status FrameRecorder::render(RenderTarget& target, const PassList& passes, const FrameInput& in, FrameSlot** submitted) {
  if (submitted) *submitted = nullptr;
  FrameSlot& slot = slots_.current();
  OSSA_TRY(slots_.wait(slot));
  TargetFrame tf;
  auto acquired = target.acquire(slot, tf);
  if (!acquired) return acquired.error();
  if (!*acquired) return {};  // nothing to draw now
  slots_.advance();
  OSSA_TRY(slots_.upload(slot, *in.frame, in.extras, meshes_, textures_));
  auto& uniforms = *static_cast<FrameUniforms*>(slot.buffer(uniforms_).buffer.mapped);
  for (const auto& p : passes.passes) p->writeUniforms(*in.frame, uniforms);
  const PassContext ctx = context(slot, tf, in);
  for (const auto& p : passes.passes) OSSA_TRY(p->prepare(ctx, pipes_));  // the pipelines of keys not drawn with yet
  OSSA_TRY(record(ctx, tf, passes));
  target.finish(slot.cmd, tf);
  OSSA_VK(vkEndCommandBuffer(slot.cmd), "vkEndCommandBuffer");
  OSSA_TRY(submit(slot, tf));
  if (submitted) *submitted = &slot;
  return target.present(tf);
}

PassContext FrameRecorder::context(const FrameSlot& slot, const TargetFrame& tf, const FrameInput& in) const {
  PassContext ctx;
  ctx.cmd = slot.cmd;
  ctx.frame = in.frame;
  ctx.slot = &slot;
  ctx.pipelines = tf.pipelines;
  ctx.cache = &pipes_;
  ctx.meshes = &meshes_;
  ctx.textures = &textures_;
  ctx.extent = tf.extent;
  ctx.overlay = in.overlay && tf.overlay;
  return ctx;
}

Status FrameRecorder::record(const PassContext& ctx, const TargetFrame& tf, const PassList& passes) {
  OSSA_VK(vkResetCommandBuffer(ctx.cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  OSSA_VK(vkBeginCommandBuffer(ctx.cmd, &bi), "vkBeginCommandBuffer");
  recordPasses(ctx, tf, passes);
  return {};
}

void FrameRecorder::recordPasses(const PassContext& ctx, const TargetFrame& tf, const PassList& passes) {
  // Passes that declared their own attachments come first: the target's passes read what they make
  // (checkPassOrder saw to it); the transitions around them order the writes before those reads.
  for (std::size_t i = 0; i < passes.passes.size(); ++i) {
    if (passes.decls[i].attachments != PassAttachments::own || !passes.passes[i]->active(*ctx.frame)) continue;
    transition(ctx.cmd, passes.transitions.before[i]);
    passes.passes[i]->record(ctx);
    transition(ctx.cmd, passes.transitions.after[i]);
  }
  const vec4 c = ctx.frame->clear_color;
  VkClearValue clears[2];
  clears[0].color = {{c.r, c.g, c.b, c.a}};
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = tf.pass;
  rp.framebuffer = tf.framebuffer;
  rp.renderArea = {{0, 0}, tf.extent};
  rp.clearValueCount = 2;
  rp.pClearValues = clears;
  vkCmdBeginRenderPass(ctx.cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  const VkViewport vp{0.0f, 0.0f, float(tf.extent.width), float(tf.extent.height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, tf.extent};
  vkCmdSetViewport(ctx.cmd, 0, 1, &vp);
  vkCmdSetScissor(ctx.cmd, 0, 1, &scissor);
  vkCmdBindDescriptorSets(ctx.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes_.layout(), 0, 1, &ctx.slot->set0, 0, nullptr);
  for (std::size_t i = 0; i < passes.passes.size(); ++i)
    if (passes.decls[i].attachments == PassAttachments::target) passes.passes[i]->record(ctx);
  vkCmdEndRenderPass(ctx.cmd);
}

void FrameRecorder::transition(VkCommandBuffer cmd, std::span<const ImageTransition> transitions) {
  for (const ImageTransition& t : transitions) imageBarrier(cmd, t.image, t.range, t.change);
}

Status FrameRecorder::setUp(const PassList& passes) {
  if (passes.transitions.initial.empty()) return {};
  auto cmd = dev_.uploads().commands();  // runs with the first upload batch, before any frame
  if (!cmd) return cmd.error();
  transition(*cmd, passes.transitions.initial);
  return {};
}

Status FrameRecorder::submit(FrameSlot& slot, const TargetFrame& tf) {
  VkFence f = slot.fence.get();
  OSSA_VK(vkResetFences(dev_.get(), 1, &f), "vkResetFences");
  const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.waitSemaphoreCount = tf.wait ? 1 : 0;
  si.pWaitSemaphores = &tf.wait;
  si.pWaitDstStageMask = &wait_stage;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &slot.cmd;
  si.signalSemaphoreCount = tf.signal ? 1 : 0;
  si.pSignalSemaphores = &tf.signal;
  if (FaultInjection::fire(dev_.faults.submits)) return vkError(VK_ERROR_DEVICE_LOST, "vkQueueSubmit (injected failure)");
  OSSA_TRY(dev_.uploads().flush());  // the resources created since the last frame, copied first
  OSSA_VK(vkQueueSubmit(dev_.queue(), 1, &si, f), "vkQueueSubmit");
  slot.submitted = true;
  return {};
}

}  // namespace ossa::gpu
