//! The command line's arguments (clap derive) and what each command does with them.

use crate::{bench, output, rollout};
use clap::{Args, CommandFactory, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use mpopi::experiment::{with_threads, Summary, TrialResult};
use mpopi::sweep::{self, CellSpec, Job, LineWriter, Selection, Shard, Spec};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "mpopi",
    version,
    about = "MPPI and MPOPI (Asmar et al., ICRA 2023): seeded trials, the paper's sweeps, reports and benchmarks",
    after_help = "Every run is seeded: the same command gives the same digests, natively and in the page."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run seeded closed-loop trials of one planner in one world and print each trial and a summary.
    Run(RunArgs),
    /// Run a sweep (a preset or a spec file) into a folder of JSON lines; resumable and shardable.
    Sweep(SweepArgs),
    /// Merge a sweep folder's JSON lines (any set of shards) into Markdown and CSV tables and SVG plots.
    Report(ReportArgs),
    /// Replay a given action sequence from the reset state and print the state after every step.
    Rollout(RolloutArgs),
    /// Time every method per control step (batched vs reference rollouts, 1 thread vs all).
    Bench(BenchArgs),
    /// Print a shell completion script (e.g. `mpopi completions bash > /etc/bash_completion.d/mpopi`).
    Completions {
        /// The shell to complete for.
        shell: clap_complete::Shell,
    },
}

/// `mpopi run`: a world, a planner and the planner's parameters (unset ones keep the reference's
/// defaults for that world; see the README). A flag for every row of the core's `PARAMS`, with
/// its help from the row (checked in this file's tests).
#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct RunArgs {
    #[arg(long, value_parser = parse_env, help = env_help())]
    env: String,
    /// Cars raced together, 1 to 6 (car-racing only) [default: 1].
    #[arg(long, value_name = "N", value_parser = number::<usize>)]
    cars: Option<usize>,
    #[arg(long, value_parser = parse_planner, help = param_help("method"))]
    planner: String,
    #[arg(long, value_name = "K", value_parser = number::<usize>, help = param_help("samples"))]
    samples: Option<usize>,
    #[arg(long, value_name = "L", value_parser = number::<usize>, help = param_help("ais_iterations"))]
    iterations: Option<usize>,
    /// Trials to run; trial i uses seed S + i.
    #[arg(long, value_name = "N", default_value_t = 10, value_parser = number::<usize>)]
    trials: usize,
    /// The run's seed S.
    #[arg(long, value_name = "S", default_value_t = 1, value_parser = number::<u64>)]
    seed: u64,
    #[arg(long, value_name = "T", value_parser = number::<usize>, help = param_help("horizon"))]
    horizon: Option<usize>,
    #[arg(long, value_name = "X", value_parser = number::<f64>, help = param_help("lambda"))]
    lambda: Option<f64>,
    #[arg(long, value_name = "X", value_parser = number::<f64>, help = param_help("lambda_ais"))]
    lambda_ais: Option<f64>,
    #[arg(long, value_name = "X", value_parser = number::<f64>, help = param_help("alpha"))]
    alpha: Option<f64>,
    #[arg(long, value_name = "S[,S...]", value_parser = numbers, help = param_help("action_std"))]
    sigma: Option<Numbers>,
    #[arg(long, value_name = "X", value_parser = number::<f64>, help = param_help("elite_fraction"))]
    elite_fraction: Option<f64>,
    #[arg(long, value_name = "NAME", help = param_help("cov_estimator"))]
    cov_estimator: Option<String>,
    #[arg(long, value_name = "X", value_parser = number::<f64>, help = param_help("cma_sigma"))]
    cma_sigma: Option<f64>,
    #[arg(long, value_name = "N", value_parser = number::<usize>, help = param_help("max_rollouts"))]
    max_rollouts: Option<usize>,
    /// Episode cap in control steps (every world but mountain-car) [default: car-racing 2500 = 250 s,
    /// half-cheetah and ant 250, valley 30].
    #[arg(long, value_name = "N", value_parser = number::<usize>)]
    max_steps: Option<usize>,
    /// Distance from the centre line (car-racing only): exact, or coarse, the reference's
    /// 48-point chord approximation that the paper's runs used [default: exact].
    #[arg(long, value_name = "exact|coarse")]
    distance: Option<String>,
    /// Where the rocks are (valley only): x,y/x,y/x,y in m, one centre per bend, as the page's
    /// link writes a dragged layout [default: one inside each bend].
    #[arg(long, value_name = "X,Y/X,Y/X,Y")]
    rocks: Option<String>,
    /// Pushes, parameter changes and nominal plans applied before planning the given control
    /// steps, e.g. 120:kick:3.0, 200:set:lambda=50 (FIELD: a planner setting; action_std values
    /// split by /) or 0:nominal:1.2/0.8 (U, m·T values split by /: the page's 2-D lesson).
    #[arg(long, value_name = "STEP:kick:VALUE|STEP:set:FIELD=VALUE|STEP:nominal:V/...[,...]")]
    disturb: Option<String>,
    /// Threads to use [default: every core].
    #[arg(long, value_name = "N", value_parser = number::<usize>)]
    threads: Option<usize>,
    /// Print one JSON line per trial and a summary line instead of a table (no progress bar).
    #[arg(long)]
    json: bool,
}

