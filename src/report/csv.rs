//! `cells.csv`: one row per cell, every number of the tables in its own column (empty when it does
//! not apply), fixed 6 decimals.

use super::cells::Group;
use super::stats::Rate;
use super::text::fixed;
use crate::experiment::Stats;

const RATES: [&str; 2] = ["success", "zero_violations"];
const STATS: [&str; 4] = ["steps", "reward_per_step", "lap_2_time", "mean_speed"];
const RATE_COLUMNS: [&str; 5] = ["k", "n", "rate", "wilson_low", "wilson_high"];
const STAT_COLUMNS: [&str; 7] = ["n", "mean", "ci95_low", "ci95_high", "median", "median_ci95_low", "median_ci95_high"];

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

fn rate_fields(rate: Option<Rate>) -> Vec<String> {
    match rate {
        Some(r) => {
            let (low, high) = r.interval();
            vec![r.k.to_string(), r.n.to_string(), fixed(r.value(), 6), fixed(low, 6), fixed(high, 6)]
        }
        None => vec![String::new(); RATE_COLUMNS.len()],
    }
}

fn stat_fields(stats: &Option<Stats>) -> Vec<String> {
    match stats {
        Some(s) => {
            let numbers = [s.mean, s.ci95_low, s.ci95_high, s.median, s.median_ci95_low, s.median_ci95_high];
            std::iter::once(s.n.to_string()).chain(numbers.iter().map(|&x| fixed(x, 6))).collect()
        }
        None => vec![String::new(); STAT_COLUMNS.len()],
    }
}

/// The whole `cells.csv`, rows in report order. `success` is the trial's success (MountainCar:
/// goal reached; car racing: reading A), `zero_violations` reading B.
pub(crate) fn cells(groups: &[Group]) -> String {
    let mut header: Vec<String> = [
        "sweep",
        "env",
        "cars",
        "max_steps",
        "cell",
        "disturb",
        "distance",
        "planner",
        "samples",
        "ais_iterations",
        "effective_samples",
        "trials",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for prefix in RATES {
        header.extend(RATE_COLUMNS.iter().map(|c| format!("{prefix}_{c}")));
    }
    for prefix in STATS {
        header.extend(STAT_COLUMNS.iter().map(|c| format!("{prefix}_{c}")));
    }
    header.push("settings".into());
    let mut out = header.join(",") + "\n";
    for group in groups {
        for cell in &group.cells {
            let s = &cell.stats;
            let mut row = vec![
                group.sweep.clone(),
                group.env.clone(),
                group.cars.map_or(String::new(), |c| c.to_string()),
                group.max_steps.to_string(),
                cell.name.clone(),
                cell.key.disturb.clone(),
                cell.key.distance.clone(),
                cell.planner.clone(),
                cell.samples.to_string(),
                cell.ais_iterations.to_string(),
                cell.effective_samples.to_string(),
                cell.trials.len().to_string(),
            ];
            row.extend(rate_fields(Some(s.success)));
            row.extend(rate_fields(s.zero_violations));
            for stats in [&s.steps, &s.reward_per_step, &s.lap_2_time, &s.mean_speed] {
                row.extend(stat_fields(stats));
            }
            row.push(cell.key.settings.clone());
            out += &(row.iter().map(|f| field(f)).collect::<Vec<_>>().join(",") + "\n");
        }
    }
    out
}
