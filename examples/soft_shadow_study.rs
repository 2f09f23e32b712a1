//! Soft shadows, speed against error: for each pattern and k, the GPU render time (median of 5
//! after a warm-up) and the RMSE against a k = 32 CPU f64 reference of the same pattern.
//! Writes docs/soft-shadows.md and docs/soft-shadows.csv.
//!
//!     cargo run --release --example soft_shadow_study [SCENE] [WIDTH HEIGHT]

use std::time::Instant;
use vkray::backend::{render_cpu, render_with_context, Precision};
use vkray::compare::compare_frames;
use vkray::gpu::{Context, ContextOptions};
use vkray::scene::{load_scene, ShadowPattern, SoftShadows};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).map(String::as_str).unwrap_or("scenes/soft_jittered.json");
    let (w, h) = match (args.get(2), args.get(3)) {
        (Some(w), Some(h)) => (w.parse()?, h.parse()?),
        _ => (320, 240),
    };
    let mut scene = load_scene(std::path::Path::new(path))?;
    scene.settings.width = w;
    scene.settings.height = h;
    let radius = scene.settings.soft_shadows.map_or(3.0, |s| s.radius);
    let ctx = Context::new(&ContextOptions::default())?;
    let mut csv = String::from("pattern,k,gpu_ms,rmse_255,max_abs_255,share_over_1,share_over_2\n");
    let mut md = format!(
        "# Soft shadows: time against error\n\nScene `{path}` at {w}x{h}, device {} (driver {}), `LP_NUM_THREADS` {}.\n\
         GPU f32 time per frame (median of 5 after one warm-up render) and error against a k = 32 CPU f64\n\
         render of the same pattern (RMSE and max in 1/255 units after quantisation). Each render creates its\n\
         pipeline and buffers, which is most of the k = 1 time.\n\
         Regenerate with `cargo run --release --example soft_shadow_study`.\n\n\
         A row is *dominated* when another setting is both faster and more accurate (lower RMSE). Each pattern\n\
         is measured against its own converged image (the sphere patterns weight the light differently), so\n\
         across patterns this compares convergence, not bias; times on this shared machine vary by about 20 %.\n\n\
         | pattern | k | GPU ms | RMSE | max | > 1/255 | > 2/255 | dominated by |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n",
        ctx.info.name,
        ctx.info.driver,
        std::env::var("LP_NUM_THREADS").unwrap_or_else(|_| "default".into())
    );
    let mut rows: Vec<(String, f64, f64, String)> = vec![];
    for pattern in
        [ShadowPattern::Grid, ShadowPattern::Jittered, ShadowPattern::SphereAngles, ShadowPattern::SphereSolidAngle]
    {
        scene.settings.soft_shadows = Some(SoftShadows { samples: 32, radius, pattern });
        let reference = render_cpu(&scene, Precision::F64, None, 0)?;
        for k in [1, 2, 4, 8, 16] {
            scene.settings.soft_shadows = Some(SoftShadows { samples: k, radius, pattern });
            render_with_context(&ctx, &scene, 0)?;
            let mut times = vec![];
            let mut frame = None;
            for _ in 0..5 {
                let t = Instant::now();
                frame = Some(render_with_context(&ctx, &scene, 0)?);
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
            times.sort_by(f64::total_cmp);
            let s = compare_frames(&frame.unwrap(), &reference);
            let (o1, o2) = (s.over_1 as f64 / s.pixels as f64, s.share_over_2());
            csv += &format!("{pattern:?},{k},{:.1},{:.3},{},{o1:.5},{o2:.5}\n", times[2], s.rmse, s.max_abs);
            let line = format!(
                "| {pattern:?} | {k} | {:.1} | {:.2} | {} | {:.2}% | {:.2}% |",
                times[2],
                s.rmse,
                s.max_abs,
                100.0 * o1,
                100.0 * o2
            );
            rows.push((format!("{pattern:?} k={k}"), times[2], s.rmse, line));
            println!("{pattern:?} k={k}: {:.1} ms, RMSE {:.2}/255", times[2], s.rmse);
        }
    }
    for (_, t, e, line) in &rows {
        let by: Vec<&str> = rows.iter().filter(|(_, t2, e2, _)| t2 < t && e2 < e).map(|(n, ..)| n.as_str()).collect();
        md += &format!("{line} {} |\n", if by.is_empty() { "—".to_string() } else { by.join(", ") });
    }
    std::fs::create_dir_all("docs")?;
    std::fs::write("docs/soft-shadows.md", md)?;
    std::fs::write("docs/soft-shadows.csv", csv)?;
    Ok(())
}
