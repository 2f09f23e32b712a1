//! bench.png: frame time against RMSE for the soft-shadow settings, one panel per scene, the
//! settings on the Pareto front joined, dominated ones hollow (grid red, jittered green, sphereAngles magenta,
//! sphereSolidAngle cyan).

use super::Bench;
use anyhow::{anyhow, Result};
use plotters::prelude::*;

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSansMono.ttf");
const PANEL: (u32, u32) = (720, 420);

pub fn speed_against_error(b: &Bench) -> Result<Vec<u8>> {
    static REGISTERED: std::sync::Once = std::sync::Once::new();
    REGISTERED.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).ok();
    });
    let panels: Vec<_> = b.scenes.iter().filter(|s| s.trades.iter().any(|t| t.group == "soft shadows")).collect();
    let rows = panels.len().max(1) as u32;
    let (w, h) = (PANEL.0, PANEL.1 * rows);
    let mut pixels = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        let areas = root.split_evenly((rows as usize, 1));
        for (area, s) in areas.iter().zip(&panels) {
            let soft: Vec<_> = s.trades.iter().filter(|t| t.group == "soft shadows").collect();
            let ms = |t: &super::Trade| t.frame_s * 1e3;
            let hi = soft.iter().map(|t| ms(t)).fold(0.0, f64::max) * 1.2;
            let top = soft.iter().map(|t| t.error.rmse).fold(0.0, f64::max) * 1.15 + 1e-3;
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{}: soft shadows, time against error", s.scene), ("sans-serif", 16))
                .margin(12)
                .x_label_area_size(36)
                .y_label_area_size(56)
                .build_cartesian_2d(0.0..hi, 0.0..top)
                .map_err(|e| anyhow!("plot: {e}"))?;
            chart
                .configure_mesh()
                .x_desc("frame time, ms")
                .y_desc("RMSE, 1/255")
                .label_style(("sans-serif", 12))
                .draw()
                .map_err(|e| anyhow!("plot: {e}"))?;
            let mut front: Vec<(f64, f64)> =
                soft.iter().filter(|t| t.dominated_by.is_empty()).map(|t| (ms(t), t.error.rmse)).collect();
            front.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart.draw_series(LineSeries::new(front, BLACK.stroke_width(1))).map_err(|e| anyhow!("plot: {e}"))?;
            for t in &soft {
                let color = match t.setting.split(' ').next() {
                    Some("Grid") => RED,
                    Some("Jittered") => GREEN,
                    Some("SphereAngles") => MAGENTA,
                    _ => CYAN,
                };
                let style = if t.dominated_by.is_empty() { color.filled() } else { color.stroke_width(2) };
                let label = t.setting.clone();
                let point = EmptyElement::at((ms(t), t.error.rmse))
                    + Circle::new((0, 0), 5, style)
                    + Text::new(label, (8, -14), ("sans-serif", 12).into_font().color(&BLACK));
                chart.draw_series(std::iter::once(point)).map_err(|e| anyhow!("plot: {e}"))?;
            }
        }
        root.present().map_err(|e| anyhow!("plot: {e}"))?;
    }
    let img = image::RgbImage::from_raw(w, h, pixels).ok_or_else(|| anyhow!("plot buffer size"))?;
    let mut png = vec![];
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)?;
    Ok(png)
}
