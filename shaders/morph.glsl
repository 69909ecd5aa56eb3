// Morph targets before skinning; the CPU reference is anim MorphJob:
//   p' = p + sum w[channel] * dp,  n' = n + sum w[channel] * dn
// Set 2 (per mesh, engine/src/gpu/morph_buffer.cpp): a uvec4 per vertex pair
// holding each vertex's (first entry, count), then the entries, two uvec4 each:
// (delta position bits, channel), (delta normal bits, 0), in target order.
// Set 0 binding 5 (per frame): per draw (offset of its weights, weights per
// instance; 0 = not morphed), then the weights as float bits. Only a vertex's
// own entries are visited, and only non-zero weights read and add a delta.
layout(std430, set = 0, binding = 5) readonly buffer MorphFrame { uint words[]; } morph_frame;
layout(std430, set = 2, binding = 0) readonly buffer MorphMesh { uvec4 data[]; } morph_mesh;

void applyMorphs(uint draw, uint instance, uint vertex, inout vec3 p, inout vec3 n) {
  uint stride = morph_frame.words[2u * draw + 1u];
  if (stride == 0u) return;
  uint weights = morph_frame.words[2u * draw] + instance * stride;
  uvec4 range = morph_mesh.data[vertex >> 1u];
  uvec2 r = (vertex & 1u) == 0u ? range.xy : range.zw;
  for (uint k = 0u; k < r.y; ++k) {
    uvec4 a = morph_mesh.data[r.x + 2u * k];
    float w = uintBitsToFloat(morph_frame.words[weights + a.w]);
    if (w == 0.0) continue;
    p += w * uintBitsToFloat(a.xyz);
    n += w * uintBitsToFloat(morph_mesh.data[r.x + 2u * k + 1u].xyz);
  }
}
