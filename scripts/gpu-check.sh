#!/usr/bin/env bash
# Issue 23 item 6: what a first machine with a real GPU should report, in one file to send back.
#
#   scripts/gpu-check.sh [DEVICE] [REPORT.md]
#
# DEVICE: an index from `vkray info` or part of a device's name (default: the device vkray would
# pick). Prints `vkray info`; runs the whole test suite against that device (VKRAY_TEST_DEVICE;
# not under CI=true, so a test that needs what the machine lacks, such as Mesa 22.3 or Xvfb, says
# SKIPPED instead of failing); renders every COS 426 scene (../shared/cos426, else scenes/) on the
# GPU and with the CPU f64 reference and compares them (the parity bar: <= 0.5 % of pixels off by
# more than 2/255); prints the device compiler's statistics for the kernels (`vkray info
# --kernels`, and on RADV a wave32 bench); runs `vkray bench --quick`. Everything goes to REPORT.md (default
# gpu-check-<host>-<date>.md) as well as the terminal. Needs cargo and the Vulkan loader; the
# validation layers (vulkan-validationlayers, or the Vulkan SDK) for the tests.
set -uo pipefail
cd "$(dirname "$0")/.."
device=${1:-}
report=${2:-gpu-check-$(hostname -s 2>/dev/null || echo host)-$(date +%Y%m%d-%H%M%S).md}
vkray=target/release/vkray
dev_args=()
[ -n "$device" ] && dev_args=(--device "$device")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

section() { printf '\n## %s\n\n' "$1"; }
fence() { echo '```'; cat; echo '```'; }

{
    echo "# vkray GPU check"
    echo
    echo "- date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "- commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (dirty)')"
    echo "- host: $(uname -srm), $(nproc 2>/dev/null || sysctl -n hw.ncpu) CPU threads"
    echo "- device asked for: ${device:-(the device vkray picks)}"

    section "Build"
    cargo build --release 2>&1 | tail -n 3 | fence

    section "vkray info"
    "$vkray" info 2>&1 | fence

    section "The device compiler's statistics for the kernels (vkray info --kernels)"
    # Registers, spills, scratch and occupancy as the driver reports them (docs/real-gpus.md).
    for scene in scenes/default.json scenes/bunny.json; do
        "$vkray" info --kernels "$scene" "${dev_args[@]}" 2>&1
    done | fence
    if "$vkray" info "${dev_args[@]}" 2>/dev/null | grep -q RADV; then
        # RADV compiles compute for wave64; wave32 left the f32 kernel's registers and waves
        # unchanged on navi21/31 (docs/real-gpus.md). Only hardware can say which runs faster.
        section "RADV: the quick bench with compute in wave32 (RADV_PERFTEST=cswave32)"
        if RADV_PERFTEST=cswave32 "$vkray" bench --quick --quiet --out "$scratch/bench32" "${dev_args[@]}" \
            >"$scratch/bench32.log" 2>&1; then
            cat "$scratch/bench32/bench.md"
        else
            fence <"$scratch/bench32.log"
        fi
    fi

    section "Test suite against the device"
    # A per-test list and the summary lines; failures keep their panic message.
    if [ -n "$device" ]; then export VKRAY_TEST_DEVICE="$device"; fi
    env -u CI cargo test 2>&1 | grep -E '^test |^test result|SKIPPED|panicked at|^  left|^ right|differ|^error' | fence

    section "COS 426 scenes: GPU f32 against CPU f64 (the parity bar: <= 0.5 % of pixels off by > 2/255)"
    dir=../shared/cos426
    [ -d "$dir" ] || dir=scenes
    find "$dir" -name '*.json' | sort | while read -r scene; do
        gpu="$scratch/gpu.png" cpu="$scratch/cpu.png"
        if ! g=$("$vkray" render "$scene" -o "$gpu" --backend gpu "${dev_args[@]}" 2>&1); then
            echo "$scene: GPU render failed: $g"
            continue
        fi
        if ! "$vkray" render "$scene" -o "$cpu" --backend cpu --precision f64 --quiet >/dev/null 2>&1; then
            echo "$scene: CPU f64 render failed"
            continue
        fi
        echo "$g" | tail -n 1
        echo "    against CPU f64: $("$vkray" compare "$gpu" "$cpu" 2>&1 | tr '\n' ' ')"
    done | fence

    section "vkray bench --quick"
    if "$vkray" bench --quick --quiet --out "$scratch/bench" "${dev_args[@]}" >"$scratch/bench.log" 2>&1; then
        cat "$scratch/bench/bench.md"
    else
        fence <"$scratch/bench.log"
    fi
} 2>&1 | tee "$report"
echo "report: $report" >&2
