//! The GLSL and its Rust twin are kept in step mechanically (issue 11): every function of
//! `glsl/*.glsl` has a function of the same name in its twin file, in the same order, and each
//! file's header names its real twin. The few functions that exist on one side by nature are
//! listed below, each with the reason.

use std::path::Path;

/// GLSL functions whose twin lives elsewhere than the file's twin, or nowhere: (glsl file,
/// function, Rust file or "" for none, why).
const ELSEWHERE: &[(&str, &str, &str, &str)] = &[
    ("types.glsl", "select_max", "src/real.rs", "the vector helpers are the Real/Vector traits' companions"),
    ("types.glsl", "select_min", "src/real.rs", "as select_max"),
    ("types.glsl", "max_abs3", "src/real.rs", "as select_max"),
    ("types.glsl", "unit", "src/real.rs", "Vector::unit, GLSL's normalize written out"),
    ("loop_cap.glsl", "loop_step", "", "kernel-only: lavapipe's loop limit has no CPU counterpart"),
    (
        "ray_query.glsl",
        "find_hit_rq",
        "",
        "kernel-only: the device's traversal; its twin is find_hit's answer (tests/accel.rs: bit for bit in the exact mode)",
    ),
    ("ray_query.glsl", "intersect_scene_rq", "", "as find_hit_rq (intersect_scene's answer)"),
    (
        "ray_query.glsl",
        "device_triangle_hit",
        "",
        "the device's triangle test, checked against hit_triangle by tests/accel.rs within the parity bar",
    ),
];

/// Functions of a twin file with no GLSL function of that name, by nature: (Rust file, function,
/// why). Test modules (after `#[cfg(test)]`) are not read.
const RUST_ONLY: &[(&str, &str, &str)] = &[
    (
        "src/reference/scene_hit.rs",
        "traverse_wide",
        "the CPU backend's traversal of its four-wide tree; its hit is traverse_bvh's (tests/cpu_traversal.rs)",
    ),
    (
        "src/reference/scene_hit.rs",
        "hit_block",
        "a leaf block of the CPU backend's wide tree, for traverse_wide and the packets (src/reference/packet.rs)",
    ),
    (
        "src/reference/scene_hit.rs",
        "hit_unbounded",
        "find_hit's loop over the planes, which the GLSL writes inline; the packets run it lane by lane",
    ),
    (
        "src/reference/scene_hit.rs",
        "prefetch",
        "hit_block's cache hint for the CPU: the closest hit's triangle fetched while the traversal goes on",
    ),
    ("src/reference/types.rs", "none", "Primary::none, what GLSL writes as Primary(NO_OBJECT, INF, vec3r(0.0))"),
    (
        "src/reference/trace.rs",
        "path_takes_hit",
        "path_step after its find_hit, for the CPU backend's packets, which find eight paths' hits at once; path_step calls it",
    ),
    (
        "src/reference/trace.rs",
        "trace_ray",
        "one path's turns of path_step; the kernel interleaves them with its lane's next paths in glsl/render.comp's main",
    ),
];

fn project() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Names of the functions defined at the top level of a GLSL file, in order.
fn glsl_functions(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| {
            !l.starts_with(' ') && !l.starts_with("//") && !l.starts_with('#') && l.contains('(') && !l.contains(';')
        })
        .filter_map(|l| {
            let head = l.split('(').next()?;
            let mut words = head.split_whitespace();
            let (ty, name) = (words.next()?, words.next()?);
            (words.next().is_none() && !["layout", "struct", "if", "return"].contains(&ty)).then(|| name.to_string())
        })
        .collect()
}

/// Names of the functions of a Rust file (free and in impls), in order.
fn rust_functions(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| {
            let l = l.trim_start();
            let l = l.strip_prefix("pub ").unwrap_or(l);
            let l = l.strip_prefix("pub(crate) ").unwrap_or(l);
            let rest = l.strip_prefix("fn ")?;
            Some(rest.split(|c: char| !(c.is_alphanumeric() || c == '_')).next()?.to_string())
        })
        .collect()
}

/// The part of a Rust file before its test module.
fn before_tests(text: &str) -> &str {
    text.split("#[cfg(test)]").next().unwrap_or(text)
}

