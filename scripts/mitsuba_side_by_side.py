#!/usr/bin/env python3
"""vkray against Mitsuba 3 on the same scenes: the translator and the timer.

Driven by scripts/mitsuba_side_by_side.sh (which makes the venv, finds libLLVM and picks the
scenes); run it with that venv's python. Modes:

  run ...        the whole comparison: alternated timings, images, docs/bench/mitsuba.md
  whole ...      one Mitsuba "whole process": import, set variant, translate and load the scene
                 (OBJ parse + BVH), render, write the PNG; prints its phases as a PHASES line
  steady ...     one process: load, a warm-up render, then N timed renders; prints a FRAMES line
  variant        prints the Mitsuba variant that works here (llvm_ad_rgb, else scalar_rgb)
  translate ...  prints the Mitsuba scene dict for a vkray scene (for inspection)

The translation covers only what the side-by-side scenes use (planes, spheres, OBJ meshes,
Lambert/Phong materials, the plane checkerboard, point lights, both camera forms); anything
else is an error that names it. See "What differs between the two renders" in the report it
writes for where the two images cannot agree.
"""

import argparse
import csv
import json
import math
import os
import re
import shlex
import statistics
import subprocess
import sys
import time

# vkray's constants (src/layout.rs): dark checker tiles keep half the colour, an offset of
# 1e-3 tile before floor(), and the plane frame's helper axis switch.
CHECKER_DARK = 0.5
CHECKER_OFFSET = 1e-3
PLANE_AXIS_SWITCH = 0.9
DEFAULT_CHECKER_SIZE = 8.0
# An infinite plane becomes a square of this half-size (a whole number of checker tiles):
# at 1280x720 the horizon gap this leaves is below a pixel for the shipped cameras, while the
# float32 uv of a tile edge near the camera is still within ~1e-3 units.
PLANE_HALF_SIZE = 1.0e4
FAR_CLIP = 1.0e7
NEAR_CLIP = 1.0e-3  # vkray's EPS

KNOWN_TOP = {"lights", "objects", "cameraAngle", "camera", "vkray", "comment"}
# vkray-block keys that do not change a one-sample, hard-shadow, frame-0 image of these scenes.
HARMLESS_VKRAY = {"width", "height", "camera", "checkerSize", "eps", "triangle", "accel", "pipeline",
                  "maxDepth", "totalInternalReflection", "numerics", "animation", "comment"}


class SceneError(Exception):
    pass


# ---------------------------------------------------------------- small vector algebra
def add(a, b): return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
def sub(a, b): return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
def mul(a, s): return [a[0] * s, a[1] * s, a[2] * s]
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def length(a): return math.sqrt(dot(a, a))
def unit(a): return mul(a, 1.0 / length(a))


def matvec(m, v):
    return [dot(m[0], v), dot(m[1], v), dot(m[2], v)]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def rot_x(t): c, s = math.cos(t), math.sin(t); return [[1, 0, 0], [0, c, -s], [0, s, c]]
def rot_y(t): c, s = math.cos(t), math.sin(t); return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
def rot_z(t): c, s = math.cos(t), math.sin(t); return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def frame_matrix(x, y, z, t):
    """4x4 row-major matrix with columns x, y, z and translation t."""
    return [[x[0], y[0], z[0], t[0]], [x[1], y[1], z[1], t[1]], [x[2], y[2], z[2], t[2]], [0, 0, 0, 1]]


# ---------------------------------------------------------------- the translation
def camera(scene):
    """vkray's camera (src/scene/camera.rs) as eye, unit forward, unit right, unit up, fovY (deg).

    vkray puts `right` = up x forward on the image's right (the assignment's left-handed view);
    Mitsuba's look_at puts that same vector, which it calls `left`, on the image's left. So the
    sensor's to_world below takes -right as its local x: the same image, not its mirror."""
    vk = scene.get("vkray") or {}
    if "camera" in vk:
        c = vk["camera"]
        extra = set(c) - {"position", "lookAt", "up", "fovY"}
        if extra:
            raise SceneError(f"vkray.camera: unsupported keys {sorted(extra)}")
        eye = c.get("position", [0.0, 0.0, -25.0])
        look = c.get("lookAt", [0.0, 0.0, 0.0])
        up = c.get("up", [0.0, 1.0, 0.0])
        fov = float(c.get("fovY", 77.3196))
        f = unit(sub(look, eye))
        right = unit(cross(up, f))
        true_up = cross(f, right)
        return eye, f, right, true_up, fov, look
    angle = scene.get("cameraAngle", scene.get("camera", [0.0, 0.0, 0.0]))
    m = matmul(matmul(rot_x(math.pi * angle[0]), rot_y(math.pi * angle[1])), rot_z(math.pi * angle[2]))
    eye = matvec(m, [0.0, 0.0, -25.0])
    fov = math.degrees(2.0 * math.atan(0.8))
    return eye, matvec(m, [0, 0, 1]), matvec(m, [1, 0, 0]), matvec(m, [0, 1, 0]), fov, None


