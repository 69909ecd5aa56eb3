// Animation runtime throughput, the ozz-animation comparison workload:
// 1000 characters, a skeleton of J joints, a 2 s clip with 61 rotation keys per
// joint (random unit axis, angle up to 0.5 rad, fixed seed), constant
// translation and scale (one key each); every character at its own time.
//
//   BM_SampleCompose/J/C     per frame: SamplingJob + LocalToModelJob per character (one thread)
//   BM_SampleCompose_MT/J/C  the same frame split over 2 threads (each keeps its half of the
//                            characters); a block of single-thread frames on the same data
//                            first, so `speedup` (wall clock) and `speedup_cpu` (thread CPU
//                            time: one thread / the slower half) compare them in one run
//   BM_Crossfade/J/C         two clips sampled, BlendJob, LocalToModelJob
//   BM_Palette/J/C           PaletteJob (model x inverse bind x bind shape)
//
// Real clips: the same crowd with translation, rotation and scale all keyed on
// every joint (translations within 0.02 of the rest, scales within 0.05 of 1).
//
//   BM_SampleCompose_Keyed/J/C            sample + local->model, every track at 30 keys/s on one grid
//                                         (61 keys over 2 s), the clip as bind() stores it by default
//   BM_SampleCompose_Keyed_OffGrid/J/C    the same, each track with its own key count (20..80) and
//                                         its own key times (no shared grid)
//   BM_SampleCompose_Keyed_Quantized/J/C  the grid clip bound with BindOptions::quantize
//   BM_Crossfade_Keyed/J/C, BM_Crossfade_Keyed_Quantized/J/C   two keyed clips, blend, local->model
//   BM_SampleCompose_Imported/FILE/C      an imported character's skeleton and its clip that moves
//                                         most (astroBoy_walk.dae, Fox.glb, Soldier_act.glb)
//   BM_SampleCompose_Keyed_MT/J/C         the grid clip on one and on two threads in interleaved
//                                         blocks, wall clock, hand-over and waiting included
//   BM_Graph_BlendSpace1D_3Clips/J/C      an animation graph's 1-D blend space of three keyed clips
//                                         (graph update, two clips sampled and blended, local->model)
//                                         interleaved with the single keyed clip: counter ratio
//   BM_Ik/J/C                             two-bone IK on two legs and a 3-joint look-at on the posed
//                                         keyed crowd, against its sample + local->model
//   BM_Layers4/C/G                        4 layers (2 override, 1 masked, 1 additive), 64 joints, keyed
//                                         off the grid (G = 1) or on it (0), against the base clip's
//                                         sample + local->model
//   BM_Layers4_MT/C                       the layer workload on one and on two threads, as _Keyed_MT
//
// Each keyed benchmark runs, every iteration, one frame with today's jobs and
// one with the frozen baseline (bench/baseline_anim.hpp: the jobs before the
// keyed-clip work) on the same crowd, timing each with the thread's CPU clock: counters
// ns_per_joint (today's), ns_per_joint_baseline and speedup (baseline / today's,
// the figure of docs/performance.md), and bytes_per_key (key data / keys of the
// source clip) for both. The reported Time is today's frame (manual time).
//
// Counter ns_per_joint: CPU time (real time for _MT) per joint per frame.
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "ossa/anim/anim_graph_system.hpp"
#include "ossa/anim/blend_job.hpp"
#include "ossa/anim/clip.hpp"
#include "ossa/anim/ik.hpp"
#include "ossa/anim/layers.hpp"
#include "ossa/anim/local_to_model_job.hpp"
#include "ossa/anim/palette_job.hpp"
#include "ossa/anim/sampling_job.hpp"
#include "ossa/assets/importer.hpp"
#include "ossa/collada/collada_importer.hpp"
#include "ossa/gltf/gltf_importer.hpp"
#include "baseline_anim.hpp"