/// `mpopi sweep`: which sweep, where its lines go, and which part of it to run.
#[derive(Args)]
#[command(after_help = "Trials run trial-major (trial 0 of every cell first), so a sweep stopped early covers every \
cell evenly. Rerunning the same command skips the trials already in the folder.")]
struct SweepArgs {
    /// A built-in sweep (see --list).
    #[arg(long, value_name = "NAME", conflicts_with = "spec", required_unless_present_any = ["spec", "list"])]
    preset: Option<String>,
    /// A spec file (JSON: name, seed, trials, cells with `mpopi run`'s flag names; see --print-spec).
    #[arg(long, value_name = "FILE")]
    spec: Option<PathBuf>,
    /// The output folder [default: results/<sweep name>].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Run only shard I of N: every N-th trial of the sweep's list, starting at the I-th.
    #[arg(long, value_name = "I/N", value_parser = Shard::parse)]
    shard: Option<Shard>,
    /// Threads: trials run side by side, one thread each [default: every core].
    #[arg(long, value_name = "N", value_parser = number::<usize>)]
    threads: Option<usize>,
    /// Run at most N trials per cell (a smaller sweep; rerun with more to extend it).
    #[arg(long, value_name = "N", value_parser = number::<usize>)]
    trials: Option<usize>,
    /// Run only these planners, e.g. mppi,ce,cma.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    planners: Vec<String>,
    /// Run only cells with these effective sample counts K·L, e.g. 750,1500.
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = number::<usize>)]
    effective: Vec<usize>,
    /// No progress bar (it is also off when stderr is not a terminal).
    #[arg(long)]
    quiet: bool,
    /// Also print every finished trial's line on stdout (no progress bar).
    #[arg(long)]
    json: bool,
    /// List the presets with their cells, trials and a rough one-machine time, and exit.
    #[arg(long)]
    list: bool,
    /// Print the sweep's spec as JSON (a starting point for --spec) and exit.
    #[arg(long)]
    print_spec: bool,
}

/// `mpopi report`: where the trial lines are and where the tables and plots go.
#[derive(Args)]
#[command(after_help = "Writes report.md, cells.csv, one SVG per group with two or more budgets, and timing.md. \
Everything but timing.md is byte-identical however the trials were split into shards.")]
struct ReportArgs {
    /// The sweep folder: every *.jsonl file in it is read (subfolders are not).
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// Where the report goes [default: DIR/report].
    #[arg(long, value_name = "OUT")]
    out: Option<PathBuf>,
}

