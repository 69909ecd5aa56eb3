#pragma once
// Reading an AnimGraph from JSON (the schema is in docs/animation.md,
// "Animation graphs"). Clip names are resolved against the clips given, mask
// joint names against the skeleton; then finalizeAnimGraph() checks the rest.
//
// Every error is one line, Error::str() = "FILE: POINTER: message", POINTER
// the JSON pointer of the offending value, e.g.
//   walk.graph.json: /states/2/clip: no clip named 'runn' (clips: idle, walk, wave)
// A syntax error gives the line instead ("FILE:LINE: message (column C)").
// Nothing is kept on failure, so a hot reload that fails leaves the caller
// with the graph it had.
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

#include "ossa/anim/anim_graph.hpp"
#include "ossa/anim/clip.hpp"
#include "ossa/assets/model_asset.hpp"
#include "ossa/core/result.hpp"

namespace ossa {

/// Largest graph text read, bytes (a bigger one is Errc::limit).
inline constexpr std::size_t kMaxGraphTextBytes = 1u << 20;

/// Reads a graph from JSON `text`; `name` (a file name) starts every error
/// message. `clips` must be bound to `skeleton`. Errc::parse for bad JSON,
/// Errc::not_found for an unknown clip, joint, parameter or state name,
/// Errc::limit over a limit of anim_graph.hpp, Errc::invalid_data otherwise.
Result<std::shared_ptr<const AnimGraph>> parseAnimGraph(std::string_view text, std::string_view name,
                                                        const std::vector<std::shared_ptr<const AnimationClip>>& clips,
                                                        const SkeletonData& skeleton);

/// parseAnimGraph() of the file at `path` (Errc::io when it cannot be read).
Result<std::shared_ptr<const AnimGraph>> loadAnimGraph(const std::filesystem::path& path,
                                                       const std::vector<std::shared_ptr<const AnimationClip>>& clips,
                                                       const SkeletonData& skeleton);

}  // namespace ossa
