//! Why μΣ-AIS and PMC fail Table I's K = 150 splits with four cars and fall short at K = 375
//! (docs/results.md): at the reference's λ_ais = 20 the four cars' costs spread over hundreds, so
//! the first batch's AIS weights put nearly all their mass on one sample (ESS ≈ 1). μΣ-AIS's
//! weighted covariance and PMC's resampled one are then about zero (plus the 1e-8 jitter): every
//! later batch is copies of that one sequence, at K = 150 and K = 375 alike. CE (elites with
//! shrinkage) and μ-AIS (the mean only) keep exploring.
//! `cargo test --release --test proposal_collapse -- --nocapture` prints the figures.

use mpopi::ais::{effective_sample_size, softmax_weights};
use mpopi::env::car::CarRacing;
use mpopi::env::Environment;
use mpopi::{Method, Planner, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// Per batch of the first control step from the 4-car start (seed 1): the ESS of the AIS weights
/// exp(−(S_k − min S)/λ_ais), and the drawn controls' spread (the mean over the m·T entries of
/// the standard deviation across the K samples).
fn first_step(method: Method, samples: usize, iterations: usize) -> Vec<(f64, f64)> {
    first_step_at(method, samples, iterations, PlannerSettings::car_racing(method, 4).lambda_ais)
}

/// [`first_step`] with the AIS temperature `lambda_ais`.
fn first_step_at(method: Method, samples: usize, iterations: usize, lambda_ais: f64) -> Vec<(f64, f64)> {
    let mut env = CarRacing::new(4).unwrap();
    env.reset(1);
    let settings =
        PlannerSettings { samples, ais_iterations: iterations, lambda_ais, ..PlannerSettings::car_racing(method, 4) };
    let lambda_ais = settings.lambda_ais;
    let mut planner = Planner::new(&env, settings, 1).unwrap();
    planner.set_recording(true);
    planner.plan(&env);
    let record = planner.record().unwrap();
    let n = record.horizon * env.action_dim();
    record
        .iterations
        .iter()
        .map(|it| {
            let mut w = vec![0.0; it.costs.len()];
            assert!(softmax_weights(&it.costs, lambda_ais, &mut w), "{method:?}: no finite cost");
            let ess = effective_sample_size(&w);
            let k = it.costs.len();
            let spread = (0..n)
                .map(|j| {
                    let col = (0..k).map(|i| it.controls[i * n + j]);
                    let mean = col.clone().sum::<f64>() / k as f64;
                    (col.map(|x| (x - mean) * (x - mean)).sum::<f64>() / k as f64).sqrt()
                })
                .sum::<f64>()
                / n as f64;
            (ess, spread)
        })
        .collect()
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn mean_cov_ais_and_pmc_collapse_after_one_batch_with_four_cars() {
    // Table I's K = 150 split at 750, and the K = 375 split at 1500 (which does better, but not
    // because the proposal survives: it is then the best of 375 samples instead of 150).
    for (samples, iterations) in [(150, 5), (375, 4)] {
        for method in [Method::MuSigma, Method::Pmc, Method::Mu, Method::Ce] {
            check(method, samples, iterations);
        }
    }
}

/// Asserts one method's first-step batches: collapsed after one update, or still exploring.
fn check(method: Method, samples: usize, iterations: usize) {
    let batches = first_step(method, samples, iterations);
    let shown: Vec<String> = batches.iter().map(|(e, s)| format!("ESS {e:.1}, spread {s:.4}")).collect();
    eprintln!("{} {samples}×{iterations}: {}", method.label(), shown.join(" | "));
    assert_eq!(batches.len(), iterations, "{method:?}");
    let (ess0, spread0) = batches[0];
    assert!(ess0 < 2.0, "{method:?}: the first batch's AIS weights have ESS {ess0}, expected about 1");
    assert!(spread0 > 0.2, "{method:?}: the first batch is drawn from Σ (spread {spread0})");
    let later = batches[1..].iter().map(|b| b.1).fold(0.0, f64::max);
    match method {
        // Collapsed: later batches spread less than 1 % of the first's.
        Method::MuSigma | Method::Pmc => {
            assert!(later < 0.01 * spread0, "{method:?}: spread {later} after one update")
        }
        // Still exploring: every batch keeps more than half the first's spread.
        _ => {
            let least = batches[1..].iter().map(|b| b.1).fold(f64::INFINITY, f64::min);
            assert!(least > 0.5 * spread0, "{method:?}: spread fell to {least} of {spread0}");
        }
    }
}

/// The converse (issue 24's departure from the reference): at λ_ais = 1000 the first batch's AIS
/// weights spread over tens of samples, and μΣ-AIS's and PMC's proposals keep a spread after the
/// update instead of collapsing onto one sequence.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_larger_lambda_ais_keeps_the_spread() {
    for method in [Method::MuSigma, Method::Pmc] {
        let batches = first_step_at(method, 150, 5, 1000.0);
        let shown: Vec<String> = batches.iter().map(|(e, s)| format!("ESS {e:.1}, spread {s:.4}")).collect();
        eprintln!("{} 150×5 at λ_ais = 1000: {}", method.label(), shown.join(" | "));
        let (ess0, spread0) = batches[0];
        assert!(ess0 > 10.0, "{method:?}: the first batch's AIS weights have ESS {ess0} at λ_ais = 1000");
        let after = batches[1].1;
        assert!(after > 0.1 * spread0, "{method:?}: spread {after} after one update, of {spread0}");
    }
}
