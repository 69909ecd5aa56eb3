#include "view_hud.hpp"

#include "anim_args.hpp"
#include "ossa/anim/anim_graph_system.hpp"
#include "view_reload.hpp"

#include <imgui.h>

#include <cfloat>
#include <cstdio>


namespace ossa::app {

namespace {

void drawHelp(ViewState& s) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.5f), ImGuiCond_Appearing,
                          ImVec2(0.5f, 0.5f));
  if (!ImGui::Begin("Keys", &s.show_help, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    return;
  }
  if (ImGui::BeginTable("bindings", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    for (const KeyBinding& b : keyBindings()) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted(b.keys);
      ImGui::TableSetColumnIndex(1);
      ImGui::TextUnformatted(b.action);
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("Keys are named by their US position (W is Z on AZERTY).");
  ImGui::End();
}

/// The last failed re-import, the materials and the import warnings (each once, with its count).
void drawImportLists(const ViewState& s) {
  if (!s.reload_error.empty()) {
    ImGui::Separator();
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f), "%s (the last good scene stays)", s.reload_error.c_str());
    ImGui::PopTextWrapPos();
  }
  char label[64];  // no allocation per frame
  if (!s.materials.empty()) {
    ImGui::Separator();
    std::snprintf(label, sizeof label, "Materials (%zu)###materials", s.materials.size());
    if (ImGui::CollapsingHeader(label))
      for (const std::string& m : s.materials) ImGui::BulletText("%s", m.c_str());
  }
  if (s.warnings.empty()) return;
  ImGui::Separator();
  std::snprintf(label, sizeof label, "Import warnings (%zu)###warnings", s.warnings.size());
  if (ImGui::CollapsingHeader(label)) {
    ImGui::PushTextWrapPos(0.0f);
    for (const auto& [w, n] : s.warning_groups) ImGui::BulletText("%dx  %s", n, w.c_str());
    ImGui::PopTextWrapPos();
  }
}

