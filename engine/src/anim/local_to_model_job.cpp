#include "ossa/anim/local_to_model_job.hpp"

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
  for (std::size_t i = 0; i < output.size(); ++i) {
    const mat4 l = (all || animated[i]) ? toMatrix(local[i]) : rest_matrix[i];
    const std::int32_t p = parents[i];
    output[i] = (p < 0 ? root : output[static_cast<std::size_t>(p)]) * l;
  }
  return true;
}

}  // namespace ossa::anim
