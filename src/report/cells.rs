//! Trials into cells, cells into groups (env, cars, max_steps, sweep), both in report order.

use super::load::Trial;
use super::stats::CellStats;
use crate::settings::Method;
use crate::settings::METHODS;
use crate::sweep::CellKey;
use crate::world::Layout;
use crate::world::{WorldOptions, WorldSpec};
use serde_json::Value;
use std::collections::BTreeMap;

/// Position of a planner in the core's table, the paper's order (unknown names after the known ones).
pub(crate) fn planner_rank(planner: &str) -> usize {
    METHODS.iter().position(|m| m.name == planner).unwrap_or(METHODS.len())
}

/// The paper's label of a planner (an unknown name as it is).
pub(crate) fn planner_label(planner: &str) -> &str {
    METHODS.iter().find(|m| m.name == planner).map_or(planner, |m| m.short)
}

/// The trials of one cell and their statistics.
pub(crate) struct Cell {
    pub key: CellKey,
    /// The cell's name (the first in sort order if its trials name several).
    pub name: String,
    pub planner: String,
    pub samples: u64,
    pub ais_iterations: u64,
    pub effective_samples: u64,
    /// Sorted by seed.
    pub trials: Vec<Trial>,
    pub stats: CellStats,
}

impl Cell {
    /// "K×L", e.g. "150×5" (MPPI: "750×1").
    pub fn split(&self) -> String {
        format!("{}×{}", self.samples, self.ais_iterations)
    }

    /// The settings without K, L and the method: cells of one planner that differ only in their
    /// split share it (one plotted line per planner, K and variant).
    pub fn variant(&self) -> String {
        let mut settings: serde_json::Value = serde_json::from_str(&self.key.settings).unwrap_or_default();
        if let Some(map) = settings.as_object_mut() {
            for field in ["samples", "ais_iterations", "method"] {
                map.remove(field);
            }
        }
        format!("{settings} {} {}", self.key.disturb, self.key.distance)
    }
}

/// The cells of one (env, cars, max_steps, sweep), sorted by planner order, K, K·L.
pub(crate) struct Group {
    pub env: String,
    pub cars: Option<u64>,
    pub max_steps: u64,
    pub sweep: String,
    pub cells: Vec<Cell>,
}

impl Group {
    /// The report layout of the group's world, which decides its table and plot (a world the
    /// registry does not know is read as one of steps to a goal).
    pub fn layout(&self) -> Layout {
        crate::world::info(&self.env).map_or(Layout::StepsToGoal, |w| w.layout)
    }

    /// "car-racing · 4 cars · cap 2500 steps · sweep table1-cars-4".
    pub fn title(&self) -> String {
        let mut title = self.env.clone();
        if let Some(cars) = self.cars.filter(|_| self.layout() == Layout::Race) {
            title += &format!(" · {cars} car{}", if cars == 1 { "" } else { "s" });
        }
        title += &format!(" · cap {} steps", self.max_steps);
        if !self.sweep.is_empty() {
            title += &format!(" · sweep {}", self.sweep);
        }
        for d in self.departures() {
            title += &format!(" · DEPARTS from the reference: {d}");
        }
        title
    }

    /// The settings of the group's cells that differ from the reference's defaults of their world
    /// and method (beyond K and L, which a sweep varies by design; only settings the method
    /// uses), as "lambda_ais = 1000 (reference 20)", one each, sorted.
    pub fn departures(&self) -> Vec<String> {
        let mut out = std::collections::BTreeSet::new();
        for cell in &self.cells {
            let Ok(method) = Method::parse(&cell.planner) else { continue };
            let options = WorldOptions {
                cars: crate::world::info(&self.env).ok().and_then(|w| w.cars).and(self.cars.map(|c| c as usize)),
                ..WorldOptions::default()
            };
            let Ok(spec) = WorldSpec::new(&self.env, &options) else { continue };
            let reference = serde_json::to_value(spec.defaults(method)).expect("settings serialise");
            let Ok(Value::Object(given)) = serde_json::from_str::<Value>(&cell.key.settings) else { continue };
            for (name, value) in &given {
                if ["samples", "ais_iterations", "method"].contains(&name.as_str()) || !method.uses(name) {
                    continue;
                }
                if reference.get(name) != Some(value) {
                    let was = reference.get(name).map_or("none".to_string(), Value::to_string);
                    out.insert(format!("{name} = {value} (reference {was})"));
                }
            }
        }
        out.into_iter().collect()
    }
}

/// (environment rank, env, cars, max_steps, sweep): the order of groups in the report.
type GroupKey = (usize, String, Option<u64>, u64, String);

/// Groups the loaded trials: MountainCar first, then car racing, then other environments, each by
/// cars, step cap and sweep name. A cell whose trials name several sweeps joins the first name.
pub(crate) fn groups(trials: BTreeMap<(CellKey, u64), Trial>, warnings: &mut Vec<String>) -> Vec<Group> {
    let mut by_cell: BTreeMap<CellKey, Vec<Trial>> = BTreeMap::new();
    for ((key, _seed), trial) in trials {
        by_cell.entry(key).or_default().push(trial);
    }
    let mut by_group: BTreeMap<GroupKey, Vec<Cell>> = BTreeMap::new();
    for (key, trials) in by_cell {
        let names = distinct(trials.iter().map(|t| t.cell.as_str()));
        let sweeps = distinct(trials.iter().map(|t| t.sweep.as_str()));
        if names.len() > 1 {
            super::warn(
                warnings,
                format!("one cell's trials are named {}; reported as {}", names.join(", "), names[0]),
            );
        }
        if sweeps.len() > 1 {
            super::warn(
                warnings,
                format!("cell {} is in sweeps {}; reported under {}", names[0], sweeps.join(", "), sweeps[0]),
            );
        }
        let sweep = sweeps[0].to_string();
        let first = &trials[0];
        let cell = Cell {
            name: names[0].to_string(),
            planner: first.planner.clone(),
            samples: first.samples,
            ais_iterations: first.ais_iterations,
            effective_samples: first.effective_samples,
            stats: CellStats::of(&trials),
            key,
            trials,
        };
        let env_rank = ["mountain-car", "car-racing"].iter().position(|e| *e == cell.key.env).unwrap_or(2);
        let group = (env_rank, cell.key.env.clone(), cell.key.cars, cell.key.max_steps, sweep);
        by_group.entry(group).or_default().push(cell);
    }
    by_group
        .into_iter()
        .map(|((_, env, cars, max_steps, sweep), mut cells)| {
            cells.sort_by(|a, b| {
                (planner_rank(&a.planner), &a.planner, a.samples, a.effective_samples, &a.name, &a.key).cmp(&(
                    planner_rank(&b.planner),
                    &b.planner,
                    b.samples,
                    b.effective_samples,
                    &b.name,
                    &b.key,
                ))
            });
            Group { env, cars, max_steps, sweep, cells }
        })
        .collect()
}

/// The distinct values, sorted.
fn distinct<'a>(values: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut v: Vec<&str> = values.collect();
    v.sort();
    v.dedup();
    v
}