/// One slider per morph target of the first model, showing the first
/// character's weight (clip-driven until dragged); dragging overrides it on
/// every character of that model while the joints keep playing. "clip" gives
/// the weight back to the clip.
/// The animation graph (--graph) of the first character: its state and a slider per
/// parameter, which every character's graph follows.
void drawGraph(ViewState& s) {
  if (s.characters.empty()) return;
  const AnimGraphInstance* first = s.world.try_get<AnimGraphInstance>(s.characters.front().root);
  if (!first || !first->graph) return;
  ImGui::Separator();
  if (!ImGui::CollapsingHeader("Animation graph", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const std::string state(currentStateName(*first)), target(targetStateName(*first));
  if (target.empty()) ImGui::Text("state '%s'", state.c_str());
  else ImGui::Text("state '%s' -> '%s' (%.0f%%)", state.c_str(), target.c_str(), 100.0f * transitionProgress(*first));
  const auto& params = first->graph->parameters;
  for (std::size_t i = 0; i < params.size() && i < first->parameters.size(); ++i) {
    float v = first->parameters[i];
    ImGui::SetNextItemWidth(-90.0f);
    if (!ImGui::SliderFloat(params[i].name.c_str(), &v, params[i].min, params[i].max, "%.2f")) continue;
    for (const ViewCharacter& c : s.characters)
      if (auto* inst = s.world.try_get<AnimGraphInstance>(c.root)) setParameter(*inst, params[i].name, v);
  }
}

void drawMorphs(ViewState& s) {
  if (s.models.empty() || s.models[0]->morph_channels.empty() || s.characters.empty()) return;
  MorphWeights* first = s.world.try_get<MorphWeights>(s.characters.front().root);
  if (!first) return;
  ImGui::Separator();
  if (!ImGui::CollapsingHeader("Morph targets", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const auto& channels = s.models[0]->morph_channels;
  for (std::size_t i = 0; i < channels.size() && i < first->weights.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    float w = first->weights[i];
    ImGui::SetNextItemWidth(-90.0f);
    const bool dragged = ImGui::SliderFloat(channels[i].name.c_str(), &w, -1.0f, 2.0f, "%.2f");
    ImGui::SameLine();
    const bool release = first->overridden[i] && ImGui::SmallButton("clip");
    for (const ViewCharacter& c : s.characters) {
      MorphWeights* mw = c.model == 0 ? s.world.try_get<MorphWeights>(c.root) : nullptr;
      if (mw && dragged) mw->set(i, w);
      if (mw && release) mw->clear(i);
    }
    ImGui::PopID();
  }
}

/// Culling and levels of detail of the last frame: characters drawn per level.
void drawCrowd(ViewState& s) {
  const CrowdStats& c = s.crowd;
  bool lod = s.settings.lod;
  if (ImGui::Checkbox("LOD", &lod)) s.settings.lod = lod;
  ImGui::SameLine();
  ImGui::Text("culled %u, shadow only %u", c.culled, c.shadow_only);
  char line[128];
  int n = std::snprintf(line, sizeof line, "per level:");
  for (std::size_t k = 0; k < c.per_level.size() && n > 0 && n < int(sizeof line); ++k)
    n += std::snprintf(line + n, sizeof line - std::size_t(n), " L%zu %u", k, c.per_level[k]);
  ImGui::TextUnformatted(line);
}

/// The model summary: names, counts, frame time, culling.
void drawSummary(ViewState& s) {
  std::size_t vertices = 0, joints = 0;
  for (const ViewCharacter& c : s.characters) {
    const ModelResources& m = *s.models[c.model];
    for (const auto& part : m.parts) vertices += part.mesh ? part.mesh->positions.size() : 0;
    joints += m.skeleton ? m.skeleton->size() : 0;
  }
  const std::string& name = s.model_names.empty() ? std::string() : s.model_names.front();
  if (s.model_names.size() > 1)
    ImGui::Text("%s (+%zu more)", name.c_str(), s.model_names.size() - 1);
  else
    ImGui::TextUnformatted(name.c_str());
  ImGui::Text("%zu character%s: %zu joints, %zu vertices", s.characters.size(), s.characters.size() == 1 ? "" : "s",
              joints, vertices);
  ImGui::Text("frame %.2f ms (%.0f fps)", s.frame_ms, s.frame_ms > 0.0f ? 1000.0f / s.frame_ms : 0.0f);
  ImGui::Text("MSAA %dx%s", s.msaa, s.msaa_is_cpu_default ? " (CPU device default)" : "");
  drawCrowd(s);
}

/// The look: environment (its light and as background), tone mapping, exposure.
void drawLook(ViewState& s) {
  ImGui::Text("environment: %s", s.environment.c_str());
  ImGui::SameLine();
  bool light = s.settings.environment_intensity > 0.0f;
  if (ImGui::Checkbox("light (E)", &light)) s.settings.environment_intensity = light ? 1.0f : 0.0f;
  char label[64];  // no std::string: the HUD allocates nothing per frame (ViewerAlloc.*)
  std::snprintf(label, sizeof label, "tone mapping: %s (M)", tonemapName(s.settings.tonemap));
  if (ImGui::Button(label)) cycleTonemap(s);
  ImGui::SameLine();
  bool background = s.settings.environment_background;
  if (ImGui::Checkbox("sky (V)", &background)) s.settings.environment_background = background;
  float ev = s.settings.exposure;
  if (ImGui::SliderFloat("exposure", &ev, -8.0f, 8.0f, "%+.1f EV  ([ ])")) s.settings.exposure = ev;
}

/// Play, loop, skeleton, follow, the ground's tilt, the skinning method and the speed.
void drawPlayback(ViewState& s) {
  if (ImGui::Button(s.playing ? "Pause" : "Play", ImVec2(60.0f, 0.0f))) setPlaying(s, !s.playing);
  ImGui::SameLine();
  bool loop = s.loop;
  if (ImGui::Checkbox("loop", &loop)) setLoop(s, loop);
  ImGui::SameLine();
  bool skeleton = s.settings.draw_skeleton;
  if (ImGui::Checkbox("skeleton", &skeleton)) s.settings.draw_skeleton = skeleton;
  ImGui::SameLine();
  bool follow = s.follow;
  if (ImGui::Checkbox("follow (C)", &follow)) setFollow(s, follow);
  float tilt = s.ground_tilt;
  ImGui::SetNextItemWidth(120.0f);
  if (ImGui::SliderFloat("ground tilt (T)", &tilt, -30.0f, 30.0f, "%.0f deg")) tiltGround(s, tilt);
  ImGui::Text("ground: %s", s.ground_where.c_str());
  bool dq = s.skinning == SkinningMethod::dual_quaternion;
  if (ImGui::Checkbox("dual-quaternion skinning (D)", &dq))  // unchecked: linear
    setSkinning(s, dq ? SkinningMethod::dual_quaternion : SkinningMethod::linear);
  float speed = s.speed;
  ImGui::SetNextItemWidth(-40.0f);
  if (ImGui::SliderFloat("speed", &speed, -2.0f, 4.0f, "%.2fx")) setSpeed(s, speed);
}

/// The timeline (or, with a graph, what the graph plays) and the clip list.
void drawClips(ViewState& s) {
  auto clip = currentClip(s);
  if (!clip) {
    ImGui::TextDisabled("no clips: rest pose");
    return;
  }
  const Entity first = s.characters.empty() ? Entity{} : s.characters.front().root;
  const AnimationPlayer* driven = s.world.try_get<AnimGraphInstance>(first) ? s.world.try_get<AnimationPlayer>(first) : nullptr;
  if (driven && driven->clip) {  // the graph sets the clips and times: no timeline to drag
    ImGui::Text("graph plays '%s'  %.3f / %.3f s", driven->clip->name().c_str(), driven->time, driven->clip->end());
  } else {
    float t = currentTime(s);
    ImGui::SetNextItemWidth(-40.0f);
    if (ImGui::SliderFloat("time", &t, clip->start(), clip->end(), "%.3f s")) setTime(s, t);
    ImGui::Text("clip '%s'  %.3f / %.3f s", clip->name().c_str(), currentTime(s), clip->end());
  }
  ImGui::Separator();
  ImGui::TextUnformatted("Clips");
  const auto& clips = s.models[0]->clips;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    char label[160];
    std::snprintf(label, sizeof label, "%zu  %s  (%.2f s)", i + 1, clips[i]->name().c_str(), clips[i]->duration());
    if (ImGui::Selectable(label, int(i) == s.clip) && int(i) != s.clip) selectClip(s, int(i));
  }
}

}  // namespace

void drawHud(ViewState& s) {
  ImGui::SetNextWindowPos(ImVec2(kHudX, kHudY), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(ImVec2(kHudWidth, 0.0f), ImVec2(kHudWidth, FLT_MAX));
  if (ImGui::Begin("Ossa", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove)) {
    drawSummary(s);
    ImGui::Separator();
    drawPlayback(s);
    drawLook(s);
    drawClips(s);
    drawGraph(s);
    drawMorphs(s);
    drawImportLists(s);
    ImGui::Separator();
    ImGui::TextDisabled("H or ? for the keys");
  }
  ImGui::End();
  if (s.show_help) drawHelp(s);
}

}  // namespace ossa::app
