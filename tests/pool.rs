//! The rollout pool's path gives the same run as the planner's own: each control step drawn by
//! the planner (`draw_batch`), split into pieces of whole units of 8 samples (which need not
//! fall on the planner's chunks of 64), rolled out on replicas of the
//! world that replay the episode's log, and taken back in sample order (`take_rollouts`). For 1,
//! 2 and 3 workers the digest equals the CLI's trial, and every recorded batch (costs, penalty
//! marks, traces) equals the in-place one, natively and in wasm, in car racing, the 2-D lesson, MountainCar and
//! CartPole, with pushes, a mid-run settings change and a control cost (α < 1).

use mpopi::disturb::Schedule;
use mpopi::env::car::CarRacing;
use mpopi::env::cart_pole::CartPole;
use mpopi::env::mountain_car::MountainCar;
use mpopi::env::valley::Valley;
use mpopi::env::Environment;
use mpopi::episode::Episode;
use mpopi::experiment::run_trial_disturbed;
use mpopi::planner::{Ask, StepRecord};
use mpopi::pool::{pieces, Replica};
use mpopi::{Method, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// Plans and takes one control step the pool's way with `workers` replicas.
fn pooled_step<E: Environment>(run: &mut Episode<E>, replicas: &mut [Replica<E>]) {
    run.prepare().unwrap();
    run.planner.begin_step(&run.env);
    while let Ask::Batch { iteration, samples } = run.planner.ask() {
        let horizon = run.planner.settings().horizon;
        let record = run.planner.record().is_some();
        let controls = run.planner.draw_batch(iteration).to_vec();
        let n = controls.len() / samples;
        let mut results = Vec::new();
        for (piece, replica) in pieces(samples, replicas.len()).into_iter().zip(replicas.iter_mut()) {
            replica.apply(&run.log[replica.applied()..]);
            results.push((piece.clone(), replica.roll_out(&controls[piece.start * n..piece.end * n], horizon, record)));
        }
        for (piece, rollouts) in &results {
            run.planner.take_rollouts(piece.clone(), rollouts).unwrap();
        }
        run.planner.tell(&run.env, false);
    }
    run.apply_action();
}

/// The batches of a step, as compared: costs, penalty marks and traces of every batch.
fn batches(rec: &StepRecord) -> Vec<(Vec<f64>, Vec<bool>, Vec<f32>)> {
    rec.iterations.iter().map(|it| (it.costs.clone(), it.penalised.clone(), it.traces.clone())).collect()
}

/// A whole episode (at most `steps` steps) the pool's way against the planner's own, recorded.
fn check<E: Environment>(name: &str, env: &E, settings: PlannerSettings, seed: u64, disturb: &str, steps: usize) {
    let schedule = Schedule::parse(disturb).unwrap();
    for workers in [1, 2, 3] {
        let mut own = Episode::new(env, settings.clone(), seed, schedule.clone()).unwrap();
        let mut pooled = Episode::new(env, settings.clone(), seed, schedule.clone()).unwrap();
        own.planner.set_recording(true);
        pooled.planner.set_recording(true);
        let mut replicas: Vec<Replica<E>> = (0..workers).map(|_| Replica::new(env, seed)).collect();
        while !own.env.done() && own.steps < steps {
            own.step().unwrap();
            pooled_step(&mut pooled, &mut replicas);
            let (a, b) = (own.planner.record().unwrap(), pooled.planner.record().unwrap());
            assert_eq!(batches(a), batches(b), "{name}, {workers} workers, step {}", own.steps);
            assert_eq!(own.digest.value(), pooled.digest.value(), "{name}, {workers} workers, step {}", own.steps);
        }
        assert_eq!(own.action, pooled.action);
    }
    // Unrecorded and to the end: the CLI's trial.
    if steps == usize::MAX {
        let cli = run_trial_disturbed(env, &settings, seed, 0, &schedule).unwrap();
        let mut pooled = Episode::new(env, settings.clone(), seed, schedule).unwrap();
        let mut replicas: Vec<Replica<E>> = (0..3).map(|_| Replica::new(env, seed)).collect();
        while !pooled.env.done() {
            pooled_step(&mut pooled, &mut replicas);
        }
        assert_eq!(pooled.digest.value(), cli.digest, "{name}: the CLI's digest");
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn car_racing_pooled_equals_in_place() {
    let env = CarRacing::new(2).unwrap().with_max_steps(8);
    let s =
        PlannerSettings { samples: 150, ais_iterations: 3, alpha: 0.8, ..PlannerSettings::car_racing(Method::Ce, 2) };
    check("car-racing CE 150×3, α = 0.8", &env, s, 4, "3:kick:2,5:set:samples=130", usize::MAX);
    let s = PlannerSettings { samples: 200, ..PlannerSettings::car_racing(Method::Mppi, 2) };
    check("car-racing MPPI 200", &env, s, 4, "2:kick:-1", usize::MAX);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_lesson_pooled_equals_in_place() {
    check("valley MPPI 200", &Valley::new(30), PlannerSettings::valley(Method::Mppi), 3, "2:kick:5", usize::MAX);
    let s = PlannerSettings { samples: 130, ..PlannerSettings::valley(Method::Cma) };
    check("valley CMA-ES 130×5", &Valley::new(30), s, 3, "", usize::MAX);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn mountain_car_and_cart_pole_pooled_equal_in_place() {
    let s = PlannerSettings { samples: 150, ..PlannerSettings::mountain_car(Method::Mppi) };
    check("mountain-car MPPI 150", &MountainCar::new(), s, 2, "10:kick:3", 60);
    let s = PlannerSettings { samples: 140, ..mpopi::env::cart_pole::defaults(Method::MuSigma) };
    check("cart-pole μΣ 140×5", &CartPole::new(), s, 5, "20:kick:10,40:kick:-10", usize::MAX);
}

/// A recorded piece that starts inside a chunk is refused until the piece before it is taken,
/// and a piece outside the batch is refused: traces never land out of order.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn pieces_out_of_order_are_refused() {
    let env = Valley::new(30);
    let mut run = Episode::new(&env, PlannerSettings::valley(Method::Mppi), 3, Schedule::default()).unwrap();
    run.planner.set_recording(true);
    run.prepare().unwrap();
    run.planner.begin_step(&run.env);
    let Ask::Batch { iteration, samples } = run.planner.ask() else { panic!("a batch is asked") };
    let controls = run.planner.draw_batch(iteration).to_vec();
    let n = controls.len() / samples;
    let (replica, horizon) = (Replica::new(&env, 3), run.planner.settings().horizon);
    let roll = |r: std::ops::Range<usize>| replica.roll_out(&controls[r.start * n..r.end * n], horizon, true);
    let err = run.planner.take_rollouts(24..samples, &roll(24..samples)).unwrap_err();
    assert!(err.contains("the piece before them was not taken first"), "{err}");
    assert!(run.planner.take_rollouts(0..samples + 8, &roll(0..samples)).is_err());
    run.planner.take_rollouts(0..24, &roll(0..24)).unwrap();
    run.planner.take_rollouts(24..samples, &roll(24..samples)).unwrap();
}
