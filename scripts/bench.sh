#!/usr/bin/env bash
# The benchmarks of docs/performance.md. Not part of the test suite.
#   scripts/bench.sh                 build build-bench (Release), run everything, plot
#   OSSA_BENCH_SLOW=1 scripts/bench.sh   also Assimp with post-processing on the large files (~1 min each)
#   OSSA_BENCH_FILTER=REGEX scripts/bench.sh   only the benchmarks matching REGEX
# Writes bench-results/{import,anim,skinning,first_frame,load}.json and bench-results/performance.png.
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD=${OSSA_BENCH_BUILD:-build-bench}
OUT=bench-results
REPS=${OSSA_BENCH_REPS:-3}
FILTER=${OSSA_BENCH_FILTER:-.}

# Bench-only packages: Assimp (the import comparisons), matplotlib (the plot) and Pillow
# (bench_load.py writes a .glb with JPEG textures). Idempotent.
missing=()
for p in libassimp-dev python3-matplotlib python3-pil; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "bench: installing ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  { $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >&2 ||
    echo "bench: could not install ${missing[*]}; continuing without" >&2
fi

cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DOSSA_BUILD_TESTS=OFF -DOSSA_BUILD_APP=ON \
  -DOSSA_BUILD_BENCH=ON >&2
cmake --build "$BUILD" --target bench_import bench_anim bench_skinning bench_retarget ossa ossa_bench_data >&2
mkdir -p "$OUT"

run() {  # run NAME: one benchmark program, JSON into $OUT/NAME.json
  local name=$1
  "$BUILD/bench/bench_$name" --benchmark_repetitions="$REPS" --benchmark_report_aggregates_only=true \
    --benchmark_filter="$FILTER" --benchmark_out="$OUT/$name.json" --benchmark_out_format=json
}
run anim
run retarget
run skinning
run import

