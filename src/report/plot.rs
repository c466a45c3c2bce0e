//! SVG plots against effective samples: one line per (planner, K) with its 95 % band, a legend
//! beside the axes. Drawn with plotters' SVG backend (text stays SVG text, no fonts needed).

use super::cells::{planner_label, planner_rank, Group};
use super::markdown::fixed;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::BTreeMap;
use std::error::Error;

const WIDTH: u32 = 980;
const HEIGHT: u32 = 600;
const LEGEND_WIDTH: u32 = 220;

/// One SVG file of a group.
pub(crate) struct Plot {
    pub file: String,
    pub svg: String,
}

/// What a plot shows on its y axis.
#[derive(Clone, Copy)]
enum Measure {
    Steps,
    RewardPerStep,
    Completion,
}

impl Measure {
    fn title(self) -> &'static str {
        match self {
            Measure::Steps => "Steps to goal",
            Measure::RewardPerStep => "Reward per step",
            Measure::Completion => "2 laps, zero violations",
        }
    }

    fn axis(self) -> &'static str {
        match self {
            Measure::Steps => "steps to goal (control steps), mean ± 1.96·SE",
            Measure::RewardPerStep => "reward per control step, mean ± 1.96·SE",
            Measure::Completion => "fraction of trials (Wilson 95 %)",
        }
    }
}

/// A point of a line: x = effective samples, y with its 95 % interval.
struct Point {
    x: f64,
    y: f64,
    low: f64,
    high: f64,
}

/// One line: a planner, its K (MPOPI) and settings variant.
struct Series {
    label: String,
    colour: RGBColor,
    /// Index of this K among the planner's lines: 0 solid with circles, 1 dashed with
    /// triangles, 2 short dashes with crosses, and so on round.
    style: usize,
    points: Vec<Point>,
    trials: Vec<usize>,
}

/// Okabe–Ito colours, one per planner in the paper's order (unknown planners last).
const COLOURS: [RGBColor; 7] = [
    RGBColor(0, 0, 0),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 158, 115),
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(204, 121, 167),
];

/// The plots of every group (none for a group with fewer than 2 distinct effective sample
/// counts). File names are `mountain-car.svg`, `car-racing-N-cars.svg` (and
/// `-completion.svg` for 4 or more cars), with `-SWEEP-CAP-steps` added where two groups share one.
pub(crate) fn plots(groups: &[Group]) -> Result<Vec<Vec<Plot>>, String> {
    let plotted = |g: &Group| {
        let mut xs: Vec<u64> = g.cells.iter().map(|c| c.effective_samples).collect();
        xs.sort();
        xs.dedup();
        xs.len() >= 2
    };
    let bases: Vec<String> = groups.iter().map(base_name).collect();
    let mut out = Vec::with_capacity(groups.len());
    for (group, base) in groups.iter().zip(&bases) {
        let mut plots = Vec::new();
        if plotted(group) {
            let shared = groups.iter().zip(&bases).filter(|(g, b)| plotted(g) && *b == base).count() > 1;
            let stem = if shared {
                let sweep = if group.sweep.is_empty() { "unnamed".to_string() } else { sanitize(&group.sweep) };
                format!("{base}-{sweep}-{}-steps", group.max_steps)
            } else {
                base.clone()
            };
            let mut measures = vec![(stem.clone(), if group.is_car_racing() { Measure::RewardPerStep } else { Measure::Steps })];
            if group.is_car_racing() && group.cars.is_some_and(|c| c >= 4) {
                measures.push((format!("{stem}-completion"), Measure::Completion));
            }
            for (stem, measure) in measures {
                let lines = series(group, measure);
                if !lines.is_empty() {
                    let svg = draw(group, measure, &lines).map_err(|e| format!("plot {stem}.svg: {e}"))?;
                    plots.push(Plot { file: format!("{stem}.svg"), svg });
                }
            }
        }
        out.push(plots);
    }
    Ok(out)
}

