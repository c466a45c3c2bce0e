//! `mpopi report DIR`: tables, a CSV and plots from the trial lines of a sweep (native only).
//!
//! Input: every `*.jsonl` file directly in DIR, one finished trial per line (the sweep contract:
//! `type`, `sweep`, `cell`, `env`, `cars`, `max_steps`, `settings`, `disturb`, optional
//! `distance`, `planner`, `samples`, `ais_iterations`, `effective_samples`, `seed`, `success`,
//! `digest`, metrics).
//! A trial is its cell's [`CellKey`](crate::sweep::CellKey) (env, cars, max_steps, settings,
//! disturb, distance) and its seed, the key `mpopi sweep` resumes by (the cell's name is a
//! label), and is kept once.
//! Output: `report.md`, `cells.csv`, SVG plots and `timing.md`; all but `timing.md` are
//! byte-identical however the trials are split into files and ordered.

mod cells;
mod csv;
mod lambda;
mod load;
mod markdown;
mod plot;
mod stats;
mod table1;
mod table2;
mod text;
mod timing;

pub use stats::wilson;

use std::fs;
use std::path::Path;

/// What [`write_report`] read and wrote.
#[derive(Clone, Debug)]
pub struct ReportSummary {
    /// Distinct trials reported (repeats removed).
    pub trials: usize,
    /// Trial lines read, repeats included.
    pub lines: usize,
    /// Trial lines that repeated a trial already read (dropped).
    pub duplicates: usize,
    /// Repeats whose digest differed (each also a warning).
    pub digest_conflicts: usize,
    /// Lines skipped: not JSON (e.g. truncated) or lacking a contract field.
    pub skipped_lines: usize,
    /// Cells reported.
    pub cells: usize,
    /// Groups (env, cars, max_steps, sweep), one table each.
    pub groups: usize,
    /// Names of the `*.jsonl` files read, sorted.
    pub files_read: Vec<String>,
    /// Names of the files written into the output folder, sorted.
    pub files_written: Vec<String>,
    /// Every warning, each already printed to stderr when it arose.
    pub warnings: Vec<String>,
}

/// Prints a warning to stderr and keeps it for the summary.
fn warn(warnings: &mut Vec<String>, message: String) {
    eprintln!("warning: {message}");
    warnings.push(message);
}

/// Reads the trials in `input` and writes the report files into `out` (created if missing).
/// Errors: unreadable folders, unwritable files, or no trial at all.
pub fn write_report(input: &Path, out: &Path) -> Result<ReportSummary, String> {
    let mut loaded = load::load(input)?;
    if loaded.trials.is_empty() {
        return Err(format!("{}: no trial lines in {} *.jsonl files", input.display(), loaded.files.len()));
    }
    let trials = loaded.trials.len();
    let groups = cells::groups(std::mem::take(&mut loaded.trials), &mut loaded.warnings);
    let plots = plot::plots(&groups)?;
    let plot_names: Vec<Vec<String>> = plots.iter().map(|p| p.iter().map(|p| p.file.clone()).collect()).collect();
    let mut files: Vec<(String, String)> = vec![
        ("report.md".into(), markdown::report(&groups, &plot_names)),
        ("cells.csv".into(), csv::cells(&groups)),
        ("timing.md".into(), timing::timing(&groups, &loaded.files, loaded.lines, loaded.duplicates, loaded.skipped)),
    ];
    files.extend(plots.into_iter().flatten().map(|p| (p.file, p.svg)));
    fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    for (name, text) in &files {
        let path = out.join(name);
        fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let mut files_written: Vec<String> = files.into_iter().map(|(name, _)| name).collect();
    files_written.sort();
    Ok(ReportSummary {
        trials,
        lines: loaded.lines,
        duplicates: loaded.duplicates,
        digest_conflicts: loaded.digest_conflicts,
        skipped_lines: loaded.skipped,
        cells: groups.iter().map(|g| g.cells.len()).sum(),
        groups: groups.len(),
        files_read: loaded.files,
        files_written,
        warnings: loaded.warnings,
    })
}
