// --morph NAME=WEIGHT (render, pose): overrides of a model's morph weights.
#include <cmath>
#include <cstdlib>

#include "app.hpp"
#include "ossa/scene/components.hpp"

namespace ossa::app {

Result<std::vector<MorphOverride>> parseMorphOverrides(const ModelResources& model, const std::vector<std::string>& specs) {
  std::vector<MorphOverride> out;
  for (const std::string& s : specs) {
    const std::size_t eq = s.rfind('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == s.size())
      return makeError(Errc::invalid_argument, "--morph '" + s + "': expected NAME=WEIGHT");
    const std::string name = s.substr(0, eq), value = s.substr(eq + 1);
    char* end = nullptr;
    const double w = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !std::isfinite(w) || std::abs(w) > 1e6)
      return makeError(Errc::invalid_argument, "--morph '" + s + "': '" + value + "' is not a finite number");
    const int index = model.morphIndex(name);
    if (index < 0) {
      std::string known;
      for (const MorphChannel& c : model.morph_channels) known += (known.empty() ? "" : ", ") + c.name;
      return makeError(Errc::not_found, "--morph '" + s + "': the model has no morph target named '" + name + "' (" +
                                            (known.empty() ? std::string("it has none") : "targets: " + known) + ")");
    }
    out.push_back({static_cast<std::size_t>(index), static_cast<float>(w)});
  }
  return out;
}

void applyMorphOverrides(World& world, const std::vector<MorphOverride>& overrides) {
  if (overrides.empty()) return;
  for (auto [e, mw] : world.view<MorphWeights>()) {
    (void)e;
    for (const MorphOverride& o : overrides) mw.set(o.channel, o.weight);
  }
}

}  // namespace ossa::app
