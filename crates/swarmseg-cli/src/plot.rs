//! PNG figures with plotters: the Fig. 2-style sweep plot and the final configuration of a run.

use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;
use swarmseg_study::{CellSeries, CellStats, StepStats};

static FONT: Once = Once::new();

/// Registers the bundled DejaVu Sans as `sans-serif` (no system fonts needed).
fn fonts() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../assets/DejaVuSans.ttf"),
        );
    });
}

/// The colour of group or curve `k` (same palette as the Rerun observer).
pub fn color(k: usize) -> RGBColor {
    let [r, g, b] = swarmseg_sim::observer::group_rgb(k);
    RGBColor(r, g, b)
}

type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// A tick label for an axis whose values reach `top`: enough decimals to tell ticks apart,
/// scientific notation for tiny ranges, no `-0.0`, and nothing for the margin below 0 that
/// keeps a line at 0 inside the plot.
fn tick_label(v: f64, top: f64) -> String {
    if v < 0.0 && v.abs() > 1e-12 * top.max(1e-300) {
        return String::new();
    }
    let v = if v.abs() <= 1e-12 * top.max(1e-300) {
        0.0
    } else {
        v
    };
    if top < 1e-2 {
        return if v == 0.0 {
            "0".into()
        } else {
            format!("{v:.1e}")
        };
    }
    // Ticks are about top/10 apart: one significant digit of that step.
    let decimals = (-(top / 10.0).log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// The top of a value axis for data reaching `max` (at least `floor`) and the small margin
/// below 0 it starts at, so that a series at 0 is drawn inside the plot, not on its edge.
fn value_range(max: f64, floor: f64) -> std::ops::Range<f64> {
    let top = max.max(floor) * 1.05;
    -0.03 * top..top
}

/// Draws a chart's series legend in the house style.
macro_rules! legend {
    ($chart:expr, $size:expr) => {
        legend!($chart, $size, SeriesLabelPosition::UpperRight)
    };
    ($chart:expr, $size:expr, $position:expr) => {
        $chart
            .configure_series_labels()
            .position($position)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", $size))
            .draw()?
    };
}

/// Mean segregation error against iterations (log scale), one line per cell, shaded ±1 std —
/// the layout of the paper's Fig. 2.
pub fn sweep_figure(path: &Path, series: &[CellSeries], title: &str) -> PlotResult {
    fonts();
    let root = BitMapBackend::new(path, (1000, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let max_step = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.step))
        .max()
        .unwrap_or(10)
        .max(10);
    let max_err = series
        .iter()
        .flat_map(|s| {
            s.points
                .iter()
                .map(|p| p.segregation_error_mean + p.segregation_error_std)
        })
        .fold(0.0f64, f64::max)
        .max(1e-6);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d((1u64..max_step).log_scale(), 0.0..max_err * 1.05)?;
    chart
        .configure_mesh()
        .x_desc("iterations (log scale)")
        .y_desc("mean segregation error")
        .label_style(("sans-serif", 15))
        .draw()?;
    for (k, s) in series.iter().enumerate() {
        let c = color(k);
        let pts: Vec<_> = s.points.iter().filter(|p| p.step >= 1).collect();
        let (mean, std) = (
            |p: &&StepStats| p.segregation_error_mean,
            |p: &&StepStats| p.segregation_error_std,
        );
        let band: Vec<(u64, f64)> = pts
            .iter()
            .map(|p| (p.step, mean(p) + std(p)))
            .chain(
                pts.iter()
                    .rev()
                    .map(|p| (p.step, (mean(p) - std(p)).max(0.0))),
            )
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.18).filled())))?;
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|p| (p.step, mean(p))),
                c.stroke_width(2),
            ))?
            .label(format!(
                "{} ({} runs)",
                s.cell,
                pts.first().map_or(0, |p| p.runs)
            ))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3)));
    }
    legend!(chart, 15);
    root.present()?;
    Ok(())
}

