#!/usr/bin/env bash
# The GPU check of a vkray bundle (scripts/gpu-bundle.sh made it; docs/real-gpus.md): needs bash,
# coreutils and the bundle, nothing else (no cargo, git, grep, network or repository).
#
#   run.sh [--allow-cpu] [--out DIR] [--timeout S] [--bench-timeout S] [--bench-size WxH]
#          [--bench-backends-only] [--no-validation] [DEVICE]
#
# DEVICE: an index from `vkray info` or part of a device's name (default: a GPU before a CPU
# driver). Finds the Vulkan loader (the bundled one where the system has none) and driver (on
# NVIDIA, writes the ICD manifest the driver lacks), refuses a CPU driver unless --allow-cpu, then
# writes DIR/report.md (default gpu-check-HOST-DATE): vkray info, info --kernels, every bundled
# scene rendered on the device (f32; f64 where it has shaderFloat64; --accel hw and hw-exact where
# it has ray queries) against the bundle's CPU f64 reference under the parity bar, the
# validation layers on where they load, and vkray bench --quick. Exit 0: every step passed; 1: a
# step failed (the report says which); 2: the check could not run (one line on stderr says why).
set -euo pipefail
# EPOCHREALTIME's decimal point, and vkray's messages, as this script reads them.
export LC_ALL=C
vk_prog=run.sh
case $0 in */*) here=${0%/*} ;; *) here=. ;; esac
here=$(cd "$here" && pwd)
# shellcheck source=scripts/gpu-bundle/devices.sh
. "$here/devices.sh"

allow_cpu=0 out="" want="" timeout_s=120 bench_timeout_s=900 bench_size="" bench_backends_only=0 validation=1
# The comment above, without its first line and its hashes.
usage() {
    local l
    { read -r l; while IFS= read -r l && [[ $l == '#'* ]]; do printf '%s\n' "${l#'#'}"; done; } <"$0"
}
while (($#)); do
    case $1 in
        --allow-cpu) allow_cpu=1 ;;
        --out) out=${2:?--out needs a folder}; shift ;;
        --timeout) timeout_s=${2:?--timeout needs seconds}; shift ;;
        --bench-timeout) bench_timeout_s=${2:?--bench-timeout needs seconds}; shift ;;
        --bench-size) bench_size=${2:?--bench-size needs WIDTHxHEIGHT}; shift ;;
        --bench-backends-only) bench_backends_only=1 ;;
        --no-validation) validation=0 ;;
        -h | --help) usage; exit 0 ;;
        -*) vk_die "unknown option $1 (run.sh --help)" ;;
        *) [[ -z $want ]] || vk_die "one DEVICE only (got \"$want\" and \"$1\")"; want=$1 ;;
    esac
    shift
done
[[ $timeout_s =~ ^[1-9][0-9]*$ ]] || vk_die "--timeout $timeout_s: expected whole seconds"
[[ $bench_timeout_s =~ ^[1-9][0-9]*$ ]] || vk_die "--bench-timeout $bench_timeout_s: expected whole seconds"
bench_flags=()
if [[ -n $bench_size ]]; then
    [[ $bench_size =~ ^([1-9][0-9]*)x([1-9][0-9]*)$ ]] || vk_die "--bench-size $bench_size: expected WIDTHxHEIGHT"
    bench_flags+=(--width "${BASH_REMATCH[1]}" --height "${BASH_REMATCH[2]}")
fi
if ((bench_backends_only)); then bench_flags+=(--backends-only); fi
for tool in timeout date uname nproc mkdir mv rm rmdir; do
    command -v "$tool" >/dev/null || vk_die "needs coreutils' $tool, which is not on PATH"
done

vkray=$here/bin/vkray
[[ -x $vkray && -f $here/bundle.txt && -f $here/scenes.txt ]] ||
    vk_die "$here is not a complete bundle (bin/vkray, bundle.txt, scenes.txt): make it with scripts/gpu-bundle.sh"
if ! version=$("$vkray" --version 2>&1); then
    vk_die "the bundled vkray does not run on this machine: ${version%%$'\n'*}"
fi
declare -A bundle
while IFS='=' read -r key value; do [[ -z $key ]] || bundle[$key]=$value; done <"$here/bundle.txt"
size=${bundle[size]:?bundle.txt has no size}
[[ $size =~ ^([1-9][0-9]*)x([1-9][0-9]*)$ ]] || vk_die "bundle.txt: size=$size is not WIDTHxHEIGHT"
width=${BASH_REMATCH[1]} height=${BASH_REMATCH[2]}
scenes=()
while IFS= read -r s; do [[ -z $s ]] || scenes+=("$s"); done <"$here/scenes.txt"
((${#scenes[@]})) || vk_die "$here/scenes.txt lists no scene"

out=${out:-gpu-check-$(uname -n)-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
out=$(cd "$out" && pwd)
for f in "$out"/* "$out"/.report.md.partial; do
    [[ -e $f ]] && vk_die "$out is not empty ($f): give run.sh a new folder for its report"
done
# A check that could not run leaves no folder behind, unless it holds what the message names
# (an NVIDIA manifest written there).
trap 'if (($? == 2)); then rmdir "$out" 2>/dev/null || true; fi' EXIT

vk_find_devices "$vkray" "$here/lib/libvulkan.so.1" "$out"
vk_choose_device "$want" "$allow_cpu"
dev=$vk_picked
device_flags=(--device "${vk_index[dev]}")
echo "run.sh: loader: $vk_loader_note"
echo "run.sh: driver: $vk_driver_note"
echo "run.sh: device $(vk_describe "$dev"), driver ${vk_driver[dev]}"

cd "$here"
report=$out/.report.md.partial
scratch=$out/.scratch
mkdir -p "$scratch" "$out/images"
started=$EPOCHREALTIME
failed=()

# Microseconds since $1 (an EPOCHREALTIME), as seconds with 2 decimals.
elapsed() {
    local a=${1/./} b=${EPOCHREALTIME/./}
    local us=$((10#$b - 10#$a))
    printf '%d.%02d' $((us / 1000000)) $((us % 1000000 / 10000))
}
section() { printf '\n## %s\n\n' "$1" >>"$report"; }
fenced() { { echo '```'; printf '%s\n' "$1"; echo '```'; } >>"$report"; }
# The last non-empty line of $1, safe in a table cell.
last_line() {
    local l last=""
    while IFS= read -r l; do [[ -z ${l//[[:space:]]/} ]] || last=$l; done <<<"$1"
    last=${last//|/\\|}
    printf '%s' "${last:-(no output)}"
}
# Runs "${@:2}" under `timeout $1` into $run_out (stdout and stderr) and $run_rc.
timed() {
    local limit=$1
    shift
    run_rc=0
    # A process that ignores the TERM (a driver stuck in the kernel) is killed 10 s later.
    run_out=$(timeout -k 10 "$limit" "$@" 2>&1) || run_rc=$?
    if ((run_rc == 124)); then run_out+=$'\n'"timed out after $limit s"; fi
    if ((run_rc == 137)); then run_out+=$'\n'"timed out after $limit s, and killed 10 s later"; fi
}

# The validation layers, where they load: the system's, else the bundle's (VK_LAYER_PATH). A
# tiny render tells, since vkray refuses VKRAY_VALIDATION=1 without them.
layer_missing() { [[ $run_out == *"validation requested but"* || $run_out == *"validation layer lacks"* || $run_out == *LAYER_NOT_PRESENT* ]]; }
validation_note="off (--no-validation)"
if ((validation)); then
    probe=(bin/vkray render "${scenes[0]}" -o "$scratch/probe.png" --backend gpu "${device_flags[@]}" --width 8 --height 8 --quiet)
    VKRAY_VALIDATION=1 timed "$timeout_s" "${probe[@]}"
    validation_note="on (the system's VK_LAYER_KHRONOS_validation): a validation error fails its render"
    if layer_missing && [[ -f layers/VkLayer_khronos_validation.json ]]; then
        export VK_LAYER_PATH=$here/layers${VK_LAYER_PATH:+:$VK_LAYER_PATH}
        VKRAY_VALIDATION=1 timed "$timeout_s" "${probe[@]}"
        validation_note="on (none on this system: the bundled VK_LAYER_KHRONOS_validation, VK_LAYER_PATH): a validation error fails its render"
    fi
    if layer_missing; then
        validation=0
        validation_note="off: the layers do not load here ($(last_line "$run_out"))"
    fi
fi
echo "run.sh: validation $validation_note"

{
    echo "# vkray GPU check"
    echo
    echo "- device: $(vk_describe "$dev"), Vulkan ${vk_api[dev]}, driver ${vk_driver[dev]}"
    if vk_is_cpu "$dev"; then echo "- **a CPU driver, run with --allow-cpu: this is not a GPU check**"; fi
    echo "- date: $(date -u +%Y-%m-%dT%H:%M:%SZ); host: $(uname -srm), $(nproc) CPU threads"
    echo "- bundle: $version, commit ${bundle[commit]:-unknown}, made ${bundle[made]:-unknown}; scenes at ${width}x${height}"
    echo "- loader: $vk_loader_note"
    echo "- driver: $vk_driver_note"
    echo "- validation: $validation_note"
} >"$report"

section "vkray info"
fenced "$vk_info_text"

section "vkray info --kernels (the device compiler's statistics, where the driver gives them)"
kernels_text=""
for s in scenes/default.json scenes/bunny.json; do
    [[ -f $s ]] || continue
    timed "$timeout_s" bin/vkray info --kernels "$s" "${device_flags[@]}"
    kernels_text+="\$ vkray info --kernels $s"$'\n'"$run_out"$'\n'
    if ((run_rc != 0)); then failed+=("info --kernels $s"); fi
done
fenced "${kernels_text%$'\n'}"

modes=("f32 bvh")
skipped=()
if vk_has_float64 "$dev"; then modes+=("f64 bvh"); else skipped+=("f64 (no shaderFloat64)"); fi
if vk_has_ray_queries "$dev"; then
    modes+=("f32 hw" "f32 hw-exact")
else
    skipped+=("--accel hw and hw-exact (${vk_rq[dev]})")
fi
section "Scenes on the device against the CPU f64 reference"
{
    echo "Each scene rendered at ${width}x${height} (\`vkray render --backend gpu --device ${vk_index[dev]}\`, frame 0, under"
    echo "\`timeout $timeout_s\`) and compared by \`vkray compare\` with the bundle's CPU f64 reference, made"
    echo "where the bundle was made. The bar is tests/parity.rs's for GPU against CPU f64: at most 0.5 %"
    echo "of pixels off by more than 2/255 in some channel (f32 against f64 differs by ulps everywhere,"
    echo "which 8-bit quantisation hides; what remains are edge pixels where an ulp flips a decision)."
    echo "The f64 kernel and the ray-query modes are held to the same bar (tests/parity.rs, tests/accel.rs)."
    echo "\`hw-exact\` is also compared with the bvh image (identical on lavapipe; another compiler may"
    echo "contract the two kernels differently, so that column informs, it does not fail). Images of"
    echo "failing rows, with a 16x diff, are in images/. Time: vkray's own, then the whole process."
    echo
    for s in "${skipped[@]}"; do echo "- skipped: $s"; done
    ((${#skipped[@]} == 0)) || echo
    echo "| scene | kernel | result | pixels > 2/255 | RMSE /255 | max /255 | PSNR dB | time s | note |"
    echo "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | --- |"
} >>"$report"
compared='^RMSE ([0-9.]+)/255, PSNR ([0-9.a-z]+) dB, max abs ([0-9]+)/255, >1/255 [0-9.]+%, >2/255 ([0-9]+)\.([0-9]{4})% of ([0-9]+) px$'
renders=0 passed=0
for s in "${scenes[@]}"; do
    name=${s%.json}
    mkdir -p "$out/images/${name%/*}"
    bvh_image=""
    for mode in "${modes[@]}"; do
        precision=${mode%% *} accel=${mode#* }
        image=$out/images/$name.$precision-$accel.png
        t0=$EPOCHREALTIME
        if ((validation)); then export VKRAY_VALIDATION=1; fi
        timed "$timeout_s" bin/vkray render "$s" -o "$image" --backend gpu "${device_flags[@]}" --width "$width" \
            --height "$height" --precision "$precision" --accel "$accel" --quiet
        unset VKRAY_VALIDATION
        wall=$(elapsed "$t0")
        renders=$((renders + 1))
        own="?"
        if [[ $run_out =~ \ in\ ([0-9.]+)\ s\ -\> ]]; then own=${BASH_REMATCH[1]}; fi
        row="| $s | $precision $accel |"
        note=""
        # The pixels a driver's loop limit stopped, which the CPU finished: said, since a GPU's
        # image then is partly the CPU's.
        if [[ $run_out =~ ([0-9]+)\ pixels\ passed\ this\ driver.s\ loop\ limit ]]; then
            note="${BASH_REMATCH[1]} px finished on the CPU (the driver's loop limit); "
        fi
        if ((run_rc != 0)); then
            echo "$row FAIL: render | | | | | $own / $wall | $(last_line "$run_out") |" >>"$report"
            failed+=("$s $mode")
            continue
        fi
        timed "$timeout_s" bin/vkray compare "$image" "references/$name.png"
        if ((run_rc != 0)) || ! [[ $run_out =~ $compared ]]; then
            echo "$row FAIL: compare | | | | | $own / $wall | $(last_line "$run_out") |" >>"$report"
            failed+=("$s $mode")
            continue
        fi
        rmse=${BASH_REMATCH[1]} psnr=${BASH_REMATCH[2]} max=${BASH_REMATCH[3]} pixels=${BASH_REMATCH[6]}
        # The share is printed in 1e-4 % steps, finer than one pixel of any frame under 10⁶
        # pixels, so the count is exact: round(share · pixels).
        share=$((10#${BASH_REMATCH[4]}${BASH_REMATCH[5]}))
        over=$(((share * pixels + 500000) / 1000000))
        if [[ $accel == hw-exact && -n $bvh_image ]]; then
            timed "$timeout_s" bin/vkray compare "$bvh_image" "$image"
            if [[ $run_out == *"max abs 0/255"* ]]; then note+="the bvh image"; else note+="differs from bvh: $(last_line "$run_out")"; fi
        fi
        if ((over * 200 <= pixels)); then
            result=pass
            passed=$((passed + 1))
        else
            result="FAIL: $over px > 0.5 %"
            failed+=("$s $mode")
            bin/vkray compare "$image" "references/$name.png" --diff "${image%.png}.diff.png" >/dev/null 2>&1 || true
        fi
        note=${note%; }
        echo "$row $result | $over of $pixels | $rmse | $max | $psnr | $own / $wall | $note |" >>"$report"
        if [[ $accel == bvh && $precision == f32 ]]; then bvh_image=$image; fi
    done
    # Only failing rows keep their images (the reference is in the bundle).
    for mode in "${modes[@]}"; do
        image=$out/images/$name.${mode%% *}-${mode#* }.png
        if [[ -f $image && ! -f ${image%.png}.diff.png ]]; then rm -f "$image"; fi
    done
done

section "vkray bench --quick"
bench_scenes=()
for s in scenes/default.json scenes/bunny.json; do if [[ -f $s ]]; then bench_scenes+=("$s"); fi; done
timed "$bench_timeout_s" bin/vkray bench --quick --quiet "${device_flags[@]}" --out "$out/bench" "${bench_flags[@]}" "${bench_scenes[@]}"
if ((run_rc == 0)) && [[ -f $out/bench/bench.md ]]; then
    # Its headings one level down, its plot where it lies from the report.
    while IFS= read -r l; do
        [[ $l == '#'* ]] && l="##$l"
        printf '%s\n' "${l//](bench.png)/](bench/bench.png)}"
    done <"$out/bench/bench.md" >>"$report"
else
    failed+=("bench")
    fenced "$run_out"
fi

section "Summary"
total=$(elapsed "$started")
{
    echo "- renders within the bar: $passed of $renders (${#scenes[@]} scenes; kernels: ${modes[*]})"
    for s in "${skipped[@]}"; do echo "- skipped: $s"; done
    echo "- validation: $validation_note"
    echo "- the check took $total s"
    echo
    if ((${#failed[@]})); then
        echo "Summary: FAIL on $(vk_describe "$dev"): ${#failed[@]} failed (${failed[*]})"
    else
        echo "Summary: PASS on $(vk_describe "$dev"): $passed of $renders renders within the bar, info --kernels and bench ran"
    fi
} >>"$report"
rm -rf "$scratch"
mv "$report" "$out/report.md"
echo "run.sh: report $out/report.md"
if ((${#failed[@]})); then
    echo "run.sh: FAIL: ${failed[*]}" >&2
    exit 1
fi
echo "run.sh: PASS ($passed of $renders renders within the bar, $total s)"
