//! SVG plots against effective samples: one line per (planner, K) with its 95 % band, a legend
//! beside the axes. The SVG is written directly as text (labels stay SVG text, no fonts needed).

use super::cells::{planner_label, planner_rank, Group};
use super::text::fixed;
use crate::world::Layout;
use std::collections::BTreeMap;
use std::fmt::{Error, Write};

/// The image's size in pixels.
const WIDTH: f64 = 980.0;
const HEIGHT: f64 = 600.0;
/// The legend's column at the right of the image.
const LEGEND_WIDTH: f64 = 220.0;
/// The axes' box in pixels: left, top, right and bottom edges.
const LEFT: f64 = 86.0;
const TOP: f64 = 41.0;
const RIGHT: f64 = WIDTH - LEGEND_WIDTH - 14.0;
const BOTTOM: f64 = 534.0;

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
    TotalReward,
    Completion,
}

impl Measure {
    /// The plot's title before the group's.
    fn title(self) -> &'static str {
        match self {
            Measure::Steps => "Steps to goal",
            Measure::RewardPerStep => "Reward per step",
            Measure::TotalReward => "Total reward",
            Measure::Completion => "2 laps, zero violations",
        }
    }

    /// The y axis caption.
    fn axis(self) -> &'static str {
        match self {
            Measure::Steps => "steps to goal (control steps), mean ± 1.96·SE",
            Measure::RewardPerStep => "reward per control step, mean ± 1.96·SE",
            Measure::TotalReward => "total reward of the episode, mean ± 1.96·SE",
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
    colour: &'static str,
    /// Index of this K among the planner's lines: 0 solid with circles, 1 dashed with
    /// triangles, 2 short dashes with crosses, and so on round.
    style: usize,
    points: Vec<Point>,
    trials: Vec<usize>,
}

/// Okabe–Ito colours, one per planner in the paper's order (unknown planners last).
const COLOURS: [&str; 7] = ["#000000", "#E69F00", "#56B4E9", "#009E73", "#0072B2", "#D55E00", "#CC79A7"];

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
            let measure = match group.layout() {
                Layout::Race => Measure::RewardPerStep,
                Layout::Table2 | Layout::Lesson | Layout::Balance => Measure::TotalReward,
                Layout::StepsToGoal => Measure::Steps,
            };
            let mut measures = vec![(stem.clone(), measure)];
            if group.layout() == Layout::Race && group.cars.is_some_and(|c| c >= 4) {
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

/// The file stem before any sweep and cap: the environment, and the cars for car racing.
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

/// (planner rank, planner, what the line holds fixed ('K', 'L', or ' ' for MPPI), its value,
/// settings variant): one line each.
type LineKey<'a> = (usize, &'a str, char, u64, String);

/// What one planner's line holds fixed in a group: its K where the cells share one K or where
/// their L varies too (one line per K, as Fig. 3), else its L (K varies with the budget at one
/// L: the 2-D lesson's K = budget / 5).
fn fixed_of(group: &Group, planner: &str) -> char {
    let cells = || group.cells.iter().filter(move |c| c.planner == planner);
    let distinct = |f: fn(&super::cells::Cell) -> u64| {
        let mut v: Vec<u64> = cells().map(f).collect();
        v.sort();
        v.dedup();
        v.len()
    };
    if distinct(|c| c.samples) > 1 && distinct(|c| c.ais_iterations) == 1 {
        'L'
    } else {
        'K'
    }
}

