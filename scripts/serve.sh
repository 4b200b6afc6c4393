#!/usr/bin/env bash
# Installs what is missing, builds the release wasm package and serves the repo
# root; open the printed URL. Usage: scripts/serve.sh [port]   (default 8080)
set -euo pipefail
cd "$(dirname "$0")/.."
PORT=${1:-${PORT:-8080}}

bash scripts/setup.sh
bash scripts/build-wasm.sh

echo "[serve] wheelrail at http://127.0.0.1:$PORT/www/  (Ctrl-C to stop)"
exec python3 -m http.server --bind 127.0.0.1 --directory . "$PORT"
