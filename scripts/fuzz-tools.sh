#!/usr/bin/env bash
# Installs what scripts/fuzz.sh needs when it is missing: a nightly toolchain (minimal profile)
# and cargo-fuzz (built from crates.io, ~1.5 min on two cores). CI starts it early, in the
# background, so the build overlaps the steps that leave a core idle.
set -euo pipefail
rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
