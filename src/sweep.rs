//! Sweeps: many cells (a world and planner settings) × many seeded trials, one JSON line per
//! finished trial, resumable and shardable, so the paper's figures can be rerun on one machine
//! or a cluster and merged by `mpopi report` (native only: it writes files and uses threads).
//!
//! A [`Spec`] lists cells in the CLI's own terms (`mpopi run` flag names); [`preset`] builds the
//! paper's experiments. Trials are ordered trial-major (trial 0 of every cell, then trial 1, …),
//! so a sweep stopped early, or a shard, covers every cell evenly. A trial is identified by its
//! cell's world and settings and its seed: a rerun skips every trial already in the folder.

use crate::budget::{self, Limits};
use crate::covariance::CovEstimator;
use crate::disturb::Schedule;
use crate::env::mujoco::Robot;
use crate::env::Metric;
use crate::experiment::{run_trial_disturbed, trial_seed, TrialResult};
use crate::settings::{Method, PlannerSettings};
use crate::world::{Target, WorldOptions, WorldSpec};
use serde::{Deserialize, Serialize};
use serde_json::{json, Map, Value};
use std::collections::HashSet;
use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// One cell as written in a spec file: the world and the `mpopi run` flags (unset ones keep the
/// reference's defaults for that world). Its planner fields are the rows of
/// [`PARAMS`](crate::settings::PARAMS), each under its flag's name (tests/params.rs checks each is read).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub struct CellSpec {
    /// A name for the cell; default `<world>-<planner>-<K>x<L>` (e.g. `cars4-ce-150x5`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// The world: a name of the registry ([`crate::world::WORLDS`]).
    pub env: String,
    /// Cars raced together (car racing only; default 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cars: Option<usize>,
    /// `mppi`, `mu`, `mu-sigma`, `pmc`, `ce` or `cma`.
    pub planner: String,
    /// K: samples per batch.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    /// L: batches per control step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
    /// T: control steps planned ahead.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub horizon: Option<usize>,
    /// λ of the final weights.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda: Option<f64>,
    /// λ_ais of μ-AIS, μΣ-AIS and PMC.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda_ais: Option<f64>,
    /// α, the control-cost decoupling.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Action standard deviations: one value, one per channel, or one per car's channels.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma: Option<Vec<f64>>,
    /// Fraction of samples CE and CMA-ES keep as elites.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub elite_fraction: Option<f64>,
    /// CE's covariance estimator (`mle`, `lw`, `ss`, `rblw`, `oas`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cov_estimator: Option<String>,
    /// CMA-ES's initial step size σ₀.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cma_sigma: Option<f64>,
    /// Anytime budget of rollouts per control step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_rollouts: Option<usize>,
    /// Episode cap in control steps (worlds whose cap is settable; the world's default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<usize>,
    /// Distance from the centre line: `exact` (the dense line; default) or `coarse` (the
    /// reference's 48-point chord approximation, which the paper's runs used). Car racing only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distance: Option<String>,
    /// Where the rocks are, `x,y/x,y/x,y` (the 2-D lesson only; default: one inside each bend).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rocks: Option<String>,
    /// Pushes, `STEP:kick:VALUE[,...]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub disturb: Option<String>,
    /// Trials of this cell, if not the spec's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trials: Option<usize>,
}

pub use crate::world::{World, MUJOCO_MISSING};

/// Every environment name the CLI and spec files accept.
pub fn environments() -> String {
    crate::world::names()
}

/// A cell ready to run: its name, world, validated settings and pushes.
#[derive(Clone, Debug)]
pub struct Cell {
    /// The cell's name (unique within a spec).
    pub id: String,
    /// The world, with its cap.
    pub world: World,
    /// Validated planner settings.
    pub settings: PlannerSettings,
    /// Pushes applied in every trial.
    pub schedule: Schedule,
    /// Trials this cell runs.
    pub trials: usize,
}