/// `mpopi rollout`: a world and a file of actions.
#[derive(Args)]
#[command(after_help = "The file holds a JSON array of per-step action arrays, e.g. [[0.1, -0.2], [0.0, 0.3]]. \
Each line gives `step` (steps taken), `reward` and the state: qpos, qvel (and Ant's healthy) for the MuJoCo \
worlds, position and velocity for MountainCar, [x, y, psi, vx, vy, r, delta, pedal] per car for car racing. \
MuJoCo worlds take actions as given (MuJoCo clamps the controls, the control cost uses the given values, as \
gymnasium); the others refuse values outside their action box.")]
struct RolloutArgs {
    #[arg(long, value_parser = parse_env, help = env_help())]
    env: String,
    /// Cars (car-racing only) [default: 1].
    #[arg(long, value_name = "N", value_parser = number::<usize>)]
    cars: Option<usize>,
    /// The reset's seed (MountainCar's start position; the others start deterministically).
    #[arg(long, value_name = "S", default_value_t = 1, value_parser = number::<u64>)]
    seed: u64,
    /// The actions file (`-` for standard input).
    #[arg(long, value_name = "FILE")]
    actions: PathBuf,
    /// One JSON line per step, every float exactly (serde_json round-trips them).
    #[arg(long)]
    json: bool,
}

/// `mpopi bench`: how long and on how many threads.
#[derive(Args)]
struct BenchArgs {
    /// 5 control steps per row instead of 20.
    #[arg(long)]
    quick: bool,
    /// Threads for the scaling column [default: every core].
    #[arg(long, value_name = "N", value_parser = number::<usize>)]
    threads: Option<usize>,
    /// Only the MuJoCo rows (HalfCheetah and Ant; needs the mujoco feature, whose build adds
    /// them after the other rows).
    #[arg(long)]
    mujoco: bool,
}

/// Parses and runs the command line; usage errors exit with clap's message and code 2.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => run(a),
        Command::Sweep(a) => sweep(a),
        Command::Report(a) => report(a),
        Command::Rollout(a) => rollout::rollout(&a.env, a.cars, a.seed, &a.actions, a.json),
        Command::Bench(a) => bench::bench(a.quick, a.threads.unwrap_or_else(cores), a.mujoco),
        Command::Completions { shell } => {
            clap_complete::generate(shell, &mut Cli::command(), "mpopi", &mut std::io::stdout());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}\n\nFor more information, try '--help'.");
            ExitCode::from(2)
        }
    }
}

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// A number, or the message the CLI has always given for one that is not.
fn number<T: std::str::FromStr>(text: &str) -> Result<T, String> {
    text.trim().parse::<T>().map_err(|_| format!("'{text}' is not a valid number"))
}

/// The values of one flag given as a comma-separated list (one clap value, not many).
#[derive(Clone, Debug)]
struct Numbers(Vec<f64>);

/// A comma-separated list of numbers.
fn numbers(text: &str) -> Result<Numbers, String> {
    text.split(',').map(number::<f64>).collect::<Result<_, _>>().map(Numbers)
}