fn base_name(group: &Group) -> String {
    match (group.env.as_str(), group.cars) {
        ("car-racing", Some(cars)) => format!("car-racing-{cars}-cars"),
        (env, _) => sanitize(env),
    }
}

/// Letters, digits, '.', '_' and '-' kept; anything else becomes '-'.
fn sanitize(text: &str) -> String {
    text.chars().map(|c| if c.is_ascii_alphanumeric() || ".-_".contains(c) { c } else { '-' }).collect()
}

/// (planner rank, planner, K or 0 for MPPI, settings variant): one line each.
type LineKey<'a> = (usize, &'a str, u64, String);

/// The group's lines for one measure, in planner order, then K, then settings variant.
fn series(group: &Group, measure: Measure) -> Vec<Series> {
    let mut lines: BTreeMap<LineKey, Vec<(Point, usize)>> = BTreeMap::new();
    for cell in &group.cells {
        let s = &cell.stats;
        let value = match measure {
            Measure::Steps => s.steps.as_ref().map(|s| (s.mean, s.ci95_low, s.ci95_high)),
            Measure::RewardPerStep => s.reward_per_step.as_ref().map(|s| (s.mean, s.ci95_low, s.ci95_high)),
            Measure::Completion => {
                let (low, high) = s.success.interval();
                Some((s.success.value(), low, high))
            }
        };
        if let Some((y, low, high)) = value {
            let k = if cell.planner == "mppi" { 0 } else { cell.samples };
            let key = (planner_rank(&cell.planner), cell.planner.as_str(), k, cell.variant());
            let point = Point { x: cell.effective_samples as f64, y, low, high };
            lines.entry(key).or_default().push((point, cell.trials.len()));
        }
    }
    let mut out: Vec<Series> = Vec::new();
    let mut previous: Option<(&str, u64)> = None;
    let (mut style, mut variant) = (0, 0);
    for ((rank, planner, k, _), mut points) in lines {
        match previous {
            Some((p, pk)) if p == planner && pk == k => variant += 1,
            Some((p, _)) if p == planner => (style, variant) = (style + 1, 0),
            _ => (style, variant) = (0, 0),
        }
        previous = Some((planner, k));
        points.sort_by(|a, b| a.0.x.total_cmp(&b.0.x));
        let mut label = planner_label(planner).to_string();
        if k > 0 {
            label += &format!(" K={k}");
        }
        if variant > 0 {
            label += &format!(" ({})", variant + 1);
        }
        out.push(Series {
            label,
            colour: COLOURS[rank.min(COLOURS.len() - 1)],
            style,
            trials: points.iter().map(|p| p.1).collect(),
            points: points.into_iter().map(|p| p.0).collect(),
        });
    }
    out
}

