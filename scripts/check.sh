#!/usr/bin/env bash
# The style checks scripts/test.sh runs before any test (so CI's .ci/run fails on them first):
# rustfmt (rustfmt.toml), rustdoc's link check on the library, and clippy with every warning an
# error, on all targets (lib, bin, tests) of the default build and the `mujoco` feature build
# (scripts/mujoco.sh fetches MuJoCo into .mujoco/ first), and on the wasm32 build the page uses
# (the lib and the tests that run in wasm, scripts/wasm-test-targets.sh); then the page's JS
# type check: tsc (npm typescript, pinned in package.json) over every www/*.js (// @ts-check,
# JSDoc types), against the declarations wasm-bindgen writes for the wasm module
# (scripts/build-web.sh).
#   scripts/check.sh
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== [check.sh ${SECONDS} s] cargo fmt --check"
cargo fmt --check

echo "== [check.sh ${SECONDS} s] cargo clippy --all-targets -- -D warnings"
cargo clippy --all-targets -- -D warnings

echo "== [check.sh ${SECONDS} s] cargo doc --no-deps --lib (every intra-doc link resolves: a renamed item fails here)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --lib

echo "== [check.sh ${SECONDS} s] cargo clippy --all-targets --features mujoco -- -D warnings"
bash scripts/mujoco.sh
cargo clippy --all-targets --features mujoco -- -D warnings

echo "== [check.sh ${SECONDS} s] cargo clippy --target wasm32-unknown-unknown --lib and the tests that run in wasm -- -D warnings"
if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi
# shellcheck disable=SC2046  # one word per flag
cargo clippy --target wasm32-unknown-unknown --lib $(bash scripts/wasm-test-targets.sh) -- -D warnings

echo "== [check.sh ${SECONDS} s] tsc --noEmit -p tsconfig.json (the page's JS against the wasm module's declarations)"
bash scripts/build-web.sh
if [ ! -x node_modules/.bin/tsc ]; then npm ci --no-audit --no-fund; fi
npx tsc --noEmit -p tsconfig.json
