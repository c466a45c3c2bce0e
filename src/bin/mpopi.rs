//! `mpopi`: run seeded MPPI/MPOPI trials and benchmarks from the command line.

use mpopi::covariance::CovEstimator;
use mpopi::env::car::CarRacing;
use mpopi::env::mountain_car::MountainCar;
use mpopi::env::point_mass::PointMass;
use mpopi::env::{Environment, Metric};
use mpopi::budget::{self, Limits, Shape};
use mpopi::disturb::Schedule;
use mpopi::experiment::{run_trials_disturbed, Summary, TrialResult};
use mpopi::{Method, Planner, PlannerSettings};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "\
usage:
  mpopi run --env <mountain-car|car-racing> [--cars N] --planner <mppi|mu|mu-sigma|pmc|ce|cma>
            [--samples K] [--iterations L] [--trials N] [--seed S] [--horizon T]
            [--lambda X] [--lambda-ais X] [--alpha X] [--sigma S[,S...]] [--elite-fraction X]
            [--cov-estimator <mle|lw|ss|rblw|oas>] [--cma-sigma X] [--max-rollouts N]
            [--max-steps N] [--disturb STEP:kick:VALUE[,...]] [--threads N] [--json]
  mpopi bench [--quick] [--threads N]
Defaults are the reference's per environment (see README).";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("run") => run(&args[1..]),
        Some("bench") => bench(&args[1..]),
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown command '{other}'")),
        None => Err("missing command".to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}\n\n{USAGE}");
            ExitCode::from(2)
        }
    }
}

/// Flags as (name, value) pairs; `--json` and `--quick` take no value.
struct Flags(Vec<(String, Option<String>)>);

impl Flags {
    fn parse(args: &[String], known: &[&str], switches: &[&str]) -> Result<Flags, String> {
        let mut out = Vec::new();
        let mut it = args.iter();
        while let Some(a) = it.next() {
            let name = a.strip_prefix("--").ok_or_else(|| format!("unexpected argument '{a}'"))?;
            if switches.contains(&name) {
                out.push((name.to_string(), None));
            } else if known.contains(&name) {
                let v = it.next().ok_or_else(|| format!("--{name} needs a value"))?;
                out.push((name.to_string(), Some(v.clone())));
            } else {
                return Err(format!("unknown flag --{name}"));
            }
        }
        Ok(Flags(out))
    }

    fn has(&self, name: &str) -> bool {
        self.0.iter().any(|(n, _)| n == name)
    }

    fn str(&self, name: &str) -> Option<&str> {
        self.0.iter().rev().find(|(n, _)| n == name).and_then(|(_, v)| v.as_deref())
    }

    fn num<T: std::str::FromStr>(&self, name: &str) -> Result<Option<T>, String> {
        self.str(name)
            .map(|v| v.parse::<T>().map_err(|_| format!("--{name}: '{v}' is not a valid number")))
            .transpose()
    }
}

const RUN_FLAGS: &[&str] = &[
    "env", "cars", "planner", "samples", "iterations", "trials", "seed", "horizon", "lambda", "lambda-ais", "alpha",
    "sigma", "elite-fraction", "cov-estimator", "cma-sigma", "max-rollouts", "max-steps", "threads", "disturb",
];

fn run(args: &[String]) -> Result<(), String> {
    let f = Flags::parse(args, RUN_FLAGS, &["json"])?;
    let method = Method::parse(f.str("planner").ok_or("--planner is required")?)?;
    let trials: usize = f.num("trials")?.unwrap_or(10);
    let seed: u64 = f.num("seed")?.unwrap_or(1);
    let threads = f.num("threads")?.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let json = f.has("json");
    let schedule = Schedule::parse(f.str("disturb").unwrap_or(""))?;
    let run = Run { seed, trials, threads, json, schedule: &schedule };
    match f.str("env").ok_or("--env is required")? {
        "mountain-car" => {
            if f.has("cars") || f.has("max-steps") {
                return Err("--cars and --max-steps apply to car-racing only".into());
            }
            let settings = settings_from(&f, PlannerSettings::mountain_car(method))?;
            guard(&settings, Shape { action_dim: 1, bodies: 1, trace_len: 0 })?;
            report(&MountainCar::new(), &settings, &run)
        }
        "car-racing" => {
            let cars: usize = f.num("cars")?.unwrap_or(1);
            let mut env = CarRacing::new(cars)?;
            if let Some(s) = f.num("max-steps")? {
                env = env.with_max_steps(s);
            }
            let settings = settings_from(&f, PlannerSettings::car_racing(method, cars))?;
            guard(&settings, Shape { action_dim: 2 * cars, bodies: cars, trace_len: 0 })?;
            report(&env, &settings, &run)
        }
        other => Err(format!("unknown environment '{other}' (expected mountain-car or car-racing)")),
    }
}

