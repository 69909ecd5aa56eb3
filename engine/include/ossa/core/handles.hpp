#pragma once
// Typed handles to GPU objects, usable by engine code that never sees Vulkan.
// A handle names a slot in a table owned by gpu::Gpu (low 24 bits: slot + 1,
// high 8 bits: the slot's generation, so a released handle is refused rather
// than reaching what reuses its slot); 0 is "none".
#include <cstdint>

namespace ossa {

struct MeshHandle {
  std::uint32_t id = 0;
  explicit operator bool() const { return id != 0; }
  friend bool operator==(MeshHandle, MeshHandle) = default;
};

struct TextureHandle {
  std::uint32_t id = 0;
  explicit operator bool() const { return id != 0; }
  friend bool operator==(TextureHandle, TextureHandle) = default;
};

}  // namespace ossa