impl CellSpec {
    /// Builds the world and settings: the reference's defaults with this spec's values on top,
    /// validated and checked against the native resource limits ([`WorldSpec::check_run`](crate::world::WorldSpec::check_run), the path
    /// the page's configurations take too). `trials` is the spec's count.
    pub fn build(&self, trials: usize) -> Result<Cell, String> {
        let method = Method::parse(&self.planner)?;
        let rocks = self.rocks.as_deref().map(crate::world::parse_rocks).transpose()?;
        let options =
            WorldOptions { cars: self.cars, max_steps: self.max_steps, distance: self.distance.clone(), rocks };
        let spec = WorldSpec::new(&self.env, &options)?;
        let settings = self.apply(&spec, spec.defaults(method))?;
        let schedule = spec.check_run(&settings, self.disturb.as_deref().unwrap_or(""), Target::Native)?;
        let world = spec.build()?;
        let variant = match world.variant() {
            "" => String::new(),
            v => format!("-{v}"),
        };
        let id = self.id.clone().unwrap_or_else(|| {
            format!("{}-{}-{}x{}{variant}", spec.tag(), method.name(), settings.samples, settings.ais_iterations)
        });
        Ok(Cell { id, world, settings, schedule, trials: self.trials.unwrap_or(trials) })
    }

    /// The planner settings with this spec's values applied on top of `s`.
    fn apply(&self, world: &WorldSpec, mut s: PlannerSettings) -> Result<PlannerSettings, String> {
        s.samples = self.samples.unwrap_or(s.samples);
        s.ais_iterations = self.iterations.unwrap_or(s.ais_iterations);
        s.horizon = self.horizon.unwrap_or(s.horizon);
        s.lambda = self.lambda.unwrap_or(s.lambda);
        s.lambda_ais = self.lambda_ais.unwrap_or(s.lambda_ais);
        s.alpha = self.alpha.unwrap_or(s.alpha);
        s.elite_fraction = self.elite_fraction.unwrap_or(s.elite_fraction);
        s.cma_sigma = self.cma_sigma.unwrap_or(s.cma_sigma);
        s.max_rollouts = self.max_rollouts.or(s.max_rollouts);
        if let Some(v) = &self.cov_estimator {
            s.cov_estimator = CovEstimator::parse(v)?;
        }
        if let Some(stds) = &self.sigma {
            s.action_std = world.action_std(stds).map_err(|e| format!("--sigma: {}", e.message))?;
        }
        Ok(s)
    }
}

impl Cell {
    /// What identifies this cell's trials across runs and shards (see [`CellKey`]).
    pub fn key(&self) -> CellKey {
        CellKey {
            env: self.world.name().to_string(),
            cars: Some(self.world.cars() as u64),
            max_steps: self.world.max_steps() as u64,
            settings: canonical(&settings_value(&self.settings)),
            disturb: self.schedule.to_string(),
            distance: self.world.variant().to_string(),
            rocks: self.world.spec().options.rocks.as_ref().map_or(String::new(), crate::world::rocks_text),
            world_version: u64::from(self.world.info().version),
        }
    }

    /// The cell's [`CellKey`] as the JSON fields every trial line starts with.
    pub fn identity(&self) -> Value {
        self.key().fields()
    }

    /// Estimated single-thread seconds of one trial that runs to the cap (for the progress bar's ETA).
    pub fn trial_cost(&self) -> f64 {
        if let Some(robot) = Robot::parse(self.world.name()) {
            let rollout_steps = (self.settings.effective_samples() * self.settings.horizon) as f64;
            return rollout_steps * robot.seconds_per_step() * self.world.max_steps() as f64;
        }
        let r = budget::estimate(&self.settings, &self.world.spec().shape(Target::Native, false));
        r.step_seconds(&Limits::NATIVE) * self.world.max_steps() as f64
    }

    /// The JSON line of one finished trial: the sweep, the crate version, the cell's full
    /// settings, the outcome and every metric, and the trial's wall time.
    pub fn trial_record(&self, sweep: &str, r: &TrialResult, wall_seconds: f64) -> Value {
        let mut o = self.identity();
        let s = &self.settings;
        o["type"] = json!("trial");
        o["sweep"] = json!(sweep);
        o["version"] = json!(env!("CARGO_PKG_VERSION"));
        o["cell"] = json!(self.id);
        o["planner"] = json!(s.method.name());
        o["samples"] = json!(s.samples);
        o["ais_iterations"] = json!(s.ais_iterations);
        o["effective_samples"] = json!(s.effective_samples());
        for (k, v) in trial_fields(r) {
            o[k] = v;
        }
        o["wall_seconds"] = json!((wall_seconds * 1e3).round() / 1e3);
        o
    }
}

/// The settings as JSON, floats exactly (serde_json's float round trip is on).
fn settings_value(s: &PlannerSettings) -> Value {
    serde_json::to_value(s).expect("settings serialise")
}

/// The outcome fields of a trial, as `mpopi run --json` prints them.
pub fn trial_fields(r: &TrialResult) -> Vec<(&'static str, Value)> {
    let mut v = vec![
        ("trial", json!(r.trial)),
        ("seed", json!(r.seed)),
        ("total_reward", json!(r.total_reward)),
        ("steps", json!(r.steps)),
        ("reward_per_step", json!(r.reward_per_step)),
        ("success", json!(r.success)),
        ("digest", json!(format!("{:016x}", r.digest))),
    ];
    v.extend(r.metrics.iter().map(|Metric { name, value }| (*name, json!(value))));
    v
}

/// A sweep: a name, the run seed (trial i uses seed + i), the trials per cell and the cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// The sweep's name (written into every line).
    pub name: String,
    /// What the sweep measures, in a sentence.
    #[serde(default)]
    pub description: String,
    /// Run seed: trial i of every cell uses seed + i.
    #[serde(default = "one")]
    pub seed: u64,
    /// Trials per cell (a cell may set its own).
    pub trials: usize,
    /// The cells.
    pub cells: Vec<CellSpec>,
}

fn one() -> u64 {
    1
}

/// Which cells and how many trials of a spec to run.
#[derive(Clone, Debug, Default)]
pub struct Selection {
    /// Only these planners (empty: all).
    pub planners: Vec<String>,
    /// Only these effective sample counts K·L (empty: all).
    pub effective: Vec<usize>,
    /// At most this many trials per cell.
    pub max_trials: Option<usize>,
}

/// One trial to run: a cell (index into the built cells) and a trial index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Job {
    /// Index of the cell.
    pub cell: usize,
    /// Trial index within the cell (its seed is the spec's seed + trial).
    pub trial: usize,
}

/// Shard `index` of `count` (1-based): every `count`-th job, starting at job `index − 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1 … count.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parses `I/N` with 1 ≤ I ≤ N.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("invalid shard: got \"{text}\", expected I/N with 1 ≤ I ≤ N (e.g. 3/16)");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) =
            (i.trim().parse::<usize>().map_err(|_| bad())?, n.trim().parse::<usize>().map_err(|_| bad())?);
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// The output file of this shard in a sweep folder.
    pub fn file_name(&self) -> String {
        if *self == Shard::ALL {
            "trials.jsonl".into()
        } else {
            format!("shard-{}-of-{}.jsonl", self.index, self.count)
        }
    }
}

