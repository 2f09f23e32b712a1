//! Reads a COS 426 scene file (scene-format.md §1, both the 2018 and 2023 spellings) and its
//! `vkray` block (§3) into a `Scene`. Syntax errors carry line and column; wrong types and
//! impossible values carry the JSON path; unknown keys warn with the nearest known key.

use super::camera::CameraSpec;
use super::camera_motion::{CameraKey, CameraMotion};
use super::error::SceneError;
use super::json::{Node, Reader};
use super::model::*;
use super::obj::load_mesh;
use crate::shape_kind::ShapeKind;
use crate::shapes::ReadContext;
use glam::DVec3;
use serde_json::{Map, Value};
use std::path::Path;

const TOP_KEYS: &[&str] = &["lights", "objects", "cameraAngle", "camera", "vkray"];
const LIGHT_KEYS: &[&str] = &["pos", "color", "intensity", "attenuate"];
const VKRAY_KEYS: &[&str] = &[
    "width",
    "height",
    "camera",
    "maxDepth",
    "spp",
    "eps",
    "triangle",
    "accel",
    "pipeline",
    "totalInternalReflection",
    "checkerSize",
    "softShadows",
    "animation",
    "numerics",
];

/// Largest accepted image side; beyond it the output buffers stop fitting one allocation.
pub const MAX_SIDE: u64 = 16384;
/// The most camera samples per pixel (`vkray.spp`, `--spp`).
pub const MAX_SPP: u32 = 4096;

pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io { file: path.to_path_buf(), source })?;
    parse_scene(&text, path)
}

/// Loads a scene and prints its warnings to stderr, one `vkray: warning:` line each: what every
/// command that reads a scene file does.
pub fn load_scene_warning(path: &Path) -> Result<Scene, SceneError> {
    let s = load_scene(path)?;
    for w in &s.warnings {
        eprintln!("vkray: warning: {w}");
    }
    Ok(s)
}

/// Parses scene text; `path` names the file in messages and anchors relative OBJ paths.
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, SceneError> {
    let value: Value = serde_json::from_str(text).map_err(|e| SceneError::Syntax {
        file: path.to_path_buf(),
        line: e.line(),
        column: e.column(),
        message: strip_position(&e.to_string()),
    })?;
    let mut r = Reader { file: path.to_path_buf(), warnings: vec![] };
    let root = Node { value: &value, path: String::new() };
    let top = r.object(&root, TOP_KEYS)?;

    let settings_node = r.field(&root, top, "vkray");
    let (settings, look_at, camera_motion) = match &settings_node {
        Some(n) => read_settings(&mut r, n)?,
        None => (Settings::default(), None, None),
    };
    let camera = match look_at {
        Some(c) => c,
        None => {
            let angle = match r.field_any(&root, top, &["cameraAngle", "camera"])? {
                Some(n) => r.vec3(&n)?,
                None => DVec3::ZERO,
            };
            CameraSpec::Fixed { angle }
        }
    };

    let lights_node = r.required(&root, top, "lights")?;
    let mut lights = vec![];
    for n in r.array(&lights_node)? {
        lights.push(read_light(&mut r, &n)?);
    }
    let objects_node = r.required(&root, top, "objects")?;
    let mut objects = vec![];
    let material_defaults = Material { checker_size: settings.checker_size, ..Material::default() };
    let ctx = ReadContext { bounce: settings.animation.map_or((0.0, 1.0), |a| (a.k1, a.k2)) };
    for n in r.array(&objects_node)? {
        objects.push(read_object(&mut r, &n, path, &material_defaults, &ctx)?);
    }
    if let (Some(motion), Some(a)) = (&camera_motion, settings.animation) {
        // Every frame's camera must form an image (a key path can pass through its lookAt).
        let scene_camera = camera;
        for f in 0..a.frames {
            if let Some(why) = super::camera_motion::camera_problem(&motion.at(&scene_camera, f)) {
                let node = settings_node.as_ref().expect("an animation comes from the vkray block");
                return Err(r.error(&format!("{}.animation.camera", node.path), format!("frame {f}: {why}")));
            }
        }
    }
    Ok(Scene { path: path.to_path_buf(), lights, objects, camera, camera_motion, settings, warnings: r.warnings })
}

