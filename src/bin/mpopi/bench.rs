//! `mpopi bench`: median time per control step of every method, batched beside the reference
//! rollout, one thread beside all, relative to MPPI.

use mpopi::env::car::CarRacing;
use mpopi::env::mountain_car::MountainCar;
use mpopi::env::point_mass::PointMass;
use mpopi::env::Environment;
use mpopi::{Method, Planner, PlannerSettings};
use std::time::Instant;

/// Times a row's paths: what [`time_paths`] returns for one workload.
type TimePaths<'a> = dyn Fn(&[Path]) -> Vec<(f64, f64)> + 'a;

/// How [`time_paths`] runs one planner.
#[derive(Clone, Copy)]
struct Path {
    record: bool,
    reference: bool,
    threads: usize,
}

/// The plain path: batched rollouts, one thread, no recording; the others vary one field.
const BATCHED: Path = Path { record: false, reference: false, threads: 1 };

/// Median seconds per control step and rollout-steps per second of each path, all run in
/// lockstep: one planner per path (same seed), and at every control step each plans the same
/// state in turn (the order rotating), so drift on a shared machine hits every path alike. The
/// paths must agree to the bit (a seed's run depends on neither threads, rollout path nor
/// recording), and this checks it. The fastest of three such runs (one for short runs).
fn time_paths<E: Environment>(env: &E, settings: &PlannerSettings, steps: usize, paths: &[Path]) -> Vec<(f64, f64)> {
    let repeats = if steps >= 20 { 3 } else { 1 };
    let mut best = vec![(f64::INFINITY, 0.0); paths.len()];
    for _ in 0..repeats {
        for (b, r) in best.iter_mut().zip(time_lockstep(env, settings, steps, paths)) {
            if r.0 < b.0 {
                *b = r;
            }
        }
    }
    best
}

fn time_lockstep<E: Environment>(env: &E, settings: &PlannerSettings, steps: usize, paths: &[Path]) -> Vec<(f64, f64)> {
    let mut env = env.clone();
    env.reset(1);
    let mut runs: Vec<_> = paths
        .iter()
        .map(|p| {
            let mut planner = Planner::new(&env, settings.clone(), 1).expect("bench settings are valid");
            planner.set_recording(p.record);
            planner.set_reference_rollouts(p.reference);
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(p.threads.max(1))
                .build()
                .expect("a thread pool can be built");
            (planner, pool, Vec::with_capacity(steps), 0usize, 0.0)
        })
        .collect();
    let mut action = Vec::new();
    for step in 0..steps {
        for turn in 0..runs.len() {
            let (planner, pool, times, rollout_steps, total) = &mut runs[(step + turn) % paths.len()];
            let t0 = Instant::now();
            let a = pool.install(|| planner.plan(&env).to_vec());
            let dt = t0.elapsed().as_secs_f64();
            times.push(dt);
            *total += dt;
            *rollout_steps += planner.status().rollouts * settings.horizon;
            if turn == 0 {
                action = a;
            } else {
                assert!(
                    a.iter().map(|x| x.to_bits()).eq(action.iter().map(|x| x.to_bits())),
                    "the bench's paths planned different actions"
                );
            }
        }
        env.step(&action);
        if env.done() {
            env.reset(1);
        }
    }
    runs.into_iter()
        .map(|(_, _, mut times, rollout_steps, total)| {
            times.sort_by(f64::total_cmp);
            (times[times.len() / 2], rollout_steps as f64 / total)
        })
        .collect()
}

/// What `all` threads can give on this machine at most: `all` independent one-thread runs of
/// the same steps at once, against one alone (three rounds, fastest of each). On a machine whose
/// cores share their execution units or memory with each other (or with other tenants), they
/// slow each other down, and no parallel step scales better than `all` × alone / together.
fn parallel_ceiling<E: Environment>(env: &E, settings: &PlannerSettings, steps: usize, all: usize) -> (f64, f64) {
    let one = [BATCHED];
    let (mut alone, mut together) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..3 {
        alone = alone.min(time_lockstep(env, settings, steps, &one)[0].0);
        let runs: Vec<f64> = std::thread::scope(|scope| {
            let handles: Vec<_> =
                (0..all).map(|_| scope.spawn(|| time_lockstep(env, settings, steps, &one)[0].0)).collect();
            handles.into_iter().map(|h| h.join().expect("a bench thread finished")).collect()
        });
        together = together.min(runs.iter().sum::<f64>() / all as f64);
    }
    (together / alone, all as f64 * alone / together)
}