/// A planner flag's help line from the core's parameter table: its symbol, what it is and does,
/// what it takes, and each world's reference default (MPPI's where it differs).
fn param_help(name: &str) -> String {
    use mpopi::world::{WorldOptions, WorldSpec, WORLDS};
    let p = mpopi::settings::param(name).expect("a parameter of the core's table");
    let symbol = if p.symbol.is_empty() { String::new() } else { format!("{}, ", p.symbol) };
    let value = |w: &str, m: mpopi::Method| -> String {
        let spec = WorldSpec::new(w, &WorldOptions::default()).expect("a registered world");
        let v = serde_json::to_value(spec.defaults(m)).expect("settings serialise");
        match &v[name] {
            serde_json::Value::Array(a) => {
                let mut seen: Vec<String> =
                    a.iter().map(|x| format!("{:.3}", x.as_f64().unwrap_or(f64::NAN))).collect();
                seen.dedup();
                seen.join("/")
            }
            serde_json::Value::Null => "none".into(),
            serde_json::Value::String(s) => s.clone(),
            x => x.to_string(),
        }
    };
    let defaults: Vec<String> = if name == "method" {
        Vec::new()
    } else {
        WORLDS
            .iter()
            .map(|w| {
                let (ce, mppi) = (value(w.name, mpopi::Method::Ce), value(w.name, mpopi::Method::Mppi));
                if ce == mppi {
                    format!("{} {ce}", w.name)
                } else {
                    format!("{} {ce} (MPPI {mppi})", w.name)
                }
            })
            .collect()
    };
    let tail = if defaults.is_empty() { String::new() } else { format!(" [default: {}]", defaults.join(", ")) };
    let text = format!("{symbol}{}: {}; {}{tail}", p.label, p.help, p.range);
    // A Greek symbol (λ, α, σ) keeps its case: Λ would be another name.
    let mut chars = text.chars();
    match chars.next() {
        Some(c) if c.is_ascii_lowercase() => c.to_ascii_uppercase().to_string() + chars.as_str(),
        _ => text,
    }
}

/// The `--env` help line, from the registry of worlds.
fn env_help() -> String {
    let names: Vec<String> = mpopi::world::WORLDS
        .iter()
        .map(|w| if w.needs_mujoco { format!("{} (mujoco feature)", w.name) } else { w.name.to_string() })
        .collect();
    format!("The world: {}", names.join(", "))
}

fn parse_env(text: &str) -> Result<String, String> {
    mpopi::world::info(text).map(|w| w.name.to_string()).map_err(|e| e.message)
}

fn parse_planner(text: &str) -> Result<String, String> {
    mpopi::Method::parse(text).map(|m| m.name().to_string())
}

impl RunArgs {
    /// The run as one sweep cell: the same validation and defaults as a spec file's cells.
    fn cell(&self) -> CellSpec {
        CellSpec {
            id: None,
            env: self.env.clone(),
            cars: self.cars,
            planner: self.planner.clone(),
            samples: self.samples,
            iterations: self.iterations,
            horizon: self.horizon,
            lambda: self.lambda,
            lambda_ais: self.lambda_ais,
            alpha: self.alpha,
            sigma: self.sigma.clone().map(|n| n.0),
            elite_fraction: self.elite_fraction,
            cov_estimator: self.cov_estimator.clone(),
            cma_sigma: self.cma_sigma,
            max_rollouts: self.max_rollouts,
            max_steps: self.max_steps,
            distance: self.distance.clone(),
            rocks: self.rocks.clone(),
            disturb: self.disturb.clone(),
            trials: None,
        }
    }
}

fn run(a: RunArgs) -> Result<(), String> {
    if a.trials == 0 {
        return Err("--trials must be at least 1".into());
    }
    let threads = a.threads.unwrap_or_else(cores);
    // Built on the run's threads: the first car world builds the track's grid on the current pool.
    let cell = with_threads(threads, || a.cell().build(a.trials))?;
    let jobs: Vec<Job> = (0..a.trials).map(|trial| Job { cell: 0, trial }).collect();
    let bar = progress_bar(jobs.len() as u64, a.json);
    bar.set_message(format!("{} in {}", cell.settings.method.label(), cell.world.name()));
    let results: Mutex<Vec<TrialResult>> = Mutex::new(Vec::new());
    let cells = [cell];
    sweep::run_jobs(a.seed, &cells, &jobs, threads, &|_, r, _| {
        results.lock().expect("no trial panics holding it").push(r);
        bar.inc(1);
        Ok(())
    })?;
    bar.finish_and_clear();
    let mut results = results.into_inner().expect("no trial panics holding it");
    results.sort_by_key(|r| r.trial);
    let [cell] = cells;
    let summary = Summary::of(&results);
    if a.json {
        for r in &results {
            // The cell's world, cap, settings and pushes first, as in a sweep's lines, so a
            // line can be replayed (and checked, as tests/results.rs does) on its own.
            let mut o = cell.identity();
            o["type"] = serde_json::json!("trial");
            o["planner"] = serde_json::json!(r.planner);
            for (k, v) in sweep::trial_fields(r) {
                o[k] = v;
            }
            println!("{o}");
        }
        println!("{}", output::summary_json(&summary, &cell.settings, &cell.schedule));
    } else {
        output::print_table(&results, &summary, &cell.settings);
    }
    Ok(())
}

