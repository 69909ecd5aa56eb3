// ossa view MODEL...: a GLFW window with an orbit camera, playback controls
// and a Dear ImGui HUD. The loop owns the window; everything the keys, the
// mouse, the HUD and --script do goes through view_state.hpp.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "anim_args.hpp"
#include "app.hpp"
#include "ossa/assets/image_io.hpp"
#include "ossa/core/log.hpp"
#include "ossa/render/skin_palette.hpp"
#include "scene_setup.hpp"
#include "view_hud.hpp"
#include "view_reload.hpp"
#include "view_script.hpp"
#include "view_state.hpp"
#include "window_deadline.hpp"

namespace ossa::app {

namespace {

/// How often --watch looks at the shown files' modification times.
constexpr double kWatchSeconds = 0.25;

/// What the window callbacks and the per-frame polling share.
struct Input {
  ViewState* state = nullptr;
  bool orbit_drag = false;  ///< left button went down outside the HUD
  bool pan_drag = false;    ///< middle button went down outside the HUD
  double cursor_x = 0.0, cursor_y = 0.0;
  struct Hold {
    int key;
    double until;
  };
  std::vector<Hold> holds;  ///< keys held by the script
  std::vector<std::string> dropped;  ///< files dropped on the window (or by the script), loaded by the frame loop

