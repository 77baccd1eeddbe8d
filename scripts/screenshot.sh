#!/usr/bin/env bash
# Regenerates the README's screenshot of the report (docs/images/report.png):
# runs the paper's example, then has headless Chromium photograph report.html
# at step 9 (t = 0.25 s). Needs Chromium (Debian's `chromium`, or
# LINKLOAD_CHROMIUM). Usage: bash scripts/screenshot.sh
set -euo pipefail
cd "$(dirname "$0")/.."

chromium="${LINKLOAD_CHROMIUM:-$(command -v chromium || true)}"
if [ -z "$chromium" ]; then
  echo "scripts/screenshot.sh: Chromium is needed (apt-get install chromium)" >&2
  exit 1
fi
cargo run --release --quiet -- run examples/rrrrt.toml -o out/rrrrt > /dev/null
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
mkdir -p docs/images
"$chromium" --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader \
  --disable-gpu --disable-background-networking --disable-component-update --disable-sync \
  --no-first-run --hide-scrollbars --user-data-dir="$profile" --window-size=1400,900 \
  --virtual-time-budget=30000 --screenshot="$PWD/docs/images/report.png" \
  "file://$PWD/out/rrrrt/report.html#step=9" 2> /dev/null
echo "wrote docs/images/report.png"
