// Shared declarations; the C++ twins are in engine/include/ossa/gpu/gpu_types.hpp.
// Per frame (set 0, binding 2): camera, light, environment, output.
layout(std140, set = 0, binding = 2) uniform FrameUniforms {
  mat4 view_proj;
  mat4 shadow_view_proj;
  vec4 light_dir_env;      // xyz: direction the light travels, w: environment intensity
  vec4 shadow_params;      // x: 1 = shadows on, y: depth bias, z: texel size of the shadow map
  vec4 ground;             // xyz: centre of the ground square, w: half its side (0: no ground)
  vec4 ground_color;
  vec4 eye;                // xyz: camera position (world), w: last level of the specular map
  vec4 ground_normal;      // xyz: unit normal of the ground plane (through ground.xyz)
  vec4 light_color;        // rgb: the key light's illuminance
  vec4 output_params;      // x: exposure scale, y: tone mapper (0 none, 1 neutral, 2 aces), z: 1 = environment background
  vec4 irradiance_sh[9];   // rgb: SH9 of the environment's irradiance / pi
  mat4 inv_view_proj;
} frame;

// Per draw (set 0, binding 3): one entry per draw of the frame.
struct DrawData {
  vec4 base_color;
  uint palette_offset;
  uint joint_count;
  uint output_offset;
  uint textured;
  vec4 f0_roughness;       // rgb: dielectric F0, w: perceptual roughness
  vec4 emission_cutoff;    // rgb: linear emission, w: alpha cutoff (mask)
  uint alpha_mode;         // 0 opaque, 1 mask (cutout), 2 blend
  uint unlit;              // 1: constant model
  uint emission_textured; // 1: emission x the emission texture (set 1, binding 4)
  float metallic;
  uint maps;               // bit 0 metallic-roughness, 1 normal, 2 occlusion texture
  uint uv_sets;            // bit i: material slot i reads uv1 (TEXCOORD_1)
  float normal_scale;
  float occlusion_strength;
  vec4 uv_transform[10];   // per material slot, the two rows of KHR_texture_transform's T R S
};
layout(std430, set = 0, binding = 3) readonly buffer DrawTable { DrawData draws[]; } draw_table;

// Push constants: the draw's index only.
layout(push_constant) uniform DrawConstants { uint draw_index; } pc;

DrawData thisDraw() { return draw_table.draws[pc.draw_index]; }
