#!/usr/bin/env python3
"""Load time as a user sees it (docs/performance.md, "Load time"). Whole processes,
alternating runs, medians; per run: CPU time (user + system of the process and all
its threads, from wait4), wall time and peak RSS (ru_maxrss).

  - `ossa render FILE --thumbnail OUT.png` (import, upload, one frame) with LOD on
    (the default) against `--lod off`;
  - the first frame of `ossa view FILE` (a script presses Q at once, so the viewer
    draws one frame and exits) with LOD on against `--lod off`;
  - both again on a copy of each glTF file with its clips repeated to 32 (written
    here), against the same file with one clip;
  - `ossa inspect --json` on a .glb whose textures are JPEG (written here from
    Soldier_act.glb with Pillow) against Assimp's raw import in its own process
    (bench/bench_import_child_assimp), when that program was built.

Run under an X server (the viewer needs one):
  tests/support/x-session.sh -- scripts/bench_load.py BUILD_DIR OUT.json [FILE...]
Without FILE: every skinned file of ../shared/corpus-gltf, ../shared/humanoids and
the sample. OSSA_BENCH_RUNS (default 5) runs per command.
"""
import io, json, os, shutil, statistics, struct, subprocess, sys, tempfile, time

from bench_inspect import run  # one whole process: CPU (wait4), wall, peak RSS

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared")


def read_glb(path):
    data = open(path, "rb").read()
    if data[:4] != b"glTF":
        return json.load(open(path)), None
    n = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + n])
    rest = data[20 + n:]
    binary = rest[8:8 + struct.unpack_from("<I", rest, 0)[0]] if len(rest) >= 8 else None
    return doc, binary


def write_glb(path, doc, binary):
    text = json.dumps(doc).encode()
    text += b" " * ((4 - len(text) % 4) % 4)
    binary = binary or b""
    binary += b"\0" * ((4 - len(binary) % 4) % 4)
    total = 12 + 8 + len(text) + (8 + len(binary) if binary else 0)
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, total))
        f.write(struct.pack("<I4s", len(text), b"JSON") + text)
        if binary:
            f.write(struct.pack("<I4s", len(binary), b"BIN\0") + binary)


def with_clips(src, count, out):
    """`src` with its animations repeated (renamed) until there are `count`, written to `out`
    (never beside `src`); the copies share the accessors, so the file grows only by their JSON."""
    doc, binary = read_glb(src)
    anims = doc.get("animations", [])
    if not anims:
        return None
    doc["animations"] = [dict(anims[i % len(anims)], name=f"{anims[i % len(anims)].get('name', 'clip')}_{i}")
                         for i in range(count)]
    if binary is None:  # a .gltf: written to `out` with copies of the files it refers to
        base = os.path.dirname(os.path.abspath(src))
        for item in doc.get("buffers", []) + doc.get("images", []):
            uri = item.get("uri")
            if uri and not uri.startswith("data:") and "/" not in uri:
                shutil.copyfile(os.path.join(base, uri), os.path.join(os.path.dirname(out), uri))
        json.dump(doc, open(out, "w"))
        return out
    write_glb(out, doc, binary)
    return out


def jpeg_glb(src, out):
    """`src` (a .glb) with every embedded PNG re-encoded as JPEG (quality 90)."""
    try:
        from PIL import Image
    except ImportError:
        return None
    doc, binary = read_glb(src)
    views = doc["bufferViews"]
    blob = bytearray()
    moved = {}
    for i, v in enumerate(views):
        data = binary[v.get("byteOffset", 0):v.get("byteOffset", 0) + v["byteLength"]]
        img = next((im for im in doc.get("images", []) if im.get("bufferView") == i), None)
        if img is not None and img.get("mimeType") == "image/png":
            buf = io.BytesIO()
            Image.open(io.BytesIO(data)).convert("RGB").save(buf, "JPEG", quality=90)
            data = buf.getvalue()
            img["mimeType"] = "image/jpeg"
        blob += b"\0" * ((4 - len(blob) % 4) % 4)
        moved[i] = (len(blob), len(data))
        blob += data
    for i, v in enumerate(views):
        v["byteOffset"], v["byteLength"] = moved[i]
    doc["buffers"][0]["byteLength"] = len(blob)
    write_glb(out, doc, bytes(blob))
    return out


