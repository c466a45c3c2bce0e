//! What the page's inspector and the one-state comparison rest on: each sample's cost split into
//! the environment's terms (their sum is the planner's cost), a planner continued with other
//! settings, the last step re-planned on a copy, and mid-run parameter changes (on both targets).

use mpopi::disturb::Schedule;
use mpopi::env::car::CarRacing;
use mpopi::env::mountain_car::MountainCar;
use mpopi::env::point_mass::PointMass;
use mpopi::env::{rollout_by_steps, Environment};
use mpopi::experiment::run_trial_disturbed;
use mpopi::{Method, Planner, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// Plans `steps` control steps with recording on and checks, for every sample of every batch of
/// each step, that the terms add up to the cost the planner weighted.
fn check_terms<E: Environment>(mut env: E, settings: PlannerSettings, steps: usize) {
    let names = env.cost_terms().len();
    assert!(names > 0);
    let mut planner = Planner::new(&env, settings, 3).unwrap();
    planner.set_recording(true);
    for _ in 0..steps {
        let before = env.clone();
        let action = planner.plan(&env).to_vec();
        let rec = planner.record().unwrap();
        for (i, it) in rec.iterations.iter().enumerate() {
            for k in 0..it.costs.len() {
                let t = rec.sample_terms(&before, i, k).unwrap();
                assert_eq!(t.terms.len(), names);
                // α = 1: the cost is the rollout's, to the bit, and the terms sum to it.
                assert_eq!(t.cost.to_bits(), it.costs[k].to_bits());
                assert_eq!(t.rollout_cost.to_bits(), t.cost.to_bits(), "iteration {i} sample {k}");
                assert_eq!(t.control_cost, 0.0);
                let sum: f64 = t.terms.iter().sum();
                assert!((sum - t.cost).abs() <= 1e-9 * t.cost.abs().max(1.0), "{sum} vs {}", t.cost);
            }
        }
        // The plan: its rollout cost is the reference rollout's, and its terms sum to it.
        let plan = rec.plan_terms(&before);
        let mut cost = [0.0];
        rollout_by_steps(&before, &rec.plan_controls, rec.horizon, &mut cost, None);
        assert_eq!(plan.cost.to_bits(), cost[0].to_bits());
        let sum: f64 = plan.terms.iter().sum();
        assert!((sum - plan.cost).abs() <= 1e-9 * plan.cost.abs().max(1.0));
        env.step(&action);
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn every_sample_cost_is_the_sum_of_its_terms() {
    let mut car = CarRacing::new(1).unwrap();
    car.reset(1);
    let mut s = PlannerSettings::car_racing(Method::Ce, 1);
    (s.samples, s.ais_iterations, s.horizon) = (70, 3, 20);
    check_terms(car, s, 3);
    let mut cars = CarRacing::new(3).unwrap();
    cars.reset(1);
    assert_eq!(cars.cost_terms().len(), 6);
    let mut s = PlannerSettings::car_racing(Method::Mppi, 3);
    (s.samples, s.horizon) = (40, 15);
    check_terms(cars, s, 2);
    let mut mc = MountainCar::new();
    mc.reset(2);
    check_terms(mc, PlannerSettings::mountain_car(Method::Pmc), 4);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_terms_of_a_step_are_its_reward_and_a_world_without_terms_still_works() {
    let mut a = CarRacing::new(2).unwrap();
    a.reset(1);
    let mut b = a.clone();
    let mut terms = [0.0; 6];
    for t in 0..30 {
        let u = [0.3 * (t as f64 * 0.2).sin(), 0.8, -0.2, 1.0];
        let r = a.step(&u);
        assert_eq!(b.step_terms(&u, &mut terms).to_bits(), r.to_bits());
    }
    // A world that does not split its cost: no terms, the cost is still the rollout's.
    let pm = PointMass::new();
    assert!(pm.cost_terms().is_empty());
    let controls = vec![0.5; 2 * 10];
    let mut cost = [0.0];
    rollout_by_steps(&pm, &controls, 10, &mut cost, None);
    let mut none: [f64; 0] = [];
    assert_eq!(mpopi::env::rollout_terms(&pm, &controls, 10, &mut none).to_bits(), cost[0].to_bits());
}

fn car_actions(planner: &mut Planner, env: &mut CarRacing, steps: usize) -> Vec<u64> {
    let mut out = Vec::new();
    for _ in 0..steps {
        let a = planner.plan(env).to_vec();
        env.step(&a);
        out.extend(a.iter().map(|x| x.to_bits()));
    }
    out
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn recording_and_a_re_plan_change_no_bit_of_the_run() {
    let mut s = PlannerSettings::car_racing(Method::Ce, 1);
    (s.samples, s.ais_iterations, s.horizon) = (64, 3, 20);
    let run = |record: bool, replan: bool| {
        let mut env = CarRacing::new(1).unwrap();
        env.reset(1);
        let mut p = Planner::new(&env, s.clone(), 9).unwrap();
        p.set_recording(record);
        let mut out = car_actions(&mut p, &mut env, 4);
        if replan {
            let mut other = PlannerSettings::car_racing(Method::Mppi, 1);
            (other.samples, other.horizon) = (64, 20);
            let copy = p.replan_last(&env, p.nominal(), other).unwrap();
            assert_eq!(copy.record().unwrap().iterations.len(), 1);
        }
        out.extend(car_actions(&mut p, &mut env, 4));
        out
    };
    let plain = run(false, false);
    assert_eq!(run(true, false), plain);
    assert_eq!(run(true, true), plain);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_re_plan_from_one_state_draws_the_same_first_batch() {
    let mut env = CarRacing::new(1).unwrap();
    env.reset(1);
    let mut s = PlannerSettings::car_racing(Method::Mppi, 1);
    (s.samples, s.horizon) = (96, 20);
    let mut p = Planner::new(&env, s.clone(), 4).unwrap();
    p.set_recording(true);
    car_actions(&mut p, &mut env, 3);
    let before = env.clone();
    let nominal = p.nominal().to_vec();
    p.plan(&env);
    let own = p.record().unwrap().iterations[0].costs.clone();
    // MPPI itself re-planned on a copy: the same step to the bit.
    let same = p.replan_last(&before, &nominal, s.clone()).unwrap();
    assert_eq!(same.record().unwrap().iterations[0].costs, own);
    assert_eq!(same.nominal(), p.nominal());
    // CE with the same K: its first batch is MPPI's batch (same noise, same proposal).
    let mut ce = PlannerSettings::car_racing(Method::Ce, 1);
    (ce.samples, ce.ais_iterations, ce.horizon) = (96, 3, 20);
    let other = p.replan_last(&before, &nominal, ce).unwrap();
    let rec = other.record().unwrap();
    assert_eq!(rec.iterations.len(), 3);
    assert_eq!(rec.iterations[0].costs, own);
    assert_ne!(rec.iterations[2].costs, own);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn parameter_changes_parse_print_and_refuse_bad_values() {
    let s = Schedule::parse("40:set:lambda=50, 5:kick:1,40:set:method=mppi,40:set:ais_iterations=1").unwrap();
    assert_eq!(s.to_string(), "5:kick:1,40:set:lambda=50,40:set:method=mppi,40:set:ais_iterations=1");
    assert_eq!(Schedule::parse(&s.to_string()).unwrap(), s);
    let ce = PlannerSettings::car_racing(Method::Ce, 1);
    let next = s.settings_at(40, &ce, 2).unwrap().unwrap();
    assert_eq!((next.lambda, next.method, next.ais_iterations), (50.0, Method::Mppi, 1));
    assert!(s.settings_at(41, &ce, 2).unwrap().is_none());
    s.check(&ce, 2).unwrap();
    for (bad, why) in
        [("3:set:lambda", "FIELD=VALUE"), ("3:set:speed=2", "FIELD one of"), ("3:set:samples=1.5", "whole")]
    {
        let e = Schedule::parse(bad).unwrap_err();
        assert!(e.starts_with("invalid disturb") && e.contains(why), "{e}");
    }
    // Legal alone, not together with the settings it meets: refused before the run.
    let e = Schedule::parse("9:set:method=mppi").unwrap().check(&ce, 2).unwrap_err();
    assert_eq!(e.parameter, "disturb");
    assert!(e.to_string().contains("9:set:method=mppi") && e.to_string().contains("ais_iterations"), "{e}");
    let long = format!("1:set:lambda={}", "9".repeat(500));
    assert!(Schedule::parse(&long).unwrap_err().len() < 200);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_mid_run_change_replays_to_the_bit_and_changes_the_run() {
    let mut s = PlannerSettings::car_racing(Method::Ce, 1);
    (s.samples, s.ais_iterations, s.horizon) = (40, 2, 20);
    let env = CarRacing::new(1).unwrap().with_max_steps(25);
    let changed = Schedule::parse("10:set:lambda=500,15:set:samples=24").unwrap();
    let a = run_trial_disturbed(&env, &s, 1, 0, &changed).unwrap();
    let b = run_trial_disturbed(&env, &s, 1, 0, &changed).unwrap();
    let plain = run_trial_disturbed(&env, &s, 1, 0, &Schedule::none()).unwrap();
    assert_eq!(a.digest, b.digest);
    assert_ne!(a.digest, plain.digest);
    // A change to the value already in force continues the same run.
    let same = Schedule::parse("10:set:lambda=10").unwrap();
    assert_eq!(run_trial_disturbed(&env, &s, 1, 0, &same).unwrap().digest, plain.digest);
    let bad = Schedule::parse("10:set:samples=0").unwrap();
    assert_eq!(run_trial_disturbed(&env, &s, 1, 0, &bad).unwrap_err().parameter, "disturb");
}
