//! What `mpopi run` prints: a JSON summary line, or an aligned table of trials and statistics.

use mpopi::disturb::Schedule;
use mpopi::experiment::{Summary, TrialResult};
use mpopi::PlannerSettings;

/// The summary line of `mpopi run --json`: success rate and every metric's statistics.
pub fn summary_json(s: &Summary, settings: &PlannerSettings, schedule: &Schedule) -> String {
    let mut o = serde_json::json!({
        "type": "summary", "planner": settings.method.name(), "trials": s.trials,
        "success_rate": s.success_rate, "samples": settings.samples,
        "ais_iterations": settings.ais_iterations, "effective_samples": settings.effective_samples(),
    });
    if !schedule.is_empty() {
        o["disturb"] = serde_json::json!(schedule.to_string());
    }
    for (name, st) in &s.metrics {
        o[name.as_str()] = serde_json::to_value(st).expect("stats serialise");
    }
    o.to_string()
}

/// The human-readable table: one row per trial, then mean, std, ci95, median and its interval.
pub fn print_table(results: &[TrialResult], s: &Summary, settings: &PlannerSettings) {
    println!(
        "{}  K = {}  L = {}  (effective {})  T = {}  λ = {}",
        settings.method.label(),
        settings.samples,
        settings.ais_iterations,
        settings.effective_samples(),
        settings.horizon,
        settings.lambda
    );
    let metric_names: Vec<&str> =
        results.first().map(|r| r.metrics.iter().map(|m| m.name).collect()).unwrap_or_default();
    let mut header = vec![
        "trial".to_string(),
        "seed".into(),
        "total_reward".into(),
        "steps".into(),
        "reward/step".into(),
        "success".into(),
    ];
    header.extend(metric_names.iter().map(|s| s.to_string()));
    let mut rows: Vec<Vec<String>> = results
        .iter()
        .map(|r| {
            let mut row = vec![
                r.trial.to_string(),
                r.seed.to_string(),
                format!("{:.2}", r.total_reward),
                r.steps.to_string(),
                format!("{:.3}", r.reward_per_step),
                if r.success { "yes".into() } else { "no".into() },
            ];
            row.extend(r.metrics.iter().map(|m| m.value.map_or("-".to_string(), fmt_num)));
            row
        })
        .collect();
    let all = ["total_reward", "steps", "reward_per_step"].into_iter().chain(metric_names.iter().copied());
    let cols: Vec<&str> = all.collect();
    type Pick = fn(&mpopi::experiment::Stats) -> String;
    let lines: [(&str, Pick); 5] = [
        ("mean", |s| fmt_num(s.mean)),
        ("std", |s| fmt_num(s.std)),
        ("ci95", |s| format!("±{}", fmt_num(1.96 * s.std / (s.n as f64).sqrt()))),
        ("median", |s| fmt_num(s.median)),
        ("med95", |s| format!("{}..{}", fmt_num(s.median_ci95_low), fmt_num(s.median_ci95_high))),
    ];
    for (label, pick) in lines {
        let mut row = vec![label.to_string(), String::new()];
        for (i, c) in cols.iter().enumerate() {
            if i == 3 {
                row.push(if label == "mean" { format!("{:.0}%", 100.0 * s.success_rate) } else { String::new() });
            }
            row.push(s.get(c).map_or("-".to_string(), pick));
        }
        rows.push(row);
    }
    let widths: Vec<usize> = (0..header.len())
        .map(|c| rows.iter().map(|r| r.get(c).map_or(0, |x| x.chars().count())).max().unwrap_or(0).max(header[c].len()))
        .collect();
    let line = |r: &[String]| r.iter().zip(&widths).map(|(x, w)| format!("{x:>w$}")).collect::<Vec<_>>().join("  ");
    println!("{}", line(&header));
    for (i, r) in rows.iter().enumerate() {
        if i == results.len() {
            println!("{}", "-".repeat(widths.iter().sum::<usize>() + 2 * (widths.len() - 1)));
        }
        println!("{}", line(r));
    }
}

/// A number with as many decimals as its size calls for.
fn fmt_num(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e9 {
        format!("{x:.0}")
    } else if x.abs() >= 100.0 {
        format!("{x:.1}")
    } else {
        format!("{x:.3}")
    }
}