  bool held(GLFWwindow* w, int key, double now) const {
    if (glfwGetKey(w, key) == GLFW_PRESS) return true;
    return std::any_of(holds.begin(), holds.end(), [&](const Hold& h) { return h.key == key && now < h.until; });
  }
};

Input& inputOf(GLFWwindow* w) { return *static_cast<Input*>(glfwGetWindowUserPointer(w)); }

// Callbacks: Dear ImGui sees every event first; the viewer acts only on what ImGui does not want.
void keyCallback(GLFWwindow* w, int key, int scancode, int action, int mods) {
  ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
  if (ImGui::GetIO().WantCaptureKeyboard || key == GLFW_KEY_UNKNOWN) return;
  if (action == GLFW_PRESS) onKeyPress(*inputOf(w).state, key, false);
  else if (action == GLFW_REPEAT) onKeyPress(*inputOf(w).state, key, true);
}

void charCallback(GLFWwindow* w, unsigned c) {
  ImGui_ImplGlfw_CharCallback(w, c);
  if (!ImGui::GetIO().WantCaptureKeyboard) onChar(*inputOf(w).state, c);
}

void mouseButtonCallback(GLFWwindow* w, int button, int action, int mods) {
  ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
  Input& in = inputOf(w);
  const bool press = action == GLFW_PRESS && !ImGui::GetIO().WantCaptureMouse;
  if (press) glfwGetCursorPos(w, &in.cursor_x, &in.cursor_y);
  if (button == GLFW_MOUSE_BUTTON_LEFT) in.orbit_drag = press;
  if (button == GLFW_MOUSE_BUTTON_MIDDLE) in.pan_drag = press;
}

void scrollCallback(GLFWwindow* w, double dx, double dy) {
  ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
  if (ImGui::GetIO().WantCaptureMouse) return;
  Orbit& o = inputOf(w).state->orbit;
  o.distance = std::clamp(o.distance * std::pow(0.85f, float(dy)), 0.01f, 1.0e4f);
}

void dropCallback(GLFWwindow* w, int count, const char** paths) {
  for (int i = 0; i < count; ++i) inputOf(w).dropped.emplace_back(paths[i]);
}
void focusCallback(GLFWwindow* w, int focused) { ImGui_ImplGlfw_WindowFocusCallback(w, focused); }
void cursorEnterCallback(GLFWwindow* w, int entered) { ImGui_ImplGlfw_CursorEnterCallback(w, entered); }

/// Held keys and mouse drags, scaled by the frame time.
void pollCamera(GLFWwindow* w, Input& in, double now, float dt, int fb_height) {
  ViewState& s = *in.state;
  Orbit& o = s.orbit;
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantCaptureKeyboard) {
    const float turn = 1.5f * dt;  // radians per second
    if (in.held(w, GLFW_KEY_UP, now)) o.pitch += turn;
    if (in.held(w, GLFW_KEY_DOWN, now)) o.pitch -= turn;
    if (s.playing) {  // while paused Left/Right step frames
      if (in.held(w, GLFW_KEY_LEFT, now)) o.yaw -= turn;
      if (in.held(w, GLFW_KEY_RIGHT, now)) o.yaw += turn;
    }
    const float zoom = std::exp(1.2f * dt);
    if (in.held(w, GLFW_KEY_Z, now) || in.held(w, GLFW_KEY_W, now)) o.distance /= zoom;
    if (in.held(w, GLFW_KEY_S, now)) o.distance *= zoom;
    const float lift = o.distance * 0.6f * dt;
    if (in.held(w, GLFW_KEY_LEFT_SHIFT, now)) o.pivot.y += lift;
    if (in.held(w, GLFW_KEY_RIGHT_CONTROL, now)) o.pivot.y -= lift;
  }
  double x = 0.0, y = 0.0;
  glfwGetCursorPos(w, &x, &y);
  const float dx = float(x - in.cursor_x), dy = float(y - in.cursor_y);
  in.cursor_x = x;
  in.cursor_y = y;
  if (in.orbit_drag && glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
    o.yaw -= dx * 0.008f;
    o.pitch += dy * 0.008f;
  } else {
    in.orbit_drag = false;
  }
  if (in.pan_drag && glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS) {
    const Camera cam = o.camera();
    const vec3 forward = glm::normalize(cam.target - cam.eye);
    const vec3 right = glm::normalize(glm::cross(forward, vec3(0.0f, 1.0f, 0.0f)));
    const vec3 up = glm::cross(right, forward);
    const float per_pixel = 2.0f * o.distance * std::tan(cam.fov_y * 0.5f) / float(std::max(fb_height, 1));
    o.pivot += (-right * dx + up * dy) * per_pixel;
  } else {
    in.pan_drag = false;
  }
  o.pitch = std::clamp(o.pitch, -1.45f, 1.45f);
  o.distance = std::clamp(o.distance, 0.01f, 1.0e4f);
}

void fireScript(GLFWwindow* w, Input& in, const ScriptEvent& e, double now) {
  ViewState& s = *in.state;
  switch (e.kind) {
    case ScriptEvent::Kind::key:
      onKeyPress(s, e.key, false);
      break;
    case ScriptEvent::Kind::hold:
      onKeyPress(s, e.key, false);
      in.holds.push_back({e.key, now + e.duration});
      break;
    case ScriptEvent::Kind::character:
      onChar(s, e.character);
      break;
    case ScriptEvent::Kind::screenshot:
      s.screenshot_pending = true;
      break;
    case ScriptEvent::Kind::resize:
      glfwSetWindowSize(w, e.width, e.height);
      break;
    case ScriptEvent::Kind::minimize:
      callWithDeadline("minimizing the window", kWindowSystemDeadlineSeconds, [w] { glfwIconifyWindow(w); });
      break;
    case ScriptEvent::Kind::restore:
      callWithDeadline("restoring the window", kWindowSystemDeadlineSeconds, [w] { glfwRestoreWindow(w); });
      break;
    case ScriptEvent::Kind::drop:
      in.dropped.insert(in.dropped.end(), e.files.begin(), e.files.end());
      break;
  }
}

/// Writes the last presented frame as ossa_screenshot_NNNN.png (the first free number).
/// Returns false (and leaves the request pending) when no frame is available yet.
Result<bool> takeScreenshot(gpu::Gpu& gpu, const std::filesystem::path& dir) {
  auto img = gpu.lastWindowFrame();
  if (!img) return img.error().code == Errc::not_found ? Result<bool>(false) : Result<bool>(img.error());
  if (img->width == 0 || img->height == 0) return false;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return makeError(Errc::io, dir.string() + ": cannot create folder: " + ec.message());
  std::filesystem::path path;
  for (int n = 0;; ++n) {
    char name[40];
    std::snprintf(name, sizeof name, "ossa_screenshot_%04d.png", n);
    path = dir / name;
    if (!std::filesystem::exists(path, ec)) break;
  }
  OSSA_TRY(writePng(path, img->width, img->height, img->pixels));
  std::printf("ossa: screenshot %s\n", path.string().c_str());
  std::fflush(stdout);
  return true;
}

/// GLFW for the whole run: terminated last.
struct GlfwSession {
  bool ok = false;
  GlfwSession() { ok = glfwInit() == GLFW_TRUE; }
  ~GlfwSession() {
    if (ok) glfwTerminate();
  }
};

struct WindowDeleter {
  void operator()(GLFWwindow* w) const { glfwDestroyWindow(w); }
};

/// Dear ImGui's context and backends; shut down (after the device is idle) before the Gpu goes.
struct ImGuiSession {
  gpu::Gpu* gpu = nullptr;
  bool glfw_backend = false;
  ~ImGuiSession() {
    if (gpu) {
      gpu->waitIdle();
      gpu->shutdownImGui();
    }
    if (glfw_backend) ImGui_ImplGlfw_Shutdown();
    if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  }
};

std::string glfwReason() {
  const char* desc = nullptr;
  glfwGetError(&desc);
  return desc ? std::string(": ") + desc : std::string();
}

}  // namespace