/// Applies the planner flags on top of an environment's defaults.
fn settings_from(f: &Flags, mut s: PlannerSettings) -> Result<PlannerSettings, String> {
    if let Some(v) = f.num("samples")? {
        s.samples = v;
    }
    if let Some(v) = f.num("iterations")? {
        s.ais_iterations = v;
    }
    if let Some(v) = f.num("horizon")? {
        s.horizon = v;
    }
    if let Some(v) = f.num("lambda")? {
        s.lambda = v;
    }
    if let Some(v) = f.num("lambda-ais")? {
        s.lambda_ais = v;
    }
    if let Some(v) = f.num("alpha")? {
        s.alpha = v;
    }
    if let Some(v) = f.num("elite-fraction")? {
        s.elite_fraction = v;
    }
    if let Some(v) = f.num("cma-sigma")? {
        s.cma_sigma = v;
    }
    if let Some(v) = f.num("max-rollouts")? {
        s.max_rollouts = Some(v);
    }
    if let Some(v) = f.str("cov-estimator") {
        s.cov_estimator = CovEstimator::parse(v)?;
    }
    if let Some(v) = f.str("sigma") {
        let stds: Vec<f64> = v
            .split(',')
            .map(|x| x.trim().parse::<f64>().map_err(|_| format!("--sigma: '{x}' is not a valid number")))
            .collect::<Result<_, _>>()?;
        let m = s.action_std.len();
        s.action_std = match stds.len() {
            1 => vec![stds[0]; m],
            k if k == m => stds,
            // A per-car pair repeats for every car.
            k if k > 0 && m.is_multiple_of(k) => stds.iter().cycle().take(m).copied().collect(),
            k => return Err(format!("--sigma: got {k} values, expected 1 or {m} (one per action channel)")),
        };
    }
    Ok(s)
}

/// What `mpopi run` runs besides the environment and the settings.
struct Run<'a> {
    seed: u64,
    trials: usize,
    threads: usize,
    json: bool,
    schedule: &'a Schedule,
}

/// Validates the settings, then refuses those beyond the native memory and time limits.
fn guard(settings: &PlannerSettings, shape: Shape) -> Result<(), String> {
    settings.validate(shape.action_dim).map_err(|e| e.to_string())?;
    budget::check(settings, &shape, &Limits::NATIVE).map(|_| ()).map_err(|e| e.to_string())
}

fn report<E: Environment + Sync>(env: &E, settings: &PlannerSettings, run: &Run) -> Result<(), String> {
    let Run { seed, trials, threads, json, schedule } = *run;
    if trials == 0 {
        return Err("--trials must be at least 1".into());
    }
    let results = run_trials_disturbed(env, settings, seed, trials, threads, schedule).map_err(|e| e.to_string())?;
    let summary = Summary::of(&results);
    if json {
        for r in &results {
            println!("{}", trial_json(r));
        }
        println!("{}", summary_json(&summary, settings, schedule));
    } else {
        print_table(&results, &summary, settings);
    }
    Ok(())
}

fn trial_json(r: &TrialResult) -> String {
    let mut o = serde_json::json!({
        "type": "trial", "trial": r.trial, "seed": r.seed, "planner": r.planner,
        "total_reward": r.total_reward, "steps": r.steps, "reward_per_step": r.reward_per_step,
        "success": r.success, "digest": format!("{:016x}", r.digest),
    });
    for Metric { name, value } in &r.metrics {
        o[*name] = serde_json::json!(value);
    }
    o.to_string()
}

