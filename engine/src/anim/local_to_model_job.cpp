#include "ossa/anim/local_to_model_job.hpp"

#include "compose.hpp"

namespace ossa::anim {

bool LocalToModelJob::validate() const {
  const std::size_t n = parents.size();
  if (local.size() != n || rest_matrix.size() != n || output.size() != n) return false;
  if (!animated.empty() && animated.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (parents[i] >= static_cast<std::int32_t>(i)) return false;  // parent before child
  return true;
}

bool LocalToModelJob::run() const {
  if (!validate()) return false;
  const bool all = animated.empty();
  const std::size_t n = output.size();
  for (std::size_t first = 0; first < n; first += 4) {
    const std::size_t count = n - first < 4 ? n - first : 4;
    alignas(16) float rs[9][4];
    detail::rotationScale4(local.data() + first, count, rs);  // four joints' R*S in one pass
    for (std::size_t l = 0; l < count; ++l) {
      const std::size_t i = first + l;
      const std::int32_t p = parents[i];
      const mat4& parent = p < 0 ? root : output[static_cast<std::size_t>(p)];
      if (all || animated[i])
        detail::composeColumns(parent, &rs[0][l], 4, local[i].translation, output[i]);
      else
        output[i] = parent * rest_matrix[i];
    }
  }
  return true;
}

}  // namespace ossa::anim
