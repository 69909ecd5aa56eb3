#include "thumbnail.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "deadline_backstop.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/assets/image_io.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "scene_setup.hpp"

namespace ossa::app {
namespace {

using Ms = std::chrono::duration<double, std::milli>;

struct ViewBasis {
  vec3 toward, right, up;  ///< toward: from the pivot to the eye
};

ViewBasis basis(float yaw, float pitch) {
  Orbit o;
  o.yaw = yaw;
  o.pitch = pitch;
  o.distance = 1.0f;
  const Camera c = o.camera();
  ViewBasis b;
  b.toward = glm::normalize(c.eye - c.target);
  b.right = glm::normalize(glm::cross(-b.toward, c.up));
  b.up = glm::cross(b.right, -b.toward);
  return b;
}

/// The distance at which every corner of `bounds` lies within tx, ty (tangents of the half angles).
float fitDistance(const Aabb& bounds, vec3 pivot, const ViewBasis& b, float tx, float ty) {
  float d = 1e-3f;
  for (int i = 0; i < 8; ++i) {
    const vec3 c((i & 1) ? bounds.max.x : bounds.min.x, (i & 2) ? bounds.max.y : bounds.min.y,
                 (i & 4) ? bounds.max.z : bounds.min.z);
    const vec3 v = c - pivot;
    const float z = glm::dot(v, b.toward);
    d = std::max({d, z + std::abs(glm::dot(v, b.right)) / tx, z + std::abs(glm::dot(v, b.up)) / ty});
  }
  return d;
}

/// How far the centre of the corners' projection is off the image centre, in the view's right/up plane.
vec2 projectedCentre(const Aabb& bounds, vec3 pivot, const ViewBasis& b, float d) {
  vec2 lo(1e30f), hi(-1e30f);
  for (int i = 0; i < 8; ++i) {
    const vec3 c((i & 1) ? bounds.max.x : bounds.min.x, (i & 2) ? bounds.max.y : bounds.min.y,
                 (i & 4) ? bounds.max.z : bounds.min.z);
    const vec3 v = c - pivot;
    const float depth = std::max(d - glm::dot(v, b.toward), 1e-4f);
    const vec2 p(glm::dot(v, b.right) / depth, glm::dot(v, b.up) / depth);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return (lo + hi) * 0.5f;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

}  // namespace

Orbit framedOrbit(const Aabb& bounds, float aspect, float fill, float fov_y, float yaw, float pitch) {
  Orbit o = Orbit::framing(bounds, fov_y, yaw, pitch);
  if (bounds.empty()) return o;
  const ViewBasis b = basis(yaw, pitch);
  const float ty = std::tan(fov_y * 0.5f) * fill, tx = ty * std::max(aspect, 1e-3f);
  o.distance = fitDistance(bounds, o.pivot, b, tx, ty);
  // Centre the projection (perspective moves the box's near side outward), then fit again.
  for (int pass = 0; pass < 2; ++pass) {
    const vec2 off = projectedCentre(bounds, o.pivot, b, o.distance);
    o.pivot += (b.right * off.x + b.up * off.y) * o.distance;
    o.distance = fitDistance(bounds, o.pivot, b, tx, ty);
  }
  return o;
}

std::string renderTimeoutMessage(const RenderArgs& args) {
  return args.model + ": the render took longer than the limit render_seconds = " + seconds(args.textures.render_seconds) +
         " s (--timeout)";
}

namespace {

struct Shot {
  std::string clip;  ///< empty: no clip
  double time = 0.0;
  std::size_t vertices = 0, triangles = 0, parts = 0;
  vec4 bounds_px{0.0f};  ///< the posed bounds' eight corners projected: x0, y0, x1, y1 (pixels, clamped to the image)
};

vec4 projectedBounds(const Aabb& bounds, const Camera& cam, int w, int h) {
  const mat4 vp = projectionMatrix(cam, float(w) / float(h)) * viewMatrix(cam);
  vec2 lo(1e30f), hi(-1e30f);
  for (int i = 0; i < 8; ++i) {
    const vec3 c((i & 1) ? bounds.max.x : bounds.min.x, (i & 2) ? bounds.max.y : bounds.min.y,
                 (i & 4) ? bounds.max.z : bounds.min.z);
    const vec2 p = projectToPixel(vp, c, w, h);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const vec2 size{float(w), float(h)};
  lo = glm::clamp(lo, vec2(0.0f), size);
  hi = glm::clamp(hi, vec2(0.0f), size);
  return {lo.x, lo.y, hi.x, hi.y};
}

/// Spawns the model, poses it at the representative time and returns the framed camera.
Result<Camera> poseAndFrame(World& world, const RenderScene& scene, const RenderArgs& args, int w, int h,
                            Shot& shot) {
  const auto& model = scene.model;
  const auto& clip = scene.clip;
  const SpawnedGrid& grid = scene.grid;
  // Mid-clip: the first and last keys are often a rest pose or the loop seam;
  // the middle of the clip shows the motion.
  if (clip) {
    shot.clip = clip->name();
    shot.time = args.time >= 0.0 ? args.time : clip->start() + clip->duration() * 0.5;
  }
  for (Entity e : grid.roots) world.get<AnimationPlayer>(e).time = static_cast<float>(shot.time);
  updateScene(world, 0.0f);
  Aabb bounds = posedBounds(world);
  if (bounds.empty()) bounds = grid.bounds;
  for (const auto& p : model->parts) {
    shot.vertices += p.mesh->vertexCount();
    shot.triangles += p.mesh->triangleCount();
  }
  shot.parts = model->parts.size();
  const Camera cam = framedOrbit(bounds, float(w) / float(h)).camera();
  if (!bounds.empty()) shot.bounds_px = projectedBounds(bounds, cam, w, h);
  return cam;
}

void printReport(const RenderArgs& args, int w, int h, const Shot& shot, std::size_t warnings, double import_ms,
                 double render_ms, double total_ms) {
  nlohmann::json j;
  j["thumbnail"] = args.thumbnail;
  j["model"] = args.model;
  j["width"] = w;
  j["height"] = h;
  j["clip"] = shot.clip.empty() ? nlohmann::json(nullptr) : nlohmann::json(shot.clip);
  j["time"] = shot.time;
  j["vertices"] = shot.vertices;
  j["triangles"] = shot.triangles;
  j["meshes"] = shot.parts;
  j["bounds_px"] = {std::round(shot.bounds_px.x), std::round(shot.bounds_px.y), std::round(shot.bounds_px.z),
                    std::round(shot.bounds_px.w)};
  j["warnings"] = warnings;
  j["ms"] = {{"import", std::round(import_ms * 10) / 10}, {"render", std::round(render_ms * 10) / 10},
             {"total", std::round(total_ms * 10) / 10}};
  std::printf("%s\n", j.dump().c_str());
  std::fflush(stdout);
}

}  // namespace

int runThumbnail(const RenderArgs& args) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const Deadline deadline = Deadline::after(args.textures.render_seconds);
  DeadlineBackstop backstop(args.textures.render_seconds, renderTimeoutMessage(args));
  auto size = parseSize(args.size);
  if (!size) return fail(size.error().message);
  const auto [w, h] = *size;
  auto g = createRenderGpu(args);
  if (!g) return fail(g.error().message);
  gpu::Gpu& gpu = **g;
  std::vector<std::string> warnings;
  const auto t1 = Clock::now();
  World world;
  auto scene = loadRenderScene(world, gpu, args, 1, &warnings);
  if (!scene) return fail(scene.error().message);
  const auto t2 = Clock::now();
  Shot shot;
  auto cam = poseAndFrame(world, *scene, args, w, h, shot);
  if (!cam) return fail(cam.error().message);
  if (deadline.expired()) return fail(renderTimeoutMessage(args));
  SceneRenderer renderer;
  RenderSettings settings = renderSettings(args);
  applyGroundPlacement(scene->grid, args.anim, settings);
  gpu::ImageRgba8 img;
  if (auto st = renderer.renderOffscreen(gpu, world, *cam, w, h, &img, settings); !st) return fail(describe(st.error()));
  if (deadline.expired()) return fail(renderTimeoutMessage(args));
  backstop.writing(args.thumbnail);
  if (auto st = writePng(args.thumbnail, img.width, img.height, img.pixels); !st) return fail(describe(st.error()));
  backstop.writing({});
  if (args.load.validate)
    if (int rc = failOnValidationMessages(gpu); rc != 0) return rc;
  const auto t3 = Clock::now();
  printReport(args, w, h, shot, warnings.size(), Ms(t2 - t1).count(), Ms(t3 - t2).count(), Ms(t3 - t0).count());
  return 0;
}

}  // namespace ossa::app
