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
        ("12:shove:1", "the KINDs are kick, set and nominal"),
        ("x:kick:1", "STEP"),
        ("1:kick", "three parts"),
        ("1:kick:nan", "finite"),
        ("1:kick:99", "finite"),
    ] {
        let e = Schedule::parse(bad).unwrap_err();
        assert!(e.starts_with("invalid disturb") && e.contains(bad) && e.contains(why), "{e}");
    }
    // Every bad entry is named, the first five of them, and long ones are cut.
    let e = Schedule::parse("1:kick:1,x:kick:1,2:shove:1,3:kick:99").unwrap_err();
    assert!(e.starts_with("invalid disturb: 3 bad entries: \"x:kick:1\""), "{e}");
    assert!(e.contains("\"2:shove:1\"") && e.contains("\"3:kick:99\""), "{e}");
    let many: Vec<String> = (0..8).map(|i| format!("{i}:boom:1")).collect();
    let e = Schedule::parse(&many.join(",")).unwrap_err();
    assert!(e.contains("8 bad entries") && e.contains("and 3 more") && !e.contains("5:boom"), "{e}");
    let long = format!("1:kick:{}", "9".repeat(5000));
    let e = Schedule::parse(&long).unwrap_err();
    assert!(e.len() < 300, "a 5000-character entry is echoed {} characters long", e.len());
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_nominal_plan_is_where_its_step_starts_and_replays() {
    let s = Schedule::parse("2:nominal:0.5/-1.25,0:nominal:1/1").unwrap();
    assert_eq!(s.nominal_at(2), Some(&[0.5, -1.25][..]));
    assert_eq!(s.to_string(), "0:nominal:1/1,2:nominal:0.5/-1.25");
    assert_eq!(Schedule::parse(&s.to_string()).unwrap(), s);
    let valley = mpopi::env::valley::Valley::new(30);
    let settings = PlannerSettings::valley(Method::Ce);
    let placed = run_trial_disturbed(&valley, &settings, 9, 0, &s).unwrap();
    assert_eq!(placed.digest, run_trial_disturbed(&valley, &settings, 9, 0, &s).unwrap().digest);
    assert_ne!(placed.digest, run_trial(&valley, &settings, 9, 0).unwrap().digest);
    // m·T values, checked against the settings in force at that step.
    let three = Schedule::parse("1:nominal:1/2/3").unwrap();
    let e = three.check(&settings, 2).unwrap_err();
    assert!(e.to_string().contains("m·T = 2 × 1 = 2 values"), "{e}");
    assert!(Schedule::parse("1:nominal:1/x").unwrap_err().contains("numbers separated by '/'"));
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

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_running_episode_takes_pushes_and_changes_for_steps_to_come_only() {
    use mpopi::episode::Episode;
    let s = PlannerSettings { samples: 20, ..PlannerSettings::mountain_car(Method::Mppi) };
    let mut run = Episode::new(&MountainCar::new(), s, 1, Schedule::none()).unwrap();
    for _ in 0..3 {
        run.step().unwrap();
    }
    run.schedule_kick(5, 2.0).unwrap();
    run.schedule_kick(4, -1.0).unwrap();
    assert_eq!(run.schedule.to_string(), "4:kick:-1,5:kick:2");
    let e = run.schedule_kick(2, 1.0).unwrap_err();
    assert_eq!(e, "invalid disturb: step 2 is already past (3 steps taken)");
    run.schedule_changes(6, "lambda=50, samples=30").unwrap();
    assert_eq!(run.schedule.changes().len(), 2);
    let before = run.schedule.clone();
    let e = run.schedule_changes(7, "samples=0").unwrap_err();
    assert!(e.contains("samples"), "{e}");
    assert_eq!(run.schedule, before, "a refused change leaves the schedule as it was");
    assert!(run.schedule_changes(1, "lambda=5").unwrap_err().contains("already past"));
    // They take effect at their steps: the change at 6, as prepare() reports.
    for step in 3..7 {
        assert_eq!(run.prepare().unwrap(), step == 6, "step {step}");
        run.act(|p, e| {
            p.plan(e);
        });
    }
    assert_eq!((run.planner.settings().lambda, run.planner.settings().samples), (50.0, 30));
}
