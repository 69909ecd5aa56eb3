#include "ossa/anim/local_to_model_job.hpp"

#include "compose.hpp"

namespace ossa::anim {

bool LocalToModelJob::validate() const {
  const std::size_t n = parents.size();
  if (rest_matrix.size() != n || output.size() != n) return false;
  if (soa_local.empty() ? local.size() != n : (!local.empty() || soa_local.size() != soaGroups(n))) return false;
  if (!animated.empty() && animated.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (parents[i] >= static_cast<std::int32_t>(i)) return false;  // parent before child
  return true;
}

namespace {

// The pass over groups of four joints; `load(first, count, rs)` gives the group's R*S and
// returns a getter of joint first + l's translation.
template <class Load>
OSSA_F4_INLINE void composeAll(const LocalToModelJob& job, Load&& load) {
  const bool all = job.animated.empty();
  const std::size_t n = job.output.size();
  for (std::size_t first = 0; first < n; first += 4) {
    const std::size_t count = n - first < 4 ? n - first : 4;
    alignas(16) float rs[9][4];
    const auto translation = load(first, count, rs);  // four joints' R*S in one pass
    for (std::size_t l = 0; l < count; ++l) {
      const std::size_t i = first + l;
      const std::int32_t p = job.parents[i];
      const mat4& parent = p < 0 ? job.root : job.output[static_cast<std::size_t>(p)];
      if (all || job.animated[i])
        detail::composeColumns(parent, &rs[0][l], 4, translation(l), job.output[i]);
      else
        job.output[i] = parent * job.rest_matrix[i];
    }
  }
}

}  // namespace

bool LocalToModelJob::run() const {
  if (!validate()) return false;
  if (soa_local.empty()) {
    composeAll(*this, [&](std::size_t first, std::size_t count, float (&rs)[9][4]) {
      detail::rotationScale4(local.data() + first, count, rs);
      return [t = local.data() + first](std::size_t l) -> const vec3& { return t[l].translation; };
    });
    return true;
  }
  composeAll(*this, [&](std::size_t first, std::size_t, float (&rs)[9][4]) {
    const float(&c)[10][4] = soa_local[first / 4].c;
    simd::F4 lanes[10];
    for (int e = 0; e < 10; ++e) lanes[e] = simd::load(c[e]);
    detail::rotationScale4(lanes, rs);
    return [&c](std::size_t l) { return vec3(c[0][l], c[1][l], c[2][l]); };
  });
  return true;
}

}  // namespace ossa::anim
