//! Bad scenes get errors naming the file, the JSON path (or line and column) and the problem;
//! unknown keys warn with the nearest known key; both spellings of the format load.

mod common;

use std::path::Path;
use vkray::scene::{parse_scene, MaterialKind, ReflectType, Shape, Special};

fn err(text: &str) -> String {
    parse_scene(text, Path::new("bad.json")).expect_err("must be rejected").to_string()
}

fn scene_with(object: &str) -> String {
    format!(r#"{{"lights": [], "objects": [{{"type": "plane", "normal": [0,1,0], "dist": 0}}, {object}]}}"#)
}

#[test]
fn syntax_errors_have_line_and_column() {
    let e = err("{\n  \"lights\": [],\n  \"objects\": [,]\n}");
    assert!(e.starts_with("bad.json:3:15: invalid JSON"), "{e}");
}

#[test]
fn impossible_values_name_the_path() {
    let e = err(&scene_with(r#"{"type": "sphere", "center": [0,0,0], "radius": -2}"#));
    assert_eq!(e, "bad.json: objects[1].radius: must be > 0, got -2");
    let e = err(&scene_with(r#"{"type": "sphere", "center": [0,"x",0], "radius": 1}"#));
    assert_eq!(e, "bad.json: objects[1].center[1]: expected a number, got the string \"x\"");
    let e = err(&scene_with(r#"{"type": "box", "minCorner": [1,0,0], "maxCorner": [0,1,1]}"#));
    assert!(e.contains("objects[1]: minCorner"), "{e}");
    let e = err(&scene_with(r#"{"type": "cylinder", "bottomCenter": [1,1,1], "topCenter": [1,1,1], "radius": 1}"#));
    assert!(e.contains("objects[1]: bottomCenter and topCenter coincide"), "{e}");
    // Distinct in f64, one point in f32 (1 + 1e-9 rounds to 1): the kernel would divide by zero.
    let e =
        err(&scene_with(r#"{"type": "cone", "bottomCenter": [1,1,1], "topCenter": [1,1.000000001,1], "radius": 1}"#));
    assert!(
        e.contains("objects[1]: bottomCenter [1, 1, 1] and topCenter [1, 1.000000001, 1] coincide once rounded to f32"),
        "{e}"
    );
    // Far apart in f32, but the squared length underflows there.
    let e = err(&scene_with(r#"{"type": "cylinder", "bottomCenter": [0,0,0], "topCenter": [1e-30,0,0], "radius": 1}"#));
    assert!(e.contains("coincide once rounded to f32"), "{e}");
    let e = err(&scene_with(r#"{"type": "cylinder", "bottomCenter": [0,0,0], "topCenter": [0,1,0], "radius": 1e-30}"#));
    assert_eq!(e, "bad.json: objects[1]: radius 1e-30 is too small for the kernel's f32: its square is 0");
    let e = err(&scene_with(r#"{"type": "plane", "normal": [0,0,0], "dist": 1}"#));
    assert_eq!(e, "bad.json: objects[1].normal: must not be the zero vector");
    let e = err(r#"{"lights": [{"pos": [0,0,0], "color": [1,1,1], "intensity": 1, "attenuate": 0}], "objects": []}"#);
    assert_eq!(e, "bad.json: lights[0].attenuate: must be > 0, got 0");
    let e = err(r#"{"lights": [], "objects": [], "vkray": {"width": 0}}"#);
    assert_eq!(e, "bad.json: vkray.width: must be an integer in 1..=16384, got 0");
    let e = err(&scene_with(r#"{"type": "sphere", "center": [0,0,1e20], "radius": 1}"#));
    assert_eq!(e, "bad.json: objects[1].center[2]: magnitude must be at most 1e15, got 100000000000000000000");
    // JSON has no infinity; an overflowing literal is caught by the parser, with its position.
    let e = err(r#"{"lights": [], "objects": [], "vkray": {"eps": 1e999}}"#);
    assert_eq!(e, "bad.json:1:52: invalid JSON: number out of range");
}

#[test]
fn missing_keys_and_bad_enums() {
    assert_eq!(err(r#"{"objects": []}"#), "bad.json: (top level): missing required key `lights`");
    let e = err(&scene_with(r#"{"type": "sphere", "center": [0,0,0]}"#));
    assert_eq!(e, "bad.json: objects[1]: missing required key `radius`");
    let e = err(&scene_with(r#"{"type": "spere", "center": [0,0,0], "radius": 1}"#));
    assert!(e.starts_with("bad.json: objects[1].type: unknown value \"spere\" (did you mean \"sphere\"?)"), "{e}");
    let e = err(&scene_with(r#"{"type": "sphere", "center": [0,0,0], "radius": 1, "material": {"type": "PHONG"}}"#));
    assert!(e.contains("objects[1].material.type: unknown value \"PHONG\""), "{e}");
    let e = err(r#"{"lights": [], "objects": [], "camera": [0,0,0], "cameraAngle": [0,0,0]}"#);
    assert!(e.contains("both `cameraAngle` and `camera` given"), "{e}");
}

#[test]
fn missing_obj_file_is_reported() {
    let e = err(&scene_with(r#"{"type": "mesh", "objFile": "nowhere/none.obj"}"#));
    assert!(e.starts_with("bad.json: objects[1].objFile: OBJ file \"nowhere/none.obj\" not found"), "{e}");
}

/// A bad OBJ file's error names the scene field, the OBJ file, its line and its model (`o`/`g`),
/// and the problem; both spellings of the key load a good one, forward references included.
#[test]
fn obj_errors_name_the_file_line_and_model() {
    let dir = tempfile::tempdir().unwrap();
    let load = |obj: &str| {
        std::fs::write(dir.path().join("m.obj"), obj).unwrap();
        let text = scene_with(r#"{"type": "mesh", "objFile": "m.obj"}"#);
        parse_scene(&text, &dir.path().join("s.json")).map_err(|e| e.to_string())
    };
    let e = load("v 0 0 0\no wing\nv 1 x 0\n").unwrap_err();
    assert!(
        e.contains("s.json: objects[1].objFile: ")
            && e.contains("m.obj: line 3 (model \"wing\"): vertex coordinate \"x\" is not a number"),
        "{e}"
    );
    let e = load("v 0 0 0\nv 1 0 0\nv 0 1 0\ng body\nf 1 2 3\nf 1 2 9\n").unwrap_err();
    assert!(e.contains("line 6 (model \"body\"): the face names vertex 9 but the file has 3 vertices"), "{e}");
    let e = load("v 0 0 0\nv 1 0 0\nf 1 2\n").unwrap_err();
    assert!(e.contains("line 3 (model \"unnamed_object\"): a face needs at least 3 vertices"), "{e}");
    let e = load("v 1e300 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap_err();
    assert!(e.contains("line 4 (model \"unnamed_object\"): vertex 1") && e.contains("finite and at most"), "{e}");
    let e = load("v 0 0 0\nvn 0 0 1\n").unwrap_err();
    assert!(e.contains("has no faces"), "{e}");
    let s = load("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
    let Shape::Mesh { mesh, .. } = &s.objects[1].shape else { panic!("mesh expected") };
    assert_eq!(mesh.len(), 1);
    std::fs::write(dir.path().join("m.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let old = scene_with(r#"{"type": "mesh", "objfile": "m.obj"}"#);
    assert!(parse_scene(&old, &dir.path().join("s.json")).is_ok(), "the 2018 spelling objfile");
}

#[test]
fn unknown_keys_warn_with_the_nearest_key() {
    let text = r#"{"lights": [], "objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "radus": 2,
        "material": {"colour": [1,0,0]}}], "vkray": {"maxdepth": 3}, "comment": "ok"}"#;
    let s = parse_scene(text, Path::new("w.json")).unwrap();
    let w = s.warnings.join("\n");
    assert!(w.contains("w.json: objects[0]: unknown key `radus` ignored (did you mean `radius`?)"), "{w}");
    assert!(w.contains("objects[0].material: unknown key `colour` ignored (did you mean `color`?)"), "{w}");
    assert!(w.contains("vkray: unknown key `maxdepth` ignored (did you mean `maxDepth`?)"), "{w}");
    assert_eq!(s.warnings.len(), 3, "comment keys are allowed: {w}");
}

#[test]
fn material_defaults_merge_and_both_spellings() {
    let text = r#"{"lights": [], "objects": [
        {"type": "sphere", "center": [0,0,0], "radius": 1, "material": {"type": "PHONGMATERIAL", "reflectType": "MIRRORREFLECT", "special": "MYSPECIAL"}},
        {"type": "sphere", "center": [0,0,0], "radius": 1}]}"#;
    let s = parse_scene(text, Path::new("m.json")).unwrap();
    let m = s.objects[0].material;
    assert_eq!((m.kind, m.reflect_type, m.special), (MaterialKind::Phong, ReflectType::Mirror, Special::Perlin));
    assert_eq!((m.shininess, m.refraction_ratio, m.color.x), (10000.0, 0.8, 0.5), "defaults kept");
    assert_eq!(s.objects[1].material, vkray::scene::Material::default());
}

#[test]
fn cos426_scenes_load_without_warnings() {
    let Some(dir) = common::cos426_dir() else {
        return;
    };
    let scenes = common::scenes_under(&dir);
    assert!(scenes.len() >= 4, "expected the 2018 and 2023 scenes");
    for p in scenes {
        let s = vkray::scene::load_scene(&p).unwrap_or_else(|e| panic!("{e}"));
        assert!(s.warnings.is_empty(), "{}: {:?}", p.display(), s.warnings);
        for o in &s.objects {
            if let Shape::Mesh { mesh, source } = &o.shape {
                assert!(source.is_file() && !mesh.is_empty(), "{}", p.display());
            }
        }
    }
}

#[test]
fn project_scenes_load_without_warnings() {
    let scenes = common::scenes_under(&common::project().join("scenes"));
    assert!(scenes.len() >= 10);
    for p in scenes {
        let s = vkray::scene::load_scene(&p).unwrap_or_else(|e| panic!("{e}"));
        assert!(s.warnings.is_empty(), "{}: {:?}", p.display(), s.warnings);
    }
}

#[test]
fn polygon_faces_are_fans() {
    let s = vkray::scene::load_scene(&common::project().join("scenes/meshes.json")).unwrap();
    let Shape::Mesh { mesh, .. } = &s.objects[1].shape else { panic!("mesh expected") };
    // Two pentagons (3 triangles each) and five quads (2 each).
    assert_eq!(mesh.len(), 2 * 3 + 5 * 2);
    // scale 6, offset (-9, -2, 8): the first vertex (1, -1, 0) lands at (-3, -8, 8).
    assert_eq!(mesh.triangle(0)[0], glam::DVec3::new(-3.0, -8.0, 8.0));
}

/// `vkray.animation.camera` (issue 9, item 5): malformed orbits and keys, and a key path that
/// runs through its lookAt, are errors naming the path (and the frame).
#[test]
fn camera_motion_errors_name_the_path() {
    let with = |camera: &str| {
        format!(
            r#"{{"lights": [], "objects": [], "vkray": {{"camera": {{"position": [0, 0, -10], "lookAt": [0, 0, 0]}},
                "animation": {{"frames": 20, "camera": {camera}}}}}}}"#
        )
    };
    let e = err(&with(r#"{"orbit": {"turns": 1, "degreesPerFrame": 3}}"#));
    assert!(e.contains("vkray.animation.camera.orbit: give turns or degreesPerFrame, not both"), "{e}");
    let e = err(&with(r#"{"keys": [{"frame": 5}, {"frame": 5}]}"#));
    assert!(e.contains("vkray.animation.camera.keys[1]: frame 5 must come after the previous key's 5"), "{e}");
    let e = err(&with(r#"{"keys": []}"#));
    assert!(e.contains("keys: needs at least one key"), "{e}");
    let e = err(&with(r#"{"keys": [{"frame": 0}, {"frame": 10, "position": [0, 0, 10]}]}"#));
    assert!(e.contains("vkray.animation.camera: frame") && e.contains("coincide"), "through the lookAt: {e}");
    let e = err(&with(r#"{"keys": [{"frame": 0, "fovY": 190}]}"#));
    assert!(e.contains("keys[0].fovY: must be in (0, 180) degrees, got 190"), "{e}");
    let e = err(&with(r#"{"spin": 1}"#));
    assert!(e.contains("expected orbit or keys"), "{e}");
    let ok = parse_scene(
        &with(r#"{"keys": [{"frame": 0}, {"frame": 10, "position": [10, 0, 0], "fovY": 30}]}"#),
        Path::new("ok.json"),
    );
    assert!(ok.is_ok(), "{:?}", ok.err());
}