/// What a run figure shows.
pub struct RunFigure {
    /// Title.
    pub title: String,
    /// Final positions (x, y) and group of each robot.
    pub robots: Vec<(f64, f64, usize)>,
    /// Robot radius.
    pub radius: f64,
    /// The curve, as (x, y) samples.
    pub curve: Vec<(f64, f64)>,
    /// Each group's hull ring (x, y), closed.
    pub hulls: Vec<(usize, Vec<(f64, f64)>)>,
    /// Group names.
    pub names: Vec<String>,
    /// Each group's colour.
    pub colors: Vec<RGBColor>,
    /// (step, segregation error, mixed pairs) over the run.
    pub series: Vec<(u64, f64, usize)>,
    /// Unicycles: each robot's final heading (rad) and the chassis `[length, width]` (m).
    pub headings: Option<(Vec<f64>, [f64; 2])>,
    /// The arena's corners in x-y (`None`: the open plane).
    pub arena: Option<[(f64, f64); 2]>,
    /// (step, percent of robots wheel-saturated, robot–wall pairs touching) over the run, for
    /// unicycles or an arena (empty otherwise: no third panel).
    pub robot_series: Vec<(u64, f64, usize)>,
}

/// Final configuration (left) and error over time (right; below it wheel saturation and wall
/// contacts, for unicycles or an arena).
pub fn run_figure(path: &Path, f: &RunFigure) -> PlotResult {
    fonts();
    let root = BitMapBackend::new(path, (1400, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(700);
    let (right, lower) = if f.robot_series.is_empty() {
        (right, None)
    } else {
        let (upper, lower) = right.split_vertically(380);
        (upper, Some(lower))
    };
    swarm_panel(&left, f)?;
    let max_step = f.series.last().map_or(10, |s| s.0).max(10);
    series_panel(&right, f, max_step)?;
    if let Some(lower) = lower {
        robot_panel(&lower, &f.robot_series, max_step)?;
    }
    root.present()?;
    Ok(())
}

/// [`run_figure`]'s left panel alone, `width × height` RGB pixels (row-major, from the top).
pub fn swarm_rgb(
    f: &RunFigure,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    fonts();
    let mut pixels = vec![255u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        swarm_panel(&root, f)?;
        root.present()?;
    }
    Ok(pixels)
}

/// The drawing area of one panel of a figure.
type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// The square the final configuration is drawn in: its centre and half-side, holding every
/// robot, the curve and the arena.
fn view(f: &RunFigure) -> (f64, f64, f64) {
    let corners = f.arena.iter().flat_map(|c| c.iter().copied());
    let xs = f
        .robots
        .iter()
        .map(|r| r.0)
        .chain(f.curve.iter().map(|p| p.0))
        .chain(corners.clone().map(|c| c.0));
    let ys = f
        .robots
        .iter()
        .map(|r| r.1)
        .chain(f.curve.iter().map(|p| p.1))
        .chain(corners.map(|c| c.1));
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    let span = ((x1 - x0).max(y1 - y0) * 0.55).max(0.5);
    ((x0 + x1) / 2.0, (y0 + y1) / 2.0, span)
}

/// The final configuration: the curve, the arena, the hulls, the robots (headed ones with
/// their chassis and heading).
fn swarm_panel(left: &Area<'_>, f: &RunFigure) -> PlotResult {
    let (cx, cy, span) = view(f);
    // A long title (scene, backend, controller, verdict) in a smaller face, not clipped; in a
    // narrow panel (a Python frame) smaller still.
    let chars = f.title.chars().count().max(1);
    let fits = (left.dim_in_pixel().0 as f64 / (0.5 * chars as f64)) as u32;
    let size = if chars > 62 { 16 } else { 20 }.min(fits.max(8));
    let mut chart = ChartBuilder::on(left)
        .caption(&f.title, ("sans-serif", size))
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d(cx - span..cx + span, cy - span..cy + span)?;
    // Rounded before printing, and `+ 0.0` turns a rounded −0 into 0: no "-0.0" tick.
    let metres = |v: &f64| format!("{:.1}", (v * 10.0).round() / 10.0 + 0.0);
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .x_label_formatter(&metres)
        .y_label_formatter(&metres)
        .label_style(("sans-serif", 13))
        .draw()?;
    chart.draw_series(LineSeries::new(
        f.curve.iter().copied(),
        RGBColor(170, 170, 170).stroke_width(2),
    ))?;
    if let Some([(x0, y0), (x1, y1)]) = f.arena {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x0, y0), (x1, y1)],
            RGBColor(60, 60, 60).stroke_width(3),
        )))?;
    }
    for (g, ring) in &f.hulls {
        chart.draw_series(LineSeries::new(
            ring.iter().copied(),
            f.colors[*g].stroke_width(1),
        ))?;
    }
    // The plot area: the panel less its margins and label areas (560 px in a 700 × 640 panel).
    let (w, h) = left.dim_in_pixel();
    let px_per_m = (w.min(h) as f64 - 80.0) / (2.0 * span);
    let r_px = ((f.radius * px_per_m) as i32).max(3);
    // Unicycles: the disc pale, the chassis at true size and a heading line on it.
    let pale = |c: RGBColor| c.mix(if f.headings.is_some() { 0.35 } else { 1.0 });
    for (g, name) in f.names.iter().enumerate() {
        let c = f.colors[g];
        chart
            .draw_series(
                f.robots
                    .iter()
                    .filter(|r| r.2 == g)
                    .map(|r| Circle::new((r.0, r.1), r_px, pale(c).filled())),
            )?
            .label(name.clone())
            .legend(move |(x, y)| Circle::new((x + 8, y), 5, c.filled()));
    }
    if let Some((headings, [length, width])) = &f.headings {
        for (r, &theta) in f.robots.iter().zip(headings) {
            let (s, c) = theta.sin_cos();
            let at = |l: f64, w: f64| (r.0 + l * c - w * s, r.1 + l * s + w * c);
            let (l, w) = (length / 2.0, width / 2.0);
            let ring = [at(l, w), at(-l, w), at(-l, -w), at(l, -w), at(l, w)];
            let ink = f.colors[r.2];
            chart.draw_series(LineSeries::new(ring, ink.stroke_width(2)))?;
            chart.draw_series(LineSeries::new(
                [(r.0, r.1), at(f.radius * 1.6, 0.0)],
                BLACK.stroke_width(2),
            ))?;
        }
    }
    legend!(chart, 13);
    Ok(())
}

