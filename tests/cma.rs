//! CMA-ES constants against the published formulas (Kochenderfer & Wheeler Alg. 8.9), and the
//! reference values of facts §3.8 for (K, n) = (150, 100), (375, 100), (20, 15).

use mpopi::ais::CmaConstants;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

fn close(a: f64, b: f64, rel: f64, what: &str) {
    assert!(((a - b) / b).abs() < rel, "{what}: {a} vs {b}");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn constants_match_the_published_table() {
    // (K, n, μ, μ_eff, c_σ, d_σ, c_c, c_1, c_μ, E) from the facts file's own evaluation.
    let table = [
        (150, 100, 30, 24.8445, 0.20674, 1.20674, 0.04066, 1.944e-4, 4.389e-3, 9.975),
        (375, 100, 75, 60.8005, 0.37877, 1.37877, 0.04380, 1.938e-4, 1.1241e-2, 9.975),
        (20, 15, 4, 3.5977, 0.23721, 1.23721, 0.21765, 7.427e-3, 1.2821e-2, 3.8093),
    ];
    for (k, n, mu, mu_eff, cs, ds, cc, c1, cmu, e) in table {
        let c = CmaConstants::new(n, k, mu);
        let tag = format!("K={k} n={n}");
        close(c.mu_eff, mu_eff, 1e-5, &format!("{tag} mu_eff"));
        close(c.c_sigma, cs, 5e-5, &format!("{tag} c_sigma"));
        close(c.d_sigma, ds, 5e-5, &format!("{tag} d_sigma"));
        close(c.c_c, cc, 5e-4, &format!("{tag} c_c"));
        close(c.c_1, c1, 5e-4, &format!("{tag} c_1"));
        close(c.c_mu, cmu, 5e-4, &format!("{tag} c_mu"));
        close(c.expected_norm, e, 5e-4, &format!("{tag} E"));
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn constants_follow_the_formulas_and_weights_are_textbook() {
    for (n, k, mu) in [(15, 20, 4), (100, 150, 30), (30, 60, 30), (600, 375, 75)] {
        let c = CmaConstants::new(n, k, mu);
        let nf = n as f64;
        let raw: Vec<f64> = (1..=k).map(|i| ((k as f64 + 1.0) / 2.0).ln() - (i as f64).ln()).collect();
        let pos: f64 = raw[..mu].iter().sum();
        let mu_eff = 1.0 / raw[..mu].iter().map(|w| (w / pos).powi(2)).sum::<f64>();
        assert!((c.mu_eff - mu_eff).abs() < 1e-9 * mu_eff);
        let cs = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        assert!((c.c_sigma - cs).abs() < 1e-12);
        let ds = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + cs;
        assert!((c.d_sigma - ds).abs() < 1e-12);
        let c1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        assert!((c.c_1 - c1).abs() < 1e-15);
        let cmu = (1.0 - c1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff));
        assert!((c.c_mu - cmu).abs() < 1e-15);
        // Elites: positive, summing to 1; unselected positive ranks: 0; the worst: negative,
        // summing to −(1 + c_1/c_μ).
        let w = &c.weights;
        assert!((w[..mu].iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(w[..mu].iter().all(|&x| x > 0.0));
        assert!(w[mu..].iter().all(|&x| x <= 0.0), "no positive weight outside the elites");
        let neg: f64 = w.iter().filter(|&&x| x < 0.0).sum();
        assert!((neg + 1.0 + c1 / cmu).abs() < 1e-9, "negative weights sum {neg}");
        assert!(w.windows(2).all(|p| p[0] >= p[1]), "weights fall with rank");
    }
}

/// In two dimensions the book's negative weights, −(1 + c_1/c_μ) in all, can outweigh what C
/// keeps, (1 − c_1 − c_μ), and make it indefinite when the worst samples lie on one line; an
/// update that does is redone with them scaled to Hansen's bound −(1 − c_1 − c_μ)/(n c_μ), which
/// cannot. The scale is below 1 exactly where the bound is below the book's sum.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn the_positive_definite_bound_of_the_negative_weights() {
    for (n, k, mu) in [(2, 30, 6), (2, 50, 10), (15, 20, 4), (100, 375, 75), (400, 150, 30)] {
        let c = CmaConstants::new(n, k, mu);
        let nf = n as f64;
        let (book, bound) = (1.0 + c.c_1 / c.c_mu, (1.0 - c.c_1 - c.c_mu) / (nf * c.c_mu));
        let expected = if bound < book { bound / book } else { 0.0 };
        assert!((c.posdef_scale - expected).abs() < 1e-15, "K={k} n={n}");
        if bound < book {
            // Worst case: every scaled negative δ along one direction, ‖C^{-1/2}δ‖² = n each.
            let kept = 1.0 - c.c_1 - c.c_mu;
            assert!(kept - c.c_mu * nf * book * c.posdef_scale >= -1e-12, "K={k} n={n}: C would lose definiteness");
        }
    }
}

/// The lesson's CMA-ES 30×4 adapts in every control step of its first ten (each draws all four
/// batches unless its elites agree), where the unbounded weights made C indefinite.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn cma_adapts_in_the_two_dimensional_lesson() {
    use mpopi::env::valley::Valley;
    use mpopi::{Environment, Method, Planner, PlannerSettings};
    let mut s = PlannerSettings::valley(Method::Cma);
    s.samples = 30;
    s.ais_iterations = 4;
    let mut env = Valley::new(30);
    env.reset(1);
    let mut p = Planner::new(&env, s, 1).unwrap();
    for step in 0..10 {
        let a = p.plan(&env).to_vec();
        assert_eq!(p.status().iterations, 4, "step {step} stopped adapting early");
        env.step(&a);
    }
}
