//! Live reload: the scene file and the OBJ files it reads, watched by polling their modification
//! times (and sizes) from the event loop. A poll every ~200 ms is a few `stat` calls, works on
//! every filesystem (network mounts and containers included, where inotify may not) and needs no
//! dependency, so it is preferred over the `notify` crate.

use crate::scene::{Scene, Shape};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

pub const POLL_EVERY: Duration = Duration::from_millis(200);

/// What a file looked like at the last poll: None when it could not be read.
type Stamp = Option<(SystemTime, u64)>;

fn stamp(path: &Path) -> Stamp {
    let m = std::fs::metadata(path).ok()?;
    Some((m.modified().ok()?, m.len()))
}

pub struct Watcher {
    files: Vec<(PathBuf, Stamp)>,
    next_poll: Instant,
}

impl Watcher {
    /// Watches `scene_path` and, when the scene loaded, every OBJ file it read.
    pub fn new(scene_path: &Path, scene: Option<&Scene>) -> Watcher {
        let mut paths = vec![scene_path.to_path_buf()];
        if let Some(s) = scene {
            for o in &s.objects {
                if let Shape::Mesh { source, .. } = &o.shape {
                    if !paths.contains(source) {
                        paths.push(source.clone());
                    }
                }
            }
        }
        Watcher { files: paths.into_iter().map(|p| (p.clone(), stamp(&p))).collect(), next_poll: Instant::now() }
    }

    /// After a successful reload: the new scene's OBJ files, keeping the stamps already seen.
    pub fn follow(&mut self, scene_path: &Path, scene: &Scene) {
        let fresh = Watcher::new(scene_path, Some(scene));
        self.files = fresh.files;
    }

    /// When the next poll is due.
    pub fn deadline(&self) -> Instant {
        self.next_poll
    }

    /// Polls when due: whether any watched file changed (or appeared, or went) since the last poll.
    pub fn changed(&mut self, now: Instant) -> bool {
        if now < self.next_poll {
            return false;
        }
        self.next_poll = now + POLL_EVERY;
        let mut changed = false;
        for (path, seen) in &mut self.files {
            let now = stamp(path);
            if now != *seen {
                *seen = now;
                changed = true;
            }
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_edit_is_seen_once() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.json");
        std::fs::write(&path, "{}").unwrap();
        let mut w = Watcher::new(&path, None);
        let t = Instant::now();
        assert!(!w.changed(t));
        std::fs::write(&path, "{ }").unwrap();
        assert!(!w.changed(t + Duration::from_millis(1)), "not polled before it is due");
        assert!(w.changed(t + POLL_EVERY * 2));
        assert!(!w.changed(t + POLL_EVERY * 4));
    }
}
