//! MountainCar dynamics and reward as the reference ran them, and MPOPI-CE's success rate.

use mpopi::env::mountain_car::MountainCar;
use mpopi::env::Environment;
use mpopi::experiment::run_trials;
use mpopi::{Method, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn one_step_follows_the_equations() {
    let mut car = MountainCar { position: -0.5, velocity: 0.01, steps: 0 };
    let r = car.step(&[0.7]);
    let v = 0.01 + 0.0015 * 0.7 - 0.0025 * (3.0f64 * -0.5).cos();
    assert!((car.velocity - v).abs() < 1e-15);
    assert!((car.position - (-0.5 + v)).abs() < 1e-15);
    assert!((r - (v.abs() - 1.0)).abs() < 1e-15, "reward |v| − 1 before the goal");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn walls_goal_and_cap() {
    let mut car = MountainCar { position: -1.19, velocity: -0.07, steps: 0 };
    car.step(&[-1.0]);
    assert_eq!(car.position, -1.2);
    assert_eq!(car.velocity, 0.0, "inelastic left wall");
    let mut car = MountainCar { position: 0.44, velocity: 0.02, steps: 10 };
    let r = car.step(&[1.0]);
    assert!(car.done() && car.success());
    assert!((r - (100_000.0 + car.velocity.abs())).abs() < 1e-9, "goal bonus, no −1 on the terminal step");
    let mut car = MountainCar { position: -0.5, velocity: 0.0, steps: 199 };
    let r = car.step(&[0.0]);
    assert!(car.done() && !car.success());
    assert!(r > -0.5, "no −1 once the cap ends the episode");
    let m = car.metrics();
    assert_eq!(m[0].value, Some(199.0), "the reference reports cnt − 1 = 199 when the goal is never reached");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn start_is_seeded_and_in_range() {
    let mut a = MountainCar::new();
    let mut b = MountainCar::new();
    let mut seen = Vec::new();
    for seed in 0..200 {
        a.reset(seed);
        b.reset(seed);
        assert_eq!(a, b);
        assert!((-0.6..-0.4).contains(&a.position) && a.velocity == 0.0 && a.steps == 0);
        seen.push(a.position);
    }
    seen.sort_by(f64::total_cmp);
    assert!(seen[0] < -0.59 && seen[199] > -0.41, "starts cover the interval");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn mpopi_ce_with_20_samples_and_2_iterations_reaches_the_goal() {
    let s = PlannerSettings { samples: 20, ais_iterations: 2, ..PlannerSettings::mountain_car(Method::Ce) };
    let results = run_trials(&MountainCar::new(), &s, 1, 100, 2).unwrap();
    let reached = results.iter().filter(|r| r.success).count();
    assert!(reached >= 95, "MPOPI-CE 20×2 reached the goal in {reached}/100 trials");
    // Results do not depend on the thread count.
    let one = run_trials(&MountainCar::new(), &s, 1, 6, 1).unwrap();
    for (a, b) in one.iter().zip(&results) {
        assert_eq!(a.digest, b.digest);
    }
}

/// Actions outside [−1, 1] act as the bound, as in gymnasium's MountainCarContinuous.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn out_of_range_actions_are_clamped() {
    let (mut a, mut b) = (MountainCar::new(), MountainCar::new());
    for _ in 0..30 {
        assert_eq!(a.step(&[7.5]), b.step(&[1.0]));
    }
    assert_eq!(a, b);
}
