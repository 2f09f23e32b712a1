//! The kind table (src/shape_table.rs) is the one place a kind is declared: the host's
//! dispatches are generated from it and checked by the compiler, and so is the kernel's
//! (src/layout.rs `shapes_glsl`, included by build.rs). What no compiler checks is a kind's own
//! GLSL file: glsl/shapes/NAME.glsl must define the `hit` and `magnitude` overloads the generated
//! dispatch calls for its record, and an intersector; the generated GLSL must give every kind its
//! buffer, its HAS_* constant, its case in each dispatch and its linear loop. A kind left out is
//! named here with the file and the place, not found as a missing shape in an image.
//! docs/architecture.md has the checklist.

use std::path::Path;
use vkray::layout::shapes_glsl;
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

/// Each problem as "file: what is missing for the kind"; `files` reads a kind's own GLSL file and
/// `generated` is the kind table's GLSL (buffers, then dispatch).
fn missing_places(kind: ShapeKind, files: &dyn Fn(&str) -> String, generated: &[String; 2]) -> Vec<String> {
    let (n, ty, list) = (kind.name(), kind.glsl_struct(), kind.list());
    let (up, lists) = (n.to_uppercase(), list.to_uppercase());
    let mut problems = vec![];
    let mut want = |file: &str, ok: bool, what: String| {
        if !ok {
            problems.push(format!("{file}: {what} (ShapeKind::{kind:?})"));
        }
    };
    let own = format!("glsl/shapes/{n}.glsl");
    let text = files(&own);
    want(
        &own,
        text.contains(&format!("\nbool hit({ty} ")) && text.contains("Ray ray, real t_min, out SurfaceHit h) {"),
        format!("no `bool hit({ty} p, Ray ray, real t_min, out SurfaceHit h)`"),
    );
    want(&own, text.contains(&format!("\nvec3r magnitude({ty} ")), format!("no `vec3r magnitude({ty} p, vec3r m)`"));
    want(&own, text.contains(&format!("\nbool intersect_{n}")), format!("no intersector `bool intersect_{n}...`"));
    if text.contains(&format!("\nbool hit({ty} ")) {
        want(&own, glsl_body(&text, "hit").contains(&format!("intersect_{n}")), format!("hit calls no intersect_{n}*"));
    }
    let [buffers, dispatch] = generated;
    let g = "the generated shapes GLSL";
    want(
        g,
        buffers.contains(&format!("binding = BINDING_{lists}) readonly buffer {ty}Buffer {{ {ty} {list}[]; }};")),
        format!("no storage buffer `{list}[]` at BINDING_{lists}"),
    );
    want(
        g,
        buffers.contains(&format!("(constant_id = SPEC_ID_HAS_{lists}) const bool HAS_{lists} = true;")),
        format!("no specialisation constant HAS_{lists}"),
    );
    want(g, dispatch.contains(&format!("#include \"shapes/{n}.glsl\"")), format!("no #include of {own}"));
    want(
        g,
        glsl_body(dispatch, &format!("hit_{n}")).contains(&format!("SHAPE_{up});")),
        format!("hit_{n} does not record its hits as SHAPE_{up}"),
    );
    want(
        g,
        glsl_body(dispatch, "hit_kind").contains(&format!("(kind == SHAPE_{up}) hit_{n}(ray, t_min, i, best);")),
        format!("hit_kind has no case `kind == SHAPE_{up}` calling hit_{n}"),
    );
    want(
        g,
        glsl_body(dispatch, "hit_magnitude")
            .contains(&format!("SHAPE_{up}) return magnitude({list}[h.primitive], m);")),
        format!("hit_magnitude has no case for SHAPE_{up}"),
    );
    let (inside, outside) = if kind.bounded() { ("bounded", "unbounded") } else { ("unbounded", "bounded") };
    let loop_head = format!("if (HAS_{lists}) {{");
    let block = glsl_body(dispatch, &format!("hit_linear_{inside}")).split(&loop_head).nth(1);
    match block.map(|b| b.split("\n    }").next().unwrap()) {
        None => want(g, false, format!("hit_linear_{inside} has no loop `{loop_head} ... }}`")),
        Some(b) => {
            want(
                g,
                b.contains(&format!("i < globals.counts[SHAPE_{up}];"))
                    && b.contains(&format!("hit_{n}(ray, t_min, i, best);")),
                format!("the HAS_{lists} loop does not call hit_{n} up to globals.counts[SHAPE_{up}]"),
            );
            want(
                g,
                b.contains(&format!("loop_step({}u)", kind.loop_cost())),
                format!("the HAS_{lists} loop counts no loop_step({}u) (lavapipe's loop cap)", kind.loop_cost()),
            );
        }
    }
    want(
        g,
        !glsl_body(dispatch, &format!("hit_linear_{outside}")).contains(&loop_head),
        format!("hit_linear_{outside} loops over it too"),
    );
    problems
}

