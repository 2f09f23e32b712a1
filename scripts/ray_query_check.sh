#!/usr/bin/env bash
# Issue 22 on a machine with a ray-tracing GPU: what the device offers, and the render phase of
# four scenes with --accel bvh, hw and hw-exact (1280x720, 3 runs each after a warm-up, alternated),
# with the images compared. Run from the project root after `cargo build --release`; the meshes
# come from scripts/scale.sh (target/scale), skipped where absent.
set -euo pipefail
vkray=${VKRAY:-target/release/vkray}
"$vkray" info
out=$(mktemp -d)
for s in scenes/default.json scenes/bunny.json target/scale/bunny-2.json target/scale/bunny-3.json; do
    [ -f "$s" ] || { echo "skip $s (absent)"; continue; }
    for m in bvh hw hw-exact; do "$vkray" render "$s" -o "$out/warm.png" --accel "$m" --backend gpu --width 1280 --height 720 --quiet; done
    for r in 1 2 3; do
        for m in bvh hw hw-exact; do
            t=$("$vkray" render "$s" -o "$out/$m.png" --accel "$m" --backend gpu --width 1280 --height 720 --timings 2>&1 |
                grep -o "upload+pipeline [0-9.]* s, render [0-9.]* s")
            echo "$s $m run $r: $t"
        done
    done
    echo "$s hw against bvh: $("$vkray" compare "$out/bvh.png" "$out/hw.png")"
    cmp -s "$out/bvh.png" "$out/hw-exact.png" && echo "$s hw-exact: the bvh image, byte for byte" || echo "$s hw-exact: DIFFERS from bvh"
done
rm -rf "$out"
