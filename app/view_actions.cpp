// The viewer's actions and its key bindings (see view_state.hpp).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "anim_args.hpp"
#include "ossa/anim/playback.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/render/skin_palette.hpp"
#include "view_state.hpp"

namespace ossa::app {

namespace {

/// The clip of character `c` for the first model's clip `index`: the clip of
/// the same name in its model, else the same index wrapped into range.
std::shared_ptr<const AnimationClip> clipFor(const ViewState& s, const ViewCharacter& c, int index) {
  const ModelResources& m = *s.models[c.model];
  if (m.clips.empty() || index < 0) return nullptr;
  if (c.model != 0 && !s.models[0]->clips.empty()) {
    const auto& want = s.models[0]->clips[std::size_t(index) % s.models[0]->clips.size()];
    if (auto same = m.findClip(want->name())) return same;
  }
  return m.clips[std::size_t(index) % m.clips.size()];
}

float startTime(const AnimationClip& clip, float offset) {
  return clip.duration() > 0.0f ? clip.start() + std::fmod(offset, clip.duration()) : clip.start();
}

}  // namespace

std::shared_ptr<const AnimationClip> currentClip(const ViewState& s) {
  if (s.models.empty() || s.models[0]->clips.empty() || s.clip < 0) return nullptr;
  return s.models[0]->clips[std::size_t(s.clip) % s.models[0]->clips.size()];
}

float currentTime(const ViewState& s) {
  if (s.characters.empty()) return 0.0f;
  return s.world.get<AnimationPlayer>(s.characters.front().root).time;
}

void selectClip(ViewState& s, int index) {
  if (s.models.empty() || s.models[0]->clips.empty()) return;
  const int n = static_cast<int>(s.models[0]->clips.size());
  s.clip = ((index % n) + n) % n;
  for (const ViewCharacter& c : s.characters) {
    AnimationPlayer& p = s.world.get<AnimationPlayer>(c.root);
    auto clip = clipFor(s, c, s.clip);
    if (!clip) continue;
    // A paused player would never advance the fade: switch at once.
    play(p, clip, s.playing ? kFadeSeconds : 0.0f);
    p.time = startTime(*clip, c.time_offset);
    p.speed = s.speed;
    p.loop = s.loop;
    p.playing = s.playing;
    if (auto* rm = s.world.try_get<RootMotion>(c.root); rm && s.root_motion.empty())
      rm->enabled = s.root_motion_cache.on(s.root_motion, clip, *s.models[c.model]->skeleton);
  }
  std::printf("ossa: clip '%s'\n", s.models[0]->clips[std::size_t(s.clip)]->name().c_str());
  std::fflush(stdout);
}

void setPlaying(ViewState& s, bool playing) {
  s.playing = playing;
  for (const ViewCharacter& c : s.characters) s.world.get<AnimationPlayer>(c.root).playing = playing;
}

void setSpeed(ViewState& s, float speed) {
  s.speed = std::clamp(speed, -8.0f, 8.0f);
  for (const ViewCharacter& c : s.characters) s.world.get<AnimationPlayer>(c.root).speed = s.speed;
}

void setLoop(ViewState& s, bool loop) {
  s.loop = loop;
  for (const ViewCharacter& c : s.characters) s.world.get<AnimationPlayer>(c.root).loop = loop;
}

void setTime(ViewState& s, float time) {
  for (const ViewCharacter& c : s.characters) {
    AnimationPlayer& p = s.world.get<AnimationPlayer>(c.root);
    if (!p.clip) continue;
    p.time = std::clamp(time, p.clip->start(), p.clip->end());
    p.previous = nullptr;  // scrubbing shows the clip itself, not a fade
    p.fade_elapsed = p.fade_duration = 0.0f;
  }
}

void stepFrames(ViewState& s, int frames) {
  for (const ViewCharacter& c : s.characters) {
    AnimationPlayer& p = s.world.get<AnimationPlayer>(c.root);
    if (!p.clip) continue;
    p.time = anim::advanceTime(p.time, kStepSeconds * float(frames), 1.0f, p.loop, p.clip->start(), p.clip->end());
    p.previous = nullptr;
    p.fade_elapsed = p.fade_duration = 0.0f;
  }
}

void resetView(ViewState& s) {
  s.orbit = s.home;
  for (const ViewCharacter& c : s.characters) {
    if (auto* t = s.world.try_get<Transform>(c.root)) {  // back where root motion took it from
      t->translation = c.home.translation;
      t->rotation = c.home.rotation;
    }
    AnimationPlayer& p = s.world.get<AnimationPlayer>(c.root);
    if (!p.clip) continue;
    p.time = startTime(*p.clip, c.time_offset);
    p.previous = nullptr;
    p.fade_elapsed = p.fade_duration = 0.0f;
  }
}

void frameModel(ViewState& s) {
  const Orbit framed = Orbit::framing(s.bounds, 0.8f, s.orbit.yaw, s.orbit.pitch);
  s.orbit.pivot = framed.pivot;
  s.orbit.distance = framed.distance;
}

namespace {
/// The first character's world position (the origin when there is none).
vec3 firstCharacterPosition(const ViewState& s) {
  if (s.characters.empty()) return vec3(0.0f);
  const Transform* t = s.world.try_get<Transform>(s.characters.front().root);
  return t ? vec3(t->world[3]) : vec3(0.0f);
}
}  // namespace

void cycleTonemap(ViewState& s) {
  gpu::Tonemap& t = s.settings.tonemap;
  t = t == gpu::Tonemap::neutral ? gpu::Tonemap::aces : (t == gpu::Tonemap::aces ? gpu::Tonemap::none : gpu::Tonemap::neutral);
}

void stepExposure(ViewState& s, float ev) { s.settings.exposure = std::clamp(s.settings.exposure + ev, -16.0f, 16.0f); }

void setFollow(ViewState& s, bool on) {
  s.follow = on;
  s.followed = firstCharacterPosition(s);
}

void followCharacter(ViewState& s) {
  if (!s.follow) return;
  const vec3 now = firstCharacterPosition(s);
  s.orbit.pivot += now - s.followed;
  s.followed = now;
}

float nextSpeed(float speed, int dir) {
  static constexpr std::array<float, 10> kLadder{0.1f, 0.25f, 0.5f, 0.75f, 1.0f, 1.25f, 1.5f, 2.0f, 3.0f, 4.0f};
  const float mag = std::abs(speed);
  const float sign = speed < 0.0f ? -1.0f : 1.0f;
  if (dir > 0) {
    for (float v : kLadder)
      if (v > mag + 1e-4f) return sign * v;
    return sign * kLadder.back();
  }
  for (auto it = kLadder.rbegin(); it != kLadder.rend(); ++it)
    if (*it < mag - 1e-4f) return sign * *it;
  return sign * kLadder.front();
}

void tiltGround(ViewState& s, float degrees) {
  s.ground_tilt = degrees;
  setGroundTilt(s.world, s.settings, degrees);
  if (!s.ground_fixed) s.ground_where = kGroundThroughOrigin;
  s.ground_fixed = true;
}

void setSkinning(ViewState& s, SkinningMethod m) {
  s.skinning = m;
  setSkinningMethod(s.world, m);
  std::printf("ossa: skinning %s\n", skinningMethodName(m));
  std::fflush(stdout);
}

/// The look's keys (K, L, G, E, V, M, [ and ]): true when `key` is one of them.
static bool onLookKey(ViewState& s, int key) {
  switch (key) {
    case GLFW_KEY_K:
      s.settings.draw_skeleton = !s.settings.draw_skeleton;
      return true;
    case GLFW_KEY_L:
      s.settings.shadows = !s.settings.shadows;
      return true;
    case GLFW_KEY_G:
      s.settings.ground = !s.settings.ground;
      return true;
    case GLFW_KEY_E:
      s.settings.environment_intensity = s.settings.environment_intensity > 0.0f ? 0.0f : 1.0f;
      return true;
    case GLFW_KEY_V:
      s.settings.environment_background = !s.settings.environment_background;
      return true;
    case GLFW_KEY_M:
      cycleTonemap(s);
      return true;
    case GLFW_KEY_LEFT_BRACKET:
      stepExposure(s, -0.5f);
      return true;
    case GLFW_KEY_RIGHT_BRACKET:
      stepExposure(s, 0.5f);
      return true;
    default:
      return false;
  }
}

void onKeyPress(ViewState& s, int key, bool repeat) {
  // Stepping follows the auto-repeat (hold to scrub); every other key acts once per press.
  if (key == GLFW_KEY_LEFT || key == GLFW_KEY_RIGHT) {
    if (!s.playing) stepFrames(s, key == GLFW_KEY_RIGHT ? 1 : -1);
    return;  // while playing they orbit (polled per frame)
  }
  if (repeat || onLookKey(s, key)) return;
  switch (key) {
    case GLFW_KEY_SPACE:
    case GLFW_KEY_P:
      setPlaying(s, !s.playing);
      break;
    case GLFW_KEY_N:
      selectClip(s, s.clip + 1);
      break;
    case GLFW_KEY_B:
      selectClip(s, s.clip - 1);
      break;
    case GLFW_KEY_EQUAL:  // '+' on US layouts (with or without shift)
    case GLFW_KEY_KP_ADD:
      setSpeed(s, nextSpeed(s.speed, +1));
      break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
      setSpeed(s, nextSpeed(s.speed, -1));
      break;
    case GLFW_KEY_R:
      resetView(s);
      break;
    case GLFW_KEY_F:
      frameModel(s);
      break;
    case GLFW_KEY_C:
      setFollow(s, !s.follow);
      break;
    case GLFW_KEY_T:  // the ground's tilt: 0, 15, -15 degrees, then 0 again
      tiltGround(s, s.ground_tilt == 0.0f ? 15.0f : (s.ground_tilt > 0.0f ? -15.0f : 0.0f));
      break;
    case GLFW_KEY_D:
      setSkinning(s, s.skinning == SkinningMethod::linear ? SkinningMethod::dual_quaternion : SkinningMethod::linear);
      break;
    case GLFW_KEY_H:
      s.show_help = !s.show_help;
      break;
    case GLFW_KEY_F12:
      s.screenshot_pending = true;
      break;
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q:
      s.quit = true;
      break;
    default:
      if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9) selectClip(s, key - GLFW_KEY_1);
      else if (key >= GLFW_KEY_KP_1 && key <= GLFW_KEY_KP_9) selectClip(s, key - GLFW_KEY_KP_1);
      break;
  }
}

