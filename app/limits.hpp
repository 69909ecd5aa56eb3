#pragma once
// --limits FILE: the limits a service sets on one command, as a small JSON object
// (docs/cli.md, "Limits"). Every key is optional; flags given on the command
// line win over the file.
#include <string>

#include "app.hpp"
#include "ossa/core/result.hpp"

namespace ossa::app {

/// Which of the flags that a limits file can also set were given on the command line.
struct LimitFlagsGiven {
  bool max_texture_size = false;
  bool max_texture_memory = false;
  bool timeout = false;
};

/// Reads args.limits_file (nothing when empty) into args. An unreadable file, bad
/// JSON, an unknown key or a bad value is one error line "FILE: /key: what is wrong".
Status applyLimitsFile(TextureArgs& args, const LimitFlagsGiven& given);

/// Parses the JSON text of a limits file (`file` names it in errors); for tests.
Status applyLimitsJson(const std::string& text, const std::string& file, TextureArgs& args, const LimitFlagsGiven& given);

}  // namespace ossa::app