namespace {

using namespace ossa;

constexpr float kClipSeconds = 2.0f;
constexpr int kRotationKeys = 61;
constexpr float kFrameDt = 1.0f / 60.0f;

SkeletonData makeSkeleton(int joints) {
  SkeletonData s;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> off(-0.2f, 0.2f);
  for (int i = 0; i < joints; ++i) {
    s.names.push_back("joint" + std::to_string(i));
    // A bushy tree like a humanoid with fingers: spine chain, then branches.
    s.parents.push_back(i == 0 ? -1 : (i < 4 ? i - 1 : (i % 3 == 0 ? i / 3 : i - 1)));
    Trs t;
    t.translation = vec3(off(rng), 0.1f + std::abs(off(rng)), off(rng));
    s.rest.push_back(t);
    s.rest_matrix.push_back(toMatrix(t));
    s.is_joint.push_back(true);
  }
  return s;
}

quat randomRotation(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> a(0.0f, 0.5f);
  vec3 axis(n(rng), n(rng), n(rng));
  axis = glm::normalize(axis);
  return glm::angleAxis(a(rng), axis);
}

ClipData makeClip(const SkeletonData& s, unsigned seed) {
  ClipData c;
  c.name = "bench" + std::to_string(seed);
  c.start = 0.0f;
  c.end = kClipSeconds;
  std::mt19937 rng(seed);
  for (std::size_t j = 0; j < s.size(); ++j) {
    JointTrack t;
    t.name = s.names[j];
    t.translation.times = {0.0f};
    t.translation.values = {s.rest[j].translation};
    t.scale.times = {0.0f};
    t.scale.values = {vec3(1.0f)};
    quat prev(1, 0, 0, 0);
    for (int k = 0; k < kRotationKeys; ++k) {
      t.rotation.times.push_back(kClipSeconds * float(k) / float(kRotationKeys - 1));
      quat q = randomRotation(rng);
      if (glm::dot(q, prev) < 0.0f) q = -q;  // consecutive keys on the same hemisphere
      t.rotation.values.push_back(q);
      prev = q;
    }
    c.tracks.push_back(std::move(t));
  }
  return c;
}

constexpr float kKeysPerSecond = 30.0f;

/// Key times over the clip: `keys` on the shared 30 keys/s grid, or (off the grid) a count of
/// their own (20..80) at times of their own, the first at 0 and the last at the end.
std::vector<float> keyTimes(std::mt19937& rng, bool off_grid) {
  const int grid = int(kClipSeconds * kKeysPerSecond) + 1;
  const int keys = off_grid ? std::uniform_int_distribution<int>(20, 80)(rng) : grid;
  std::vector<float> t(static_cast<std::size_t>(keys));
  for (int k = 0; k < keys; ++k) t[std::size_t(k)] = kClipSeconds * float(k) / float(keys - 1);
  if (off_grid) {
    std::uniform_real_distribution<float> jitter(-0.45f, 0.45f);
    for (int k = 1; k + 1 < keys; ++k) t[std::size_t(k)] += jitter(rng) * kClipSeconds / float(keys - 1);
  }
  return t;
}

/// The keyed clip: T, R and S keyed on every joint, at 30 keys/s on one grid, or (off_grid)
/// each track with its own key count and times.
ClipData makeKeyedClip(const SkeletonData& s, unsigned seed, bool off_grid = false) {
  ClipData c;
  c.name = "keyed" + std::to_string(seed);
  c.start = 0.0f;
  c.end = kClipSeconds;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> offset(-0.02f, 0.02f), scale(0.95f, 1.05f);
  for (std::size_t j = 0; j < s.size(); ++j) {
    JointTrack t;
    t.name = s.names[j];
    t.translation.times = keyTimes(rng, off_grid);
    for (std::size_t k = 0; k < t.translation.times.size(); ++k)
      t.translation.values.push_back(s.rest[j].translation + vec3(offset(rng), offset(rng), offset(rng)));
    t.rotation.times = keyTimes(rng, off_grid);
    quat prev(1, 0, 0, 0);
    for (std::size_t k = 0; k < t.rotation.times.size(); ++k) {
      quat q = randomRotation(rng);
      if (glm::dot(q, prev) < 0.0f) q = -q;
      t.rotation.values.push_back(q);
      prev = q;
    }
    t.scale.times = keyTimes(rng, off_grid);
    for (std::size_t k = 0; k < t.scale.times.size(); ++k) t.scale.values.push_back(vec3(scale(rng), scale(rng), scale(rng)));
    c.tracks.push_back(std::move(t));
  }
  return c;
}

enum class Workload { rotation_only, keyed, keyed_quantized, keyed_off_grid };

ClipData makeWorkloadClip(Workload w, const SkeletonData& s, unsigned seed) {
  if (w == Workload::rotation_only) return makeClip(s, seed);
  return makeKeyedClip(s, seed, w == Workload::keyed_off_grid);
}

AnimationClip bindWorkload(Workload w, const ClipData& c, const SkeletonData& s) {
  BindOptions o;
  o.quantize = w == Workload::keyed_quantized;
  return *AnimationClip::bind(c, s, o);
}

/// The characters of one benchmark: per character a local pose and model matrices.
struct Crowd {
  SkeletonData skeleton;
  ClipData data_a, data_b;
  AnimationClip clip_a, clip_b;
  baseline::Clip base_a, base_b;
  SkinData skin;
  std::vector<Trs> local, blend;  // characters x joints
  std::vector<mat4> model, palette;
  std::vector<float> time;        // per character
  std::vector<float> time_b;      // per character, clip b of the keyed crossfades
  int joints = 0, characters = 0;
  float duration = kClipSeconds;  // of clip a (and b): the times wrap over it

  Crowd(int j, int c, Workload w = Workload::rotation_only)
      : Crowd(makeSkeleton(j), w, c) {}
  Crowd(SkeletonData s, Workload w, int c)
      : Crowd(s, makeWorkloadClip(w, s, 11), makeWorkloadClip(w, s, 23), w == Workload::keyed_quantized, c) {}
  /// A crowd of `c` characters of skeleton `s` playing `a` (and `b` in crossfades).
  Crowd(SkeletonData s, ClipData a, ClipData b, bool quantize, int c)
      : skeleton(std::move(s)),
        data_a(std::move(a)),
        data_b(std::move(b)),
        clip_a(bindWorkload(quantize ? Workload::keyed_quantized : Workload::keyed, data_a, skeleton)),
        clip_b(bindWorkload(quantize ? Workload::keyed_quantized : Workload::keyed, data_b, skeleton)),
        base_a(baseline::bind(data_a, skeleton)),
        base_b(baseline::bind(data_b, skeleton)),
        joints(int(skeleton.size())), characters(c),
        duration(std::max(data_a.end - data_a.start, 1e-3f)) {
    const int j = joints;
    const std::size_t n = std::size_t(j) * std::size_t(c);
    local.resize(n);
    blend.resize(n);
    model.resize(n);
    palette.resize(n);
    time.resize(std::size_t(c));
    for (int i = 0; i < c; ++i) time[std::size_t(i)] = data_a.start + std::fmod(float(i) * 0.7371f, duration);
    time_b = timesB();
    std::mt19937 rng(3);
    for (int i = 0; i < j; ++i) {
      skin.joints.push_back(i);
      Trs t;
      t.translation = -vec3(0.1f * float(i % 5), 0.05f * float(i), 0.0f);
      t.rotation = randomRotation(rng);
      skin.inverse_bind.push_back(toMatrix(t));
    }
  }

  std::span<Trs> localOf(int c) { return {local.data() + std::size_t(c) * std::size_t(joints), std::size_t(joints)}; }
  std::span<Trs> blendOf(int c) { return {blend.data() + std::size_t(c) * std::size_t(joints), std::size_t(joints)}; }
  std::span<mat4> modelOf(int c) { return {model.data() + std::size_t(c) * std::size_t(joints), std::size_t(joints)}; }
  std::span<mat4> paletteOf(int c) {
    return {palette.data() + std::size_t(c) * std::size_t(joints), std::size_t(joints)};
  }

  void advance() {
    for (std::vector<float>* v : {&time, &time_b})
      for (float& t : *v) {
        t += kFrameDt;
        if (t >= data_a.start + duration) t -= duration;
      }
  }

  /// Sample + local->model for characters [first, last).
  void sampleCompose(int first, int last) {
    for (int c = first; c < last; ++c) {
      anim::SamplingJob{&clip_a, time[std::size_t(c)], skeleton.rest, localOf(c)}.run();
      anim::LocalToModelJob ltm;
      ltm.parents = skeleton.parents;
      ltm.local = localOf(c);
      ltm.rest_matrix = skeleton.rest_matrix;
      ltm.animated = clip_a.animated();
      ltm.output = modelOf(c);
      ltm.run();
    }
  }

