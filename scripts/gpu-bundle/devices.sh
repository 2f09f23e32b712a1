# shellcheck shell=bash disable=SC2034 # its variables are for the scripts that source it
# Sourced by the bundle's run.sh, scripts/gpu-check.sh and scripts/ray_query_check.sh (bash and
# coreutils only: the bundle runs where neither grep nor sed may be): which Vulkan loader and
# driver vkray finds, which device a check runs on, and what that device offers, all read from
# `vkray info`. docs/real-gpus.md ("The GPU check") says why each fallback exists. Names start with vk_; vk_prog names the
# script in its messages.

# The one line a check that cannot go on prints, and its status (2: the check did not run; a
# check that ran and found a fault exits 1).
vk_die() {
    printf '%s: %s\n' "${vk_prog:-check}" "$*" >&2
    exit 2
}

# `$1 info` into vk_info_text (stdout and stderr) and vk_info_rc.
vk_run_info() {
    vk_info_rc=0
    vk_info_text=$("$1" info 2>&1) || vk_info_rc=$?
}

# vk_info_text's devices into the vk_* arrays (vk_n of them): index, name, kind (ash's name for
# the VkPhysicalDeviceType: CPU, DISCRETE_GPU, ...), API and driver version, whether vkray can
# render on it (yes, or what vkray info says it is instead), shaderFloat64 and the ray-query line.
vk_parse_devices() {
    vk_n=0
    vk_index=() vk_name=() vk_kind=() vk_api=() vk_driver=() vk_usable=() vk_f64=() vk_rq=()
    local line driver usable
    local device='^([0-9]+): (.+) \(([A-Za-z0-9_]+)\), Vulkan ([^,]+), driver (.*)$'
    while IFS= read -r line; do
        if [[ $line =~ $device ]]; then
            driver=${BASH_REMATCH[5]} usable=yes
            if [[ $driver == *" - unsupported: "* || $driver == *" - a null device "* ]]; then
                usable=${driver##* - }
                driver=${driver% - "$usable"}
            fi
            vk_index[vk_n]=${BASH_REMATCH[1]} vk_name[vk_n]=${BASH_REMATCH[2]} vk_kind[vk_n]=${BASH_REMATCH[3]}
            vk_api[vk_n]=${BASH_REMATCH[4]} vk_driver[vk_n]=$driver vk_usable[vk_n]=$usable
            vk_f64[vk_n]=unknown vk_rq[vk_n]="ray queries unknown"
            vk_n=$((vk_n + 1))
        elif ((vk_n > 0)); then
            if [[ $line =~ ^\ +shaderFloat64\ (true|false), ]]; then vk_f64[vk_n - 1]=${BASH_REMATCH[1]}; fi
            if [[ $line =~ ^\ +(ray\ queries\ .*)$ ]]; then vk_rq[vk_n - 1]=${BASH_REMATCH[1]}; fi
        fi
    done <<<"$vk_info_text"
}

# Whether device $1 (a position in the arrays) is a CPU driver: its type says so, or its name is
# one of the software rasterisers (lavapipe reports llvmpipe).
vk_is_cpu() {
    local name=${vk_name[$1],,}
    [[ ${vk_kind[$1]} == CPU || $name == *llvmpipe* || $name == *lavapipe* || $name == *swiftshader* ]]
}

vk_has_ray_queries() { [[ ${vk_rq[$1]} == "ray queries yes"* ]]; }
vk_has_float64() { [[ ${vk_f64[$1]} == true ]]; }

# "N: name (KIND)" of device $1.
vk_describe() { printf '%s: %s (%s)' "${vk_index[$1]}" "${vk_name[$1]}" "${vk_kind[$1]}"; }

# How many usable devices are not CPU drivers.
vk_gpu_count() {
    local i n=0
    for ((i = 0; i < vk_n; i++)); do
        if [[ ${vk_usable[i]} == yes ]] && ! vk_is_cpu "$i"; then n=$((n + 1)); fi
    done
    echo "$n"
}

# The device for `DEVICE` $1 (vkray's rule: a number is an index, anything else a
# case-insensitive part of the name; empty: any) into vk_picked (-1: none matches): a GPU before
# a CPU driver, then discrete, integrated, virtual, other, the lowest index first. A named device
# vkray cannot use is picked all the same, so that the caller can say why it refuses it.
vk_pick_device() {
    local want=${1-} i rank best_rank=99 trimmed
    trimmed=${want//[[:space:]]/}
    vk_picked=-1
    for ((i = 0; i < vk_n; i++)); do
        if [[ -n $want ]]; then
            if [[ $trimmed =~ ^[0-9]+$ ]]; then
                ((10#$trimmed == vk_index[i])) || continue
            elif [[ ${vk_name[i],,} != *"${want,,}"* ]]; then
                continue
            fi
        elif [[ ${vk_usable[i]} != yes ]]; then
            continue
        fi
        case ${vk_kind[i]} in
            DISCRETE_GPU) rank=0 ;; INTEGRATED_GPU) rank=1 ;; VIRTUAL_GPU) rank=2 ;; *) rank=3 ;;
        esac
        if vk_is_cpu "$i"; then rank=4; fi
        if ((rank < best_rank)); then vk_picked=$i best_rank=$rank; fi
    done
}

