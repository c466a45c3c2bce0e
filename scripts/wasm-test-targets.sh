#!/usr/bin/env bash
# Prints `--test NAME` for every integration test that runs in wasm (a tests/*.rs file using
# wasm_bindgen_test), for cargo's wasm32 test and clippy runs: the other targets compile to
# wasm binaries with no test to run (the lib's and the CLI's unit tests are plain #[test],
# native only), so building them for wasm32 only costs time.
#   cargo test --target wasm32-unknown-unknown $(bash scripts/wasm-test-targets.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
for f in $(grep -l wasm_bindgen_test tests/*.rs); do
  printf -- '--test %s ' "$(basename "$f" .rs)"
done
echo
