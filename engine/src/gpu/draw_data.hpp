#pragma once
// A draw's DrawData entry (gpu_types.hpp, set 0 binding 3), as the frame uploads it.
#include "ossa/gpu/gpu.hpp"
#include "ossa/gpu/gpu_types.hpp"

namespace ossa::gpu {

/// The DrawData of `d`: its material (factors clamped to their ranges), which textures it
/// samples, and each texture slot's UV set and transform rows.
DrawData drawDataOf(const DrawItem& d);

}  // namespace ossa::gpu