impl Spec {
    /// Reads a spec file (JSON).
    pub fn read(path: &Path) -> Result<Spec, String> {
        let text = fs::read_to_string(path).map_err(|e| format!("cannot read spec {}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("spec {}: {e}", path.display()))
    }

    /// Builds every selected cell; errors name the cell. Cell names must be unique.
    pub fn cells(&self, sel: &Selection) -> Result<Vec<Cell>, String> {
        let mut cells: Vec<Cell> = Vec::new();
        for (i, c) in self.cells.iter().enumerate() {
            let mut cell = c
                .build(self.trials)
                .map_err(|e| format!("cell {} ({}): {e}", i + 1, c.id.as_deref().unwrap_or(&c.planner)))?;
            if cells.iter().any(|o| o.id == cell.id) {
                return Err(format!("cell {}: the name '{}' is used twice; give one an \"id\"", i + 1, cell.id));
            }
            if !sel.planners.is_empty() && !sel.planners.iter().any(|p| p == cell.settings.method.name()) {
                continue;
            }
            if !sel.effective.is_empty() && !sel.effective.contains(&cell.settings.effective_samples()) {
                continue;
            }
            if let Some(m) = sel.max_trials {
                cell.trials = cell.trials.min(m);
            }
            cells.push(cell);
        }
        if cells.is_empty() {
            return Err("no cell of the sweep matches the selection".into());
        }
        Ok(cells)
    }
}

/// Every job of `cells`, trial-major (trial 0 of every cell first), then this shard's share.
pub fn jobs(cells: &[Cell], shard: Shard) -> Vec<Job> {
    let most = cells.iter().map(|c| c.trials).max().unwrap_or(0);
    let all = (0..most)
        .flat_map(|t| (0..cells.len()).filter(move |&c| t < cells[c].trials).map(move |c| Job { cell: c, trial: t }));
    all.enumerate().filter(|(i, _)| i % shard.count == shard.index - 1).map(|(_, j)| j).collect()
}

/// What identifies a cell for `mpopi sweep`'s resume and `mpopi report` (a trial is its cell's key
/// and seed): world, cap, settings, pushes, distance mode, rocks; not the name. Field order sorts cells.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct CellKey {
    /// The world's name (`mountain-car`, `car-racing`, …).
    pub env: String,
    /// Cars in the world; None when a line has no `cars`.
    pub cars: Option<u64>,
    /// The episode cap in control steps.
    pub max_steps: u64,
    /// The planner settings object as canonical JSON (keys sorted at every level).
    pub settings: String,
    /// The pushes, as `Schedule` prints them ("" for none).
    pub disturb: String,
    /// "" (exact track distance, the default) or e.g. "coarse".
    pub distance: String,
    /// "" (the lesson's rocks where it places them) or a moved layout, `x,y/x,y/x,y`.
    pub rocks: String,
    /// The world's version when the line was written (see [`crate::world::WorldInfo::version`];
    /// 1 for a line without one).
    pub world_version: u64,
}

impl CellKey {
    /// The key as JSON fields: `env`, `cars`, `max_steps`, `settings`, `disturb`,
    /// `world_version`, and `distance` and `rocks` only when they are not the default.
    pub fn fields(&self) -> Value {
        let settings: Value = serde_json::from_str(&self.settings).expect("canonical JSON");
        let mut o = json!({
            "env": self.env, "cars": self.cars, "max_steps": self.max_steps,
            "settings": settings, "disturb": self.disturb, "world_version": self.world_version,
        });
        if !self.distance.is_empty() {
            o["distance"] = json!(self.distance);
        }
        if !self.rocks.is_empty() {
            o["rocks"] = json!(self.rocks);
        }
        o
    }

    /// The key of a trial line's fields: absent `cars` is None, absent `disturb`, `distance` and
    /// `rocks` are "", absent `world_version` is 1; Err names the first field missing or of the wrong type.
    pub fn read(fields: &Map<String, Value>) -> Result<CellKey, String> {
        let cars = match fields.get("cars") {
            None | Some(Value::Null) => None,
            Some(_) => Some(whole(fields, "cars")?),
        };
        Ok(CellKey {
            env: text(fields, "env", None)?,
            cars,
            max_steps: whole(fields, "max_steps")?,
            settings: canonical(fields.get("settings").ok_or("field settings: missing")?),
            disturb: text(fields, "disturb", Some(""))?,
            distance: text(fields, "distance", Some(""))?,
            rocks: text(fields, "rocks", Some(""))?,
            world_version: match fields.get("world_version") {
                None | Some(Value::Null) => 1,
                Some(_) => whole(fields, "world_version")?,
            },
        })
    }

    /// The version the registry's world of this key is at now (None for a world it does not know).
    pub fn current_world_version(&self) -> Option<u64> {
        crate::world::info(&self.env).ok().map(|w| u64::from(w.version))
    }

