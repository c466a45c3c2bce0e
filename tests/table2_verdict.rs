//! Table II's verdict over the cells together, not one by one: is our HalfCheetah shortfall
//! against the paper's means chance? Every figure is computed here from the committed trial lines
//! (`results/table2-half-cheetah/trials.jsonl`, `results/table2-ant/trials.jsonl`, and the
//! rerun at the reference's 251 steps, `results/table2-half-cheetah-251/trials.jsonl`) and the
//! paper's Table II ([`HALF_CHEETAH`], [`ANT`]), and checked against the numbers printed in the
//! Table II section of `docs/results.md` and the Table II paragraph of `README.md`, to the
//! precision printed: a changed line or a changed number in the text fails the test.
//!
//! The method. For each cell (a planner at one budget), with our n = 10 totals of mean m and
//! sample standard deviation s (divisor n − 1), and the paper's mean m_p ± margin over n_p = 10
//! trials, whose s_p = margin·√n_p/1.96 (the margin is 1.96·s_p/√n_p):
//! z = (m − m_p)/√(s²/n + s_p²/n_p). Stouffer's Z = Σ z/√c over the c cells, with the two-sided
//! normal p = erfc(|Z|/√2). Checks of the same question: Student's t per cell with Welch's
//! degrees of freedom, its two-sided p turned back into a signed normal z, then Stouffer; a sign
//! test on the count of cells below; and the mean correlation of per-seed totals across pairs
//! of cells (they share seeds).
#![cfg(not(target_arch = "wasm32"))]

use serde_json::Value;
use std::path::Path;

/// One budget of the paper's Table II: effective samples K·L, MPOPI-CE's (K, L), then
/// (mean, ± margin) of MPPI (K·L × 1) and of MPOPI-CE.
type Row = (u64, (u64, u64), (f64, f64), (f64, f64));

/// The paper's Table II for HalfCheetah-v4 (Asmar et al., ICRA 2023): total reward over 10
/// trials, mean ± 1.96·s/√10.
const HALF_CHEETAH: [Row; 5] = [
    (250, (50, 5), (1554.0, 224.0), (2154.0, 223.0)),
    (500, (100, 5), (1973.0, 162.0), (2771.0, 183.0)),
    (1000, (125, 8), (2071.0, 103.0), (3358.0, 328.0)),
    (1500, (150, 10), (2192.0, 197.0), (3798.0, 140.0)),
    (3000, (200, 15), (2440.0, 108.0), (4737.0, 315.0)),
];

/// The paper's Ant-v4 row at the one budget measured here (250 effective samples).
const ANT: [Row; 1] = [(250, (50, 5), (1444.0, 92.0), (1711.0, 161.0))];

/// Trials per cell, in the paper and here.
const TRIALS: usize = 10;

/// The reference's "elite threshold": it keeps round(K·(1 − 0.8)) samples, the best 20 %.
const PAPER_ELITE_THRESHOLD: f64 = 0.8;