def median(rows, key):
    return statistics.median(r[key] for r in rows)


def compare(name, cmds, runs):
    """Runs each command of `cmds` (label -> argv) `runs` times, interleaved; medians."""
    rows = {k: [] for k in cmds}
    for _ in range(runs):
        for k, c in cmds.items():
            rows[k].append(run(c))
    out = {k: {m: median(v, m) for m in ("cpu_s", "wall_s", "rss_mb")} for k, v in rows.items()}
    labels = list(cmds)
    a, b = out[labels[0]], out[labels[1]]
    print(f"{name}: {labels[0]} / {labels[1]}: wall {a['wall_s']:.3f}/{b['wall_s']:.3f} s = {a['wall_s'] / b['wall_s']:.2f}x, "
          f"cpu {a['cpu_s']:.3f}/{b['cpu_s']:.3f} s = {a['cpu_s'] / b['cpu_s']:.2f}x, "
          f"peak {a['rss_mb']:.1f}/{b['rss_mb']:.1f} MiB ({a['rss_mb'] - b['rss_mb']:+.1f})", flush=True)
    return out


def skinned_files():
    found = [os.path.join(ROOT, "assets", "character.dae")]
    for base in ("corpus-gltf", "humanoids"):
        for d, _, names in os.walk(os.path.join(SHARED, base)):
            for n in sorted(names):
                p = os.path.join(d, n)
                if n.endswith((".glb", ".gltf")):
                    try:
                        doc, _ = read_glb(p)
                    except (ValueError, UnicodeDecodeError, KeyError):
                        continue
                    if doc.get("skins"):
                        found.append(p)
    return found


def main():
    build, out_path, files = sys.argv[1], sys.argv[2], sys.argv[3:] or skinned_files()
    runs = int(os.environ.get("OSSA_BENCH_RUNS", "5"))
    ossa = os.path.join(build, "app", "ossa")
    tmp = tempfile.mkdtemp(prefix="ossa-bench-load-")
    script = os.path.join(tmp, "quit.txt")
    open(script, "w").write("0 key Q\n")
    thumb = lambda f, *extra: [ossa, "render", f, "--thumbnail", os.path.join(tmp, "t.png"), *extra]
    view = lambda f, *extra: [ossa, "view", f, "--script", script, "--size", "640x360", *extra]
    result = {"runs": runs, "files": {}}
    for f in files:
        name = os.path.basename(f)
        r = result["files"][name] = {}
        r["thumbnail"] = compare(f"{name} thumbnail", {"lod on": thumb(f), "lod off": thumb(f, "--lod", "off")}, runs)
        r["view"] = compare(f"{name} view first frame", {"lod on": view(f), "lod off": view(f, "--lod", "off")}, runs)
        many = with_clips(f, 32, os.path.join(tmp, "clips32_" + os.path.basename(f))) if f.endswith((".glb", ".gltf")) else None
        if many:
            r["thumbnail_32_clips"] = compare(f"{name} thumbnail", {"32 clips": thumb(many), "1 clip": thumb(f)}, runs)
            r["view_32_clips"] = compare(f"{name} view first frame", {"32 clips": view(many), "1 clip": view(f)}, runs)
    assimp = os.path.join(build, "bench", "bench_import_child_assimp")
    soldier = os.path.join(SHARED, "humanoids", "Soldier_act.glb")
    jpeg = jpeg_glb(soldier, os.path.join(tmp, "Soldier_jpeg.glb")) if os.path.exists(soldier) else None
    if jpeg and os.path.exists(assimp):
        result["inspect_jpeg"] = compare("Soldier_act.glb with JPEG textures, inspect",
                                         {"ossa inspect": [ossa, "inspect", jpeg, "--json"], "assimp": [assimp, "raw", jpeg]},
                                         runs)
    else:
        print("inspect vs Assimp: skipped (needs python3-pil and bench_import_child_assimp)", flush=True)
    json.dump(result, open(out_path, "w"), indent=1)


if __name__ == "__main__":
    main()
