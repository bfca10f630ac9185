#!/usr/bin/env bash
# Rollback netcode with GGRS 0.13 (netcode/, its own workspace; netcode/README.md):
# - format check of netcode/ (and clippy -D warnings with --lint);
# - release build; the unit tests and the SyncTestSession tests (check distance 7 over 300
#   frames passes and ends at the straight run's checksum; one ulp of gravity on re-simulated
#   frames is reported as GgrsError::MismatchedChecksum);
# - `duel`: three pairs of `peer` processes over 127.0.0.1, at once, through GGRS's UDP socket
#   behind 30-60 ms one-way latency and 5 % loss, desync detection every 10 frames: a clean pair
#   to the confirmed frame 1000 (both checksums equal, equal to an offline run of the same inputs,
#   no DesyncDetected), and two pairs where player 1 steps with one ulp more gravity, on every step
#   or on re-simulated steps only (both peers must report DesyncDetected). 60 s timeout a pair.
# Prints the figures (frames, rollbacks, re-simulated frames, packets sent and dropped, ping,
# final checksums) and the wall and CPU time of the whole script. Exit status 0 = all passed.
#   scripts/netcode.sh [--lint]
# (`cargo test` in netcode/ also runs the two-process runs as tests/p2p.rs.)
set -euo pipefail
cd "$(dirname "$0")/../netcode"
start=$(date +%s.%N)
export CARGO_TERM_COLOR=never
cargo fmt -- --check
if [ "${1:-}" = "--lint" ]; then
  cargo clippy --all-targets -- -D warnings
fi
cargo build --release --bins --tests -q
cargo test --release -q --lib --test units --test synctest -- --nocapture 2>&1 | grep -Ev '^(running .*|)$|0 passed'
"${CARGO_TARGET_DIR:-target}/release/duel" --frames 1000 --timeout 60
end=$(date +%s.%N)
# CPU time of everything this script ran (user and system, children included: bash's `times`).
cpu=$(mktemp)
times >"$cpu" # (in this shell: a subshell's `times` would not count this shell's children)
awk -v wall="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" '
  function sec(t, p) { split(t, p, /[ms]/); return p[1] * 60 + p[2] }
  NR == 2 { u = sec($1); s = sec($2); printf "netcode: wall %.1f s, CPU %.1f s (user %.1f + system %.1f)\n", wall, u + s, u, s }' "$cpu"
rm -f "$cpu"
