// GpuResources: RAII release of a model's meshes and textures.
#include "gpu/gpu_impl.hpp"

namespace ossa::gpu {

GpuResources::GpuResources(Gpu& gpu) : gpu_(gpu.impl_->self) {}

GpuResources& GpuResources::operator=(GpuResources&& o) noexcept {
  if (this != &o) {
    release();
    gpu_ = std::move(o.gpu_);
    meshes_ = std::move(o.meshes_);
    textures_ = std::move(o.textures_);
  }
  return *this;
}

void GpuResources::release() {
  if (auto alive = gpu_.lock(); alive && (!meshes_.empty() || !textures_.empty())) {
    Gpu::Impl& m = *(*alive)->impl_;
    m.device.waitIdle();  // once for the whole set
    for (MeshHandle h : meshes_) m.meshes.destroy(h);
    for (TextureHandle h : textures_) m.textures.destroy(h);
  }
  meshes_.clear();
  textures_.clear();
}

}  // namespace ossa::gpu
