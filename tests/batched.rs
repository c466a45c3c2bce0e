//! The batched paths against the reference path, bit for bit: SIMD-lane car rollouts at every
//! lane type a build uses (and a pair of 3 array lanes, for odd widths) against clone-and-step,
//! the portable sin/cos against libm, the dense and low-rank samplers against their formulas,
//! and the planner with batched against reference rollouts.

use mpopi::ais::Proposal;
use mpopi::env::car::{CarRacing, CarState};
use mpopi::env::{rollout_by_steps, Environment};
use mpopi::lanes::{sincos, Lanes, Pair, SINCOS_LIMIT};
use mpopi::random::{stream, Domain, Streams};
use mpopi::{Method, Planner, PlannerSettings};
use rand::RngExt;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// Three cars in awkward states: racing, stopped with the wheels turned, reversing and sliding
/// sideways (so some lanes take the general, arctangent path while others stay in lanes).
fn awkward_race() -> CarRacing {
    let mut env = CarRacing::new(3).unwrap();
    let mut states = [CarRacing::initial_state(0), CarRacing::initial_state(1), CarRacing::initial_state(2)];
    states[0].vx = 31.0;
    states[0].vy = -2.5;
    states[0].r = 0.4;
    states[1] = CarState { vx: 0.0, delta: 0.2, ..states[1] };
    states[2] = CarState { vx: -1.5, vy: 9.0, r: -1.1, ..states[2] };
    env.set_cars(&states);
    env
}

/// `count` random control sequences in [−1, 1] (some pinned at the bounds, brakes held).
fn controls(count: usize, horizon: usize, m: usize) -> Vec<f64> {
    let mut rng = stream(5, Domain::Start);
    (0..count * horizon * m)
        .map(|i| match i % 7 {
            0 => -1.0,
            _ => rng.random_range(-1.0..=1.0),
        })
        .collect()
}

type Rollout = fn(&CarRacing, &[f64], usize, &mut [f64], Option<&mut Vec<f32>>);

fn assert_same_rollouts(name: &str, env: &CarRacing, rollout: Rollout) {
    let (count, horizon) = (37, 20); // not a multiple of any lane width
    let u = controls(count, horizon, env.action_dim());
    let (mut want, mut got) = (vec![0.0; count], vec![0.0; count]);
    let (mut want_tr, mut got_tr) = (vec![1.0f32], vec![1.0f32]); // traces are appended
    rollout_by_steps(env, &u, horizon, &mut want, Some(&mut want_tr));
    rollout(env, &u, horizon, &mut got, Some(&mut got_tr));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&got), bits(&want), "{name}: costs differ from clone-and-step");
    assert_eq!(got_tr, want_tr, "{name}: traces differ from clone-and-step");
    rollout(env, &u, horizon, &mut got, None);
    assert_eq!(bits(&got), bits(&want), "{name}: costs without traces differ");
    assert!(want.iter().all(|c| c.is_finite()));
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn car_rollouts_in_lanes_equal_clone_and_step_at_every_width() {
    for env in [CarRacing::new(1).unwrap(), CarRacing::new(4).unwrap(), awkward_race()] {
        assert_same_rollouts("dispatched", &env, |e, u, h, c, t| e.rollout(u, h, c, t));
        assert_same_rollouts("f64", &env, |e, u, h, c, t| e.rollout_lanes::<f64>(u, h, c, t, None));
        // The portable build's lanes (neither x86_64 nor wasm32: e.g. an ARM laptop's native CLI).
        assert_same_rollouts("4 array lanes", &env, |e, u, h, c, t| e.rollout_lanes::<Lanes<4>>(u, h, c, t, None));
        assert_same_rollouts("a pair of 3 lanes", &env, |e, u, h, c, t| {
            e.rollout_lanes::<Pair<Lanes<3>>>(u, h, c, t, None)
        });
        #[cfg(target_arch = "x86_64")]
        x86_widths(&env);
    }
}

#[cfg(target_arch = "x86_64")]
fn x86_widths(env: &CarRacing) {
    use mpopi::lanes::x86::{F64x2, F64x4, F64x8};
    #[target_feature(enable = "avx2")]
    unsafe fn avx2(e: &CarRacing, u: &[f64], h: usize, c: &mut [f64], t: Option<&mut Vec<f32>>) {
        e.rollout_lanes::<F64x4>(u, h, c, t, None)
    }
    #[target_feature(enable = "avx512f")]
    unsafe fn avx512(e: &CarRacing, u: &[f64], h: usize, c: &mut [f64], t: Option<&mut Vec<f32>>) {
        e.rollout_lanes::<F64x8>(u, h, c, t, None)
    }
    assert_same_rollouts("SSE2", env, |e, u, h, c, t| e.rollout_lanes::<F64x2>(u, h, c, t, None));
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: AVX2 checked just above.
        assert_same_rollouts("AVX2", env, |e, u, h, c, t| unsafe { avx2(e, u, h, c, t) });
    }
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: AVX-512F checked just above.
        assert_same_rollouts("AVX-512", env, |e, u, h, c, t| unsafe { avx512(e, u, h, c, t) });
    }
}

fn ulps(a: f64, b: f64) -> u64 {
    if a == b {
        return 0;
    }
    let key = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 {
            i64::MIN - i
        } else {
            i
        }
    };
    key(a).abs_diff(key(b))
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn portable_sincos_is_within_two_ulp_of_libm() {
    use core::f64::consts::FRAC_PI_2;
    let mut worst = (0u64, 0.0);
    let mut check = |x: f64| {
        let (s, c) = sincos(x);
        let (ls, lc) = libm::sincos(x);
        let u = ulps(s, ls).max(ulps(c, lc));
        if u > worst.0 {
            worst = (u, x);
        }
    };
    // Dense grid over ±4π (yaw, steering and their sums live within ±2π) ...
    let n = 400_000;
    for i in 0..=n {
        check(-4.0 * core::f64::consts::PI + 8.0 * core::f64::consts::PI * i as f64 / n as f64);
    }
    // ... the doubles next to multiples of π/2, where the reduction cancels most ...
    for k in -40i32..=40 {
        let x = k as f64 * FRAC_PI_2;
        for d in -3i64..=3 {
            check(f64::from_bits((x.to_bits() as i64 + d) as u64));
        }
    }
    // ... tiny and large arguments.
    for e in -30..=4 {
        check(10f64.powi(e));
        check(-(10f64.powi(e)) * 1.37);
    }
    assert!(worst.0 <= 2, "{} ulp at x = {:e}", worst.0, worst.1);
    // Beyond the reduction's range, and for non-finite input, each lane falls back to libm.
    let big = Lanes([2.0 * SINCOS_LIMIT, f64::NAN, 0.5, f64::INFINITY]);
    let (s, c) = sincos(big);
    assert_eq!(s.0[0], libm::sin(2.0 * SINCOS_LIMIT));
    assert_eq!(c.0[0], libm::cos(2.0 * SINCOS_LIMIT));
    assert!(s.0[1].is_nan() && c.0[1].is_nan() && s.0[3].is_nan());
    assert_eq!((s.0[2], c.0[2]), sincos(0.5));
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn dense_and_low_rank_samplers_follow_their_formulas() {
    let n = 7;
    let mut rng = stream(3, Domain::Start);
    let mut normals = |k: usize| (0..k).map(|_| rng.random_range(-2.0..2.0)).collect::<Vec<f64>>();
    // Low rank: ε = √D ∘ z + Σ_j ζ_j v_j.
    let d: Vec<f64> = (0..n).map(|i| 0.1 + i as f64 * 0.05).collect();
    let v = normals(2 * n);
    let mut p = Proposal::diagonal(vec![0.0; n], &vec![1.0; n]);
    p.set_low_rank(&d, &v).unwrap();
    assert_eq!(p.extra_normals(), 2);
    let z = normals(n + 2);
    let mut eps = vec![0.0; n];
    p.correlate(&z, &mut eps);
    for i in 0..n {
        let want = d[i].sqrt() * z[i] + z[n] * v[i] + z[n + 1] * v[n + i];
        assert!((eps[i] - want).abs() < 1e-14, "low-rank element {i}");
    }
    let cov = p.covariance();
    assert!((cov[(2, 5)] - (v[2] * v[5] + v[n + 2] * v[n + 5])).abs() < 1e-14);
    assert!((cov[(3, 3)] - (d[3] + v[3] * v[3] + v[n + 3] * v[n + 3])).abs() < 1e-14);
    assert!(p.set_low_rank(&vec![0.0; n], &v).is_err(), "D must be positive");
    // Dense: ε = A z, the same for one row and for a batch of 41 rows (lanes of samples).
    let mut dense = Proposal::diagonal(vec![0.0; n], &vec![1.0; n]);
    dense.set_dense(&cov).unwrap();
    let rows = normals(41 * n);
    let mut batch = rows.clone();
    dense.correlate_in_place(&mut batch, &[]);
    for (k, row) in rows.chunks_exact(n).enumerate() {
        let mut one = vec![0.0; n];
        dense.correlate(row, &mut one);
        assert_eq!(one, batch[k * n..(k + 1) * n], "row {k}: batched dense sampling differs");
    }
    let a = dense.covariance();
    assert!((a - &cov).abs().max() < 1e-12, "A Aᵀ reproduces Σ");
}

/// The blocked low-rank sampler (pairs of rows, tiles of elements, a tail of each, an odd last
/// row) gives every element the bits of the plain sum z·√D + ζ_1 v_1 + ζ_2 v_2 + … in order.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn blocked_low_rank_sampling_keeps_the_order_of_the_sum() {
    let (n, r, count) = (21, 3, 5);
    let mut rng = stream(9, Domain::Start);
    let mut normals = |k: usize| (0..k).map(|_| rng.random_range(-2.0..2.0)).collect::<Vec<f64>>();
    let d: Vec<f64> = normals(n).iter().map(|x| 0.1 + x * x).collect();
    let v = normals(r * n);
    let mut p = Proposal::diagonal(vec![0.0; n], &vec![1.0; n]);
    p.set_low_rank(&d, &v).unwrap();
    let rows = normals(count * n);
    let extra = normals(count * r);
    let mut batch = rows.clone();
    p.correlate_in_place(&mut batch, &extra);
    for k in 0..count {
        for i in 0..n {
            let mut want = rows[k * n + i] * d[i].sqrt();
            for j in 0..r {
                want += extra[k * r + j] * v[j * n + i];
            }
            assert_eq!(batch[k * n + i].to_bits(), want.to_bits(), "row {k}, element {i}");
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn planner_with_batched_rollouts_equals_the_reference_path() {
    let env = awkward_race();
    for method in [Method::Mppi, Method::Ce, Method::Cma] {
        let l = if method == Method::Mppi { 1 } else { 3 };
        let s =
            PlannerSettings { samples: 70, ais_iterations: l, horizon: 15, ..PlannerSettings::car_racing(method, 3) };
        let mut batched = Planner::new(&env, s.clone(), 4).unwrap();
        let mut reference = Planner::new(&env, s, 4).unwrap();
        reference.set_reference_rollouts(true);
        let (mut a, mut b) = (env.clone(), env.clone());
        for step in 0..4 {
            let ua = batched.plan(&a).to_vec();
            let ub = reference.plan(&b).to_vec();
            assert_eq!(ua, ub, "{method:?} step {step}");
            a.step(&ua);
            b.step(&ub);
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn streams_are_addressed_not_ordered() {
    let s = Streams::new(11, Domain::Noise);
    let draw = |step, it, k| s.at(step, it, k).random::<u64>();
    assert_eq!(draw(3, 1, 17), draw(3, 1, 17), "the same address gives the same draw");
    let all = [draw(3, 1, 17), draw(3, 1, 18), draw(3, 2, 17), draw(4, 1, 17), draw(3, 0, 0)];
    for i in 0..all.len() {
        for j in i + 1..all.len() {
            assert_ne!(all[i], all[j], "addresses {i} and {j} share a stream");
        }
    }
    let other = Streams::new(11, Domain::Ais).at(3, 1, 17).random::<u64>();
    assert_ne!(other, all[0], "domains have their own keys");
    assert_ne!(Streams::new(12, Domain::Noise).at(3, 1, 17).random::<u64>(), all[0], "seeds too");
}

/// The planner's lane ChaCha8 (`Streams::noise_at`) gives the words of rand_chacha's ChaCha8Rng
/// at the same address: 64-bit draws across refills, 32-bit draws that leave a 64-bit draw
/// straddling a refill, byte fills, large steps (the nonce's high word) and the normals the
/// planner takes from them.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn lane_chacha_equals_rand_chacha() {
    use rand::Rng;
    use rand_distr::StandardNormal;
    for (seed, step, it, k) in
        [(1u64, 0u64, 0usize, 0usize), (7, 3, 2, 63), (u64::MAX, 1 << 40, 999, 99_999), (42, 12_345, 1, 64)]
    {
        let s = Streams::new(seed, Domain::Noise);
        let (mut want, mut got) = (s.at(step, it, k), s.lanes_at(step, it, k));
        for i in 0..300 {
            assert_eq!(want.next_u64(), got.next_u64(), "u64 {i} at {seed}/{step}/{it}/{k}");
        }
        for _ in 0..3 {
            assert_eq!(want.next_u32(), got.next_u32());
        }
        for i in 0..100 {
            assert_eq!(want.next_u64(), got.next_u64(), "odd-aligned u64 {i}");
        }
        let (mut a, mut b) = ([0u8; 37], [0u8; 37]);
        want.fill_bytes(&mut a);
        got.fill_bytes(&mut b);
        assert_eq!(a, b);
        for i in 0..500 {
            let (x, y): (f64, f64) = (want.sample(StandardNormal), got.sample(StandardNormal));
            assert_eq!(x.to_bits(), y.to_bits(), "normal {i}");
        }
    }
}

/// The tiled Cholesky factor has nalgebra's bits (the arithmetic CMA-ES's runs were made with)
/// for sizes below, at and beyond every tile width, and fails where nalgebra fails.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn tiled_cholesky_equals_nalgebra() {
    use mpopi::ais::cholesky_in_place;
    use nalgebra::DMatrix;
    let mut rng = stream(5, Domain::Start);
    for n in [1, 2, 7, 8, 9, 31, 33, 70, 130] {
        let x = DMatrix::from_fn(n + 3, n, |_, _| rng.random_range(-1.0..1.0));
        let spd = x.transpose() * &x + DMatrix::identity(n, n) * 1e-3;
        let want = nalgebra::Cholesky::new(spd.clone()).expect("positive definite").l_dirty().clone();
        let mut got = spd.as_slice().to_vec();
        assert!(cholesky_in_place(&mut got, n));
        for j in 0..n {
            for i in j..n {
                assert_eq!(got[j * n + i].to_bits(), want[(i, j)].to_bits(), "n = {n}, L[{i}][{j}]");
            }
        }
        let mut bad = spd.clone();
        bad[(n / 2, n / 2)] = -1.0;
        let mut got = bad.as_slice().to_vec();
        assert_eq!(
            cholesky_in_place(&mut got, n),
            nalgebra::Cholesky::new(bad).is_some(),
            "n = {n}: fails where nalgebra fails"
        );
    }
}

/// Dense sampling (two rows of A at a time, lanes of samples) gives every element the bits of
/// the plain sum Σ_{j≤i} A_ij z_j in order of j, and whitening those of forward substitution
/// y_i = (v_i − Σ_{j<i} A_ij y_j) / A_ii; odd n and a part-filled lane group included.
/// `set_dense_upper` factors the same matrix as `set_dense`.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn tiled_dense_sampling_and_whitening_keep_the_order_of_the_sum() {
    use mpopi::ais::cholesky_in_place;
    use nalgebra::DMatrix;
    let mut rng = stream(11, Domain::Start);
    for (n, count) in [(1, 3), (2, 1), (9, 5), (37, 41), (64, 33)] {
        let x = DMatrix::from_fn(n + 2, n, |_, _| rng.random_range(-1.0..1.0));
        let cov = x.transpose() * &x + DMatrix::identity(n, n) * 1e-2;
        let mut l = cov.as_slice().to_vec();
        assert!(cholesky_in_place(&mut l, n));
        let a = |i: usize, j: usize| l[j * n + i];
        let mut p = Proposal::diagonal(vec![0.0; n], &vec![1.0; n]);
        p.set_dense(&cov).unwrap();
        let rows: Vec<f64> = (0..count * n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let mut eps = rows.clone();
        p.correlate_in_place(&mut eps, &[]);
        let mut white = rows.clone();
        p.whiten_in_place(&mut white);
        for k in 0..count {
            let (z, e, w) = (&rows[k * n..(k + 1) * n], &eps[k * n..(k + 1) * n], &white[k * n..(k + 1) * n]);
            for i in 0..n {
                let sum = (0..=i).fold(0.0, |acc, j| acc + a(i, j) * z[j]);
                assert_eq!(e[i].to_bits(), sum.to_bits(), "n = {n}, sample {k}, element {i}");
                let sub = (0..i).fold(-0.0, |acc, j| acc + a(i, j) * w[j]);
                assert_eq!(w[i].to_bits(), ((z[i] - sub) / a(i, i)).to_bits(), "n = {n}, whitened {k}, element {i}");
            }
        }
        // The upper triangle row-major, scaled, with junk below the diagonal (never read).
        let scale = 0.37;
        let upper: Vec<f64> =
            (0..n * n).map(|at| if at % n >= at / n { cov[(at / n, at % n)] } else { f64::NAN }).collect();
        let mut q = Proposal::diagonal(vec![0.0; n], &vec![1.0; n]);
        q.set_dense_upper(&upper, scale).unwrap();
        p.set_dense(&(&cov * scale)).unwrap();
        let (mut ep, mut eq) = (rows.clone(), rows.clone());
        p.correlate_in_place(&mut ep, &[]);
        q.correlate_in_place(&mut eq, &[]);
        assert!(ep.iter().zip(&eq).all(|(x, y)| x.to_bits() == y.to_bits()), "n = {n}: set_dense_upper = set_dense");
        let mut bad = upper.clone();
        bad[n - 1] = f64::INFINITY;
        assert!(q.set_dense_upper(&bad, scale).is_err(), "a non-finite entry is refused");
    }
}

/// CMA-ES's rank-μ update in register tiles equals the plain loop: for each sample t in order,
/// upper[i][j] += (s_t δ_t[i]) δ_t[j] for every j ≥ i (tiles straddling the diagonal, tails and
/// negative weights included).
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn tiled_rank_mu_update_equals_the_plain_loop() {
    use mpopi::ais::rank_mu_update;
    let mut rng = stream(12, Domain::Start);
    for (n, count) in [(1, 2), (5, 0), (7, 3), (37, 13), (48, 4), (61, 6), (64, 9), (100, 5)] {
        let upper: Vec<f64> = (0..n * n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let deltas: Vec<f64> = (0..n * count).map(|_| rng.random_range(-2.0..2.0)).collect();
        let scales: Vec<f64> = (0..count).map(|_| rng.random_range(-0.5..1.0)).collect();
        let mut want = upper.clone();
        for (d, &s) in deltas.chunks_exact(n).zip(&scales) {
            for i in 0..n {
                let si = s * d[i];
                for j in i..n {
                    want[i * n + j] += si * d[j];
                }
            }
        }
        let mut got = upper.clone();
        rank_mu_update(&mut got, &deltas, &scales, n);
        for i in 0..n {
            for j in i..n {
                assert_eq!(got[i * n + j].to_bits(), want[i * n + j].to_bits(), "n = {n}, ({i}, {j})");
            }
        }
    }
}
