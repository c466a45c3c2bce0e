//! What README.md and docs/results.md say of CartPole is what `results/cart-pole/` holds: the
//! table of balanced episodes per cell and the counts the sentences quote are computed here
//! from the committed trial lines.
#![cfg(not(target_arch = "wasm32"))]

use serde_json::Value;
use std::collections::BTreeMap;

fn root(path: &str) -> String {
    std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap()
}

/// Balanced episodes and trials by cell id.
fn counts() -> BTreeMap<String, (usize, usize)> {
    let mut out: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for line in root("results/cart-pole/trials.jsonl").lines() {
        let v: Value = serde_json::from_str(line).unwrap();
        let e = out.entry(v["cell"].as_str().unwrap().to_string()).or_default();
        e.0 += usize::from(v["success"].as_bool().unwrap());
        e.1 += 1;
    }
    out
}

#[test]
fn the_docs_table_is_the_committed_counts() {
    let c = counts();
    let label = [
        ("mppi-100x1", "MPPI 100×1"),
        ("mu-20x5", "μ-AIS 20×5"),
        ("mu-sigma-20x5", "μΣ-AIS 20×5"),
        ("pmc-20x5", "PMC 20×5"),
        ("ce-20x5", "CE 20×5"),
        ("cma-20x5", "CMA-ES 20×5"),
    ];
    let mut table = String::from("| cell | unpushed | taps of 1.0 rad/s | taps of 1.5 rad/s |\n|---|---:|---:|---:|\n");
    for (id, name) in label {
        let cell = |tag: &str| {
            let (k, n) = c[&format!("cp-{id}{tag}")];
            assert_eq!(n, 100, "{id}{tag}");
            format!("{k}/{n}")
        };
        table += &format!("| {name} | {} | {} | {} |\n", cell(""), cell("-taps10"), cell("-taps15"));
    }
    let docs = root("docs/results.md");
    let start = docs.find("<!-- cart-pole:begin -->\n").unwrap() + "<!-- cart-pole:begin -->\n".len();
    let end = docs.find("<!-- cart-pole:end -->").unwrap();
    assert_eq!(&docs[start..end], table, "docs/results.md's CartPole table");
}

#[test]
fn the_sentences_quote_the_committed_counts() {
    let c = counts();
    let unpushed: Vec<usize> = c.iter().filter(|(id, _)| !id.contains("taps")).map(|(_, k)| k.0).collect();
    let (lo, hi) = (unpushed.iter().min().unwrap(), unpushed.iter().max().unwrap());
    let pmc = c["cp-pmc-20x5"].0;
    assert_eq!(*lo, pmc, "PMC is the lowest unpushed cell");
    let range = format!("balances {lo}–{hi} of 100 (PMC {pmc})");
    assert!(root("README.md").contains(&range), "README: {range}");
    assert!(root("docs/results.md").contains(&format!("every method balances {lo}–{hi} of 100")));
    let (mppi, ce, cma) = (c["cp-mppi-100x1-taps10"].0, c["cp-ce-20x5-taps10"].0, c["cp-cma-20x5-taps10"].0);
    let readme = format!("MPPI 100 balances {mppi}/100 and CE 20×5 {ce}/100");
    assert!(root("README.md").replace('\n', " ").contains(&readme), "README: {readme}");
    let docs = root("docs/results.md").replace("\n  ", " ");
    assert!(
        docs.contains(&format!("{mppi}/100 (Wilson"))
            && docs.contains(&format!("CMA-ES's {cma}/100"))
            && docs.contains(&format!("CE's {ce}/100"))
    );
}
