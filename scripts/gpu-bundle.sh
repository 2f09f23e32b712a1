#!/usr/bin/env bash
# Makes the GPU check's bundle (docs/real-gpus.md, "The GPU check"): one folder, and its tarball,
# that checks a GPU on a machine with no Rust toolchain, no network and no repository.
#
#   scripts/gpu-bundle.sh [--binary PATH] [--size WxH] [--scenes A.json,B.json] [--cos426 DIR]
#                         [--without-cos426] [--loader PATH] [--no-loader] [--no-validation-layer]
#                         [--no-tarball] [OUT]
#
# OUT (default target/gpu-bundle) gets bin/vkray (`cargo build --release` here unless --binary
# names one, such as the test build a test bundles), the shipped scenes (scenes/) and the COS 426
# scenes (--cos426, else $VKRAY_COS426_DIR, else ../shared/cos426) with their OBJ files, the CPU
# f64 reference of each scene at the check's size (--size, default 256x192: tests/parity.rs's)
# rendered here by that binary, the Khronos loader (lib/libvulkan.so.1: --loader, else this
# machine's libvulkan1) and the validation layer (layers/, this machine's
# vulkan-validationlayers) for machines without them, and run.sh; OUT.tar.gz is the same folder
# packed (at most 32 MiB: half of what a device session may carry). --scenes lists the scenes to
# check by their path in the bundle (scenes/x.json, cos426/fall2023/scenes/y.json; default: all).
# --no-loader and --no-validation-layer leave those out (a bundle run where it was made, as
# scripts/gpu-check.sh does). OUT is made beside itself and moved into place, so a failure leaves
# no partial bundle; an existing OUT is replaced only if it is a bundle.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
die() {
    printf 'gpu-bundle.sh: %s\n' "$*" >&2
    exit 2
}
binary="" size=256x192 scene_list="" cos426=${VKRAY_COS426_DIR:-$root/../shared/cos426} with_cos426=1
loader="" with_loader=1 with_layer=1 tarball=1 out=""
while (($#)); do
    case $1 in
        --binary) binary=${2:?--binary needs a path}; shift ;;
        --size) size=${2:?--size needs WIDTHxHEIGHT}; shift ;;
        --scenes) scene_list=${2:?--scenes needs a list}; shift ;;
        --cos426) cos426=${2:?--cos426 needs a folder}; shift ;;
        --without-cos426) with_cos426=0 ;;
        --loader) loader=${2:?--loader needs a path}; shift ;;
        --no-loader) with_loader=0 ;;
        --no-validation-layer) with_layer=0 ;;
        --no-tarball) tarball=0 ;;
        -h | --help) sed -n '2,/^set /{/^set /d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
        -*) die "unknown option $1 (gpu-bundle.sh --help)" ;;
        *) [[ -z $out ]] || die "one OUT only (got $out and $1)"; out=$1 ;;
    esac
    shift
done
[[ $size =~ ^([1-9][0-9]*)x([1-9][0-9]*)$ ]] || die "--size $size: expected WIDTHxHEIGHT, e.g. 256x192"
width=${BASH_REMATCH[1]} height=${BASH_REMATCH[2]}
out=${out:-$root/target/gpu-bundle}
out=${out%/}
[[ ! -e $out || -f $out/bundle.txt ]] || die "$out exists and is not a bundle (no bundle.txt): refusing to replace it"
if ((with_cos426)); then
    [[ -d $cos426 ]] || die "COS 426 scenes not found at $cos426: pass --cos426 DIR, set VKRAY_COS426_DIR, or --without-cos426"
fi

# The system's copy of a file a Debian package holds: $1 the package, $2 the file's name.
packaged() {
    local f
    f=$(dpkg -L "$1" 2>/dev/null | grep -m1 "/$2\$") || return 1
    readlink -f "$f"
}
if ((with_loader)); then
    if [[ -z $loader ]]; then
        loader=$(packaged libvulkan1 libvulkan.so.1) ||
            die "no libvulkan.so.1 from libvulkan1 here (apt-get install libvulkan1, or --loader PATH, or --no-loader)"
    fi
    [[ -f $loader ]] || die "--loader $loader: no such file"
elif [[ -n $loader ]]; then
    die "--loader and --no-loader: one or the other"
fi
layer_lib="" layer_json=""
if ((with_layer)); then
    if ! layer_lib=$(packaged vulkan-validationlayers libVkLayer_khronos_validation.so) ||
        ! layer_json=$(packaged vulkan-validationlayers VkLayer_khronos_validation.json); then
        die "no validation layer from vulkan-validationlayers here (apt-get install vulkan-validationlayers, or --no-validation-layer)"
    fi
fi

