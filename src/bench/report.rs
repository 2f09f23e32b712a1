//! bench.md and bench.csv.

use super::Bench;

pub fn markdown(b: &Bench) -> String {
    let mut md = format!(
        "# vkray bench\n\n\
         Device **{}** (driver {}); CPU backend threads: {}; {}×{}; commit {}.\n\
         Each figure is one run of `vkray bench` on this machine: times are medians of {} (after a warm-up\n\
         frame for the steady state); runs on a shared 2-core machine vary by about ±20 %, so compare\n\
         ratios within this run. Whole process: `vkray render` start to PNG (device start-up, scene load,\n\
         BVH, upload, pipeline, first-dispatch compile, render, write). Frame: one frame in a running\n\
         renderer (`vkray animate`'s steady state). Mpx/s: pixels (one camera ray each) per second of frame.\n\n\
         ## Backends\n\n\
         | scene | backend | whole process | frame | Mpx/s | GPU speed-up, whole / frame |\n| --- | --- | ---: | ---: | ---: | ---: |\n",
        b.device, b.driver, b.threads, b.width, b.height, b.commit, b.repeats
    );
    let px = (b.width * b.height) as f64;
    for s in &b.scenes {
        let gpu = s.times.iter().find(|t| t.backend == "GPU");
        for t in &s.times {
            let ratio = match gpu {
                Some(g) if t.backend != "GPU" => {
                    format!("{:.2}× / {:.2}×", t.process_s / g.process_s, t.frame_s / g.frame_s)
                }
                _ => "—".into(),
            };
            md += &format!(
                "| {} | {} | {:.3} s | {:.1} ms | {:.1} | {ratio} |\n",
                s.scene,
                t.backend,
                t.process_s,
                t.frame_s * 1e3,
                px / t.frame_s / 1e6
            );
        }
    }
    md += &format!(
        "\n## Speed against error\n\n\
         Each setting rendered on {} and compared with a converged CPU f64 reference: for\n\
         `exactness` the f64 reference of the scene with hard shadows, for `soft shadows` a {k}×{k}-sample\n\
         f64 render of the same pattern (each pattern converges to its own image). RMSE and max in 1/255\n\
         of the quantised image; \"objects\" is the share of pixels whose primary object differs. A setting\n\
         is *dominated* when another of its group is at least as fast and as accurate and better in one.\n\n\
         ![speed against error](bench.png)\n\n\
         | scene | group | setting | frame | RMSE | max | > 1/255 | objects | dominated by |\n\
         | --- | --- | --- | ---: | ---: | ---: | ---: | ---: | --- |\n",
        b.trades_on,
        k = super::CONVERGED_K
    );
    for s in &b.scenes {
        for t in &s.trades {
            let e = &t.error;
            md += &format!(
                "| {} | {} | {} | {:.1} ms | {:.3} | {} | {:.3} % | {:.3} % | {} |\n",
                t.scene,
                t.group,
                t.setting,
                t.frame_s * 1e3,
                e.rmse,
                e.max_abs,
                100.0 * e.share_over_1(),
                100.0 * e.object_mismatch as f64 / e.pixels as f64,
                if t.dominated_by.is_empty() { "—".into() } else { t.dominated_by.join(", ") }
            );
        }
    }
    md
}

pub fn csv(b: &Bench) -> String {
    let mut out = String::from("scene,kind,backend_or_group,setting,seconds,process_seconds,rmse_255,max_abs_255,share_over_1,object_mismatch_share,dominated,device,driver,threads,width,height,commit\n");
    let tail = format!("{},{},{},{},{},{}", quote(&b.device), quote(&b.driver), b.threads, b.width, b.height, b.commit);
    for s in &b.scenes {
        for t in &s.times {
            out += &format!(
                "{},time,{},,{:.6},{:.6},,,,,,{tail}\n",
                quote(&s.scene),
                quote(&t.backend),
                t.frame_s,
                t.process_s
            );
        }
        for t in &s.trades {
            let e = &t.error;
            out += &format!(
                "{},trade,{},{},{:.6},,{:.4},{},{:.6},{:.6},{},{tail}\n",
                quote(&s.scene),
                t.group,
                quote(&t.setting),
                t.frame_s,
                e.rmse,
                e.max_abs,
                e.share_over_1(),
                e.object_mismatch as f64 / e.pixels as f64,
                !t.dominated_by.is_empty()
            );
        }
    }
    out
}

fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}