    /// Whether the line was written by an older version of its world than this code's.
    pub fn is_stale(&self) -> bool {
        self.current_world_version().is_some_and(|v| v != self.world_version)
    }
}

/// A line's string field; `default` when it is absent or null (Err if there is no default).
pub(crate) fn text(fields: &Map<String, Value>, name: &str, default: Option<&str>) -> Result<String, String> {
    match (fields.get(name), default) {
        (Some(Value::String(s)), _) => Ok(s.clone()),
        (None | Some(Value::Null), Some(d)) => Ok(d.to_string()),
        _ => Err(format!("field {name}: missing or not a string")),
    }
}

/// A line's whole-number field.
pub(crate) fn whole(fields: &Map<String, Value>, name: &str) -> Result<u64, String> {
    fields.get(name).and_then(Value::as_u64).ok_or_else(|| format!("field {name}: missing or not a whole number"))
}

/// JSON text with object keys sorted at every level, whatever order the writer used.
pub(crate) fn canonical(value: &Value) -> String {
    match value {
        Value::Object(map) => {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            let items: Vec<String> = keys
                .iter()
                .map(|k| format!("{}:{}", Value::String(k.to_string()), canonical(&map[k.as_str()])))
                .collect();
            format!("{{{}}}", items.join(","))
        }
        Value::Array(items) => format!("[{}]", items.iter().map(canonical).collect::<Vec<_>>().join(",")),
        other => other.to_string(),
    }
}

/// The (cell key, seed) of a trial line (None if it is not a trial or lacks an identity field).
fn line_trial(line: &str) -> Option<(CellKey, u64)> {
    let Ok(Value::Object(fields)) = serde_json::from_str::<Value>(line) else { return None };
    if fields.get("type").and_then(Value::as_str) != Some("trial") {
        return None;
    }
    Some((CellKey::read(&fields).ok()?, whole(&fields, "seed").ok()?))
}

/// Trials already recorded in a sweep folder: the keys of every parsable trial line of every
/// `*.jsonl` file, and how many lines could not be read (a killed run's last line).
pub fn finished(dir: &Path) -> Result<(HashSet<(CellKey, u64)>, usize), String> {
    let mut keys = HashSet::new();
    let mut bad = 0;
    for path in jsonl_files(dir)? {
        let file = File::open(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        for line in BufReader::new(file).lines() {
            let line = line.map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            if line.trim().is_empty() {
                continue;
            }
            match line_trial(&line) {
                Some(k) => {
                    keys.insert(k);
                }
                None => bad += 1,
            }
        }
    }
    Ok((keys, bad))
}

/// The `*.jsonl` files directly in `dir`, sorted by name (none if `dir` does not exist).
pub fn jsonl_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    if !dir.exists() {
        return Ok(Vec::new());
    }
    let mut files: Vec<PathBuf> = fs::read_dir(dir)
        .map_err(|e| format!("cannot list {}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "jsonl") && p.is_file())
        .collect();
    files.sort();
    Ok(files)
}

/// What a sweep folder holds of a shard's jobs.
#[derive(Clone, Debug, PartialEq)]
pub struct Pending {
    /// The jobs not yet run.
    pub todo: Vec<Job>,
    /// Jobs skipped: their line is in the folder.
    pub skipped: usize,
    /// Lines that could not be read (a killed run's last line).
    pub unreadable: usize,
    /// Lines written by an older version of their world: not counted as done (their jobs run
    /// again, with the current world).
    pub stale: usize,
}

/// The jobs of this shard not yet in `dir`, and what was skipped, unreadable or stale.
pub fn pending(seed: u64, cells: &[Cell], shard: Shard, dir: &Path) -> Result<Pending, String> {
    let (done, unreadable) = finished(dir)?;
    let stale = done.iter().filter(|(k, _)| k.is_stale()).count();
    let all = jobs(cells, shard);
    let total = all.len();
    let keys: Vec<CellKey> = cells.iter().map(Cell::key).collect();
    let todo: Vec<Job> =
        all.into_iter().filter(|j| !done.contains(&(keys[j.cell].clone(), trial_seed(seed, j.trial)))).collect();
    let skipped = total - todo.len();
    Ok(Pending { todo, skipped, unreadable, stale })
}

/// A shard's output file, appended to one whole line at a time.
pub struct LineWriter {
    lock: Mutex<()>,
    path: PathBuf,
}

impl LineWriter {
    /// Checks that `path` can be appended to, first cutting off a partial last line left by a
    /// killed run, so every line in the file stays whole.
    pub fn open(path: &Path) -> Result<LineWriter, String> {
        let err = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
        if let Ok(bytes) = fs::read(path) {
            let whole = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            if whole < bytes.len() {
                OpenOptions::new().write(true).open(path).and_then(|f| f.set_len(whole as u64)).map_err(err)?;
            }
        }
        OpenOptions::new().create(true).append(true).open(path).map_err(err)?;
        Ok(LineWriter { lock: Mutex::new(()), path: path.to_path_buf() })
    }

    /// Appends one line and flushes it, so a killed run loses at most the trials in flight. The
    /// file is opened anew for each line: one replaced while the sweep runs (by a git stash or
    /// checkout) gets the line, where a file held open would write on into the unlinked copy.
    pub fn write(&self, line: &Value) -> Result<(), String> {
        let _one_at_a_time = self.lock.lock().expect("no writer panics holding the lock");
        OpenOptions::new()
            .create(true)
            .append(true)
            .open(&self.path)
            .and_then(|mut f| writeln!(f, "{line}").and_then(|_| f.flush()))
            .map_err(|e| format!("cannot write {}: {e}", self.path.display()))
    }
}

/// Runs `jobs` of `cells` (trial seeds from `seed`) on `threads` threads and hands each finished
/// trial, with its wall time in seconds, to `on_trial`; stops at the first error it returns.
/// Each worker takes the next job in order; with fewer jobs than threads, the spare threads
/// share out among the workers' sample chunks. Results do not depend on `threads`.
pub fn run_jobs(
    seed: u64,
    cells: &[Cell],
    jobs: &[Job],
    threads: usize,
    on_trial: &(dyn Fn(&Cell, TrialResult, f64) -> Result<(), String> + Sync),
) -> Result<(), String> {
    let workers = threads.clamp(1, jobs.len().max(1));
    let per_worker = (threads / workers).max(1);
    let next = AtomicUsize::new(0);
    let failure: Mutex<Option<String>> = Mutex::new(None);
    let failed = || failure.lock().expect("no worker panics holding it").is_some();
    let worker = || {
        crate::experiment::with_threads(per_worker, || loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= jobs.len() || failed() {
                return;
            }
            let Job { cell, trial } = jobs[i];
            let cell = &cells[cell];
            let t0 = Instant::now();
            let r = run_trial_disturbed(&cell.world, &cell.settings, seed, trial, &cell.schedule)
                .expect("cell settings were validated when the cell was built");
            if let Err(e) = on_trial(cell, r, t0.elapsed().as_secs_f64()) {
                *failure.lock().expect("no worker panics holding it") = Some(e);
                return;
            }
        })
    };
    std::thread::scope(|s| {
        for _ in 1..workers {
            s.spawn(worker);
        }
        worker();
    });
    failure.into_inner().expect("no worker panics holding it").map_or(Ok(()), Err)
}

/// The built-in sweeps: (name, what it reproduces).
pub const PRESETS: [(&str, &str); 12] = [
    ("smoke", "a few seconds of MountainCar and a short car cell: checks the pipeline end to end"),
    (
        "fig2-mountain-car",
        "paper Fig. 2: MountainCar, MPPI K = 20·L against every MPOPI method at K = 20, L = 1…9, 1000 trials",
    ),
    (
        "fig3-cars-1",
        "paper Fig. 3a: 1 car, effective 375…2250, MPOPI with K = 375 (L = 2…6) and K = 150 (L = 5, 10, 15), 25 trials",
    ),
    ("fig3-cars-2", "paper Fig. 3b: the same grid with 2 cars"),
    ("fig3-cars-3", "paper Fig. 3c: the same grid with 3 cars"),
    ("table1-cars-4", "paper Table I: 4 cars, effective 750…2250, every method, K = 375 and K = 150 splits, 25 trials"),
    (
        "table1-cars-4-coarse",
        "Table I again with the reference's coarse 48-point track distance, which the paper's runs used",
    ),
    ("cars-5-6", "paper §V-B: 5 and 6 cars, MPPI up to 6000 samples against CE and CMA-ES at 1500, 25 trials"),
    (
        "table2-half-cheetah",
        "paper Table II: HalfCheetah-v4 (MuJoCo), MPPI K = 250…3000 against CE at the same K·L, 10 trials of 250 steps",
    ),
    ("table2-ant", "paper Table II: Ant-v4 (MuJoCo), the same cells as HalfCheetah, 10 trials of 250 steps"),
    (
        "lesson-2d",
        "the page's 2-D lesson (valley): MPPI with K·L samples against every MPOPI method with K × 5 at 60, 100, 200 and 400 rollouts a step, 1000 trials",
    ),
    (
        "lesson-lambda",
        "the 2-D lesson's λ test: MPPI 200 and 400 and every MPOPI method at 40 × 5, each at every λ of LESSON_LAMBDAS (and λ_ais of LESSON_LAMBDAS_AIS for μ-AIS, μΣ-AIS and PMC), 1000 trials",
    ),
];

/// The λ values of the `lesson-lambda` preset: half-decade steps from "the best sample only" to
/// "nearly a plain average" for the valley's step costs (tens per hop).
pub const LESSON_LAMBDAS: [f64; 8] = [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0];

/// The λ_ais values of the `lesson-lambda` preset (decade steps), for the methods that read λ_ais.
pub const LESSON_LAMBDAS_AIS: [f64; 4] = [0.1, 1.0, 10.0, 100.0];

/// The rollouts per step of the 2-D lesson's preset; MPOPI runs K = budget / 5 with L = 5.
pub const LESSON_BUDGETS: [usize; 4] = [60, 100, 200, 400];

/// Table II's cells: MPPI with K = K·L, and MPOPI-CE with the paper's (K, L) at each budget.
pub const TABLE2_CELLS: [(usize, usize, usize); 5] =
    [(250, 50, 5), (500, 100, 5), (1000, 125, 8), (1500, 150, 10), (3000, 200, 15)];

/// The MPOPI methods (every method but MPPI).
const MPOPI: [&str; 5] = ["mu", "mu-sigma", "pmc", "ce", "cma"];

fn cell(env: &str, cars: Option<usize>, planner: &str, samples: usize, iterations: usize) -> CellSpec {
    CellSpec {
        env: env.into(),
        cars,
        planner: planner.into(),
        samples: Some(samples),
        iterations: Some(iterations),
        ..CellSpec::default()
    }
}

/// The car-racing grid of Fig. 3 and Table I for `cars` cars: MPPI at every effective count of
/// `effective`, and each of `methods` with K = 375 (L = effective/375) and K = 150 where it
/// divides (L = effective/150); L = 1 is MPPI itself and is not repeated.
fn car_grid(cars: usize, effective: &[usize], methods: &[&str]) -> Vec<CellSpec> {
    let mut cells = Vec::new();
    for &e in effective {
        cells.push(cell("car-racing", Some(cars), "mppi", e, 1));
    }
    for m in methods {
        for k in [375, 150] {
            for &e in effective {
                if e % k == 0 && e / k > 1 {
                    cells.push(cell("car-racing", Some(cars), m, k, e / k));
                }
            }
        }
    }
    cells
}

/// A built-in sweep by name (see [`PRESETS`]).
pub fn preset(name: &str) -> Result<Spec, String> {
    let description = PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, d)| d.to_string())
        .ok_or_else(|| format!("unknown preset '{name}' (expected one of: {})", PRESETS.map(|p| p.0).join(", ")))?;
    let (trials, cells) = match name {
        "smoke" => {
            let mut cells = vec![
                cell("mountain-car", None, "mppi", 20, 1),
                cell("mountain-car", None, "mppi", 40, 1),
                cell("mountain-car", None, "ce", 20, 2),
            ];
            for (planner, k, l) in [("mppi", 60, 1), ("ce", 30, 2)] {
                cells.push(CellSpec {
                    max_steps: Some(20),
                    trials: Some(2),
                    ..cell("car-racing", Some(2), planner, k, l)
                });
            }
            (6, cells)
        }
        "fig2-mountain-car" => {
            let mut cells: Vec<CellSpec> = (1..=9).map(|l| cell("mountain-car", None, "mppi", 20 * l, 1)).collect();
            for m in MPOPI {
                cells.extend((1..=9).map(|l| cell("mountain-car", None, m, 20, l)));
            }
            (1000, cells)
        }
        "fig3-cars-1" | "fig3-cars-2" | "fig3-cars-3" => {
            let cars = name.as_bytes()[name.len() - 1] as usize - b'0' as usize;
            (25, car_grid(cars, &[375, 750, 1125, 1500, 1875, 2250], &MPOPI))
        }
        "table1-cars-4" => (25, car_grid(4, &[750, 1125, 1500, 1875, 2250], &MPOPI)),
        "table1-cars-4-coarse" => {
            let cells = car_grid(4, &[750, 1125, 1500, 1875, 2250], &MPOPI);
            (25, cells.into_iter().map(|c| CellSpec { distance: Some("coarse".into()), ..c }).collect())
        }
        "cars-5-6" => {
            let mut cells = Vec::new();
            for cars in [5, 6] {
                cells.extend([1500, 3000, 6000].map(|k| cell("car-racing", Some(cars), "mppi", k, 1)));
                cells.extend(["ce", "cma"].map(|m| cell("car-racing", Some(cars), m, 150, 10)));
            }
            (25, cells)
        }
        "table2-half-cheetah" | "table2-ant" => {
            let env = if name == "table2-ant" { "ant" } else { "half-cheetah" };
            let mut cells: Vec<CellSpec> =
                TABLE2_CELLS.iter().map(|&(e, _, _)| cell(env, None, "mppi", e, 1)).collect();
            cells.extend(TABLE2_CELLS.iter().map(|&(_, k, l)| cell(env, None, "ce", k, l)));
            (10, cells)
        }
        "lesson-2d" => {
            let mut cells: Vec<CellSpec> = LESSON_BUDGETS.iter().map(|&e| cell("valley", None, "mppi", e, 1)).collect();
            for m in MPOPI {
                cells.extend(LESSON_BUDGETS.iter().map(|&e| cell("valley", None, m, e / 5, 5)));
            }
            (1000, cells)
        }
        "lesson-lambda" => {
            let mut cells = Vec::new();
            for &lambda in &LESSON_LAMBDAS {
                let at = |c: CellSpec, lambda_ais: Option<f64>| {
                    let tag = lambda_ais.map_or(String::new(), |l| format!("-lais{l}"));
                    let id =
                        format!("valley-{}-{}x{}-l{lambda}{tag}", c.planner, c.samples.unwrap(), c.iterations.unwrap());
                    CellSpec { id: Some(id), lambda: Some(lambda), lambda_ais, ..c }
                };
                for k in [200, 400] {
                    cells.push(at(cell("valley", None, "mppi", k, 1), None));
                }
                for m in MPOPI {
                    if matches!(m, "mu" | "mu-sigma" | "pmc") {
                        cells.extend(LESSON_LAMBDAS_AIS.iter().map(|&l| at(cell("valley", None, m, 40, 5), Some(l))));
                    } else {
                        cells.push(at(cell("valley", None, m, 40, 5), None));
                    }
                }
            }
            (1000, cells)
        }
        _ => unreachable!("every name in PRESETS has a case"),
    };
    Ok(Spec { name: name.into(), description, seed: 1, trials, cells })
}