/// The segregation error and the mixed pairs over the steps (log scale).
fn series_panel(right: &Area<'_>, f: &RunFigure, max_step: u64) -> PlotResult {
    let max_err = f.series.iter().map(|s| s.1).fold(0.0f64, f64::max);
    let max_mixed = f.series.iter().map(|s| s.2).max().unwrap_or(0) as f64;
    // An error that is 0 throughout gets the axis 0..1 (readable ticks, the line at 0 visible).
    let err_range = value_range(max_err, if max_err > 0.0 { 0.0 } else { 1.0 });
    let mixed_range = value_range(max_mixed, 1.0);
    let (err_top, mixed_top) = (err_range.end, mixed_range.end);
    let mut chart = ChartBuilder::on(right)
        .caption("segregation error and mixed pairs", ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .right_y_label_area_size(50)
        .build_cartesian_2d((1u64..max_step).log_scale(), err_range)?
        .set_secondary_coord((1u64..max_step).log_scale(), mixed_range);
    chart
        .configure_mesh()
        .x_desc("step (log scale)")
        .y_desc("segregation error")
        .y_label_formatter(&|y| tick_label(*y, err_top))
        .label_style(("sans-serif", 13))
        .draw()?;
    chart
        .configure_secondary_axes()
        .y_desc("mixed pairs")
        .y_label_formatter(&|y| tick_label(*y, mixed_top))
        .label_style(("sans-serif", 13))
        .draw()?;
    chart
        .draw_series(LineSeries::new(
            f.series.iter().filter(|s| s.0 >= 1).map(|s| (s.0, s.1)),
            color(2).stroke_width(2),
        ))?
        .label("segregation error")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color(2).stroke_width(3)));
    chart
        .draw_secondary_series(LineSeries::new(
            f.series
                .iter()
                .filter(|s| s.0 >= 1)
                .map(|s| (s.0, s.2 as f64)),
            color(0).stroke_width(2),
        ))?
        .label("mixed pairs")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color(0).stroke_width(3)));
    legend!(chart, 13);
    Ok(())
}

