//! The fuzz targets' bodies (fuzz/fuzz_targets/*.rs call these; tests/fuzz_regressions.rs runs
//! them on every input that once failed). Each either loads its input or gets an error, and
//! panics only where a promise breaks: a panic inside the loader, or a loaded scene whose
//! flattened data breaks the kernel's invariants (src/flat/invariants.rs).

use crate::flat::SceneData;
use crate::scene::{parse_scene, Scene};
use std::path::{Path, PathBuf};

/// Flattens a loaded scene in both precisions (with its BVH) and checks the invariants.
fn check(scene: &Scene) {
    // A small image: the camera basis depends on the aspect ratio only.
    for (w, h) in [(scene.settings.width.min(64), scene.settings.height.min(64)), (1, 1)] {
        let f32_data = SceneData::<f32>::new(scene, w, h);
        if let Err(e) = f32_data.check_invariants() {
            panic!("a loaded scene breaks the f32 kernel's invariants: {e}");
        }
        let f64_data = SceneData::<f64>::new(scene, w, h);
        if let Err(e) = f64_data.check_invariants() {
            panic!("a loaded scene breaks the f64 kernel's invariants: {e}");
        }
    }
}

/// A folder of this process and target's own for the files a target writes.
fn scratch(target: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vkray-fuzz-{}", std::process::id())).join(target);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// Any bytes as a scene file.
pub fn scene_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    // Meshes it names resolve against a folder with no OBJ files (a missing file is an error).
    if let Ok(scene) = parse_scene(text, &scratch("scene_json").join("scene.json")) {
        check(&scene);
    }
}

/// Any bytes as an OBJ file, loaded as the mesh of a fixed scene.
pub fn obj_mesh(data: &[u8]) {
    let dir = scratch("obj_mesh");
    std::fs::write(dir.join("mesh.obj"), data).expect("the OBJ file written");
    let scene = r#"{"lights": [{"pos": [0, 5, -5], "color": [1, 1, 1], "intensity": 10, "attenuate": 1}],
        "objects": [{"type": "mesh", "objFile": "mesh.obj", "scale": 2, "offset": [0, 0, 8]}]}"#;
    if let Ok(scene) = parse_scene(scene, &dir.join("scene.json")) {
        check(&scene);
    }
}

/// A scene (the bytes before the first NUL) and the `mesh.obj` beside it (the bytes after).
pub fn load_path(data: &[u8]) {
    let (scene, obj) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    let Ok(text) = std::str::from_utf8(scene) else { return };
    let dir = scratch("load_path");
    std::fs::write(dir.join("mesh.obj"), obj).expect("the OBJ file written");
    if let Ok(scene) = parse_scene(text, &dir.join("scene.json")) {
        check(&scene);
    }
}

/// Runs target `name` on `data` (for the regression tests).
pub fn run(name: &str, data: &[u8]) {
    match name {
        "scene_json" => scene_json(data),
        "obj_mesh" => obj_mesh(data),
        "load_path" => load_path(data),
        _ => panic!("no fuzz target {name}"),
    }
}

/// The folder of a regression input, `fuzz/regressions/TARGET`.
pub fn regressions(root: &Path, target: &str) -> PathBuf {
    root.join("fuzz/regressions").join(target)
}
