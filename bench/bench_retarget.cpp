// Retargeting cost (docs/performance.md, "Retargeting"): Soldier_act.glb's run
// (Mixamo, 65 joints) baked onto the sample character (14 joints) at bind time,
// then played like any clip.
//
//   BM_RetargetBake/run_on_sample        mapJoints + reference poses (bind, T-posed) + retargetClip
//   BM_RetargetBake/run_on_soldier       the same onto Soldier itself (every Mixamo bone mapped)
//   BM_Play/soldier_run                  per frame: SamplingJob + LocalToModelJob, the clip as imported
//   BM_Play/soldier_run_retargeted_self  the same for the run baked onto Soldier itself (same joints)
//   BM_Play/sample_run_retargeted        the run baked onto the sample, on the sample
//
// Counter ns_per_joint: CPU time per skeleton node per frame (BM_Play).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ossa/anim/clip.hpp"
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/retarget.hpp"
#include "ossa/anim/sampling_job.hpp"
#include "ossa/anim/tpose.hpp"
#include "ossa/assets/importer.hpp"
#include "ossa/collada/collada_importer.hpp"
#include "ossa/gltf/gltf_importer.hpp"

namespace ossa {
namespace {

struct Data {
  ModelAsset soldier, sample;
  anim::JointMapSpec sample_map;  ///< assets/character.retarget.json's humanoid section
  const ClipData* run = nullptr;
  bool ok = false;
};

const Data& data() {
  static const Data d = [] {
    Data out;
    ImporterRegistry reg;
    reg.add(makeColladaImporter());
    reg.add(makeGltfImporter());
    auto soldier = reg.import(std::filesystem::path(OSSA_SOURCE_DIR) / "../shared/humanoids/Soldier_act.glb");
    auto sample = reg.import(std::filesystem::path(OSSA_SOURCE_DIR) / "assets/character.dae");
    if (!soldier || !sample) return out;
    out.soldier = std::move(*soldier);
    out.sample = std::move(*sample);
    std::ifstream in(std::filesystem::path(OSSA_SOURCE_DIR) / "assets/character.retarget.json");
    const auto j = nlohmann::json::parse(in, nullptr, false);
    auto& bones = out.sample_map.humanoids.emplace_back();
    for (const auto& [bone, joint] : j["humanoid"].items()) bones.push_back({bone, joint.get<std::string>(), ""});
    for (const ClipData& c : out.soldier.clips)
      if (c.name == "run") out.run = &c;
    out.ok = out.run != nullptr;
    return out;
  }();
  return d;
}

/// The whole bake of the program's --retarget: map, bind poses, T-posed references, retargetClip.
Result<ClipData> bake(const ModelAsset& from, const ModelAsset& to, const anim::JointMapSpec& spec, const ClipData& clip) {
  auto map = anim::mapJoints(from.skeleton, to.skeleton, spec);
  if (!map) return map.error();
  const auto ref_s = anim::tposeReference(from.skeleton, anim::referencePose(from.skeleton, anim::skinsOf(from.meshes)),
                                          map->source_bone);
  const auto ref_t = anim::tposeReference(to.skeleton, anim::referencePose(to.skeleton, anim::skinsOf(to.meshes)), map->bone);
  return anim::retargetClip(clip, {&from.skeleton, ref_s}, {&to.skeleton, ref_t}, *map);
}

void BM_RetargetBake(benchmark::State& state, bool onto_sample) {
  const Data& d = data();
  if (!d.ok) return state.SkipWithError("Soldier_act.glb or the sample is missing");
  const ModelAsset& to = onto_sample ? d.sample : d.soldier;
  for (auto _ : state) {
    auto r = bake(d.soldier, to, onto_sample ? d.sample_map : anim::JointMapSpec{}, *d.run);
    if (!r) return state.SkipWithError(r.error().str().c_str());
    benchmark::DoNotOptimize(r->tracks.data());
  }
  state.SetLabel(std::to_string(d.run->tracks.size()) + " source tracks");
}

/// One character playing `clip` on `model`, a frame at a new time each iteration.
void play(benchmark::State& state, const SkeletonData& s, const ClipData& clip) {
  auto bound = AnimationClip::bind(clip, s);
  if (!bound) return state.SkipWithError(bound.error().str().c_str());
  std::vector<Trs> local(s.size());
  std::vector<mat4> model(s.size());
  float t = bound->start();
  for (auto _ : state) {
    t += 1.0f / 60.0f;
    if (t > bound->end()) t = bound->start();
    anim::SamplingJob{&*bound, t, s.rest, local}.run();
    anim::LocalToModelJob{s.parents, local, s.rest_matrix, bound->animated(), mat4(1.0f), model}.run();
    benchmark::DoNotOptimize(model.data());
  }
  state.counters["ns_per_joint"] =
      benchmark::Counter(double(s.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(std::to_string(s.size()) + " nodes, " + (bound->keyGrid() ? "key grid" : "channels"));
}

void BM_Play(benchmark::State& state, int which) {
  const Data& d = data();
  if (!d.ok) return state.SkipWithError("Soldier_act.glb or the sample is missing");
  if (which == 0) return play(state, d.soldier.skeleton, *d.run);
  auto r = which == 1 ? bake(d.soldier, d.soldier, {}, *d.run) : bake(d.soldier, d.sample, d.sample_map, *d.run);
  if (!r) return state.SkipWithError(r.error().str().c_str());
  play(state, which == 1 ? d.soldier.skeleton : d.sample.skeleton, *r);
}

BENCHMARK_CAPTURE(BM_RetargetBake, run_on_sample, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_RetargetBake, run_on_soldier, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Play, soldier_run, 0);
BENCHMARK_CAPTURE(BM_Play, soldier_run_retargeted_self, 1);
BENCHMARK_CAPTURE(BM_Play, sample_run_retargeted, 2);

}  // namespace
}  // namespace ossa

BENCHMARK_MAIN();
