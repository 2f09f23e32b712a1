//! Every kind in `vkray::shape_kind::ShapeKind::ALL` is present in every per-kind place the
//! compiler cannot check (the GLSL, and host code keyed by name rather than by a `match`), so a
//! new kind left out of a dispatch fails here with the file and the place, not as a missing
//! shape in an image. The Rust dispatches (`hit_kind`, `hit_magnitude`, `SceneData::shapes`,
//! `ShapeKind::code` and `binding`, the upload's `shape_bytes`, flattening) are exhaustive
//! `match`es, and a kind's list in `SceneData::shapes` needs its shape to implement
//! `FlatShape` (bounds and checks, which the BVH build and the invariants loop over): the
//! compiler checks those. A kind's binding number and HAS_* specialisation id are derived from its
//! SHAPE_* code (src/layout.rs), and the upload sets each HAS_* from `ShapeKind::ALL`.
//! docs/architecture.md lists the whole checklist.

use std::path::Path;
use vkray::shape_kind::ShapeKind;

fn read(rel: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// The body of the top-level GLSL function `name` (from its signature to the closing brace at
/// column 0).
fn glsl_body<'a>(text: &'a str, name: &str) -> &'a str {
    let start = text
        .lines()
        .scan(0, |at, l| {
            let here = *at;
            *at += l.len() + 1;
            Some((here, l))
        })
        .find(|(_, l)| !l.starts_with(' ') && l.contains(&format!(" {name}(")) && !l.contains(';'))
        .map(|(at, _)| at)
        .unwrap_or_else(|| panic!("no GLSL function {name}"));
    let rest = &text[start..];
    &rest[..rest.find("\n}").map_or(rest.len(), |e| e + 2)]
}

/// Each problem as "file: what is missing for the kind".
fn missing_places(kind: ShapeKind, files: &dyn Fn(&str) -> String) -> Vec<String> {
    let n = kind.name();
    let up = n.to_uppercase();
    let mut problems = vec![];
    let mut want = |file: &str, ok: bool, what: String| {
        if !ok {
            problems.push(format!("{file}: {what} (ShapeKind::{kind:?})"));
        }
    };
    let scene_hit = files("glsl/scene_hit.glsl");
    let f = "glsl/scene_hit.glsl";
    want(
        f,
        scene_hit.contains(&format!("\nvoid hit_{n}(Ray ray, real t_min, uint i, inout Hit best) {{")),
        format!("no `void hit_{n}(Ray ray, real t_min, uint i, inout Hit best)`"),
    );
    if scene_hit.contains(&format!("void hit_{n}(")) {
        let body = glsl_body(&scene_hit, &format!("hit_{n}"));
        want(f, body.contains(&format!("intersect_{n}")), format!("hit_{n} calls no intersect_{n}*"));
        want(f, body.contains(&format!("SHAPE_{up})")), format!("hit_{n} does not record its hits as SHAPE_{up}"));
    }
    let dispatch = glsl_body(&scene_hit, "hit_kind");
    want(
        f,
        dispatch.contains(&format!("(kind == SHAPE_{up}) hit_{n}(ray, t_min, i, best);")),
        format!("hit_kind has no case `kind == SHAPE_{up}` calling hit_{n}"),
    );
    let magnitude = glsl_body(&scene_hit, "hit_magnitude");
    want(f, magnitude.contains(&format!("SHAPE_{up}")), format!("hit_magnitude has no case for SHAPE_{up}"));
    let find = glsl_body(&scene_hit, "find_hit");
    let block = find.split(&format!("if (HAS_{up}S) {{")).nth(1).map(|b| b.split("\n    }").next().unwrap());
    match block {
        None => want(f, false, format!("find_hit has no linear loop `if (HAS_{up}S) {{ ... }}`")),
        Some(b) => {
            want(
                f,
                b.contains(&format!("i < globals.counts[SHAPE_{up}];")),
                format!("find_hit's HAS_{up}S loop does not run to globals.counts[SHAPE_{up}]"),
            );
            want(
                f,
                b.contains(&format!("hit_{n}(ray, t_min, i, best);")),
                format!("find_hit's HAS_{up}S loop does not call hit_{n}"),
            );
            want(
                f,
                b.contains("loop_step("),
                format!("find_hit's HAS_{up}S loop counts no loop_step (lavapipe's loop cap)"),
            );
        }
    }
    let bindings = files("glsl/bindings.glsl");
    want(
        "glsl/bindings.glsl",
        bindings
            .lines()
            .any(|l| l.contains(&format!("binding = BINDING_{up}S)")) && l.contains(&format!(" {n}s[]; }};"))),
        format!("no storage buffer `{n}s[]` at BINDING_{up}S"),
    );
    // The places found by one piece of text each: (file, text, what its absence means).
    let texts = vec![
        ("glsl/shapes.glsl", format!("\nbool intersect_{n}"), format!("no intersector `bool intersect_{n}...`")),
        (
            "glsl/bindings.glsl",
            format!("(constant_id = SPEC_ID_HAS_{up}S) const bool HAS_{up}S = true;"),
            format!("no specialisation constant HAS_{up}S"),
        ),
        ("src/layout.rs", format!("        {up}S = "), format!("no binding::{up}S")),
        (
            "src/layout.rs",
            format!("(binding::{up}S, BindingKind::Array("),
            format!("binding::{up}S is not in the scene set's binding table"),
        ),
        ("src/layout.rs", format!("        HAS_{up}S = "), format!("no spec::HAS_{up}S")),
        ("src/reference/scene_hit.rs", format!("pub fn hit_{n}<"), format!("no twin `pub fn hit_{n}`")),
    ];
    for (file, text, what) in texts {
        want(file, files(file).contains(&text), what);
    }
    problems
}