/// A progress bar on stderr with elapsed time and ETA; hidden when stderr is not a terminal or
/// `hidden` (quiet or JSON output).
fn progress_bar(len: u64, hidden: bool) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if hidden || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{spinner} {elapsed_precise} [{bar:32}] {percent:>3}%  ETA {eta}  {msg}")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(250));
    bar
}

fn sweep(a: SweepArgs) -> Result<(), String> {
    if a.list {
        return list_presets();
    }
    let spec = match (&a.preset, &a.spec) {
        (Some(name), _) => sweep::preset(name)?,
        (None, Some(path)) => Spec::read(path)?,
        (None, None) => return Err("give --preset NAME or --spec FILE (see mpopi sweep --list)".into()),
    };
    if a.print_spec {
        println!("{}", serde_json::to_string_pretty(&spec).expect("specs serialise"));
        return Ok(());
    }
    for p in &a.planners {
        mpopi::Method::parse(p).map_err(|e| format!("--planners: {e}"))?;
    }
    let selection = Selection { planners: a.planners.clone(), effective: a.effective.clone(), max_trials: a.trials };
    let threads = a.threads.unwrap_or_else(cores);
    let cells = with_threads(threads, || spec.cells(&selection))?;
    let shard = a.shard.unwrap_or(Shard::ALL);
    let dir = a.out.clone().unwrap_or_else(|| PathBuf::from("results").join(&spec.name));
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let sweep::Pending { todo, skipped, unreadable, stale } = sweep::pending(spec.seed, &cells, shard, &dir)?;
    let file = dir.join(shard.file_name());
    let cost: f64 = todo.iter().map(|j| cells[j.cell].trial_cost()).sum();
    eprintln!(
        "mpopi sweep {}: {} cells, shard {}/{}: {} trials to run, {} already in {}{}",
        spec.name,
        cells.len(),
        shard.index,
        shard.count,
        todo.len(),
        skipped,
        dir.display(),
        if unreadable > 0 { format!(" ({unreadable} unreadable lines ignored)") } else { String::new() }
    );
    if stale > 0 {
        eprintln!(
            "mpopi sweep {}: {stale} lines in {} were written by an older version of their world (its dynamics, \
             reward or episode rules changed since): they are not counted as done, and their trials run again",
            spec.name,
            dir.display()
        );
    }
    let writer = LineWriter::open(&file)?;
    // The bar advances by each trial's estimated cost, so its ETA weighs long cells properly.
    let scale = 1000.0 / cost.max(1e-9);
    let bar = progress_bar(1000, a.quiet || a.json);
    let done = Mutex::new((0usize, 0.0f64));
    let t0 = Instant::now();
    sweep::run_jobs(spec.seed, &cells, &todo, threads, &|cell, r, wall| {
        let line = cell.trial_record(&spec.name, &r, wall);
        writer.write(&line)?;
        if a.json {
            println!("{line}");
        }
        let mut d = done.lock().expect("no trial panics holding it");
        d.0 += 1;
        d.1 += cell.trial_cost();
        bar.set_position((d.1 * scale).round() as u64);
        bar.set_message(format!("{}/{} trials, last {} seed {}", d.0, todo.len(), cell.id, r.seed));
        Ok(())
    })?;
    bar.finish_and_clear();
    eprintln!(
        "mpopi sweep {}: ran {} trials in {:.0} s on {threads} thread(s); lines in {}; tables and plots: mpopi report {}",
        spec.name,
        todo.len(),
        t0.elapsed().as_secs_f64(),
        file.display(),
        dir.display()
    );
    Ok(())
}

