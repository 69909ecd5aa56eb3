#!/usr/bin/env python3
"""Whole-process import cost: `ossa inspect --json FILE`
against Assimp's raw import in a process of its own (bench_import_child_assimp
raw FILE), alternating runs in one session. Per run: CPU time (user + system of
the process and its threads, from wait4), wall time and peak RSS (ru_maxrss).
Prints medians, the ratios and MB/s of text, and writes JSON.

  scripts/bench_inspect.py BUILD_DIR OUT.json FILE [FILE...]   (OSSA_BENCH_RUNS, default 7)

OSSA_BENCH_BASELINE=PATH/ossa also runs another build's `ossa inspect --json` in
the same rotation (e.g. the commit before a change) and prints today/baseline.
"""
import json, os, statistics, subprocess, sys, time

def run(cmd):
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    err = p.stderr.read()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit(f"{cmd[0]} failed ({p.returncode}): {err.decode(errors='replace')}")
    return {"cpu_s": ru.ru_utime + ru.ru_stime, "user_s": ru.ru_utime, "sys_s": ru.ru_stime,
            "wall_s": wall, "rss_mb": ru.ru_maxrss / 1024.0}

def main():
    build, out, files = sys.argv[1], sys.argv[2], sys.argv[3:]
    runs = int(os.environ.get("OSSA_BENCH_RUNS", "7"))
    ossa = [os.path.join(build, "app", "ossa"), "inspect", None, "--json"]
    assimp = [os.path.join(build, "bench", "bench_import_child_assimp"), "raw", None]
    base = os.environ.get("OSSA_BENCH_BASELINE")
    result = {}
    for f in files:
        mb = os.path.getsize(f) / 2**20
        cmds = {"ossa": ossa, "assimp": assimp}
        if base:
            cmds["baseline"] = [base] + ossa[1:]
        rows = {k: [] for k in cmds}
        for _ in range(runs):
            for k, c in cmds.items():
                rows[k].append(run([a if a is not None else f for a in c]))
        med = {k: {m: statistics.median(r[m] for r in v) for m in v[0]} for k, v in rows.items()}
        o, a = med["ossa"], med["assimp"]
        ratios = {"cpu": o["cpu_s"] / a["cpu_s"], "wall": o["wall_s"] / a["wall_s"], "rss": o["rss_mb"] / a["rss_mb"]}
        result[f] = {"file_mb": mb, "runs": rows, "median": med, "ratio": ratios,
                     "ossa_mb_per_cpu_s": mb / o["cpu_s"], "ossa_mb_per_wall_s": mb / o["wall_s"]}
        print(f"{os.path.basename(f)} ({mb:.1f} MB, {runs} runs each, medians): "
              f"ossa inspect --json cpu {o['cpu_s']*1000:.0f} ms (user {o['user_s']*1000:.0f} + sys {o['sys_s']*1000:.0f}), "
              f"wall {o['wall_s']*1000:.0f} ms, rss {o['rss_mb']:.0f} MB | "
              f"assimp raw cpu {a['cpu_s']*1000:.0f} ms, wall {a['wall_s']*1000:.0f} ms, rss {a['rss_mb']:.0f} MB | "
              f"ratios cpu {ratios['cpu']:.3f}, wall {ratios['wall']:.3f}, rss {ratios['rss']:.3f} | "
              f"ossa {mb / o['cpu_s']:.0f} MB/s per CPU second, {mb / o['wall_s']:.0f} MB/s wall")
        if base:
            b = med["baseline"]
            result[f]["vs_baseline"] = {"cpu": o["cpu_s"] / b["cpu_s"], "wall": o["wall_s"] / b["wall_s"], "rss": o["rss_mb"] / b["rss_mb"]}
            print(f"    baseline {base}: cpu {b['cpu_s']*1000:.0f} ms, wall {b['wall_s']*1000:.0f} ms, rss {b['rss_mb']:.0f} MB | "
                  f"today/baseline cpu {o['cpu_s']/b['cpu_s']:.3f}, wall {o['wall_s']/b['wall_s']:.3f}, rss {o['rss_mb']/b['rss_mb']:.3f}")
    json.dump(result, open(out, "w"), indent=1)

if __name__ == "__main__":
    main()