  /// The same with the frozen baseline jobs.
  void sampleComposeBaseline(int first, int last) {
    for (int c = first; c < last; ++c) {
      baseline::sample(base_a, time[std::size_t(c)], skeleton.rest, localOf(c));
      baseline::localToModel(skeleton.parents, localOf(c), skeleton.rest_matrix, base_a.animated, mat4(1.0f),
                             modelOf(c));
    }
  }

  /// Crossfade of clip a at time[] and clip b at time_b[], today's jobs.
  void crossfade(const std::vector<float>& time_b) {
    for (int c = 0; c < characters; ++c) {
      const float w = float(c % 100) / 100.0f;  // fades in progress at every stage
      anim::SamplingJob{&clip_a, time[std::size_t(c)], skeleton.rest, localOf(c)}.run();
      anim::SamplingJob{&clip_b, time_b[std::size_t(c)], skeleton.rest, blendOf(c)}.run();
      anim::BlendJob{localOf(c), blendOf(c), w, localOf(c)}.run();
      anim::LocalToModelJob ltm;
      ltm.parents = skeleton.parents;
      ltm.local = localOf(c);
      ltm.rest_matrix = skeleton.rest_matrix;
      ltm.output = modelOf(c);
      ltm.run();
    }
  }

  /// The same with the frozen baseline jobs.
  void crossfadeBaseline(const std::vector<float>& time_b) {
    for (int c = 0; c < characters; ++c) {
      const float w = float(c % 100) / 100.0f;
      baseline::sample(base_a, time[std::size_t(c)], skeleton.rest, localOf(c));
      baseline::sample(base_b, time_b[std::size_t(c)], skeleton.rest, blendOf(c));
      baseline::blend(localOf(c), blendOf(c), w, localOf(c));
      baseline::localToModel(skeleton.parents, localOf(c), skeleton.rest_matrix, {}, mat4(1.0f), modelOf(c));
    }
  }

