//! Makes a larger version of a mesh by Loop subdivision (each level quadruples the triangles and
//! smooths the surface; boundary edges follow the curve rules), for the scanned-mesh scene at
//! 10⁵–10⁶ triangles without storing those in the repository:
//!
//!     cargo run --release --example subdivide -- scenes/objects/bunny.obj 3 target/bunny/bunny-3.obj
//!
//! Reads with vkray's own OBJ parser (polygons fanned), writes `v` and `f` lines only.

use std::collections::HashMap;
use std::io::Write;

type P = [f64; 3];

fn mix(terms: &[(f64, P)]) -> P {
    let mut out = [0.0; 3];
    for (w, p) in terms {
        for k in 0..3 {
            out[k] += w * p[k];
        }
    }
    out
}

/// One Loop step (Loop 1987; boundary and non-manifold edges use the cubic B-spline curve rules).
fn loop_step(v: &[P], tris: &[[u32; 3]]) -> (Vec<P>, Vec<[u32; 3]>) {
    // Each undirected edge: the vertices opposite it, in the triangles that share it.
    let mut edges: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
    let key = |a: u32, b: u32| (a.min(b), a.max(b));
    for t in tris {
        for i in 0..3 {
            edges.entry(key(t[i], t[(i + 1) % 3])).or_default().push(t[(i + 2) % 3]);
        }
    }
    let mut ring: Vec<Vec<u32>> = vec![vec![]; v.len()];
    let mut boundary_ring: Vec<Vec<u32>> = vec![vec![]; v.len()];
    for (&(a, b), opposite) in &edges {
        ring[a as usize].push(b);
        ring[b as usize].push(a);
        if opposite.len() != 2 {
            boundary_ring[a as usize].push(b);
            boundary_ring[b as usize].push(a);
        }
    }
    let mut out: Vec<P> = (0..v.len())
        .map(|i| {
            let (p, n, bnd) = (v[i], ring[i].len(), &boundary_ring[i]);
            if bnd.len() == 2 {
                mix(&[(0.75, p), (0.125, v[bnd[0] as usize]), (0.125, v[bnd[1] as usize])])
            } else if !bnd.is_empty() || n < 3 {
                p // a corner of the boundary or a non-manifold vertex stays put
            } else {
                let beta = if n == 3 { 3.0 / 16.0 } else { 3.0 / (8.0 * n as f64) };
                let mut terms = vec![(1.0 - n as f64 * beta, p)];
                terms.extend(ring[i].iter().map(|&j| (beta, v[j as usize])));
                mix(&terms)
            }
        })
        .collect();
    let mut edge_vertex: HashMap<(u32, u32), u32> = HashMap::with_capacity(edges.len());
    let mut sorted: Vec<_> = edges.iter().collect();
    sorted.sort_by_key(|(k, _)| **k); // deterministic output
    for (&(a, b), opposite) in sorted {
        let (pa, pb) = (v[a as usize], v[b as usize]);
        let p = if let [c, d] = opposite[..] {
            mix(&[(0.375, pa), (0.375, pb), (0.125, v[c as usize]), (0.125, v[d as usize])])
        } else {
            mix(&[(0.5, pa), (0.5, pb)])
        };
        edge_vertex.insert((a, b), out.len() as u32);
        out.push(p);
    }
    let mut faces = Vec::with_capacity(tris.len() * 4);
    for &[a, b, c] in tris {
        let (ab, bc, ca) = (edge_vertex[&key(a, b)], edge_vertex[&key(b, c)], edge_vertex[&key(c, a)]);
        faces.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
    }
    (out, faces)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, levels, output] = &args[..] else {
        return Err("usage: subdivide IN.obj LEVELS OUT.obj".into());
    };
    let levels: u32 = levels.parse().map_err(|_| format!("LEVELS must be a whole number, got {levels:?}"))?;
    let text = std::fs::read(input).map_err(|e| format!("{input}: {e}"))?;
    let mesh = vkray::scene::obj_parse::parse(&text).map_err(|e| format!("{input}: {e}"))?;
    let (mut v, mut tris) = (mesh.vertices, mesh.triangles);
    if let Some(bad) = tris.iter().flatten().find(|&&i| i as usize >= v.len()) {
        return Err(format!("{input}: a face names vertex {} of {}", bad + 1, v.len()).into());
    }
    for _ in 0..levels {
        (v, tris) = loop_step(&v, &tris);
    }
    if let Some(dir) = std::path::Path::new(output).parent() {
        std::fs::create_dir_all(dir)?;
    }
    let mut w = std::io::BufWriter::new(std::fs::File::create(output)?);
    writeln!(w, "# {input} after {levels} Loop subdivision level(s): {} vertices, {} triangles", v.len(), tris.len())?;
    for p in &v {
        writeln!(w, "v {:.6} {:.6} {:.6}", p[0], p[1], p[2])?;
    }
    for t in &tris {
        writeln!(w, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
    }
    w.flush()?;
    eprintln!("{output}: {} vertices, {} triangles", v.len(), tris.len());
    Ok(())
}