def resolve_obj(scene_path, rel):
    """The assignment's path rule (src/scene/obj.rs): the scene's folder, then each one above."""
    if os.path.isabs(rel):
        if os.path.isfile(rel):
            return rel
        raise SceneError(f"OBJ file {rel!r} does not exist")
    d = os.path.dirname(os.path.abspath(scene_path))
    while True:
        p = os.path.join(d, rel)
        if os.path.isfile(p):
            return p
        parent = os.path.dirname(d)
        if parent == d:
            raise SceneError(f"OBJ file {rel!r} not found relative to {os.path.dirname(scene_path)} or above")
        d = parent


def material_of(obj, where, vk, is_plane):
    m = obj.get("material") or {}
    kind = str(m.get("type", "LAMBERT_MATERIAL")).replace("_", "")
    if kind not in ("LAMBERTMATERIAL", "PHONGMATERIAL"):
        raise SceneError(f"{where}: material type {m.get('type')} is not supported (Lambert and Phong only)")
    reflect = str(m.get("reflectType", "NONE_REFLECT")).replace("_", "")
    if reflect != "NONEREFLECT":
        raise SceneError(f"{where}: reflectType {m.get('reflectType')} is not supported (no mirror/glass bounces)")
    special = str(m.get("special", "NONE")).replace("_", "")
    color = [float(x) for x in m.get("color", [0.5, 0.5, 0.5])]
    if special == "NONE":
        refl = {"type": "rgb", "value": color}
    elif special == "CHECKERBOARD":
        if not is_plane:
            raise SceneError(f"{where}: a checkerboard is supported on planes only (vkray's 3-D checker elsewhere)")
        size = float(m.get("checkerSize", vk.get("checkerSize", DEFAULT_CHECKER_SIZE)))
        refl = {"checker_size": size, "color": color}  # finished by plane()
    else:
        raise SceneError(f"{where}: special {m.get('special')} is not supported")
    return refl


def twosided_diffuse(reflectance):
    # vkray turns every normal towards the incoming ray: a two-sided BSDF.
    return {"type": "twosided", "bsdf": {"type": "diffuse", "reflectance": reflectance}}


def plane(mi, obj, where, refl):
    n = obj["normal"]
    ln = length(n)
    if ln == 0:
        raise SceneError(f"{where}: zero normal")
    n = mul(n, 1.0 / ln)
    dist = float(obj["dist"]) / ln
    # vkray's plane frame (src/reference/textures.rs plane_axis): ax = normalize(helper x n),
    # ay = n x ax, so a rectangle with columns (ax, ay, n) carries the checker's own axes.
    helper = [1.0, 0.0, 0.0] if abs(n[0]) < PLANE_AXIS_SWITCH else [0.0, 1.0, 0.0]
    ax = unit(cross(helper, n))
    ay = cross(n, ax)
    half = PLANE_HALF_SIZE
    if "checker_size" in refl:
        size = refl["checker_size"]
        k = math.ceil(half / (2 * size)) * 2  # tiles per half-side: whole, even
        half = k * size
        # Rectangle uv = (local + 1) / 2; Mitsuba's checkerboard flips every 0.5 of uv and gives
        # color0 where both axes agree. With to_uv = scale(k/2)·translate(offset), 2·uv' =
        # x/size + k + CHECKER_OFFSET: the same parity as vkray's floor(x/size + 1e-3) sums,
        # light tile (color0) where the sum is even.
        off = CHECKER_OFFSET / 2.0
        to_uv = mi.ScalarTransform4f([[k, 0, 0, off], [0, k, 0, off], [0, 0, 1, 0], [0, 0, 0, 1]])
        dark = [c * CHECKER_DARK for c in refl["color"]]
        reflectance = {"type": "checkerboard", "to_uv": to_uv,
                       "color0": {"type": "rgb", "value": refl["color"]},
                       "color1": {"type": "rgb", "value": dark}}
    else:
        reflectance = refl
    to_world = frame_matrix(mul(ax, half), mul(ay, half), n, mul(n, dist))
    return {"type": "rectangle", "to_world": mi.ScalarTransform4f(to_world), "bsdf": twosided_diffuse(reflectance)}


def reference_point(scene, look_at):
    """Where Mitsuba's 1/d² point light is made to match vkray's 1/d one: the look-at target,
    else the centroid of the spheres' centres and meshes' offsets, else the origin."""
    if look_at is not None:
        return look_at
    pts = []
    for o in scene["objects"]:
        if o.get("type") == "sphere":
            pts.append(o["center"])
        elif o.get("type") == "mesh":
            pts.append(o.get("offset", [0.0, 0.0, 0.0]))
    if not pts:
        return [0.0, 0.0, 0.0]
    return [sum(p[i] for p in pts) / len(pts) for i in range(3)]


