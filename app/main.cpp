// ossa — view, render, inspect and pose skinned COLLADA and glTF characters.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>

#include "app.hpp"
#include "limits.hpp"
#include "retarget_clips.hpp"
#include "ossa/assets/image_io.hpp"
#include "ossa/core/log.hpp"
#include "ossa/core/memory.hpp"

namespace {

/// --skinning (docs/animation.md, "Dual-quaternion skinning").
void addSkinningOption(CLI::App* cmd, std::string& skinning) {
  cmd->add_option("--skinning", skinning, "linear (default) or dual-quaternion (volume-preserving, as Blender's Preserve Volume)")
      ->check(CLI::IsMember({"linear", "dual-quaternion"}));
}

/// The texture limits every importing command takes (docs/reliability.md, "Trusted inputs").
void addTextureOptions(CLI::App* cmd, ossa::app::TextureArgs& t) {
  cmd->add_option("--max-texture-size", t.max_size, "Downscale textures with a longer side while decoding (pixels, default 4096, 0: no limit)")
      ->check(CLI::Range(0, 16384));
  cmd->add_option("--max-texture-memory", t.max_memory_mib, "Decoded texture budget per model in MiB (default 1024, 0: no limit); textures past it are dropped")
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{1} << 24));
  cmd->add_option("--limits", t.limits_file, "JSON file of limits: file size, counts, seconds (docs/cli.md, \"Limits\")")
      ->check(CLI::ExistingFile);
}

bool given(const CLI::App* cmd, const char* name) {
  const CLI::Option* o = cmd->get_option_no_throw(name);
  return o != nullptr && o->count() > 0;
}

/// Reads the --limits file of the command that runs (flags on the command line win).
ossa::Status applyLimits(const CLI::App* cmd, ossa::app::TextureArgs& t) {
  return ossa::app::applyLimitsFile(t, {given(cmd, "--max-texture-size"), given(cmd, "--max-texture-memory"), given(cmd, "--timeout")});
}

/// --msaa, --shadows, --ground, --environment, --background, --tonemap and --exposure (view and render).
void addLookOptions(CLI::App* cmd, ossa::app::LookArgs& l, bool live) {
  cmd->add_option("--msaa", l.msaa,
                  live ? "Samples per pixel: 1, 2, 4 or 8, clamped to what the device supports (default 4; 1 on a CPU device "
                         "such as lavapipe, where each sample costs frame rate)"
                       : "Samples per pixel: 1, 2, 4 (default) or 8, clamped to what the device supports")
      ->check(CLI::IsMember({1, 2, 4, 8}));
  cmd->add_option("--shadows", l.shadows, "The key light's shadows: on (default) or off")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--ground", l.ground, "A ground plane under the characters: on (default) or off")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--environment", l.environment,
                  "The light around the model: studio (default, a procedural studio) or an equirectangular .hdr/.exr FILE");
  cmd->add_option("--background", l.background, "Behind the model: color (default, a flat dark colour) or environment")
      ->check(CLI::IsMember({"environment", "color"}));
  cmd->add_option("--tonemap", l.tonemap, "Tone mapping: neutral (default, Khronos PBR Neutral), aces or none")
      ->check(CLI::IsMember({"neutral", "aces", "none"}));
  const CLI::Validator finite(
      [](std::string& in) {
        const double v = std::strtod(in.c_str(), nullptr);
        return std::isfinite(v) ? std::string() : "not a finite number: " + in;
      },
      "FINITE");
  cmd->add_option("--exposure", l.exposure, "Exposure in EV (stops) before tone mapping; default 0")
      ->check(finite)
      ->check(CLI::Range(-16.0, 16.0));
}

