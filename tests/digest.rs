//! Cross-target determinism: seeded MountainCar and car-racing runs must produce the same
//! digest natively (at every thread count) and in wasm. The golden values were printed by the
//! native build; a run that differs in any bit of any action or reward fails here. The car
//! runs use K = 80 > `planner::CHUNK`, so natively their samples are drawn and rolled out by
//! several threads, in SIMD lanes.

use mpopi::env::car::CarRacing;
use mpopi::env::mountain_car::MountainCar;
use mpopi::experiment::run_trial;
use mpopi::{Method, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

const MOUNTAIN_CAR_GOLDEN: u64 = 0xfb78_00c8_461c_4f28;
const CAR_RACING_GOLDEN: u64 = 0x622f_0c1c_0655_307f;

fn mountain_car_digest() -> u64 {
    let mut total = 0u64;
    for method in Method::ALL {
        let s = PlannerSettings {
            ais_iterations: if method == Method::Mppi { 1 } else { 3 },
            ..PlannerSettings::mountain_car(method)
        };
        let r = run_trial(&MountainCar::new(), &s, 42, 0).unwrap();
        total = total.rotate_left(7) ^ r.digest;
    }
    total
}

/// Every method on two cars for 6 steps (CMA-ES dense, μΣ/PMC/CE low-rank proposals).
fn car_racing_digest() -> u64 {
    let env = CarRacing::new(2).unwrap().with_max_steps(6);
    let mut total = 0u64;
    for method in Method::ALL {
        let l = if method == Method::Mppi { 1 } else { 3 };
        let s = PlannerSettings { samples: 80, ais_iterations: l, ..PlannerSettings::car_racing(method, 2) };
        let r = run_trial(&env, &s, 9, 0).unwrap();
        assert_eq!(r.steps, 6);
        total = total.rotate_left(7) ^ r.digest;
    }
    total
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn seeded_mountain_car_run_matches_the_golden_digest() {
    let total = mountain_car_digest();
    assert_eq!(total, MOUNTAIN_CAR_GOLDEN, "mountain car digest {total:#x}");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn seeded_car_racing_steps_match_the_golden_digest() {
    let total = car_racing_digest();
    assert_eq!(total, CAR_RACING_GOLDEN, "car racing digest {total:#x}");
}

/// The same digests on one thread and on three (more threads than this machine's cores).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn digests_do_not_depend_on_the_thread_count() {
    use mpopi::experiment::with_threads;
    for threads in [1, 3] {
        assert_eq!(with_threads(threads, car_racing_digest), CAR_RACING_GOLDEN, "{threads} thread(s)");
        assert_eq!(with_threads(threads, mountain_car_digest), MOUNTAIN_CAR_GOLDEN, "{threads} thread(s)");
    }
}
