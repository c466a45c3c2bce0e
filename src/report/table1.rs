//! The 4-car results in the layout of the paper's Table I (rows: effective samples, columns: the six
//! planners), once per reading, with the paper's value beside each entry.

use super::cells::{Cell, Group};
use super::stats::Rate;
use super::text::{fixed, rate};
use crate::settings::METHODS;

/// Table I of Asmar et al., "Model Predictive Optimized Path Integral Strategies" (ICRA 2023):
/// 4-car completion rate with zero violations, 25 trials per entry, by effective samples, in the
/// order of [`METHODS`] (MPPI, μ-AIS, μΣ-AIS, PMC, CE, CMA).
const PAPER: [(u64, [f64; 6]); 5] = [
    (750, [0.67, 0.96, 0.88, 0.80, 1.00, 0.96]),
    (1125, [0.84, 1.00, 0.88, 0.84, 1.00, 1.00]),
    (1500, [0.88, 1.00, 0.96, 0.96, 1.00, 1.00]),
    (1875, [0.88, 1.00, 1.00, 1.00, 1.00, 1.00]),
    (2250, [0.96, 1.00, 1.00, 1.00, 1.00, 1.00]),
];

const NOTE: &str = "Each entry: every K×L split measured, k/n (rate [Wilson 95 %]), then the paper's \
Table I value (Asmar et al., ICRA 2023: 4-car completion rate with zero violations, 25 trials \
each; its MPPI 0.67 at 750 is not a multiple of 1/25, probably 0.68 = 17/25). — : not measured.\n";

/// The count one table shows for a cell (None: not judged).
type Reading = fn(&Cell) -> Option<Rate>;

/// Both Table I layouts of a 4-car group: reading A (2 laps, zero violations), reading B (zero
/// violations to the cap).
pub(crate) fn tables(group: &Group) -> String {
    let mut out = String::new();
    let readings: [(&str, Reading); 2] = [
        ("A: 2 laps within the cap, zero violations", |c| Some(c.stats.success)),
        ("B: zero violations to the cap", |c| c.stats.zero_violations),
    ];
    for (title, reading) in readings {
        out += &format!("\n### Table I layout, reading {title}\n\n{NOTE}\n| effective |");
        for label in METHODS.map(|m| m.short) {
            out += &format!(" {label} |");
        }
        out += "\n|---:|";
        out += &"---|".repeat(METHODS.len());
        out += "\n";
        let mut rows: Vec<u64> = group.cells.iter().map(|c| c.effective_samples).collect();
        rows.extend(PAPER.iter().map(|(effective, _)| *effective));
        rows.sort();
        rows.dedup();
        for effective in rows {
            out += &format!("| {effective} |");
            for (column, planner) in METHODS.map(|m| m.name).iter().enumerate() {
                let measured: Vec<String> = group
                    .cells
                    .iter()
                    .filter(|c| c.planner == *planner && c.effective_samples == effective)
                    .filter_map(|c| reading(c).map(|r| format!("{}: {}", c.split(), rate(r))))
                    .collect();
                let mut entry = if measured.is_empty() { "—".to_string() } else { measured.join(" · ") };
                if let Some((_, paper)) = PAPER.iter().find(|(e, _)| *e == effective) {
                    entry += &format!("; paper {}", fixed(paper[column], 2));
                }
                out += &format!(" {entry} |");
            }
            out += "\n";
        }
    }
    out
}