/// One cell: a planner at one budget, our totals by seed (1..=10) and the paper's (mean, ±).
struct Cell {
    planner: &'static str,
    effective: u64,
    totals: Vec<f64>,
    paper: (f64, f64),
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Sample standard deviation (divisor n − 1).
fn sd(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

/// The paper's standard deviation recovered from its ± margin (1.96·s/√10).
fn paper_sd(margin: f64) -> f64 {
    margin * (TRIALS as f64).sqrt() / 1.96
}

impl Cell {
    /// (our variance of the mean, the paper's).
    fn variances(&self) -> (f64, f64) {
        let s = sd(&self.totals);
        let sp = paper_sd(self.paper.1);
        (s * s / self.totals.len() as f64, sp * sp / TRIALS as f64)
    }

    fn z(&self) -> f64 {
        let (v, vp) = self.variances();
        (mean(&self.totals) - self.paper.0) / (v + vp).sqrt()
    }

    /// Our mean relative to the paper's, (m − m_p)/m_p.
    fn relative(&self) -> f64 {
        (mean(&self.totals) - self.paper.0) / self.paper.0
    }

    /// The z of Welch's t: t with Welch–Satterthwaite degrees of freedom, its two-sided p
    /// turned into the normal z with the same p and t's sign.
    fn welch_z(&self) -> f64 {
        let (v, vp) = self.variances();
        let t = (mean(&self.totals) - self.paper.0) / (v + vp).sqrt();
        let df = (v + vp).powi(2) / (v * v / (self.totals.len() - 1) as f64 + vp * vp / (TRIALS - 1) as f64);
        normal_z(t_two_sided(t, df)).copysign(t)
    }
}

/// Two-sided normal p of z.
fn normal_p(z: f64) -> f64 {
    libm::erfc(z.abs() / std::f64::consts::SQRT_2)
}

/// The z ≥ 0 whose two-sided normal p is `p` (bisection: normal_p falls as z grows).
fn normal_z(p: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 40.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if normal_p(mid) > p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Two-sided p of Student's t with `df` degrees of freedom: I_{df/(df+t²)}(df/2, 1/2).
fn t_two_sided(t: f64, df: f64) -> f64 {
    incomplete_beta(df / 2.0, 0.5, df / (df + t * t))
}

/// The regularised incomplete beta function I_x(a, b), by its continued fraction (evaluated
/// with Lentz's method) on the side of x where it converges fast.
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let log_front = libm::lgamma(a + b) - libm::lgamma(a) - libm::lgamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        log_front.exp() * beta_fraction(a, b, x) / a
    } else {
        1.0 - log_front.exp() * beta_fraction(b, a, 1.0 - x) / b
    }
}

/// The continued fraction of I_x(a, b) (without its front factor).
fn beta_fraction(a: f64, b: f64, x: f64) -> f64 {
    const FLOOR: f64 = 1e-300;
    let keep_off_zero = |v: f64| if v.abs() < FLOOR { FLOOR } else { v };
    let mut c = 1.0;
    let mut d = 1.0 / keep_off_zero(1.0 - (a + b) * x / (a + 1.0));
    let mut h = d;
    for i in 1..500 {
        let m = i as f64;
        for coefficient in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 / keep_off_zero(1.0 + coefficient * d);
            c = keep_off_zero(1.0 + coefficient / c);
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// Stouffer's combination Σz/√c.
fn stouffer(zs: &[f64]) -> f64 {
    zs.iter().sum::<f64>() / (zs.len() as f64).sqrt()
}

/// Two-sided sign test: the chance of `k` or fewer (or as many or more) of `n` fair coin flips.
fn sign_test(k: usize, n: usize) -> f64 {
    let k = k.min(n - k);
    let choose = |n: usize, r: usize| (0..r).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64);
    let tail: f64 = (0..=k).map(|i| choose(n, i)).sum::<f64>() / 2f64.powi(n as i32);
    (2.0 * tail).min(1.0)
}

/// Pearson's correlation of two equally long series.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let (ma, mb) = (mean(a), mean(b));
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma) * (x - ma)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb) * (y - mb)).sum();
    cov / (va * vb).sqrt()
}