if [[ -z $binary ]]; then
    echo "gpu-bundle.sh: cargo build --release (fat LTO: minutes)"
    (cd "$root" && cargo build --release --quiet) || die "cargo build --release failed"
    binary=$root/target/release/vkray
fi
[[ -x $binary ]] || die "--binary $binary: not an executable file"
"$binary" --version >/dev/null || die "$binary does not run"

mkdir -p "$(dirname "$out")"
stage=$(mktemp -d "$out.partial.XXXXXX")
trap 'rm -rf "$stage"' EXIT
mkdir -p "$stage/bin" "$stage/references"
# Without its debug information (a test build's line tables are most of its 75 MB; the symbols
# stay, so a backtrace still names functions), where binutils' strip is here.
stripped=""
if command -v strip >/dev/null && strip --strip-debug -o "$stage/bin/vkray" "$binary"; then
    stripped=" (debug information stripped)"
else
    cp "$binary" "$stage/bin/vkray"
fi
if ((with_loader)); then
    mkdir -p "$stage/lib"
    cp "$loader" "$stage/lib/libvulkan.so.1"
fi
cp -r "$root/scenes" "$stage/scenes"
if ((with_cos426)); then cp -r "$cos426" "$stage/cos426"; fi
if ((with_layer)); then
    mkdir -p "$stage/layers"
    cp "$layer_lib" "$stage/layers/"
    # The manifest names the library beside it (a relative path is the manifest's folder's).
    sed 's|"library_path": *"[^"]*"|"library_path": "./libVkLayer_khronos_validation.so"|' "$layer_json" \
        >"$stage/layers/VkLayer_khronos_validation.json"
fi
cp "$root/scripts/gpu-bundle/run.sh" "$root/scripts/gpu-bundle/devices.sh" "$stage/"

if [[ -n $scene_list ]]; then
    IFS=, read -r -a scenes <<<"$scene_list"
else
    mapfile -t scenes < <(cd "$stage" && find scenes cos426 -name '*.json' 2>/dev/null | LC_ALL=C sort)
fi
((${#scenes[@]})) || die "no scenes to check"
for s in "${scenes[@]}"; do
    [[ $s == *.json && -f $stage/$s ]] || die "--scenes: $s is not a scene of the bundle (scenes/..., cos426/...)"
    ref=$stage/references/${s%.json}.png
    mkdir -p "$(dirname "$ref")"
    msg=$("$binary" render "$stage/$s" -o "$ref" --backend cpu --precision f64 --width "$width" --height "$height" \
        --quiet 2>&1) || die "the CPU f64 reference of $s failed: $msg"
done
printf '%s\n' "${scenes[@]}" >"$stage/scenes.txt"

commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
git -C "$root" diff --quiet HEAD 2>/dev/null || commit+=" (uncommitted changes)"
glibc=$(objdump -T "$binary" 2>/dev/null | grep -o 'GLIBC_[0-9.]*' | sort -uV | tail -n 1 || true)
{
    echo "size=${width}x${height}"
    echo "commit=$commit"
    echo "made=$(date -u +%Y-%m-%dT%H:%M:%SZ) on $(uname -srm)"
    echo "vkray=$("$binary" --version)$stripped${glibc:+, needs $glibc or later}"
    if ((with_loader)); then
        echo "loader=$(dpkg-query -W -f '${Package} ${Version}' libvulkan1 2>/dev/null || echo "$loader")"
    fi
    if ((with_layer)); then
        echo "validation_layer=$(dpkg-query -W -f '${Package} ${Version}' vulkan-validationlayers 2>/dev/null || echo "$layer_lib")"
    fi
} >"$stage/bundle.txt"

chmod -R u+w,a+rX "$stage"
rm -rf "$out" "$out.tar.gz"
mv "$stage" "$out"
trap - EXIT
mib() { echo "$(($1 / 1048576)).$(($1 % 1048576 * 10 / 1048576)) MiB"; }
folder_bytes=$(du -sb "$out" | cut -f1)
echo "gpu-bundle.sh: $out: ${#scenes[@]} scenes at ${width}x${height}, $(mib "$folder_bytes")"
if ((tarball)); then
    limit=$((32 * 1048576))
    tar -C "$(dirname "$out")" -czf "$out.tar.gz" "$(basename "$out")"
    bytes=$(stat -c %s "$out.tar.gz")
    if ((bytes > limit)); then
        rm -f "$out.tar.gz"
        die "$out.tar.gz would be $(mib "$bytes"), over the $(mib "$limit") a device session can spare; removed"
    fi
    echo "gpu-bundle.sh: $out.tar.gz: $(mib "$bytes") (limit $(mib "$limit"))"
fi
