//! Disturbance schedules: parsing, and that a pushed run replays to the bit and differs from
//! the undisturbed one (on both targets).

use mpopi::disturb::{Disturbance, Schedule};
use mpopi::env::car::CarRacing;
use mpopi::env::mountain_car::MountainCar;
use mpopi::env::Environment;
use mpopi::experiment::{run_trial, run_trial_disturbed};
use mpopi::{Method, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn schedules_parse_print_and_name_the_bad_entry() {
    let s = Schedule::parse("120:kick:3.0, 5:kick:-1.5").unwrap();
    assert_eq!(s.entries(), &[Disturbance { step: 5, value: -1.5 }, Disturbance { step: 120, value: 3.0 }]);
    assert_eq!(s.to_string(), "5:kick:-1.5,120:kick:3");
    assert_eq!(Schedule::parse(&s.to_string()).unwrap(), s);
    assert_eq!(s.kick_at(120), 3.0);
    assert_eq!(s.kick_at(121), 0.0);
    assert!(Schedule::parse("").unwrap().is_empty());
    for (bad, why) in [
        ("12:shove:1", "only KIND"),
        ("x:kick:1", "STEP"),
        ("1:kick", "three parts"),
        ("1:kick:nan", "finite"),
        ("1:kick:99", "finite"),
    ] {
        let e = Schedule::parse(bad).unwrap_err();
        assert!(e.starts_with("invalid disturb") && e.contains(bad) && e.contains(why), "{e}");
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_kick_changes_the_cars_lateral_velocity_and_yaw_rate() {
    let mut env = CarRacing::new(2).unwrap();
    env.reset(1);
    env.step(&[0.0, 0.5, 0.0, 0.5]);
    let before = env.cars().to_vec();
    env.kick(3.0);
    for (b, a) in before.iter().zip(env.cars()) {
        assert_eq!(a.vy, b.vy + 3.0);
        assert_eq!(a.r, b.r + 0.3 * 3.0);
        assert_eq!((a.x, a.y, a.vx), (b.x, b.y, b.vx));
    }
    let mut mc = MountainCar::new();
    mc.reset(1);
    mc.kick(2.0);
    assert_eq!(mc.velocity, 0.02);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_disturbed_car_run_replays_to_the_bit_and_differs_from_the_undisturbed_one() {
    let env = CarRacing::new(1).unwrap().with_max_steps(12);
    let s = PlannerSettings { samples: 64, ais_iterations: 2, ..PlannerSettings::car_racing(Method::Ce, 1) };
    let push = Schedule::parse("5:kick:3.0").unwrap();
    let plain = run_trial(&env, &s, 4, 0).unwrap();
    let one = run_trial_disturbed(&env, &s, 4, 0, &push).unwrap();
    let two = run_trial_disturbed(&env, &s, 4, 0, &push).unwrap();
    assert_eq!(one.digest, two.digest);
    assert_eq!(one.total_reward.to_bits(), two.total_reward.to_bits());
    assert_ne!(one.digest, plain.digest, "the kick changed nothing");
    // An empty schedule is the undisturbed run, and a push after the episode changes nothing.
    assert_eq!(run_trial_disturbed(&env, &s, 4, 0, &Schedule::none()).unwrap().digest, plain.digest);
    assert_eq!(
        run_trial_disturbed(&env, &s, 4, 0, &Schedule::parse("50:kick:3").unwrap()).unwrap().digest,
        plain.digest
    );
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_disturbed_mountain_car_run_is_deterministic() {
    let s = PlannerSettings::mountain_car(Method::Mppi);
    let push = Schedule::parse("10:kick:-3").unwrap();
    let plain = run_trial(&MountainCar::new(), &s, 2, 0).unwrap();
    let one = run_trial_disturbed(&MountainCar::new(), &s, 2, 0, &push).unwrap();
    assert_eq!(one.digest, run_trial_disturbed(&MountainCar::new(), &s, 2, 0, &push).unwrap().digest);
    assert_ne!(one.digest, plain.digest);
}
