// Gpu's window methods: frames into the WindowTarget, screenshots, the ImGui backend.
#include "gpu/gpu_impl.hpp"

namespace ossa::gpu {

Status Gpu::renderToWindow(const FrameDesc& frame, bool draw_imgui) {
  Impl& m = *impl_;
  if (!m.window) return makeError(Errc::invalid_argument, "renderToWindow without GpuOptions::window");
  FrameInput in;
  in.frame = &frame;
  in.overlay = draw_imgui && m.imgui.active();
  return m.recorder.render(*m.window, m.frame_passes, in);
}

Result<ImageRgba8> Gpu::lastWindowFrame() {
  if (!impl_->window) return makeError(Errc::not_found, "no window frame has been presented yet");
  return impl_->window->lastFrame();
}

Status Gpu::initImGui() {
  Impl& m = *impl_;
  if (!m.window) return makeError(Errc::invalid_argument, "initImGui needs a window");
  return m.imgui.init(m.device, *m.window);
}

void Gpu::shutdownImGui() { impl_->imgui.shutdown(); }

void Gpu::imguiNewFrame() { impl_->imgui.newFrame(); }

}  // namespace ossa::gpu