/// GLSL structs (one per `struct Name { ... };`, on one line or several): name and member names.
fn glsl_structs(text: &str) -> Vec<(String, Vec<String>)> {
    let mut out = vec![];
    let mut rest = text;
    while let Some(at) = rest.find("\nstruct ").or_else(|| rest.strip_prefix("struct ").map(|_| 0)) {
        let body = &rest[at..];
        let body = body.trim_start_matches('\n');
        let name = body["struct ".len()..].split(|c: char| !(c.is_alphanumeric() || c == '_')).next().unwrap();
        let (open, close) = (body.find('{').unwrap(), body.find("};").unwrap());
        let members = body[open + 1..close]
            .split(';')
            .map(|m| m.lines().map(|l| l.split("//").next().unwrap()).collect::<Vec<_>>().join(" "))
            .filter_map(|m| m.split_whitespace().last().map(|w| w.split('[').next().unwrap().to_string()))
            .collect();
        out.push((name.to_string(), members));
        rest = &body[close..];
    }
    out
}

/// The fields of Rust struct `name` in `text`, if it is defined there.
fn rust_struct(text: &str, name: &str) -> Option<Vec<String>> {
    let at = text.find(&format!("pub struct {name}<")).or_else(|| text.find(&format!("pub struct {name} {{")))?;
    let body = &text[at..];
    let (open, close) = (body.find('{')?, body.find("\n}")?);
    Some(
        body[open + 1..close]
            .lines()
            .map(str::trim)
            .filter(|l| l.starts_with("pub "))
            .map(|l| l["pub ".len()..].split(':').next().unwrap().to_string())
            .collect(),
    )
}

/// The files of `root` and of its `shapes/` folder (each kind's) ending in `.ext`, by their
/// path under `root` (`shapes/NAME.glsl`), sorted; the twin of glsl/X.glsl is src/reference/X.rs.
fn files_of(root: &str, ext: &str) -> Vec<(String, std::path::PathBuf)> {
    let mut files = vec![];
    for dir in ["", "shapes"] {
        for e in std::fs::read_dir(project().join(root).join(dir)).unwrap() {
            let path = e.unwrap().path();
            if path.extension().is_some_and(|x| x == ext) {
                let name = path.file_name().unwrap().to_string_lossy().to_string();
                files.push((if dir.is_empty() { name } else { format!("{dir}/{name}") }, path));
            }
        }
    }
    files.sort();
    files
}

fn glsl_files() -> Vec<(String, std::path::PathBuf)> {
    files_of("glsl", "glsl")
}