/// serde_json appends " at line L column C"; the error already carries both.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

fn read_light(r: &mut Reader, n: &Node) -> Result<Light, SceneError> {
    let m = r.object(n, LIGHT_KEYS)?;
    let color = r.vec3(&r.required(n, m, "color")?)?;
    if color.min_element() < 0.0 {
        return Err(r.error(&format!("{}.color", n.path), "components must be >= 0"));
    }
    Ok(Light {
        pos: r.vec3(&r.required(n, m, "pos")?)?,
        color,
        intensity: r.non_negative(&r.required(n, m, "intensity")?)?,
        // The light model divides by attenuate·distance, so zero would mean infinite light.
        attenuate: r.positive(&r.required(n, m, "attenuate")?)?,
    })
}

/// The keys of a mesh object, beside `type` and `material`.
const MESH_KEYS: &[&str] = &["objFile", "objfile", "scale", "offset"];

/// The reader of each kind's object, generated from the kind table (each kind's keys and reader
/// are in its file in src/shapes/).
macro_rules! shape_reader {
    ($( $(#[$meta:meta])* $kind:ident $name:ident $list:ident $rec:ident $json:literal $bounded:ident $cost:literal
        { $($field:ident : $ft:ident),* $(,)? } )*) => {
        /// The keys of an object of scene-file type `ty` (a kind's or the mesh's), beside
        /// `type` and `material`.
        fn shape_keys(ty: &str) -> &'static [&'static str] {
            $(if ty == $json {
                return <crate::shapes::$kind<f64>>::KEYS;
            })*
            MESH_KEYS
        }

        /// The shape of an object of scene-file type `ty`; None for a mesh.
        fn read_kind(r: &mut Reader, ty: &str, n: &Node, m: &Map<String, Value>, ctx: &ReadContext) -> Result<Option<Shape>, SceneError> {
            $(if ty == $json {
                return Ok(Some(Shape::$kind(<crate::shapes::$kind<f64>>::read(r, n, m, ctx)?)));
            })*
            Ok(None)
        }
    };
}

shape_kinds!(shape_reader);

/// `defaults`: a material without a key takes its value from here.
fn read_object(
    r: &mut Reader,
    n: &Node,
    scene_path: &Path,
    defaults: &Material,
    ctx: &ReadContext,
) -> Result<Object, SceneError> {
    let pre = n.value.as_object().ok_or_else(|| r.error(&n.path, "expected an object"))?;
    let ty_node = r.required(n, pre, "type")?;
    let kinds: Vec<(&str, &str)> =
        ShapeKind::ALL.iter().map(|k| k.json_type()).chain(["mesh"]).map(|k| (k, k)).collect();
    let ty = r.choice(&ty_node, &kinds)?;
    let known: Vec<&str> = ["type", "material"].iter().chain(shape_keys(ty)).copied().collect();
    let m = r.object(n, &known)?;
    let material = match r.field(n, m, "material") {
        Some(mn) => defaults.read(r, &mn)?,
        None => *defaults,
    };
    let shape = match read_kind(r, ty, n, m, ctx)? {
        Some(shape) => shape,
        None => read_mesh(r, n, m, scene_path)?,
    };
    Ok(Object { shape, material })
}

/// A mesh object: its OBJ file, scaled and offset.
fn read_mesh(r: &mut Reader, n: &Node, m: &Map<String, Value>, scene_path: &Path) -> Result<Shape, SceneError> {
    let file = r
        .field_any(n, m, &["objFile", "objfile"])?
        .ok_or_else(|| r.error(&n.path, "missing required key `objFile`"))?;
    let scale = match r.field(n, m, "scale") {
        Some(s) => {
            let x = r.number(&s)?;
            if x == 0.0 {
                return Err(r.error(&s.path, "must not be 0"));
            }
            x
        }
        None => 1.0,
    };
    let offset = match r.field(n, m, "offset") {
        Some(o) => r.vec3(&o)?,
        None => DVec3::ZERO,
    };
    let rel = r.string(&file)?;
    let (mesh, source) = load_mesh(scene_path, rel, scale, offset).map_err(|e| r.error(&file.path, e))?;
    Ok(Shape::Mesh { mesh, source })
}