#[test]
fn every_kind_is_in_every_dispatch() {
    let generated = [shapes_glsl(false), shapes_glsl(true)];
    let problems: Vec<String> = ShapeKind::ALL.into_iter().flat_map(|k| missing_places(k, &read, &generated)).collect();
    assert!(problems.is_empty(), "{} places lack a shape kind:\n{}", problems.len(), problems.join("\n"));
    // And no stale case: the kernel dispatches on exactly the table's kinds, and every kind's
    // file is a kind's.
    let cases = glsl_body(&generated[1], "hit_kind").matches("kind == SHAPE_").count();
    assert_eq!(cases, ShapeKind::ALL.len(), "hit_kind's cases and ShapeKind::ALL differ");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    for folder in ["glsl/shapes", "src/shapes", "src/reference/shapes"] {
        let mut names: Vec<String> = std::fs::read_dir(dir.join(folder))
            .unwrap()
            .map(|e| e.unwrap().path().file_stem().unwrap().to_string_lossy().to_string())
            .collect();
        names.sort();
        let mut kinds: Vec<String> = ShapeKind::ALL.iter().map(|k| k.name().to_string()).collect();
        kinds.sort();
        assert_eq!(names, kinds, "{folder} holds one file per kind of the table, named after it");
    }
}

/// The check above can fail: each place, cut from a copy of a kind's file or of the generated
/// GLSL, is named.
#[test]
fn a_kind_left_out_is_named_with_its_place() {
    let generated = [shapes_glsl(false), shapes_glsl(true)];
    let cuts: &[(&str, &str, &str)] = &[
        ("glsl/shapes/cone.glsl", "\nvec3r magnitude(Cone ", "no `vec3r magnitude(Cone"),
        ("glsl/shapes/cone.glsl", "\nbool hit(Cone ", "no `bool hit(Cone"),
        ("generated", "    else if (kind == SHAPE_CONE) hit_cone(ray, t_min, i, best);\n", "hit_kind has no case"),
        ("generated", "    if (HAS_CONES) {", "hit_linear_bounded has no loop"),
        ("generated", "SPEC_ID_HAS_CONES", "no specialisation constant HAS_CONES"),
    ];
    for (file, cut, named) in cuts {
        let files = |rel: &str| {
            let text = read(rel);
            assert!(rel != *file || text.contains(cut), "{file} no longer holds {cut:?}: update this test");
            if rel == *file {
                text.replacen(cut, "\n", 1)
            } else {
                text
            }
        };
        let cut_generated = generated.clone().map(|g| if *file == "generated" { g.replacen(cut, "", 1) } else { g });
        if *file == "generated" {
            assert_ne!(cut_generated, generated, "the generated GLSL no longer holds {cut:?}: update this test");
        }
        let problems = missing_places(ShapeKind::Cone, &files, &cut_generated);
        let at = if *file == "generated" { "the generated shapes GLSL" } else { file };
        assert!(
            problems.iter().any(|p| p.starts_with(&format!("{at}: {named}")) && p.ends_with("(ShapeKind::Cone)")),
            "cutting {cut:?} from {file} was not named; got {problems:?}"
        );
    }
}