/// --clips, --lod and --validate, the one option group of every command that loads a model to
/// draw or pose it; `lod`: the command draws levels of detail (view and render).
void addLoadOptions(CLI::App* cmd, ossa::app::LoadArgs& l, bool lod) {
  auto* g = cmd->add_option_group("Loading", "How the model is loaded and checked");
  g->add_option("--clips", l.clip_files, "More files whose clips bind to the model by joint name")->check(CLI::ExistingFile);
  g->add_option("--retarget", l.retarget,
                "Fit --clips clips to the model: off (default: copy by joint name), auto (humanoid names, "
                "STEM.retarget.json beside the files) or a map file MAP.json")
      ->check(CLI::IsMember({"auto", "off"}) | CLI::ExistingFile);
  g->add_option("--retarget-ik", l.retarget_ik,
                "With --retarget: place feet and hands where the source's went, scaled, by two-bone IK: on or off (default)")
      ->check(CLI::IsMember({"on", "off"}));
  if (lod) {
    g->add_option("--lod", l.lod,
                  "Levels of detail by size on screen: on (default) or off (full detail; none are built, a large model loads faster)")
        ->check(CLI::IsMember({"on", "off"}));
    g->add_option("--cache", l.cache,
                  "Folder that keeps the levels of detail between runs, or off (default: $XDG_CACHE_HOME/ossa, else ~/.cache/ossa)");
  }
  g->add_flag("--validate", l.validate, "Enable the Vulkan validation layer; any message it reports fails the command");
}

/// --root-motion, --graph and --param (view, render, pose); `pose` also takes --layer and --step.
void addAnimOptions(CLI::App* cmd, ossa::app::AnimArgs& a, bool pose) {
  auto* g = cmd->add_option_group("Animation", "Layers, root motion and animation graphs (docs/animation.md)");
  g->add_option("--root-motion", a.root_motion,
                "Move the character by its root joint's travel: on or off (default: on for a clip that travels, ending away from its start)")
      ->check(CLI::IsMember({"on", "off"}));
  g->add_option("--graph", a.graph, "An animation graph (JSON: blend spaces, states, layers) drives the character")
      ->check(CLI::ExistingFile);
  g->add_option("--param", a.params, "Set a graph parameter: NAME=VALUE (repeatable)");
  g->add_option("--ik", a.ik,
                "Two-bone IK: END_JOINT=X,Y,Z[,pole=X,Y,Z][,weight=W][,soften=S], world space, with its parent and grandparent (repeatable)");
  g->add_option("--look-at", a.look_at,
                std::string("Turn JOINT and two ancestors towards a point: JOINT=X,Y,Z") + (pose ? "" : " (view: JOINT=camera)") + " (repeatable)");
  g->add_option("--foot-ik", a.foot_ik,
                "Plant the feet on the ground, lowering the hips when a foot cannot reach: on, off (default) or LEFT,RIGHT ankle joints");
  g->add_option("--ground-tilt", a.ground_tilt, "Tilt the ground plane by DEG about Z (it rises along +X); with --foot-ik the feet follow it")
      ->check(CLI::Range(-45.0, 45.0));
  if (!pose) return;
  g->add_option("--layer", a.layers,
                "Play a clip on top of --clip: CLIP[,weight=W][,mask=JOINT][,mode=override|additive] (repeatable)");
  g->add_option("--step", a.step, "Seconds per simulated step with root motion or a graph (default 1/60)")
      ->check(CLI::Range(1e-4, 1.0));
}

/// The `ossa` program's flags and subcommands, and where their values go.
struct Cli {
  CLI::App app{"Ossa: a Vulkan renderer for skinned, animated COLLADA and glTF characters.", "ossa"};
  bool verbose = false;
  ossa::app::ViewArgs view;
  ossa::app::RenderArgs render;
  ossa::app::PoseArgs pose;
  std::string inspect_path;
  bool inspect_json = false;
  std::string inspect_retarget;            ///< inspect --retarget OTHER
  std::string inspect_retarget_map = "auto";  ///< inspect --retarget-map auto|MAP.json
  ossa::app::TextureArgs inspect_textures;
  CLI::App* v = nullptr;
  CLI::App* r = nullptr;
  CLI::App* i = nullptr;
  CLI::App* p = nullptr;