type SettingsRead = (Settings, Option<CameraSpec>, Option<CameraMotion>);

fn read_settings(r: &mut Reader, n: &Node) -> Result<SettingsRead, SceneError> {
    let m = r.object(n, VKRAY_KEYS)?;
    let mut s = Settings::default();
    if let Some(v) = r.field(n, m, "width") {
        s.width = r.integer(&v, 1, MAX_SIDE)?;
    }
    if let Some(v) = r.field(n, m, "height") {
        s.height = r.integer(&v, 1, MAX_SIDE)?;
    }
    if let Some(v) = r.field(n, m, "spp") {
        s.spp = r.integer(&v, 1, MAX_SPP as u64)?;
    }
    if let Some(v) = r.field(n, m, "maxDepth") {
        s.max_depth = r.integer(&v, 1, 1000)?;
    }
    if let Some(v) = r.field(n, m, "eps") {
        s.eps = r.positive(&v)?;
    }
    if let Some(v) = r.field(n, m, "triangle") {
        s.triangle = r.choice(&v, TriangleTest::NAMES)?;
    }
    if let Some(v) = r.field(n, m, "accel") {
        s.accel = r.choice(&v, Accel::NAMES)?;
    }
    if let Some(v) = r.field(n, m, "pipeline") {
        s.pipeline = r.choice(&v, PipelineChoice::NAMES)?;
    }
    if let Some(v) = r.field(n, m, "numerics") {
        let nm = r.object(&v, &["sphere", "quadrics", "spawn"])?;
        if let Some(x) = r.field(&v, nm, "sphere") {
            s.numerics.sphere_stable = r.choice(&x, &[("stable", true), ("naive", false)])?;
        }
        if let Some(x) = r.field(&v, nm, "quadrics") {
            s.numerics.quadric_shift = r.choice(&x, &[("shifted", true), ("naive", false)])?;
        }
        if let Some(x) = r.field(&v, nm, "spawn") {
            s.numerics.spawn_offset = r.choice(&x, &[("offset", true), ("eps", false)])?;
        }
    }
    if let Some(v) = r.field(n, m, "totalInternalReflection") {
        s.tir = r.choice(&v, &[("black", TirMode::Black), ("reflect", TirMode::Reflect)])?;
    }
    if let Some(v) = r.field(n, m, "checkerSize") {
        s.checker_size = r.positive(&v)?;
    }
    if let Some(v) = r.field(n, m, "softShadows") {
        let sm = r.object(&v, &["samples", "radius", "pattern"])?;
        let mut soft = SoftShadows::DEFAULT;
        if let Some(x) = r.field(&v, sm, "samples") {
            soft.samples = r.integer(&x, 1, SoftShadows::MAX_SAMPLES as _)?;
        }
        if let Some(x) = r.field(&v, sm, "radius") {
            soft.radius = r.non_negative(&x)?;
        }
        if let Some(x) = r.field(&v, sm, "pattern") {
            soft.pattern = r.choice(&x, ShadowPattern::NAMES)?;
        }
        s.soft_shadows = Some(soft);
    }
    let mut motion = None;
    if let Some(v) = r.field(n, m, "animation") {
        let am = r.object(&v, &["k1", "k2", "frames", "fps", "camera"])?;
        let mut a = Animation { k1: 10.0, k2: 30.0, frames: 60, fps: 30.0 };
        if let Some(x) = r.field(&v, am, "k1") {
            a.k1 = r.number(&x)?;
        }
        if let Some(x) = r.field(&v, am, "k2") {
            a.k2 = r.positive(&x)?;
        }
        if let Some(x) = r.field(&v, am, "frames") {
            a.frames = r.integer(&x, 1, 1_000_000)?;
        }
        if let Some(x) = r.field(&v, am, "fps") {
            a.fps = r.positive(&x)?;
        }
        if let Some(c) = r.field(&v, am, "camera") {
            motion = Some(read_camera_motion(r, &c, a.frames)?);
        }
        s.animation = Some(a);
    }
    let camera = match r.field(n, m, "camera") {
        Some(c) => Some(read_look_at(r, &c)?),
        None => None,
    };
    Ok((s, camera, motion))
}