/// The cells of a sweep folder's committed trial lines, MPPI's five budgets then CE's, every
/// line checked to be a `steps`-step episode with the paper's settings, and every cell to hold
/// 10 trials on seeds 1–10.
fn cells(sweep: &str, paper: &[Row], steps: u64) -> Vec<Cell> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("results").join(sweep).join("trials.jsonl");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
        .filter(|v: &Value| v["type"] == "trial")
        .collect();
    let mut out = Vec::new();
    for planner in ["mppi", "ce"] {
        for &(effective, (k, l), mppi, ce) in paper {
            let (samples, iterations, paper) = if planner == "mppi" { (effective, 1, mppi) } else { (k, l, ce) };
            let mut trials: Vec<(u64, f64)> = lines
                .iter()
                .filter(|v| v["planner"] == planner && v["effective_samples"] == effective)
                .map(|v| {
                    let s = &v["settings"];
                    let what = format!("{sweep} {planner} {effective} seed {}", v["seed"]);
                    assert_eq!(v["samples"], samples, "{what}: K");
                    assert_eq!(v["ais_iterations"], iterations, "{what}: L");
                    assert_eq!(v["steps"], steps, "{what}: a {steps}-step episode");
                    assert_eq!(s["horizon"], 50, "{what}: T");
                    assert_eq!(s["lambda"], 1.0, "{what}: λ");
                    assert_eq!(s["alpha"], 1.0, "{what}: α");
                    let std = s["action_std"].as_array().unwrap();
                    assert!(std.iter().all(|x| x == 0.5), "{what}: Σ = 0.25·I");
                    if planner == "ce" {
                        assert_eq!(s["cov_estimator"], "ss", "{what}: Schäfer–Strimmer");
                        let fraction = s["elite_fraction"].as_f64().unwrap();
                        let ours = libm::round(k as f64 * fraction);
                        let reference = libm::round(k as f64 * (1.0 - PAPER_ELITE_THRESHOLD));
                        assert_eq!(ours, reference, "{what}: the reference's elite count");
                    }
                    (v["seed"].as_u64().unwrap(), v["total_reward"].as_f64().unwrap())
                })
                .collect();
            trials.sort_by_key(|t| t.0);
            let seeds: Vec<u64> = trials.iter().map(|t| t.0).collect();
            assert_eq!(seeds, (1..=TRIALS as u64).collect::<Vec<_>>(), "{sweep} {planner} {effective}: seeds 1–10");
            let totals = trials.into_iter().map(|t| t.1).collect();
            out.push(Cell { planner, effective, totals, paper });
        }
    }
    out
}

/// Every figure of the combined verdict.
struct Verdict {
    below: usize,
    shortfall_pct: f64,
    z: Vec<f64>,
    stouffer: f64,
    p: f64,
    welch: f64,
    welch_p: f64,
    sign_p: f64,
    pairs: usize,
    pair_correlation: f64,
}

fn verdict(cells: &[Cell]) -> Verdict {
    let z: Vec<f64> = cells.iter().map(Cell::z).collect();
    let welch_z: Vec<f64> = cells.iter().map(Cell::welch_z).collect();
    let below = cells.iter().filter(|c| mean(&c.totals) < c.paper.0).count();
    let mut correlations = Vec::new();
    for (i, a) in cells.iter().enumerate() {
        for b in &cells[i + 1..] {
            correlations.push(correlation(&a.totals, &b.totals));
        }
    }
    let stouffer_z = stouffer(&z);
    let welch = stouffer(&welch_z);
    Verdict {
        below,
        shortfall_pct: -100.0 * mean(&cells.iter().map(Cell::relative).collect::<Vec<_>>()),
        stouffer: stouffer_z,
        p: normal_p(stouffer_z),
        welch,
        welch_p: normal_p(welch),
        sign_p: sign_test(below, cells.len()),
        pairs: correlations.len(),
        pair_correlation: mean(&correlations),
        z,
    }
}

/// `text` from the line `heading` to the next heading of the same level, whitespace collapsed
/// (so a sentence may wrap anywhere).
fn section(path: &str, heading: &str) -> String {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let start = text.find(&format!("\n{heading}\n")).unwrap_or_else(|| panic!("{path}: no '{heading}'"));
    let body = &text[start + 1..];
    let level = heading.split(' ').next().unwrap();
    let end = body[1..].find(&format!("\n{level} ")).map_or(body.len(), |e| e + 1);
    body[..end].split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The text right after `anchor`, which must occur exactly once in `text`.
fn after<'a>(text: &'a str, anchor: &str) -> &'a str {
    let hits = text.matches(anchor).count();
    assert_eq!(hits, 1, "'{anchor}' should occur once in the section, found {hits} times");
    &text[text.find(anchor).unwrap() + anchor.len()..]
}

