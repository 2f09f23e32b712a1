//! What `vkray bench` measured: the records its report and plot read.

use crate::output::compare::Stats;

/// Repeated timings of one thing: their median and range, in seconds. On a shared host the
/// range is the noise a comparison has to beat.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

impl Spread {
    pub fn of(mut v: Vec<f64>) -> Spread {
        assert!(!v.is_empty(), "a spread of no timings");
        v.sort_by(f64::total_cmp);
        Spread { median: v[v.len() / 2], min: v[0], max: v[v.len() - 1] }
    }

    /// Faster beyond the noise: every run of `self` ended before any run of `other`.
    pub fn clearly_below(&self, other: &Spread) -> bool {
        self.max < other.min
    }
}

/// One backend's frame times for a scene.
pub struct BackendTime {
    pub backend: String,
    /// Whole process, start to PNG (`vkray render`).
    pub process: Spread,
    /// One frame in a running renderer (after a warm-up frame).
    pub frame: Spread,
}

/// A setting's speed and error.
pub struct Trade {
    pub scene: String,
    pub group: &'static str,
    pub setting: String,
    pub frame: Spread,
    pub error: Stats,
    /// Settings of the same scene and group faster beyond the noise and at least as accurate.
    pub dominated_by: Vec<String>,
}

pub struct SceneBench {
    pub scene: String,
    pub times: Vec<BackendTime>,
    pub trades: Vec<Trade>,
}

pub struct Bench {
    pub device: String,
    pub driver: String,
    pub threads: usize,
    pub width: u32,
    pub height: u32,
    pub commit: String,
    pub repeats: usize,
    pub trades_on: String,
    /// What `--backend auto` renders on here, and why.
    pub auto: String,
    /// The command line that made it.
    pub command: String,
    pub scenes: Vec<SceneBench>,
}

/// Camera samples per pixel of the converged antialiasing reference (f64).
pub const CONVERGED_SPP: u32 = 64;

/// K of the converged soft-shadow reference (K × K rays per light, f64): twice the largest k measured; 32 would cost minutes per scene on two cores.
pub const CONVERGED_K: u32 = 16;