# First-frame latency of `ossa render` (process start -> first PNG on disk), 5 runs.
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
"$PY" - "$BUILD/app/ossa" assets/character.dae "$OUT/first_frame.json" <<'EOF'
import json, os, shutil, statistics, subprocess, sys, tempfile, time
exe, model, out = sys.argv[1:4]
runs = []
for i in range(5):
    d = tempfile.mkdtemp(prefix="ossa-first-frame-")
    png = os.path.join(d, "frame_0000.png")
    t0 = time.perf_counter()
    p = subprocess.Popen([exe, "render", model, "--out", d, "--frames", "1", "--size", "1280x720"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first = None
    while first is None:
        if os.path.exists(png):
            first = time.perf_counter() - t0
        elif p.poll() is not None:
            if os.path.exists(png):
                first = time.perf_counter() - t0
            break
        else:
            time.sleep(0.0005)
    rc = p.wait()
    total = time.perf_counter() - t0
    shutil.rmtree(d, ignore_errors=True)
    if rc != 0 or first is None:
        sys.exit(f"ossa render failed (exit {rc})")
    runs.append({"first_png_s": first, "exit_s": total})
med = statistics.median(r["first_png_s"] for r in runs)
json.dump({"runs": runs, "median_first_png_s": med}, open(out, "w"), indent=1)
print(f"first frame (process start -> PNG on disk): median {med*1000:.0f} ms over {len(runs)} runs")
EOF

# Load time: thumbnails, the viewer's first frame, 32 clips, inspect of JPEG textures (a window system of its own).
if [[ "$FILTER" == "." || "load" =~ $FILTER ]]; then
  tests/support/x-session.sh -- "$PY" scripts/bench_load.py "$BUILD" "$OUT/load.json"
fi

# Summary table and plot.
"$PY" - "$OUT" "$OUT/performance.png" <<'EOF'
import json, os, sys
out, png = sys.argv[1:3]
def load(name):
    p = os.path.join(out, name + ".json")
    if not os.path.exists(p): return {}
    res = {}
    for b in json.load(open(p))["benchmarks"]:
        if b.get("aggregate_name", "median") != "median": continue
        res[b["run_name"]] = b
    return res
anim, skin, imp = load("anim"), load("skinning"), load("import")

print("\n== summary (medians of %s) ==" % os.environ.get("OSSA_BENCH_REPS", "3"))
for j in (16, 64, 128):
    b = anim.get(f"BM_SampleCompose/{j}/1000")
    if b: print(f"sample+compose {j:3d} joints: {b['ns_per_joint']*1:.1f} ns/joint")
b = anim.get("BM_SampleCompose_MT/64/1000/real_time")
if b: print(f"2 threads speed-up (64 joints): wall {b['speedup']:.2f}x, CPU-time critical path {b['speedup_cpu']:.2f}x")
for n in ("BM_Crossfade/64/1000", "BM_Palette/64/1000"):
    if n in anim: print(f"{n}: {anim[n]['ns_per_joint']:.1f} ns/joint")
for n in ("BM_SampleCompose_Keyed", "BM_SampleCompose_Keyed_Quantized", "BM_Crossfade_Keyed", "BM_Crossfade_Keyed_Quantized"):
    b = anim.get(f"{n}/64/1000/manual_time")  # T, R, S keyed; today's jobs and the baseline in the same iterations
    if b: print(f"{n}/64/1000: {b['ns_per_joint']:.1f} vs baseline {b['ns_per_joint_baseline']:.1f} ns/joint "
                f"= {b['speedup']:.2f}x; {b['bytes_per_key']:.2f} vs {b['bytes_per_key_baseline']:.2f} bytes/key")
for n, b in skin.items():
    if n.startswith("BM_CpuSkinning"): print(f"{n}: {b['items_per_second']/1e6:.1f} M vertices/s")
frames = {}
for c in (1, 16, 64):
    s = skin.get(f"BM_Frame/chars:{c}/skinned:1/real_time")
    t = skin.get(f"BM_Frame/chars:{c}/skinned:0/real_time")
    if s and t:
        frames[c] = (s["frame_ms"], t["frame_ms"], s["palette_share"])
        print(f"{c:2d} characters: skinned {s['frame_ms']:.2f} ms, static {t['frame_ms']:.2f} ms, "
              f"ratio {s['frame_ms']/t['frame_ms']:.2f}, palette share {100*s['palette_share']:.2f} %")
files = []
for n, b in imp.items():
    if not n.startswith("BM_Import_Ossa/"): continue
    f = n.split("/", 1)[1]
    a = imp.get("BM_Import_Assimp_Raw/" + f)
    line = f"import {f}: ossa {b['cpu_time']:.1f} ms {b['bytes_per_second']/2**20:.1f} MB/s rss {b['peak_rss_mb']:.0f} MB (+{b['peak_rss_delta_mb']:.0f})"
    if a:
        line += (f" | assimp raw {a['cpu_time']:.1f} ms rss {a['peak_rss_mb']:.0f} MB (+{a['peak_rss_delta_mb']:.0f})"
                 f" | time ratio {b['cpu_time']/a['cpu_time']:.2f}, rss ratio {b['peak_rss_mb']/a['peak_rss_mb']:.2f}"
                 f" (delta {b['peak_rss_delta_mb']/max(a['peak_rss_delta_mb'],1e-9):.2f})")
        files.append((f, b["bytes_per_second"]/2**20, a["bytes_per_second"]/2**20))
    p = imp.get("BM_Import_Assimp_Post/" + f)
    if p: line += f" | assimp post {p['cpu_time']:.0f} ms"
    print(line)
ff = os.path.join(out, "first_frame.json")
if os.path.exists(ff): print(f"first frame: {json.load(open(ff))['median_first_png_s']*1000:.0f} ms")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not available: no plot"); sys.exit(0)
fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
js = [j for j in (16, 64, 128) if f"BM_SampleCompose/{j}/1000" in anim]
ax[0].plot(js, [anim[f"BM_SampleCompose/{j}/1000"]["ns_per_joint"] for j in js], "o-", label="sample + local→model, 1 thread")
ax[0].axhline(40, color="r", ls="--", label="target 40 ns (64 joints)")
ax[0].set_xlabel("joints per skeleton (1000 characters)"); ax[0].set_ylabel("ns per joint"); ax[0].set_xscale("log", base=2)
ax[0].set_xticks(js, [str(j) for j in js]); ax[0].set_ylim(bottom=0); ax[0].legend(fontsize=8); ax[0].set_title("Animation")
cs = sorted(frames)
if cs:
    ax[1].plot(cs, [frames[c][0] for c in cs], "o-", label="animated + GPU-skinned")
    ax[1].plot(cs, [frames[c][1] for c in cs], "s-", label="static baseline")
    ax[1].plot(cs, [1.5 * frames[c][1] for c in cs], "r--", label="1.5 × static (target at 64)")
    ax[1].set_xscale("log", base=2); ax[1].set_xticks(cs, [str(c) for c in cs])
    ax[1].set_xlabel("characters (~10k vertices each), 1280×720 lavapipe"); ax[1].set_ylabel("frame time (ms)")
    ax[1].legend(fontsize=8); ax[1].set_title("Frames")
if files:
    x = range(len(files))
    ax[2].bar([i - 0.2 for i in x], [f[1] for f in files], 0.4, label="Ossa (full import)")
    ax[2].bar([i + 0.2 for i in x], [f[2] for f in files], 0.4, label="Assimp, no post-processing")
    ax[2].set_xticks(list(x), [f[0].replace(".dae", "") for f in files], fontsize=8)
    ax[2].set_ylabel("MB/s"); ax[2].legend(fontsize=8); ax[2].set_title("Import")
fig.tight_layout()
fig.savefig(png, dpi=110)
print("plot:", png)
EOF
