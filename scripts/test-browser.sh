#!/usr/bin/env bash
# Browser tests of the page: builds the wasm module, makes sure Debian's chromium and the
# pinned playwright-core are installed, serves www/ on a free localhost port and runs
# `node --test tests/browser/`. Screenshots land in test-artifacts/; the default
# race's screenshot, when this run wrote one, is copied to docs/page.png (the README's picture).
# The static site of scripts/build-site.sh is built into a temporary folder for site.test.mjs.
#   scripts/test-browser.sh
# MPOPI_SKIP_CLI=1 skips building the native CLI (then the CLI digest cross-check is skipped).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

bash scripts/build-web.sh
SITE=$(mktemp -d)
trap 'rm -rf "$SITE"' EXIT
bash scripts/build-site.sh "$SITE/site"
export MPOPI_SITE="$SITE/site"

if [ "${MPOPI_SKIP_CLI:-0}" != "1" ]; then
  # For the check that the page's CLI command reproduces the page's digest natively.
  cargo build --release --bin mpopi
  export MPOPI_CLI="$PWD/target/release/mpopi"
fi

command -v chromium >/dev/null || (apt-get update && apt-get install -y chromium)

# playwright-core is pinned in package.json / package-lock.json (.npmrc keeps registry hosts
# out of the lockfile).
if [ -f package-lock.json ]; then npm ci --no-audit --no-fund; else npm install --no-audit --no-fund; fi

PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')
python3 -m http.server "$PORT" --bind 127.0.0.1 -d www >/dev/null 2>&1 &
SERVER=$!
trap 'kill "$SERVER" 2>/dev/null || true; rm -rf "$SITE"' EXIT
for _ in $(seq 50); do
  if python3 -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:$PORT/')" 2>/dev/null; then break; fi
  sleep 0.1
done
echo "test-browser: serving www/ at http://127.0.0.1:$PORT"

mkdir -p test-artifacts
touch "$SITE/started"
status=0
MPOPI_BASE_URL="http://127.0.0.1:$PORT" CHROMIUM="$(command -v chromium)" node --test tests/browser/ || status=$?
kill "$SERVER" 2>/dev/null || true
wait "$SERVER" 2>/dev/null || true
if [ test-artifacts/default-view.png -nt "$SITE/started" ]; then
  cp test-artifacts/default-view.png docs/page.png
  echo "test-browser: docs/page.png refreshed from test-artifacts/default-view.png"
fi
rm -rf "$SITE"
trap - EXIT
echo "test-browser: screenshots in test-artifacts/"
exit "$status"
