//! What the viewer can be asked to do, from the mouse, the keyboard or a `--script` line.

/// One request; mouse and keyboard events and script lines all become these.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// A left-drag of (dx, dy) pixels.
    Orbit {
        dx: f64,
        dy: f64,
    },
    /// A right-drag of (dx, dy) pixels.
    Pan {
        dx: f64,
        dy: f64,
    },
    /// Wheel steps, positive towards lookAt.
    Zoom(f64),
    /// Go to animation frame N.
    Frame(u32),
    /// Step the animation by this many frames (←/→).
    Step(i32),
    TogglePlay,
    ResetCamera,
    /// Save the full-quality frame as PNG.
    Save,
    /// Print the camera as a `vkray.camera` block on stdout.
    PrintCamera,
    TogglePrecision,
    /// Soft-shadow setting 1-4 (see `ShadowSetting`).
    Shadows(u8),
    Quit,
}

impl Action {
    /// The action of a key, by the name a script uses: a character, or space, left, right, escape.
    pub fn for_key(name: &str) -> Option<Action> {
        Some(match name {
            "space" | " " => Action::TogglePlay,
            "left" => Action::Step(-1),
            "right" => Action::Step(1),
            "r" => Action::ResetCamera,
            "s" => Action::Save,
            "c" => Action::PrintCamera,
            "f" => Action::TogglePrecision,
            "1" | "2" | "3" | "4" => Action::Shadows(name.as_bytes()[0] - b'0'),
            "q" | "escape" => Action::Quit,
            _ => return None,
        })
    }
}

/// The soft-shadow setting keys 1-4 choose, each what `--soft-shadows` would give.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShadowSetting {
    /// 1: as the scene (and the command line) says.
    Scene,
    /// 2: hard shadows (`--soft-shadows 0`).
    Hard,
    /// 3: 3x3 rays per light (`--soft-shadows 3`).
    Three,
    /// 4: 6x6 rays per light (`--soft-shadows 6`).
    Six,
}

impl ShadowSetting {
    pub fn from_key(k: u8) -> Option<ShadowSetting> {
        Some(match k {
            1 => ShadowSetting::Scene,
            2 => ShadowSetting::Hard,
            3 => ShadowSetting::Three,
            4 => ShadowSetting::Six,
            _ => return None,
        })
    }

    /// The K of `--soft-shadows K` (None: the scene's own).
    pub fn samples(self) -> Option<u32> {
        match self {
            ShadowSetting::Scene => None,
            ShadowSetting::Hard => Some(0),
            ShadowSetting::Three => Some(3),
            ShadowSetting::Six => Some(6),
        }
    }
}