fn summary_json(s: &Summary, settings: &PlannerSettings, schedule: &Schedule) -> String {
    let mut o = serde_json::json!({
        "type": "summary", "planner": settings.method.name(), "trials": s.trials,
        "success_rate": s.success_rate, "samples": settings.samples,
        "ais_iterations": settings.ais_iterations, "effective_samples": settings.effective_samples(),
    });
    if !schedule.is_empty() {
        o["disturb"] = serde_json::json!(schedule.to_string());
    }
    for (name, st) in &s.metrics {
        o[name.as_str()] = serde_json::to_value(st).expect("stats serialise");
    }
    o.to_string()
}

fn print_table(results: &[TrialResult], s: &Summary, settings: &PlannerSettings) {
    println!(
        "{}  K = {}  L = {}  (effective {})  T = {}  λ = {}",
        settings.method.label(),
        settings.samples,
        settings.ais_iterations,
        settings.effective_samples(),
        settings.horizon,
        settings.lambda
    );
    let metric_names: Vec<&str> = results.first().map(|r| r.metrics.iter().map(|m| m.name).collect()).unwrap_or_default();
    let mut header = vec!["trial".to_string(), "seed".into(), "total_reward".into(), "steps".into(), "reward/step".into(), "success".into()];
    header.extend(metric_names.iter().map(|s| s.to_string()));
    let mut rows: Vec<Vec<String>> = results
        .iter()
        .map(|r| {
            let mut row = vec![
                r.trial.to_string(),
                r.seed.to_string(),
                format!("{:.2}", r.total_reward),
                r.steps.to_string(),
                format!("{:.3}", r.reward_per_step),
                if r.success { "yes".into() } else { "no".into() },
            ];
            row.extend(r.metrics.iter().map(|m| m.value.map_or("-".to_string(), fmt_num)));
            row
        })
        .collect();
    let all = ["total_reward", "steps", "reward_per_step"].into_iter().chain(metric_names.iter().copied());
    let cols: Vec<&str> = all.collect();
    type Pick = fn(&mpopi::experiment::Stats) -> String;
    let lines: [(&str, Pick); 5] = [
        ("mean", |s| fmt_num(s.mean)),
        ("std", |s| fmt_num(s.std)),
        ("ci95", |s| format!("±{}", fmt_num(1.96 * s.std / (s.n as f64).sqrt()))),
        ("median", |s| fmt_num(s.median)),
        ("med95", |s| format!("{}..{}", fmt_num(s.median_ci95_low), fmt_num(s.median_ci95_high))),
    ];
    for (label, pick) in lines {
        let mut row = vec![label.to_string(), String::new()];
        for (i, c) in cols.iter().enumerate() {
            if i == 3 {
                row.push(if label == "mean" { format!("{:.0}%", 100.0 * s.success_rate) } else { String::new() });
            }
            row.push(s.get(c).map_or("-".to_string(), pick));
        }
        rows.push(row);
    }
    let widths: Vec<usize> =
        (0..header.len()).map(|c| rows.iter().map(|r| r.get(c).map_or(0, |x| x.chars().count())).max().unwrap_or(0).max(header[c].len())).collect();
    let line = |r: &[String]| r.iter().zip(&widths).map(|(x, w)| format!("{x:>w$}")).collect::<Vec<_>>().join("  ");
    println!("{}", line(&header));
    for (i, r) in rows.iter().enumerate() {
        if i == results.len() {
            println!("{}", "-".repeat(widths.iter().sum::<usize>() + 2 * (widths.len() - 1)));
        }
        println!("{}", line(r));
    }
}

fn fmt_num(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e9 {
        format!("{x:.0}")
    } else if x.abs() >= 100.0 {
        format!("{x:.1}")
    } else {
        format!("{x:.3}")
    }
}

