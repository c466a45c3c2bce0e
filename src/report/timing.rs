//! `timing.md`: wall-clock seconds per cell and what was read (the one output that may differ
//! between runs over the same trials).

use super::cells::{planner_label, Group};
use super::text::{count, escape, fixed};

/// The whole `timing.md`: `files` are the names read; `lines`, `duplicates` and `skipped` count
/// trial lines read, repeated trials dropped and unusable lines.
pub(crate) fn timing(groups: &[Group], files: &[String], lines: usize, duplicates: usize, skipped: usize) -> String {
    let mut out = format!(
        "# Sweep timing\n\nRead {} from {} ({}); {} dropped, {} skipped. Seconds are each trial's \
         wall_seconds (trials without it are not counted).\n",
        count(lines, "trial line"),
        count(files.len(), "file"),
        files.join(", "),
        count(duplicates, "repeated trial"),
        count(skipped, "unusable line")
    );
    let mut all = 0.0;
    for group in groups {
        out += &format!(
            "\n## {}\n\n| planner | K×L | cell | trials timed | total (s) | mean per trial (s) |\n|---|---|---|---:|---:|---:|\n",
            group.title()
        );
        for cell in &group.cells {
            let seconds: Vec<f64> = cell.trials.iter().filter_map(|t| t.number("wall_seconds")).collect();
            let total: f64 = seconds.iter().sum();
            all += total;
            let mean = if seconds.is_empty() { "—".into() } else { fixed(total / seconds.len() as f64, 3) };
            out += &format!(
                "| {} | {} | {} | {} | {} | {mean} |\n",
                planner_label(&cell.planner),
                cell.split(),
                escape(&cell.name),
                seconds.len(),
                fixed(total, 1)
            );
        }
    }
    out + &format!("\nTotal: {} s ({} h) of trial wall time.\n", fixed(all, 1), fixed(all / 3600.0, 2))
}
