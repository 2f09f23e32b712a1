//! Progress bars (`indicatif`) on stderr, drawn only on a terminal and without `--quiet`.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal;

/// A bar of `len` steps counting `unit`s, with rate and time left; hidden when `quiet` or when
/// stderr is not a terminal.
pub fn bar(len: u64, unit: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    // indicatif's own {per_sec} prints four decimals (865.2274/s); three figures are enough.
    let template = format!("{{bar:40}} {{pos}}/{{len}} {unit} {{rate}} ETA {{eta}} {{msg}}");
    let style = ProgressStyle::with_template(&template)
        .expect("valid template")
        .with_key("rate", |state: &ProgressState, w: &mut dyn std::fmt::Write| {
            let _ = write!(w, "{}/s", rate(state.per_sec()));
        })
        .progress_chars("=> ");
    bar.set_style(style);
    bar
}

/// A spinner with elapsed time for work of unknown length (a single render's phases).
pub fn spinner(quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    bar.set_style(ProgressStyle::with_template("{spinner} {elapsed} {msg}").expect("valid template"));
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}

/// A rate to three significant figures (865/s, 12.3/s, 0.412/s).
pub fn rate(per_sec: f64) -> String {
    match per_sec {
        r if !r.is_finite() => "-".into(),
        r if r >= 100.0 => format!("{r:.0}"),
        r if r >= 10.0 => format!("{r:.1}"),
        r if r >= 1.0 => format!("{r:.2}"),
        r => format!("{r:.3}"),
    }
}

/// "1 frame", "2 frames": a count and its noun, plural where it is not one.
pub fn counted(n: impl Into<u64>, noun: &str) -> String {
    let n = n.into();
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn rates_and_counts_read_as_words() {
        assert_eq!(super::rate(865.2274), "865");
        assert_eq!(super::rate(12.345), "12.3");
        assert_eq!(super::rate(0.41234), "0.412");
        assert_eq!(super::counted(1u32, "frame"), "1 frame");
        assert_eq!(super::counted(0u32, "frame"), "0 frames");
        assert_eq!(super::counted(67u32, "frame"), "67 frames");
    }
}