fn robot_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    series: &[(u64, f64, usize)],
    max_step: u64,
) -> PlotResult {
    let max_walls = series.iter().map(|s| s.2).max().unwrap_or(0) as f64;
    let walls_range = value_range(max_walls, 1.0);
    let walls_top = walls_range.end;
    let mut chart = ChartBuilder::on(area)
        .caption("wheel saturation and wall contacts", ("sans-serif", 18))
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .right_y_label_area_size(50)
        .build_cartesian_2d((1u64..max_step).log_scale(), 0.0..100.0)?
        .set_secondary_coord((1u64..max_step).log_scale(), walls_range);
    chart
        .configure_mesh()
        .x_desc("step (log scale)")
        .y_desc("wheels saturated (% of robots)")
        .label_style(("sans-serif", 13))
        .draw()?;
    chart
        .configure_secondary_axes()
        .y_desc("touching a wall")
        .y_label_formatter(&|y| tick_label(*y, walls_top))
        .label_style(("sans-serif", 13))
        .draw()?;
    // One pixel wide: these series jump every step, and plotters' wider strokes draw spikes
    // at such reversals.
    let points = || series.iter().filter(|s| s.0 >= 1);
    chart
        .draw_series(LineSeries::new(
            points().map(|s| (s.0, s.1)),
            color(4).stroke_width(1),
        ))?
        .label("wheels saturated")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color(4).stroke_width(3)));
    chart
        .draw_secondary_series(LineSeries::new(
            points().map(|s| (s.0, s.2 as f64)),
            RGBColor(60, 60, 60).stroke_width(1),
        ))?
        .label("robot–wall pairs touching")
        .legend(|(x, y)| {
            PathElement::new(
                vec![(x, y), (x + 20, y)],
                RGBColor(60, 60, 60).stroke_width(3),
            )
        });
    legend!(chart, 13);
    Ok(())
}

