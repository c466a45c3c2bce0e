//! Every invalid planner setting is rejected with a message naming the parameter and its range.

use mpopi::env::mountain_car::MountainCar;
use mpopi::{Method, Planner, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

fn rejects(s: PlannerSettings, parameter: &str, fragment: &str) {
    let env = MountainCar::new();
    let err = match Planner::new(&env, s.clone(), 0) {
        Ok(_) => panic!("{s:?} was accepted; expected an error on {parameter}"),
        Err(e) => e,
    };
    assert_eq!(err.parameter, parameter, "wrong parameter named in: {err}");
    let msg = err.to_string();
    assert!(msg.contains(parameter) && msg.contains(fragment), "message '{msg}' lacks '{parameter}' or '{fragment}'");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn defaults_are_valid_for_every_method() {
    for m in Method::ALL {
        assert!(PlannerSettings::mountain_car(m).validate(1).is_ok(), "{m:?}");
        for cars in 1..=6 {
            assert!(PlannerSettings::car_racing(m, cars).validate(2 * cars).is_ok(), "{m:?} {cars}");
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn invalid_settings_are_rejected_with_their_message() {
    let ce = PlannerSettings::mountain_car(Method::Ce);
    rejects(PlannerSettings { samples: 0, ..ce.clone() }, "samples", "got 0");
    rejects(PlannerSettings { ais_iterations: 0, ..ce.clone() }, "ais_iterations", "≥ 1");
    rejects(PlannerSettings { horizon: 0, ..ce.clone() }, "horizon", "≥ 1");
    rejects(PlannerSettings { lambda: 0.0, ..ce.clone() }, "lambda", "> 0");
    rejects(PlannerSettings { lambda: -1.0, ..ce.clone() }, "lambda", "got -1");
    rejects(PlannerSettings { lambda: f64::NAN, ..ce.clone() }, "lambda", "NaN");
    rejects(PlannerSettings { alpha: 1.5, ..ce.clone() }, "alpha", "[0, 1]");
    rejects(PlannerSettings { alpha: -0.1, ..ce.clone() }, "alpha", "[0, 1]");
    // A huge value is echoed in exponent form, not as its 301 digits.
    rejects(PlannerSettings { alpha: 1e300, ..ce.clone() }, "alpha", "got 1e300,");
    rejects(PlannerSettings { action_std: vec![0.0], ..ce.clone() }, "action_std", "positive definite");
    rejects(PlannerSettings { action_std: vec![f64::INFINITY], ..ce.clone() }, "action_std", "finite");
    rejects(PlannerSettings { action_std: vec![1.0, 1.0], ..ce.clone() }, "action_std", "1 values");
    rejects(PlannerSettings { elite_fraction: 0.05, ..ce.clone() }, "elite_fraction", "at least 2 elites");
    rejects(PlannerSettings { elite_fraction: 0.0, ..ce.clone() }, "elite_fraction", "(0, 1]");
    rejects(PlannerSettings { max_rollouts: Some(5), ..ce.clone() }, "max_rollouts", "≥ samples");
    let cma = PlannerSettings::mountain_car(Method::Cma);
    rejects(PlannerSettings { cma_sigma: 0.0, ..cma }, "cma_sigma", "> 0");
    let mu = PlannerSettings::mountain_car(Method::Mu);
    rejects(PlannerSettings { lambda_ais: -2.0, ..mu }, "lambda_ais", "> 0");
    let mppi = PlannerSettings::mountain_car(Method::Mppi);
    rejects(PlannerSettings { ais_iterations: 3, ..mppi }, "ais_iterations", "exactly 1 for MPPI");
    let pmc = PlannerSettings::mountain_car(Method::Pmc);
    rejects(PlannerSettings { samples: 1, ..pmc }, "samples", "K − 1");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn method_names_round_trip_and_unknown_names_are_explained() {
    for m in Method::ALL {
        assert_eq!(Method::parse(m.name()), Ok(m));
        let json = serde_json::to_string(&m).unwrap();
        assert_eq!(json, format!("\"{}\"", m.name()));
    }
    let e = Method::parse("mpc").unwrap_err();
    assert!(e.contains("'mpc'") && e.contains("mu-sigma"), "{e}");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn elite_count_follows_the_reference_rounding() {
    for (k, e) in [(20, 4), (50, 10), (100, 20), (125, 25), (150, 30), (200, 40), (375, 75)] {
        let s = PlannerSettings { samples: k, ..PlannerSettings::car_racing(Method::Ce, 1) };
        assert_eq!(s.elites(), e, "K = {k}");
    }
}

/// The method table is in the enum's order, and names round-trip.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_method_table_follows_the_enum() {
    for (i, m) in mpopi::Method::ALL.iter().enumerate() {
        assert_eq!(mpopi::settings::METHODS[i].method, *m);
        assert_eq!(mpopi::Method::parse(m.name()), Ok(*m));
        for p in m.info().params {
            assert!(mpopi::settings::param(p).is_some(), "{}: {p} is not a parameter", m.name());
        }
    }
}

/// Every parameter a schedule may set mid-race is one `STEP:set:` takes, and no other is.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn live_parameters_are_the_settable_ones() {
    let sample = |name: &str| match name {
        "method" => "ce",
        "cov_estimator" => "lw",
        "action_std" => "0.3",
        "samples" | "ais_iterations" | "horizon" | "max_rollouts" => "7",
        _ => "0.5",
    };
    for p in mpopi::settings::PARAMS {
        let entry = format!("3:set:{}={}", p.name, sample(p.name));
        assert_eq!(mpopi::disturb::Schedule::parse(&entry).is_ok(), p.live, "{entry}");
    }
}

/// The table's two choice rows list exactly the core's names, in its order, and say so in their
/// range; an unknown name's message lists the same names and cuts a long value.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn choice_rows_are_the_core_names() {
    let methods: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
    let estimators: Vec<&str> = mpopi::covariance::CovEstimator::ALL.iter().map(|e| e.name()).collect();
    for (row, names) in [("method", methods), ("cov_estimator", estimators)] {
        let p = mpopi::settings::param(row).unwrap();
        assert_eq!(p.choices, names.as_slice(), "{row}");
        assert_eq!(p.range, format!("one of: {}", names.join(", ")), "{row}");
    }
    let long = "x".repeat(5000);
    let message = Method::parse(&long).unwrap_err();
    assert!(message.len() < 200, "{} characters", message.len());
    assert!(message.ends_with(&format!("(expected one of: {})", Method::names())), "{message}");
}
