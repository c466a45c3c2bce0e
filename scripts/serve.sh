#!/usr/bin/env bash
# Builds the wasm module and serves the static page: scripts/serve.sh  (PORT=8000 by default)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build-web.sh
PORT="${PORT:-8000}"
echo "mpopi page: http://localhost:${PORT}/"
exec python3 -m http.server "$PORT" --bind 127.0.0.1 -d www
