#!/usr/bin/env bash
# The whole test suite: formatting, lints, then every test of the workspace
# (unit, integration, CLI, browser and doc tests), built once in the dev
# profile. The browser tests need Chromium: Debian's `chromium` is installed
# here when it is missing (as root, or through sudo), unless LINKLOAD_CHROMIUM
# names a Chromium binary already.
# Usage: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

if [ -z "${LINKLOAD_CHROMIUM:-}" ] && ! command -v chromium >/dev/null 2>&1; then
  echo "scripts/test.sh: installing Debian's chromium for the browser tests" >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium >/dev/null
fi

cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked
