#pragma once
// Shared by the graph's checks (anim_graph.cpp) and its JSON reader (anim_graph_json.cpp):
// errors that name a JSON pointer, and the key a motion has in the JSON.
#include <string>

#include "ossa/anim/anim_graph.hpp"
#include "ossa/core/result.hpp"

namespace ossa::anim_graph {

/// An Error whose element is the JSON pointer `pointer` ("" = the document).
inline Error at(Errc code, std::string pointer, std::string message) {
  Error e = makeError(code, std::move(message));
  e.element = pointer.empty() ? std::string("/") : std::move(pointer);
  return e;
}

/// The key of a motion of this kind in a state or layer object.
inline const char* motionKey(MotionKind kind) {
  switch (kind) {
    case MotionKind::clip: return "clip";
    case MotionKind::blend1d: return "blend1d";
    case MotionKind::blend2d: return "blend2d";
  }
  return "clip";
}

}  // namespace ossa::anim_graph
