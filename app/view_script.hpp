#pragma once
// Scripted input for `ossa view --script FILE` (tests and demos). One event a
// line, fired when the viewer's wall-clock time since start passes SECONDS:
//   SECONDS key NAME         a press of a GLFW key by name (SPACE, N, F12, LEFT, 1, KP_ADD...)
//   SECONDS hold NAME DUR    the key held down for DUR seconds (orbit, zoom)
//   SECONDS char C           a typed character (e.g. ?)
//   SECONDS screenshot       same as F12
//   SECONDS resize W H       window size in screen coordinates
//   SECONDS minimize | restore
//   SECONDS drop FILE...     files dropped on the window (no spaces in the names)
// Blank lines and lines starting with # are ignored.
#include <string>
#include <vector>

#include "ossa/core/result.hpp"

namespace ossa::app {

struct ScriptEvent {
  enum class Kind { key, hold, character, screenshot, resize, minimize, restore, drop };
  double at = 0.0;        ///< seconds since the viewer started
  Kind kind = Kind::key;
  int key = -1;           ///< GLFW key code (key, hold)
  unsigned character = 0; ///< codepoint (character)
  double duration = 0.0;  ///< seconds (hold)
  int width = 0, height = 0;  ///< resize
  std::vector<std::string> files;  ///< drop
  int line = 0;           ///< in the script file, for messages
};

/// Reads a script; events come back sorted by time (stable). Errors name the
/// file and line ("FILE:LINE: ...").
Result<std::vector<ScriptEvent>> readScript(const std::string& path);

}  // namespace ossa::app
