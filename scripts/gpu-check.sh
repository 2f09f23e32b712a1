#!/usr/bin/env bash
# The GPU check on a machine with a real GPU, this repository and cargo (docs/real-gpus.md, "The
# GPU check"); where there is no Rust toolchain, make the bundle elsewhere (scripts/gpu-bundle.sh)
# and run its run.sh there instead: this script is that run plus what needs the repository.
#
#   scripts/gpu-check.sh [--allow-cpu] [--no-tests] [--binary PATH] [--out DIR] [DEVICE]
#
# DEVICE: an index from `vkray info` or part of a device's name (default: a GPU before a CPU
# driver). Builds the release binary (unless --binary names one); stops at once, with one line that says why, where there is
# no loader, no driver or only a CPU driver (unless --allow-cpu: a check on lavapipe is not a GPU
# check); makes a bundle in target/gpu-check-bundle (the COS 426 scenes where ../shared/cos426 or
# VKRAY_COS426_DIR has them, else it says they are skipped) and runs its run.sh on the device
# into DIR (default gpu-check-HOST-DATE): DIR/report.md. Then it adds to the report the whole
# test suite run against that device (VKRAY_TEST_DEVICE, without CI=true, so a test that needs
# what the machine lacks, such as Mesa 22.3 or Xvfb, says SKIPPED; --no-tests leaves it out) and,
# on RADV, the quick bench with compute in wave32. Exit 0: every step passed; 1: a step failed
# (the report says which); 2: the check could not run.
set -euo pipefail
export LC_ALL=C
vk_prog=gpu-check.sh
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=scripts/gpu-bundle/devices.sh
. "$root/scripts/gpu-bundle/devices.sh"
allow_cpu=0 tests=1 out="" want="" vkray=""
while (($#)); do
    case $1 in
        --allow-cpu) allow_cpu=1 ;;
        --no-tests) tests=0 ;;
        --binary) vkray=${2:?--binary needs a path}; shift ;;
        --out) out=${2:?--out needs a folder}; shift ;;
        -h | --help) sed -n '2,/^set /{/^set /d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
        -*) vk_die "unknown option $1 (gpu-check.sh --help)" ;;
        *) [[ -z $want ]] || vk_die "one DEVICE only (got \"$want\" and \"$1\")"; want=$1 ;;
    esac
    shift
done
command -v cargo >/dev/null ||
    vk_die "no cargo on PATH: on a machine without Rust, run a bundle's run.sh (scripts/gpu-bundle.sh makes it)"
cd "$root"
out=${out:-gpu-check-$(uname -n)-$(date +%Y%m%d-%H%M%S)}
[[ ! -e $out ]] || vk_die "$out exists: give the check a new folder for its report"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

if [[ -z $vkray ]]; then
    echo "gpu-check.sh: cargo build --release (fat LTO: minutes)"
    cargo build --release --quiet || vk_die "cargo build --release failed"
    vkray=$root/target/release/vkray
fi
[[ -x $vkray ]] || vk_die "--binary $vkray: not an executable file"
vkray=$(cd "$(dirname "$vkray")" && pwd)/${vkray##*/}
# The device first, so that a machine without one stops before the bundle's references are
# rendered. An NVIDIA manifest written here serves run.sh too (VK_DRIVER_FILES, exported).
vk_find_devices "$vkray" "" "$scratch"
vk_choose_device "$want" "$allow_cpu"
dev=$vk_picked
echo "gpu-check.sh: device $(vk_describe "$dev"); loader: $vk_loader_note; driver: $vk_driver_note"

bundle_flags=(--binary "$vkray" --no-loader --no-validation-layer --no-tarball)
cos426=${VKRAY_COS426_DIR:-$root/../shared/cos426}
skipped=()
if [[ -d $cos426 ]]; then
    bundle_flags+=(--cos426 "$cos426")
else
    bundle_flags+=(--without-cos426)
    skipped+=("the COS 426 scenes (none at $cos426; set VKRAY_COS426_DIR)")
    echo "gpu-check.sh: skip the COS 426 scenes (none at $cos426; set VKRAY_COS426_DIR)"
fi
bundle=$root/target/gpu-check-bundle
bash scripts/gpu-bundle.sh "${bundle_flags[@]}" "$bundle"

run_flags=(--out "$out")
if ((allow_cpu)); then run_flags+=(--allow-cpu); fi
run_rc=0
bash "$bundle/run.sh" "${run_flags[@]}" "${vk_index[dev]}" || run_rc=$?
((run_rc != 2)) || exit 2
rc=$run_rc
report=$out/report.md
[[ -f $report ]] || vk_die "run.sh wrote no $report"

section() { printf '\n## %s\n\n' "$1" >>"$report"; }
{
    echo
    echo "## What gpu-check.sh adds (the repository's)"
    echo
    echo "- commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (uncommitted changes)')"
    for s in "${skipped[@]}"; do echo "- skipped: $s"; done
} >>"$report"

if ((tests)); then
    section "Test suite against the device (VKRAY_TEST_DEVICE=${vk_index[dev]})"
    test_rc=0
    echo "gpu-check.sh: cargo test against device ${vk_index[dev]} (minutes)"
    env -u CI VKRAY_TEST_DEVICE="${vk_index[dev]}" cargo test >"$scratch/tests.log" 2>&1 || test_rc=$?
    {
        echo '```'
        # A per-test list and the summary lines; failures keep their panic message.
        grep -E '^test |^test result|SKIPPED|panicked at|^  left|^ right|differ|^error' "$scratch/tests.log" || true
        echo '```'
        if ((test_rc != 0)); then echo "cargo test: FAIL (exit $test_rc)"; else echo "cargo test: PASS"; fi
    } >>"$report"
    if ((test_rc != 0)); then rc=1; fi
else
    section "Test suite against the device"
    echo "- skipped: --no-tests" >>"$report"
fi

if [[ ${vk_driver[dev]} == *RADV* || ${vk_name[dev]} == *RADV* ]]; then
    # RADV compiles compute for wave64; wave32 left the f32 kernel's registers and waves
    # unchanged on navi21/31 (docs/real-gpus.md). Only hardware can say which runs faster.
    section "RADV: the quick bench with compute in wave32 (RADV_PERFTEST=cswave32)"
    if RADV_PERFTEST=cswave32 "$vkray" bench --quick --quiet --device "${vk_index[dev]}" --out "$scratch/bench32" \
        >"$scratch/bench32.log" 2>&1; then
        cat "$scratch/bench32/bench.md" >>"$report"
    else
        { echo '```'; cat "$scratch/bench32.log"; echo '```'; } >>"$report"
        rc=1
    fi
else
    section "RADV wave32"
    echo "- skipped: not a RADV device" >>"$report"
fi
verdict=PASS
if ((rc != 0)); then verdict=FAIL; fi
printf '\ngpu-check.sh: %s (run.sh exited %s; the test suite and RADV sections above are this script'"'"'s)\n' \
    "$verdict" "$run_rc" >>"$report"
echo "gpu-check.sh: $verdict, report $report"
exit "$rc"
