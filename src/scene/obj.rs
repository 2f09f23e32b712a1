//! OBJ meshes (parsed by obj_parse), with the assignment's path rule: a path is written relative
//! to the assignment's web root, so it is tried against the scene's folder and then each ancestor.

use glam::DVec3;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

pub fn resolve(scene_path: &Path, rel: &str) -> Result<PathBuf, String> {
    let rel_path = Path::new(rel);
    if rel_path.is_absolute() {
        return if rel_path.is_file() { Ok(rel_path.to_path_buf()) } else { Err(format!("{rel:?} does not exist")) };
    }
    let start = scene_path.parent().unwrap_or(Path::new("."));
    let start = if start.as_os_str().is_empty() { Path::new(".") } else { start };
    let mut tried = vec![];
    for dir in start.ancestors() {
        let candidate = dir.join(rel_path);
        if candidate.is_file() {
            return Ok(candidate);
        }
        tried.push(dir.display().to_string());
        if dir.as_os_str().is_empty() || dir == Path::new(".") {
            break;
        }
    }
    // `ancestors` of a relative path stops at "": also try from the absolute folder.
    if let Ok(abs) = start.canonicalize() {
        for dir in abs.ancestors() {
            let candidate = dir.join(rel_path);
            if candidate.is_file() {
                return Ok(candidate);
            }
        }
    }
    Err(format!(
        "OBJ file {rel:?} not found relative to {} or any folder above it",
        tried.first().map(String::as_str).unwrap_or(".")
    ))
}

/// Loads every triangle of every model in the file (polygons as fans 0, i, i+1), as v·scale + offset.
/// Errors name the file, the line and the model.
pub fn load_mesh(
    scene_path: &Path,
    rel: &str,
    scale: f64,
    offset: DVec3,
) -> Result<(super::TriangleMesh, PathBuf), String> {
    let path = resolve(scene_path, rel)?;
    let text = std::fs::read(&path).map_err(|e| format!("cannot read OBJ file {}: {e}", path.display()))?;
    let mesh = super::obj_parse::parse(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    drop(text);
    if mesh.triangles.is_empty() {
        return Err(format!("OBJ file {} has no faces", path.display()));
    }
    let n = mesh.vertices.len();
    // Found by fuzzing: `v nan 0 0` and `v 1e39 0 0` parse, and the second is infinite in the
    // f32 kernel. The bound is the scene file's (scene/json.rs MAX_MAGNITUDE).
    let most = super::json::MAX_MAGNITUDE;
    let placed: Vec<DVec3> = mesh.vertices.par_iter().map(|&p| DVec3::from(p) * scale + offset).collect();
    let fits = |v: &DVec3| v.is_finite() && v.abs().max_element() <= most;
    let usable = |i: u32| placed.get(i as usize).is_some_and(fits);
    if mesh.triangles.par_iter().all(|f| f.iter().all(|&i| usable(i))) {
        return Ok((super::TriangleMesh { vertices: placed, faces: mesh.triangles }, path));
    }
    // The first face (in the file) that names a missing or unusable vertex, and why.
    let (t, &i) = mesh
        .triangles
        .iter()
        .enumerate()
        .find_map(|(t, f)| f.iter().find(|&&i| !usable(i)).map(|i| (t, i)))
        .expect("a face failed the check above");
    let line = mesh.lines[t];
    let at = format!("{}: line {line} (model {:?})", path.display(), mesh.model_at(line));
    Err(match mesh.vertices.get(i as usize) {
        None => format!("{at}: the face names vertex {} but the file has {n} vertices", i as u64 + 1),
        Some(p) => format!(
            "{at}: vertex {}, {p:?}: after scale and offset its coordinates must be finite and at most {most:e} in magnitude",
            i as u64 + 1
        ),
    })
}