namespace {

using WindowPtr = std::unique_ptr<GLFWwindow, WindowDeleter>;

/// The viewer's window, created under the window-system deadline. The returned
/// error's message is the whole error line.
Status openWindow(const ViewArgs& args, std::pair<int, int> size, WindowPtr& window) {
  if (glfwVulkanSupported() != GLFW_TRUE) return makeError(Errc::unsupported, "GLFW finds no Vulkan loader for windows");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  const std::string title = "ossa - " + std::filesystem::path(args.models.front()).filename().string();
  callWithDeadline("creating and showing the window", kWindowSystemDeadlineSeconds, [&] {
    window.reset(glfwCreateWindow(size.first, size.second, title.c_str(), nullptr, nullptr));
  });
  if (!window) return makeError(Errc::unsupported, "cannot create a window" + glfwReason());
  return {};
}

Result<std::unique_ptr<gpu::Gpu>> createWindowGpu(const ViewArgs& args, GLFWwindow* win) {
  gpu::GpuOptions go = drawingGpuOptions(args.load, args.look);
  go.window = win;
  go.vsync = args.present_mode == "fifo";
  go.msaa = args.look.msaa;  // 0: the device's default, 1 on a CPU device (keeps the viewer interactive)
  go.eager_pipelines = true;  // D switches the skinning method without a stalled frame
  return gpu::Gpu::create(go);
}

/// Imports every model, picks each one's first clip and spawns the grid (view_reload.cpp).
Status loadScene(const ViewArgs& args, gpu::Gpu& gpu, ViewState& s, ViewSource& src) {
  src.models = args.models;
  src.clip_files = args.load.clip_files;
  src.retarget = args.load.retarget;
  src.retarget_ik = args.load.retarget_ik == "on";
  src.clip = args.clip;
  src.instances = args.instances;
  src.lod = args.load.lodOn();
  src.lod_cache = lodCacheOptions(args.load);
  src.options = args.textures.importOptions();
  src.anim = args.anim;
  src.gpu = &gpu;
  parseSkinningMethod(args.skinning, s.skinning);  // CLI11 checked the spelling
  return loadView(src, s, false);  // applies s.skinning to the new scene
}

/// ImGui's style colours are sRGB values; the swapchain is sRGB and blends in linear,
/// so they go in linear to look as designed (docs/rendering.md, "Colour").
void linearizeStyleColors() {
  auto lin = [](float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); };
  for (ImVec4& c : ImGui::GetStyle().Colors) {
    c.x = lin(c.x);
    c.y = lin(c.y);
    c.z = lin(c.z);
  }
}

/// Dear ImGui (context, GLFW and Vulkan backends) and the input callbacks.
Status initHudAndInput(GLFWwindow* win, gpu::Gpu& gpu, ImGuiSession& imgui, Input& input) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini in the user's folder
  ImGui::StyleColorsDark();
  linearizeStyleColors();
  if (!ImGui_ImplGlfw_InitForVulkan(win, false))
    return makeError(Errc::unsupported, "cannot initialize the Dear ImGui GLFW backend");
  imgui.glfw_backend = true;
  if (auto st = gpu.initImGui(); !st) return st.error();
  imgui.gpu = &gpu;

  glfwSetWindowUserPointer(win, &input);
  glfwSetKeyCallback(win, keyCallback);
  glfwSetCharCallback(win, charCallback);
  glfwSetMouseButtonCallback(win, mouseButtonCallback);
  glfwSetScrollCallback(win, scrollCallback);
  glfwSetWindowFocusCallback(win, focusCallback);
  glfwSetCursorEnterCallback(win, cursorEnterCallback);
  glfwSetDropCallback(win, dropCallback);
  glfwGetCursorPos(win, &input.cursor_x, &input.cursor_y);
  return {};
}

/// True while the window is minimized (nothing to draw); logs the transitions.
bool skipWhileMinimized(GLFWwindow* win, bool& minimized, int& fw, int& fh) {
  glfwGetFramebufferSize(win, &fw, &fh);
  // On X11 an iconified window keeps its size; elsewhere its framebuffer is 0x0.
  if (fw <= 0 || fh <= 0 || glfwGetWindowAttrib(win, GLFW_ICONIFIED)) {
    if (!minimized) log::debug("view: minimized, not drawing");
    minimized = true;
    return true;
  }
  if (minimized) log::debug("view: restored to " + std::to_string(fw) + "x" + std::to_string(fh));
  minimized = false;
  return false;
}