/// `{"orbit": {"turns": T | "degreesPerFrame": D, "axis": [x, y, z]}}` (T turns over the
/// animation's frames; axis default the camera's up) or `{"keys": [{"frame", "position",
/// "lookAt", "fovY"}, ...]}` with frames increasing.
fn read_camera_motion(r: &mut Reader, n: &Node, frames: u32) -> Result<CameraMotion, SceneError> {
    let m = r.object(n, &["orbit", "keys"])?;
    match (r.field(n, m, "orbit"), r.field(n, m, "keys")) {
        (Some(o), None) => {
            let om = r.object(&o, &["turns", "degreesPerFrame", "axis"])?;
            let degrees_per_frame = match (r.field(&o, om, "turns"), r.field(&o, om, "degreesPerFrame")) {
                (Some(t), None) => 360.0 * r.number(&t)? / frames as f64,
                (None, Some(d)) => r.number(&d)?,
                (None, None) => 360.0 / frames as f64,
                (Some(_), Some(_)) => return Err(r.error(&o.path, "give turns or degreesPerFrame, not both")),
            };
            let axis = match r.field(&o, om, "axis") {
                Some(a) => Some(r.nonzero_vec3(&a)?),
                None => None,
            };
            Ok(CameraMotion::Orbit { degrees_per_frame, axis })
        }
        (None, Some(k)) => {
            let mut keys: Vec<CameraKey> = vec![];
            for key in r.array(&k)? {
                let km = r.object(&key, &["frame", "position", "lookAt", "fovY"])?;
                let frame = r.non_negative(&r.required(&key, km, "frame")?)?;
                if let Some(prev) = keys.last() {
                    if frame <= prev.frame {
                        return Err(r.error(
                            &key.path,
                            format!("frame {frame} must come after the previous key's {}", prev.frame),
                        ));
                    }
                }
                let position = match r.field(&key, km, "position") {
                    Some(p) => Some(r.vec3(&p)?),
                    None => None,
                };
                let look_at = match r.field(&key, km, "lookAt") {
                    Some(p) => Some(r.vec3(&p)?),
                    None => None,
                };
                let fov_y_deg = match r.field(&key, km, "fovY") {
                    Some(f) => {
                        let v = r.number(&f)?;
                        if !(v > 0.0 && v < 180.0) {
                            return Err(r.error(&f.path, format!("must be in (0, 180) degrees, got {v}")));
                        }
                        Some(v)
                    }
                    None => None,
                };
                keys.push(CameraKey { frame, position, look_at, fov_y_deg });
            }
            if keys.is_empty() {
                return Err(r.error(&k.path, "needs at least one key"));
            }
            Ok(CameraMotion::Keys(keys))
        }
        (Some(_), Some(_)) => Err(r.error(&n.path, "give orbit or keys, not both")),
        (None, None) => Err(r.error(&n.path, "expected orbit or keys")),
    }
}

fn read_look_at(r: &mut Reader, n: &Node) -> Result<CameraSpec, SceneError> {
    let m = r.object(n, &["position", "lookAt", "up", "fovY"])?;
    let position = match r.field(n, m, "position") {
        Some(v) => r.vec3(&v)?,
        None => super::camera::DEFAULT_EYE,
    };
    let look_at = match r.field(n, m, "lookAt") {
        Some(v) => r.vec3(&v)?,
        None => DVec3::ZERO,
    };
    let up = match r.field(n, m, "up") {
        Some(v) => r.nonzero_vec3(&v)?,
        None => DVec3::Y,
    };
    let fov_y_deg = match r.field(n, m, "fovY") {
        Some(v) => {
            let f = r.number(&v)?;
            if !(f > 0.0 && f < 180.0) {
                return Err(r.error(&v.path, format!("must be in (0, 180) degrees, got {f}")));
            }
            f
        }
        None => 77.3196,
    };
    let forward = look_at - position;
    if forward.length_squared() == 0.0 {
        return Err(r.error(&n.path, "position and lookAt coincide"));
    }
    if up.cross(forward).length_squared() <= 1e-24 * up.length_squared() * forward.length_squared() {
        return Err(r.error(&n.path, "up is parallel to the viewing direction"));
    }
    Ok(CameraSpec::LookAt { position, look_at, up, fov_y_deg })
}
