#include "ossa/assets/tangents.hpp"

#include <algorithm>
#include <cmath>

namespace ossa {
namespace {

/// Per vertex, the weighted tangent sums of each handedness.
struct TangentSums {
  vec3 positive{0.0f}, negative{0.0f};
  float positive_weight = 0.0f, negative_weight = 0.0f;
};

bool usable(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && glm::dot(v, v) > 1e-24f; }

/// The angle at `p` between the edges to `a` and `b` (0 when an edge is degenerate).
float cornerAngle(const vec3& p, const vec3& a, const vec3& b) {
  const vec3 e1 = a - p, e2 = b - p;
  const float l = std::sqrt(glm::dot(e1, e1) * glm::dot(e2, e2));
  if (!(l > 1e-30f)) return 0.0f;
  return std::acos(std::clamp(glm::dot(e1, e2) / l, -1.0f, 1.0f));
}

/// Any unit vector orthogonal to `n`.
vec3 orthogonal(const vec3& n) {
  const vec3 axis = std::abs(n.x) < 0.9f ? vec3(1, 0, 0) : vec3(0, 1, 0);
  return glm::normalize(axis - n * glm::dot(n, axis));
}

/// Adds triangle (i0, i1, i2)'s tangent to its three corners.
void addTriangle(const MeshData& m, const std::vector<vec2>& uv, const std::uint32_t* tri, std::vector<TangentSums>& sums) {
  const vec3 e1 = m.positions[tri[1]] - m.positions[tri[0]], e2 = m.positions[tri[2]] - m.positions[tri[0]];
  // v' = -v: image height grows upwards, as the normal map's +Y (glTF: +Y up).
  const float du1 = uv[tri[1]].x - uv[tri[0]].x, dv1 = uv[tri[0]].y - uv[tri[1]].y;
  const float du2 = uv[tri[2]].x - uv[tri[0]].x, dv2 = uv[tri[0]].y - uv[tri[2]].y;
  const float area = du1 * dv2 - du2 * dv1;
  if (!(std::abs(area) > 1e-20f)) return;  // degenerate (or NaN) UVs: MikkTSpace skips the face too
  const vec3 t = (e1 * dv2 - e2 * dv1) / area;  // d position / d u
  const vec3 b = (e2 * du1 - e1 * du2) / area;  // d position / d v'
  if (!usable(t) || !usable(b)) return;
  for (int c = 0; c < 3; ++c) {
    const std::uint32_t v = tri[c];
    const vec3& n = m.normals[v];
    const vec3 tp = t - n * glm::dot(n, t);
    if (!usable(tp)) continue;
    const float w = cornerAngle(m.positions[v], m.positions[tri[(c + 1) % 3]], m.positions[tri[(c + 2) % 3]]);
    if (!(w > 0.0f)) continue;
    TangentSums& s = sums[v];
    if (glm::dot(glm::cross(n, tp), b) >= 0.0f) {
      s.positive += glm::normalize(tp) * w;
      s.positive_weight += w;
    } else {
      s.negative += glm::normalize(tp) * w;
      s.negative_weight += w;
    }
  }
}

}  // namespace

bool generateTangents(MeshData& mesh, int uv_set) {
  const std::vector<vec2>& uv = uv_set == 1 ? mesh.uvs1 : mesh.uvs;
  const std::size_t n = mesh.positions.size();
  if (uv_set < 0 || uv_set > 1 || uv.size() != n || mesh.normals.size() != n) return false;
  std::vector<TangentSums> sums(n);
  for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const std::uint32_t* tri = &mesh.indices[i];
    if (tri[0] < n && tri[1] < n && tri[2] < n) addTriangle(mesh, uv, tri, sums);
  }
  mesh.tangents.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const TangentSums& s = sums[v];
    const bool positive = s.positive_weight >= s.negative_weight;
    const vec3& nrm = mesh.normals[v];
    vec3 t = positive ? s.positive : s.negative;
    t -= nrm * glm::dot(nrm, t);  // the normalised corner tangents' sum, back in the plane
    mesh.tangents[v] = vec4(usable(t) ? glm::normalize(t) : orthogonal(nrm), positive ? 1.0f : -1.0f);
  }
  return true;
}

}  // namespace ossa
