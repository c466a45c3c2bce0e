//! Cross-target determinism: a seeded MountainCar run (and a car-racing run) must produce the
//! same digest natively and in wasm. The golden values were printed by the native build; a
//! wasm run that differs in any bit of any action or reward fails here.

use mpopi::env::car::CarRacing;
use mpopi::env::mountain_car::MountainCar;
use mpopi::experiment::run_trial;
use mpopi::{Method, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

const MOUNTAIN_CAR_GOLDEN: u64 = 0x211c_f651_420a_51c8;
const CAR_RACING_GOLDEN: u64 = 0x5ea8_96c2_6b9a_a946;

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn seeded_mountain_car_run_matches_the_golden_digest() {
    let mut total = 0u64;
    for method in Method::ALL {
        let s = PlannerSettings {
            ais_iterations: if method == Method::Mppi { 1 } else { 3 },
            ..PlannerSettings::mountain_car(method)
        };
        let r = run_trial(&MountainCar::new(), &s, 42, 0).unwrap();
        total = total.rotate_left(7) ^ r.digest;
    }
    assert_eq!(total, MOUNTAIN_CAR_GOLDEN, "digest {total:#x}");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn seeded_car_racing_steps_match_the_golden_digest() {
    let env = CarRacing::new(2).unwrap().with_max_steps(8);
    let s = PlannerSettings { samples: 40, ais_iterations: 3, ..PlannerSettings::car_racing(Method::Ce, 2) };
    let r = run_trial(&env, &s, 9, 0).unwrap();
    assert_eq!(r.steps, 8);
    assert_eq!(r.digest, CAR_RACING_GOLDEN, "digest {:#x}", r.digest);
}
