//! Closed loop on the race track: one car under MPOPI-CE with K = 150, L = 5, seed 1 completes
//! two laps with zero violations. The full run needs a release build (`cargo test --release`,
//! which scripts/test.sh and CI use); a debug build runs the first 150 steps and checks that the
//! car stays clean and makes progress, so `cargo test` stays quick.

use mpopi::env::car::CarRacing;
use mpopi::experiment::run_trial;
use mpopi::{Method, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

fn metric(r: &mpopi::experiment::TrialResult, name: &str) -> f64 {
    r.value(name).unwrap_or_else(|| panic!("metric {name} missing"))
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn mpopi_ce_150x5_completes_two_clean_laps() {
    let full = !cfg!(debug_assertions) && !cfg!(target_arch = "wasm32");
    let env = if full { CarRacing::new(1).unwrap() } else { CarRacing::new(1).unwrap().with_max_steps(150) };
    let s = PlannerSettings { samples: 150, ais_iterations: 5, ..PlannerSettings::car_racing(Method::Ce, 1) };
    let r = run_trial(&env, &s, 1, 0).unwrap();
    for v in ["beta_violations", "track_violations", "collision_violations"] {
        assert_eq!(metric(&r, v), 0.0, "{v} in {r:?}");
    }
    if full {
        assert!(r.success, "two clean laps expected: {r:?}");
        assert_eq!(metric(&r, "laps"), 2.0);
        assert!(metric(&r, "lap_2_time") > metric(&r, "lap_1_time"));
    } else {
        assert_eq!(r.steps, 150);
        assert!(metric(&r, "mean_speed") > 12.0, "the car should speed up from 10 m/s: {r:?}");
    }
}