  Cli() {
    // The version line, then which image codec module this program loads (and from where).
    app.set_version_flag("--version", [] {
      auto codec = ossa::imageCodecInfo();
      return std::string("ossa ") + OSSA_VERSION + "\nimage codec: " + (codec ? *codec : codec.error().message);
    });
    app.require_subcommand(1);
    app.add_flag("-v,--verbose", verbose, "Log what the engine does (to stderr)");
    addView();
    addRender();
    addInspect();
    addPose();
  }

  void addView() {
    v = app.add_subcommand("view", "Open a window with an orbit camera and playback controls (H for keys)");
    v->add_option("models", view.models, "COLLADA or glTF files (several are laid out on a grid)")->required()->check(CLI::ExistingPath);
    v->add_option("--clip", view.clip, "Clip to play first (default: the first clip)");
    v->add_option("--present-mode", view.present_mode, "fifo (vsync, default), mailbox or immediate")
        ->check(CLI::IsMember({"fifo", "mailbox", "immediate"}));
    v->add_option("--instances", view.instances, "Characters per model, on a grid")->check(CLI::Range(1, 4096));
    v->add_option("--size", view.size, "Window size WxH");
    v->add_option("--script", view.script, "Timed input events: lines 'SECONDS key NAME', 'SECONDS screenshot', 'SECONDS drop FILE...' (docs/viewer.md)")
        ->check(CLI::ExistingFile);
    v->add_option("--exit-after", view.exit_after, "Close the window after this many seconds")->check(CLI::Range(0.0, 1e6));
    v->add_option("--screenshot-dir", view.screenshot_dir, "Folder for F12 screenshots");
    addSkinningOption(v, view.skinning);
    v->add_flag("--watch", view.watch, "Re-import a shown file when it changes on disk (camera and clip time kept)");
    addLoadOptions(v, view.load, true);
    addTextureOptions(v, view.textures);
    addLookOptions(v, view.look, true);
    addAnimOptions(v, view.anim, false);
  }

  void addRender() {
    r = app.add_subcommand("render", "Render PNG frames headless (offscreen on any Vulkan device)");
    r->add_option("model", render.model, "COLLADA (.dae) or glTF (.gltf, .glb) file")->required()->check(CLI::ExistingPath);
    auto* out_opt = r->add_option("--out", render.out, "Output folder (created if missing)");
    r->add_option("--thumbnail", render.thumbnail,
                  "Write one framed frame of the first clip, mid-clip, to this PNG and print a JSON line (default --size 256x256)")
        ->excludes(out_opt);
    r->add_option("--timeout", render.textures.render_seconds, "Give up after this many seconds (exit 1, no partial file; 0: none)")
        ->check(CLI::Range(0.0, 1e9));
    r->add_option("--frames", render.frames, "Number of frames")->check(CLI::Range(1, 1000000));
    r->add_option("--fps", render.fps, "Frames per second of animation time")->check(CLI::Range(0.001, 10000.0));
    r->add_option("--size", render.size, "Image size WxH");
    r->add_option("--clip", render.clip, "Clip to play (default: the first)");
    r->add_option("--time", render.time, "Render one frame at this clip time (seconds)")->check(CLI::Range(0.0, 1e9));
    r->add_option("--instances", render.instances, "Characters on a grid, each at its own time")->check(CLI::Range(1, 4096));
    r->add_option("--camera", render.camera, "yaw,pitch,distance in degrees, degrees, metres (default: framed)");
    r->add_flag("--skeleton", render.skeleton, "Draw the skeleton over the mesh");
    addSkinningOption(r, render.skinning);
    r->add_option("--morph", render.morphs, "Override a morph target's weight: NAME=WEIGHT (repeatable)");
    addLoadOptions(r, render.load, true);
    addTextureOptions(r, render.textures);
    addLookOptions(r, render.look, false);
    addAnimOptions(r, render.anim, false);
  }