/// The frame loop: script events, HUD, animation, drawing, screenshots.
int runFrames(const ViewArgs& args, const std::vector<ScriptEvent>& script, GLFWwindow* win, gpu::Gpu& gpu,
              ViewState& s, Input& input, ViewSource& src) {
  SceneRenderer renderer;
  std::size_t next_event = 0;
  const double t0 = glfwGetTime();
  double last = 0.0;
  bool first_frame = true;
  bool minimized = false;
  double next_watch = 0.0;
  while (!glfwWindowShouldClose(win) && !s.quit) {
    glfwPollEvents();
    const double now = glfwGetTime() - t0;
    while (next_event < script.size() && script[next_event].at <= now) fireScript(win, input, script[next_event++], now);
    std::erase_if(input.holds, [&](const Input::Hold& h) { return h.until <= now; });
    if (args.exit_after > 0.0 && now >= args.exit_after) break;
    if (!input.dropped.empty()) {
      dropFiles(src, s, input.dropped);
      input.dropped.clear();
    }
    if (args.watch && now >= next_watch) {
      next_watch = now + kWatchSeconds;
      reloadIfChanged(src, s);
    }
    const float dt = static_cast<float>(std::min(now - last, 0.25));
    last = now;

    int fw = 0, fh = 0;
    if (skipWhileMinimized(win, minimized, fw, fh)) {
      glfwWaitEventsTimeout(0.05);  // wait for events without spinning
      continue;
    }
    s.frame_ms = s.frame_ms == 0.0f ? dt * 1000.0f : s.frame_ms * 0.9f + dt * 100.0f;

    gpu.imguiNewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    pollCamera(win, input, now, dt, fh);
    drawHud(s);
    ImGui::Render();

    adoptReadyLod(src, s);
    if (s.look_at_camera) aimAt(s.world, s.orbit.camera().eye);
    updateScene(s.world, first_frame ? 0.0f : dt);
    followCharacter(s);
    first_frame = false;
    s.settings.viewport_height = fh;
    const gpu::FrameDesc& frame = renderer.build(s.world, s.orbit.camera(), float(fw) / float(fh), s.settings);
    s.crowd = renderer.crowdStats();  // shown by the next frame's HUD
    if (auto st = gpu.renderToWindow(frame, true); !st) return fail(describe(st.error()));
    if (s.screenshot_pending) {
      auto taken = takeScreenshot(gpu, s.screenshot_dir);
      if (!taken) return fail(describe(taken.error()));
      s.screenshot_pending = !*taken;
    }
  }
  return args.load.validate ? failOnValidationMessages(gpu) : 0;
}

}  // namespace

int runView(const ViewArgs& args) {
  auto size = parseSize(args.size);
  if (!size) return fail(size.error().message);
  std::vector<ScriptEvent> script;
  if (!args.script.empty()) {
    auto sc = readScript(args.script);
    if (!sc) return fail(sc.error().message);
    script = std::move(*sc);
  }

  GlfwSession glfw;
  if (!glfw.ok) return fail("cannot open a window (no display?)");
  WindowPtr window;
  if (auto st = openWindow(args, *size, window); !st) return fail(st.error().message);
  GLFWwindow* win = window.get();

  auto created = createWindowGpu(args, win);
  if (!created) return fail(describe(created.error()));
  std::unique_ptr<gpu::Gpu> gpu_owner = std::move(*created);
  gpu::Gpu& gpu = *gpu_owner;
  log::debug("view: device " + gpu.deviceName());
  if (auto st = applyFailureInjection(gpu); !st) return fail(st.error().message);
  if (auto st = applyEnvironment(gpu, args.look); !st) return fail(describe(st.error()));

  // Declared after the Gpu: the scene goes first, then ImGui, then the device.
  ViewState s;
  ImGuiSession imgui;
  s.screenshot_dir = args.screenshot_dir;
  s.msaa = gpu.msaa();  // the window's too: both are made at GpuOptions::msaa
  s.msaa_is_cpu_default = args.look.msaa == 0 && gpu.cpuDevice();
  if (s.msaa_is_cpu_default) std::printf("ossa: view: %dx MSAA, a CPU device's default (--msaa to change)\n", s.msaa);
  s.environment = args.look.environment == "studio" ? "studio" : std::filesystem::path(args.look.environment).filename().string();
  args.look.apply(s.settings);
  s.settings.lod = args.load.lodOn();
  applyGroundPlane(args.anim, s.settings);
  s.ground_tilt = static_cast<float>(args.anim.ground_tilt);
  s.ground_fixed = args.anim.groundPlane();
  s.root_motion = args.anim.root_motion;
  ViewSource src;
  if (auto st = loadScene(args, gpu, s, src); !st) return fail(describe(st.error()));
  Input input;
  input.state = &s;
  if (auto st = initHudAndInput(win, gpu, imgui, input); !st) return fail(describe(st.error()));
  return runFrames(args, script, win, gpu, s, input, src);
}

}  // namespace ossa::app
