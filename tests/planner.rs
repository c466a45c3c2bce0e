//! The shared planning loop: L = 1 ≡ MPPI for every strategy, weights, ESS, non-finite costs,
//! the anytime budget, recording, and that AIS iterations actually improve the plan.

use mpopi::ais::{effective_sample_size, softmax_weights};
use mpopi::env::mountain_car::MountainCar;
use mpopi::env::point_mass::PointMass;
use mpopi::env::{Environment, Metric};
use mpopi::{Method, Planner, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// Actions of a closed-loop MountainCar episode prefix under `settings`.
fn actions(settings: &PlannerSettings, seed: u64, steps: usize, record: bool) -> Vec<f64> {
    let mut env = MountainCar::new();
    env.reset(seed);
    let mut planner = Planner::new(&env, settings.clone(), seed).unwrap();
    planner.set_recording(record);
    let mut out = Vec::new();
    for _ in 0..steps {
        let a = planner.plan(&env).to_vec();
        env.step(&a);
        out.extend(a);
    }
    out
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn every_strategy_with_one_iteration_is_bit_identical_to_mppi() {
    let mppi = PlannerSettings { samples: 30, ..PlannerSettings::mountain_car(Method::Mppi) };
    let reference = bits(&actions(&mppi, 11, 40, false));
    for method in Method::ALL {
        let s = PlannerSettings { method, ais_iterations: 1, ..mppi.clone() };
        assert_eq!(bits(&actions(&s, 11, 40, false)), reference, "{} with L = 1 differs from MPPI", method.name());
        if method != Method::Mppi {
            // The check is not vacuous: with L = 3 the same strategy plans differently.
            let adapted = PlannerSettings { ais_iterations: 3, ..s };
            assert_ne!(bits(&actions(&adapted, 11, 40, false)), reference, "{} ignores its iterations", method.name());
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn same_seed_same_run_and_recording_changes_nothing() {
    for method in Method::ALL {
        let s = PlannerSettings {
            ais_iterations: if method == Method::Mppi { 1 } else { 4 },
            ..PlannerSettings::mountain_car(method)
        };
        let a = actions(&s, 5, 25, false);
        assert_eq!(bits(&a), bits(&actions(&s, 5, 25, false)), "{} is not reproducible", method.name());
        assert_eq!(bits(&a), bits(&actions(&s, 5, 25, true)), "{}: recording changed the run", method.name());
        assert_ne!(bits(&a), bits(&actions(&s, 6, 25, false)), "{}: the seed is ignored", method.name());
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn softmax_weights_match_the_formula_and_sum_to_one() {
    let costs = [3.0, 1.0, 2.0, f64::NAN, f64::INFINITY];
    let mut w = [0.0; 5];
    assert!(softmax_weights(&costs, 0.5, &mut w));
    let raw: Vec<f64> = [3.0f64, 1.0, 2.0].iter().map(|c| (-(c - 1.0) / 0.5).exp()).collect();
    let eta: f64 = raw.iter().sum();
    for i in 0..3 {
        assert!((w[i] - raw[i] / eta).abs() < 1e-15, "weight {i}: {} vs {}", w[i], raw[i] / eta);
    }
    assert_eq!(&w[3..], &[0.0, 0.0], "non-finite costs must get zero weight");
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    let ess = effective_sample_size(&w);
    assert!((1.0..=3.0).contains(&ess), "ESS {ess} outside [1, finite samples]");
    // Equal costs: uniform weights, ESS = K.
    let mut u = [0.0; 4];
    softmax_weights(&[7.0; 4], 1.0, &mut u);
    assert!((effective_sample_size(&u) - 4.0).abs() < 1e-12);
    // No finite cost: reported, all zeros.
    assert!(!softmax_weights(&[f64::NAN, f64::NEG_INFINITY], 1.0, &mut u[..2]));
    assert_eq!(&u[..2], &[0.0, 0.0]);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn recorded_iterations_have_normalised_weights_and_bounded_ess() {
    for method in Method::ALL {
        let l = if method == Method::Mppi { 1 } else { 4 };
        let s = PlannerSettings { ais_iterations: l, samples: 25, ..PlannerSettings::mountain_car(method) };
        let mut env = MountainCar::new();
        env.reset(3);
        let mut p = Planner::new(&env, s.clone(), 3).unwrap();
        p.set_recording(true);
        for _ in 0..5 {
            let a = p.plan(&env).to_vec();
            let rec = p.record().unwrap();
            let status = p.status();
            assert_eq!(rec.iterations.len(), status.iterations);
            assert!(status.iterations >= 1 && status.iterations <= l);
            assert_eq!(status.rollouts, status.iterations * s.samples);
            assert!(status.ess >= 1.0 - 1e-12 && status.ess <= s.samples as f64 + 1e-9, "ESS {}", status.ess);
            for it in &rec.iterations {
                assert!((it.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
                assert!(it.ess >= 1.0 - 1e-12 && it.ess <= s.samples as f64 + 1e-9);
                assert_eq!(it.traces.len(), s.samples * s.horizon * env.trace_len());
                assert_eq!(it.mean_trace.len(), s.horizon * env.trace_len());
            }
            let last = rec.iterations.last().unwrap();
            assert_eq!(last.ess.to_bits(), status.ess.to_bits(), "status ESS is the last batch's");
            if matches!(method, Method::Ce | Method::Cma) && rec.iterations.len() > 1 {
                let elites = s.elites() as u32;
                assert_eq!(rec.iterations[0].selected.iter().sum::<u32>(), elites);
            }
            if method == Method::Pmc && rec.iterations.len() > 1 {
                assert_eq!(rec.iterations[0].selected.iter().sum::<u32>(), s.samples as u32, "K resampled indices");
            }
            env.step(&a);
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn anytime_budget_and_stop_callback_end_the_iterations() {
    let s = PlannerSettings { ais_iterations: 6, max_rollouts: Some(45), ..PlannerSettings::mountain_car(Method::Mu) };
    let mut env = MountainCar::new();
    env.reset(1);
    let mut p = Planner::new(&env, s.clone(), 1).unwrap();
    p.plan(&env);
    assert_eq!(p.status().iterations, 2, "45 rollouts allow two batches of 20");
    let s = PlannerSettings { max_rollouts: None, ..s };
    let mut p = Planner::new(&env, s, 1).unwrap();
    let mut calls = 0;
    p.plan_with(&env, &mut |progress| {
        calls += 1;
        progress.iterations >= 3
    });
    assert_eq!(p.status().iterations, 3);
    assert_eq!(calls, 3);
}

/// A 1-D world whose reward is NaN (or every reward is NaN) to test the planner's guards.
#[derive(Clone)]
struct Poisoned {
    all: bool,
    x: f64,
}

impl Environment for Poisoned {
    fn action_dim(&self) -> usize {
        1
    }
    fn action_bounds(&self, _: usize) -> (f64, f64) {
        (-1.0, 1.0)
    }
    fn reset(&mut self, _: u64) {
        self.x = 0.0;
    }
    fn step(&mut self, a: &[f64]) -> f64 {
        self.x += a[0];
        if self.all || a[0] > 0.3 {
            f64::NAN
        } else {
            -(self.x - 0.5).abs()
        }
    }
    fn done(&self) -> bool {
        false
    }
    fn success(&self) -> bool {
        false
    }
    fn trace_len(&self) -> usize {
        1
    }
    fn trace(&self, out: &mut Vec<f32>) {
        out.push(self.x as f32);
    }
    fn metrics(&self) -> Vec<Metric> {
        Vec::new()
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn non_finite_costs_never_poison_the_plan() {
    for method in Method::ALL {
        let s = PlannerSettings {
            method,
            horizon: 5,
            samples: 30,
            ais_iterations: if method == Method::Mppi { 1 } else { 3 },
            lambda: 1.0,
            lambda_ais: 1.0,
            action_std: vec![0.5],
            ..PlannerSettings::mountain_car(method)
        };
        let env = Poisoned { all: false, x: 0.0 };
        let mut p = Planner::new(&env, s.clone(), 2).unwrap();
        for _ in 0..5 {
            let a = p.plan(&env)[0];
            assert!(a.is_finite(), "{}: action {a}", method.name());
            assert!(!p.status().degenerate);
            assert!(p.nominal().iter().all(|u| u.is_finite()));
        }
        let all_bad = Poisoned { all: true, x: 0.0 };
        let mut p = Planner::new(&all_bad, s, 2).unwrap();
        let before = p.nominal().to_vec();
        let a = p.plan(&all_bad)[0];
        assert!(p.status().degenerate, "{}: all-NaN costs must be reported", method.name());
        assert_eq!(a, before[0].clamp(-1.0, 1.0), "degenerate step keeps the nominal");
        assert!(p.nominal().iter().all(|u| u.is_finite()));
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn ais_iterations_improve_closed_loop_reward_at_equal_k() {
    // The paper's claim in miniature: with the same K per batch, L = 5 AIS iterations steer the
    // point mass to its target with more reward than one batch (L = 1, i.e. MPPI with K).
    for method in [Method::Mu, Method::MuSigma, Method::Pmc, Method::Ce, Method::Cma] {
        let base = PlannerSettings {
            method,
            horizon: 20,
            samples: 40,
            lambda: 5.0,
            lambda_ais: 5.0,
            action_std: vec![1.0, 1.0],
            cma_sigma: 1.0,
            ..PlannerSettings::mountain_car(method)
        };
        let (mut one, mut five) = (0.0, 0.0);
        for seed in 0..10 {
            for (l, total) in [(1, &mut one), (5, &mut five)] {
                let mut env = PointMass::new();
                let mut p = Planner::new(&env, PlannerSettings { ais_iterations: l, ..base.clone() }, seed).unwrap();
                for _ in 0..30 {
                    let a = p.plan(&env).to_vec();
                    *total += env.step(&a);
                }
            }
        }
        eprintln!("{}: mean return L=1 {:.1}, L=5 {:.1}", method.name(), one / 10.0, five / 10.0);
        assert!(
            five > one,
            "{}: mean return with L = 5 ({}) not above L = 1 ({})",
            method.name(),
            five / 10.0,
            one / 10.0
        );
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_sequence_shifts_and_the_freed_slot_is_zero() {
    let s = PlannerSettings { horizon: 6, ..PlannerSettings::mountain_car(Method::Mppi) };
    let mut env = MountainCar::new();
    env.reset(4);
    let mut p = Planner::new(&env, s, 4).unwrap();
    p.plan(&env);
    let u = p.nominal().to_vec();
    assert_eq!(u.len(), 6);
    assert_eq!(u[5], 0.0, "last slot is U₀ = 0 after the shift");
    assert!(u[..5].iter().any(|x| *x != 0.0));
}

/// The anytime MPPI path of a time budget: stopped after N chunks it has drawn exactly N·CHUNK
/// samples and weighted all of them, so it plans exactly as `plan` with K = N·CHUNK.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn anytime_mppi_stops_after_whole_chunks_and_weights_every_sample_drawn() {
    use mpopi::env::car::CarRacing;
    use mpopi::planner::CHUNK;
    let big = PlannerSettings { samples: 10 * CHUNK, ..PlannerSettings::car_racing(Method::Mppi, 1) };
    for n in [1, 3] {
        let mut env = CarRacing::new(1).unwrap();
        env.reset(5);
        let mut twin = env.clone();
        let mut anytime = Planner::new(&env, big.clone(), 5).unwrap();
        anytime.set_recording(true);
        let small = PlannerSettings { samples: n * CHUNK, ..big.clone() };
        let mut plain = Planner::new(&env, small, 5).unwrap();
        for _ in 0..4 {
            let mut asked = 0;
            let a = anytime
                .plan_anytime(&env, &mut |p| {
                    asked += 1;
                    assert_eq!(p.rollouts, asked * CHUNK);
                    asked == n
                })
                .to_vec();
            assert_eq!(anytime.status().rollouts, n * CHUNK);
            assert_eq!(anytime.status().iterations, 1);
            let rec = &anytime.record().unwrap().iterations[0];
            assert_eq!(rec.weights.len(), n * CHUNK);
            assert!((rec.weights.iter().sum::<f64>() - 1.0).abs() < 1e-9);
            let b = plain.plan(&twin).to_vec();
            assert_eq!(bits(&a), bits(&b), "{n} chunks differ from K = {}", n * CHUNK);
            env.step(&a);
            twin.step(&b);
        }
    }
    // Never stopped, it draws all K and equals `plan`.
    let mut env = MountainCar::new();
    env.reset(3);
    let s = PlannerSettings { samples: 150, ..PlannerSettings::mountain_car(Method::Mppi) };
    let (mut p, mut q) = (Planner::new(&env, s.clone(), 3).unwrap(), Planner::new(&env, s, 3).unwrap());
    let a = p.plan_anytime(&env, &mut |_| false).to_vec();
    assert_eq!(p.status().rollouts, 150);
    assert_eq!(bits(&a), bits(q.plan(&env)));
}

/// With L > 1 the anytime path stops between AIS batches.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn anytime_mpopi_stops_between_batches() {
    let mut env = MountainCar::new();
    env.reset(3);
    let s = PlannerSettings { samples: 20, ais_iterations: 5, ..PlannerSettings::mountain_car(Method::Ce) };
    let mut p = Planner::new(&env, s, 3).unwrap();
    p.plan_anytime(&env, &mut |pr| pr.iterations == 2);
    assert_eq!((p.status().iterations, p.status().rollouts), (2, 40));
}

/// Actions of the same episode prefix, each control step driven by hand through ask/tell with
/// every batch rolled out in `pieces` ranges of whole chunks, last first (as a pool of workers
/// might return them).
fn actions_asked(settings: &PlannerSettings, seed: u64, steps: usize, pieces: usize) -> Vec<f64> {
    use mpopi::planner::{Ask, CHUNK};
    let mut env = MountainCar::new();
    env.reset(seed);
    let mut planner = Planner::new(&env, settings.clone(), seed).unwrap();
    let mut out = Vec::new();
    for _ in 0..steps {
        planner.begin_step(&env);
        let mut asked = 0;
        while let Ask::Batch { iteration, samples } = planner.ask() {
            assert_eq!(iteration, asked);
            asked += 1;
            let chunks = samples.div_ceil(CHUNK);
            let edges: Vec<usize> = (0..=pieces).map(|p| (p * chunks / pieces * CHUNK).min(samples)).collect();
            for w in edges.windows(2).rev() {
                planner.roll_out(&env, iteration, w[0]..w[1]);
            }
            planner.tell(&env, false);
        }
        let a = planner.action().to_vec();
        env.step(&a);
        out.extend(a);
    }
    out
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn ask_and_tell_with_batches_split_any_way_is_the_plan_bit_for_bit() {
    for method in Method::ALL {
        let s = PlannerSettings {
            samples: 200,
            ais_iterations: if method == Method::Mppi { 1 } else { 3 },
            ..PlannerSettings::mountain_car(method)
        };
        let planned = bits(&actions(&s, 3, 12, false));
        for pieces in [1, 2, 3, 4] {
            assert_eq!(bits(&actions_asked(&s, 3, 12, pieces)), planned, "{} in {pieces} pieces", method.name());
        }
    }
}