  /// Clip b's per-character times: clip a's shifted by 0.31 s.
  std::vector<float> timesB() const {
    std::vector<float> t(time.size());
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = data_a.start + std::fmod(time[i] - data_a.start + 0.31f, duration);
    return t;
  }
};

/// ns per joint from a rate counter: value N * 1e-9, rate + invert = seconds / (N * 1e-9).
benchmark::Counter nsPerJoint(const benchmark::State& state, int joints, int characters) {
  return benchmark::Counter(double(state.iterations()) * joints * characters * 1e-9,
                            benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_SampleCompose(benchmark::State& state) {
  const int joints = int(state.range(0)), characters = int(state.range(1));
  Crowd crowd(joints, characters);
  for (auto _ : state) {
    crowd.advance();
    crowd.sampleCompose(0, characters);
    benchmark::DoNotOptimize(crowd.model.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_joint"] = nsPerJoint(state, joints, characters);
}
BENCHMARK(BM_SampleCompose)->Args({16, 1000})->Args({64, 1000})->Args({128, 1000})->Unit(benchmark::kMicrosecond);

/// CPU time of the calling thread in nanoseconds.
double threadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e9 + double(ts.tv_nsec);
}

/// Waits until `flag` differs from `old`: spins briefly (a frame's hand-over is
/// microseconds), then sleeps on the futex (C++20 atomic wait).
void awaitChange(const std::atomic<std::uint32_t>& flag, std::uint32_t old) {
  for (int i = 0; i < 20000; ++i) {
    if (flag.load(std::memory_order_acquire) != old) return;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  while (flag.load(std::memory_order_acquire) == old) flag.wait(old, std::memory_order_acquire);
}

/// One persistent helper thread that runs a task once per frame, as a frame
/// loop's worker would.
class Helper {
 public:
  explicit Helper(std::function<void()> task) : task_(std::move(task)), thread_([this] { loop(); }) {}
  ~Helper() {
    stop_.store(true);
    go_.fetch_add(1, std::memory_order_release);
    go_.notify_one();
    thread_.join();
  }
  /// Starts the helper's task, runs `mine` here, waits for both.
  template <class F>
  void run(F&& mine) {
    const std::uint32_t frame = go_.fetch_add(1, std::memory_order_release) + 1;
    go_.notify_one();
    mine();
    while (done_.load(std::memory_order_acquire) != frame) awaitChange(done_, done_.load(std::memory_order_acquire));
  }

 private:
  void loop() {
    std::uint32_t seen = 0;
    for (;;) {
      awaitChange(go_, seen);
      seen = go_.load(std::memory_order_acquire);
      if (stop_.load()) return;
      task_();
      done_.store(seen, std::memory_order_release);
      done_.notify_one();
    }
  }
  std::function<void()> task_;
  std::atomic<std::uint32_t> go_{0}, done_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

void BM_SampleCompose_MT(benchmark::State& state) {
  const int joints = int(state.range(0)), characters = int(state.range(1));
  Crowd crowd(joints, characters);
  const int half = characters / 2;
  using clock = std::chrono::steady_clock;
  // The single-thread baseline, on the same data in the same run: a block of
  // frames before the two-thread loop. (Alternating one-thread and two-thread
  // frames would make the helper fetch its half from the other core's cache
  // every frame, which a real frame loop, where each thread keeps its
  // characters, never does.)
  constexpr int kBaselineFrames = 400;
  for (int f = 0; f < kBaselineFrames / 4; ++f) crowd.sampleCompose(0, characters);  // warm-up
  double st_ns = 0, st_cpu = 0;
  for (int f = 0; f < kBaselineFrames; ++f) {
    crowd.advance();
    const auto t0 = clock::now();
    const double c0 = threadCpuNs();
    crowd.sampleCompose(0, characters);
    st_cpu += threadCpuNs() - c0;
    st_ns += std::chrono::duration<double, std::nano>(clock::now() - t0).count();
    benchmark::DoNotOptimize(crowd.model.data());
  }
  st_ns /= kBaselineFrames;
  st_cpu /= kBaselineFrames;

  double helper_cpu = 0;  // the helper's CPU time for its half, written before it arrives at done_
  Helper helper([&] {
    const double c0 = threadCpuNs();
    crowd.sampleCompose(half, characters);
    helper_cpu = threadCpuNs() - c0;
  });
  double mt_ns = 0, mt_cpu = 0;
  for (auto _ : state) {
    crowd.advance();
    const auto t1 = clock::now();
    double main_cpu = 0;
    helper.run([&] {
      const double m0 = threadCpuNs();
      crowd.sampleCompose(0, half);
      main_cpu = threadCpuNs() - m0;
    });
    mt_ns += std::chrono::duration<double, std::nano>(clock::now() - t1).count();
    mt_cpu += std::max(main_cpu, helper_cpu);  // the frame's critical path on two free cores
    benchmark::DoNotOptimize(crowd.model.data());
    benchmark::ClobberMemory();
  }
  const double frames = double(state.iterations());
  mt_ns /= frames;
  mt_cpu /= frames;
  const double per = double(joints) * characters;
  state.counters["ns_per_joint_1t"] = st_ns / per;
  state.counters["ns_per_joint_2t"] = mt_ns / per;
  // Wall-clock speed-up: what this machine gave (needs two idle cores to mean anything).
  state.counters["speedup"] = mt_ns > 0 ? st_ns / mt_ns : 0.0;
  // CPU-time speed-up: one thread's CPU time over the slower half's, i.e. the speed-up
  // on two otherwise idle cores, independent of how busy the machine is.
  state.counters["speedup_cpu"] = mt_cpu > 0 ? st_cpu / mt_cpu : 0.0;
}
BENCHMARK(BM_SampleCompose_MT)->Args({64, 1000})->Unit(benchmark::kMicrosecond)->UseRealTime();

/// The keyed crowd on one and on two threads, in interleaved blocks of kBlock frames (each
/// thread keeps its half of the characters within a block, as a frame loop does), wall
/// clock: the two-thread frames include handing the work over and waiting for the helper.
/// Counters ns_per_joint_1t, ns_per_joint_2t and speedup (1t / 2t); the reported time is
/// block of two-thread frames (the counters are per frame).
void BM_SampleCompose_Keyed_MT(benchmark::State& state) {
  const int joints = int(state.range(0)), characters = int(state.range(1));
  Crowd crowd(joints, characters, Workload::keyed);
  const int half = characters / 2;
  constexpr int kBlock = 20;
  using clock = std::chrono::steady_clock;
  Helper helper([&] { crowd.sampleCompose(half, characters); });
  auto block = [&](bool two) {
    const auto t0 = clock::now();
    for (int f = 0; f < kBlock; ++f) {
      crowd.advance();
      if (two) helper.run([&] { crowd.sampleCompose(0, half); });
      else crowd.sampleCompose(0, characters);
      benchmark::DoNotOptimize(crowd.model.data());
      benchmark::ClobberMemory();
    }
    return std::chrono::duration<double, std::nano>(clock::now() - t0).count() / kBlock;
  };
  block(false);  // warm-up of both
  block(true);
  double st_ns = 0, mt_ns = 0;
  for (auto _ : state) {
    st_ns += block(false);
    const double mt = block(true);
    mt_ns += mt;
    state.SetIterationTime(mt * kBlock * 1e-9);  // the block of two-thread frames
  }
  const double frames = double(state.iterations()), per = double(joints) * characters;
  state.counters["ns_per_joint_1t"] = st_ns / frames / per;
  state.counters["ns_per_joint_2t"] = mt_ns / frames / per;
  state.counters["speedup"] = mt_ns > 0 ? st_ns / mt_ns : 0.0;
}
BENCHMARK(BM_SampleCompose_Keyed_MT)->Args({64, 1000})->Unit(benchmark::kMicrosecond)->UseManualTime();

void BM_Crossfade(benchmark::State& state) {
  const int joints = int(state.range(0)), characters = int(state.range(1));
  Crowd crowd(joints, characters);
  const std::vector<float> time_b = crowd.timesB();  // clip b stays at fixed times, as in the rotation-only runs
  for (auto _ : state) {
    crowd.advance();
    crowd.crossfade(time_b);
    benchmark::DoNotOptimize(crowd.model.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_joint"] = nsPerJoint(state, joints, characters);
}
BENCHMARK(BM_Crossfade)->Args({64, 1000})->Unit(benchmark::kMicrosecond);

void BM_Palette(benchmark::State& state) {
  const int joints = int(state.range(0)), characters = int(state.range(1));
  Crowd crowd(joints, characters);
  crowd.sampleCompose(0, characters);
  for (auto _ : state) {
    for (int c = 0; c < characters; ++c) anim::PaletteJob{crowd.modelOf(c), &crowd.skin, crowd.paletteOf(c)}.run();
    benchmark::DoNotOptimize(crowd.palette.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_joint"] = nsPerJoint(state, joints, characters);
}
BENCHMARK(BM_Palette)->Args({64, 1000})->Unit(benchmark::kMicrosecond);

/// Per iteration a frame of `mine` and one of `base` on the same crowd, each timed on the
/// thread's CPU clock (the reported Time is `mine`'s); returns their total nanoseconds.
template <class Mine, class Base>
std::pair<double, double> interleaved(benchmark::State& state, Crowd& crowd, Mine&& mine, Base&& base) {
  for (int f = 0; f < 5; ++f) {  // warm-up of both
    mine();
    base();
  }
  double mine_ns = 0, base_ns = 0;
  for (auto _ : state) {
    crowd.advance();
    const double c0 = threadCpuNs();
    mine();
    benchmark::DoNotOptimize(crowd.model.data());
    benchmark::ClobberMemory();
    const double c1 = threadCpuNs();
    base();
    benchmark::DoNotOptimize(crowd.model.data());
    benchmark::ClobberMemory();
    const double c2 = threadCpuNs();
    mine_ns += c1 - c0;
    base_ns += c2 - c1;
    state.SetIterationTime((c1 - c0) * 1e-9);
  }
  return {mine_ns, base_ns};
}

/// One keyed benchmark: today's jobs (`mine`) against the baseline (`base`), interleaved.
template <class Mine, class Base>
void keyedVersusBaseline(benchmark::State& state, Crowd& crowd, Mine&& mine, Base&& base) {
  const auto [mine_ns, base_ns] = interleaved(state, crowd, mine, base);
  const double per = double(state.iterations()) * crowd.joints * crowd.characters;
  state.counters["ns_per_joint"] = mine_ns / per;
  state.counters["ns_per_joint_baseline"] = base_ns / per;
  state.counters["speedup"] = mine_ns > 0 ? base_ns / mine_ns : 0.0;
  state.counters["bytes_per_key"] = double(crowd.clip_a.keyBytes()) / double(crowd.clip_a.keyCount());
  state.counters["bytes_per_key_baseline"] = double(crowd.base_a.keyBytes()) / double(crowd.base_a.keyCount());
}

void sampleComposeKeyed(benchmark::State& state, Workload w) {
  Crowd crowd(int(state.range(0)), int(state.range(1)), w);
  keyedVersusBaseline(state, crowd, [&] { crowd.sampleCompose(0, crowd.characters); },
                      [&] { crowd.sampleComposeBaseline(0, crowd.characters); });
}
void BM_SampleCompose_Keyed(benchmark::State& state) { sampleComposeKeyed(state, Workload::keyed); }
void BM_SampleCompose_Keyed_Quantized(benchmark::State& state) { sampleComposeKeyed(state, Workload::keyed_quantized); }
void BM_SampleCompose_Keyed_OffGrid(benchmark::State& state) { sampleComposeKeyed(state, Workload::keyed_off_grid); }
BENCHMARK(BM_SampleCompose_Keyed)->Args({64, 1000})->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_SampleCompose_Keyed_OffGrid)->Args({64, 1000})->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_SampleCompose_Keyed_Quantized)->Args({64, 1000})->Unit(benchmark::kMicrosecond)->UseManualTime();

void crossfadeKeyed(benchmark::State& state, Workload w) {
  Crowd crowd(int(state.range(0)), int(state.range(1)), w);
  keyedVersusBaseline(state, crowd, [&] { crowd.crossfade(crowd.time_b); },
                      [&] { crowd.crossfadeBaseline(crowd.time_b); });
}
void BM_Crossfade_Keyed(benchmark::State& state) { crossfadeKeyed(state, Workload::keyed); }
void BM_Crossfade_Keyed_Quantized(benchmark::State& state) { crossfadeKeyed(state, Workload::keyed_quantized); }
BENCHMARK(BM_Crossfade_Keyed)->Args({64, 1000})->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_Crossfade_Keyed_Quantized)->Args({64, 1000})->Unit(benchmark::kMicrosecond)->UseManualTime();

/// The layer workload: per character 4 layers, the base and a second override clip at
/// weights 1 and 0.3..0.7 (full-body clips), a masked override (a full-body clip shown on
/// the subtree of about a fifth of the joints, weight 0.8; only its joints are sampled) and
/// an additive clip of the upper body (it keys the subtree of about a third of the joints,
/// as a lean or breathing clip does; weight 0.6, its reference pose its first key, sampled
/// once as the systems cache it), every track keyed off the grid (as
/// BM_SampleCompose_Keyed_OffGrid), LayerBlendJob, then local->model.
/// The layers' SoA poses are shared by the characters a thread frames, as animateSkeletons
/// shares them; the AoS poses of the `separate` frame are kept per character.
struct LayerCrowd {
  Crowd crowd;
  AnimationClip clip_c, clip_d;
  std::vector<float> mask;
  std::vector<std::uint8_t> reach;
  std::vector<Trs> pose_b, pose_c, pose_d, reference;  // characters x joints (reference: one)
  // The poses animateSkeletons samples for the blend, in groups of four joints: the four
  // layers' (a..d), one set per thread shared by the characters it frames, as animateSkeletons
  // shares them (BM_Layers4_MT frames two halves on two threads: set 0 for the half from
  // character 0, set 1 for the other); the reference and the rest, one.
  std::vector<anim::SoaTrs> soa_layers[2], soa_reference, soa_rest;
  std::vector<std::uint8_t> animated;
  std::size_t masked = 0;  // joints under the mask

  /// off_grid: every track keyed at its own times; else all on one 30 keys/s grid.
  LayerCrowd(int characters, bool off_grid)
      : crowd(makeSkeleton(64), off_grid ? Workload::keyed_off_grid : Workload::keyed, characters),
        clip_c(bindWorkload(Workload::keyed, makeKeyedClip(crowd.skeleton, 37, off_grid), crowd.skeleton)),
        clip_d(bindWorkload(Workload::keyed, upperBody(makeKeyedClip(crowd.skeleton, 41, off_grid)), crowd.skeleton)) {
    const SkeletonData& s = crowd.skeleton;
    mask = *anim::buildJointMask(s, s.names[subtreeJoint(0.2)]);
    for (float m : mask) reach.push_back(m > 0.0f ? 1 : 0);
    masked = std::size_t(std::count(reach.begin(), reach.end(), 1));
    const std::size_t n = crowd.local.size();
    pose_b.resize(n);
    pose_c.resize(n);
    pose_d.resize(n);
    for (int c = 0; c < characters; ++c) std::copy(s.rest.begin(), s.rest.end(), poseOf(pose_c, c).begin());
    reference.resize(s.size());
    anim::SamplingJob{&clip_d, clip_d.start(), s.rest, reference}.run();
    animated.assign(s.size(), 1);
    const std::size_t groups = anim::soaGroups(s.size());
    soa_reference.resize(groups);
    soa_rest.resize(groups);
    anim::toSoa(reference, soa_reference);
    anim::toSoa(s.rest, soa_rest);
    for (std::vector<anim::SoaTrs>& v : soa_layers) v.resize(4 * groups);  // the identity
  }
  /// The joint whose subtree is nearest `fraction` of the skeleton.
  std::size_t subtreeJoint(double fraction) const {
    const SkeletonData& s = crowd.skeleton;
    std::vector<std::size_t> size(s.size(), 1);
    for (std::size_t i = s.size(); i-- > 1;) size[std::size_t(s.parents[i])] += size[i];
    const double want = fraction * double(s.size());
    std::size_t best = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (std::abs(double(size[i]) - want) < std::abs(double(size[best]) - want)) best = i;
    return best;
  }
  /// `c` with only the tracks of the subtree of about a third of the joints.
  ClipData upperBody(ClipData c) const {
    const std::vector<float> keep = *anim::buildJointMask(crowd.skeleton, crowd.skeleton.names[subtreeJoint(1.0 / 3.0)]);
    std::erase_if(c.tracks, [&](const JointTrack& t) { return keep[std::size_t(crowd.skeleton.find(t.name))] == 0.0f; });
    return c;
  }
  std::span<Trs> poseOf(std::vector<Trs>& v, int c) const {
    return {v.data() + std::size_t(c) * std::size_t(crowd.joints), std::size_t(crowd.joints)};
  }
  /// Layer k's SoA pose in set `set`.
  std::span<anim::SoaTrs> soaOf(int set, int k) {
    const std::size_t groups = anim::soaGroups(std::size_t(crowd.joints));
    return {soa_layers[set].data() + std::size_t(k) * groups, groups};
  }

  /// One frame of characters [first, last), as animateSkeletons does it: a layer whose clip
  /// is a key grid sampled inside LayerBlendJob (LayerClip), any other sampled into its SoA
  /// pose first; with `separate` every layer sampled into its AoS pose kept per character
  /// (the jobs before LayerClip and the SoA poses).
  void frame(int first, int last, bool separate = false) {
    const SkeletonData& s = crowd.skeleton;
    const int set = first == 0 ? 0 : 1;
    for (int c = first; c < last; ++c) {
      const float t = crowd.time[std::size_t(c)], tb = crowd.time_b[std::size_t(c)];
      // The layer's clip at `time`: sampled in the blend, or into its pose (its `joints` only).
      auto layer = [&](auto& l, const AnimationClip& clip, float time, std::span<Trs> pose,
                       std::span<anim::SoaTrs> soa, std::span<const std::uint8_t> joints = {}) {
        if (!separate && clip.keyGrid()) {
          l.sampled = anim::LayerClip{&clip, time};
          return;
        }
        anim::SamplingJob job{&clip, time, s.rest, pose, joints};
        if (!separate) {
          job.output = {};
          job.soa_output = soa;
          l.soa_pose = soa;
        }
        job.run();
      };
      const float wb = 0.3f + 0.4f * float(c % 10) / 10.0f;
      anim::OverrideLayer overrides[] = {
          {crowd.localOf(c), 1.0f, {}}, {poseOf(pose_b, c), wb, {}}, {poseOf(pose_c, c), 0.8f, mask}};
      anim::AdditiveLayer additives[] = {{poseOf(pose_d, c), reference, 0.6f, {}, clip_d.animated()}};
      layer(overrides[0], crowd.clip_a, t, crowd.localOf(c), soaOf(set, 0));
      layer(overrides[1], crowd.clip_b, tb, poseOf(pose_b, c), soaOf(set, 1));
      layer(overrides[2], clip_c, tb, poseOf(pose_c, c), soaOf(set, 2), reach);
      // Into its SoA pose only its delta joints (what the blend reads), as animateSkeletons.
      layer(additives[0], clip_d, t, poseOf(pose_d, c), soaOf(set, 3),
            separate ? std::span<const std::uint8_t>() : clip_d.animated());
      anim::LayerBlendJob blend;
      blend.overrides = overrides;
      blend.additives = additives;
      blend.rest = s.rest;
      if (!separate) {
        additives[0].soa_reference = soa_reference;
        blend.soa_rest = soa_rest;
      }
      blend.output = crowd.localOf(c);
      blend.run();
      anim::LocalToModelJob ltm;
      ltm.parents = s.parents;
      ltm.local = crowd.localOf(c);
      ltm.rest_matrix = s.rest_matrix;
      ltm.animated = animated;
      ltm.output = crowd.modelOf(c);
      ltm.run();
    }
  }
};

/// BM_Layers4/C/off_grid: the layer workload against today's single-clip sample +
/// local->model of the same crowd (the base clip alone), each frame timed on the thread's CPU
/// clock in the same iteration. off_grid 1: the tracks keyed off the grid (the figure of
/// docs/performance.md), 0: on one grid. Counters ns_per_joint (layers),
/// ns_per_joint_single and ratio (layers / single).
void BM_Layers4(benchmark::State& state) {
  LayerCrowd lc(int(state.range(0)), state.range(1) != 0);
  Crowd& crowd = lc.crowd;
  for (int f = 0; f < 5; ++f) {  // warm-up of all three
    lc.frame(0, crowd.characters);
    lc.frame(0, crowd.characters, true);
    crowd.sampleCompose(0, crowd.characters);
  }
  auto timed = [&](auto&& run) {  // CPU nanoseconds of one frame
    const double c0 = threadCpuNs();
    run();
    benchmark::DoNotOptimize(crowd.model.data());
    benchmark::ClobberMemory();
    return threadCpuNs() - c0;
  };
  double layers_ns = 0, separate_ns = 0, single_ns = 0;
  for (auto _ : state) {
    crowd.advance();
    const double layers = timed([&] { lc.frame(0, crowd.characters); });
    separate_ns += timed([&] { lc.frame(0, crowd.characters, true); });
    single_ns += timed([&] { crowd.sampleCompose(0, crowd.characters); });
    layers_ns += layers;
    state.SetIterationTime(layers * 1e-9);
  }
  const double per = double(state.iterations()) * crowd.joints * crowd.characters;
  state.counters["ns_per_joint"] = layers_ns / per;
  state.counters["ns_per_joint_separate"] = separate_ns / per;
  state.counters["ns_per_joint_single"] = single_ns / per;
  state.counters["ratio"] = single_ns > 0 ? layers_ns / single_ns : 0.0;
  state.counters["ratio_separate"] = single_ns > 0 ? separate_ns / single_ns : 0.0;
  state.counters["sampled_in_blend"] = lc.crowd.clip_a.keyGrid() ? 1.0 : 0.0;
  state.counters["masked_joints"] = double(lc.masked);
  state.counters["additive_joints"] = double(lc.clip_d.animatedCount());
}
BENCHMARK(BM_Layers4)->Args({1000, 1})->Args({1000, 0})->Unit(benchmark::kMicrosecond)->UseManualTime();

/// BM_Layers4_MT/C: the layer workload on one and on two threads, in interleaved blocks of 20
/// frames as BM_SampleCompose_Keyed_MT (wall clock, hand-over included): counter speedup.
/// Also speedup_cpu as BM_SampleCompose_MT's: one thread's CPU time over the slower half's
/// per frame, the speed-up on two free cores, whatever else the machine runs.
void BM_Layers4_MT(benchmark::State& state) {
  LayerCrowd lc(int(state.range(0)), true);
  Crowd& crowd = lc.crowd;
  const int half = crowd.characters / 2;
  constexpr int kBlock = 20;
  using clock = std::chrono::steady_clock;
  double helper_cpu = 0;  // the helper's CPU time for its half, written before it arrives at done_
  Helper helper([&] {
    const double c0 = threadCpuNs();
    lc.frame(half, crowd.characters);
    helper_cpu = threadCpuNs() - c0;
  });
  double st_cpu = 0, mt_cpu = 0;
  auto block = [&](bool two) {
    const auto t0 = clock::now();
    for (int f = 0; f < kBlock; ++f) {
      crowd.advance();
      const double c0 = threadCpuNs();
      if (two) {
        double main_cpu = 0;
        helper.run([&] {
          lc.frame(0, half);
          main_cpu = threadCpuNs() - c0;
        });
        mt_cpu += std::max(main_cpu, helper_cpu);
      } else {
        lc.frame(0, crowd.characters);
        st_cpu += threadCpuNs() - c0;
      }
      benchmark::DoNotOptimize(crowd.model.data());
      benchmark::ClobberMemory();
    }
    return std::chrono::duration<double, std::nano>(clock::now() - t0).count() / kBlock;
  };
  block(false);
  block(true);
  double st_ns = 0, mt_ns = 0;
  st_cpu = mt_cpu = 0;
  for (auto _ : state) {
    st_ns += block(false);
    const double mt = block(true);
    mt_ns += mt;
    state.SetIterationTime(mt * kBlock * 1e-9);
  }
  const double frames = double(state.iterations()), per = double(crowd.joints) * crowd.characters;
  state.counters["ns_per_joint_1t"] = st_ns / frames / per;
  state.counters["ns_per_joint_2t"] = mt_ns / frames / per;
  state.counters["speedup"] = mt_ns > 0 ? st_ns / mt_ns : 0.0;
  state.counters["speedup_cpu"] = mt_cpu > 0 ? st_cpu / mt_cpu : 0.0;
}
BENCHMARK(BM_Layers4_MT)->Arg(1000)->Unit(benchmark::kMicrosecond)->UseManualTime();

/// `c` with every key time and its end scaled by `factor` (a clip of another length).
ClipData stretched(ClipData c, float factor, std::string name) {
  c.name = std::move(name);
  c.end *= factor;
  for (JointTrack& t : c.tracks)
    for (SharedArray<float>* times : {&t.translation.times, &t.rotation.times, &t.scale.times})
      for (float& k : times->edit()) k *= factor;
  return c;
}

/// The keyed crowd driven by an animation graph: one state, a 1-D blend space over
/// `speed` of three keyed clips of different lengths (2 s at 0, 1.4 s at 1.4, 1 s at 4),
/// each character at its own speed in (0, 4), so nearly all blend two clips.
struct GraphCrowd {
  Crowd& crowd;
  std::shared_ptr<const AnimGraph> graph;
  std::vector<AnimGraphInstance> instances;
  std::vector<AnimationPlayer> players;
  std::vector<AnimationLayers> layers;
  std::vector<std::vector<Trs>> slot_poses;     // the layers' poses of the character being framed
  std::vector<anim::OverrideLayer> overrides;   // LayerBlendJob's inputs, reused

  explicit GraphCrowd(Crowd& c) : crowd(c) {
    AnimGraph g;
    g.parameters.push_back({"speed", 0.0f, 4.0f, 0.0f});
    GraphState st;
    st.name = "locomotion";
    st.motion.kind = MotionKind::blend1d;
    st.motion.parameters[0] = 0;
    const float at[] = {0.0f, 1.4f, 4.0f}, length[] = {1.0f, 0.7f, 0.5f};
    for (int i = 0; i < 3; ++i) {
      ClipData data = stretched(makeKeyedClip(c.skeleton, 11 + 12 * unsigned(i), true), length[i], "clip" + std::to_string(i));
      auto clip = std::make_shared<const AnimationClip>(*AnimationClip::bind(data, c.skeleton));
      st.motion.points.push_back(BlendPoint{std::move(clip), vec2(at[i], 0.0f), 1.0f});
    }
    g.states.push_back(std::move(st));
    g.joint_count = c.skeleton.size();
    if (!finalizeAnimGraph(g).ok()) std::abort();
    graph = std::make_shared<const AnimGraph>(std::move(g));
    for (int i = 0; i < c.characters; ++i) {
      instances.push_back(makeAnimGraphInstance(graph));
      setParameter(instances.back(), "speed", std::fmod(float(i) * 0.7371f, 4.0f) + 0.001f);
      advanceAnimGraph(instances.back(), std::fmod(float(i) * 0.31f, 2.0f));  // every character at its own phase
    }
    players.resize(std::size_t(c.characters));
    layers.resize(std::size_t(c.characters));
    slot_poses.assign(graph->slot_count - 1, c.skeleton.rest);
    overrides.reserve(graph->slot_count);
  }

  /// The graph, then what animateSkeletons does with its output: the player's clip and every
  /// layer of weight > 0 sampled, LayerBlendJob, then local->model.
  void frame() {
    for (int c = 0; c < crowd.characters; ++c) {
      const std::size_t i = std::size_t(c);
      advanceAnimGraph(instances[i], kFrameDt);
      writeAnimGraph(instances[i], players[i], layers[i]);
      anim::SamplingJob{players[i].clip.get(), players[i].time, crowd.skeleton.rest, crowd.localOf(c)}.run();
      overrides.clear();
      overrides.push_back({crowd.localOf(c), layers[i].base_weight, {}});
      for (std::size_t k = 0; k < layers[i].layers.size(); ++k) {
        const AnimationLayer& l = layers[i].layers[k];
        if (!(l.weight > 0.0f) || !l.player.clip) continue;
        anim::SamplingJob{l.player.clip.get(), l.player.time, crowd.skeleton.rest, slot_poses[k]}.run();
        overrides.push_back({slot_poses[k], l.weight, l.mask});
      }
      anim::LayerBlendJob blend;
      blend.overrides = overrides;
      blend.rest = crowd.skeleton.rest;
      blend.output = crowd.localOf(c);
      blend.run();
      anim::LocalToModelJob ltm;
      ltm.parents = crowd.skeleton.parents;
      ltm.local = crowd.localOf(c);
      ltm.rest_matrix = crowd.skeleton.rest_matrix;
      ltm.animated = players[i].clip->animated();
      ltm.output = crowd.modelOf(c);
      ltm.run();
    }
  }
};

/// The graph frame against the single clip (sample + local->model, as
/// BM_SampleCompose_Keyed_OffGrid), every clip keyed off the grid, interleaved on the same
/// crowd: counter ratio = graph / single.
void BM_Graph_BlendSpace1D_3Clips(benchmark::State& state) {
  Crowd crowd(int(state.range(0)), int(state.range(1)), Workload::keyed_off_grid);
  GraphCrowd graph(crowd);
  const auto [graph_ns, single_ns] =
      interleaved(state, crowd, [&] { graph.frame(); }, [&] { crowd.sampleCompose(0, crowd.characters); });
  const double per = double(state.iterations()) * crowd.joints * crowd.characters;
  state.counters["ns_per_joint"] = graph_ns / per;
  state.counters["ns_per_joint_single_clip"] = single_ns / per;
  state.counters["ratio"] = single_ns > 0 ? graph_ns / single_ns : 0.0;
}
BENCHMARK(BM_Graph_BlendSpace1D_3Clips)->Args({64, 1000})->Unit(benchmark::kMicrosecond)->UseManualTime();

/// BM_Ik/J/C: per character two-bone IK on two legs (each foot reaching 6 cm off where the
/// clip put it) and a three-joint look-at (spine, neck, head towards one point), on the crowd
/// posed by its clip keyed off the grid, against that crowd's sample + local->model, interleaved: counter ratio =
/// IK / (sample + local->model).
void BM_Ik(benchmark::State& state) {
  Crowd crowd(int(state.range(0)), int(state.range(1)), Workload::keyed_off_grid);
  const std::int32_t feet[2] = {10, 14};  // makeSkeleton's chains 3-9-10 and 12-13-14
  const std::vector<std::int32_t> chain{1, 2, 3};
  const std::vector<float> weights{0.3f, 0.5f, 1.0f}, limits{0.5f, 0.7f, 1.0f};
  const anim::AimChain aim{chain, weights, limits};
  std::vector<std::uint8_t> dirty(crowd.skeleton.size(), 0);  // IkPose's scratch, as IkScratch per entity
  std::vector<mat4> original(crowd.skeleton.size());
  crowd.sampleCompose(0, crowd.characters);
  const auto ik = [&] {
    for (int c = 0; c < crowd.characters; ++c) {
      anim::IkPose pose{crowd.skeleton.parents, crowd.localOf(c), crowd.modelOf(c), mat4(1.0f), dirty, original};
      for (std::int32_t f : feet)
        anim::solveTwoBone(pose, f, vec3(pose.model[std::size_t(f)][3]) + vec3(0.06f, 0.03f, 0.0f), vec3(0, 0, 1));
      anim::solveAim(pose, aim, vec3(1.0f, 2.0f, 3.0f));
      pose.flush();
    }
  };
  const auto [ik_ns, single_ns] = interleaved(state, crowd, ik, [&] { crowd.sampleCompose(0, crowd.characters); });
  const double per = double(state.iterations()) * crowd.joints * crowd.characters;
  state.counters["ns_per_joint"] = ik_ns / per;
  state.counters["ns_per_joint_single_clip"] = single_ns / per;
  state.counters["ratio"] = single_ns > 0 ? ik_ns / single_ns : 0.0;
}
BENCHMARK(BM_Ik)->Args({64, 1000})->Unit(benchmark::kMicrosecond)->UseManualTime();

/// How much `c` moves: the rotation angle its joints travel, summed over keys and joints.
double motion(const ClipData& c) {
  double sum = 0.0;
  for (const JointTrack& t : c.tracks)
    for (std::size_t k = 1; k < t.rotation.values.size(); ++k)
      sum += 2.0 * std::acos(std::min(1.0f, std::abs(glm::dot(t.rotation.values[k - 1], t.rotation.values[k]))));
  return sum;
}

/// An imported file's skeleton and its clip that moves most (crossfaded with itself).
void BM_SampleCompose_Imported(benchmark::State& state, const std::filesystem::path& path) {
  ImporterRegistry reg;
  reg.add(makeColladaImporter());
  reg.add(makeGltfImporter());
  auto asset = reg.import(path);
  if (!asset) return state.SkipWithError(asset.error().str().c_str());
  if (asset->clips.empty()) return state.SkipWithError("no clip");
  const ClipData& clip = *std::max_element(asset->clips.begin(), asset->clips.end(),
                                           [](const ClipData& a, const ClipData& b) { return motion(a) < motion(b); });
  Crowd crowd(asset->skeleton, clip, clip, false, int(state.range(0)));
  keyedVersusBaseline(state, crowd, [&] { crowd.sampleCompose(0, crowd.characters); },
                      [&] { crowd.sampleComposeBaseline(0, crowd.characters); });
  state.SetLabel(clip.name + ", " + std::to_string(crowd.joints) + " joints");
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path corpus = OSSA_CORPUS_DIR, gltf = OSSA_GLTF_CORPUS_DIR;
  const std::pair<const char*, std::filesystem::path> files[] = {
      {"astroBoy_walk.dae", corpus / "SaschaWillems_Vulkan/data/models/astroboy/astroBoy_walk.dae"},
      {"Fox.glb", gltf / "fox/Fox.glb"},
      {"Soldier_act.glb", std::filesystem::path(OSSA_SOURCE_DIR) / "../shared/humanoids/Soldier_act.glb"},
  };
  for (const auto& [name, path] : files)
    if (std::filesystem::exists(path))
      benchmark::RegisterBenchmark((std::string("BM_SampleCompose_Imported/") + name).c_str(), BM_SampleCompose_Imported, path)
          ->Arg(1000)
          ->Unit(benchmark::kMicrosecond)
          ->UseManualTime();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
