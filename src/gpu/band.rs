//! Submissions sized by cost (issue 23): a tile goes to the device in bands, each one submission,
//! sized so that no submission runs long enough to trip a display driver's watchdog (Windows
//! resets a GPU after 2 s, amdgpu after 10 s, macOS aborts long command buffers) while the bands
//! stay as large as that allows.
//!
//! A band is whole rows; or columns of one row, when a row is too costly; or, when one pixel's
//! samples are, a run of samples for columns of one row, the partial sums waiting in the render
//! kernel's ACCUM between submissions. A pixel's samples are still summed in sample order, so the
//! image does not depend on how the frame was cut (tests/gpu_backend.rs renders with tiny
//! budgets and compares bytes).
//!
//! Sizes come from a budget in camera samples: the first band's from a cost estimate
//! (`sample_cost`), every later one's from the measured speed of the band before (`Pace`).

use std::time::Duration;

/// The work of one camera sample, in units of a primary ray with one shadow ray: 1 + Σ lights·k²
/// rays a bounce (k×k shadow rays per light with soft shadows), times the bounces it may take,
/// times a weight for f64 (1/16–1/64 of the f32 rate on consumer GPUs). An upper bound, not a
/// prediction: most paths end long before maxDepth; the measured pace corrects it.
pub fn sample_cost(lights: usize, shadow_samples: u32, max_depth: u32, f64_kernel: bool) -> f64 {
    let k = shadow_samples.max(1) as f64;
    let rays = 1.0 + lights as f64 * k * k;
    let bounces = 1.0 + max_depth.min(1000) as f64;
    rays * bounces * if f64_kernel { 32.0 } else { 1.0 }
}

/// Budget units (camera samples × `sample_cost`) of a band before any was measured: 2²⁰, the
/// whole budget of the fixed bands this replaced when a sample costs 1.
pub const FIRST_UNITS: f64 = (1u64 << 20) as f64;

/// A submission's time to aim at: well below any watchdog on a display GPU (2 s on Windows) yet
/// long against a submission's own cost (about 0.1 ms); on a CPU driver (no watchdog, and no
/// display to keep responsive) longer, so a frame is seldom cut.
pub fn target(cpu_driver: bool) -> Duration {
    if cpu_driver {
        Duration::from_millis(250)
    } else {
        Duration::from_millis(75)
    }
}

/// How fast the device went: the budget of the next band, in units, from the last band's units
/// and time. A band grows at most 4× over the last (a cheap region, such as sky, does not let the
/// next band become large enough to stall on a costly one) and shrinks as far as the time says.
#[derive(Clone, Copy, Debug)]
pub struct Pace {
    pub target: Duration,
    next_units: f64,
}

impl Pace {
    pub fn new(target: Duration) -> Pace {
        Pace { target, next_units: FIRST_UNITS }
    }

    /// The units the next band may hold.
    pub fn units(&self) -> f64 {
        self.next_units
    }

    /// A band of `units` took `elapsed`.
    pub fn measured(&mut self, units: f64, elapsed: Duration) {
        let secs = elapsed.as_secs_f64().max(1e-6);
        let wanted = units / secs * self.target.as_secs_f64();
        self.next_units = wanted.min(units * 4.0).max(1.0);
    }
}

/// One submission's share of a tile: rows `row..row + rows` (rows > 1 only with every column and
/// sample), columns `cols.0..cols.1`, samples `samples.0..samples.1` of each pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Band {
    pub row: u32,
    pub rows: u32,
    pub cols: (u32, u32),
    pub samples: (u32, u32),
    /// The band starts a run of sample passes over its row: the kernel's partial sums must be
    /// zeroed first (a stale count from another row must never match).
    pub clears_sums: bool,
}

impl Band {
    pub fn camera_samples(&self) -> u64 {
        self.rows as u64 * (self.cols.1 - self.cols.0) as u64 * (self.samples.1 - self.samples.0) as u64
    }

    /// Whether the kernel reads or writes its partial sums.
    pub fn uses_sums(&self, spp: u32) -> bool {
        self.samples != (0, spp)
    }
}

/// A pass of samples `s0..s1` over columns `col0..width` of the current row.
#[derive(Clone, Copy, Debug)]
struct Pass {
    col0: u32,
    s0: u32,
    s1: u32,
}

/// Cuts rows `first..end` of a `width`-pixel frame with `spp` samples a pixel into bands, each of
/// at most the camera samples it is given (at least one pixel's sample).
pub struct Bands {
    width: u32,
    spp: u32,
    end: u32,
    row: u32,
    col: u32,
    pass: Option<Pass>,
}

impl Bands {
    pub fn new(width: u32, spp: u32, first: u32, end: u32) -> Bands {
        Bands { width, spp: spp.max(1), end, row: first, col: 0, pass: None }
    }

