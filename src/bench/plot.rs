//! bench.png: frame time against RMSE, one panel per scene and group (exactness, antialiasing,
//! soft shadows), both axes logarithmic so that fast and slow settings are read alike. Each
//! setting is a circle at its median frame with a bar over its range; dominated settings are
//! hollow. A legend names the series; settings that vary one number (spp, k) are joined in
//! order and labelled with that number only, so labels stay short and apart.

use super::results::{Bench, Trade};
use anyhow::{anyhow, Result};
use plotters::prelude::*;

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSansMono.ttf");
const PANEL: (u32, u32) = (600, 400);
const COLOURS: [RGBColor; 7] = [
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(31, 119, 180),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(90, 90, 90),
];

/// One line of a panel: its legend name and its settings with the short label each point gets.
struct Series<'a> {
    name: String,
    points: Vec<(&'a Trade, String)>,
    joined: bool,
}

/// Splits a group's settings into series: soft shadows by pattern (labelled by k), antialiasing
/// as one series (labelled by spp), anything else one series per setting.
fn series<'a>(group: &str, trades: &[&'a Trade]) -> Vec<Series<'a>> {
    let mut out: Vec<Series<'a>> = vec![];
    for &t in trades {
        let (name, label, joined) = match group {
            "soft shadows" => match t.setting.split_once(" k=") {
                Some((pattern, k)) => (pattern.to_string(), k.to_string(), true),
                None => (t.setting.clone(), String::new(), false),
            },
            "antialiasing" => ("spp".to_string(), t.setting.trim_start_matches("spp ").to_string(), true),
            _ => (t.setting.clone(), String::new(), false),
        };
        match out.iter_mut().find(|s| s.name == name) {
            Some(s) => s.points.push((t, label)),
            None => out.push(Series { name, points: vec![(t, label)], joined }),
        }
    }
    out
}

/// Ticks at 1, 2 and 5 times the powers of ten in `lo..hi`: a log axis with a label or two in
/// each decade, where plotters labels only the decades.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    // Within one decade 1, 2, 5 can leave a single tick: then more mantissas.
    let mantissas: &[f64] = if hi / lo < 10.0 { &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0] } else { &[1.0, 2.0, 5.0] };
    let mut v = vec![];
    for e in lo.log10().floor() as i32..=hi.log10().ceil() as i32 {
        for &m in mantissas {
            let t = m * 10f64.powi(e);
            if (lo..=hi).contains(&t) {
                v.push(t);
            }
        }
    }
    v
}

/// A tick value to two significant digits, no trailing zeros (0.0005, 0.01, 2.5, 40).
fn tick(v: f64) -> String {
    let scale = 10f64.powi(1 - v.log10().floor() as i32);
    format!("{}", (v * scale).round() / scale)
}

fn err(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("plot: {e}")
}

pub fn speed_against_error(b: &Bench) -> Result<Vec<u8>> {
    static REGISTERED: std::sync::Once = std::sync::Once::new();
    REGISTERED.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).ok();
    });
    let mut groups: Vec<&str> = vec![];
    for t in b.scenes.iter().flat_map(|s| &s.trades) {
        if !groups.contains(&t.group) {
            groups.push(t.group);
        }
    }
    let scenes: Vec<_> = b.scenes.iter().filter(|s| !s.trades.is_empty()).collect();
    let names: Vec<&str> = scenes.iter().map(|s| s.scene.as_str()).collect();
    let (rows, cols) = (scenes.len().max(1), groups.len().max(1));
    let (w, h) = (PANEL.0 * cols as u32, PANEL.1 * rows as u32);
    let mut pixels = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        let areas = root.split_evenly((rows, cols));
        for (r, s) in scenes.iter().enumerate() {
            for (c, group) in groups.iter().enumerate() {
                let trades: Vec<&Trade> = s.trades.iter().filter(|t| t.group == *group).collect();
                if !trades.is_empty() {
                    panel(&areas[r * cols + c], &s.scene, &names, group, &trades)?;
                }
            }
        }
        root.present().map_err(err)?;
    }
    let img = image::RgbImage::from_raw(w, h, pixels).ok_or_else(|| anyhow!("plot buffer size"))?;
    let mut png = vec![];
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)?;
    Ok(png)
}

/// The scene's file name, or its whole path where another scene has the same file name.
fn short_name<'a>(scene: &'a str, others: &[&str]) -> &'a str {
    let name = scene.rsplit('/').next().unwrap_or(scene);
    if others.iter().filter(|o| o.rsplit('/').next() == Some(name)).count() > 1 {
        scene
    } else {
        name
    }
}

fn panel(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    scene: &str,
    others: &[&str],
    group: &str,
    trades: &[&Trade],
) -> Result<()> {
    let ms = |t: &Trade| (t.frame.min * 1e3, t.frame.median * 1e3, t.frame.max * 1e3);
    let lo = trades.iter().map(|t| ms(t).0).fold(f64::INFINITY, f64::min);
    let hi = trades.iter().map(|t| ms(t).2).fold(0.0, f64::max);
    // An exact setting has RMSE 0, which a log axis cannot place: it sits on the floor.
    let positive = trades.iter().map(|t| t.error.rmse).filter(|&e| e > 0.0);
    let least = positive.clone().fold(f64::INFINITY, f64::min);
    let floor = if least.is_finite() { (least / 3.0).max(1e-4) } else { 1e-2 };
    let top = positive.fold(floor * 10.0, f64::max) * 2.0;
    let rmse = |t: &Trade| t.error.rmse.max(floor);
    let file = short_name(scene, others);
    let caption = if trades.iter().any(|t| t.error.rmse < floor) {
        format!("{file}: {group} (RMSE 0 on the floor)")
    } else {
        format!("{file}: {group}")
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 15))
        .margin(10)
        .x_label_area_size(34)
        .y_label_area_size(54)
        .build_cartesian_2d(
            (lo / 1.25..hi * 1.25).log_scale().with_key_points(ticks(lo / 1.25, hi * 1.25)),
            (floor / 1.5..top).log_scale().with_key_points(ticks(floor / 1.5, top)),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("frame time, ms (log)")
        .y_desc("RMSE, 1/255 (log)")
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(err)?;
    for (i, s) in series(group, trades).iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        if s.joined {
            let mut line: Vec<(f64, f64)> = s.points.iter().map(|(t, _)| (ms(t).1, rmse(t))).collect();
            line.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart.draw_series(LineSeries::new(line, colour.stroke_width(1))).map_err(err)?;
        }
        chart
            .draw_series(s.points.iter().map(|(t, _)| {
                let (min, median, max) = ms(t);
                ErrorBar::new_horizontal(rmse(t), min, median, max, colour.stroke_width(1), 6)
            }))
            .map_err(err)?;
        chart
            .draw_series(s.points.iter().map(|(t, label)| {
                let style = if t.dominated_by.is_empty() { colour.filled() } else { colour.stroke_width(2) };
                EmptyElement::at((ms(t).1, rmse(t)))
                    + Circle::new((0, 0), 4, style)
                    + Text::new(label.clone(), (6, 4), ("sans-serif", 11).into_font().color(&colour))
            }))
            .map_err(err)?
            .label(s.name.clone())
            .legend(move |(x, y)| Circle::new((x, y), 4, colour.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 11))
        .draw()
        .map_err(err)?;
    Ok(())
}
