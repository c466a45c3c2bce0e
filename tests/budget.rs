//! The resource guard: memory and time estimates of a planner, and the refusal of settings that
//! would crash a browser tab (capacity overflow) or plan one step for minutes.

use mpopi::budget::{check, estimate, Limits, Shape};
use mpopi::{Method, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

fn cars(n: usize, recording: bool) -> Shape {
    Shape { action_dim: 2 * n, bodies: n, bodies_are: "cars", trace_len: if recording { 2 * n } else { 0 } }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_estimate_counts_buffers_proposal_traces_and_work() {
    // MPPI, 1 car, K = 1000, T = 50: noise + controls are 2 · 1000 · 2 · 50 f64 = 1.6 MB.
    let s = PlannerSettings { samples: 1000, ..PlannerSettings::car_racing(Method::Mppi, 1) };
    let r = estimate(&s, &cars(1, false));
    assert!(r.bytes >= 1.6e6 && r.bytes < 1.7e6, "{}", r.bytes);
    assert_eq!(r.body_steps, 1000.0 * 50.0);
    // Recording adds K·T·trace_len f32 per batch (plus one for the chunk buffers).
    let rec = estimate(&s, &cars(1, true));
    assert!(rec.bytes - r.bytes >= 2.0 * 1000.0 * 50.0 * 2.0 * 4.0, "{}", rec.bytes - r.bytes);
    // CMA-ES keeps a dense (mT)² factor: with 4 cars and T = 50, mT = 400.
    let cma = PlannerSettings { samples: 200, ais_iterations: 5, ..PlannerSettings::car_racing(Method::Cma, 4) };
    let ce = PlannerSettings { method: Method::Ce, ..cma.clone() };
    let (rc, re) = (estimate(&cma, &cars(4, false)), estimate(&ce, &cars(4, false)));
    assert!(rc.bytes - re.bytes > 3.0 * 400.0 * 400.0 * 8.0, "dense factor missing: {} vs {}", rc.bytes, re.bytes);
    assert!(rc.flops > 10.0 * re.flops, "CMA-ES work {} vs CE {}", rc.flops, re.flops);
    // Work is K·L·T·cars car-steps.
    assert_eq!(re.body_steps, 200.0 * 5.0 * 50.0 * 4.0);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_page_races_and_the_reference_settings_pass() {
    for n in 1..=6 {
        for method in Method::ALL {
            let s = PlannerSettings::car_racing(method, n);
            check(&s, &cars(n, true), &Limits::BROWSER).unwrap();
        }
        let s = PlannerSettings { samples: 1500, ..PlannerSettings::car_racing(Method::Mppi, n) };
        check(&s, &cars(n, true), &Limits::BROWSER).unwrap();
    }
    let s = PlannerSettings { samples: 200, ais_iterations: 5, ..PlannerSettings::car_racing(Method::Cma, 4) };
    let r = check(&s, &cars(4, true), &Limits::BROWSER).unwrap();
    assert!(r.step_seconds(&Limits::BROWSER) < 2.0, "{}", r.step_seconds(&Limits::BROWSER));
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_capacity_overflow_link_is_refused_by_memory_naming_samples() {
    // ?env=car-racing&cars=6&b.method=ce&b.samples=100000&b.horizon=1000
    let s = PlannerSettings {
        samples: 100_000,
        horizon: 1000,
        ais_iterations: 3,
        ..PlannerSettings::car_racing(Method::Ce, 6)
    };
    s.validate(12).unwrap();
    for limits in [Limits::BROWSER, Limits::NATIVE] {
        let e = check(&s, &cars(6, true), &limits).unwrap_err();
        assert_eq!(e.parameter, "samples");
        let msg = e.to_string();
        assert!(
            msg.contains("invalid samples: got 100000") && msg.contains("would hold ≈") && msg.contains("GiB"),
            "{msg}"
        );
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_step_of_minutes_is_refused_by_time_and_the_native_limit_is_higher() {
    // ?env=car-racing&cars=6&b.samples=2000&b.horizon=400 (CE 2000 × 3): natively ≈ 15 s a step.
    let s = PlannerSettings {
        samples: 2000,
        horizon: 400,
        ais_iterations: 3,
        ..PlannerSettings::car_racing(Method::Ce, 6)
    };
    let e = check(&s, &cars(6, true), &Limits::BROWSER).unwrap_err();
    assert_eq!(e.parameter, "samples");
    assert!(e.to_string().contains("one control step would take ≈"), "{e}");
    assert!(e.to_string().contains("K × L × T × 6 cars"), "the work's words name the cars: {e}");
    // Memory alone fits in the tab: it is the time that refuses it.
    assert!(estimate(&s, &cars(6, true)).bytes < (1u64 << 30) as f64);
    // A long horizon with ordinary K blames the horizon.
    let t = PlannerSettings {
        samples: 150,
        horizon: 1000,
        ais_iterations: 10,
        ..PlannerSettings::car_racing(Method::Cma, 6)
    };
    assert_eq!(check(&t, &cars(6, false), &Limits::NATIVE).unwrap_err().parameter, "horizon");
    // The CLI's 8 GiB takes what a tab's 1 GiB refuses.
    let big = PlannerSettings { samples: 50_000, horizon: 100, ..PlannerSettings::car_racing(Method::Mppi, 6) };
    assert!(check(&big, &cars(6, true), &Limits::BROWSER).unwrap_err().to_string().contains("fit in 1.0 GiB"));
    check(&big, &cars(6, false), &Limits::NATIVE).unwrap();
}