/// Median seconds per control step and rollout-steps per second over `steps` closed-loop steps,
/// on a pool of `threads` threads. `record` turns on the planner's recording of every AIS
/// iteration (what the page uses); `reference` rolls out by clone-and-step instead of batches.
fn time_steps<E: Environment>(env: &E, settings: &PlannerSettings, steps: usize, record: bool) -> (f64, f64) {
    time_steps_with(env, settings, steps, Path { record, reference: false, threads: 1 })
}

/// How [`time_steps_with`] runs the planner.
#[derive(Clone, Copy)]
struct Path {
    record: bool,
    reference: bool,
    threads: usize,
}

fn time_steps_with<E: Environment>(env: &E, settings: &PlannerSettings, steps: usize, path: Path) -> (f64, f64) {
    // The fastest of three identical runs (one for short runs): a shared machine only ever adds.
    let repeats = if steps >= 20 { 3 } else { 1 };
    (0..repeats).map(|_| time_once(env, settings, steps, path)).fold((f64::INFINITY, 0.0), |best, r| if r.0 < best.0 { r } else { best })
}

fn time_once<E: Environment>(env: &E, settings: &PlannerSettings, steps: usize, path: Path) -> (f64, f64) {
    let mut env = env.clone();
    env.reset(1);
    let mut planner = Planner::new(&env, settings.clone(), 1).expect("bench settings are valid");
    planner.set_recording(path.record);
    planner.set_reference_rollouts(path.reference);
    let mut times = Vec::with_capacity(steps);
    let mut rollout_steps = 0usize;
    let mut total = 0.0;
    mpopi::experiment::with_threads(path.threads, || {
        for _ in 0..steps {
            let t0 = Instant::now();
            let a = planner.plan(&env).to_vec();
            let dt = t0.elapsed().as_secs_f64();
            times.push(dt);
            total += dt;
            rollout_steps += planner.status().rollouts * settings.horizon;
            env.step(&a);
            if env.done() {
                env.reset(1);
            }
        }
    });
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], rollout_steps as f64 / total)
}

/// Estimates the share of a control step spent in the exact distance query: times as many
/// queries as one MPPI step makes (K·T·cars, on positions along the track) against the step.
fn distance_share(env: &CarRacing, steps: usize) {
    let cars = env.num_cars();
    let s = PlannerSettings { samples: 1000, ..PlannerSettings::car_racing(Method::Mppi, cars) };
    let (step_time, _) = time_steps(env, &s, steps, false);
    let track = env.track();
    let queries = s.samples * s.horizon * cars;
    let points: Vec<[f64; 2]> = (0..queries)
        .map(|i| {
            let p = track.point_at((i as f64 * 0.37) % track.length());
            [p[0] + 3.0, p[1] - 2.0]
        })
        .collect();
    // The fastest of five passes: the query is short, so one pass is at the mercy of the machine.
    let mut query_time = f64::INFINITY;
    let mut sum = 0.0;
    for _ in 0..5 {
        let t0 = Instant::now();
        sum = 0.0;
        for p in &points {
            sum += track.distance(p[0], p[1], mpopi::env::car::DistanceMode::Exact);
        }
        query_time = query_time.min(t0.elapsed().as_secs_f64());
    }
    println!(
        "  scalar distance query: {:.0} ns each, {:.1}% of an MPPI 1000x1 step with {cars} car(s) if made one by one (the batched rollout queries a lane register at once; checksum {:.1})",
        query_time / queries as f64 * 1e9,
        100.0 * query_time / step_time,
        sum
    );
}

