//! `--script FILE`: camera moves and keys, one per line, fed to the same handlers as the mouse and
//! keyboard (tests and demos drive the real code path with it).
//!
//! ```text
//! # a comment
//! orbit DX DY      # a left-drag of DX, DY pixels
//! pan DX DY        # a right-drag
//! zoom STEPS       # wheel steps (positive: closer)
//! frame N          # go to animation frame N
//! key K            # a key: s, c, r, f, 1-4, space, left, right, q, escape
//! wait-reload      # wait until the scene has been reloaded once more (an edit seen)
//! wait-frame N     # wait until playback has reached animation frame N or later
//! sleep MS
//! quit
//! ```
//! After the last line the viewer quits.

use super::input::Action;
use anyhow::{bail, Context as _, Result};
use std::path::Path;
use std::time::Duration;

#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    Do(Action),
    WaitReload,
    WaitFrame(u32),
    Sleep(Duration),
}

pub fn read(path: &Path) -> Result<Vec<Step>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read script", path.display()))?;
    parse(&text).with_context(|| format!("{}: bad script", path.display()))
}

pub fn parse(text: &str) -> Result<Vec<Step>> {
    let mut steps = vec![];
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        steps.push(parse_line(line).with_context(|| format!("line {}: {line:?}", i + 1))?);
    }
    Ok(steps)
}

fn parse_line(line: &str) -> Result<Step> {
    let words: Vec<&str> = line.split_whitespace().collect();
    let number = |i: usize| -> Result<f64> {
        let w = words.get(i).context("missing a number")?;
        let v: f64 = w.parse().with_context(|| format!("{w:?} is not a number"))?;
        anyhow::ensure!(v.is_finite(), "{w:?} is not a finite number");
        Ok(v)
    };
    let arity = |n: usize| -> Result<()> {
        anyhow::ensure!(words.len() == n + 1, "{} takes {n} argument(s)", words[0]);
        Ok(())
    };
    Ok(match words[0] {
        "orbit" => {
            arity(2)?;
            Step::Do(Action::Orbit { dx: number(1)?, dy: number(2)? })
        }
        "pan" => {
            arity(2)?;
            Step::Do(Action::Pan { dx: number(1)?, dy: number(2)? })
        }
        "zoom" => {
            arity(1)?;
            Step::Do(Action::Zoom(number(1)?))
        }
        "frame" => {
            arity(1)?;
            Step::Do(Action::Frame(words[1].parse().with_context(|| format!("{:?} is not a frame number", words[1]))?))
        }
        "key" => {
            arity(1)?;
            match Action::for_key(words[1]) {
                Some(a) => Step::Do(a),
                None => bail!("unknown key {:?}; keys: s c r f 1 2 3 4 space left right q escape", words[1]),
            }
        }
        "wait-reload" => {
            arity(0)?;
            Step::WaitReload
        }
        "wait-frame" => {
            arity(1)?;
            Step::WaitFrame(words[1].parse().with_context(|| format!("{:?} is not a frame number", words[1]))?)
        }
        "sleep" => {
            arity(1)?;
            let ms = number(1)?;
            anyhow::ensure!(ms >= 0.0, "sleep takes milliseconds, at least 0");
            Step::Sleep(Duration::from_secs_f64(ms / 1000.0))
        }
        "quit" => {
            arity(0)?;
            Step::Do(Action::Quit)
        }
        w => {
            bail!("unknown command {w:?}; commands: orbit, pan, zoom, frame, key, wait-reload, wait-frame, sleep, quit")
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_command_parses() {
        let steps = parse(
            "# moves\norbit 10 -5\npan 3 4\nzoom 2\nframe 7\nkey s\nkey space # toggle\nwait-reload\nwait-frame 4\nsleep 50\nquit\n",
        )
        .unwrap();
        assert_eq!(
            steps,
            vec![
                Step::Do(Action::Orbit { dx: 10.0, dy: -5.0 }),
                Step::Do(Action::Pan { dx: 3.0, dy: 4.0 }),
                Step::Do(Action::Zoom(2.0)),
                Step::Do(Action::Frame(7)),
                Step::Do(Action::Save),
                Step::Do(Action::TogglePlay),
                Step::WaitReload,
                Step::WaitFrame(4),
                Step::Sleep(Duration::from_millis(50)),
                Step::Do(Action::Quit),
            ]
        );
    }

    #[test]
    fn a_bad_line_is_named() {
        let e = format!("{:#}", parse("orbit 1 2\nzoom far\n").unwrap_err());
        assert!(e.contains("line 2") && e.contains("\"far\" is not a number"), "{e}");
        let e = format!("{:#}", parse("key x\n").unwrap_err());
        assert!(e.contains("unknown key \"x\""), "{e}");
        let e = format!("{:#}", parse("orbit 1\n").unwrap_err());
        assert!(e.contains("orbit takes 2 argument(s)"), "{e}");
    }
}
