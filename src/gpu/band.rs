//! Submissions sized by cost (issue 23): a tile goes to the device in bands, each one submission,
//! sized so that no submission runs long enough to trip a display driver's watchdog (Windows
//! resets a GPU after 2 s, amdgpu after 10 s, macOS aborts long command buffers) while the bands
//! stay as large as that allows.
//! (Over the 400 lines the project keeps to by its unit tests: the sizing itself is under 300.)
//!
//! A band is whole rows; or columns of one row, when a row is too costly; or, when the pixels'
//! samples are, a run of samples over those pixels, the partial sums waiting in the render
//! kernel's ACCUM between submissions. A pixel's samples are still summed in sample order, so the
//! image does not depend on how the frame was cut (tests/gpu_backend.rs and tests/outputs.rs
//! render with tiny budgets and compare bytes).
//!
//! On a GPU no band is smaller than the device holds at once (`floor`, issue 33): a costly frame
//! becomes sample passes over many rows, not dispatches of a few workgroups.
//!
//! Sizes come from a budget in camera samples: the first band's from a cost estimate
//! (`sample_cost`), every later one's from the measured speed of the band before (`Pace`).

use super::context::DeviceInfo;
use ash::vk;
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

/// The fewest invocations a band gives a GPU whose driver does not say how many it holds at once:
/// 2¹⁸, what 128 compute units of 2,048 resident lanes hold (larger than any GPU's today at the
/// kernel's occupancy, and a 1280-wide frame's 205 rows).
pub const GPU_FLOOR: u64 = 1 << 18;

/// The fewest pixels a band has on this device (unless the tile has fewer): on a GPU as many as it
/// holds at once (`DeviceInfo::resident_lanes`, from its driver's shader-core properties) or
/// GPU_FLOOR; on a CPU driver 1 (its lanes are a few SIMD units; a band is cut for time alone).
pub fn floor(info: &DeviceInfo) -> u64 {
    if info.kind == vk::PhysicalDeviceType::CPU {
        1
    } else {
        info.resident_lanes.unwrap_or(GPU_FLOOR).max(1)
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

/// One submission's share of a tile: rows `row..row + rows`, columns `cols.0..cols.1`, samples
/// `samples.0..samples.1` of each pixel. A band of more than one row has every column; a band of
/// part of the samples keeps its partial sums in ACCUM, indexed from its first row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Band {
    pub row: u32,
    pub rows: u32,
    pub cols: (u32, u32),
    pub samples: (u32, u32),
    /// The band starts a run of sample passes over its pixels: the kernel's partial sums must be
    /// zeroed first (a stale count from other pixels must never match).
    pub clears_sums: bool,
}

impl Band {
    pub fn camera_samples(&self) -> u64 {
        self.rows as u64 * (self.cols.1 - self.cols.0) as u64 * (self.samples.1 - self.samples.0) as u64
    }

    pub fn pixels(&self) -> u64 {
        self.rows as u64 * (self.cols.1 - self.cols.0) as u64
    }

    /// Whether the kernel reads or writes its partial sums.
    pub fn uses_sums(&self, spp: u32) -> bool {
        self.samples != (0, spp)
    }
}

/// A run of sample passes: samples `s0..s1` next, over rows `row..row + rows` (columns `col0` on
/// when it is one row; every column when it is more).
#[derive(Clone, Copy, Debug)]
struct Pass {
    rows: u32,
    col0: u32,
    s0: u32,
    s1: u32,
}

/// Cuts rows `first..end` of a `width`-pixel frame with `spp` samples a pixel into bands, each of
/// at most the camera samples it is given, and of at least `floor` pixels (whole rows when the
/// floor is wider than a row) unless fewer are left: below the floor a GPU idles, and a band no
/// larger than the floor takes no longer than its slowest pixel's samples (every lane runs at
/// once), so the floor never costs the watchdog anything a smaller band would save.
pub struct Bands {
    width: u32,
    spp: u32,
    end: u32,
    row: u32,
    col: u32,
    floor: u64,
    pass: Option<Pass>,
}

impl Bands {
    pub fn new(width: u32, spp: u32, first: u32, end: u32, floor: u64) -> Bands {
        Bands { width, spp: spp.max(1), end, row: first, col: 0, floor: floor.max(1), pass: None }
    }

    /// Rows a band must hold to reach the floor: 1 where the floor fits in a row.
    fn floor_rows(width: u32, floor: u64) -> u32 {
        floor.max(1).div_ceil(width.max(1) as u64).min(u32::MAX as u64) as u32
    }

    /// The most rows a run of sample passes covers for this width and floor (ACCUM's rows): a
    /// run takes the floor's rows, or every row left when fewer than twice that are left (so no
    /// band below the floor trails it).
    pub fn sums_rows(width: u32, floor: u64) -> u32 {
        let rows = Self::floor_rows(width, floor);
        rows.saturating_mul(2).saturating_sub(1).max(1)
    }

    /// `want` rows from `self.row` (at most the rest), fewer or all of them where what would be
    /// left is under the floor's rows.
    fn take_rows(&self, want: u32) -> u32 {
        let left = self.end - self.row;
        let want = want.min(left);
        // A floor within a row leaves no short tail: any number of whole rows reaches it.
        let floor_rows = Self::floor_rows(self.width, self.floor);
        if floor_rows == 1 || left - want == 0 || left - want >= floor_rows {
            want
        } else if left >= 2 * floor_rows {
            // Fewer rows, leaving the floor's rows for the next band.
            left - floor_rows
        } else {
            left
        }
    }

    /// The next band of at most `budget` camera samples (at least one pixel's sample and the
    /// floor), or None when the rows are done.
    pub fn next(&mut self, budget: u64) -> Option<Band> {
        if self.done() {
            return None;
        }
        let (w, spp, b) = (self.width as u64, self.spp as u64, budget.max(1));
        let row = self.row;
        if let Some(pass) = self.pass {
            return Some(self.next_pass_band(pass, b));
        }
        let floor_rows = Self::floor_rows(self.width, self.floor);
        if self.col == 0 && b >= w * spp * floor_rows as u64 {
            let rows = self.take_rows((b / (w * spp)).min(u32::MAX as u64) as u32);
            self.row += rows;
            return Some(Band { row, rows, cols: (0, self.width), samples: (0, self.spp), clears_sums: false });
        }
        if floor_rows > 1 {
            // A floor wider than a row: the floor's rows (or the rest), in passes of a run of
            // samples when all of theirs are over the budget; at one sample a pixel, the floor
            // wins over the budget.
            let rows = self.take_rows(floor_rows);
            let pixels = w * rows as u64;
            let chunk = (b / pixels).clamp(1, spp);
            if chunk == spp {
                self.row += rows;
                return Some(Band { row, rows, cols: (0, self.width), samples: (0, self.spp), clears_sums: false });
            }
            self.pass = Some(Pass { rows, col0: 0, s0: 0, s1: chunk as u32 });
            let mut band = self.next(budget).expect("rows are left");
            band.clears_sums = true;
            return Some(band);
        }
        let rest = (self.width - self.col) as u64;
        if b >= spp * self.floor.min(rest) {
            let cols = self.columns(b / spp);
            let band =
                Band { row, rows: 1, cols: (self.col, self.col + cols), samples: (0, self.spp), clears_sums: false };
            self.col += cols;
            if self.col == self.width {
                self.next_row();
            }
            return Some(band);
        }
        if spp == 1 {
            // One sample a pixel and the floor's pixels over the budget: the floor wins.
            let cols = self.columns(self.floor);
            let band = Band { row, rows: 1, cols: (self.col, self.col + cols), samples: (0, 1), clears_sums: false };
            self.col += cols;
            if self.col == self.width {
                self.next_row();
            }
            return Some(band);
        }
        // The floor's pixels' samples are more than the budget: passes of a run of samples over
        // the rest of the row, summed in ACCUM.
        let chunk = (b / rest).clamp(1, spp - 1) as u32;
        self.pass = Some(Pass { rows: 1, col0: self.col, s0: 0, s1: chunk });
        let mut band = self.next(budget).expect("a row is left");
        band.clears_sums = true;
        Some(band)
    }

    /// Columns from `self.col` for a band that wants `want` pixels of one row: at least the floor,
    /// and the rest of the row when what would be left is under the floor.
    fn columns(&self, want: u64) -> u32 {
        let rest = (self.width - self.col) as u64;
        let cols = want.max(self.floor).min(rest);
        (if rest - cols < self.floor { rest } else { cols }) as u32
    }

    /// The next band of the run of passes `pass`.
    fn next_pass_band(&mut self, pass: Pass, b: u64) -> Band {
        let row = self.row;
        let per = (pass.s1 - pass.s0) as u64;
        let cols = if pass.rows > 1 { self.width - self.col } else { self.columns(b / per) };
        let band = Band {
            row,
            rows: pass.rows,
            cols: (self.col, self.col + cols),
            samples: (pass.s0, pass.s1),
            clears_sums: false,
        };
        self.col += cols;
        if self.col == self.width {
            if pass.s1 == self.spp {
                self.row += pass.rows;
                self.col = 0;
                self.pass = None;
            } else {
                // The next pass's samples, for the whole of the pass's pixels.
                let pixels = (self.width - pass.col0) as u64 * pass.rows as u64;
                let chunk = (b / pixels).clamp(1, (self.spp - pass.s1) as u64) as u32;
                self.col = pass.col0;
                self.pass = Some(Pass { s0: pass.s1, s1: pass.s1 + chunk, ..pass });
            }
        }
        band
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
    /// in order (the sum order the one-submission kernel has); every band at least the floor (or
    /// all the tile has), and within its budget unless the floor's least band is over it.
    fn cover(width: u32, spp: u32, first: u32, end: u32, floor: u64, budgets: impl Fn(usize) -> u64) -> Vec<Band> {
        // Within its budget where the budget holds still; a pass keeps the run of samples it began
        // with when the budget shrinks under it (at least one column a band).
        let steady = budgets(0) == budgets(1) && budgets(1) == budgets(2);
        let tile = width as u64 * (end - first) as u64;
        let floor_rows = Bands::floor_rows(width, floor);
        let least = if floor_rows > 1 { floor_rows as u64 * width as u64 } else { floor };
        let mut bands = Bands::new(width, spp, first, end, floor);
        let mut seen = vec![0u32; (width * (end - first)) as usize];
        let mut out = vec![];
        while let Some(band) = bands.next(budgets(out.len())) {
            let budget = budgets(out.len()).max(1);
            let over = band.camera_samples() > budget;
            // Over it only by less than the floor's least band (a short tail joined to the band),
            // or as the least band itself.
            let per = (band.samples.1 - band.samples.0) as u64;
            let tail = band.camera_samples() < budget.saturating_add(least * per);
            assert!(
                !steady || !over || tail || band.pixels() < 2 * least,
                "{band:?} over its budget {budget} (floor {floor})"
            );
            assert!(band.pixels() >= floor.min(tile), "{band:?} under the floor {floor}");
            assert!(band.rows == 1 || band.cols == (0, width), "{band:?}");
            assert!(band.rows <= Bands::sums_rows(width, floor) || !band.uses_sums(spp), "{band:?} overflows ACCUM");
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
        for floor in [1, 3, 20, 64, 1 << 17] {
            for (w, spp) in [(7, 1), (7, 5), (64, 16), (1, 9), (13, 1000)] {
                for budget in [1, 2, 3, 6, 7, 40, 1000, 1 << 20] {
                    cover(w, spp, 3, 11, floor, |_| budget);
                    cover(w, spp, 0, 40, floor, |_| budget);
                }
                // A budget that changes every band (as the measured pace makes it).
                cover(w, spp, 0, 9, floor, |i| [1, 50, 3, 7000, 2, 9][i % 6]);
            }
        }
    }

    #[test]
    fn a_large_budget_is_one_band_and_a_small_one_splits_samples() {
        assert_eq!(cover(640, 4, 0, 480, 1, |_| u64::MAX).len(), 1);
        let bands = cover(10, 8, 0, 2, 1, |_| 5);
        // 10 columns of 8 samples in bands of 5 camera samples: passes over each row.
        assert!(bands.iter().all(|b| b.rows == 1 && b.uses_sums(8)));
        assert_eq!(bands.iter().filter(|b| b.clears_sums).count(), 2, "one run of passes a row");
        assert!(bands[0].clears_sums && bands[0].samples.0 == 0);
    }

    /// A GPU-like device: 96 compute units and a 1280x720 frame whose one row of 64 samples is
    /// over the budget. Without a floor that is 64-sample passes over columns of one row (20
    /// lanes a dispatch); with the device's floor, passes over the floor's rows of every column.
    #[test]
    fn a_gpu_floor_makes_passes_over_many_rows() {
        let info = gpu_like(Some(96 * 2 * 16 * 64));
        let floor = floor(&info);
        assert_eq!(floor, 96 * 2 * 16 * 64);
        let budget = 20 * 64;
        let cpu = cover(1280, 64, 0, 720, 1, |_| budget);
        assert!(cpu.iter().all(|b| b.rows == 1 && b.pixels() <= 1280));
        let gpu = cover(1280, 64, 0, 720, floor, |_| budget);
        let floor_rows = (floor as u32).div_ceil(1280);
        assert!(gpu.iter().all(|b| b.rows >= floor_rows && b.cols == (0, 1280)), "{:?}", &gpu[..3]);
        assert!(gpu.iter().all(|b| b.samples.1 - b.samples.0 == 1), "one sample a pass at this budget");
        // 720 rows: passes over 154 rows three times, then the 258 left (no band under the floor).
        let runs: Vec<u32> = gpu.iter().filter(|b| b.clears_sums).map(|b| b.rows).collect();
        assert_eq!(runs, [154, 154, 154, 258]);
        assert_eq!(gpu.len(), 4 * 64);
        // A budget over the floor's rows of every sample: whole rows, the budget's worth, the
        // third band shorter so the last is not under the floor.
        let rows = cover(1280, 4, 0, 720, floor, |_| 1280 * 4 * 200);
        assert_eq!(rows.iter().map(|b| b.rows).collect::<Vec<_>>(), [200, 200, 166, 154]);
        // A frame smaller than the floor is one band.
        assert_eq!(cover(64, 4, 0, 64, floor, |_| 1).len(), 4);
        assert_eq!(cover(64, 1, 0, 64, floor, |_| 1).len(), 1);
    }

    #[test]
    fn the_floor_comes_from_the_device() {
        assert_eq!(floor(&gpu_like(Some(5000))), 5000);
        assert_eq!(floor(&gpu_like(None)), GPU_FLOOR);
        let cpu = DeviceInfo::for_tests(0, "llvmpipe", vk::PhysicalDeviceType::CPU, true);
        assert_eq!(floor(&cpu), 1);
    }

    fn gpu_like(resident_lanes: Option<u64>) -> DeviceInfo {
        let mut info = DeviceInfo::for_tests(0, "a GPU", vk::PhysicalDeviceType::DISCRETE_GPU, true);
        info.resident_lanes = resident_lanes;
        info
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
