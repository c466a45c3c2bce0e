//! A MuJoCo group (HalfCheetah or Ant) in the layout of the paper's Table II: total reward by
//! effective samples, MPPI beside MPOPI-CE, each with the paper's value and a verdict.

use super::cells::{Cell, Group};
use super::text::{escape, fixed};
use crate::experiment::Stats;

/// One budget of Table II: (effective samples, MPPI (mean, ±), MPOPI-CE (mean, ±)).
type PaperRow = (u64, (f64, f64), (f64, f64));

/// Table II of Asmar et al. (ICRA 2023): mean total reward ± 1.96·s/√n over 10 trials of 250
/// steps, by effective samples: (effective, MPPI, MPOPI-CE), for HalfCheetah-v4 then Ant-v4.
const PAPER: [(&str, [PaperRow; 5]); 2] = [
    (
        "half-cheetah",
        [
            (250, (1554.0, 224.0), (2154.0, 223.0)),
            (500, (1973.0, 162.0), (2771.0, 183.0)),
            (1000, (2071.0, 103.0), (3358.0, 328.0)),
            (1500, (2192.0, 197.0), (3798.0, 140.0)),
            (3000, (2440.0, 108.0), (4737.0, 315.0)),
        ],
    ),
    (
        "ant",
        [
            (250, (1444.0, 92.0), (1711.0, 161.0)),
            (500, (1635.0, 147.0), (1839.0, 93.0)),
            (1000, (1814.0, 100.0), (2197.0, 89.0)),
            (1500, (1946.0, 131.0), (2251.0, 77.0)),
            (3000, (2180.0, 95.0), (2417.0, 114.0)),
        ],
    ),
];

/// The table's note, with the group's episode length (250 in the paper; the reference's loop
/// runs 251).
fn note(max_steps: u64) -> String {
    format!(
        "Total reward of a {max_steps}-step episode, mean ± 1.96·s/√n (n trials), as the paper's Table II \
(Asmar et al., ICRA 2023: 10 trials, MPPI with K = K·L against MPOPI-CE with its (K, L)). \"overlaps\": our \
interval and the paper's share a value. CE against MPPI: the difference of means, and whether the two \
intervals are apart. — : not measured.\n"
    )
}

const ANT_500: &str =
    "The paper prints Ant CE at 500 as 1839 ± 93; the mean of its logs is 1869.3 (a typo, probably).\n";

/// Mean ± half-width of a cell's total reward, if it has trials.
fn total(cell: Option<&Cell>) -> Option<&Stats> {
    cell.and_then(|c| c.stats.total_reward.as_ref())
}

/// "2154 ± 223 (n = 10)".
fn shown(s: &Stats) -> String {
    format!("{} ± {} (n = {})", fixed(s.mean, 0), fixed(s.mean - s.ci95_low, 0), s.n)
}

/// Whether our interval and the paper's (mean, half-width) share a value (no verdict from one
/// trial: its interval has no width).
fn overlaps(s: &Stats, (mean, half): (f64, f64)) -> &'static str {
    if s.n < 2 {
        "one trial: no interval yet"
    } else if s.ci95_low <= mean + half && mean - half <= s.ci95_high {
        "overlaps"
    } else if s.mean > mean {
        "above"
    } else {
        "below"
    }
}

/// How CE compares with MPPI at one budget (no verdict until both have two trials).
fn verdict(mppi: &Stats, ce: &Stats) -> String {
    let diff = ce.mean - mppi.mean;
    let apart = if mppi.n < 2 || ce.n < 2 {
        "too few trials for intervals"
    } else if ce.ci95_low > mppi.ci95_high {
        "CE better, intervals apart"
    } else if mppi.ci95_low > ce.ci95_high {
        "MPPI better, intervals apart"
    } else {
        "intervals overlap"
    };
    let sign = if diff >= 0.0 { "+" } else { "−" };
    format!("{sign}{} ({apart})", fixed(diff.abs(), 0))
}

/// The Table II layout of one MuJoCo group, then one row per cell with its other outcomes.
pub(crate) fn table(group: &Group) -> String {
    let paper = PAPER.iter().find(|(env, _)| *env == group.env).map(|(_, rows)| rows);
    let ant = if group.env == "ant" { ANT_500 } else { "" };
    let mut out = format!(
        "{}{ant}\n| effective | MPPI | paper MPPI | MPOPI-CE | paper CE | CE − MPPI |\n|---:|---|---|---|---|---|\n",
        note(group.max_steps)
    );
    let mut budgets: Vec<u64> = group.cells.iter().map(|c| c.effective_samples).collect();
    budgets.extend(paper.into_iter().flatten().map(|(e, _, _)| *e));
    budgets.sort();
    budgets.dedup();
    for effective in budgets {
        let find =
            |planner: &str| group.cells.iter().find(|c| c.planner == planner && c.effective_samples == effective);
        let (mppi, ce) = (find("mppi"), find("ce"));
        let row = paper.and_then(|rows| rows.iter().find(|(e, _, _)| *e == effective));
        let entry = |cell: Option<&Cell>, paper: Option<(f64, f64)>| match (total(cell), paper) {
            (Some(s), Some(p)) => {
                format!("{}: {}, {}", cell.map_or(String::new(), |c| c.split()), shown(s), overlaps(s, p))
            }
            (Some(s), None) => format!("{}: {}", cell.map_or(String::new(), |c| c.split()), shown(s)),
            (None, _) => "—".into(),
        };
        let paper_text =
            |p: Option<(f64, f64)>| p.map_or("—".into(), |(m, h)| format!("{} ± {}", fixed(m, 0), fixed(h, 0)));
        let (p_mppi, p_ce) = (row.map(|r| r.1), row.map(|r| r.2));
        let compare = match (total(mppi), total(ce)) {
            (Some(m), Some(c)) => verdict(m, c),
            _ => "—".into(),
        };
        out += &format!(
            "| {effective} | {} | {} | {} | {} | {compare} |\n",
            entry(mppi, p_mppi),
            paper_text(p_mppi),
            entry(ce, p_ce),
            paper_text(p_ce)
        );
    }
    out += "\n| planner | K×L | effective | n | total reward, median [95 %] | forward distance (m), mean ± 1.96·SE | \
            healthy every step | cell |\n|---|---|---:|---:|---:|---:|---:|---|\n";
    for cell in &group.cells {
        let distance = Stats::of(&cell.trials.iter().filter_map(|t| t.number("forward_distance")).collect::<Vec<_>>());
        let median = total(Some(cell)).map_or("—".into(), |s| {
            format!("{} [{}, {}]", fixed(s.median, 0), fixed(s.median_ci95_low, 0), fixed(s.median_ci95_high, 0))
        });
        out += &format!(
            "| {} | {} | {} | {} | {median} | {} | {}/{} | {} |\n",
            if cell.planner == "ce" { "MPOPI-CE" } else { super::cells::planner_label(&cell.planner) },
            cell.split(),
            cell.effective_samples,
            cell.trials.len(),
            distance.map_or("—".into(), |d| format!("{} ± {}", fixed(d.mean, 1), fixed(d.mean - d.ci95_low, 1))),
            cell.stats.success.k,
            cell.stats.success.n,
            escape(&cell.name),
        );
    }
    out
}
