//! The figures, drawn with plotters into PNG and SVG, with an embedded DejaVu Sans font
//! (no system fonts needed).

use crate::{BINS, Error, Q_MAX};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // Registering a static font cannot fail for a valid TTF.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

fn plot_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io { path: path.display().to_string(), source: std::io::Error::other(e.to_string()) }
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Fig. 6.14: the force-closure ratio as grouped bars, objects × k, with 95 % intervals.
pub(crate) fn fig_6_14(
    dir: &Path,
    config: &crate::StudyConfig,
    rows: &[(String, usize, f64, (f64, f64))],
) -> Result<(), Error> {
    register_font();
    let png = dir.join("fig6_14_force_closure.png");
    let svg = dir.join("fig6_14_force_closure.svg");
    draw_6_14(BitMapBackend::new(&png, (1200, 600)).into_drawing_area(), config, rows)
        .map_err(|e| plot_err(&png, e))?;
    draw_6_14(SVGBackend::new(&svg, (1200, 600)).into_drawing_area(), config, rows).map_err(|e| plot_err(&svg, e))?;
    Ok(())
}

fn draw_6_14<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    config: &crate::StudyConfig,
    rows: &[(String, usize, f64, (f64, f64))],
) -> Result<(), Box<dyn std::error::Error + 'static>>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE)?;
    let objects = &config.objects;
    let ks = &config.contacts;
    let top = rows.iter().map(|r| r.3.1).fold(0.0, f64::max).max(0.01) * 100.0 * 1.15;
    let mut chart = ChartBuilder::on(&area)
        .caption(
            format!("Force-closure ratio of random contacts (μ = {}, {} samples per bar)", config.mu, config.samples),
            ("sans-serif", 22),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..objects.len() as f64, 0.0..top)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(objects.len() * 2 + 1)
        .x_label_formatter(&|x| {
            let i = (*x - 0.5).round();
            if (x - 0.5 - i).abs() < 1e-6 && i >= 0.0 {
                objects.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc("force-closure candidates (%)")
        .x_desc("object")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()?;
    let width = 0.8 / ks.len() as f64;
    for (j, k) in ks.iter().enumerate() {
        let color = COLORS[j % COLORS.len()];
        let bars: Vec<_> = rows
            .iter()
            .filter(|r| r.1 == *k)
            .filter_map(|r| {
                let i = objects.iter().position(|o| *o == r.0)? as f64;
                let x0 = i + 0.1 + j as f64 * width;
                Some((x0, r.2 * 100.0, r.3))
            })
            .collect();
        chart
            .draw_series(
                bars.iter().map(|&(x0, y, _)| Rectangle::new([(x0, 0.0), (x0 + width * 0.9, y)], color.filled())),
            )?
            .label(format!("{k} contacts"))
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], color.filled()));
        chart.draw_series(bars.iter().map(|&(x0, _, (lo, hi))| {
            let xm = x0 + width * 0.45;
            PathElement::new(vec![(xm, lo * 100.0), (xm, hi * 100.0)], BLACK.stroke_width(2))
        }))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()?;
    area.present()?;
    Ok(())
}

/// Fig. 6.15: per object, the Q_BF(OWS) histogram (unit area) with the human-like
/// grasp's quality as a vertical line.
pub(crate) fn fig_6_15(dir: &Path, hists: &[(String, Vec<u64>, f64)]) -> Result<(), Error> {
    if hists.is_empty() {
        return Ok(());
    }
    register_font();
    let cols = 3usize;
    let rows = hists.len().div_ceil(cols);
    let size = (1200, 330 * rows as u32);
    let png = dir.join("fig6_15_quality.png");
    let svg = dir.join("fig6_15_quality.svg");
    draw_6_15(BitMapBackend::new(&png, size).into_drawing_area(), hists, cols).map_err(|e| plot_err(&png, e))?;
    draw_6_15(SVGBackend::new(&svg, size).into_drawing_area(), hists, cols).map_err(|e| plot_err(&svg, e))?;
    Ok(())
}

fn draw_6_15<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    hists: &[(String, Vec<u64>, f64)],
    cols: usize,
) -> Result<(), Box<dyn std::error::Error + 'static>>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE)?;
    let rows = hists.len().div_ceil(cols);
    let panels = area.split_evenly((rows, cols));
    let width = Q_MAX / BINS as f64;
    for (panel, (name, hist, human)) in panels.iter().zip(hists) {
        let total: u64 = hist.iter().sum();
        let density: Vec<f64> =
            hist.iter().map(|&n| if total == 0 { 0.0 } else { n as f64 / (total as f64 * width) }).collect();
        let last = hist.iter().rposition(|&n| n > 0).unwrap_or(0);
        let x_max = (((last + 1) as f64 * width).max(human * 1.1)).min(Q_MAX).max(width * 10.0);
        let y_max = density.iter().cloned().fold(0.0, f64::max).max(1e-9) * 1.1;
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("{name} ({total} grasps)"), ("sans-serif", 17))
            .margin(10)
            .x_label_area_size(38)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..x_max, 0.0..y_max)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("Q_BF(OWS) (dimensionless)")
            .y_desc("probability density")
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .x_labels(5)
            .y_labels(4)
            .draw()?;
        chart
            .draw_series(density.iter().enumerate().filter(|(_, d)| **d > 0.0).map(|(i, &d)| {
                let x0 = i as f64 * width;
                Rectangle::new([(x0, 0.0), (x0 + width, d)], COLORS[0].mix(0.8).filled())
            }))?
            .label("random force-closure grasps")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], COLORS[0].filled()));
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(*human, 0.0), (*human, y_max)],
                COLORS[3].stroke_width(3),
            )))?
            .label(format!("human-like grasp, Q = {human:.3}"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], COLORS[3].stroke_width(3)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()?;
    }
    area.present()?;
    Ok(())
}