  void addInspect() {
    i = app.add_subcommand("inspect", "Print what the importer read: counts, joints, clips, materials, warnings");
    i->add_option("model", inspect_path, "COLLADA (.dae) or glTF (.gltf, .glb) file")->required();
    i->add_flag("--json", inspect_json, "JSON output (schema in docs/cli.md)");
    i->add_option("--retarget", inspect_retarget, "Print how OTHER's clips map onto the model's joints, and the unmapped joints")
        ->check(CLI::ExistingFile);
    i->add_option("--retarget-map", inspect_retarget_map, "With --retarget: auto (default) or a map file MAP.json")
        ->check(CLI::IsMember({"auto"}) | CLI::ExistingFile);
    addTextureOptions(i, inspect_textures);
  }

  void addPose() {
    p = app.add_subcommand("pose", "Write skinned vertex positions at a time as JSON (CPU or GPU skinning)");
    p->add_option("model", pose.model, "COLLADA (.dae) or glTF (.gltf, .glb) file")->required();
    p->add_option("--time", pose.time, "Document time in seconds")->required();
    p->add_option("--clip", pose.clip, "Clip (default: the first)");
    p->add_flag("--gpu", pose.gpu, "Skin with the real skinned.vert on the GPU and read back");
    p->add_option("--out", pose.out, "Output file (default: stdout)");
    addSkinningOption(p, pose.skinning);
    p->add_option("--morph", pose.morphs, "Override a morph target's weight: NAME=WEIGHT (repeatable)");
    addLoadOptions(p, pose.load, false);
    addAnimOptions(p, pose.anim, true);
    addTextureOptions(p, pose.textures);
  }

  /// Parses argv; returns the exit status when the program ends here (help, version, a bad flag).
  std::optional<int> parse(int argc, char** argv) {
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      std::string msg = e.what();
      if (msg.empty()) msg = e.get_name();
      return ossa::app::fail(msg + " (see ossa --help)");
    }
    return std::nullopt;
  }

  /// The --limits file of the command that runs, and the defaults that depend on other flags.
  ossa::Status settle() {
    const struct {
      CLI::App* cmd;
      ossa::app::TextureArgs* args;
    } importing[] = {{v, &view.textures}, {r, &render.textures}, {i, &inspect_textures}, {p, &pose.textures}};
    for (const auto& c : importing)
      if (*c.cmd) OSSA_TRY(applyLimits(c.cmd, *c.args));
    if (*r && !render.thumbnail.empty()) {
      if (!given(r, "--size")) render.size = "256x256";
      // A thumbnail needs no texture much larger than itself: decode at most twice its longest
      // side (JPEG shrinks while it decodes), unless --max-texture-size or --limits says otherwise.
      if (!given(r, "--max-texture-size") && render.textures.max_size == ossa::app::TextureArgs{}.max_size)
        if (auto size = ossa::app::parseSize(render.size)) {
          render.textures.max_size = std::min(render.textures.max_size, 2 * std::max(size->first, size->second));
          render.textures.size_is_wanted = true;
        }
    }
    return {};
  }

  /// Runs the chosen subcommand.
  int run() const {
    using namespace ossa::app;
    try {
      if (*v) return runView(view);
      if (*r) return runRender(render);
      if (*i && !inspect_retarget.empty())
        return runInspectRetarget(inspect_path, inspect_retarget, inspect_retarget_map, inspect_json,
                                  inspect_textures.importOptions());
      if (*i) return runInspect(inspect_path, inspect_json, inspect_textures.importOptions());
      if (*p) return runPose(pose);
    } catch (const std::bad_alloc&) {
      return fail("out of memory");
    } catch (const std::exception& e) {
      return fail(std::string("internal error: ") + e.what());
    }
    return fail("no command given (see ossa --help)");
  }
};

}  // namespace

int main(int argc, char** argv) {
  ossa::keepFrameMemoryInHeap();  // lavapipe's per-frame scratch buffers (docs/performance.md)
  // The program, not the library, reads the environment: where the image codec module is.
  if (const char* module = std::getenv("OSSA_IMAGE_MODULE"); module && *module) ossa::setImageCodecModule(module);
  Cli cli;
  if (auto done = cli.parse(argc, argv)) return *done;
  if (cli.verbose) ossa::log::setLevel(ossa::log::Level::debug);
  if (auto st = cli.settle(); !st) return ossa::app::fail(st.error().message);
  return cli.run();
}