/// The rest of `text` after `literal`, which it must start with.
fn skip<'a>(text: &'a str, literal: &str) -> &'a str {
    text.strip_prefix(literal).unwrap_or_else(|| panic!("expected '{literal}' at '{}'", head(text)))
}

fn head(text: &str) -> String {
    text.chars().take(60).collect()
}

/// A printed number at the start of `text` (sign −, - or +; digits with an optional fraction):
/// its value, its decimals and the rest of `text`.
fn number(text: &str) -> (f64, usize, &str) {
    let (sign, rest) = match text.chars().next() {
        Some('−') => (-1.0, &text['−'.len_utf8()..]),
        Some('-') => (-1.0, &text[1..]),
        Some('+') => (1.0, &text[1..]),
        _ => (1.0, text),
    };
    let len = rest.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(rest.len());
    let digits = rest[..len].trim_end_matches('.');
    let value: f64 = digits.parse().unwrap_or_else(|_| panic!("no number at '{}'", head(text)));
    let decimals = digits.find('.').map_or(0, |d| digits.len() - d - 1);
    (sign * value, decimals, &rest[digits.len()..])
}

/// Parses the number at the start of `text`, asserts it is `computed` to the precision printed,
/// and returns the rest.
fn check<'a>(text: &'a str, computed: f64, what: &str) -> &'a str {
    let (printed, decimals, rest) = number(text);
    let tolerance = 0.5 * 10f64.powi(-(decimals as i32)) + 1e-9;
    assert!(
        (printed - computed).abs() <= tolerance,
        "{what}: the text prints {printed}, the trial lines give {computed:.6} (to {decimals} decimals)"
    );
    rest
}

#[test]
fn the_paper_values_here_are_those_docs_results_prints_beside_ours() {
    let doc = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/results.md");
    let text = std::fs::read_to_string(doc).unwrap();
    let cells = cells("table2-half-cheetah", &HALF_CHEETAH, 250);
    for (i, &(effective, (k, l), mppi, ce)) in HALF_CHEETAH.iter().enumerate() {
        let start = format!("| {effective} | {effective}×1: ");
        let row =
            text.lines().find(|r| r.starts_with(&start)).unwrap_or_else(|| panic!("no HalfCheetah row {effective}"));
        let columns: Vec<&str> = row.split('|').map(str::trim).collect();
        assert_eq!(columns[3], format!("{} ± {}", mppi.0, mppi.1), "paper MPPI at {effective}");
        assert_eq!(columns[5], format!("{} ± {}", ce.0, ce.1), "paper CE at {effective}");
        // Our columns: mean ± 1.96·s/√n of the same lines.
        for (column, cell, label) in [(2, &cells[i], format!("{effective}×1")), (4, &cells[i + 5], format!("{k}×{l}"))]
        {
            let ours = skip(columns[column], &format!("{label}: "));
            let margin = 1.96 * sd(&cell.totals) / (TRIALS as f64).sqrt();
            let rest = check(ours, mean(&cell.totals), &format!("our mean, {label}"));
            check(skip(rest, " ± "), margin, &format!("our margin, {label}"));
        }
    }
}

