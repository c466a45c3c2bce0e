//! The λ test of a 2-D lesson group: episode cost against λ for every method, each method at its
//! own best (λ, λ_ais), and the verdicts against MPPI at its best; only for groups that vary λ.

use super::cells::{planner_label, Cell, Group};
use super::text::fixed;
use crate::experiment::Stats;
use crate::settings::Method;

/// One method's cells at one split (and all other settings) that differ only in λ and λ_ais.
pub(crate) struct Row<'a> {
    pub planner: String,
    pub split: String,
    pub effective: u64,
    /// λ_ais of this row when the method reads it.
    pub lambda_ais: Option<f64>,
    /// (λ, cell), by λ.
    pub cells: Vec<(f64, &'a Cell)>,
}

/// The episode cost (−total reward) of a cell: (mean, half-width of its 95 % interval, n).
pub(crate) fn cost(cell: &Cell) -> Option<(f64, f64, usize)> {
    cell.stats.total_reward.as_ref().map(|s: &Stats| (-s.mean, s.ci95_high - s.mean, s.n))
}

/// The group's cells as rows (planner, split, λ_ais if read, other settings), in the group's
/// order; rows that hold one λ only are left out.
pub(crate) fn rows(group: &Group) -> Vec<Row<'_>> {
    let mut rows: Vec<(String, Row)> = Vec::new();
    for cell in &group.cells {
        // The cell's settings without λ (and λ_ais where the method does not read it) key its row.
        let Ok(serde_json::Value::Object(mut rest)) = serde_json::from_str(&cell.key.settings) else { continue };
        let Some(lambda) = rest.remove("lambda").and_then(|v| v.as_f64()) else { continue };
        let reads_ais = Method::parse(&cell.planner).is_ok_and(|m| m.uses("lambda_ais"));
        let lambda_ais = if reads_ais {
            rest.get("lambda_ais").and_then(|v| v.as_f64())
        } else {
            rest.remove("lambda_ais");
            None
        };
        let key = format!("{} {} {}", serde_json::Value::Object(rest), cell.key.disturb, cell.key.distance);
        match rows.iter_mut().find(|(k, _)| *k == key) {
            Some((_, row)) => row.cells.push((lambda, cell)),
            None => rows.push((
                key,
                Row {
                    planner: cell.planner.clone(),
                    split: cell.split(),
                    effective: cell.effective_samples,
                    lambda_ais,
                    cells: vec![(lambda, cell)],
                },
            )),
        }
    }
    let mut out: Vec<Row> = rows.into_iter().map(|(_, r)| r).filter(|r| r.cells.len() > 1).collect();
    for r in &mut out {
        r.cells.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out.sort_by(|a, b| {
        (super::cells::planner_rank(&a.planner), a.effective, a.lambda_ais.unwrap_or(0.0))
            .partial_cmp(&(super::cells::planner_rank(&b.planner), b.effective, b.lambda_ais.unwrap_or(0.0)))
            .unwrap()
    });
    out
}

impl Row<'_> {
    /// The row's label: "μ-AIS 40×5, λ_ais 10".
    pub fn label(&self) -> String {
        let mut label = format!("{} {}", planner_label(&self.planner), self.split);
        if let Some(l) = self.lambda_ais {
            label += &format!(", λ_ais {l}");
        }
        label
    }

    /// The cheapest (λ, cell) of the row by mean cost.
    pub fn best(&self) -> Option<(f64, &Cell)> {
        self.cells
            .iter()
            .filter_map(|&(l, c)| cost(c).map(|m| (l, c, m.0)))
            .min_by(|a, b| a.2.total_cmp(&b.2))
            .map(|(l, c, _)| (l, c))
    }
}

/// Each method (planner and split) at its own cheapest (λ, λ_ais): (label, λ, λ_ais, cell).
pub(crate) fn own_best<'a>(rows: &'a [Row<'a>]) -> Vec<(String, f64, Option<f64>, &'a Cell)> {
    let mut best: Vec<(String, f64, Option<f64>, &Cell)> = Vec::new();
    for row in rows {
        let Some((lambda, cell)) = row.best() else { continue };
        let name = format!("{} {}", planner_label(&row.planner), row.split);
        match best.iter_mut().find(|b| b.0 == name) {
            Some(b) if cost(cell).unwrap().0 < cost(b.3).unwrap().0 => *b = (name, lambda, row.lambda_ais, cell),
            Some(_) => {}
            None => best.push((name, lambda, row.lambda_ais, cell)),
        }
    }
    best
}

/// "419.5 ± 3.9".
fn shown(cell: &Cell) -> String {
    cost(cell).map_or("—".into(), |(m, h, _)| format!("{} ± {}", fixed(m, 1), fixed(h, 1)))
}

/// The markdown section, or nothing when no row varies λ.
pub(crate) fn tables(group: &Group) -> String {
    let rows = rows(group);
    if rows.is_empty() {
        return String::new();
    }
    let mut lambdas: Vec<f64> = rows.iter().flat_map(|r| r.cells.iter().map(|c| c.0)).collect();
    lambdas.sort_by(f64::total_cmp);
    lambdas.dedup();
    let mut out = String::from(
        "\n### Episode cost against λ (lower is better)\n\n\
         Mean ± 1.96·SE over each cell's trials; every row at every λ is a common-λ comparison. \
         **Bold**: the row's cheapest λ.\n\n| method | effective |",
    );
    for l in &lambdas {
        out += &format!(" λ = {l} |");
    }
    out += "\n|---|---:|";
    out += &"---:|".repeat(lambdas.len());
    out += "\n";
    for row in &rows {
        let best = row.best().map(|b| b.0);
        out += &format!("| {} | {} |", row.label(), row.effective);
        for l in &lambdas {
            let text = match row.cells.iter().find(|c| c.0 == *l) {
                Some((_, c)) if Some(*l) == best => format!("**{}**", shown(c)),
                Some((_, c)) => shown(c),
                None => "—".into(),
            };
            out += &format!(" {text} |");
        }
        out += "\n";
    }
    let best = own_best(&rows);
    let mppi = best.iter().filter(|b| b.3.planner == "mppi").min_by_key(|b| b.3.effective_samples);
    out += "\n### Each method at its own best λ (and λ_ais)\n\n\
            The cheapest cell of each method over the λ (and λ_ais) grid, chosen on the same trials it is \
            reported on. \"Against MPPI\": the difference of mean costs from MPPI at the smallest budget, \
            each at its own best, and whether the two intervals are apart.\n\n\
            | method | effective | best λ | best λ_ais | episode cost | against MPPI at its best |\n\
            |---|---:|---:|---:|---:|---|\n";
    for (name, lambda, lambda_ais, cell) in &best {
        let verdict = match (mppi, cost(cell)) {
            (Some(m), Some((c, h, _))) if !std::ptr::eq(m.3, *cell) => {
                let (mc, mh, _) = cost(m.3).unwrap();
                let apart = c + h < mc - mh || mc + mh < c - h;
                let word = if !apart {
                    "intervals overlap"
                } else if c < mc {
                    "cheaper, apart"
                } else {
                    "dearer, apart"
                };
                let sign = if c >= mc { "+" } else { "" };
                format!("{sign}{} ({word})", fixed(c - mc, 1))
            }
            _ => "—".into(),
        };
        out += &format!(
            "| {name} | {} | {lambda} | {} | {} | {verdict} |\n",
            cell.effective_samples,
            lambda_ais.map_or("—".into(), |l| l.to_string()),
            shown(cell)
        );
    }
    out
}
