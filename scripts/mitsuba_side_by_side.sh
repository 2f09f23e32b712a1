#!/usr/bin/env bash
# vkray against Mitsuba 3 on the same scenes, same machine, same hour: renders each scene below
# with vkray (CPU backend on all threads, and the GPU backend, i.e. lavapipe here) and with
# Mitsuba 3 (`llvm_ad_rgb`, else `scalar_rgb`) through a translation of the vkray scene
# (scripts/mitsuba_side_by_side.py), and times, alternating the two: the whole process (start to
# PNG, median of 3 after a warm-up run) and the steady frame in a running renderer (Mitsuba:
# median of 5 `mi.render` calls; vkray: `vkray bench --quick --backends-only`). Writes
# docs/bench/mitsuba.md with the figures and both images side by side
# (docs/bench/mitsuba-<scene>-{vkray,mitsuba}.png, 320 px wide).
#
# Not run in CI. The first run makes a Python venv in target/mitsuba-venv and pip-installs Mitsuba
# (about 100 MB from PyPI) and, as root, apt-installs libllvm19 if LLVM 19 is missing. At
# 1280×720 on two cores it takes about 5 minutes (half of it the 1.78M-triangle bunny); the
# first run adds the pip install (under a minute).
#
#     scripts/mitsuba_side_by_side.sh                  # 1280×720, the scenes below
#     W=320 H=240 REPEATS=1 FRAMES=2 scripts/mitsuba_side_by_side.sh   # a quick look
#     VKRAY=target/release/vkray SCENES="scenes/bunny.json" scripts/mitsuba_side_by_side.sh
#
# Settings (environment): W, H (1280, 720); REPEATS (whole-process runs, 3); FRAMES (Mitsuba's
# steady frames, 5); VKRAY (the vkray binary; default: cargo build --release, then
# target/release/vkray); SCENES (space-separated, overrides the list below); VKRAY_BENCH_FLAGS
# ("--quick --backends-only"; "skip" leaves vkray's steady frame out); OUT_MD
# (docs/bench/mitsuba.md); MITSUBA_VARIANT (forces a variant).
set -euo pipefail
cd "$(dirname "$0")/.."

# The scenes: the bunny at three sizes on a checkered floor (one light), and a plane-and-spheres
# scene in the COS 426 format (the assignment's fixed camera, one light, Lambert and Phong only).
# The COS 426 course scenes in ../shared/cos426 all have mirror or glass objects, which the
# translation does not do, so the plane-and-spheres scene is vkray's own scenes/bounce.json
# (frame 0, where no sphere is raised).
DEFAULT_SCENES=(
  scenes/bunny.json            # 27,864 triangles
  target/scale/bunny-2.json    # 445,824 triangles (scripts/scale.sh)
  target/scale/bunny-1m.json   # 1,000,000 triangles: the first 10^6 faces of bunny-3 (holes where the rest was)
  target/scale/bunny-3.json    # 1,783,296 triangles (scripts/scale.sh)
  scenes/bounce.json           # plane + 3 spheres, COS 426 fixed camera
)
if [ -n "${SCENES:-}" ]; then read -r -a SCENE_LIST <<<"$SCENES"; else SCENE_LIST=("${DEFAULT_SCENES[@]}"); fi

W=${W:-1280}
H=${H:-720}
REPEATS=${REPEATS:-3}
FRAMES=${FRAMES:-5}
OUT_MD=${OUT_MD:-docs/bench/mitsuba.md}
VKRAY_BENCH_FLAGS=${VKRAY_BENCH_FLAGS:---quick --backends-only}
MITSUBA_VERSION=3.9.1   # the version this script was written against (pip, PyPI); drjit 1.5.0 came with it
VENV=target/mitsuba-venv
WORK=target/mitsuba-side-by-side

say() { echo "mitsuba_side_by_side: $*" >&2; }

# --- vkray
if [ -z "${VKRAY:-}" ]; then
  cargo build --release --quiet --bin vkray
  VKRAY=target/release/vkray
fi
[ -x "$VKRAY" ] || { say "VKRAY=$VKRAY is not an executable"; exit 1; }
# Run a private copy: a rebuild of $VKRAY during the run would otherwise swap binaries mid-way
# (and `vkray bench` re-executes itself for its whole-process runs).
mkdir -p "$WORK"
cp "$VKRAY" "$WORK/vkray"
VKRAY_LABEL=$VKRAY
VKRAY=$WORK/vkray
bench_help=$("$VKRAY" bench --help)
if [ "$VKRAY_BENCH_FLAGS" != skip ] && [[ "$VKRAY_BENCH_FLAGS" == *--backends-only* ]] \
   && [[ "$bench_help" != *--backends-only* ]]; then
  say "$VKRAY_LABEL bench has no --backends-only (rebuild vkray); VKRAY_BENCH_FLAGS=--quick runs the full"
  say "quick bench instead (slow on the big meshes: it includes a render without the BVH),"
  say "VKRAY_BENCH_FLAGS=skip leaves vkray's steady frame out"
  exit 1