#[test]
fn the_half_cheetah_cells_together_are_below_the_papers_as_docs_results_says() {
    let cells = cells("table2-half-cheetah", &HALF_CHEETAH, 250);
    let v = verdict(&cells);
    let text = section("docs/results.md", "## Table II (MuJoCo)");

    let rest = check(after(&text, "Our mean is the lower one in "), v.below as f64, "cells below");
    let rest = check(skip(rest, " of "), cells.len() as f64, "cells");
    check(skip(rest, " cells, by "), v.shortfall_pct, "mean relative shortfall (%)");
    for (planner, at) in [("mppi", "MPPI z: "), ("ce", "CE z: ")] {
        let mut rest = after(&text, at);
        let of: Vec<(&Cell, f64)> =
            cells.iter().zip(&v.z).filter(|(c, _)| c.planner == planner).map(|(c, &z)| (c, z)).collect();
        for (i, (cell, z)) in of.iter().enumerate() {
            if i > 0 {
                rest = skip(rest, ", ");
            }
            rest = check(rest, *z, &format!("z of {planner} at {}", cell.effective));
        }
    }
    let rest = check(after(&text, "Stouffer's combination Z = Σz/√10 = "), v.stouffer, "Stouffer's Z");
    check(skip(rest, " has a two-sided p = "), v.p, "two-sided p");
    let rest = check(after(&text, "(Welch's degrees of freedom) gives Z = "), v.welch, "Z from Welch's t");
    check(skip(rest, ", p = "), v.welch_p, "p from Welch's t");
    let rest = check(after(&text, "(a sign test on "), v.below as f64, "sign test: cells below");
    let rest = check(skip(rest, " of "), cells.len() as f64, "sign test: cells");
    check(skip(rest, ": p = "), v.sign_p, "sign test p");
    let rest = check(after(&text, "across the "), v.pairs as f64, "pairs of cells");
    check(skip(rest, " pairs of cells the per-seed totals correlate by "), v.pair_correlation, "mean correlation");

    // The reference's elite count at each K of Table II (the lines' own fraction is checked
    // against it in `cells`).
    let mut rest = check(after(&text, "which is our elite fraction "), 1.0 - PAPER_ELITE_THRESHOLD, "elite fraction");
    rest = skip(rest, " (");
    for (i, &(_, (k, _), _, _)) in HALF_CHEETAH.iter().enumerate() {
        rest = check(
            if i > 0 { skip(rest, ", ") } else { rest },
            libm::round(k as f64 * (1.0 - PAPER_ELITE_THRESHOLD)),
            "elites",
        );
    }
    rest = skip(rest, " elites of K = ");
    for (i, &(_, (k, _), _, _)) in HALF_CHEETAH.iter().enumerate() {
        rest = check(if i > 0 { skip(rest, ", ") } else { rest }, k as f64, "K");
    }

    // The combined shortfall is what the text calls unlikely to be chance.
    assert!(v.p < 0.05 && v.welch_p < 0.05, "the verdict says the shortfall is not chance");
}

#[test]
fn ant_has_one_budget_and_docs_results_gives_its_two_cells() {
    let cells = cells("table2-ant", &ANT, 250);
    let text = section("docs/results.md", "## Table II (MuJoCo)");
    let rest = check(after(&text, "Ant has only its "), ANT[0].0 as f64, "Ant's budget");
    let rest = skip(rest, " budget measured (");
    let rest = check(rest, cells.len() as f64, "Ant's cells");
    let rest = check(
        skip(rest, " cells), too few to combine: both means are below the paper's, by "),
        -100.0 * cells[0].relative(),
        "Ant MPPI shortfall",
    );
    let rest = check(skip(rest, " % (MPPI, z = "), cells[0].z(), "Ant MPPI z");
    let rest = check(skip(rest, ") and "), -100.0 * cells[1].relative(), "Ant CE shortfall");
    check(skip(rest, " % (CE, z = "), cells[1].z(), "Ant CE z");
    assert!(cells.iter().all(|c| c.relative() < 0.0), "both Ant means are below the paper's");
}