/// Time against N on log-log axes, one line per method (`series`: name, `(N, seconds)`).
pub fn loglog_figure(
    path: &Path,
    title: &str,
    series: &[(String, Vec<(usize, f64)>)],
) -> PlotResult {
    fonts();
    let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let all = series.iter().flat_map(|s| s.1.iter());
    let (mut n_lo, mut n_hi, mut t_lo, mut t_hi) = (usize::MAX, 1usize, f64::INFINITY, 0.0f64);
    for &(n, t) in all {
        n_lo = n_lo.min(n);
        n_hi = n_hi.max(n);
        t_lo = t_lo.min(t);
        t_hi = t_hi.max(t);
    }
    if n_lo > n_hi {
        return Err("no data to plot".into());
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(
            ((n_lo as f64 / 1.5)..(n_hi as f64 * 1.5)).log_scale(),
            ((t_lo / 2.0)..(t_hi * 2.0)).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("robots N (log scale)")
        .y_desc("seconds per call (log scale)")
        .x_label_formatter(&|x| format!("{x:.0e}"))
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .label_style(("sans-serif", 15))
        .draw()?;
    for (k, (name, pts)) in series.iter().enumerate() {
        let c = color(k);
        let dashed = name.ends_with("-mt");
        let line: Vec<(f64, f64)> = pts.iter().map(|&(n, t)| (n as f64, t)).collect();
        let style = ShapeStyle {
            color: c.to_rgba(),
            filled: false,
            stroke_width: if dashed { 1 } else { 2 },
        };
        chart
            .draw_series(LineSeries::new(line.clone(), style))?
            .label(name.as_str())
            // A swatch thicker than the line, so fifteen colours can be told apart in it.
            .legend(move |(x, y)| {
                let width = if dashed { 2 } else { 4 };
                PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(width))
            });
        chart.draw_series(line.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
    }
    legend!(chart, 14, SeriesLabelPosition::UpperLeft);
    Ok(())
}

/// The robustness figure of an `[axes]` sweep: one column per axis, the fraction of runs
/// segregated (top) and the median steps to segregation of all runs (bottom, a run that never
/// segregated counts as never; cells whose median is "never" are left out) against the axis
/// value, one line per `vary` series (e.g. per backend).
pub fn axes_figure(path: &Path, cells: &[CellStats], title: &str) -> PlotResult {
    fonts();
    let mut axes: Vec<&str> = Vec::new();
    let mut series: Vec<&str> = Vec::new();
    for c in cells {
        if let Some((a, _)) = &c.axis {
            if !axes.contains(&a.as_str()) {
                axes.push(a);
            }
        }
        if !series.contains(&c.series.as_str()) {
            series.push(&c.series);
        }
    }
    if axes.is_empty() {
        return Err("not an [axes] sweep".into());
    }
    let root = BitMapBackend::new(path, (420 * axes.len() as u32 + 40, 760)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 24))?;
    let panels = root.split_evenly((2, axes.len()));
    for (k, axis) in axes.iter().enumerate() {
        axis_panels((&panels[k], &panels[axes.len() + k]), cells, &series, axis)?;
    }
    root.present()?;
    Ok(())
}

/// One axis's two panels of an `[axes]` figure: the fraction segregated (top) and the median
/// steps to segregation (bottom) against the axis's values, a line per series.
fn axis_panels(
    (top_area, bottom_area): (&Area<'_>, &Area<'_>),
    cells: &[CellStats],
    series: &[&str],
    axis: &str,
) -> PlotResult {
    let points = |s: &str| -> Vec<(f64, &CellStats)> {
        let mut v: Vec<(f64, &CellStats)> = cells
            .iter()
            .filter(|c| c.series == s && c.axis.as_ref().is_some_and(|a| a.0 == *axis))
            .filter_map(|c| Some((c.axis.as_ref()?.1.parse::<f64>().ok()?, c)))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    let xs: Vec<f64> = series.iter().flat_map(|s| points(s)).map(|p| p.0).collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    let (lo, hi) = if lo < hi {
        (lo, hi)
    } else {
        (lo - 1.0, lo + 1.0)
    };
    let pad = 0.05 * (hi - lo);
    let short = axis.rsplit('.').next().unwrap_or(axis);
    let mut top = ChartBuilder::on(top_area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .caption(format!("{axis}: fraction segregated"), ("sans-serif", 16))
        .build_cartesian_2d((lo - pad)..(hi + pad), 0.0..1.05)?;
    top.configure_mesh()
        .light_line_style(WHITE)
        .x_desc(short)
        .label_style(("sans-serif", 13))
        .draw()?;
    // The median of the tables (docs/semantics.md §6 "Study tables": the mean of the two
    // middle runs for an even count), not a quantile of its own.
    let max_steps = cells
        .iter()
        .filter_map(|c| c.median_steps().0)
        .fold(1.0, f64::max);
    let mut bottom = ChartBuilder::on(bottom_area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .caption(
            format!("{axis}: median steps to segregation"),
            ("sans-serif", 16),
        )
        .build_cartesian_2d((lo - pad)..(hi + pad), 0.0..max_steps * 1.05)?;
    bottom
        .configure_mesh()
        .light_line_style(WHITE)
        .x_desc(short)
        .label_style(("sans-serif", 13))
        .draw()?;
    for (j, s) in series.iter().enumerate() {
        let c = color(j);
        let pts = points(s);
        let frac: Vec<(f64, f64)> = pts.iter().map(|(x, cs)| (*x, cs.fraction())).collect();
        top.draw_series(LineSeries::new(frac.clone(), c.stroke_width(2)))?
            .label(*s)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        top.draw_series(frac.iter().map(|&p| Circle::new(p, 4, c.filled())))?;
        let med: Vec<(f64, f64)> = pts
            .iter()
            .filter_map(|(x, cs)| Some((*x, cs.median_steps().0?)))
            .collect();
        bottom.draw_series(LineSeries::new(med.clone(), c.stroke_width(2)))?;
        bottom.draw_series(med.iter().map(|&p| Circle::new(p, 4, c.filled())))?;
    }
    legend!(top, 12, SeriesLabelPosition::LowerLeft);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_stay_readable_for_tiny_and_zero_ranges() {
        // A range up to 2e-4: scientific, every tick distinct.
        let labels: Vec<String> = (0..=4).map(|k| tick_label(k as f64 * 5e-5, 2e-4)).collect();
        assert_eq!(labels, ["0", "5.0e-5", "1.0e-4", "1.5e-4", "2.0e-4"]);
        // Ordinary ranges: enough decimals for steps of a tenth of the range.
        assert_eq!(tick_label(0.2, 1.8), "0.2");
        assert_eq!(tick_label(40.0, 52.0), "40");
        // The margin below 0 has no label, and a rounding-error −0 prints as 0.
        assert_eq!(tick_label(-0.02, 1.0), "");
        assert_eq!(tick_label(-1e-17, 1.0), "0.0");
        let r = value_range(0.0, 1.0);
        assert!(
            r.start < 0.0 && r.end > 1.0,
            "a series at 0 sits inside the plot"
        );
    }
}
