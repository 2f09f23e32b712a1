//! OBJ meshes through `tobj`, with the assignment's path rule: a path is written relative to the
//! assignment's web root, so it is tried against the scene's folder and then each ancestor.

use glam::DVec3;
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
pub fn load_mesh(
    scene_path: &Path,
    rel: &str,
    scale: f64,
    offset: DVec3,
) -> Result<(Vec<[DVec3; 3]>, PathBuf), String> {
    let path = resolve(scene_path, rel)?;
    let options = tobj::LoadOptions { triangulate: true, single_index: false, ignore_points: true, ignore_lines: true };
    let (models, _materials) =
        tobj::load_obj(&path, &options).map_err(|e| format!("cannot read OBJ file {}: {e}", path.display()))?;
    let mut triangles = vec![];
    for model in &models {
        let mesh = &model.mesh;
        let vertex = |i: u32| -> Result<DVec3, String> {
            let at = i as usize * 3;
            let p =
                mesh.positions.get(at..at + 3).ok_or_else(|| format!("{}: face index out of range", path.display()))?;
            let v = DVec3::new(p[0], p[1], p[2]) * scale + offset;
            // Found by fuzzing: `v nan 0 0` and `v 1e39 0 0` parse, and the second is infinite
            // in the f32 kernel. The bound is the scene file's (scene/json.rs MAX_MAGNITUDE).
            let most = super::json::MAX_MAGNITUDE;
            if !v.is_finite() || v.abs().max_element() > most {
                return Err(format!(
                    "{}: vertex {} of model {:?}, {:?}: after scale and offset its coordinates must be finite and at most {most:e} in magnitude",
                    path.display(),
                    i + 1,
                    model.name,
                    [p[0], p[1], p[2]]
                ));
            }
            Ok(v)
        };
        for face in mesh.indices.chunks_exact(3) {
            triangles.push([vertex(face[0])?, vertex(face[1])?, vertex(face[2])?]);
        }
    }
    if triangles.is_empty() {
        return Err(format!("OBJ file {} has no faces", path.display()));
    }
    Ok((triangles, path))
}