void onChar(ViewState& s, unsigned codepoint) {
  if (codepoint == '?') s.show_help = !s.show_help;
}

int keyFromName(const std::string& name) {
  static const std::unordered_map<std::string, int> kNames = [] {
    std::unordered_map<std::string, int> m{
        {"SPACE", GLFW_KEY_SPACE},       {"APOSTROPHE", GLFW_KEY_APOSTROPHE},
        {"COMMA", GLFW_KEY_COMMA},       {"MINUS", GLFW_KEY_MINUS},
        {"PERIOD", GLFW_KEY_PERIOD},     {"SLASH", GLFW_KEY_SLASH},
        {"SEMICOLON", GLFW_KEY_SEMICOLON}, {"EQUAL", GLFW_KEY_EQUAL},
        {"ESCAPE", GLFW_KEY_ESCAPE},     {"ENTER", GLFW_KEY_ENTER},
        {"TAB", GLFW_KEY_TAB},           {"BACKSPACE", GLFW_KEY_BACKSPACE},
        {"LEFT_BRACKET", GLFW_KEY_LEFT_BRACKET}, {"RIGHT_BRACKET", GLFW_KEY_RIGHT_BRACKET},
        {"RIGHT", GLFW_KEY_RIGHT},       {"LEFT", GLFW_KEY_LEFT},
        {"DOWN", GLFW_KEY_DOWN},         {"UP", GLFW_KEY_UP},
        {"KP_ADD", GLFW_KEY_KP_ADD},     {"KP_SUBTRACT", GLFW_KEY_KP_SUBTRACT},
        {"LEFT_SHIFT", GLFW_KEY_LEFT_SHIFT}, {"RIGHT_SHIFT", GLFW_KEY_RIGHT_SHIFT},
        {"LEFT_CONTROL", GLFW_KEY_LEFT_CONTROL}, {"RIGHT_CONTROL", GLFW_KEY_RIGHT_CONTROL},
    };
    for (int c = 'A'; c <= 'Z'; ++c) m[std::string(1, char(c))] = GLFW_KEY_A + (c - 'A');
    for (int c = '0'; c <= '9'; ++c) {
      m[std::string(1, char(c))] = GLFW_KEY_0 + (c - '0');
      m[std::string("KP_").append(1, char(c))] = GLFW_KEY_KP_0 + (c - '0');
    }
    for (int f = 1; f <= 25; ++f) m[std::string(1, 'F').append(std::to_string(f))] = GLFW_KEY_F1 + (f - 1);
    return m;
  }();
  std::string upper = name;
  if (upper.rfind("GLFW_KEY_", 0) == 0) upper = upper.substr(9);
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  auto it = kNames.find(upper);
  return it == kNames.end() ? -1 : it->second;
}