fi

# --- scenes: the subdivided bunnies come from scripts/scale.sh's recipe if they are missing
for s in "${SCENE_LIST[@]}"; do
  [ -f "$s" ] && continue
  if [ "$s" = target/scale/bunny-1m.json ]; then
    [ -f target/scale/bunny-3.obj ] || { say "$s needs target/scale/bunny-3.obj: run scripts/scale.sh first"; exit 1; }
    say "$s is missing: making it from the first 10^6 faces of target/scale/bunny-3.obj"
    awk '/^f / { if (++n > 1000000) exit } { print }' target/scale/bunny-3.obj > target/scale/bunny-1m.obj
    sed -e "s#objects/bunny.obj#bunny-1m.obj#" scenes/bunny.json > "$s"
    continue
  fi
  if [[ "$s" =~ ^target/scale/bunny-([1-3])\.json$ ]]; then
    l=${BASH_REMATCH[1]}
    say "$s is missing: making it as scripts/scale.sh does (examples/subdivide, level $l)"
    mkdir -p target/scale
    cargo build --release --quiet --example subdivide
    [ -f "target/scale/bunny-$l.obj" ] || ./target/release/examples/subdivide scenes/objects/bunny.obj "$l" "target/scale/bunny-$l.obj" 2>/dev/null
    sed -e "s#objects/bunny.obj#bunny-$l.obj#" scenes/bunny.json > "$s"
  else
    say "scene $s does not exist"; exit 1
  fi
done

# --- Mitsuba in a private venv
if [ ! -x "$VENV/bin/python" ]; then
  say "making $VENV and installing mitsuba==$MITSUBA_VERSION from PyPI"
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet --disable-pip-version-check "mitsuba==$MITSUBA_VERSION"
fi
"$VENV/bin/python" -c 'import mitsuba' 2>/dev/null || "$VENV/bin/pip" install --quiet --disable-pip-version-check "mitsuba==$MITSUBA_VERSION"

# libLLVM for Dr.Jit's LLVM backend: LLVM 19 if there, else install it (root, apt), else any other.
find_llvm() {
  local c
  for c in /usr/lib/x86_64-linux-gnu/libLLVM.so.19* /usr/lib/x86_64-linux-gnu/libLLVM-19.so* \
           /usr/lib/llvm-19/lib/libLLVM.so* /usr/lib/x86_64-linux-gnu/libLLVM*.so* /usr/lib/llvm-*/lib/libLLVM*.so*; do
    [ -f "$c" ] && { echo "$c"; return 0; }
  done
  return 1
}
if [ -z "${DRJIT_LIBLLVM_PATH:-}" ]; then
  if ! ls /usr/lib/x86_64-linux-gnu/libLLVM.so.19* /usr/lib/x86_64-linux-gnu/libLLVM-19.so* >/dev/null 2>&1 \
     && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    say "installing libllvm19 (apt) for Mitsuba's LLVM variant"
    apt-get install -y -q libllvm19 >/dev/null 2>&1 || say "apt-get install libllvm19 failed; trying another libLLVM"
  fi
  DRJIT_LIBLLVM_PATH=$(find_llvm || true)
fi
if [ -n "$DRJIT_LIBLLVM_PATH" ]; then export DRJIT_LIBLLVM_PATH; else unset DRJIT_LIBLLVM_PATH; fi
if [ -n "${MITSUBA_VARIANT:-}" ]; then
  variant=$MITSUBA_VARIANT
else
  variant=$("$VENV/bin/python" scripts/mitsuba_side_by_side.py variant)
fi
say "Mitsuba variant $variant (DRJIT_LIBLLVM_PATH=${DRJIT_LIBLLVM_PATH:-none}); vkray $VKRAY_LABEL; ${W}x$H"

bench_flags=$VKRAY_BENCH_FLAGS
mkdir -p "$WORK" "$(dirname "$OUT_MD")"
exec "$VENV/bin/python" scripts/mitsuba_side_by_side.py run \
  --vkray "$VKRAY" --vkray-label "$VKRAY_LABEL" --variant "$variant" --libllvm "${DRJIT_LIBLLVM_PATH:-}" \
  --width "$W" --height "$H" --repeats "$REPEATS" --frames "$FRAMES" \
  "--bench-flags=$bench_flags" --work "$WORK" --doc "$OUT_MD" --images "$(dirname "$OUT_MD")" \
  "${SCENE_LIST[@]}" >/dev/null