def translate(mi, path, width, height):
    """A vkray scene file as a Mitsuba scene dict, and notes on what the translation chose."""
    with open(path) as f:
        scene = json.load(f)
    notes = []
    extra = set(scene) - KNOWN_TOP
    if extra:
        raise SceneError(f"{path}: unknown top-level keys {sorted(extra)}")
    vk = scene.get("vkray") or {}
    for key in vk:
        if key == "spp" and int(vk[key]) == 1:
            continue
        if key not in HARMLESS_VKRAY:
            raise SceneError(f"{path}: vkray.{key} is not supported by the Mitsuba translation "
                             "(one sample per pixel, hard shadows only)")
    if "animation" in vk:
        if "camera" in vk["animation"]:
            raise SceneError(f"{path}: vkray.animation.camera is not supported")
        notes.append("animation ignored: frame 0 is rendered, where no sphere is raised")

    eye, f, right, up, fov, look_at = camera(scene)
    sensor = {
        "type": "perspective",
        "fov_axis": "y",
        "fov": fov,
        "near_clip": NEAR_CLIP,
        "far_clip": FAR_CLIP,
        # columns: -right (Mitsuba's image-left axis), up, forward; see camera().
        "to_world": mi.ScalarTransform4f(frame_matrix(mul(right, -1.0), up, f, eye)),
        "sampler": {"type": "independent", "sample_count": 1},
        "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"},
                 "pixel_format": "rgb", "component_format": "float32"},
    }
    d = {"type": "scene",
         # Direct lighting: the camera ray and one shadow ray towards the one point light. No BSDF
         # samples: they could never hit a point light, and would only cost rays.
         "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0},
         "sensor": sensor}

    lights = scene["lights"]
    if len(lights) != 1:
        raise SceneError(f"{path}: {len(lights)} lights; the translation takes exactly one "
                         "(Mitsuba's direct integrator picks one light at random per emitter sample, "
                         "which at 1 spp is noise, not vkray's sum over lights)")
    ref = reference_point(scene, look_at)
    for i, light in enumerate(lights):
        extra = set(light) - {"pos", "color", "intensity", "attenuate", "comment"}
        if extra:
            raise SceneError(f"{path}: lights[{i}]: unsupported keys {sorted(extra)}")
        d0 = length(sub(light["pos"], ref))
        # vkray: radiance at a Lambert point = color·cos·I·lightColor/(attenuate·d).
        # Mitsuba: color/π · cos · I_m/d². Equal at d = d0 when I_m = π·I·d0/attenuate.
        scale_ = math.pi * float(light["intensity"]) * d0 / float(light["attenuate"])
        d[f"light_{i}"] = {"type": "point", "position": light["pos"],
                           "intensity": {"type": "rgb", "value": [c * scale_ for c in light["color"]]}}
        notes.append(f"light {i}: Mitsuba intensity pi*{light['intensity']}*{d0:.2f}/{light['attenuate']} "
                     f"= {scale_:.1f} (x colour), equal to vkray's at d0 = {d0:.2f} "
                     f"(distance to {[round(x, 3) for x in ref]})")

    for i, o in enumerate(scene["objects"]):
        where = f"{path}: objects[{i}] ({o.get('type')})"
        t = o.get("type")
        is_plane = t == "plane"
        refl = material_of(o, where, vk, is_plane)
        if t == "plane":
            d[f"obj_{i}"] = plane(mi, o, where, refl)
        elif t == "sphere":
            if o.get("bounce") not in (None, False) and not isinstance(o.get("bounce"), dict):
                raise SceneError(f"{where}: bad bounce")
            d[f"obj_{i}"] = {"type": "sphere", "center": o["center"], "radius": float(o["radius"]),
                             "bsdf": twosided_diffuse(refl)}
        elif t == "mesh":
            rel = o.get("objFile", o.get("objfile"))
            if rel is None:
                raise SceneError(f"{where}: no objFile")
            s = float(o.get("scale", 1.0))
            off = o.get("offset", [0.0, 0.0, 0.0])
            # vkray: vertex = v·scale + offset (src/scene/obj.rs), i.e. translate(offset)·scale(s).
            m = [[s, 0, 0, off[0]], [0, s, 0, off[1]], [0, 0, s, off[2]], [0, 0, 0, 1]]
            # face_normals: vkray shades triangles flat (it ignores vn lines and never smooths).
            d[f"obj_{i}"] = {"type": "obj", "filename": resolve_obj(path, rel), "face_normals": True,
                             "to_world": mi.ScalarTransform4f(m), "bsdf": twosided_diffuse(refl)}
        else:
            raise SceneError(f"{where}: object type {t!r} is not supported by the Mitsuba translation")
    return d, notes


# ---------------------------------------------------------------- Mitsuba child processes
def import_mitsuba(variant):
    import mitsuba as mi
    import drjit as dr
    mi.set_variant(variant)
    return mi, dr


def write_png(mi, img, out):
    # vkray writes linear colour clamped to [0, 1] with no gamma curve: so does this (Mitsuba's
    # default PNG output would apply the sRGB curve).
    bmp = mi.Bitmap(img).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8, srgb_gamma=False)
    tmp = out + ".tmp.png"
    bmp.write(tmp)
    os.replace(tmp, out)


