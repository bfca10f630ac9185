#!/usr/bin/env bash
# Runs cargo-fuzz targets for a bounded time on nightly (default 60 s each;
# `scripts/fuzz.sh 300` for five minutes; `scripts/fuzz.sh 45 world_ops scalar`
# for some targets only, default every target), starting from the checked-in
# corpus. New corpus entries go to a scratch directory, so the checked-in
# corpus only changes by hand (`cargo +nightly fuzz cmin`, keep it small).
# A crash leaves its input in fuzz/artifacts/<target>/ and fails the script;
# minimise it (`cargo +nightly fuzz tmin <target> <file>`), fix it, and add
# it to fuzz/regressions/<target>/ with a named test in tests/fuzz_replay.rs.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
secs="${1:-60}"
rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
shift || true
if [ "$#" -gt 0 ]; then targets="$*"; else targets=$(cargo +nightly fuzz list); fi
total=0
for t in $targets; do
  scratch=$(mktemp -d)
  echo "=== fuzz $t for ${secs}s"
  # -timeout: one input taking over 10 s is a finding (restore_bytes must be
  # linear in the buffer, world_ops bounded by MAX_STEPS).
  cargo +nightly fuzz run "$t" "$scratch" "corpus/$t" -- -max_total_time="$secs" -timeout=10 -print_final_stats=1 \
    2>&1 | tee "$scratch.log" | grep -E '^(Done|stat::number_of_executed_units|==|thread)' || true
  if grep -q 'panicked\|ERROR: libFuzzer' "$scratch.log"; then
    echo "fuzz target $t crashed: see fuzz/artifacts/$t/"; exit 1
  fi
  n=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$scratch.log" | grep -o '[0-9]*$' || echo 0)
  echo "fuzz $t: $n executions"
  total=$((total + n))
  rm -rf "$scratch" "$scratch.log"
done
echo "fuzz: $total executions in total"