const std::vector<KeyBinding>& keyBindings() {
  static const std::vector<KeyBinding> kBindings{
      {"Arrows / left drag", "orbit (Left/Right step a frame while paused)"},
      {"Z or W / S, wheel", "move forward / back"},
      {"Left Shift / Right Ctrl", "move up / down"},
      {"Middle drag", "pan"},
      {"Space or P", "play / pause"},
      {"N / B, 1-9", "next / previous clip, clip 1-9 (crossfade)"},
      {"+ / -", "faster / slower"},
      {"R", "reset camera and time"},
      {"F", "frame the model"},
      {"C", "camera follows the character (root motion)"},
      {"T", "tilt the ground: 0, 15, -15 degrees (--foot-ik keeps the feet on it)"},
      {"K", "show the skeleton"},
      {"L", "shadows on / off"},
      {"G", "ground on / off"},
      {"E", "environment light on / off"},
      {"V", "background: environment / colour"},
      {"M", "tone mapping: neutral, ACES, none"},
      {"[ / ]", "exposure -/+ 0.5 EV"},
      {"D", "linear / dual-quaternion skinning"},
      {"F12", "screenshot (PNG in --screenshot-dir)"},
      {"H or ?", "this help"},
      {"Esc or Q", "quit"},
  };
  return kBindings;
}

}  // namespace ossa::app