/// The group's lines for one measure, in planner order, then K, then settings variant.
fn series(group: &Group, measure: Measure) -> Vec<Series> {
    let mut lines: BTreeMap<LineKey, Vec<(Point, usize)>> = BTreeMap::new();
    for cell in &group.cells {
        let s = &cell.stats;
        let value = match measure {
            Measure::Steps => s.steps.as_ref().map(|s| (s.mean, s.ci95_low, s.ci95_high)),
            Measure::RewardPerStep => s.reward_per_step.as_ref().map(|s| (s.mean, s.ci95_low, s.ci95_high)),
            Measure::TotalReward => s.total_reward.as_ref().map(|s| (s.mean, s.ci95_low, s.ci95_high)),
            Measure::Completion => {
                let (low, high) = s.success.interval();
                Some((s.success.value(), low, high))
            }
        };
        if let Some((y, low, high)) = value {
            let (by, value) = match (cell.planner.as_str(), fixed_of(group, &cell.planner)) {
                ("mppi", _) => (' ', 0),
                (_, 'L') => ('L', cell.ais_iterations),
                _ => ('K', cell.samples),
            };
            let key = (planner_rank(&cell.planner), cell.planner.as_str(), by, value, cell.variant());
            let point = Point { x: cell.effective_samples as f64, y, low, high };
            lines.entry(key).or_default().push((point, cell.trials.len()));
        }
    }
    let mut out: Vec<Series> = Vec::new();
    let mut previous: Option<(&str, u64)> = None;
    let (mut style, mut variant) = (0, 0);
    for ((rank, planner, by, k, _), mut points) in lines {
        match previous {
            Some((p, pk)) if p == planner && pk == k => variant += 1,
            Some((p, _)) if p == planner => (style, variant) = (style + 1, 0),
            _ => (style, variant) = (0, 0),
        }
        previous = Some((planner, k));
        points.sort_by(|a, b| a.0.x.total_cmp(&b.0.x));
        let mut label = planner_label(planner).to_string();
        if by != ' ' {
            label += &format!(" {by}={k}");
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
fn draw(group: &Group, measure: Measure, lines: &[Series]) -> Result<String, Error> {
    let points = || lines.iter().flat_map(|s| &s.points);
    let (x_min, x_max) = points().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.x), b.max(p.x)));
    let x_pad = 0.04 * (x_max - x_min).max(1.0);
    let (x_min, x_max) = (x_min - x_pad, x_max + x_pad);
    let (lo, hi) = points().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.low), b.max(p.high)));
    let pad = 0.06 * (hi - lo).max(1e-6 * (1.0 + lo.abs()));
    let (y_min, y_max) = match measure {
        Measure::Completion => ((lo - pad).max(-0.02), (hi + pad).min(1.02)),
        _ => (lo - pad, hi + pad),
    };
    let px = |x: f64| LEFT + (x - x_min) / (x_max - x_min) * (RIGHT - LEFT);
    let py = |y: f64| BOTTOM - (y - y_min) / (y_max - y_min) * (BOTTOM - TOP);
    let mut svg = String::new();
    writeln!(
        svg,
        r#"<svg width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" xmlns="http://www.w3.org/2000/svg">"#
    )?;
    writeln!(svg, r##"<rect width="{WIDTH}" height="{HEIGHT}" fill="#FFFFFF"/>"##)?;
    let centre = (LEFT + RIGHT) / 2.0;
    let title = format!("{}: {}", measure.title(), group.title());
    text(&mut svg, ((WIDTH - LEGEND_WIDTH) / 2.0, 27.0), 17.0, r#"text-anchor="middle""#, &title)?;
    text(&mut svg, (centre, 580.0), 13.0, r#"text-anchor="middle""#, "effective samples K·L per control step")?;
    let y_caption = format!(r#"text-anchor="middle" transform="rotate(270, 20, {0})""#, (TOP + BOTTOM) / 2.0);
    text(&mut svg, (20.0, (TOP + BOTTOM) / 2.0), 13.0, &y_caption, measure.axis())?;
    // Grid line, tick and label at each round value: up to 10 along x, 9 along y.
    let (xs, x_step) = ticks(x_min, x_max, 10);
    for x in xs {
        let at = px(x);
        writeln!(svg, r##"<line x1="{at:.1}" y1="{TOP}" x2="{at:.1}" y2="{BOTTOM}" stroke="#D7D7D7"/>"##)?;
        writeln!(svg, r##"<line x1="{at:.1}" y1="{BOTTOM}" x2="{at:.1}" y2="{}" stroke="#000000"/>"##, BOTTOM + 5.0)?;
        text(&mut svg, (at, BOTTOM + 17.0), 12.0, r#"text-anchor="middle""#, &fixed(x, decimals(x_step)))?;
    }
    let (ys, y_step) = ticks(y_min, y_max, 9);
    for y in ys {
        let at = py(y);
        writeln!(svg, r##"<line x1="{LEFT}" y1="{at:.1}" x2="{RIGHT}" y2="{at:.1}" stroke="#D7D7D7"/>"##)?;
        writeln!(svg, r##"<line x1="{}" y1="{at:.1}" x2="{LEFT}" y2="{at:.1}" stroke="#000000"/>"##, LEFT - 5.0)?;
        text(&mut svg, (LEFT - 9.0, at), 12.0, r#"text-anchor="end""#, &fixed(y, decimals(y_step)))?;
    }
    writeln!(svg, r##"<line x1="{LEFT}" y1="{TOP}" x2="{LEFT}" y2="{BOTTOM}" stroke="#000000"/>"##)?;
    writeln!(svg, r##"<line x1="{LEFT}" y1="{BOTTOM}" x2="{RIGHT}" y2="{BOTTOM}" stroke="#000000"/>"##)?;
    for line in lines.iter().filter(|l| l.points.len() > 1) {
        let upper = line.points.iter().map(|p| (px(p.x), py(p.high)));
        let band: Vec<(f64, f64)> = upper.chain(line.points.iter().rev().map(|p| (px(p.x), py(p.low)))).collect();
        writeln!(svg, r#"<polygon opacity="0.1" fill="{}" points="{}"/>"#, line.colour, pixels(&band))?;
    }
    for line in lines {
        let at: Vec<(f64, f64)> = line.points.iter().map(|p| (px(p.x), py(p.y))).collect();
        match line.points.as_slice() {
            // One point: its interval as an error bar instead of a band.
            [p] => path(&mut svg, &[(px(p.x), py(p.low)), (px(p.x), py(p.high))], 0, line.colour)?,
            _ => path(&mut svg, &at, line.style, line.colour)?,
        }
        for &point in &at {
            marker(&mut svg, point, line.style, line.colour)?;
        }
    }
    legend(&mut svg, WIDTH - LEGEND_WIDTH, lines, measure)?;
    svg.push_str("</svg>\n");
    Ok(svg)
}

/// The multiples in [min, max] of the smallest step 1, 2 or 5 × 10^k giving at most `most`, and
/// that step.
fn ticks(min: f64, max: f64, most: usize) -> (Vec<f64>, f64) {
    let base = 10f64.powf(((max - min) / most as f64).log10().floor());
    let count = |step: f64| (max / step).floor() - (min / step).ceil() + 1.0;
    let step =
        [1.0, 2.0, 5.0, 10.0].map(|f| f * base).into_iter().find(|&s| count(s) <= most as f64).unwrap_or(10.0 * base);
    let first = (min / step).ceil() as i64;
    ((first..=(max / step).floor() as i64).map(|k| k as f64 * step).collect(), step)
}

/// Decimals that show ticks `step` apart (a step of 1, 2 or 5 × 10^k).
fn decimals(step: f64) -> usize {
    (-step.log10().floor()).clamp(0.0, 9.0) as usize
}

/// Pixel points as an SVG `points` list.
fn pixels(points: &[(f64, f64)]) -> String {
    points.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect::<Vec<_>>().join(" ")
}

/// `content` as SVG text centred vertically on pixel `at`; `attributes` adds the anchor (and
/// any transform).
fn text(svg: &mut String, at: (f64, f64), size: f64, attributes: &str, content: &str) -> Result<(), Error> {
    let content = content.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    let (x, y) = at;
    writeln!(
        svg,
        r#"<text x="{x:.1}" y="{y:.1}" dy="0.35em" font-family="sans-serif" font-size="{size}" {attributes}>"#
    )?;
    writeln!(svg, "{content}\n</text>")
}

/// The marker of a line's style at pixel `at`.
fn marker(svg: &mut String, at: (f64, f64), style: usize, colour: &str) -> Result<(), Error> {
    let (x, y) = at;
    match style % 3 {
        0 => writeln!(svg, r#"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="{colour}"/>"#),
        1 => writeln!(
            svg,
            r#"<polygon fill="{colour}" points="{}"/>"#,
            pixels(&[(x, y - 5.5), (x - 4.8, y + 2.8), (x + 4.8, y + 2.8)])
        ),
        _ => writeln!(
            svg,
            r#"<path d="M{:.1},{:.1} l8,8 m-8,0 l8,-8" stroke="{colour}" stroke-width="2"/>"#,
            x - 4.0,
            y - 4.0
        ),
    }
}

/// The path of a line's style through pixel `points`: solid, dashed or short dashes.
fn path(svg: &mut String, points: &[(f64, f64)], style: usize, colour: &str) -> Result<(), Error> {
    let dashes = ["", r#" stroke-dasharray="9 5""#, r#" stroke-dasharray="3 4""#][style % 3];
    writeln!(svg, r#"<polyline fill="none" stroke="{colour}" stroke-width="2"{dashes} points="{}"/>"#, pixels(points))
}

/// The legend in the column right of the axes, from pixel x = `left`.
fn legend(svg: &mut String, left: f64, lines: &[Series], measure: Measure) -> Result<(), Error> {
    let start = r#"text-anchor="start""#;
    text(svg, (left + 10.0, 50.0), 12.0, start, "planner, K per batch")?;
    // 24 px a line, less when that would run past the foot of the image.
    let spacing = 24f64.min(((HEIGHT - 150.0) / lines.len().max(1) as f64).floor());
    let mut y = 78.0;
    for line in lines {
        path(svg, &[(left + 10.0, y), (left + 46.0, y)], line.style, line.colour)?;
        marker(svg, (left + 28.0, y), line.style, line.colour)?;
        text(svg, (left + 54.0, y), 11.5, start, &line.label)?;
        y += spacing;
    }
    let band = match measure {
        Measure::Completion => "bands: Wilson 95 % interval",
        _ => "bands: mean ± 1.96·SE",
    };
    let (fewest, most) = lines.iter().flat_map(|l| &l.trials).fold((usize::MAX, 0), |(a, b), &n| (a.min(n), b.max(n)));
    let trials = if fewest == most {
        format!("n = {most} trials per point")
    } else {
        format!("n = {fewest}–{most} trials per point")
    };
    text(svg, (left + 10.0, y + 14.0), 11.0, start, band)?;
    text(svg, (left + 10.0, y + 34.0), 11.0, start, &trials)
}
