#!/usr/bin/env bash
# Issue 22 on a machine with a ray-tracing GPU: what the device offers, and the render phase of
# four scenes with --accel bvh, hw and hw-exact (1280x720, 3 runs each after a warm-up,
# alternated), with the images compared.
#
#   scripts/ray_query_check.sh [--allow-cpu] [DEVICE]
#
# Run from anywhere after `cargo build --release` (VKRAY names another binary). DEVICE: an index
# from `vkray info` or part of a device's name (default: a GPU before a CPU driver). Stops at
# once, saying why, where there is no loader, driver or GPU (a CPU driver only with
# --allow-cpu: its times say nothing about a GPU) and at the first render that fails; skips,
# saying so, the meshes scripts/scale.sh has not made (target/scale) and --accel hw and hw-exact
# where the device has no ray queries.
set -euo pipefail
export LC_ALL=C
vk_prog=ray_query_check.sh
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=scripts/gpu-bundle/devices.sh
. "$root/scripts/gpu-bundle/devices.sh"
allow_cpu=0 want=""
while (($#)); do
    case $1 in
        --allow-cpu) allow_cpu=1 ;;
        -*) vk_die "unknown option $1 (usage: ray_query_check.sh [--allow-cpu] [DEVICE])" ;;
        *) [[ -z $want ]] || vk_die "one DEVICE only (got \"$want\" and \"$1\")"; want=$1 ;;
    esac
    shift
done
vkray=${VKRAY:-$root/target/release/vkray}
[[ -x $vkray ]] || vk_die "no $vkray: run cargo build --release first (or name a binary in VKRAY)"
cd "$root"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

vk_find_devices "$vkray" "" "$scratch"
vk_choose_device "$want" "$allow_cpu"
dev=$vk_picked
printf '%s\n' "$vk_info_text"
echo "device: $(vk_describe "$dev"); loader: $vk_loader_note; driver: $vk_driver_note"
modes=(bvh)
if vk_has_ray_queries "$dev"; then
    modes+=(hw hw-exact)
else
    echo "skip --accel hw and hw-exact: ${vk_rq[dev]}"
fi
render=(--backend gpu --device "${vk_index[dev]}" --width 1280 --height 720)
phases='upload\+pipeline [0-9.]+ s, render [0-9.]+ s'
for s in scenes/default.json scenes/bunny.json target/scale/bunny-2.json target/scale/bunny-3.json; do
    [[ -f $s ]] || { echo "skip $s (absent: scripts/scale.sh makes it)"; continue; }
    for m in "${modes[@]}"; do "$vkray" render "$s" -o "$scratch/warm.png" --accel "$m" "${render[@]}" --quiet >/dev/null; done
    for r in 1 2 3; do
        for m in "${modes[@]}"; do
            t=$("$vkray" render "$s" -o "$scratch/$m.png" --accel "$m" "${render[@]}" --quiet --timings 2>&1)
            [[ $t =~ $phases ]] || vk_die "$s --accel $m: no timings in vkray's output: $t"
            echo "$s $m run $r: ${BASH_REMATCH[0]}"
        done
    done
    if vk_has_ray_queries "$dev"; then
        echo "$s hw against bvh: $("$vkray" compare "$scratch/bvh.png" "$scratch/hw.png")"
        if cmp -s "$scratch/bvh.png" "$scratch/hw-exact.png"; then
            echo "$s hw-exact: the bvh image, byte for byte"
        else
            echo "$s hw-exact: DIFFERS from bvh: $("$vkray" compare "$scratch/bvh.png" "$scratch/hw-exact.png")"
        fi
    fi
done