def render_once(mi, dr, scene, seed=0):
    img = mi.render(scene, spp=1, seed=seed)
    dr.eval(img)
    dr.sync_thread()
    return img


def cmd_whole(a):
    t0 = time.perf_counter()
    mi, dr = import_mitsuba(a.variant)
    t1 = time.perf_counter()
    d, _ = translate(mi, a.scene, a.width, a.height)
    t2 = time.perf_counter()
    scene = mi.load_dict(d)
    t3 = time.perf_counter()
    img = render_once(mi, dr, scene)
    t4 = time.perf_counter()
    write_png(mi, img, a.out)
    t5 = time.perf_counter()
    print("PHASES " + json.dumps({"import": t1 - t0, "translate": t2 - t1,
                                  "load": t3 - t2, "render": t4 - t3, "write": t5 - t4}), flush=True)


def cmd_steady(a):
    mi, dr = import_mitsuba(a.variant)
    d, _ = translate(mi, a.scene, a.width, a.height)
    scene = mi.load_dict(d)
    render_once(mi, dr, scene, seed=0)  # warm-up: JIT compile (or kernel-cache load)
    frames = []
    for i in range(a.frames):
        t = time.perf_counter()
        render_once(mi, dr, scene, seed=i + 1)
        frames.append(time.perf_counter() - t)
    print("FRAMES " + json.dumps(frames), flush=True)


def cmd_variant(a):
    for v in ("llvm_ad_rgb", "scalar_rgb"):
        r = subprocess.run([sys.executable, "-c",
                            "import mitsuba as mi, drjit as dr\n"
                            f"mi.set_variant({v!r})\n"
                            "x = mi.Float(20.0) + 1.0\n"
                            "dr.eval(x)\n"
                            "assert '21' in str(x)\n"],
                           capture_output=True, text=True)
        if r.returncode == 0:
            print(v)
            return
        print(f"variant {v} does not work here: {r.stderr.strip().splitlines()[-1:]}", file=sys.stderr)
    sys.exit("no Mitsuba variant works")


def cmd_translate(a):
    import mitsuba as mi
    mi.set_variant(a.variant)
    d, notes = translate(mi, a.scene, a.width, a.height)
    print(d)
    for n in notes:
        print("note:", n)


# ---------------------------------------------------------------- the comparison
def spread(v):
    v = sorted(v)
    return {"median": statistics.median(v), "min": v[0], "max": v[-1], "n": len(v)}


def fmt_spread(s, scale, unit, digits):
    """A median with its range: `1.234 s (1.200–1.300)`; one run: the median alone."""
    if s is None:
        return "—"
    f = lambda x: f"{x * scale:.{digits}f}"
    if s["min"] == s["max"]:
        return f"{f(s['median'])} {unit}"
    return f"{f(s['median'])} {unit} ({f(s['min'])}–{f(s['max'])})"


def fmt_s(s):
    return fmt_spread(s, 1, "s", 3)


def fmt_ms(s):
    return fmt_spread(s, 1e3, "ms", 1)


def ratio(a, b):
    if a is None or b is None:
        return "—"
    r = a["median"] / b["median"]
    # ~ where the two ranges overlap: the ratio is within the noise.
    noise = " ~" if not (a["max"] < b["min"] or b["max"] < a["min"]) else ""
    return f"{r:.2f}×{noise}"