#[test]
fn readme_gives_the_same_combined_figures() {
    let rerun = rerun();
    let (v, at_251) = (verdict(&rerun.short), verdict(&rerun.long));
    let text = section("README.md", "## The MuJoCo worlds (Table II)");
    let rest = check(
        after(&text, "together the ten HalfCheetah cells sit below it: our mean is lower in "),
        v.below as f64,
        "cells below",
    );
    let rest = check(skip(rest, " of "), rerun.short.len() as f64, "cells");
    let rest = check(skip(rest, " cells, by "), v.shortfall_pct, "mean shortfall (%)");
    let rest =
        check(skip(rest, " % on average, and Stouffer's Z over their per-cell z is "), v.stouffer, "Stouffer's Z");
    let rest = check(skip(rest, " (two-sided p = "), v.p, "two-sided p");
    let rest = check(
        skip(rest, "). Rerun at the reference's 251 steps, our mean is lower in "),
        at_251.below as f64,
        "cells below at 251 steps",
    );
    let rest = check(skip(rest, " of "), rerun.long.len() as f64, "cells at 251 steps");
    let rest = check(skip(rest, ", by "), at_251.shortfall_pct, "mean shortfall at 251 steps (%)");
    let rest = check(skip(rest, " % (Z = "), at_251.stouffer, "Stouffer's Z at 251 steps");
    let rest = check(skip(rest, ", p = "), at_251.p, "two-sided p at 251 steps");
    let (lo, hi) = rerun.ratio_range();
    let rest = check(skip(rest, "): the 251st step, worth "), lo, "the least ratio to the mean step");
    let rest = check(skip(rest, "–"), hi, "the greatest ratio to the mean step");
    let rest = check(
        skip(rest, " times its cell's mean reward per step, closes "),
        v.shortfall_pct - at_251.shortfall_pct,
        "points the 251st step closes",
    );
    check(skip(rest, " of the "), v.shortfall_pct, "points of shortfall");
}

/// The numerical pieces against values known to more digits than the tests print.
#[test]
fn the_distributions_give_known_values() {
    // Two-sided normal p at 1.96 is 0.04999579; Student's t at 2.228 with 10 degrees of freedom
    // is 0.05000 (the tabled 97.5 % point); t = 1 with 1 degree of freedom (Cauchy) is exactly 0.5.
    assert!((normal_p(1.96) - 0.049_995_79).abs() < 1e-8);
    assert!((normal_z(0.049_995_79) - 1.96).abs() < 1e-6);
    assert!((t_two_sided(2.228_138_85, 10.0) - 0.05).abs() < 1e-7);
    assert!((t_two_sided(1.0, 1.0) - 0.5).abs() < 1e-12);
    assert!((t_two_sided(0.0, 7.0) - 1.0).abs() < 1e-12);
    // A sign test on 8 of 10: 2·(1 + 10 + 45)/1024.
    assert!((sign_test(8, 10) - 112.0 / 1024.0).abs() < 1e-15);
    assert!((sign_test(2, 10) - sign_test(8, 10)).abs() < 1e-15);
}