/// Estimates the share of a control step spent in the exact distance query: times as many
/// queries as one MPPI step makes (K·T·cars, on positions along the track) against the step.
fn distance_share(env: &CarRacing, steps: usize) {
    let cars = env.num_cars();
    let s = PlannerSettings { samples: 1000, ..PlannerSettings::car_racing(Method::Mppi, cars) };
    let (step_time, _) = time_paths(env, &s, steps, &[BATCHED])[0];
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

/// Prints the benchmark table: `quick` runs 5 steps per row instead of 20; `all` threads is the
/// pool the scaling column uses.
pub fn bench(quick: bool, all: usize, only_mujoco: bool) -> Result<(), String> {
    let steps = if quick { 5 } else { 20 };
    if only_mujoco {
        #[cfg(feature = "mujoco")]
        return mujoco_rows(steps, all);
        #[cfg(not(feature = "mujoco"))]
        return Err(format!("--mujoco: {}", mpopi::sweep::MUJOCO_MISSING));
    }
    println!(
        "mpopi bench: median ms per control step over {steps} closed-loop steps from the start, fastest of {} runs",
        if steps >= 20 { 3 } else { 1 }
    );
    println!(
        "  batched = the environment's batched rollout (car: SIMD lanes, {}), reference = clone and step",
        lanes_in_use()
    );
    println!("  each row's paths ran in lockstep (one planner each, the same states, turns rotating), so the ratios compare like with like");
    println!(
        "{:<22} {:<14} {:>9} {:>10} {:>10} {:>8} {:>10} {:>8} {:>8} {:>12}",
        "workload",
        "planner",
        "K x L",
        "batched",
        "reference",
        "speedup",
        format!("{all} thr"),
        "scaling",
        "vs MPPI",
        "rollout-st/s"
    );
    let budgets = |method: Method| if method == Method::Mppi { (1000, 1) } else { (200, 5) };
    let mut mppi_time = 0.0;
    let mut row = |workload: &str, method: Method, s: &PlannerSettings, env_row: &TimePaths, compare: bool| {
        let mut paths = vec![BATCHED, Path { reference: true, ..BATCHED }];
        if all > 1 {
            paths.push(Path { threads: all, ..BATCHED });
        }
        let times = env_row(&paths);
        let ((one, rate), (reference, _)) = (times[0], times[1]);
        let (many, _) = times.get(2).copied().unwrap_or((one, rate));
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
        row("mountain-car T=15", method, &s, &|p| time_paths(&MountainCar::new(), &s, steps, p), true);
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
        row("point mass T=50", method, &s, &|p| time_paths(&PointMass::new(), &s, steps, p), true);
    }
    for (cars, target_k) in [(1, 1125), (4, 1500)] {
        let env = CarRacing::new(cars).map_err(|e| e.to_string())?;
        let workload = format!("car racing, {cars} car(s)");
        let s = PlannerSettings { samples: target_k, ..PlannerSettings::car_racing(Method::Mppi, cars) };
        row(&workload, Method::Mppi, &s, &|p| time_paths(&env, &s, steps, p), false);
        for method in Method::ALL {
            let (k, l) = budgets(method);
            let s = PlannerSettings { samples: k, ais_iterations: l, ..PlannerSettings::car_racing(method, cars) };
            row(&workload, method, &s, &|p| time_paths(&env, &s, steps, p), true);
        }
        distance_share(&env, steps);
        if all > 1 {
            let s = PlannerSettings { samples: 1000, ..PlannerSettings::car_racing(Method::Mppi, cars) };
            let (slowdown, ceiling) = parallel_ceiling(&env, &s, steps, all);
            println!(
                "  parallel ceiling, MPPI 1000x1: {all} independent 1-thread runs at once each take {slowdown:.2}x as long as one alone, so {all} threads can scale a step by at most {ceiling:.2}x on this machine"
            );
        }
        let s = PlannerSettings { samples: 375, ais_iterations: 3, ..PlannerSettings::car_racing(Method::Ce, cars) };
        // Off and on in lockstep, three rounds, each side's fastest median.
        let (mut off, mut on) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..3 {
            let t = time_paths(&env, &s, steps, &[BATCHED, Path { record: true, ..BATCHED }]);
            off = off.min(t[0].0);
            on = on.min(t[1].0);
        }
        println!(
            "  recording every iteration (the page's mode), CE 375x3: {:.3} ms/step on vs {:.3} off ({:+.1}%)",
            on * 1e3,
            off * 1e3,
            100.0 * (on / off - 1.0)
        );
    }
    #[cfg(feature = "mujoco")]
    mujoco_rows(steps, all)?;
    Ok(())
}

/// MuJoCo rows: the planner's control step on 1 and `all` threads beside a bare loop of as many
/// `mj_step` calls (K·L rollouts of T control steps of 5 substeps, each from a copy of the same
/// state, controls drawn as the planner's first batch draws them: clamp(0.5·z), z ~ N(0, 1)) on
/// as many threads: the physical limit of this build.
#[cfg(feature = "mujoco")]
fn mujoco_rows(steps: usize, all: usize) -> Result<(), String> {
    use mpopi::env::mujoco::{native::MujocoEnv, Robot, FRAME_SKIP};
    use mujoco_rs::prelude::MjData;
    println!(
        "MuJoCo 3.3.7 (native): ms per control step, planner against a bare loop of the same mj_step calls (median of {steps} steps)"
    );
    println!(
        "{:<14} {:<8} {:>7} {:>10} {:>10} {:>9} {:>10} {:>10} {:>9} {:>9}",
        "robot",
        "planner",
        "K x L",
        "1 thr",
        "bare 1",
        "overhead",
        format!("{all} thr"),
        format!("bare {all}"),
        "overhead",
        "scaling"
    );
    for robot in Robot::ALL {
        let env = MujocoEnv::new(robot)?;
        for (method, k, l) in [(Method::Mppi, 250, 1), (Method::Ce, 50, 5)] {
            let s = PlannerSettings {
                samples: k,
                ais_iterations: l,
                ..PlannerSettings::mujoco(method, robot.action_dim())
            };
            let times = time_paths(&env, &s, steps, &[BATCHED, Path { threads: all, ..BATCHED }]);
            let bare = |threads: usize| {
                let rollouts = k * l;
                let mut best = f64::INFINITY;
                for _ in 0..3 {
                    let t0 = Instant::now();
                    let streams = &mpopi::random::Streams::new(1, mpopi::random::Domain::Noise);
                    std::thread::scope(|scope| {
                        for w in 0..threads {
                            let env = &env;
                            scope.spawn(move || {
                                let mut data = MjData::new(env.model().clone());
                                for r in (w..rollouts).step_by(threads) {
                                    env.data().copy_to(&mut data);
                                    // One stream per rollout, as the planner gives each sample one.
                                    let mut rng = streams.noise_at(0, 0, r);
                                    for _ in 0..s.horizon {
                                        for c in data.ctrl_mut() {
                                            let z: f64 = rand::RngExt::sample(&mut rng, rand_distr::StandardNormal);
                                            *c = (0.5 * z).clamp(-1.0, 1.0);
                                        }
                                        for _ in 0..FRAME_SKIP {
                                            data.step();
                                        }
                                    }
                                }
                            });
                        }
                    });
                    best = best.min(t0.elapsed().as_secs_f64());
                }
                best
            };
            let (one, many) = (times[0].0, times[1].0);
            let (bare_one, bare_many) = (bare(1), bare(all));
            println!(
                "{:<14} {:<8} {:>7} {:>10.1} {:>10.1} {:>8.1}% {:>10.1} {:>10.1} {:>8.1}% {:>8.2}x",
                robot.name(),
                method.name(),
                format!("{k}x{l}"),
                one * 1e3,
                bare_one * 1e3,
                100.0 * (one / bare_one - 1.0),
                many * 1e3,
                bare_many * 1e3,
                100.0 * (many / bare_many - 1.0),
                one / many
            );
        }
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
