//! Cross-target determinism: seeded runs of every method in MountainCar, car racing, the 2-D
//! lesson and CartPole must give the same digest natively (at every thread count) and in wasm. The golden
//! values, one per method and world (so a new method adds its own and re-blesses none of the
//! others), were printed by the native build; a run that differs in any bit of any action or
//! reward fails here, naming its method and world. The car runs use K = 80 > `planner::CHUNK`,
//! so natively their samples are drawn and rolled out by several threads, in SIMD lanes. The
//! normal sampler's maths must be libm's on every target and with every feature (the MuJoCo
//! build too), which the last test checks.

use mpopi::env::car::CarRacing;
use mpopi::env::cart_pole::CartPole;
use mpopi::env::mountain_car::MountainCar;
use mpopi::env::valley::Valley;
use mpopi::experiment::run_trial;
use mpopi::{Method, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// (method, MountainCar seed 42, two cars for 6 steps seed 9, the valley seed 5, CartPole seed 7
/// with two taps) digests.
const GOLDEN: [(Method, u64, u64, u64, u64); 6] = [
    (Method::Mppi, 0x00da_cfcd_c3a2_4646, 0xf279_75fe_933f_d594, 0x6cb3_ade4_efb0_a9f9, 0x0835_292d_d802_20cf),
    (Method::Mu, 0x7847_2272_afe8_d34f, 0x28ca_2044_1a72_a4d0, 0xdad5_88b8_39fb_4812, 0x0ff0_062f_83ca_d577),
    (Method::MuSigma, 0xda45_2ebf_b4fa_2f0f, 0xefbb_c786_3898_a603, 0x18d3_89b3_dad3_6946, 0x425d_792c_0a1c_c213),
    (Method::Pmc, 0x0b00_ae6a_596e_aae0, 0x5812_5c9d_9d9f_a41d, 0x0c4d_e6ce_b52b_6cc6, 0x8108_a7fc_0e14_cfb4),
    (Method::Ce, 0x1e66_b3bd_1452_cf26, 0x17ba_3d18_3020_3dc0, 0x01db_14fd_a156_3783, 0xf295_0134_0c4a_8c03),
    (Method::Cma, 0x03a1_6858_d56a_9a0b, 0x0088_729d_ae76_7cf8, 0x7f29_8d0a_107e_a8c1, 0x875f_883b_3238_70a7),
];

/// L = 3 for every MPOPI method (MPPI: 1).
fn iterations(method: Method) -> usize {
    if method == Method::Mppi {
        1
    } else {
        3
    }
}

fn mountain_car(method: Method) -> u64 {
    let s = PlannerSettings { ais_iterations: iterations(method), ..PlannerSettings::mountain_car(method) };
    run_trial(&MountainCar::new(), &s, 42, 0).unwrap().digest
}

/// Two cars for 6 steps (CMA-ES dense, μΣ/PMC/CE low-rank proposals).
fn car_racing(method: Method) -> u64 {
    let env = CarRacing::new(2).unwrap().with_max_steps(6);
    let s =
        PlannerSettings { samples: 80, ais_iterations: iterations(method), ..PlannerSettings::car_racing(method, 2) };
    let r = run_trial(&env, &s, 9, 0).unwrap();
    assert_eq!(r.steps, 6);
    r.digest
}

/// The 2-D lesson to the flag (or its 30-hop cap), 24 samples a batch, at λ = λ_ais = 5 (the
/// lesson's settings when these goldens were printed).
fn valley(method: Method) -> u64 {
    let s = PlannerSettings {
        samples: 24,
        ais_iterations: iterations(method),
        lambda: 5.0,
        lambda_ais: 5.0,
        ..PlannerSettings::valley(method)
    };
    run_trial(&Valley::new(30), &s, 5, 0).unwrap().digest
}

/// CartPole with two taps on the pole (steps 40 and 80), at the reference example's settings
/// with L = 3: the whole episode, 201 steps when the pole stays up.
fn cart_pole(method: Method) -> u64 {
    let s = PlannerSettings { ais_iterations: iterations(method), ..mpopi::env::cart_pole::defaults(method) };
    let schedule = mpopi::disturb::Schedule::parse("40:kick:12,80:kick:-12").unwrap();
    mpopi::experiment::run_trial_disturbed(&CartPole::new(), &s, 7, 0, &schedule).unwrap().digest
}

/// Every method's runs against their goldens; the failures, each named.
fn wrong() -> Vec<String> {
    let mut out = Vec::new();
    for (method, mc, car, lesson, pole) in GOLDEN {
        for (world, got, want) in [
            ("mountain-car", mountain_car(method), mc),
            ("car-racing", car_racing(method), car),
            ("valley", valley(method), lesson),
            ("cart-pole", cart_pole(method), pole),
        ] {
            if got != want {
                out.push(format!("{} in {world}: digest {got:#018x}, golden {want:#018x}", method.name()));
            }
        }
    }
    out
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn every_method_matches_its_golden_digest_in_every_world() {
    assert_eq!(GOLDEN.map(|g| g.0), Method::ALL, "one golden row per method, in the core's order");
    let wrong = wrong();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The same digests on one thread and on three (more threads than this machine's cores).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn digests_do_not_depend_on_the_thread_count() {
    use mpopi::experiment::with_threads;
    for threads in [1, 3] {
        let wrong = with_threads(threads, wrong);
        assert!(wrong.is_empty(), "{threads} thread(s):\n{}", wrong.join("\n"));
    }
}

/// rand_distr's normals take num-traits' ln and exp (in the ziggurat's tail and wedge). They
/// must be libm's on every target: a dependency that turns on num-traits' `std` feature (plotters
/// did) switches them natively to the C library's, which differs from libm in the last bit on
/// some inputs, and native runs then leave the wasm ones after a rare draw.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn normal_sampler_maths_is_libm_on_every_target() {
    use num_traits::Float;
    use rand::RngExt;
    let mut rng = mpopi::random::stream(13, mpopi::random::Domain::Start);
    let mut platform_differs = 0;
    for _ in 0..10_000 {
        let u: f64 = rng.random_range(1e-300..1.0);
        let x = -30.0 * u;
        assert_eq!(
            Float::ln(u).to_bits(),
            libm::log(u).to_bits(),
            "ln({u:e}): num-traits does not use libm (is its std feature on?)"
        );
        assert_eq!(
            Float::exp(x).to_bits(),
            libm::exp(x).to_bits(),
            "exp({x:e}): num-traits does not use libm (is its std feature on?)"
        );
        platform_differs += usize::from(u.ln() != libm::log(u));
    }
    // With glibc, std's ln differs from libm's on some of these inputs, so the checks above can
    // fail; in wasm std's maths is libm itself.
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    assert!(
        platform_differs > 0,
        "glibc's ln agreed with libm's on every input: the test would not see the difference"
    );
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    let _ = platform_differs;
}
