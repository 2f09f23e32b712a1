//! Wavefront OBJ text to vertices and triangles, in parallel chunks of whole lines.
//!
//! What counts for a ray tracer: `v x y z` (with an optional `w` the coordinates are divided by,
//! or `r g b` after them, ignored), `f` with three or more vertex references `v`, `v/vt`, `v//vn`
//! or `v/vt/vn` (1-based, negative counting back from the latest vertex), polygons as fans
//! (0, i, i + 1), and `o` / `g` names for messages. Everything else (normals, texture
//! coordinates, materials, smoothing groups, lines, points) is read past. `#` starts a comment
//! anywhere on a line. A face may name a vertex defined later in the file. These are tobj's rules
//! (vkray's loader before issue 20), less its quirks: an `l` line is never a face, and a trailing
//! comment is not an error.
//!
//! Why not tobj: it parses on one core, which was most of a large mesh's load phase; this reads
//! the file in chunks on every core (rayon), in two passes: count each chunk's
//! lines and vertices, then parse it knowing where its vertices start, so a negative index
//! resolves without waiting for the chunks before it (docs/scale.md has the figures).

use rayon::prelude::*;

/// A parsed file: vertices in file order, triangles as vertex indices with the line of the face
/// each came from, and the model (`o` / `g` name) in effect from each line on.
#[derive(Debug, Default)]
pub struct ObjMesh {
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
    /// 1-based line of each triangle's face.
    pub lines: Vec<u32>,
    /// (first line, name), in line order; the name before the first is DEFAULT_MODEL.
    pub models: Vec<(u32, String)>,
}

/// tobj's name for faces before any `o` or `g`.
pub const DEFAULT_MODEL: &str = "unnamed_object";

/// A problem at a line of the file.
#[derive(Debug, PartialEq)]
pub struct ParseError {
    pub line: u32,
    pub model: String,
    pub problem: String,
}

impl std::fmt::Display for ParseError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "line {} (model {:?}): {}", self.line, self.model, self.problem)
    }
}

impl ObjMesh {
    /// The model in effect at `line`.
    pub fn model_at(&self, line: u32) -> &str {
        let i = self.models.partition_point(|(first, _)| *first <= line);
        if i == 0 {
            DEFAULT_MODEL
        } else {
            &self.models[i - 1].1
        }
    }
}

/// Chunks of at least this many bytes: a small file is one chunk.
const MIN_CHUNK: usize = 1 << 20;

/// The file's text, `text`, parsed. Errors name the line and model of the first problem.
pub fn parse(text: &[u8]) -> Result<ObjMesh, ParseError> {
    let chunks = split_lines(text, (text.len() / (rayon::current_num_threads() * 4)).max(MIN_CHUNK));
    let counts: Vec<(u32, u32)> = chunks.par_iter().map(|c| count(c)).collect();
    let (mut line0, mut vertex0) = (1u64, 0u64);
    let mut starts = Vec::with_capacity(chunks.len());
    for (lines, vertices) in &counts {
        starts.push((line0, vertex0));
        line0 += *lines as u64;
        vertex0 += *vertices as u64;
    }
    if line0 > u32::MAX as u64 || vertex0 > u32::MAX as u64 {
        return Err(ParseError {
            line: 0,
            model: DEFAULT_MODEL.into(),
            problem: format!("{line0} lines and {vertex0} vertices: more than vkray reads (2^32 - 1)"),
        });
    }
    let parts: Vec<Chunk> =
        chunks.par_iter().zip(&starts).map(|(c, &(l, v))| parse_chunk(c, l as u32, v as u32)).collect();
    let mut mesh = ObjMesh::default();
    for part in &parts {
        mesh.models.extend(part.models.iter().cloned());
    }
    if let Some((line, problem)) = parts.iter().find_map(|p| p.error.clone()) {
        return Err(ParseError { line, model: mesh.model_at(line).to_string(), problem });
    }
    mesh.vertices.reserve(vertex0 as usize);
    for part in parts {
        mesh.vertices.extend(part.vertices);
        mesh.triangles.extend(part.triangles);
        mesh.lines.extend(part.lines);
    }
    Ok(mesh)
}

/// `text` cut into pieces of whole lines of about `size` bytes (each ending after a newline, the
/// last at the end of the text).
fn split_lines(text: &[u8], size: usize) -> Vec<&[u8]> {
    let size = size.max(1);
    let mut chunks = vec![];
    let mut rest = text;
    while rest.len() > size {
        match memchr::memchr(b'\n', &rest[size..]) {
            Some(i) => {
                let (head, tail) = rest.split_at(size + i + 1);
                chunks.push(head);
                rest = tail;
            }
            None => break,
        }
    }
    chunks.push(rest);
    chunks
}

