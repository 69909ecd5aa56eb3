#pragma once
// The state of `ossa view` and the actions on it. Keys, mouse, the scripted
// input of the tests and the HUD all change the viewer through these free
// functions, so a scripted key press does exactly what a real one does.
// No Vulkan and no GLFW types here: the loop (cmd_view.cpp) owns the window.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "anim_args.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/model_resources.hpp"
#include "ossa/render/scene_renderer.hpp"

namespace ossa::app {

/// One character on the grid.
struct ViewCharacter {
  Entity root{};
  std::size_t model = 0;      ///< index into ViewState::models
  float time_offset = 0.0f;   ///< seconds after the clip start (the grid's stagger)
  Trs home;                   ///< its place on the grid (R puts it back after root motion moved it)
};

struct ViewState {
  World world;
  std::vector<std::shared_ptr<const ModelResources>> models;
  std::vector<std::string> model_names;  ///< file names, for the HUD
  std::vector<ViewCharacter> characters;
  Aabb bounds;                  ///< bind-pose bounds of the grid, world space
  Orbit orbit;                  ///< the camera
  Orbit home;                   ///< the framing on start (R returns here)
  RenderSettings settings;
  SkinningMethod skinning = SkinningMethod::linear;  ///< every mesh's method (--skinning, D toggles)
  CrowdStats crowd;             ///< the last frame's culling and levels of detail (HUD)
  int clip = 0;                 ///< index into models[0]->clips (-1: the model has none)
  float speed = 1.0f;           ///< every player's speed
  bool playing = true;
  bool loop = true;
  std::string root_motion;      ///< --root-motion: on, off, or empty (per clip: on when its root moves)
  RootMotionCache root_motion_cache;  ///< the per-clip answer for an empty root_motion, asked once per clip
  float ground_tilt = 0.0f;     ///< degrees about Z (--ground-tilt, T)
  bool ground_fixed = false;    ///< the plane goes through the origin (--foot-ik, --ground-tilt, T), not under the model
  std::string ground_where;     ///< where the ground is, for the HUD (groundWhere)
  bool look_at_camera = false;  ///< --look-at JOINT=camera: the aim goals follow the camera's eye
  bool follow = false;          ///< the camera follows the first character as root motion moves it (C)
  vec3 followed{0.0f};          ///< where that character stood when the camera last followed it
  bool show_help = false;
  bool screenshot_pending = false;  ///< taken after the next presented frame
  bool quit = false;
  std::filesystem::path screenshot_dir = ".";
  std::string environment = "studio";  ///< --environment: studio or the file's name (the HUD)
  std::vector<std::string> warnings;  ///< from the import, shown in the HUD
  std::vector<std::string> materials;  ///< "model: material (texture)", for the HUD
  std::vector<std::pair<std::string, int>> warning_groups;  ///< `warnings`, each once with its count
  std::string reload_error;            ///< the last failed re-import or drop, shown in the HUD (empty: none)
  float frame_ms = 0.0f;              ///< smoothed wall time per frame
  int msaa = 4;                       ///< the window's samples per pixel (the HUD)
  bool msaa_is_cpu_default = false;   ///< msaa is 1 because the device is a CPU one and --msaa was not given
};

/// ViewState::ground_where once a flag or T fixed the plane.
inline constexpr const char* kGroundThroughOrigin = "tilted, through the origin";

/// Seconds one Left/Right press steps while paused.
inline constexpr float kStepSeconds = 1.0f / 30.0f;
/// Crossfade of a clip change while playing.
inline constexpr float kFadeSeconds = 0.3f;

/// The current clip of the first model (null when it has none).
std::shared_ptr<const AnimationClip> currentClip(const ViewState& s);
/// The first character's clip time (the HUD's timeline).
float currentTime(const ViewState& s);

/// Every character plays clip `index` (wrapped into range) of its model, or
/// the clip of the same name; crossfades over kFadeSeconds while playing.
void selectClip(ViewState& s, int index);
void setPlaying(ViewState& s, bool playing);
void setSpeed(ViewState& s, float speed);
void setLoop(ViewState& s, bool loop);
/// Every mesh skins with `m` from the next frame on (D, the HUD).
void setSkinning(ViewState& s, SkinningMethod m);
/// Sets every player's time (clamped to its clip) and drops crossfades.
void setTime(ViewState& s, float time);
/// Moves every player by `frames` * kStepSeconds of clip time.
void stepFrames(ViewState& s, int frames);
/// Camera back to the start framing, times back to the clip start.
void resetView(ViewState& s);
/// Frames the grid's bounds, keeping the camera's direction.
void frameModel(ViewState& s);
/// With `follow` on: moves the camera's pivot by how far the first character moved since
/// the last call (call once per frame, after the animation systems).
void followCharacter(ViewState& s);
/// Turns following on or off (C, the HUD); turning it on starts from where the character stands.
void setFollow(ViewState& s, bool on);
/// Tilts the ground by `degrees` about Z (T, the HUD): the plane then goes through the origin,
/// where --foot-ik plants the feet, and stays there for the rest of the session.
void tiltGround(ViewState& s, float degrees);
/// The next tone mapper: neutral, aces, none, neutral (M, the HUD).
void cycleTonemap(ViewState& s);
/// Exposure by `ev` stops, within [-16, 16] EV ([ and ]).
void stepExposure(ViewState& s, float ev);
/// Next speed on the ladder 0.1 ... 4 (dir +1 faster, -1 slower).
float nextSpeed(float speed, int dir);

/// One press of a GLFW key (GLFW_KEY_*): toggles, clip changes, steps.
/// `repeat` is true for the window system's auto-repeat: only stepping acts on it.
void onKeyPress(ViewState& s, int key, bool repeat);
/// A typed character ('?' toggles the help: it sits on different keys per layout).
void onChar(ViewState& s, unsigned codepoint);

/// A GLFW key code from its name without the prefix ("SPACE", "N", "F12",
/// "LEFT", "1", "KP_ADD", "LEFT_SHIFT"); -1 when unknown.
int keyFromName(const std::string& name);

/// One line of the key-binding help: keys, what they do.
struct KeyBinding {
  const char* keys;
  const char* action;
};
/// The bindings, in the order the help window lists them.
const std::vector<KeyBinding>& keyBindings();

}  // namespace ossa::app