    /// The next band of at most `budget` camera samples (at least one), or None when the rows are
    /// done.
    pub fn next(&mut self, budget: u64) -> Option<Band> {
        if self.row >= self.end || self.width == 0 {
            return None;
        }
        let (w, spp, b) = (self.width as u64, self.spp as u64, budget.max(1));
        let row = self.row;
        if let Some(pass) = self.pass {
            let per = (pass.s1 - pass.s0) as u64;
            let cols = (b / per).clamp(1, (self.width - self.col) as u64) as u32;
            let band = Band {
                row,
                rows: 1,
                cols: (self.col, self.col + cols),
                samples: (pass.s0, pass.s1),
                clears_sums: false,
            };
            self.col += cols;
            if self.col == self.width {
                if pass.s1 == self.spp {
                    self.next_row();
                } else {
                    // The next pass's samples, for the whole of the pass's columns.
                    let left = (self.width - pass.col0) as u64;
                    let chunk = (b / left).clamp(1, (self.spp - pass.s1) as u64) as u32;
                    self.col = pass.col0;
                    self.pass = Some(Pass { col0: pass.col0, s0: pass.s1, s1: pass.s1 + chunk });
                }
            }
            return Some(band);
        }
        if self.col == 0 && b >= w * spp {
            let rows = (b / (w * spp)).min((self.end - row) as u64) as u32;
            self.row += rows;
            return Some(Band { row, rows, cols: (0, self.width), samples: (0, self.spp), clears_sums: false });
        }
        if b >= spp {
            let cols = (b / spp).min((self.width - self.col) as u64) as u32;
            let band =
                Band { row, rows: 1, cols: (self.col, self.col + cols), samples: (0, self.spp), clears_sums: false };
            self.col += cols;
            if self.col == self.width {
                self.next_row();
            }
            return Some(band);
        }
        // One pixel's samples are more than the budget: passes of a run of samples over the
        // rest of the row, summed in ACCUM.
        let left = (self.width - self.col) as u64;
        let chunk = (b / left).clamp(1, spp - 1) as u32;
        self.pass = Some(Pass { col0: self.col, s0: 0, s1: chunk });
        let mut band = self.next(budget).expect("a row is left");
        band.clears_sums = true;
        Some(band)
    }

    /// Whether every row has been given out.
    pub fn done(&self) -> bool {
        self.row >= self.end || self.width == 0
    }

    fn next_row(&mut self) {
        self.row += 1;
        self.col = 0;
        self.pass = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every pixel's samples, in the order the bands give them: each must be 0..spp exactly once,
    /// in order (the sum order the one-submission kernel has).
    fn cover(width: u32, spp: u32, first: u32, end: u32, budgets: impl Fn(usize) -> u64) -> Vec<Band> {
        // Within its budget where the budget holds still; a pass keeps the run of samples it began
        // with when the budget shrinks under it (at least one column a band).
        let steady = budgets(0) == budgets(1) && budgets(1) == budgets(2);
        let mut bands = Bands::new(width, spp, first, end);
        let mut seen = vec![0u32; (width * (end - first)) as usize];
        let mut out = vec![];
        while let Some(band) = bands.next(budgets(out.len())) {
            assert!(!steady || band.camera_samples() <= budgets(out.len()).max(1), "{band:?} over its budget");
            assert!(band.rows == 1 || (band.cols == (0, width) && band.samples == (0, spp)), "{band:?}");
            for r in band.row..band.row + band.rows {
                for c in band.cols.0..band.cols.1 {
                    let p = &mut seen[((r - first) * width + c) as usize];
                    assert_eq!(*p, band.samples.0, "{band:?}: pixel ({c}, {r}) had {p} samples");
                    *p = band.samples.1;
                }
            }
            out.push(band);
            assert!(out.len() < 1_000_000);
        }
        assert!(seen.iter().all(|&s| s == spp.max(1)), "a pixel was left short");
        out
    }

    #[test]
    fn bands_cover_every_pixel_sample_once_in_order() {
        for (w, spp) in [(7, 1), (7, 5), (64, 16), (1, 9), (13, 1000)] {
            for budget in [1, 2, 3, 6, 7, 40, 1000, 1 << 20] {
                cover(w, spp, 3, 11, |_| budget);
            }
            // A budget that changes every band (as the measured pace makes it).
            cover(w, spp, 0, 9, |i| [1, 50, 3, 7000, 2, 9][i % 6]);
        }
    }

    #[test]
    fn a_large_budget_is_one_band_and_a_small_one_splits_samples() {
        assert_eq!(cover(640, 4, 0, 480, |_| u64::MAX).len(), 1);
        let bands = cover(10, 8, 0, 2, |_| 5);
        // 10 columns of 8 samples in bands of 5 camera samples: passes over each row.
        assert!(bands.iter().all(|b| b.rows == 1 && b.uses_sums(8)));
        assert_eq!(bands.iter().filter(|b| b.clears_sums).count(), 2, "one run of passes a row");
        assert!(bands[0].clears_sums && bands[0].samples.0 == 0);
    }

    #[test]
    fn pace_aims_at_its_target_and_grows_at_most_four_times() {
        let mut pace = Pace::new(Duration::from_millis(100));
        assert_eq!(pace.units(), FIRST_UNITS);
        pace.measured(1000.0, Duration::from_millis(1000));
        assert!((pace.units() - 100.0).abs() < 1e-9);
        pace.measured(100.0, Duration::from_millis(1));
        assert_eq!(pace.units(), 400.0);
        pace.measured(400.0, Duration::from_secs(100));
        assert_eq!(pace.units(), 1.0);
    }

    #[test]
    fn costly_samples_cost_more() {
        let hard = sample_cost(2, 0, 5, false);
        assert_eq!(hard, 3.0 * 6.0);
        assert_eq!(sample_cost(2, 8, 5, false), (1.0 + 2.0 * 64.0) * 6.0);
        assert_eq!(sample_cost(2, 0, 5, true), hard * 32.0);
    }
}