/// One SVG of a group's `lines` (at least one point).
fn draw(group: &Group, measure: Measure, lines: &[Series]) -> Result<String, Box<dyn Error>> {
    let points = || lines.iter().flat_map(|s| &s.points);
    let (x_min, x_max) = points().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.x), b.max(p.x)));
    let x_pad = 0.04 * (x_max - x_min).max(1.0);
    let (lo, hi) = points().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.low), b.max(p.high)));
    let pad = 0.06 * (hi - lo).max(1e-6 * (1.0 + lo.abs()));
    let (y_min, y_max) = match measure {
        Measure::Completion => ((lo - pad).max(-0.02), (hi + pad).min(1.02)),
        _ => (lo - pad, hi + pad),
    };
    // Enough decimals to tell apart ticks about a ninth of the range apart.
    let decimals = (-((y_max - y_min) / 9.0).log10()).ceil().clamp(0.0, 6.0) as usize;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE)?;
        let (plot_area, _) = root.split_horizontally(WIDTH - LEGEND_WIDTH);
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(format!("{}: {}", measure.title(), group.title()), ("sans-serif", 21))
            .margin(14)
            .x_label_area_size(52)
            .y_label_area_size(72)
            .build_cartesian_2d(x_min - x_pad..x_max + x_pad, y_min..y_max)?;
        chart
            .configure_mesh()
            .x_desc("effective samples K·L per control step")
            .y_desc(measure.axis())
            .x_labels(10)
            .y_labels(9)
            .x_label_formatter(&|x| fixed(*x, 0))
            .y_label_formatter(&|y| fixed(*y, decimals))
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(TRANSPARENT)
            .draw()?;
        for line in lines.iter().filter(|l| l.points.len() > 1) {
            let band: Vec<(f64, f64)> = line
                .points
                .iter()
                .map(|p| (p.x, p.high))
                .chain(line.points.iter().rev().map(|p| (p.x, p.low)))
                .collect();
            chart.draw_series(std::iter::once(Polygon::new(band, line.colour.mix(0.10).filled())))?;
        }
        for line in lines {
            let pixels: Vec<(i32, i32)> = line.points.iter().map(|p| chart.backend_coord(&(p.x, p.y))).collect();
            path(&root, pixels.clone(), line.style, line.colour)?;
            if let [p] = line.points.as_slice() {
                let ends = vec![chart.backend_coord(&(p.x, p.low)), chart.backend_coord(&(p.x, p.high))];
                root.draw(&PathElement::new(ends, line.colour.stroke_width(2)))?;
            }
            for at in pixels {
                marker(&root, at, line.style, line.colour)?;
            }
        }
        legend(&root, (WIDTH - LEGEND_WIDTH) as i32, lines, measure)?;
        root.present()?;
    }
    Ok(svg)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The marker of a line's style at pixel `at`.
fn marker(area: &Area, at: (i32, i32), style: usize, colour: RGBColor) -> Result<(), Box<dyn Error>> {
    match style % 3 {
        0 => area.draw(&Circle::new(at, 4, colour.filled()))?,
        1 => area.draw(&TriangleMarker::new(at, 5, colour.filled()))?,
        _ => area.draw(&Cross::new(at, 4, colour.stroke_width(2)))?,
    }
    Ok(())
}

/// The path of a line's style through pixel `points`.
fn path(area: &Area, points: Vec<(i32, i32)>, style: usize, colour: RGBColor) -> Result<(), Box<dyn Error>> {
    let stroke = colour.stroke_width(2);
    match style % 3 {
        0 => area.draw(&PathElement::new(points, stroke))?,
        1 => area.draw(&DashedPathElement::new(points, 9, 5, stroke))?,
        _ => area.draw(&DashedPathElement::new(points, 3, 4, stroke))?,
    }
    Ok(())
}

/// The legend in the column right of the axes, from pixel x = `left`.
fn legend(area: &Area, left: i32, lines: &[Series], measure: Measure) -> Result<(), Box<dyn Error>> {
    let text = |size: i32| ("sans-serif", size).into_font().color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    area.draw(&Text::new("planner, K per batch", (left + 10, 50), text(15)))?;
    // 24 px a line, less when that would run past the foot of the image.
    let spacing = 24.min((HEIGHT as i32 - 150) / lines.len().max(1) as i32);
    let mut y = 78;
    for line in lines {
        path(area, vec![(left + 10, y), (left + 46, y)], line.style, line.colour)?;
        marker(area, (left + 28, y), line.style, line.colour)?;
        area.draw(&Text::new(line.label.clone(), (left + 54, y), text(14)))?;
        y += spacing;
    }
    let band = match measure {
        Measure::Completion => "bands: Wilson 95 % interval",
        _ => "bands: mean ± 1.96·SE",
    };
    let (fewest, most) = lines.iter().flat_map(|l| &l.trials).fold((usize::MAX, 0), |(a, b), &n| (a.min(n), b.max(n)));
    let trials = if fewest == most { format!("n = {most} trials per point") } else { format!("n = {fewest}–{most} trials per point") };
    area.draw(&Text::new(band, (left + 10, y + 14), text(13)))?;
    area.draw(&Text::new(trials, (left + 10, y + 34), text(13)))?;
    Ok(())
}
