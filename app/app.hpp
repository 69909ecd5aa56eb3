#pragma once
// Shared pieces of the `ossa` subcommands.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ossa/assets/importer.hpp"
#include "ossa/core/result.hpp"
#include "ossa/render/model_resources.hpp"
#include "ossa/render/scene_renderer.hpp"

namespace ossa::app {

/// A user-facing failure: printed as one "ossa: error: ..." line, exit status 1.
struct UserError {
  std::string message;
};

/// --clips, --lod and --validate: how view, render and pose load and draw a model (one option group).
struct LoadArgs {
  std::vector<std::string> clip_files;  ///< --clips FILE...: clips bound by joint name
  std::string retarget = "off";         ///< --retarget auto|off|MAP.json: how --clips clips fit the model (app/retarget_clips.hpp)
  std::string retarget_ik = "off";      ///< --retarget-ik on|off: feet and hands placed by two-bone IK
  std::string lod = "on";               ///< --lod on|off (view and render; pose draws no level)
  bool validate = false;                ///< --validate: the Vulkan validation layer, its messages fail the run
  std::string cache;                    ///< --cache DIR|off (view and render); empty: the default folder
  bool lodOn() const { return lod == "on"; }
};

/// --root-motion, --graph and --param (view, render and pose), --layer and --step (pose): how a
/// character is driven beyond one clip (one option group, "Animation"; docs/animation.md).
struct AnimArgs {
  std::string root_motion;            ///< --root-motion on|off; empty: on for a clip whose root moves
  std::string graph;                  ///< --graph FILE.json: an animation graph drives the character
  std::vector<std::string> params;    ///< --param NAME=VALUE: the graph's parameters
  std::vector<std::string> layers;    ///< pose: --layer CLIP[,weight=W][,mask=JOINT][,mode=override|additive]
  double step = 1.0 / 60.0;           ///< pose: seconds per simulated step (root motion or a graph)
  std::vector<std::string> ik;        ///< --ik END=X,Y,Z[,pole=X,Y,Z][,weight=W][,soften=S]
  std::vector<std::string> look_at;   ///< --look-at JOINT=X,Y,Z (view: JOINT=camera)
  std::string foot_ik = "off";        ///< --foot-ik on|off|LEFT,RIGHT (the ankles by name)
  double ground_tilt = 0.0;           ///< --ground-tilt DEG: the ground plane turns about Z
  /// The ground is the plane through the origin (foot IK, a tilt), not the square under the feet.
  bool groundPlane() const { return foot_ik != "off" || ground_tilt != 0.0; }
};

/// Where the levels of detail are cached: --cache DIR, none for --cache off, else
/// $XDG_CACHE_HOME/ossa, else $HOME/.cache/ossa, else none (the program reads the
/// environment; the library is given the folder).
LodCacheOptions lodCacheOptions(const LoadArgs& load);
/// Prints what building `model`'s levels of detail warned about (a cache entry it could not use).
void printLodWarnings(const ModelResources& model);

/// --max-texture-size, --max-texture-memory and --limits, on every command that imports.
struct TextureArgs {
  int max_size = 4096;                 ///< pixels, longest side; 0: no limit
  std::uint64_t max_memory_mib = 1024;  ///< decoded textures per import; 0: no limit
  std::string limits_file;             ///< --limits FILE (read by applyLimitsFile, app/limits.hpp)
  ImportLimits limits;                 ///< from --limits, else the defaults
  double render_seconds = 0.0;         ///< render's --timeout (or render_seconds of --limits); 0: none
  bool size_is_wanted = false;         ///< max_size was chosen for the output (a thumbnail), not given: no warning
  /// The ImportOptions these flags select (the rest at their defaults).
  ImportOptions importOptions() const;
};

/// --msaa, --shadows, --ground on `view` and `render` (docs/cli.md).
struct LookArgs {
  int msaa = 0;                 ///< samples per pixel, clamped to what the device supports; 0: not given
                                ///< (render: 4; view: the device's default, Gpu::defaultMsaa)
  std::string shadows = "on";   ///< on | off
  std::string ground = "on";    ///< on | off
  std::string environment = "studio";     ///< studio | an .hdr/.exr file (equirectangular)
  std::string background = "color";  ///< color | environment
  std::string tonemap = "neutral";        ///< neutral | aces | none
  double exposure = 0.0;                  ///< EV
  /// `settings` with shadows, ground, background, tone mapping and exposure as the flags say.
  void apply(RenderSettings& settings) const;
};

/// The registry with the built-in plugins (COLLADA and glTF).
ImporterRegistry makeRegistry();
/// Imports `path` or returns the error as a UserError message.
Result<ModelAsset> importModel(const std::string& path, const ImportOptions& options = {});
/// Prints the importer's warnings to stderr as "ossa: warning: ..." lines.
void printWarnings(const ModelAsset& asset);
/// "WxH" -> width, height (1..16384).
Result<std::pair<int, int>> parseSize(const std::string& s);

int runInspect(const std::string& path, bool json, const ImportOptions& options);
struct PoseArgs {
  std::string model;
  double time = 0.0;
  std::string clip;
  bool gpu = false;
  std::string skinning = "linear";  ///< --skinning: linear or dual-quaternion
  std::string out;
  LoadArgs load;
  TextureArgs textures;
  std::vector<std::string> morphs;  ///< --morph NAME=WEIGHT
  AnimArgs anim;
};
int runPose(const PoseArgs& args);
struct RenderArgs {
  std::string model;
  std::string out;
  int frames = 30;
  double fps = 30.0;
  std::string size = "640x480";
  std::string clip;
  double time = -1.0;  ///< >= 0: one frame at this time
  int instances = 1;
  std::string camera;  ///< "yaw,pitch,distance" (degrees, degrees, metres); empty: framed
  LoadArgs load;
  bool skeleton = false;
  std::string skinning = "linear";  ///< --skinning: linear or dual-quaternion
  std::string thumbnail;  ///< --thumbnail FILE.png: one framed frame, a JSON line on stdout (app/thumbnail.cpp)
  TextureArgs textures;
  LookArgs look;
  std::vector<std::string> morphs;  ///< --morph NAME=WEIGHT
  AnimArgs anim;
};
int runRender(const RenderArgs& args);
struct ViewArgs {
  std::vector<std::string> models;
  std::string clip;
  LoadArgs load;
  std::string present_mode = "fifo";
  int instances = 1;
  std::string script;
  double exit_after = 0.0;
  std::string screenshot_dir = ".";
  std::string size = "1280x720";
  std::string skinning = "linear";  ///< --skinning: linear or dual-quaternion (D toggles)
  bool watch = false;  ///< --watch: re-import a shown file when it changes on disk
  TextureArgs textures;
  LookArgs look;
  AnimArgs anim;
};
int runView(const ViewArgs& args);

/// Writes "ossa: error: <message>" to stderr and returns 1.
int fail(const std::string& message);
/// Applies $OSSA_INJECT_FAILURE (a testing hook, docs/reliability.md) to `gpu`.
Status applyFailureInjection(gpu::Gpu& gpu);
/// GpuOptions with the program's device choice: $OSSA_DEVICE (a substring of the
/// device name) when set. The engine reads no environment variable; the program passes it in.
gpu::GpuOptions gpuOptionsFromEnvironment();
/// GpuOptions of a command that draws: gpuOptionsFromEnvironment with --validate and --msaa.
gpu::GpuOptions drawingGpuOptions(const LoadArgs& load, const LookArgs& look);
/// The device of `render` (frames and --thumbnail): drawingGpuOptions, then
/// applyFailureInjection. The error's message is the line to print.
Result<std::unique_ptr<gpu::Gpu>> createRenderGpu(const RenderArgs& args);
/// Computes the --environment's maps (the studio, or the file's) and gives them to `gpu`;
/// errors name the flag and the file.
Status applyEnvironment(gpu::Gpu& gpu, const LookArgs& look);
/// "neutral", "aces", "none" (the --tonemap values), and back.
gpu::Tonemap tonemapFromName(const std::string& name);
const char* tonemapName(gpu::Tonemap t);
/// After a --validate run: 0 when the validation layer stayed silent, else one error line and 1.
int failOnValidationMessages(gpu::Gpu& gpu);
/// An Error as the CLI prints it: "FILE:LINE: ELEMENT: message".
std::string describe(const Error& e);
/// What `render`'s flags say of drawing (--skeleton, the look, --lod), frames and --thumbnail alike.
RenderSettings renderSettings(const RenderArgs& args);

/// Loads a model (and extra clip files) for rendering/posing. `gpu` may be null (CPU only).
/// `upload.lod` off: no levels of detail are built (`--lod off`). `retarget`: --retarget
/// (auto, off or a map file) for the clip files' clips; `retarget_ik`: --retarget-ik on.
Result<std::shared_ptr<const ModelResources>> loadResources(const std::string& path,
                                                             const std::vector<std::string>& clip_files,
                                                             gpu::Gpu* gpu, std::vector<std::string>* warnings,
                                                             const ImportOptions& options = {},
                                                             const UploadOptions& upload = {},
                                                             const std::string& retarget = "off",
                                                             bool retarget_ik = false);
/// One --morph NAME=WEIGHT: a morph channel of the model and its weight.
struct MorphOverride {
  std::size_t channel = 0;
  float weight = 0.0f;
};
/// Parses --morph values against the model's channels; an unknown name or a
/// value that is not a finite number is an error naming the flag.
Result<std::vector<MorphOverride>> parseMorphOverrides(const ModelResources& model, const std::vector<std::string>& specs);
/// Sets the overrides on every MorphWeights of the world.
void applyMorphOverrides(World& world, const std::vector<MorphOverride>& overrides);

/// Picks a clip by name ("" = the first clip, none = null); error if the name is unknown.
Result<std::shared_ptr<const AnimationClip>> pickClip(const ModelResources& model, const std::string& name);

}  // namespace ossa::app
