#!/usr/bin/env bash
# Builds the page's wasm module into www/pkg (release, no wasm-opt) and copies MuJoCo's wasm
# build into www/vendor. Idempotent.
#   scripts/build-web.sh
# Needs: rustup (adds wasm32-unknown-unknown), cargo; installs wasm-bindgen-cli at the exact
# version of the wasm-bindgen crate in Cargo.lock when `wasm-bindgen --version` differs.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  echo "build-web: adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

# The CLI must match the wasm-bindgen crate exactly.
V=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [ -z "$V" ]; then
  echo "build-web: wasm-bindgen not found in Cargo.lock; resolving it" >&2
  cargo generate-lockfile
  V=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
fi
if [ "$(wasm-bindgen --version 2>/dev/null || true)" != "wasm-bindgen $V" ]; then
  echo "build-web: installing wasm-bindgen-cli $V (takes a few minutes)"
  # No --locked: a pinned dependency of the CLI is missing from the registry mirror.
  cargo install wasm-bindgen-cli --version "$V"
fi

cargo build --release --lib --target wasm32-unknown-unknown
# Do not run wasm-opt: Debian's binaryen corrupts wasm-bindgen 0.2.130 output. The declarations
# (mpopi.d.ts) are what scripts/check.sh type-checks the page's JS against.
wasm-bindgen --target web --out-dir www/pkg target/wasm32-unknown-unknown/release/mpopi.wasm
# MuJoCo's official wasm build (npm mujoco-js, pinned in package.json / package-lock.json) for the
# MuJoCo scenarios; the worker imports it only when one is chosen.
if [ ! -f node_modules/mujoco-js/dist/mujoco_wasm.js ]; then npm ci --no-audit --no-fund; fi
mkdir -p www/vendor
cp node_modules/mujoco-js/dist/mujoco_wasm.js www/vendor/mujoco_wasm.js
echo "build-web: www/pkg ready ($(du -k www/pkg/mpopi_bg.wasm | cut -f1) KiB wasm, wasm-bindgen $V)"