fn bench(args: &[String]) -> Result<(), String> {
    let f = Flags::parse(args, &["threads"], &["quick"])?;
    let steps = if f.has("quick") { 5 } else { 20 };
    let all = f.num("threads")?.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    println!("mpopi bench: median ms per control step over {steps} closed-loop steps from the start, fastest of {} runs", if steps >= 20 { 3 } else { 1 });
    println!("  batched = the environment's batched rollout (car: SIMD lanes, {}), reference = clone and step", lanes_in_use());
    println!("  each row ran in this one process, so the ratios compare like with like");
    println!(
        "{:<22} {:<14} {:>9} {:>10} {:>10} {:>8} {:>10} {:>8} {:>8} {:>12}",
        "workload", "planner", "K x L", "batched", "reference", "speedup", format!("{all} thr"), "scaling", "vs MPPI", "rollout-st/s"
    );
    let budgets = |method: Method| if method == Method::Mppi { (1000, 1) } else { (200, 5) };
    let mut mppi_time = 0.0;
    let mut row = |workload: &str, method: Method, s: &PlannerSettings, env_row: &dyn Fn(Path) -> (f64, f64), compare: bool| {
        let (one, rate) = env_row(Path { record: false, reference: false, threads: 1 });
        let (reference, _) = env_row(Path { record: false, reference: true, threads: 1 });
        let (many, _) = if all > 1 { env_row(Path { record: false, reference: false, threads: all }) } else { (one, rate) };
        if compare && method == Method::Mppi {
            mppi_time = one;
        }
        let vs = if compare { format!("{:.2}", one / mppi_time) } else { "-".into() };
        println!(
            "{:<22} {:<14} {:>9} {:>10.3} {:>10.3} {:>7.2}x {:>10.3} {:>7.2}x {:>8} {:>12.0}",
            workload,
            method.label().trim_start_matches("MPOPI "),
            format!("{}x{}", s.samples, s.ais_iterations),
            one * 1e3,
            reference * 1e3,
            reference / one,
            many * 1e3,
            one / many,
            vs,
            rate
        );
    };
    for method in Method::ALL {
        let (k, l) = budgets(method);
        let s = PlannerSettings { samples: k, ais_iterations: l, ..PlannerSettings::mountain_car(method) };
        row("mountain-car T=15", method, &s, &|p| time_steps_with(&MountainCar::new(), &s, steps, p), true);
    }
    for method in Method::ALL {
        let (k, l) = budgets(method);
        let s = PlannerSettings {
            samples: k,
            ais_iterations: l,
            horizon: 50,
            lambda: 1.0,
            lambda_ais: 2.0,
            action_std: vec![0.5, 0.5],
            ..PlannerSettings::mountain_car(method)
        };
        row("point mass T=50", method, &s, &|p| time_steps_with(&PointMass::new(), &s, steps, p), true);
    }
    for (cars, target_k) in [(1, 1125), (4, 1500)] {
        let env = CarRacing::new(cars).map_err(|e| e.to_string())?;
        let workload = format!("car racing, {cars} car(s)");
        let s = PlannerSettings { samples: target_k, ..PlannerSettings::car_racing(Method::Mppi, cars) };
        row(&workload, Method::Mppi, &s, &|p| time_steps_with(&env, &s, steps, p), false);
        for method in Method::ALL {
            let (k, l) = budgets(method);
            let s = PlannerSettings { samples: k, ais_iterations: l, ..PlannerSettings::car_racing(method, cars) };
            row(&workload, method, &s, &|p| time_steps_with(&env, &s, steps, p), true);
        }
        distance_share(&env, steps);
        let s = PlannerSettings { samples: 375, ais_iterations: 3, ..PlannerSettings::car_racing(Method::Ce, cars) };
        // Alternate off/on three times and keep each side's fastest median, to cancel drift.
        let (mut off, mut on) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..3 {
            off = off.min(time_steps(&env, &s, steps, false).0);
            on = on.min(time_steps(&env, &s, steps, true).0);
        }
        println!(
            "  recording every iteration (the page's mode), CE 375x3: {:.3} ms/step on vs {:.3} off ({:+.1}%)",
            on * 1e3,
            off * 1e3,
            100.0 * (on / off - 1.0)
        );
    }
    Ok(())
}

/// The lane registers the car's batched rollout uses on this CPU.
fn lanes_in_use() -> &'static str {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return "AVX-512, 8 lanes";
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            return "AVX2, 4 lanes";
        }
        return "SSE2, 2 lanes";
    }
    #[allow(unreachable_code)]
    "portable arrays, 4 lanes"
}
