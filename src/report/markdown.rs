//! `report.md`: one table per group, the Table I layout for 4 cars, links to the plots.

use super::cells::{planner_label, Cell, Group};
use super::stats::CellStats;
use super::text::{count, escape, fixed, rate};
use super::{lambda, table1, table2};
use crate::experiment::Stats;
use crate::world::Layout;

fn mean_ci(stats: &Option<Stats>, decimals: usize) -> String {
    match stats {
        Some(s) => format!("{} ± {}", fixed(s.mean, decimals), fixed(s.ci95_high - s.mean, decimals)),
        None => "—".into(),
    }
}

fn median_ci(stats: &Option<Stats>, decimals: usize) -> String {
    match stats {
        Some(s) => format!(
            "{} [{}, {}]",
            fixed(s.median, decimals),
            fixed(s.median_ci95_low, decimals),
            fixed(s.median_ci95_high, decimals)
        ),
        None => "—".into(),
    }
}

const INTRO: &str = "\
How to read the tables:
- K×L: samples per batch × batches per control step; effective = K·L rollouts per control step; \
n = distinct trials (seeds) of the cell.
- mean ± h: h = 1.96·SE, the normal-approximation 95 % interval of the mean.
- median [a, b]: the distribution-free 95 % interval of the median (order statistics \
⌈n/2 ∓ 1.96·√(n/4)⌉).
- k/n (rate [a, b]): k of n trials, with the Wilson 95 % score interval.
- MountainCar: steps to goal are the episode's control steps, the cap when the goal was not reached.
- Car racing, reading A: 2 laps within the step cap with no β, track or \
collision violation (the trial's success). Reading B: no β, track or collision \
violation in the whole episode, whether or not it finished 2 laps before the cap. Lap-2 time is \
over the trials that finished 2 laps (their count in parentheses). A and B are k/n (rate [Wilson 95 %]).
";

/// The whole `report.md`; `plots[i]` are the SVG file names drawn for `groups[i]`.
pub(crate) fn report(groups: &[Group], plots: &[Vec<String>]) -> String {
    let trials: usize = groups.iter().flat_map(|g| &g.cells).map(|c| c.trials.len()).sum();
    let cells: usize = groups.iter().map(|g| g.cells.len()).sum();
    let mut out = format!(
        "# Sweep report\n\n{} in {} and {}.\n\n{INTRO}",
        count(trials, "trial"),
        count(cells, "cell"),
        count(groups.len(), "group")
    );
    for (group, plots) in groups.iter().zip(plots) {
        out += &format!("\n## {}\n\n", group.title());
        out += &match group.layout() {
            Layout::Race => car_table(group),
            Layout::Table2 => table2::table(group),
            Layout::Lesson => lesson_table(group),
            Layout::StepsToGoal => {
                let reached = if group.env == "mountain-car" { "goal reached" } else { "success" };
                measure_table(group, ("steps to goal", "steps to goal", reached), |s| &s.steps)
            }
            Layout::Balance => {
                measure_table(group, ("total reward (steps upright)", "total reward", "balanced to the end"), |s| {
                    &s.total_reward
                })
            }
        };
        for plot in plots {
            out += &format!("\n![{plot}]({plot})\n");
        }
        if group.layout() == Layout::Lesson {
            out += &lambda::tables(group);
        }
        if group.layout() == Layout::Race && group.cars == Some(4) {
            out += &table1::tables(group);
        }
    }
    out
}

fn row_start(cell: &Cell) -> String {
    format!(
        "| {} | {} | {} | {} |",
        planner_label(&cell.planner),
        cell.split(),
        cell.effective_samples,
        cell.trials.len()
    )
}

/// The cell's name, with its pushes and distance mode when it has them.
fn cell_name(cell: &Cell) -> String {
    let mut name = cell.name.clone();
    if !cell.key.disturb.is_empty() {
        name += &format!(" (disturb {})", cell.key.disturb);
    }
    if !cell.key.distance.is_empty() {
        name += &format!(" ({} distance)", cell.key.distance);
    }
    escape(&name)
}

/// One episode measure per cell, its mean and median, with how often the episode succeeded:
/// MountainCar's steps to the goal, CartPole's total reward. `mean` and `median` head the two
/// columns of `stat`, `success` the rate's.
fn measure_table(
    group: &Group,
    (mean, median, success): (&str, &str, &str),
    stat: impl Fn(&CellStats) -> &Option<Stats>,
) -> String {
    let mut out = format!(
        "| planner | K×L | effective | n | {mean}, mean ± 1.96·SE | {median}, median [95 %] | \
         {success}, k/n (rate [Wilson 95 %]) | cell |\n|---|---|---:|---:|---:|---:|---:|---|\n"
    );
    for cell in &group.cells {
        let s = &cell.stats;
        out += &format!(
            "{} {} | {} | {} | {} |\n",
            row_start(cell),
            mean_ci(stat(s), 1),
            median_ci(stat(s), 1),
            rate(s.success),
            cell_name(cell)
        );
    }
    out
}

/// The 2-D lesson: the cost of the whole episode (−total reward: every hop's landing and
/// effort), the hops it took and how often the flag was reached.
fn lesson_table(group: &Group) -> String {
    let mut out = String::from(
        "| planner | K×L | effective | n | episode cost (−total reward), mean ± 1.96·SE | \
         episode cost, median [95 %] | hops, mean ± 1.96·SE | flag reached, k/n (rate [Wilson 95 %]) | cell |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---|\n",
    );
    let negated = |s: &Option<Stats>| {
        s.as_ref().map(|s| Stats {
            mean: -s.mean,
            ci95_low: -s.ci95_high,
            ci95_high: -s.ci95_low,
            median: -s.median,
            median_ci95_low: -s.median_ci95_high,
            median_ci95_high: -s.median_ci95_low,
            min: -s.max,
            max: -s.min,
            ..*s
        })
    };
    for cell in &group.cells {
        let s = &cell.stats;
        let cost = negated(&s.total_reward);
        out += &format!(
            "{} {} | {} | {} | {} | {} |\n",
            row_start(cell),
            mean_ci(&cost, 1),
            median_ci(&cost, 1),
            mean_ci(&s.steps, 2),
            rate(s.success),
            cell_name(cell)
        );
    }
    out
}

fn car_table(group: &Group) -> String {
    let mut out = String::from(
        "| planner | K×L | effective | n | A: 2 laps within the cap, 0 violations | B: 0 violations to the cap | \
         reward/step, mean ± 1.96·SE | \
         lap-2 time (s), median [95 %] (finished) | mean speed (m/s), mean ± 1.96·SE | cell |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---|\n",
    );
    for cell in &group.cells {
        let s = &cell.stats;
        let lap_2 = match &s.lap_2_time {
            Some(l) => format!("{} ({})", median_ci(&s.lap_2_time, 1), l.n),
            None => "—".into(),
        };
        out += &format!(
            "{} {} | {} | {} | {lap_2} | {} | {} |\n",
            row_start(cell),
            rate(s.success),
            s.zero_violations.map_or("—".into(), rate),
            mean_ci(&s.reward_per_step, 2),
            mean_ci(&s.mean_speed, 2),
            cell_name(cell)
        );
    }
    out
}