# Folders the Vulkan loader reads ICD manifests from on Linux (its default search), one a line.
vk_icd_dirs() {
    local d
    local IFS=:
    for d in ${XDG_CONFIG_DIRS:-/etc/xdg} /usr/local/etc /etc ${XDG_DATA_DIRS:-/usr/local/share:/usr/share} ${HOME:+$HOME/.local/share}; do
        echo "$d/vulkan/icd.d"
    done
}

# The NVIDIA driver's Vulkan library (libGLX_nvidia.so.0, else libEGL_nvidia.so.0, which carry
# its Vulkan ICD) on the library path or in the usual folders, printed; status 1 where none.
vk_nvidia_library() {
    local dirs=() d f conf line
    local IFS=:
    for d in ${LD_LIBRARY_PATH-}; do dirs+=("$d"); done
    IFS=$' \t\n'
    for conf in /etc/ld.so.conf /etc/ld.so.conf.d/*.conf; do
        [[ -f $conf ]] || continue
        while IFS= read -r line; do
            if [[ $line == /* ]]; then dirs+=("${line%%[[:space:]]*}"); fi
        done <"$conf"
    done
    dirs+=(/usr/lib/x86_64-linux-gnu /usr/lib/aarch64-linux-gnu /usr/lib64 /usr/lib /lib/x86_64-linux-gnu /lib64
        /usr/local/nvidia/lib64 /usr/local/nvidia/lib)
    for f in libGLX_nvidia.so.0 libEGL_nvidia.so.0; do
        for d in "${dirs[@]}"; do
            [[ -n $d && -e $d/$f ]] && { echo "$d/$f"; return 0; }
        done
    done
    return 1
}

# An ICD manifest that names NVIDIA's driver, printed; status 1 where none.
vk_nvidia_manifest() {
    local d f text
    while IFS= read -r d; do
        for f in "$d"/*.json; do
            [[ -f $f ]] || continue
            text=$(<"$f")
            [[ ${text,,} == *nvidia* ]] && { echo "$f"; return 0; }
        done
    done < <(vk_icd_dirs)
    return 1
}

# The loader, the driver and the device list, or the one line that says which is missing.
# $1: vkray; $2: a loader to use where the system has none (may be empty); $3: a folder where an
# ICD manifest for an NVIDIA driver without one may be written (may be empty). Sets vk_info_text,
# the device arrays, vk_loader_note and vk_driver_note (what was found or done, for a report),
# and exports VKRAY_VULKAN_LIBRARY or VK_DRIVER_FILES where it used a fallback.
vk_find_devices() {
    local vkray=$1 bundled=${2-} icd_out=${3-} first
    vk_run_info "$vkray"
    if [[ $vk_info_text == *"no Vulkan loader"* ]]; then
        first=${vk_info_text%%$'\n'*}
        if [[ -n ${VKRAY_VULKAN_LIBRARY-} ]]; then
            vk_die "no Vulkan loader: VKRAY_VULKAN_LIBRARY=$VKRAY_VULKAN_LIBRARY does not load and the system has none ($first)"
        fi
        [[ -n $bundled && -f $bundled ]] ||
            vk_die "no Vulkan loader: the system has no libvulkan.so.1 (install libvulkan1) and no bundled loader${bundled:+ at $bundled} ($first)"
        export VKRAY_VULKAN_LIBRARY=$bundled
        vk_run_info "$vkray"
        if [[ $vk_info_text == *"no Vulkan loader"* ]]; then
            vk_die "no Vulkan loader: the system has none and the bundled $bundled does not load (${vk_info_text%%$'\n'*})"
        fi
        vk_loader_note="none on this system: the bundled Khronos loader $bundled (VKRAY_VULKAN_LIBRARY)"
    elif [[ -n ${VKRAY_VULKAN_LIBRARY-} ]]; then
        vk_loader_note="VKRAY_VULKAN_LIBRARY=$VKRAY_VULKAN_LIBRARY (the system's libvulkan.so.1 where it does not load)"
    else
        vk_loader_note="the system's libvulkan.so.1"
    fi
    vk_parse_devices
    vk_driver_note="the system's ICD manifests${VK_DRIVER_FILES:+ (VK_DRIVER_FILES=$VK_DRIVER_FILES)}"
    vk_try_nvidia_manifest "$vkray" "$icd_out"
    if ((vk_n == 0)); then
        local why="the loader lists no device" f missing=""
        if ((vk_info_rc != 0)) && [[ $vk_info_text != *"no Vulkan device"* ]]; then
            vk_die "vkray info failed: ${vk_info_text%%$'\n'*}"
        fi
        local IFS=:
        for f in ${VK_DRIVER_FILES-} ${VK_ICD_FILENAMES-}; do
            [[ -e $f ]] || missing+=" $f"
        done
        [[ -z $missing ]] || why+="; VK_DRIVER_FILES/VK_ICD_FILENAMES name files that do not exist:$missing"
        vk_die "no Vulkan driver (ICD): $why${vk_nvidia_note:+; $vk_nvidia_note}; install the GPU's Vulkan driver (its manifest goes in /usr/share/vulkan/icd.d)"
    fi
}

# Where no GPU is listed and the NVIDIA driver's library is there without an ICD manifest (a
# container given the driver's libraries but not its manifest is the usual case): a manifest in
# $2 pointing at the library, used through VK_DRIVER_FILES if the loader then lists a GPU; else
# everything as it was, and vk_nvidia_note says what was tried. Not where the user chose the
# drivers (VK_DRIVER_FILES or VK_ICD_FILENAMES set).
vk_try_nvidia_manifest() {
    local vkray=$1 dir=$2 library manifest saved_text saved_rc
    vk_nvidia_note=""
    [[ -n $dir && -z ${VK_DRIVER_FILES-} && -z ${VK_ICD_FILENAMES-} ]] || return 0
    (($(vk_gpu_count) == 0)) || return 0
    library=$(vk_nvidia_library) || return 0
    if manifest=$(vk_nvidia_manifest); then
        vk_nvidia_note="the NVIDIA driver $library and its manifest $manifest are here but the loader lists no NVIDIA device (is /dev/nvidia0 there?)"
        return 0
    fi
    manifest=$dir/nvidia_icd.json
    printf '{\n    "file_format_version": "1.0.0",\n    "ICD": {\n        "library_path": "%s",\n        "api_version": "1.3.0"\n    }\n}\n' \
        "$library" >"$manifest"
    saved_text=$vk_info_text saved_rc=$vk_info_rc
    export VK_DRIVER_FILES=$manifest VK_ICD_FILENAMES=$manifest
    vk_run_info "$vkray"
    vk_parse_devices
    if (($(vk_gpu_count) > 0)); then
        vk_driver_note="the NVIDIA driver $library had no ICD manifest: wrote $manifest pointing at it, used through VK_DRIVER_FILES"
        return 0
    fi
    unset VK_DRIVER_FILES VK_ICD_FILENAMES
    vk_info_text=$saved_text vk_info_rc=$saved_rc
    vk_parse_devices
    vk_nvidia_note="the NVIDIA driver $library has no ICD manifest; the one written for it ($manifest) gave the loader no device"
}

# The device the check runs on into vk_picked, or the line that says why there is none: no
# device matches $1, vkray cannot use the one named, or the device is a CPU driver and $2 (allow
# a CPU driver) is not 1.
vk_choose_device() {
    local want=${1-} allow_cpu=${2-0} i all=""
    vk_pick_device "$want"
    for ((i = 0; i < vk_n; i++)); do all+="${all:+, }$(vk_describe "$i")"; done
    if ((vk_picked < 0)); then
        if [[ -n $want ]]; then vk_die "no Vulkan device matches \"$want\"; devices: $all"; fi
        vk_die "no Vulkan device vkray can use; devices: $all"
    fi
    if [[ ${vk_usable[vk_picked]} != yes ]]; then
        vk_die "$(vk_describe "$vk_picked"), Vulkan ${vk_api[vk_picked]}, cannot render: ${vk_usable[vk_picked]}"
    fi
    if vk_is_cpu "$vk_picked" && [[ $allow_cpu != 1 ]]; then
        if [[ -n $want ]]; then
            vk_die "\"$want\" is $(vk_describe "$vk_picked"), a CPU driver: this is not a GPU check (pass --allow-cpu to run it there anyway)"
        fi
        vk_die "the only Vulkan device is a CPU driver ($all): this is not a GPU check${vk_nvidia_note:+ ($vk_nvidia_note)}; pass --allow-cpu to run it there anyway"
    fi
}