def log(msg):
    print(f"[side-by-side {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


PHASE_RE = re.compile(r"([a-z][a-z+ ]*?) ([0-9.]+) s")


def run_vkray_render(vkray, scene, out, w, h, backend):
    cmd = [vkray, "render", scene, "-o", out, "--width", str(w), "--height", str(h), "--backend", backend, "--timings"]
    t = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if r.returncode != 0:
        raise RuntimeError(f"{shlex.join(cmd)} failed:\n{r.stderr}")
    phases = {}
    for line in r.stderr.splitlines():
        if "timings:" in line:
            body = line.split("timings:", 1)[1].split(";", 1)[0]
            phases = {k.strip(): float(v) for k, v in PHASE_RE.findall(body)}
    return wall, phases


def run_mitsuba_whole(py, variant, scene, out, w, h):
    cmd = [py, os.path.abspath(__file__), "whole", "--variant", variant, "--scene", scene, "--out", out,
           "--width", str(w), "--height", str(h)]
    t = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if r.returncode != 0:
        raise RuntimeError(f"{shlex.join(cmd)} failed:\n{r.stderr}")
    phases = json.loads(next(l for l in r.stdout.splitlines() if l.startswith("PHASES "))[7:])
    # What the child could not time itself: starting the interpreter (and this script's own stdlib
    # imports and argument parsing), and exiting (Dr.Jit's shutdown included).
    phases = {"python start+exit": wall - sum(phases.values()), **phases}
    return wall, phases


def run_mitsuba_steady(py, variant, scene, w, h, frames):
    cmd = [py, os.path.abspath(__file__), "steady", "--variant", variant, "--scene", scene,
           "--width", str(w), "--height", str(h), "--frames", str(frames)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{shlex.join(cmd)} failed:\n{r.stderr}")
    return json.loads(next(l for l in r.stdout.splitlines() if l.startswith("FRAMES "))[7:])


def run_vkray_bench(vkray, scene, w, h, out_dir, flags):
    os.makedirs(out_dir, exist_ok=True)
    cmd = [vkray, "bench", *flags, "--quiet", "--width", str(w), "--height", str(h), "--out", out_dir, scene]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{shlex.join(cmd)} failed:\n{r.stderr}")
    rows = {}
    with open(os.path.join(out_dir, "bench.csv"), newline="") as f:
        for row in csv.DictReader(f):
            if row["kind"] != "time":
                continue
            med = float(row["seconds"])
            lo = float(row["seconds_min"]) if row.get("seconds_min") else med
            hi = float(row["seconds_max"]) if row.get("seconds_max") else med
            rows[row["backend_or_group"]] = {"median": med, "min": lo, "max": hi, "n": None}
    gpu = rows.get("GPU")
    cpu_rows = [(int(m.group(1)), v) for k, v in rows.items() if (m := re.match(r"CPU, (\d+) threads?$", k))]
    cpu = max(cpu_rows, key=lambda kv: kv[0])[1] if cpu_rows else None
    return cpu, gpu, shlex.join(cmd)


def median_phases(list_of_dicts):
    keys = []
    for d in list_of_dicts:
        for k in d:
            if k not in keys:
                keys.append(k)
    return {k: statistics.median([d[k] for d in list_of_dicts if k in d]) for k in keys}


def phases_text(p, keys=None):
    items = [(k, v) for k, v in p.items() if (keys is None or k in keys)]
    return ", ".join(f"{k} {v:.3f}" for k, v in items)


def count_triangles(scene_path):
    with open(scene_path) as f:
        scene = json.load(f)
    n = 0
    for o in scene["objects"]:
        if o.get("type") == "mesh":
            p = resolve_obj(scene_path, o.get("objFile", o.get("objfile")))
            with open(p, "rb") as fh:
                for line in fh:
                    if line.startswith(b"f "):
                        n += len(line.split()) - 3
    return n


def thumbnails(py, variant, pairs, width):
    """Small copies (width px wide) of each (source, dest), resampled by Mitsuba's Bitmap."""
    code = (
        "import sys, json, mitsuba as mi\n"
        "mi.set_variant('scalar_rgb')\n"
        "w = int(sys.argv[1])\n"
        "for src, dst in json.loads(sys.argv[2]):\n"
        "    b = mi.Bitmap(src).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32, srgb_gamma=False)\n"
        "    h = max(1, round(b.height() * w / b.width()))\n"
        "    if b.width() > w:\n"
        "        b = b.resample([w, h])\n"
        "    b.convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8, srgb_gamma=False).write(dst)\n"
    )
    subprocess.run([py, "-c", code, str(width), json.dumps(pairs)], check=True)


def host_info():
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return os.cpu_count(), model


def cmd_run(a):
    py = sys.executable
    w, h = a.width, a.height
    work = a.work
    os.makedirs(work, exist_ok=True)
    os.makedirs(a.images, exist_ok=True)
    bench_flags = a.bench_flags.split()
    import mitsuba  # the version only; the renders run in children
    mitsuba_version = mitsuba.__version__
    try:
        import drjit
        drjit_version = drjit.__version__
    except Exception:
        drjit_version = "?"
    info = subprocess.run([a.vkray, "info"], capture_output=True, text=True).stdout.splitlines()
    device = re.sub(r"^\d+:\s*", "", info[0]) if info else "no Vulkan device"
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                               text=True).stdout.strip()
        if dirty:
            commit += " (with uncommitted changes)"
    except Exception:
        commit = "unknown"
    ncpu, cpu_model = host_info()
    started = time.time()
    results = []
    for scene in a.scenes:
        name = os.path.splitext(os.path.basename(scene))[0]
        log(f"{scene}: translating")
        import mitsuba as mi
        mi.set_variant(a.variant)
        _, notes = translate(mi, scene, w, h)
        tris = count_triangles(scene)
        vk_png = {b: os.path.join(work, f"{name}-vkray-{b}.png") for b in ("cpu", "gpu")}
        mi_png = os.path.join(work, f"{name}-mitsuba.png")
        # Warm-up, one of each, not counted: vkray's lavapipe compiles its shaders into Mesa's disk
        # cache and Mitsuba's LLVM JIT its kernels into Dr.Jit's; both caches stay warm after this.
        log(f"{scene}: warm-up (vkray cpu, Mitsuba, vkray gpu)")
        first = {"vkray cpu": run_vkray_render(a.vkray, scene, vk_png["cpu"], w, h, "cpu")[0],
                 "mitsuba": run_mitsuba_whole(py, a.variant, scene, mi_png, w, h)[0],
                 "vkray gpu": run_vkray_render(a.vkray, scene, vk_png["gpu"], w, h, "gpu")[0]}
        walls = {"vkray cpu": [], "mitsuba": [], "vkray gpu": []}
        phases = {"vkray cpu": [], "mitsuba": [], "vkray gpu": []}
        for r in range(a.repeats):
            log(f"{scene}: whole process, round {r + 1}/{a.repeats}")
            # Alternated, so that each sees the same machine state.
            for key in ("vkray cpu", "mitsuba", "vkray gpu"):
                if key == "mitsuba":
                    wall, ph = run_mitsuba_whole(py, a.variant, scene, mi_png, w, h)
                else:
                    wall, ph = run_vkray_render(a.vkray, scene, vk_png[key.split()[1]], w, h, key.split()[1])
                walls[key].append(wall)
                phases[key].append(ph)
        if bench_flags == ["skip"]:
            vk_cpu_frame, vk_gpu_frame, bench_cmd = None, None, "skipped (VKRAY_BENCH_FLAGS=skip)"
        else:
            log(f"{scene}: steady frame, vkray bench")
            vk_cpu_frame, vk_gpu_frame, bench_cmd = run_vkray_bench(a.vkray, scene, w, h,
                                                                    os.path.join(work, f"bench-{name}"), bench_flags)
        log(f"{scene}: steady frame, Mitsuba ({a.frames} frames after a warm-up)")
        mi_frames = run_mitsuba_steady(py, a.variant, scene, w, h, a.frames)
        cmp = subprocess.run([a.vkray, "compare", vk_png["cpu"], mi_png], capture_output=True, text=True)
        compare = (cmp.stdout + cmp.stderr).strip().replace("\n", "; ")
        thumbs = {"vkray": os.path.join(a.images, f"mitsuba-{name}-vkray.png"),
                  "mitsuba": os.path.join(a.images, f"mitsuba-{name}-mitsuba.png")}
        thumbnails(py, a.variant, [[vk_png["cpu"], thumbs["vkray"]], [mi_png, thumbs["mitsuba"]]], a.thumb_width)
        results.append({
            "scene": scene, "name": name, "triangles": tris, "notes": notes, "first": first,
            "whole": {k: spread(v) for k, v in walls.items()},
            "phases": {k: median_phases(v) for k, v in phases.items()},
            "frame": {"mitsuba": spread(mi_frames), "vkray cpu": vk_cpu_frame, "vkray gpu": vk_gpu_frame},
            "mitsuba_frames": mi_frames, "bench_cmd": bench_cmd, "compare": compare, "thumbs": thumbs,
        })
        with open(os.path.join(work, "results.json"), "w") as f:
            json.dump(results, f, indent=1)
    took = time.time() - started
    md = report(a, results, dict(mitsuba_version=mitsuba_version, drjit_version=drjit_version, device=device,
                                 commit=commit, ncpu=ncpu, cpu_model=cpu_model, took=took))
    with open(a.doc, "w") as f:
        f.write(md)
    log(f"wrote {a.doc} ({took:.0f} s)")
    print(md)


def report(a, results, env):
    w, h = a.width, a.height
    doc_dir = os.path.dirname(os.path.abspath(a.doc))
    lines = []
    p = lines.append
    p("# vkray and Mitsuba 3, side by side")
    p("")
    p(f"Generated by `scripts/mitsuba_side_by_side.sh` ({time.strftime('%Y-%m-%d', time.gmtime())}, "
      f"{env['took'] / 60:.1f} min). Not run in CI.")
    p("")
    p(f"- Host: {env['ncpu']} cores, {env['cpu_model']}.")
    p(f"- Mitsuba {env['mitsuba_version']} (Dr.Jit {env['drjit_version']}, from PyPI), variant `{a.variant}`"
      + (f", libLLVM `{a.libllvm}`" if a.libllvm and a.variant.startswith("llvm") else "") + ".")
    p(f"- vkray commit {env['commit']}; binary `{a.vkray_label or a.vkray}` (run from a copy taken at the start).")
    p(f"- Vulkan device for vkray's GPU backend: {env['device']}.")
    p(f"- {w}×{h}, 1 sample per pixel, one point light, hard shadows, direct lighting only.")
    p("")
    p("Scenes: the scanned bunny on a checkered floor (`scenes/bunny.json`) and its Loop subdivisions "
      "from `scripts/scale.sh` (`bunny-1m` is the first 10⁶ faces of the 1.78M-triangle subdivision, "
      "a bunny with holes, for a mesh of exactly 10⁶ triangles), and `scenes/bounce.json` (frame 0), a plane and three spheres in the "
      "COS 426 format with the assignment's fixed, rotated camera. The course's own scenes in "
      "`../shared/cos426` all have mirror or glass objects and two or more lights, which the "
      "translation does not do (it stops with an error that names what it met).")
    p("")
    p("Whole process: wall time of a fresh process, start to PNG, median of "
      f"{a.repeats} (fastest–slowest in brackets), after one uncounted warm-up run of each (so "
      "lavapipe's shaders are in Mesa's disk cache and Mitsuba's kernels in Dr.Jit's). "
      "vkray: `vkray render SCENE -o OUT.png --width W --height H --backend cpu|gpu --timings`; "
      "Mitsuba: a new `python` that imports `mitsuba`, sets the variant, translates the vkray scene "
      "(`scripts/mitsuba_side_by_side.py`), `mi.load_dict` (OBJ parse + BVH build), `mi.render` "
      "(JIT compile from the warm kernel cache, then the render), and writes the PNG. The runs alternate "
      "(vkray CPU, Mitsuba, vkray GPU, and again) so that each sees the same machine state.")
    p("")
    p(f"Steady frame: one frame in a running renderer after a warm-up frame. Mitsuba: median of "
      f"{a.frames} `mi.render` calls in one process, each followed by `dr.eval` and `dr.sync_thread` "
      "so that the frame is finished. vkray: `vkray bench` (its rows with kind=time in bench.csv), "
      "CPU backend on all threads and the GPU backend. Phases are medians over the timed runs; "
      "vkray's come from `--timings`. Ratios are vkray's time over Mitsuba's from medians "
      "(above 1: vkray is slower); ~ marks a ratio within the noise (the two ranges overlap).")
    p("")
    p("## Summary")
    p("")
    p("vkray's time over Mitsuba's (below 1: vkray is faster), from the tables below.")
    p("")
    p("| scene | triangles | whole process: Mitsuba | vkray CPU | vkray GPU | steady frame: Mitsuba | vkray CPU | vkray GPU |")
    p("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in results:
        mw, mf = r["whole"]["mitsuba"], r["frame"]["mitsuba"]
        cells = [fmt_s(mw)] + [f"{ratio(r['whole'][k], mw)}" for k in ("vkray cpu", "vkray gpu")]
        cells += [fmt_ms(mf)] + [f"{ratio(r['frame'][k], mf)}" for k in ("vkray cpu", "vkray gpu")]
        tris = f"{r['triangles']:,}" if r["triangles"] else "—"
        p(f"| `{r['name']}` | {tris} | " + " | ".join(cells) + " |")
    p("")
    for r in results:
        p(f"## `{r['scene']}` ({r['triangles']:,} triangles)" if r["triangles"] else f"## `{r['scene']}`")
        p("")
        p("| renderer | whole process | phases (s) | steady frame | first run | vkray / Mitsuba, whole | vkray / Mitsuba, frame |")
        p("| --- | ---: | --- | ---: | ---: | ---: | ---: |")
        mw, mf = r["whole"]["mitsuba"], r["frame"]["mitsuba"]
        for key, label in (("mitsuba", f"Mitsuba `{a.variant}`"), ("vkray cpu", f"vkray CPU ({env['ncpu']} threads)"),
                           ("vkray gpu", "vkray GPU (lavapipe)" if "llvmpipe" in env["device"] else "vkray GPU")):
            ph = r["phases"][key]
            if key == "mitsuba":
                ph = {"python start+exit": ph.get("python start+exit", 0), "import": ph.get("import", 0),
                      "load": ph.get("translate", 0) + ph.get("load", 0), "render": ph.get("render", 0),
                      "write": ph.get("write", 0)}
            whole_r = "—" if key == "mitsuba" else ratio(r["whole"][key], mw)
            frame_r = "—" if key == "mitsuba" else ratio(r["frame"][key], mf)
            p(f"| {label} | {fmt_s(r['whole'][key])} | {phases_text(ph)} | {fmt_ms(r['frame'][key])} | "
              f"{r['first'][key]:.2f} s | {whole_r} | {frame_r} |")
        p("")
        p(f"Mitsuba's load includes the translation (a JSON read); its render phase is the first "
          f"frame, JIT included. vkray's steady frames: `{r['bench_cmd']}`. "
          f"`vkray compare` of the two full-size images: {r['compare']}.")
        for n in r["notes"]:
            p(f"Translation: {n}.")
        p("")
        tv = os.path.relpath(r["thumbs"]["vkray"], doc_dir)
        tm = os.path.relpath(r["thumbs"]["mitsuba"], doc_dir)
        p("| vkray (CPU backend) | Mitsuba |")
        p("| --- | --- |")
        p(f"| ![vkray]({tv}) | ![Mitsuba]({tm}) |")
        p("")
    p("## What differs between the two renders")
    p("")
    p("The two images show the same view of the same geometry, but they are not the same picture, "
      "and the timings compare two renderers doing nearly, not exactly, the same work:")
    p("")
    p("- **BSDF.** vkray shades the assignment's Phong model: a Lambert term plus "
      "`specular · max(0, R·V)^shininess`. Mitsuba renders a two-sided `diffuse` BSDF with the same "
      "base colour and no specular lobe, so vkray's highlights (on the bunny, on the spheres) are "
      "missing in Mitsuba's image. The two-sided wrapper matches vkray's normal turned towards the ray.")
    p("- **Light falloff.** vkray's point light falls off as 1/(attenuate·d) (the assignment's model); "
      "Mitsuba's `point` emitter as 1/d², and its diffuse BSDF divides by π. The translation sets "
      "Mitsuba's intensity to π·intensity·d₀/attenuate, with d₀ the light's distance to the camera's "
      "look-at point (for the assignment's fixed camera: the centroid of the spheres and mesh offsets), "
      "so the two agree at that distance; nearer surfaces come out brighter in Mitsuba and farther ones "
      "(the far floor) darker.")
    p("- **Checkerboard.** vkray's plane checker (tiles of `checkerSize`, dark tiles at 0.5× the colour, "
      "in the plane's own frame, 1e-3 tile offset) is Mitsuba's `checkerboard` texture on the "
      "rectangle's uv with a `to_uv` that gives the same tiles, phase and colours. Its tile edges differ "
      "by float32 uv rounding (about 1e-3 units near the camera) and Mitsuba's pixel jitter.")
    p("- **Geometry.** vkray's planes are infinite; Mitsuba's stand-in is a "
      f"{2 * PLANE_HALF_SIZE:.0e}-unit square `rectangle`, so far off near the horizon a sliver may differ "
      "(below a pixel here). The mesh, sphere and camera are the same: the mesh's to_world is "
      "translate(offset)·scale(scale) as vkray's v·scale + offset, flat-shaded (`face_normals`: vkray "
      "ignores vertex normals, Mitsuba would otherwise smooth them), and the sensor mirrors Mitsuba's "
      "look-at x axis because vkray's camera puts up×forward on the image's right.")
    p("- **Pixel sampling.** vkray traces each pixel's centre; Mitsuba's `independent` sampler jitters the "
      "one sample within the pixel (box filter), so edges are noisy in Mitsuba's image.")
    p("- **Shadow epsilons.** vkray starts shadow (and camera) rays at t > 1e-3 and counts blockers with "
      "1e-3 < t < d; Mitsuba offsets spawned rays by an amount relative to the hit point's magnitude and "
      "the sensor's near clip is set to 1e-3. Shadow terminators on the bunny can differ by a pixel.")
    p("- **Tone mapping.** Both write linear colour clamped to [0, 1] and quantised to 8 bits, no sRGB "
      "curve (vkray follows the assignment; Mitsuba's PNG is converted with `srgb_gamma=False`, where "
      "its default would apply the sRGB curve).")
    p("- **Work per pixel.** Both trace one camera ray and one shadow ray per light (`direct` with "
      "`emitter_samples` 1 and `bsdf_samples` 0). Mitsuba also samples its pixel position and carries "
      "an RGB throughput and MIS machinery that a point light never uses.")
    p("- **Whole process.** Mitsuba's includes starting Python and importing Mitsuba and Dr.Jit "
      "(\"python start+exit\", the wall time the child could not time itself, and \"import\" above), loading libLLVM and JIT-compiling the render kernel "
      "(in its render phase; with a warm Dr.Jit kernel cache this is a cache load). vkray's is a "
      "native binary: scene parse and OBJ load, flatten and BVH build, and on the GPU backend Vulkan "
      "device creation, upload and pipeline creation (lavapipe's shader compile comes from Mesa's disk "
      "cache after the warm-up run). Both include writing the PNG. The \"first run\" column is the "
      "uncounted warm-up run, for scale.")
    p("- **BVH.** Mitsuba's LLVM variant traces through Embree's BVH (built in `load_dict`); vkray "
      "through its own (obvhs PLOC, 32-byte nodes) on both backends.")
    p("")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub_ = ap.add_subparsers(dest="mode", required=True)

    def common(p_, out=False):
        p_.add_argument("--variant", default="llvm_ad_rgb")
        p_.add_argument("--scene", required=True)
        p_.add_argument("--width", type=int, default=1280)
        p_.add_argument("--height", type=int, default=720)
        if out:
            p_.add_argument("--out", required=True)

    common(sub_.add_parser("whole"), out=True)
    s = sub_.add_parser("steady")
    common(s)
    s.add_argument("--frames", type=int, default=5)
    common(sub_.add_parser("translate"))
    sub_.add_parser("variant")
    r = sub_.add_parser("run")
    r.add_argument("--vkray", required=True)
    r.add_argument("--vkray-label", default="", help="the binary's name in the report (default: --vkray)")
    r.add_argument("--variant", required=True)
    r.add_argument("--libllvm", default="")
    r.add_argument("--width", type=int, default=1280)
    r.add_argument("--height", type=int, default=720)
    r.add_argument("--repeats", type=int, default=3)
    r.add_argument("--frames", type=int, default=5)
    r.add_argument("--bench-flags", default="--quick --backends-only")
    r.add_argument("--work", default="target/mitsuba-side-by-side")
    r.add_argument("--doc", default="docs/bench/mitsuba.md")
    r.add_argument("--images", default="docs/bench")
    r.add_argument("--thumb-width", type=int, default=320)
    r.add_argument("scenes", nargs="+")
    a = ap.parse_args()
    try:
        {"whole": cmd_whole, "steady": cmd_steady, "variant": cmd_variant, "translate": cmd_translate,
         "run": cmd_run}[a.mode](a)
    except SceneError as e:
        sys.exit(f"mitsuba_side_by_side: {e}")


if __name__ == "__main__":
    main()
