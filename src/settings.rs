//! Every setting vkray takes from the process environment, read in one place (issue 34;
//! pbrt-v4's habit: options parsed once at the top and passed down). The command line reads them
//! (`EnvSettings::from_env`, in `cli::run`) into the options it hands down (`gpu::ContextOptions`
//! and through it the renderers), so no module below reads a variable of its own; a library user
//! (the tests) passes what it wants. The `VKRAY_TEST_*` hooks are src/test_hooks.rs's, behind the
//! test feature. docs/usage.md documents each variable.

use std::path::{Path, PathBuf};
use std::time::Duration;

#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct EnvSettings {
    /// `VKRAY_VALIDATION=1`: the Vulkan validation layers on, their errors counted.
    pub validation: bool,
    /// `VKRAY_FORCE_STAGING=1`: the discrete-GPU memory path (staging copies) everywhere.
    pub force_staging: bool,
    /// `VKRAY_GPU_TIMEOUT_MS`: how long a submission may take before the device counts as hung.
    pub gpu_timeout: Option<Duration>,
    /// `VKRAY_SUBMISSION_MS` (at least 1 ms: 0 would cut every frame into single camera
    /// samples): the time a submission aims at.
    pub submission_target: Option<Duration>,
    /// `VKRAY_PIXELS_PER_LANE`, as given (gpu/lane_work.rs checks it where the kernel uses it).
    pub pixels_per_lane: Option<String>,
    /// Where compiled pipelines are kept (gpu/pipeline_cache.rs): `$VKRAY_CACHE_DIR`, else
    /// `$XDG_CACHE_HOME/vkray`, else `~/.cache/vkray`; None (`VKRAY_CACHE_DIR=off`, or no home):
    /// in memory only.
    pub cache_dir: Option<PathBuf>,
    /// `VKRAY_AUTO_PROBE_VULKAN=1`: `--backend auto` asks Vulkan even where the machine shows no
    /// GPU (src/render/auto_backend.rs).
    pub auto_probe_vulkan: bool,
}

impl EnvSettings {
    /// The settings of this process's environment.
    pub fn from_env() -> EnvSettings {
        Self::from_lookup(|k| std::env::var_os(k).map(|v| v.to_string_lossy().into_owned()))
    }

    /// The settings of an environment given by `var` (a name to its value, None where unset).
    pub fn from_lookup(var: impl Fn(&str) -> Option<String>) -> EnvSettings {
        let flag = |k: &str| var(k).is_some_and(|v| v == "1");
        let millis = |k: &str| var(k).and_then(|v| v.parse::<u64>().ok());
        let cache_dir = match var("VKRAY_CACHE_DIR") {
            Some(d) if d == "off" => None,
            Some(d) if !d.is_empty() => Some(PathBuf::from(d)),
            _ => var("XDG_CACHE_HOME")
                .filter(|d| !d.is_empty())
                .map(PathBuf::from)
                .or_else(|| var("HOME").filter(|d| !d.is_empty()).map(|h| Path::new(&h).join(".cache")))
                .map(|d| d.join("vkray")),
        };
        EnvSettings {
            validation: flag("VKRAY_VALIDATION"),
            force_staging: flag("VKRAY_FORCE_STAGING"),
            gpu_timeout: millis("VKRAY_GPU_TIMEOUT_MS").map(Duration::from_millis),
            submission_target: millis("VKRAY_SUBMISSION_MS").map(|ms| Duration::from_millis(ms.max(1))),
            pixels_per_lane: var("VKRAY_PIXELS_PER_LANE"),
            cache_dir,
            auto_probe_vulkan: var("VKRAY_AUTO_PROBE_VULKAN").is_some_and(|v| !v.is_empty() && v != "0"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(pairs: &[(&str, &str)]) -> EnvSettings {
        let pairs: Vec<(String, String)> = pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        EnvSettings::from_lookup(|k| pairs.iter().find(|(n, _)| n == k).map(|(_, v)| v.clone()))
    }

    #[test]
    fn each_variable_is_read_as_docs_usage_says() {
        assert_eq!(env(&[]), EnvSettings::default());
        let e = env(&[
            ("VKRAY_VALIDATION", "1"),
            ("VKRAY_FORCE_STAGING", "yes"),
            ("VKRAY_GPU_TIMEOUT_MS", "250"),
            ("VKRAY_SUBMISSION_MS", "0"),
            ("VKRAY_PIXELS_PER_LANE", "4"),
            ("VKRAY_AUTO_PROBE_VULKAN", "0"),
            ("HOME", "/home/u"),
        ]);
        assert!(e.validation && !e.force_staging, "only 1 turns a flag on");
        assert_eq!(e.gpu_timeout, Some(Duration::from_millis(250)));
        assert_eq!(e.submission_target, Some(Duration::from_millis(1)), "at least 1 ms");
        assert_eq!(e.pixels_per_lane.as_deref(), Some("4"));
        assert!(!e.auto_probe_vulkan, "0 is off");
        assert_eq!(e.cache_dir, Some(PathBuf::from("/home/u/.cache/vkray")));
        assert_eq!(env(&[("XDG_CACHE_HOME", "/x"), ("HOME", "/h")]).cache_dir, Some(PathBuf::from("/x/vkray")));
        assert_eq!(env(&[("VKRAY_CACHE_DIR", "off"), ("HOME", "/h")]).cache_dir, None);
        assert_eq!(env(&[("VKRAY_CACHE_DIR", "/c")]).cache_dir, Some(PathBuf::from("/c")));
        assert!(env(&[("VKRAY_AUTO_PROBE_VULKAN", "yes")]).auto_probe_vulkan);
        // VKRAY_SUBMISSION_MS (docs/usage.md): milliseconds as given from 1 up; what is no whole
        // number of them is not a setting, and the aim stays the device's default.
        let submission = |v: &str| env(&[("VKRAY_SUBMISSION_MS", v)]).submission_target;
        assert_eq!(submission("1"), Some(Duration::from_millis(1)));
        assert_eq!(submission("40"), Some(Duration::from_millis(40)));
        for no in ["", "abc", "-5", "2.5"] {
            assert_eq!(submission(no), None, "VKRAY_SUBMISSION_MS={no:?}");
        }
    }
}
