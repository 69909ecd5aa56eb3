// Shared declarations; the C++ twin is engine/include/ossa/gpu/gpu_types.hpp.
layout(push_constant) uniform DrawConstants {
  mat4 view_proj;
  vec4 base_color;
  vec4 light_dir_ambient;  // xyz: direction the light travels, w: ambient
  uint palette_offset;
  uint joint_count;
  uint output_offset;
  uint textured;
} pc;
