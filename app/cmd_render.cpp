// ossa render MODEL --out DIR: headless PNG frames.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "anim_args.hpp"
#include "app.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/assets/image_io.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "ossa/render/skin_palette.hpp"
#include "deadline_backstop.hpp"
#include "scene_setup.hpp"
#include "thumbnail.hpp"

namespace ossa::app {

namespace {

class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(isatty(fileno(stderr)) != 0) {}
  void step(int done) {
    if (tty_) {
      const int width = 30, filled = done * width / total_;
      std::fprintf(stderr, "\rossa: rendering [%.*s%*s] %d/%d", filled, "##############################",
                   width - filled, "", done, total_);
      if (done == total_) std::fprintf(stderr, "\n");
    } else {
      const int pct = done * 100 / total_;
      if (pct / 10 > last_ / 10 || done == total_) std::fprintf(stderr, "ossa: rendered %d/%d frames (%d%%)\n", done, total_, pct);
      last_ = pct;
    }
  }

 private:
  int total_;
  bool tty_;
  int last_ = 0;
};

}  // namespace

int runRender(const RenderArgs& args) {
  if (!args.thumbnail.empty()) return runThumbnail(args);
  if (args.out.empty()) return fail("render needs --out DIR (frames) or --thumbnail FILE.png (see ossa --help)");
  const Deadline deadline = Deadline::after(args.textures.render_seconds);
  DeadlineBackstop backstop(args.textures.render_seconds, renderTimeoutMessage(args));
  auto size = parseSize(args.size);
  if (!size) return fail(size.error().message);
  const auto [w, h] = *size;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out(args.out);
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    return fail(args.out + ": exists and is not a folder");

  auto g = createRenderGpu(args);
  if (!g) return fail(g.error().message);
  gpu::Gpu& gpu = **g;
  World world;
  auto scene = loadRenderScene(world, gpu, args, args.instances);
  if (!scene) return fail(scene.error().message);
  const SpawnedGrid& grid = scene->grid;
  auto morphs = parseMorphOverrides(*scene->model, args.morphs);
  if (!morphs) return fail(morphs.error().message);
  applyMorphOverrides(world, *morphs);
  auto setup = parseCharacterSetup(*scene->model, args.anim, false);
  if (!setup) return fail(setupError(args.model, setup.error()));
  addCharacterSetup(world, grid.roots, *setup);
  const bool single = args.time >= 0.0;
  const int frames = single ? 1 : args.frames;
  if (single)
    for (Entity e : grid.roots) {
      auto& p = world.get<AnimationPlayer>(e);
      p.time = static_cast<float>(args.time);
    }
  // Frame the characters as posed at the first frame (bind-pose bounds can be far from it).
  updateScene(world, 0.0f);
  Aabb bounds = posedBounds(world);
  if (bounds.empty()) bounds = grid.bounds;
  auto orbit = parseCamera(args.camera, bounds);
  if (!orbit) return fail(orbit.error().message);
  // Root motion moves the characters: the camera keeps the first one where it was framed.
  const auto placeOf = [&] { return vec3(world.get<Transform>(grid.roots.front()).world[3]); };
  const vec3 framed_at = placeOf();
  fs::create_directories(out, ec);
  if (ec) return fail(args.out + ": cannot create folder: " + ec.message());

  SceneRenderer renderer;
  RenderSettings settings = renderSettings(args);
  applyGroundPlacement(scene->grid, args.anim, settings);
  gpu::ImageRgba8 img;
  Progress progress(frames);
  const float dt = static_cast<float>(1.0 / args.fps);
  for (int f = 0; f < frames; ++f) {
    if (deadline.expired()) return fail(renderTimeoutMessage(args));
    updateScene(world, f == 0 ? 0.0f : dt);
    Orbit followed = *orbit;
    followed.pivot += placeOf() - framed_at;
    if (auto st = renderer.renderOffscreen(gpu, world, followed.camera(), w, h, &img, settings); !st)
      return fail(describe(st.error()));
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", f);
    backstop.writing(out / name);
    if (auto st = writePng(out / name, img.width, img.height, img.pixels); !st) return fail(describe(st.error()));
    backstop.writing({});
    progress.step(f + 1);
  }
  return args.load.validate ? failOnValidationMessages(gpu) : 0;
}

}  // namespace ossa::app