fn reference_files() -> Vec<(String, std::path::PathBuf)> {
    files_of("src/reference", "rs")
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(project().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn every_glsl_function_has_its_twin_in_order() {
    let mut problems = vec![];
    let mut checked = 0;
    for (file, path) in glsl_files() {
        let twin = format!("src/reference/{}", file.replace(".glsl", ".rs"));
        let functions = glsl_functions(&std::fs::read_to_string(&path).unwrap());
        let twin_functions = if project().join(&twin).exists() { rust_functions(&read(&twin)) } else { vec![] };
        let mut positions = vec![];
        for f in &functions {
            checked += 1;
            if let Some((_, _, elsewhere, _)) = ELSEWHERE.iter().find(|(g, n, _, _)| *g == file && n == f) {
                if !elsewhere.is_empty() && !rust_functions(&read(elsewhere)).contains(f) {
                    problems.push(format!("{file}: {f} is listed as mirrored in {elsewhere}, which has no fn {f}"));
                }
                continue;
            }
            match twin_functions.iter().position(|r| r == f) {
                Some(i) => positions.push((i, f.clone())),
                None => problems.push(format!("{file}: {f} has no twin in {twin}")),
            }
        }
        for w in positions.windows(2) {
            if w[1].0 < w[0].0 {
                problems.push(format!("{file}: {} comes after {} in GLSL but before it in {twin}", w[1].1, w[0].1));
            }
        }
        // The headers name each other (types.glsl's twin is src/real.rs), except in a kernel-only
        // file (every function listed in ELSEWHERE with no twin).
        let glsl_head: String = std::fs::read_to_string(&path).unwrap().lines().take(6).collect::<Vec<_>>().join("\n");
        let kernel_only = functions
            .iter()
            .all(|f| ELSEWHERE.iter().any(|(g, n, elsewhere, _)| *g == file && n == f && elsewhere.is_empty()));
        if !functions.is_empty() && !kernel_only {
            let named = if file == "types.glsl" { "src/real.rs".to_string() } else { twin.clone() };
            if !glsl_head.contains(&named) {
                problems.push(format!("{file}: its header does not name its twin {named}"));
            }
            if project().join(&twin).exists() {
                let rust_head: String = read(&twin).lines().take(4).collect::<Vec<_>>().join("\n");
                if !rust_head.contains(&format!("glsl/{file}")) {
                    problems.push(format!("{twin}: its header does not name glsl/{file}"));
                }
            }
        }
    }
    assert!(checked > 60, "too few GLSL functions found ({checked}): is the parser still right?");
    assert!(problems.is_empty(), "{} mirror problems:\n{}", problems.len(), problems.join("\n"));
}

#[test]
fn every_reference_function_has_a_glsl_twin() {
    let mut problems = vec![];
    for (file, _) in reference_files() {
        let glsl = project().join("glsl").join(file.replace(".rs", ".glsl"));
        if !glsl.exists() {
            continue;
        }
        let rel = format!("src/reference/{file}");
        let text = std::fs::read_to_string(&glsl).unwrap();
        let mut glsl_fns = glsl_functions(&text);
        // The dispatch over kinds is generated from the kind table on both sides.
        if text.contains("#include \"shape_dispatch.glsl\"") {
            glsl_fns.extend(glsl_functions(&vkray::layout::shapes_glsl(true)));
        }
        for f in rust_functions(before_tests(&read(&rel))) {
            let allowed = RUST_ONLY.iter().any(|(r, n, _)| *r == rel && *n == f);
            if !glsl_fns.contains(&f) && !allowed {
                problems.push(format!("{rel}: fn {f} has no twin in glsl/{}", file.replace(".rs", ".glsl")));
            }
        }
    }
    assert!(problems.is_empty(), "{} Rust-only functions:\n{}", problems.len(), problems.join("\n"));
}

/// Every record the kernel passes between functions has a Rust twin of the same name with the
/// same members in the same order, so a field added on one side is missed on the other by no one.
#[test]
fn every_glsl_struct_has_its_twin() {
    let sources: Vec<String> =
        reference_files().into_iter().map(|(_, path)| std::fs::read_to_string(path).unwrap()).collect();
    let mut problems = vec![];
    let mut checked = 0;
    for (_, path) in glsl_files() {
        for (name, members) in glsl_structs(&std::fs::read_to_string(&path).unwrap()) {
            checked += 1;
            match sources.iter().find_map(|s| rust_struct(s, &name)) {
                None => problems.push(format!("{}: struct {name} has no Rust twin", path.display())),
                Some(fields) if fields != members => {
                    problems.push(format!("struct {name}: GLSL members {members:?}, Rust fields {fields:?}"))
                }
                Some(_) => {}
            }
        }
    }
    assert!(checked >= 9, "too few GLSL structs found ({checked}): is the parser still right?");
    assert!(problems.is_empty(), "{} struct problems:\n{}", problems.len(), problems.join("\n"));
}

/// Intersectors return one SurfaceHit on both sides: `out SurfaceHit hit` in GLSL, the twin's
/// `Option<SurfaceHit<R>>`.
#[test]
fn intersectors_return_a_surface_hit() {
    let mut problems = vec![];
    let mut count = 0;
    for (file, path) in glsl_files().into_iter().filter(|(f, _)| f == "shapes.glsl" || f.starts_with("shapes/")) {
        let glsl = std::fs::read_to_string(path).unwrap();
        let twin = format!("src/reference/{}", file.replace(".glsl", ".rs"));
        let rust = read(&twin);
        for f in glsl_functions(&glsl).into_iter().filter(|f| f.starts_with("intersect_")) {
            count += 1;
            let sig = &glsl[glsl.find(&format!("bool {f}(")).unwrap()..];
            let sig = &sig[..sig.find('{').unwrap()];
            if !sig.trim_end().ends_with("out SurfaceHit hit)") {
                problems.push(format!("glsl/{file} {f}: not `bool {f}(..., out SurfaceHit hit)`"));
            }
            let r = &rust[rust.find(&format!("pub fn {f}<")).unwrap()..];
            let r = &r[..r.find('{').unwrap()];
            if !r.contains("-> Option<SurfaceHit<R>>") {
                problems.push(format!("{twin} {f}: does not return Option<SurfaceHit<R>>"));
            }
        }
    }
    assert!(count >= 12, "too few intersectors found ({count})");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