/// The lines of `chunk`, without their newline, carriage return or comment.
fn lines(chunk: &[u8]) -> impl Iterator<Item = &[u8]> {
    let chunk = chunk.strip_suffix(b"\n").unwrap_or(chunk);
    chunk.split(|&b| b == b'\n').map(|l| {
        let l = match memchr::memchr(b'#', l) {
            Some(i) => &l[..i],
            None => l,
        };
        l.strip_suffix(b"\r").unwrap_or(l)
    })
}

fn words(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|b| b.is_ascii_whitespace()).filter(|w| !w.is_empty())
}

/// Lines and `v` lines in `chunk`: what `lines` and `words` would find, from the bytes that
/// decide it (a line whose first word is `v`), without splitting words.
fn count(chunk: &[u8]) -> (u32, u32) {
    let body = chunk.strip_suffix(b"\n").unwrap_or(chunk);
    let mut vertices = 0;
    let mut start = 0;
    for end in memchr::memchr_iter(b'\n', body).chain(std::iter::once(body.len())) {
        let line = &body[start..end];
        let first = line.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(line.len());
        let word = &line[first..];
        if word.first() == Some(&b'v') && word.get(1).is_none_or(|&b| b.is_ascii_whitespace() || b == b'#') {
            vertices += 1;
        }
        start = end + 1;
    }
    (memchr::memchr_iter(b'\n', body).count() as u32 + 1, vertices)
}

#[derive(Default)]
struct Chunk {
    vertices: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    lines: Vec<u32>,
    models: Vec<(u32, String)>,
    /// The chunk's first problem, if any (the chunk stops there).
    error: Option<(u32, String)>,
}

fn number(word: &[u8]) -> Option<f64> {
    std::str::from_utf8(word).ok()?.parse().ok()
}

/// A chunk whose first line is line `line0` of the file and whose first vertex is vertex `vertex0`.
fn parse_chunk(chunk: &[u8], line0: u32, vertex0: u32) -> Chunk {
    let mut out = Chunk::default();
    let mut face: Vec<u32> = vec![];
    for (i, line) in lines(chunk).enumerate() {
        let at = line0 + i as u32;
        let mut w = words(line);
        let problem = match w.next() {
            Some(b"v") => vertex(w).map(|v| out.vertices.push(v)),
            Some(b"f") => {
                let seen = vertex0 as i64 + out.vertices.len() as i64;
                face_indices(w, seen, &mut face).map(|()| {
                    for k in 1..face.len() - 1 {
                        out.triangles.push([face[0], face[k], face[k + 1]]);
                        out.lines.push(at);
                    }
                })
            }
            Some(b"o") | Some(b"g") => {
                let name = String::from_utf8_lossy(line).trim()[1..].trim().to_string();
                out.models.push((at, if name.is_empty() { DEFAULT_MODEL.into() } else { name }));
                Ok(())
            }
            _ => Ok(()),
        };
        if let Err(problem) = problem {
            out.error = Some((at, problem));
            break;
        }
    }
    out
}

/// A `v` line's coordinates (after `v`): x y z, optionally w (dividing them) or r g b.
fn vertex<'a>(mut w: impl Iterator<Item = &'a [u8]>) -> Result<[f64; 3], String> {
    let mut xyz = [0.0; 3];
    for (k, c) in xyz.iter_mut().enumerate() {
        let word = w.next().ok_or_else(|| format!("a vertex needs x, y and z; coordinate {} is missing", k + 1))?;
        *c = number(word).ok_or_else(|| format!("vertex coordinate {:?} is not a number", lossy(word)))?;
    }
    let rest: Vec<&[u8]> = w.collect();
    match rest.len() {
        0 => {}
        1 => {
            let weight =
                number(rest[0]).ok_or_else(|| format!("vertex weight {:?} is not a number", lossy(rest[0])))?;
            if weight == 0.0 {
                return Err("vertex weight w is 0 (the coordinates are divided by it)".into());
            }
            for c in &mut xyz {
                *c /= weight;
            }
        }
        3 => {
            if let Some(bad) = rest.iter().find(|c| number(c).is_none()) {
                return Err(format!("vertex colour {:?} is not a number", lossy(bad)));
            }
        }
        n => {
            return Err(format!("a vertex has x y z and then w, or r g b, or nothing; this one has {} more values", n))
        }
    }
    Ok(xyz)
}

/// An `f` line's vertex indices (after `f`) into `face`, 0-based; `seen` vertices precede the line.
fn face_indices<'a>(w: impl Iterator<Item = &'a [u8]>, seen: i64, face: &mut Vec<u32>) -> Result<(), String> {
    face.clear();
    for word in w {
        let mut parts = word.split(|&b| b == b'/');
        let v = parts.next().unwrap_or_default();
        let index = std::str::from_utf8(v)
            .ok()
            .and_then(|s| s.parse::<i64>().ok())
            .ok_or_else(|| format!("face vertex {:?} does not start with a vertex index", lossy(word)))?;
        for (k, p) in parts.enumerate() {
            let ok = k < 2 && (p.is_empty() || std::str::from_utf8(p).is_ok_and(|s| s.parse::<i64>().is_ok()));
            if !ok {
                return Err(format!("face vertex {:?} is not v, v/vt, v//vn or v/vt/vn", lossy(word)));
            }
        }
        let at = match index {
            0 => return Err("face vertex index 0: OBJ indices start at 1 (or count back from -1)".into()),
            i if i > 0 => i - 1,
            i => seen + i,
        };
        if at < 0 {
            return Err(format!("face vertex index {index} counts back past the first vertex ({seen} so far)"));
        }
        face.push(u32::try_from(at).map_err(|_| format!("face vertex index {index} is too large"))?);
    }
    if face.len() < 3 {
        return Err(format!("a face needs at least 3 vertices, this one has {}", face.len()));
    }
    Ok(())
}