fn list_presets() -> Result<(), String> {
    println!("{:<19} {:>6} {:>7} {:>11}  what it reproduces", "preset", "cells", "trials", "≤ 1-core h");
    for (name, description) in sweep::PRESETS {
        let spec = sweep::preset(name)?;
        let cells = match spec.cells(&Selection::default()) {
            Ok(cells) => cells,
            Err(e) if e.contains(sweep::MUJOCO_MISSING) => {
                println!("{name:<19} {:>6} {:>7} {:>11}  {description}", spec.cells.len(), "-", "(mujoco)");
                continue;
            }
            Err(e) => return Err(e),
        };
        let trials: usize = cells.iter().map(|c| c.trials).sum();
        let hours: f64 = cells.iter().map(|c| c.trial_cost() * c.trials as f64).sum::<f64>() / 3600.0;
        println!("{name:<19} {:>6} {trials:>7} {hours:>11.1}  {description}", cells.len());
    }
    let missing = if cfg!(feature = "mujoco") { "" } else { " (mujoco): this build lacks the feature." };
    println!("(≤ 1-core h: the resource guard's estimate with every trial running to its cap; trials that finish or fail early take less; MuJoCo cells from measured µs per mj_step.{missing} Measured times: docs/sweeps.md.)");
    Ok(())
}

fn report(a: ReportArgs) -> Result<(), String> {
    let out = a.out.clone().unwrap_or_else(|| a.dir.join("report"));
    let s = mpopi::report::write_report(&a.dir, &out)?;
    println!(
        "mpopi report: {} trials ({} lines, {} repeats) in {} cells from {} file(s) -> {}: {}",
        s.trials,
        s.lines,
        s.duplicates,
        s.cells,
        s.files_read.len(),
        out.display(),
        s.files_written.join(", ")
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use mpopi::settings::{ParamKind, PARAMS};
    use serde_json::json;

    /// Every row of the core's parameter table is a flag of `mpopi run` with the row's help, and
    /// `run` hands its value to its cell under the key a spec file's cell gives it (that the cell
    /// reads each one into the settings is tests/params.rs's check).
    #[test]
    fn run_takes_every_parameter() {
        let command = Cli::command();
        let run = command.find_subcommand("run").expect("mpopi run");
        for p in &PARAMS {
            let long = p.flag.strip_prefix("--").expect("a long flag");
            let arg = run.get_arguments().find(|a| a.get_long() == Some(long));
            let arg = arg.unwrap_or_else(|| panic!("mpopi run has no {} for {}", p.flag, p.name));
            assert_eq!(arg.get_help().map(|h| h.to_string()), Some(param_help(p.name)), "{}", p.flag);
            let (text, value) = match p.kind {
                ParamKind::Whole => ("7", json!(7)),
                ParamKind::Number => ("0.5", json!(0.5)),
                ParamKind::Numbers => ("0.5,0.25", json!([0.5, 0.25])),
                ParamKind::Choice => (p.choices[1], json!(p.choices[1])),
            };
            let mut args = vec!["mpopi", "run", "--env", "mountain-car", p.flag, text];
            if p.flag != "--planner" {
                args.extend(["--planner", "ce"]);
            }
            let Command::Run(a) = Cli::try_parse_from(&args).unwrap_or_else(|e| panic!("{args:?}: {e}")).command else {
                panic!("{args:?} is not a run")
            };
            let mut cell = json!({ "env": "mountain-car", "planner": "ce" });
            cell[long] = value;
            let want: CellSpec = serde_json::from_value(cell).expect("a spec file's cell");
            assert_eq!(a.cell(), want, "{args:?}");
        }
    }
}
