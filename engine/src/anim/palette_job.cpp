#include "ossa/anim/palette_job.hpp"

namespace ossa::anim {

bool PaletteJob::validate() const {
  if (!skin || output.size() != skin->joints.size() || skin->inverse_bind.size() != skin->joints.size()) return false;
  for (std::int32_t j : skin->joints)
    if (j < 0 || static_cast<std::size_t>(j) >= model.size()) return false;
  return true;
}

bool PaletteJob::run() const {
  if (!validate()) return false;
  for (std::size_t i = 0; i < output.size(); ++i)
    output[i] = model[static_cast<std::size_t>(skin->joints[i])] * skin->inverse_bind[i] * skin->bind_shape;
  return true;
}

}  // namespace ossa::anim