/// The rerun at the reference's 251 steps (`results/table2-half-cheetah-251/`, the same seeds
/// and settings): the rerun's table in docs/results.md has a row for every budget, each with both
/// cells' 251-step mean ± 1.96·s/√n and the mean reward of their 251st step (the 251-step total
/// less the 250-step total of the same seed; `tests/mujoco.rs` checks that the first 250 steps
/// are the 250-step run's to the bit). The text after it gives the range of the 251st step over
/// a trial's mean step and the ten cells' combined verdict at 251 steps beside the same cells at
/// 250.
#[test]
fn the_251_step_rerun_is_what_docs_results_says() {
    let rerun = rerun();
    let text = section("docs/results.md", "## Table II (MuJoCo)");
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/results.md")).unwrap();
    let rows: Vec<&str> = doc.lines().filter(|r| r.split('|').nth(2).map(str::trim) == Some("251")).collect();
    let printed: Vec<u64> = rows.iter().map(|r| r.split('|').nth(1).unwrap().trim().parse().unwrap()).collect();
    assert_eq!(printed, HALF_CHEETAH.map(|r| r.0), "the rerun's table lists every budget");

    let last = rerun.last_steps();
    let budgets = HALF_CHEETAH.len();
    for (i, (row, &(effective, (k, l), mppi, ce))) in rows.iter().zip(&HALF_CHEETAH).enumerate() {
        let columns: Vec<&str> = row.split('|').map(str::trim).collect();
        for (index, column, label, paper) in
            [(i, 3, format!("{effective}×1"), mppi), (i + budgets, 6, format!("{k}×{l}"), ce)]
        {
            let (cell, last) = (&rerun.long[index], &last[index]);
            let rest = check(skip(columns[column], &format!("{label}: ")), mean(&cell.totals), "the 251-step mean");
            let margin = 1.96 * sd(&cell.totals) / (TRIALS as f64).sqrt();
            check(skip(rest, " ± "), margin, &format!("the 251-step margin, {label}"));
            assert_eq!(columns[column + 1], format!("{} ± {}", paper.0, paper.1), "the paper's {label}");
            check(columns[column + 2], mean(last), &format!("the 251st step of {label}"));
            assert!(last.iter().all(|&r| r.is_finite() && r > 0.0), "{label}: every 251st step earns");
        }
    }
    let (lo, hi) = rerun.ratio_range();
    let rest = check(after(&text, "The 251st step earns "), lo, "the least ratio to the mean step");
    skip(
        check(skip(rest, "–"), hi, "the greatest ratio to the mean step"),
        " times its cell's mean reward per step (cell by cell)",
    );
    let (at_251, at_250) = (verdict(&rerun.long), verdict(&rerun.short));
    let rest = check(after(&text, "Over these "), rerun.long.len() as f64, "cells rerun");
    let rest = check(skip(rest, " cells at 251 steps our mean is the lower one in "), at_251.below as f64, "below");
    let rest = check(skip(rest, ", (ours − paper's)/paper's averages "), -at_251.shortfall_pct, "ours vs paper's (%)");
    let rest = check(skip(rest, " %, and Stouffer's Z = "), at_251.stouffer, "Z at 251 steps");
    let rest = check(skip(rest, " (p = "), at_251.p, "p at 251 steps");
    let rest = check(skip(rest, "); Student's t per cell instead gives Z = "), at_251.welch, "Welch's Z at 251 steps");
    let rest = check(skip(rest, ", p = "), at_251.welch_p, "Welch's p at 251 steps");
    let rest = check(skip(rest, ". The same cells at 250 steps: "), -at_250.shortfall_pct, "at 250 steps (%)");
    check(skip(rest, " %, Z = "), at_250.stouffer, "Z at 250 steps");
    let closed = at_250.shortfall_pct - at_251.shortfall_pct;
    let rest = check(after(&text, "The extra step closes "), closed, "points the 251st step closes");
    let rest = check(skip(rest, " of the "), at_250.shortfall_pct, "the shortfall at 250 steps");
    skip(
        skip(rest, " points of shortfall"),
        "; nothing found explains the rest, which both combinations still put beyond chance (p < 0.05).",
    );
    assert!(at_251.p < 0.05 && at_251.welch_p < 0.05, "the text says the rest is beyond chance by both combinations");
}

/// The ten cells at the reference's 251 steps and the same cells at 250, in the same order
/// (MPPI's five budgets, then CE's).
struct Rerun {
    long: Vec<Cell>,
    short: Vec<Cell>,
}

fn rerun() -> Rerun {
    Rerun {
        long: cells("table2-half-cheetah-251", &HALF_CHEETAH, 251),
        short: cells("table2-half-cheetah", &HALF_CHEETAH, 250),
    }
}

impl Rerun {
    /// Per cell, per seed: the 251st step's reward, the 251-step total less the same seed's
    /// 250-step total (the first 250 steps are the same to the bit, `tests/mujoco.rs`).
    fn last_steps(&self) -> Vec<Vec<f64>> {
        self.long
            .iter()
            .zip(&self.short)
            .map(|(a, b)| a.totals.iter().zip(&b.totals).map(|(x, y)| x - y).collect())
            .collect()
    }

    /// The least and greatest, over the cells, of the 251st step's mean reward over the cell's
    /// 250-step mean reward per step.
    fn ratio_range(&self) -> (f64, f64) {
        let ratios: Vec<f64> =
            self.last_steps().iter().zip(&self.short).map(|(last, b)| mean(last) / (mean(&b.totals) / 250.0)).collect();
        (ratios.iter().copied().fold(f64::INFINITY, f64::min), ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max))
    }
}
