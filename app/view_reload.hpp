#pragma once
// What the viewer shows and how it changes while it runs: the first load, files
// dropped on the window and --watch re-imports (docs/viewer.md). No window and
// no GLFW here, so a test drives it with a CPU-only scene (gpu == nullptr).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "ossa/assets/importer.hpp"
#include "app.hpp"
#include "view_state.hpp"

namespace ossa::gpu {
class Gpu;
}

namespace ossa::app {

/// The files shown and how to import them.
struct ViewSource {
  std::vector<std::string> models;
  std::vector<std::string> clip_files;  ///< their clips bind to every model whose joint names match
  std::string retarget = "off";         ///< --retarget auto|off|MAP.json for the clip files (retarget_clips.hpp)
  bool retarget_ik = false;             ///< --retarget-ik on
  std::string clip;                     ///< the first model's first clip (--clip), only on the first load
  int instances = 1;
  bool lod = true;  ///< build levels of detail (in the background); --lod off builds none
  LodCacheOptions lod_cache;  ///< where they are kept between runs (--cache)
  ImportOptions options;
  AnimArgs anim;            ///< --ik, --look-at, --root-motion, --graph: set up on every load
  gpu::Gpu* gpu = nullptr;  ///< null: CPU-only models (tests)
  /// Each shown file's last seen modification time and size (--watch).
  std::vector<std::pair<std::string, std::pair<std::filesystem::file_time_type, std::uintmax_t>>> stamps;
};

/// Imports every file of `src` and replaces the scene of `s` with it. On failure
/// `s` is left as it was. `keep_view`: the camera, the clip (by name) and its
/// time stay; otherwise the new scene is framed and starts at its first clip.
Status loadView(ViewSource& src, ViewState& s, bool keep_view);

/// Dropped files: those with meshes replace the models (the scene is framed
/// anew); files with clips only add their clips to the models whose joint names
/// match (the view is kept). A failure goes to s.reload_error and stderr; the
/// scene stays. Returns true when the scene changed.
bool dropFiles(ViewSource& src, ViewState& s, const std::vector<std::string>& paths);

/// True when a shown file's modification time or size changed since the last load.
bool shownFilesChanged(const ViewSource& src);

/// --watch: re-imports when a shown file changed, keeping the camera and clip
/// time. A failure goes to s.reload_error and stderr, the last good scene stays.
/// Returns true when the scene was reloaded.
bool reloadIfChanged(ViewSource& src, ViewState& s);

/// Takes each shown model's levels of detail once their background build is ready
/// (adoptLod). A failed build is one warning on stderr, and that model stays at full detail.
void adoptReadyLod(ViewSource& src, ViewState& s);

/// Identical warnings once each, with how many times each came, in first-seen order.
std::vector<std::pair<std::string, int>> groupWarnings(const std::vector<std::string>& warnings);

}  // namespace ossa::app