fn lossy(word: &[u8]) -> String {
    String::from_utf8_lossy(word).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygons_are_fans_and_negative_indices_count_back() {
        let m = parse(b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf -4 -3/1 -2//7\n").unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 1, 2]]);
        assert_eq!(m.lines, vec![5, 5, 6]);
    }

    #[test]
    fn weights_divide_colours_do_not_and_comments_and_crlf_are_read_past() {
        let m =
            parse(b"# a comment\r\nv 2 4 6 2 # trailing\r\nv 1 2 3 0.5 0.5 0.5\r\nvn 0 0 1\r\nv 0 0 1\r\nf 1 2 3\r\n")
                .unwrap();
        assert_eq!(m.vertices, vec![[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [0.0, 0.0, 1.0]]);
        assert_eq!(m.triangles, vec![[0, 1, 2]]);
    }

    /// A face may name a vertex defined later; the file's index bound is the loader's to check.
    #[test]
    fn forward_references_parse() {
        let m = parse(b"f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn problems_name_their_line_and_model() {
        let e = parse(b"v 0 0 0\no wing\nv 1 x 0\n").unwrap_err();
        assert_eq!((e.line, e.model.as_str()), (3, "wing"), "{e}");
        assert!(e.problem.contains("\"x\" is not a number"), "{e}");
        let e = parse(b"v 0 0 0\nv 1 0 0\nf 1 2\n").unwrap_err();
        assert_eq!((e.line, e.model.as_str()), (3, DEFAULT_MODEL), "{e}");
        assert!(parse(b"v 0 0 0\nf 0 1 1\n").unwrap_err().problem.contains("index 0"));
        assert!(parse(b"v 0 0 0\nf -2 1 1\n").unwrap_err().problem.contains("counts back past"));
        assert!(parse(b"v 0 0 0 0\n").unwrap_err().problem.contains("weight w is 0"));
        assert!(parse(b"v 0 0 0\nf 1/2/3/4 1 1\n").unwrap_err().problem.contains("v/vt/vn"));
        assert!(parse(b"v 0 0\n").unwrap_err().problem.contains("coordinate 3 is missing"));
    }

    /// The fast count agrees with the words the parser reads, on the lines that could fool it.
    #[test]
    fn counting_finds_the_lines_and_vertices_the_parser_reads() {
        let text: &[u8] = b"v 1 2 3\n  v\t1 2 3\r\nvn 0 0 1\nv#c\n# v 1 2 3\nvt 0 0\n\nv\nfv 1\n\tv 0 0 0";
        let slow = (lines(text).count() as u32, lines(text).filter(|l| words(l).next() == Some(b"v")).count() as u32);
        assert_eq!(count(text), slow);
        assert_eq!(slow, (10, 5));
        assert_eq!(count(b"v 1 2 3\n"), (1, 1));
        assert_eq!(count(b""), (1, 0));
    }

    /// Chunks give the file's lines, vertices and models whatever their size: a file cut into
    /// many chunks parses as one chunk does, negative indices across chunk boundaries included.
    #[test]
    fn chunked_parsing_equals_one_chunk() {
        let mut text = String::new();
        for i in 0..3000 {
            text += &format!("v {i} {} 0\n", i % 7);
            if i % 500 == 0 {
                text += &format!("o part{i}\n");
            }
            if i >= 3 {
                text += &format!("f -1 -2 -3 {}\n", i - 2);
            }
        }
        let bytes = text.as_bytes();
        let whole = parse_chunk(bytes, 1, 0);
        assert!(whole.error.is_none());
        for n in [2, 7, 64] {
            let chunks = split_lines(bytes, bytes.len() / n);
            assert!(chunks.len() > 1 && chunks.concat() == bytes);
            let (mut line0, mut vertex0) = (1, 0);
            let (mut tris, mut lines, mut models) = (vec![], vec![], vec![]);
            for c in chunks {
                let part = parse_chunk(c, line0, vertex0);
                assert!(part.error.is_none());
                let (l, v) = count(c);
                (line0, vertex0) = (line0 + l, vertex0 + v);
                tris.extend(part.triangles);
                lines.extend(part.lines);
                models.extend(part.models);
            }
            assert_eq!((tris, lines, models), (whole.triangles.clone(), whole.lines.clone(), whole.models.clone()));
        }
    }
}
