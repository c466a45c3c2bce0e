//! Number and text formatting shared by the report's tables, CSV and plots.

use super::stats::Rate;

/// `x` with `decimals` decimals, never "-0.00".
pub(crate) fn fixed(x: f64, decimals: usize) -> String {
    let text = format!("{x:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

/// "1 cell", "2 cells".
pub(crate) fn count(n: usize, noun: &str) -> String {
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

/// "k/n (rate [low, high])" with the Wilson 95 % interval.
pub(crate) fn rate(r: Rate) -> String {
    let (low, high) = r.interval();
    format!("{}/{} ({} [{}, {}])", r.k, r.n, fixed(r.value(), 2), fixed(low, 2), fixed(high, 2))
}

/// Text safe inside a Markdown table cell.
pub(crate) fn escape(text: &str) -> String {
    text.replace('|', "\\|")
}
