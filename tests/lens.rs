//! The lens and the covariance view rest on these, checked against the dense matrices: the
//! projected ellipse is the projection of the proposal's covariance, a grid cell's cost has the
//! bits of the planner's rollout of that sequence, the correlation image is the correlation
//! matrix, and the penalties each sample met are those its cost terms show (on both targets).

use mpopi::env::car::CarRacing;
use mpopi::env::valley::Valley;
use mpopi::env::{rollout_penalised_by_steps, Environment};
use mpopi::lens::{correlation_image, drawn_by_rank, grid_costs, spread_by_channel, Grid, Plane};
use mpopi::{Method, Planner, PlannerSettings};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// A recorded step of `method` on one car with a short horizon (mT = 10), after a few steps.
fn recorded_car_step(method: Method) -> (CarRacing, Planner) {
    let mut env = CarRacing::new(1).unwrap();
    env.reset(1);
    let mut s = PlannerSettings::car_racing(method, 1);
    (s.samples, s.ais_iterations, s.horizon) = (40, if method == Method::Mppi { 1 } else { 4 }, 5);
    let mut planner = Planner::new(&env, s, 7).unwrap();
    planner.set_recording(true);
    for _ in 0..3 {
        let a = planner.plan(&env).to_vec();
        env.step(&a);
    }
    planner.plan(&env);
    (env, planner)
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_projected_ellipse_is_the_projection_of_the_covariance() {
    for method in [Method::Mppi, Method::Mu, Method::MuSigma, Method::Pmc, Method::Ce, Method::Cma] {
        let (_, planner) = recorded_car_step(method);
        let rec = planner.record().unwrap();
        let plane = Plane::of_step(rec).unwrap();
        let [e1, e2] = &plane.axes;
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        assert!((dot(e1, e1) - 1.0).abs() < 1e-12 && (dot(e2, e2) - 1.0).abs() < 1e-12 && dot(e1, e2).abs() < 1e-12);
        for (i, it) in rec.iterations.iter().enumerate() {
            let p = it.proposal.as_ref().expect("the batch's proposal is recorded");
            let dense = p.covariance();
            let n = e1.len();
            let quad = |a: &[f64], b: &[f64]| {
                (0..n).map(|r| (0..n).map(|c| a[r] * dense[(r, c)] * b[c]).sum::<f64>()).sum::<f64>()
            };
            let expected = [quad(e1, e1), quad(e1, e2), quad(e2, e2)];
            let got = plane.project_covariance(p);
            for (g, e) in got.iter().zip(expected) {
                assert!((g - e).abs() <= 1e-10 * e.abs().max(1e-6), "{method:?} ℓ = {i}: {got:?} vs {expected:?}");
            }
            // The recorded mean is the proposal's, and projects as a point.
            assert_eq!(p.mean, it.mean);
        }
        // The first axis follows the mean's move when it moved.
        let (first, last) = (&rec.iterations[0].mean, &rec.iterations[rec.iterations.len() - 1].mean);
        let moved: Vec<f64> = last.iter().zip(first).map(|(a, b)| a - b).collect();
        let length = dot(&moved, &moved).sqrt();
        if length > 1e-9 {
            assert!((dot(&moved, e1) - length).abs() < 1e-9 * length, "{method:?}: e1 is not the mean's move");
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_grid_cell_costs_what_the_planner_rolled_out() {
    // The 2-D lesson: the plane of its two channels through U = 0, a grid point on a sample.
    let mut env = Valley::new(30);
    env.reset(0);
    let mut planner = Planner::new(&env, PlannerSettings::valley(Method::Ce), 4).unwrap();
    planner.set_recording(true);
    planner.plan(&env);
    let rec = planner.record().unwrap();
    let plane = Plane::coordinates(&rec.iterations[0].mean, 2, (0, 0), (0, 1)).unwrap();
    for it in &rec.iterations {
        for k in [0, 7, 19] {
            let (a, b) = (it.controls[2 * k], it.controls[2 * k + 1]);
            let grid = Grid { a: (a, a + 1.0), b: (b, b + 1.0), cells: 2 };
            let costs = grid_costs(&env, &plane.through(&[0.0, 0.0]), &grid, 1);
            assert_eq!(costs[0].to_bits(), it.costs[k].to_bits(), "sample {k}");
        }
    }
    // Four cars: the grid point at (0, 0) of a plane through a sample is that sample.
    let mut cars = CarRacing::new(4).unwrap();
    cars.reset(1);
    let mut s = PlannerSettings::car_racing(Method::Ce, 4);
    (s.samples, s.ais_iterations, s.horizon) = (20, 3, 10);
    let mut planner = Planner::new(&cars, s, 2).unwrap();
    planner.set_recording(true);
    planner.plan(&cars);
    let rec = planner.record().unwrap();
    let lens = Plane::of_step(rec).unwrap();
    let n = rec.iterations[0].mean.len();
    for it in &rec.iterations {
        for k in [0, 11] {
            let through = lens.through(&it.controls[k * n..(k + 1) * n]);
            let costs = grid_costs(&cars, &through, &Grid { a: (0.0, 1.0), b: (0.0, 1.0), cells: 2 }, 10);
            assert_eq!(costs[0].to_bits(), it.costs[k].to_bits(), "car sample {k}");
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_spread_is_the_root_of_the_covariances_diagonal_by_channel() {
    let (m, t) = (2, 5);
    for method in [Method::Mppi, Method::Mu, Method::MuSigma, Method::Pmc, Method::Ce, Method::Cma] {
        let (_, planner) = recorded_car_step(method);
        let rec = planner.record().unwrap();
        let prior = &planner.settings().action_std;
        for (l, it) in rec.iterations.iter().enumerate() {
            let p = it.proposal.as_ref().unwrap();
            let dense = p.covariance();
            let spread = spread_by_channel(p, m);
            assert_eq!(spread.len(), m * t);
            // Entry c·T + t is channel c at time t, element t·m + c of the sequence.
            for (k, s) in spread.iter().enumerate() {
                let i = (k % t) * m + k / t;
                assert!((s - dense[(i, i)].sqrt()).abs() < 1e-12 * (1.0 + s), "{method:?} ℓ = {l}, entry {k}");
            }
            // The first batch is drawn from the prior (CMA-ES's from its own initial step size),
            // and MPPI and μ-AIS never leave it.
            if (l == 0 && method != Method::Cma) || matches!(method, Method::Mppi | Method::Mu) {
                for (k, s) in spread.iter().enumerate() {
                    assert!(
                        (s - prior[k / t]).abs() < 1e-12,
                        "{method:?} ℓ = {l}: σ {s} against the prior's {}",
                        prior[k / t]
                    );
                }
            }
        }
        // CE's refits narrow the cloud on the whole (an element may widen).
        if method == Method::Ce {
            let last = spread_by_channel(rec.iterations.last().unwrap().proposal.as_ref().unwrap(), m);
            let ratio = last.iter().enumerate().map(|(k, s)| s / prior[k / t]).sum::<f64>() / last.len() as f64;
            assert!(ratio < 1.0, "CE's last batch: σ {ratio} of the prior's on average");
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_correlation_image_is_the_correlation_matrix_by_channel() {
    let (_, planner) = recorded_car_step(Method::Cma);
    let rec = planner.record().unwrap();
    let p = rec.iterations.last().unwrap().proposal.as_ref().unwrap();
    let dense = p.covariance();
    let (m, t) = (2, 5);
    let (full, size) = correlation_image(p, m, 100);
    assert_eq!(size, 10, "at most mT pixels a side");
    // Pixel (p, q) is channel p / T at time p % T against channel q / T at time q % T.
    for px in 0..10 {
        for qx in 0..10 {
            let (i, j) = ((px % t) * m + px / t, (qx % t) * m + qx / t);
            let r = dense[(i, j)] / (dense[(i, i)] * dense[(j, j)]).sqrt();
            assert!((full[px * 10 + qx] as f64 - r).abs() < 1e-6, "({px}, {qx})");
        }
    }
    assert!(full.iter().step_by(11).all(|&d| (d - 1.0).abs() < 1e-6), "ones on the diagonal");
    // Downsampled: each pixel is the mean of its block.
    let (half, size) = correlation_image(p, m, 5);
    assert_eq!(size, 5);
    for bi in 0..5 {
        for bj in 0..5 {
            let mean = (0..2)
                .flat_map(|a| (0..2).map(move |b| (a, b)))
                .map(|(a, b)| full[(2 * bi + a) * 10 + 2 * bj + b] as f64)
                .sum::<f64>()
                / 4.0;
            assert!((half[bi * 5 + bj] as f64 - mean).abs() < 1e-6);
        }
    }
    // MPPI's Σ is the constant diagonal: no correlation off it.
    let (_, mppi) = recorded_car_step(Method::Mppi);
    let (img, _) = correlation_image(mppi.record().unwrap().iterations[0].proposal.as_ref().unwrap(), m, 10);
    for (k, v) in img.iter().enumerate() {
        assert_eq!(*v, if k % 11 == 0 { 1.0 } else { 0.0 });
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn penalised_samples_are_those_whose_terms_show_a_penalty() {
    // Four cars at the start, noisy controls: some samples collide or drift, some do not.
    let mut cars = CarRacing::new(4).unwrap();
    cars.reset(1);
    let (k, h) = (24, 30);
    let controls: Vec<f64> =
        (0..k * h * 8).map(|i| ((i * 7919 % 1000) as f64 / 500.0 - 1.0).clamp(-1.0, 1.0)).collect();
    let (mut fast, mut slow) = (vec![0.0; k], vec![0.0; k]);
    let (mut fast_flags, mut slow_flags) = (vec![false; k], vec![true; k]);
    let (mut fast_traces, mut slow_traces) = (Vec::new(), Vec::new());
    cars.rollout_penalised(&controls, h, &mut fast, Some(&mut fast_traces), &mut fast_flags);
    rollout_penalised_by_steps(&cars, &controls, h, &mut slow, Some(&mut slow_traces), &mut slow_flags);
    let mut plain = vec![0.0; k];
    cars.rollout(&controls, h, &mut plain, None);
    for i in 0..k {
        assert_eq!(fast[i].to_bits(), plain[i].to_bits());
        assert_eq!(fast[i].to_bits(), slow[i].to_bits());
    }
    assert_eq!(fast_traces, slow_traces);
    assert_eq!(fast_flags, slow_flags);
    assert!(fast_flags.iter().any(|&f| f) && fast_flags.iter().any(|&f| !f), "{fast_flags:?}");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn batch_figures_are_those_of_the_recorded_costs() {
    let mut cars = CarRacing::new(4).unwrap();
    cars.reset(1);
    let mut s = PlannerSettings::car_racing(Method::Ce, 4);
    (s.samples, s.ais_iterations, s.horizon) = (21, 3, 25);
    let mut planner = Planner::new(&cars, s, 5).unwrap();
    planner.set_recording(true);
    planner.plan(&cars);
    let rec = planner.record().unwrap();
    let figures = mpopi::lens::batch_figures(rec);
    assert_eq!(figures.len(), 3);
    let before = cars.clone();
    for (f, it) in figures.iter().zip(&rec.iterations) {
        let mut c = it.costs.clone();
        c.sort_by(f64::total_cmp);
        assert_eq!((f.samples, f.best, f.median), (21, c[0], c[10]));
        // Clean samples: those whose cost terms hold no penalty, sample by sample.
        let names = before.cost_terms();
        let clean = (0..21)
            .filter(|&k| {
                let t = rec
                    .sample_terms(&before, rec.iterations.iter().position(|x| std::ptr::eq(x, it)).unwrap(), k)
                    .unwrap();
                names.iter().zip(&t.terms).all(|(n, v)| !before.penalty_terms().contains(n) || *v == 0.0)
            })
            .count();
        assert_eq!(f.clean, clean);
    }
}

/// The samples the lens draws are the proposal's own draws U′ + ε_k (not the clamped controls the
/// rollouts used), so on the lens's plane their mean lies inside the proposal's 1σ ellipse: the
/// sample mean of K draws sits about 1/√K of a σ from U′.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_drawn_samples_mean_lies_inside_the_projected_proposals_1_sigma() {
    for method in [Method::Mppi, Method::Mu, Method::MuSigma, Method::Pmc, Method::Ce, Method::Cma] {
        let (env, planner) = recorded_car_step(method);
        let env_bounds = |c: usize| env.action_bounds(c);
        let rec = planner.record().unwrap();
        let plane = Plane::of_step(rec).unwrap();
        let n = rec.iterations[0].mean.len();
        for (i, it) in rec.iterations.iter().enumerate() {
            let drawn = it.drawn();
            assert_eq!(drawn.len(), it.controls.len());
            let k = drawn.len() / n;
            let (mut a, mut b) = (0.0, 0.0);
            for x in drawn.chunks_exact(n) {
                let p = plane.project(x);
                (a, b) = (a + p[0] / k as f64, b + p[1] / k as f64);
            }
            let m = plane.project(&it.mean);
            let [saa, sab, sbb] = plane.project_covariance(it.proposal.as_ref().unwrap());
            let (da, db) = (a - m[0], b - m[1]);
            let det = saa * sbb - sab * sab;
            let mahalanobis2 = (sbb * da * da - 2.0 * sab * da * db + saa * db * db) / det;
            assert!(mahalanobis2 < 1.0, "{method:?} ℓ = {i}: the draws' mean is {:.2}σ from U′", mahalanobis2.sqrt());
            // Each control the rollout used is its draw, clamped to the action box.
            let m = 2;
            for (j, (u, v)) in it.controls.iter().zip(&drawn).enumerate() {
                let (lo, hi) = (env_bounds(j % m).0, env_bounds(j % m).1);
                assert_eq!(*u, v.clamp(lo, hi), "{method:?} ℓ = {i}: control {j}");
            }
        }
        // The plan is drawn as the weighted average gave it; the executed one is its clamp.
        assert_eq!(rec.plan.len(), rec.plan_controls.len());
    }
}

/// The one-state plane: two methods' plans of one state lie on its first axis, a distance apart
/// equal to the plans' own distance, and both through the same U.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_one_state_plane_runs_from_one_plan_to_the_other() {
    let (env, mppi) = recorded_car_step(Method::Mppi);
    let own = mppi.record().unwrap();
    let s = PlannerSettings {
        samples: 20,
        ais_iterations: 3,
        horizon: mppi.settings().horizon,
        ..PlannerSettings::car_racing(Method::Ce, 1)
    };
    let ce = mppi.replan_last(&env, &own.iterations[0].mean, s).unwrap();
    let other = ce.record().unwrap();
    let plane = Plane::between(own, other).unwrap();
    let (pa, pb) = (plane.project(&own.plan), plane.project(&other.plan));
    let apart: f64 = own.plan.iter().zip(&other.plan).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt();
    assert!(apart > 1e-6, "the two methods planned differently");
    assert!((pb[0] - pa[0] - apart).abs() < 1e-9 * apart.max(1.0), "{pa:?} → {pb:?}, {apart}");
    assert!((pb[1] - pa[1]).abs() < 1e-9, "{pa:?} → {pb:?}: the second axis is orthogonal to the plans' difference");
    assert_eq!(plane.origin, own.iterations[0].mean);
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_drawn_samples_are_ranked_by_cost_and_thinned_evenly_best_last() {
    let costs = [5.0, f64::NAN, 1.0, 3.0, 1.0, f64::INFINITY, 2.0];
    // Ranks: 2 (1.0), 4 (1.0, the later of a tie), 6, 3, 0, then the non-finite ones in order.
    let all = drawn_by_rank(&costs, 10);
    assert_eq!(all, [(6, 5), (5, 1), (4, 0), (3, 3), (2, 6), (1, 4), (0, 2)]);
    assert_eq!(drawn_by_rank(&costs, 3), [(6, 5), (3, 3), (0, 2)], "the worst, the middle and the best");
    assert_eq!(drawn_by_rank(&costs, 1), [(0, 2)], "only the best");
    assert_eq!(drawn_by_rank(&costs, 0), [(0, 2)], "a cap of 0 is 1");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_grid_is_a_requested_range_or_every_point_with_a_margin() {
    let g = Grid::around(&[[0.0, 1.0], [2.0, 3.0], [f64::NAN, 2.0]], 5).unwrap();
    assert_eq!((g.a, g.b, g.cells), ((-0.2, 2.2), (0.8, 3.2), 5), "a tenth of each span either side; NaN ignored");
    let flat = Grid::around(&[[1.0, 1.0]], 3).unwrap();
    assert_eq!((flat.a, flat.b), ((-1.2, 1.2), (-1.2, 1.2)), "no span: −1 … 1 with its margin");
    let r = Grid::over(&[0.0, 1.0, -2.0, 2.0], 4).unwrap();
    assert_eq!((r.a, r.b, r.cells), ((0.0, 1.0), (-2.0, 2.0), 4));
    for bad in [&[0.0, 1.0, 2.0][..], &[1.0, 0.0, 0.0, 1.0], &[0.0, f64::INFINITY, 0.0, 1.0]] {
        assert!(Grid::over(bad, 4).unwrap_err().starts_with("invalid range"), "{bad:?}");
    }
    assert_eq!(
        Grid::over(&[0.0, 1.0, 0.0, 1.0], 1).unwrap_err(),
        "invalid cells: got 1, expected 2 to 200 points a side"
    );
    assert!(Grid::around(&[], 201).is_err());
}

/// The page's choices of a lens's plane: automatic is the step's own plane; given axes go
/// through U and must be 2·mT values; named entries go through U or 0 and must exist.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_lens_plane_is_the_one_the_page_chose() {
    use mpopi::lens::PlaneChoice;
    let (_, planner) = recorded_car_step(Method::Ce);
    let rec = planner.record().unwrap();
    let u = rec.iterations[0].mean.clone();
    let n = u.len();
    let (auto, names) = PlaneChoice::Auto.plane(rec, 2).unwrap();
    assert_eq!((auto.axes.clone(), names), (Plane::of_step(rec).unwrap().axes, None));
    let axes: Vec<f64> = (0..2 * n).map(|i| i as f64).collect();
    let (given, _) = PlaneChoice::Axes(axes.clone()).plane(rec, 2).unwrap();
    assert_eq!((given.origin, given.axes), (u.clone(), [axes[..n].to_vec(), axes[n..].to_vec()]));
    let e = PlaneChoice::Axes(vec![0.0; 3]).plane(rec, 2).unwrap_err();
    assert_eq!(e, format!("invalid axes: got 3 values, expected 2 × mT = {}", 2 * n));
    for zero in [false, true] {
        let (p, names) = PlaneChoice::Coordinates { first: (0, 1), second: (4, 0), zero }.plane(rec, 2).unwrap();
        assert_eq!(names, Some([(0, 1), (4, 0)]));
        assert_eq!(p.origin, if zero { vec![0.0; n] } else { u.clone() });
        assert_eq!((p.axes[0][1], p.axes[1][8]), (1.0, 1.0));
    }
    let e = PlaneChoice::Coordinates { first: (5, 0), second: (0, 0), zero: false }.plane(rec, 2).unwrap_err();
    assert!(e.contains("no entry at t = 5"), "{e}");
}

/// A batch as the page draws it: its kept samples worst-ranked first with their own traces, and
/// each one's rank fraction, weight, selection count and cost from the record.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_drawn_batch_is_its_record_ranked_worst_first() {
    use mpopi::lens::drawn_batch;
    let (_, planner) = recorded_car_step(Method::Ce);
    let rec = planner.record().unwrap();
    let it = &rec.iterations[1];
    let per = rec.horizon * rec.trace_len;
    for cap in [40, 7] {
        let d = drawn_batch(it, per, cap);
        assert_eq!(d.samples.len(), cap.min(it.costs.len()));
        assert_eq!(d.traces.len(), d.samples.len() * per);
        for (j, &i) in d.samples.iter().enumerate() {
            assert_eq!(&d.traces[j * per..(j + 1) * per], &it.traces[i * per..(i + 1) * per]);
            let info = &d.info[4 * j..4 * j + 4];
            assert_eq!((info[1], info[2], info[3]), (it.weights[i] as f32, it.selected[i] as f32, it.costs[i] as f32));
        }
        // Worst first: rank fractions fall to 0 (the best, drawn last), costs never rise.
        assert_eq!(d.info[4 * (d.samples.len() - 1)], 0.0);
        assert!(d.info.chunks(4).zip(d.info.chunks(4).skip(1)).all(|(a, b)| a[0] > b[0] && a[3] >= b[3]));
        assert_eq!(d.selected, it.selected.iter().filter(|&&c| c > 0).count());
        assert_eq!(d.min_cost, it.costs.iter().copied().fold(f64::INFINITY, f64::min));
    }
}
