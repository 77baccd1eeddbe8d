#!/usr/bin/env bash
# The whole test suite: formatting, lints, then every test of the workspace
# (unit, integration, CLI and doc tests), built once in the dev profile.
# Usage: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked
