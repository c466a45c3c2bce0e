//! Car-racing world: X1 dynamics against golden states, Fiala tire, track queries, laps,
//! rewards, violations and env plumbing. Runs natively and as wasm (node).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

use mpopi::env::car::{
    fiala, CarRacing, CarState, DistanceMode, Track, Violations, X1Params, COLLISION_PENALTY, HALF_WIDTH, TRACK_PENALTY,
};
use mpopi::env::Environment;
use serde_json::Value;

const GOLDEN: &str = include_str!("data/x1-golden.json");

fn golden() -> Value {
    serde_json::from_str(GOLDEN).expect("golden JSON")
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

fn arr8(v: &Value) -> [f64; 8] {
    let a = v.as_array().expect("array");
    assert_eq!(a.len(), 8);
    core::array::from_fn(|i| f(&a[i]))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

/// Deterministic splitmix64 uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// Independent brute force: (distance, progress) of the nearest point on the closed polyline.
fn brute(track: &Track, x: f64, y: f64) -> (f64, f64) {
    let c = track.centre();
    let n = c.len();
    let (mut best, mut best_s, mut s0) = (f64::INFINITY, 0.0, 0.0);
    for i in 0..n {
        let (a, b) = (c[i], c[(i + 1) % n]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l2 = dx * dx + dy * dy;
        let t = (((x - a[0]) * dx + (y - a[1]) * dy) / l2).clamp(0.0, 1.0);
        let (px, py) = (a[0] + t * dx, a[1] + t * dy);
        let d = ((px - x).powi(2) + (py - y).powi(2)).sqrt();
        if d < best {
            best = d;
            best_s = s0 + t * l2.sqrt();
        }
        s0 += l2.sqrt();
    }
    (best, best_s % s0)
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn golden_replay_states() {
    let g = golden();
    let p = X1Params::default();
    let mut s = CarState::from_array(arr8(&g["initial_state"]));
    let actions = g["actions"].as_array().unwrap();
    let states = g["states"].as_array().unwrap();
    assert_eq!(actions.len(), states.len());
    assert!(actions.len() >= 30);
    for (k, (a, want)) in actions.iter().zip(states).enumerate() {
        p.step(&mut s, f(&a[0]), f(&a[1]));
        let got = s.to_array();
        let want = arr8(want);
        for j in 0..8 {
            assert!(close(got[j], want[j], 1e-9), "step {k} component {j}: {} vs {}", got[j], want[j]);
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn golden_distances() {
    let g = golden();
    let track = Track::shared();
    let states = g["states"].as_array().unwrap();
    for (k, st) in states.iter().enumerate() {
        let s = arr8(st);
        let exact = track.distance(s[0], s[1], DistanceMode::Exact);
        let coarse = track.distance(s[0], s[1], DistanceMode::Coarse);
        let (we, wc) = (f(&g["exact_distance"][k]), f(&g["coarse_distance"][k]));
        assert!(close(exact, we, 1e-9), "exact {k}: {exact} vs {we}");
        assert!(close(coarse, wc, 1e-9), "coarse {k}: {coarse} vs {wc}");
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn golden_rewards_with_coarse_distance() {
    let g = golden();
    let mut env = CarRacing::new(1).unwrap().with_distance_mode(DistanceMode::Coarse);
    let init = arr8(&g["initial_state"]);
    assert_eq!(env.cars()[0].to_array(), init, "golden starts from the env's initial state");
    for (k, a) in g["actions"].as_array().unwrap().iter().enumerate() {
        let r = env.step(&[f(&a[0]), f(&a[1])]);
        let want = f(&g["rewards_with_coarse_distance"][k]);
        assert!(close(r, want, 1e-9), "reward {k}: {r} vs {want}");
        assert!(close(env.distance(0), f(&g["coarse_distance"][k]), 1e-9));
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn golden_fiala_cases() {
    let g = golden();
    let cases = g["fiala"].as_array().unwrap();
    assert!(cases.len() >= 10);
    for c in cases {
        let fy = fiala(f(&c["alpha"]), f(&c["mu"]), f(&c["C_alpha"]), f(&c["Fz"]), f(&c["Fx"]));
        let want = f(&c["Fy"]);
        assert!((fy - want).abs() <= 1e-9 * want.abs().max(1e-3), "{}: {fy} vs {want}", c["note"]);
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn static_axle_loads() {
    let p = X1Params::default();
    let (fzf, fzr) = p.static_loads();
    assert!((fzf - 8743.70).abs() < 0.005, "{fzf}");
    assert!((fzr - 10876.30).abs() < 0.005, "{fzr}");
    assert!((fzf + fzr - p.m * p.g).abs() < 1e-9);
    assert!((p.wheelbase() - 2.76).abs() < 1e-12);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn fiala_continuous_at_saturation_and_odd() {
    let p = X1Params::default();
    let (fzf, fzr) = p.static_loads();
    for &(c, fz, fx) in &[(p.c_alpha_f, fzf, 0.0), (p.c_alpha_r, fzr, 3000.0), (p.c_alpha_r, fzr, -9000.0)] {
        let fy_max = ((p.mu_r * fz).powi(2) - fx * fx).sqrt();
        let sat = libm::atan(3.0 * fy_max / c);
        let below = fiala(sat * (1.0 - 1e-9), p.mu_r, c, fz, fx);
        let above = fiala(sat * (1.0 + 1e-9), p.mu_r, c, fz, fx);
        assert!((above + fy_max).abs() < 1e-9 * fy_max, "saturated value {above} vs -{fy_max}");
        assert!((below - above).abs() < 1e-3, "jump at saturation: {below} vs {above}");
        // Monotone (non-increasing) from 0 to saturation.
        let mut prev = 0.0;
        for k in 1..=100 {
            let fy = fiala(sat * k as f64 / 100.0, p.mu_r, c, fz, fx);
            assert!(fy <= prev + 1e-9, "not monotone at {k}");
            prev = fy;
        }
        for k in 0..200 {
            let a = -0.6 + 1.2 * k as f64 / 199.0;
            let (fp, fm) = (fiala(a, p.mu_r, c, fz, fx), fiala(-a, p.mu_r, c, fz, fx));
            assert!((fp + fm).abs() <= 1e-9 * fp.abs().max(1.0), "not odd at {a}: {fp} {fm}");
        }
    }
    assert_eq!(fiala(0.0, 0.9, 150_000.0, fzf, 0.0), 0.0);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn low_speed_cornering_matches_kinematic_yaw_rate() {
    let p = X1Params::default();
    let steer = 0.2; // δ = 3.6°
    let mut s = CarState::new(0.0, 0.0, 0.0, 4.0);
    for _ in 0..60 {
        let pedal = (0.5 * (4.0 - s.vx)).clamp(-1.0, 1.0);
        p.step(&mut s, steer, pedal);
    }
    let kin = s.vx * s.delta / p.wheelbase();
    assert!((s.delta - steer * p.delta_max).abs() < 1e-12);
    assert!((s.vx - 4.0).abs() < 0.2, "speed held: {}", s.vx);
    assert!((s.r - kin).abs() < 0.03 * kin, "yaw rate {} vs kinematic {kin}", s.r);
    assert!(s.r > 0.0, "left steer turns left");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn straight_line_acceleration() {
    let p = X1Params::default();
    let mut s = CarState::new(0.0, 0.0, core::f64::consts::FRAC_PI_2, 5.0);
    let mut prev = s.vx;
    for _ in 0..50 {
        p.step(&mut s, 0.0, 1.0);
        assert!(s.vx > prev, "speed must rise under throttle");
        prev = s.vx;
        assert_eq!(s.vy, 0.0);
        assert_eq!(s.r, 0.0);
    }
    // 7200 N on 2000 kg minus drag: between 2.5 and 3.6 m/s² over 5 s.
    assert!(s.vx > 5.0 + 2.5 * 5.0 && s.vx < 5.0 + 3.6 * 5.0, "{}", s.vx);
    assert!(s.y > 0.0 && s.x.abs() < 1e-9, "drives along +y");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn braking_slows_and_never_reverses() {
    let p = X1Params::default();
    assert!(p.brake_hold);
    let mut s = CarState::new(0.0, 0.0, 0.0, 20.0);
    let mut prev = s.vx;
    for k in 0..60 {
        p.step(&mut s, 0.0, -1.0);
        assert!(s.vx >= 0.0, "V_x flipped sign at step {k}: {}", s.vx);
        assert!(s.vx < prev || s.vx == 0.0, "speed must fall under brake");
        prev = s.vx;
    }
    assert_eq!(s.vx, 0.0, "stopped");
    let stop_x = s.x;
    assert!(stop_x > 10.0 && stop_x < 30.0, "stopping distance {stop_x}");
    // The literal reference model (no brake hold) chatters around zero instead.
    let lit = X1Params { brake_hold: false, ..X1Params::default() };
    let mut s = CarState::new(0.0, 0.0, 0.0, 20.0);
    let mut min_vx = f64::MAX;
    for _ in 0..60 {
        lit.step(&mut s, 0.0, -1.0);
        min_vx = min_vx.min(s.vx);
    }
    assert!(min_vx < 0.0 && min_vx > -0.15, "literal model chatter {min_vx}");
    assert!(s.vx.abs() < 0.15);
}

/// The brake hold acts only at a standstill: a car sliding sideways at 15 m/s whose V_x crosses
/// zero under brake follows the literal reference dynamics, bit for bit, V_x changing sign.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn brake_hold_leaves_a_spin_to_the_reference_dynamics() {
    let held = X1Params::default();
    let literal = X1Params { brake_hold: false, ..X1Params::default() };
    let spin = CarState { vx: 0.6, vy: 15.0, r: -1.5, delta: 0.1, ..CarState::new(0.0, 0.0, 0.3, 0.6) };
    let (mut a, mut b) = (spin, spin);
    let mut crossed = false;
    for _ in 0..5 {
        let before = a.vx;
        held.step(&mut a, 0.5, -1.0);
        literal.step(&mut b, 0.5, -1.0);
        assert_eq!(a, b, "a spin must not be held");
        crossed |= before > 0.0 && a.vx < 0.0 || before < 0.0 && a.vx > 0.0;
    }
    assert!(crossed, "this spin's V_x changes sign under brake");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn yaw_stays_wrapped() {
    let p = X1Params::default();
    let mut s = CarState::new(0.0, 0.0, 3.0, 8.0);
    let mut wrapped = false;
    for _ in 0..200 {
        let pedal = (0.5 * (8.0 - s.vx)).clamp(-1.0, 1.0);
        p.step(&mut s, 1.0, pedal);
        assert!(s.psi > -core::f64::consts::PI && s.psi <= core::f64::consts::PI);
        wrapped |= s.psi < 0.0;
    }
    assert!(wrapped, "turning left from ψ = 3 must wrap past π");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn track_length_closure_and_boundaries() {
    let t = Track::shared();
    assert_eq!(t.centre().len(), 946);
    assert!((t.length() - 1186.6).abs() < 0.5, "{}", t.length());
    assert!(t.closure_gap() > 0.02 && t.closure_gap() < 0.06, "{}", t.closure_gap());
    assert_eq!(t.coarse_points().len(), 48);
    assert_eq!(t.left().len(), 946);
    assert_eq!(t.right().len(), 946);
    let c = t.centre();
    for i in 1..c.len() - 1 {
        let (tx, ty) = (c[i + 1][0] - c[i - 1][0], c[i + 1][1] - c[i - 1][1]);
        for (b, side) in [(t.left()[i], 1.0), (t.right()[i], -1.0)] {
            let (ox, oy) = (b[0] - c[i][0], b[1] - c[i][1]);
            assert!(((ox * ox + oy * oy).sqrt() - HALF_WIDTH).abs() < 1e-9);
            assert!(side * (tx * oy - ty * ox) > 0.0, "left is left of the driving direction");
            assert!(ox * tx + oy * ty < 1e-9 * (tx * tx + ty * ty).sqrt(), "normal");
        }
    }
    // Clockwise traversal (negative signed area), as in the reference.
    let area: f64 = (0..c.len())
        .map(|i| {
            let (a, b) = (c[i], c[(i + 1) % c.len()]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0;
    assert!((area + 55_092.0).abs() < 50.0, "{area}");
    for (s, k) in [(0.0, 0), (t.length() * 0.5, 1), (t.length() - 1e-6, 2)] {
        let p = t.point_at(s);
        let near = t.nearest(p[0], p[1]);
        assert!(near.distance < 1e-9, "{k}");
        let ds = (near.progress - s).abs();
        assert!(ds.min(t.length() - ds) < 1e-6, "{k}: {} vs {s}", near.progress);
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn distance_and_progress_match_brute_force() {
    let t = Track::shared();
    let mut rng = Rng(2024);
    let c = t.centre();
    let mut checked = 0;
    for k in 0..12_000 {
        let (x, y) = match k % 4 {
            // Near the centre line (inside and just outside the lane).
            0 | 1 => {
                let p = c[(rng.next() * c.len() as f64) as usize];
                (p[0] + rng.range(-25.0, 25.0), p[1] + rng.range(-25.0, 25.0))
            }
            // Anywhere around the bounding box.
            2 => (rng.range(-60.0, 320.0), rng.range(-220.0, 200.0)),
            // Far outside (beyond the grid).
            _ => (rng.range(-2000.0, 2000.0), rng.range(-2000.0, 2000.0)),
        };
        let near = t.nearest(x, y);
        let (bd, bs) = brute(t, x, y);
        assert!((near.distance - bd).abs() <= 1e-12 * bd.max(1.0), "({x}, {y}): {} vs {bd}", near.distance);
        let ds = (near.progress - bs).abs();
        assert!(ds.min(t.length() - ds) < 1e-9, "progress at ({x}, {y}): {} vs {bs}", near.progress);
        assert!(near.progress >= 0.0 && near.progress < t.length());
        assert_eq!(near, t.nearest_brute_force(x, y), "grid and brute force agree bit for bit");
        checked += 1;
    }
    assert_eq!(checked, 12_000);
    // A point far away is still answered exactly.
    let (bd, _) = brute(t, 1e5, -3e4);
    assert!((t.nearest(1e5, -3e4).distance - bd).abs() <= 1e-12 * bd);
}

/// The grid's narrowed candidate lists must hold the nearest segment of every point of a cell,
/// its corners and edges included: cells near the centre line (where the lists are narrowed),
/// probed at corners, edge midpoints, points just inside the edges and random interior points.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn grid_candidates_hold_the_nearest_segment_everywhere_in_a_cell() {
    let t = Track::shared();
    let (x0, y0, edge) = t.grid_geometry();
    let mut rng = Rng(77);
    let c = t.centre();
    let eps = 1e-9;
    for _ in 0..3000 {
        let p = c[(rng.next() * c.len() as f64) as usize];
        let (x, y) = (p[0] + rng.range(-24.0, 24.0), p[1] + rng.range(-24.0, 24.0));
        let (i, j) = (((x - x0) / edge).floor(), ((y - y0) / edge).floor());
        let (cx, cy) = (x0 + i * edge, y0 + j * edge);
        let mut probes =
            vec![(rng.range(0.0, edge), rng.range(0.0, edge)), (rng.range(0.0, edge), rng.range(0.0, edge))];
        for (u, v) in [(0.0, 0.0), (0.5, 0.0), (0.0, 0.5), (0.5, 0.5)] {
            probes.push((u * edge, v * edge));
            probes.push((u * edge + eps, v * edge + eps));
            probes.push((edge - eps - u * edge, edge - eps - v * edge));
        }
        for (dx, dy) in probes {
            let (qx, qy) = (cx + dx, cy + dy);
            assert_eq!(t.nearest(qx, qy), t.nearest_brute_force(qx, qy), "({qx}, {qy}) in the cell at ({cx}, {cy})");
            let lanes =
                t.distance_lanes(mpopi::lanes::Lanes([qx; 4]), mpopi::lanes::Lanes([qy; 4]), DistanceMode::Exact);
            assert_eq!(lanes.0[0].to_bits(), t.nearest_brute_force(qx, qy).distance.to_bits());
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn coarse_distance_is_the_reference_approximation() {
    let t = Track::shared();
    // On a coarse vertex the coarse distance is 0; between vertices it differs from exact.
    let p = t.coarse_points()[5];
    assert!(t.distance(p[0], p[1], DistanceMode::Coarse) < 1e-9);
    let mut max_diff: f64 = 0.0;
    for i in 0..t.centre().len() {
        let q = t.centre()[i];
        max_diff = max_diff.max(t.distance(q[0], q[1], DistanceMode::Coarse));
    }
    assert!(max_diff > 0.5 && max_diff < HALF_WIDTH, "chord error on the centre line {max_diff}");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn lap_rule_on_teleported_crossings() {
    let mut env = CarRacing::new(1).unwrap().with_laps(2);
    let below = |x: f64| CarState::new(x, -0.5, core::f64::consts::FRAC_PI_2, 10.0);
    // Crossing y = 0 far from the origin is not a lap.
    env.set_cars(&[below(16.0)]);
    env.step(&[0.0, 0.0]);
    assert!(env.cars()[0].y > 0.0);
    assert_eq!(env.laps(), 0);
    // Crossing near the start line is.
    env.set_cars(&[below(1.5)]);
    env.step(&[0.0, 0.0]);
    assert_eq!(env.laps(), 1);
    assert_eq!(env.lap_steps(), &[2]);
    assert!(!env.done());
    // Going downwards across y = 0 is not a lap.
    env.set_cars(&[CarState::new(1.5, 0.5, -core::f64::consts::FRAC_PI_2, 10.0)]);
    env.step(&[0.0, 0.0]);
    assert_eq!(env.laps(), 1);
    env.set_cars(&[below(-3.0)]);
    env.step(&[0.0, 0.0]);
    assert_eq!(env.laps(), 2);
    assert_eq!(env.lap_steps(), &[2, 4]);
    assert!(env.done());
    assert!(env.success(), "no violations: {:?}", env.violations());
    let m = env.metrics();
    let get = |n: &str| m.iter().find(|x| x.name == n).unwrap().value;
    assert_eq!(get("laps"), Some(2.0));
    assert!((get("lap_1_time").unwrap() - 0.2).abs() < 1e-12);
    assert!((get("lap_2_time").unwrap() - 0.4).abs() < 1e-12);
    assert_eq!(get("completed"), Some(1.0));
}

/// Pure-pursuit driver on the centre line with the real dynamics.
fn pursuit_action(env: &CarRacing, i: usize, speed: f64) -> [f64; 2] {
    let t = env.track();
    let c = env.cars()[i];
    let target = t.point_at(env.progress(i) + 10.0);
    let (dx, dy) = (target[0] - c.x, target[1] - c.y);
    let alpha = libm::atan2(dy, dx) - c.psi;
    let alpha = libm::atan2(libm::sin(alpha), libm::cos(alpha));
    let ld = (dx * dx + dy * dy).sqrt();
    let delta = libm::atan(2.0 * env.params().wheelbase() * libm::sin(alpha) / ld);
    [delta / env.params().delta_max, (0.5 * (speed - c.vx)).clamp(-1.0, 1.0)]
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn two_laps_driven_along_the_centre_line() {
    let mut env = CarRacing::new(1).unwrap();
    let mut max_d: f64 = 0.0;
    while !env.done() {
        let a = pursuit_action(&env, 0, 12.0);
        env.step(&a);
        max_d = max_d.max(env.distance(0));
    }
    assert_eq!(env.laps(), 2, "steps {}", env.steps());
    assert!(max_d < 5.0, "stays near the centre: {max_d}");
    assert!(env.success(), "{:?}", env.violations());
    let pl = env.progress_laps(0);
    assert!((pl - 2.0).abs() < 0.01, "progress laps {pl}");
    let l = env.lap_steps();
    // ~1186.6 m at ≈ 12 m/s: ≈ 99 s per lap.
    assert!(l[0] > 900 && l[0] < 1100, "{l:?}");
    assert!(l[1] - l[0] > 900 && l[1] - l[0] < 1100, "{l:?}");
    assert_eq!(env.steps(), l[1]);
    let m = env.metrics();
    let get = |n: &str| m.iter().find(|x| x.name == n).unwrap().value.unwrap();
    assert!((get("mean_speed") - 12.0).abs() < 0.5);
    assert!(get("max_speed") < 13.0);
    assert!(get("max_beta_deg") < 45.0 && get("max_beta_deg") > 0.0);
    assert_eq!(get("completed"), 1.0);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn multi_car_reward_terms() {
    let env = CarRacing::new(2).unwrap();
    let t = env.track();
    let c = t.centre();
    let on = |i: usize, off: f64, vx: f64, vy: f64| {
        // Point i of the centre line shifted `off` metres along +x.
        CarState { vy, ..CarState::new(c[i][0] + off, c[i][1], 1.0, vx) }
    };
    let d = |s: &CarState| t.distance(s.x, s.y, DistanceMode::Exact);

    // Collision pair: 3 m apart.
    let s = [on(100, 0.0, 10.0, 0.0), on(100, 3.0, 12.0, 0.0)];
    let r = env.reward_terms(&s);
    assert_eq!(r.colliding_pairs(), 1);
    assert_eq!(r.collision, -COLLISION_PENALTY);
    assert!((r.pair_distance + 3.0).abs() < 1e-12);
    assert!((r.speed - 44.0).abs() < 1e-12);
    assert!((r.distance + d(&s[1])).abs() < 1e-12 && d(&s[0]) == 0.0);
    assert_eq!((r.off_track_cars(), r.drifting_cars(), r.beta, r.track), (0, 0, 0.0, 0.0));
    let want = 44.0 - d(&s[1]) - 3.0 - 11_000.0;
    assert!((env.reward_of(&s) - want).abs() < 1e-9);

    // Separated pair: 10 m apart, no collision.
    let s = [on(300, 0.0, 10.0, 0.0), on(300, 10.0, 10.0, 0.0)];
    let r = env.reward_terms(&s);
    assert_eq!((r.colliding_pairs(), r.collision), (0, 0.0));
    assert!((r.pair_distance + 10.0).abs() < 1e-12);

    // Exactly 4 m still collides (≤).
    let s = [on(300, 0.0, 10.0, 0.0), on(300, 4.0, 10.0, 0.0)];
    assert_eq!(env.reward_terms(&s).colliding_pairs(), 1);

    // Off-track car: 20 m left of the centre line.
    let (p, q) = (c[500], c[501]);
    let (tx, ty) = (q[0] - p[0], q[1] - p[1]);
    let nl = (tx * tx + ty * ty).sqrt();
    let far = CarState::new(p[0] - 20.0 * ty / nl, p[1] + 20.0 * tx / nl, 0.0, 10.0);
    assert!(d(&far) >= HALF_WIDTH);
    let s = [on(500, 0.0, 10.0, 0.0), far];
    let r = env.reward_terms(&s);
    assert_eq!((r.off_track_cars(), r.track), (1, -TRACK_PENALTY));
    assert!((r.distance + d(&far)).abs() < 1e-12);

    // Drifting car: β = atan2(12, 10) ≈ 50° > 45°; β = atan2(9, 10) ≈ 42° is fine.
    let s = [on(600, 0.0, 10.0, 12.0), on(650, 0.0, 10.0, 9.0)];
    let r = env.reward_terms(&s);
    assert_eq!((r.drifting_cars(), r.beta), (1, -5000.0));
    let v = (100.0f64 + 144.0).sqrt() + (100.0f64 + 81.0).sqrt();
    assert!((r.speed - 2.0 * v).abs() < 1e-12);
    // Total is the sum of the pieces.
    assert!((r.total() - (r.speed + r.distance + r.beta + r.pair_distance)).abs() < 1e-9);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn violations_are_counted_per_step() {
    let mut env = CarRacing::new(3).unwrap();
    let start: Vec<CarState> = env.cars().to_vec();
    assert_eq!(start[1].x, 5.0);
    assert_eq!(start[2].x, -5.0);
    // Cars 1 and 2 side by side 2 m apart: a collision on every step.
    let mut s = start.clone();
    s[1].x = 2.0;
    env.set_cars(&s);
    let r = env.step(&[0.0; 6]);
    assert!(r < -10_000.0);
    assert_eq!(env.violations(), Violations { beta: 0, track: 0, collision: 1 });
    // Car 3 far off the track: track violations accumulate until the limit ends the episode.
    let mut s = env.cars().to_vec();
    s[1].x = 8.0;
    s[2].x = -40.0;
    env.set_cars(&s);
    for k in 0..11 {
        assert!(!env.done(), "done early at {k}");
        env.step(&[0.0; 6]);
    }
    assert_eq!(env.violations().track, 11);
    assert_eq!(env.violations().collision, 1);
    assert!(env.done() && !env.success());
    // Drift violations end the episode after more than 50 steps.
    let mut env = CarRacing::new(1).unwrap();
    for _ in 0..51 {
        assert!(!env.done());
        let c = CarState { vy: 20.0, ..CarRacing::initial_state(0) };
        env.set_cars(&[c]);
        env.step(&[0.0, 0.0]);
    }
    assert_eq!(env.violations().beta, 51);
    assert!(env.done());
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn car_counts_and_start_grid() {
    for bad in [0usize, 7, 100] {
        let e = CarRacing::new(bad).unwrap_err();
        assert_eq!(e, format!("cars must be between 1 and 6, got {bad}"));
    }
    let env = CarRacing::new(6).unwrap();
    let xs: Vec<f64> = env.cars().iter().map(|c| c.x).collect();
    assert_eq!(xs, vec![0.0, 5.0, -5.0, 10.0, -10.0, 15.0]);
    for c in env.cars() {
        assert_eq!((c.y, c.psi, c.vx, c.vy, c.r, c.delta), (0.0, core::f64::consts::FRAC_PI_2, 10.0, 0.0, 0.0, 0.0));
    }
    for n in 1..=6 {
        let env = CarRacing::new(n).unwrap();
        assert_eq!(env.action_dim(), 2 * n);
        assert_eq!(env.trace_len(), 2 * n);
        assert_eq!(env.action_bounds(2 * n - 1), (-1.0, 1.0));
        let mut out = Vec::new();
        env.trace(&mut out);
        assert_eq!(out.len(), 2 * n);
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn clone_is_independent_and_reset_is_deterministic() {
    let mut env = CarRacing::new(2).unwrap();
    env.step(&[0.3, 0.5, -0.2, 1.0]);
    let snapshot = env.cars().to_vec();
    let mut copy = env.clone();
    for _ in 0..20 {
        copy.step(&[1.0, 1.0, -1.0, -1.0]);
    }
    assert_eq!(env.cars(), &snapshot[..]);
    assert_eq!(env.steps(), 1);
    assert_eq!(copy.steps(), 21);
    assert_ne!(copy.cars(), env.cars());
    // Same actions from the same state give the same result.
    let mut a = env.clone();
    let mut b = env.clone();
    for k in 0..10 {
        let act = [0.1 * k as f64 - 0.5, 0.7, 0.2, -0.3];
        assert_eq!(a.step(&act), b.step(&act));
    }
    assert_eq!(a.cars(), b.cars());
    a.reset(1);
    b.reset(99);
    assert_eq!(a.cars(), b.cars());
    assert_eq!(a.cars(), CarRacing::new(2).unwrap().cars());
    assert_eq!((a.steps(), a.laps(), a.violations()), (0, 0, Violations::default()));
    assert!(std::mem::size_of::<CarRacing>() < 1024);
}

/// FNV-1a over the bits of a 300-step, 2-car episode (dynamics, distances, rewards). The
/// constant was recorded natively; the wasm run must reproduce it bit for bit.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn bit_identical_trajectory_fingerprint() {
    let mut env = CarRacing::new(2).unwrap();
    let mut rng = Rng(7);
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |v: f64| {
        for b in v.to_bits().to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for _ in 0..300 {
        let a: [f64; 4] = core::array::from_fn(|_| rng.range(-1.0, 1.0));
        eat(env.step(&a));
        for (i, c) in env.cars().iter().enumerate() {
            c.to_array().into_iter().for_each(&mut eat);
            eat(env.distance(i));
            eat(env.progress(i));
        }
    }
    println!("fingerprint {h:#018x}");
    assert_eq!(h, FINGERPRINT, "fingerprint {h:#018x}");
}

const FINGERPRINT: u64 = 0x9a3c_cdc4_1da0_478e;