#[test]
fn every_kind_is_in_every_dispatch() {
    let problems: Vec<String> = ShapeKind::ALL.into_iter().flat_map(|k| missing_places(k, &read)).collect();
    assert!(problems.is_empty(), "{} places lack a shape kind:\n{}", problems.len(), problems.join("\n"));
    // And no stale case: the kernel dispatches on exactly the table's kinds.
    let dispatch = read("glsl/scene_hit.glsl");
    let cases = glsl_body(&dispatch, "hit_kind").matches("kind == SHAPE_").count();
    assert_eq!(cases, ShapeKind::ALL.len(), "hit_kind's cases and ShapeKind::ALL differ");
}

/// The check above can fail: each place, removed from a copy of the sources, is named.
#[test]
fn a_kind_left_out_is_named_with_its_place() {
    let cuts: &[(&str, &str, &str)] = &[
        (
            "glsl/scene_hit.glsl",
            "    else if (kind == SHAPE_CONE) hit_cone(ray, t_min, i, best);\n",
            "hit_kind has no case `kind == SHAPE_CONE`",
        ),
        ("glsl/scene_hit.glsl", "if (HAS_CONES) {", "find_hit has no linear loop `if (HAS_CONES)"),
        ("glsl/bindings.glsl", "SPEC_ID_HAS_CONES", "no specialisation constant HAS_CONES"),
    ];
    for (file, cut, named) in cuts {
        let files = |rel: &str| {
            let text = read(rel);
            assert!(rel != *file || text.contains(cut), "{file} no longer holds {cut:?}: update this test");
            if rel == *file {
                text.replacen(cut, "", 1)
            } else {
                text
            }
        };
        let problems = missing_places(ShapeKind::Cone, &files);
        assert!(
            problems.iter().any(|p| p.starts_with(&format!("{file}: {named}")) && p.ends_with("(ShapeKind::Cone)")),
            "cutting {cut:?} from {file} was not named; got {problems:?}"
        );
    }
}
