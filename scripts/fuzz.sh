#!/usr/bin/env bash
# Runs cargo-fuzz targets for a bounded time on nightly (default 60 s each;
# `scripts/fuzz.sh 300` for five minutes; `scripts/fuzz.sh 45 world_ops scalar`
# for some targets only, default every target; FUZZ_SEED below), starting from the checked-in
# corpus. New corpus entries go to a scratch directory, so the checked-in
# corpus only changes by hand (`cargo +nightly fuzz cmin`, keep it small).
# A crash leaves its input in fuzz/artifacts/<target>/ and fails the script;
# minimise it (`cargo +nightly fuzz tmin <target> <file>`), fix it, and add
# it to fuzz/regressions/<target>/ with a named test in tests/fuzz_replay.rs.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
secs="${1:-60}"
bash ../scripts/fuzz-tools.sh
shift || true
if [ "$#" -gt 0 ]; then targets="$*"; else targets=$(cargo +nightly fuzz list); fi
# FUZZ_JOBS=N runs up to N targets at once (each is one single-threaded process;
# default 1). The targets are built first, so the runs do not wait on cargo.
jobs="${FUZZ_JOBS:-1}"
# FUZZ_PREBUILT=1: the caller has built them (`cargo +nightly fuzz build`, every target at once).
if [ "${FUZZ_PREBUILT:-0}" != 1 ]; then
  for t in $targets; do cargo +nightly fuzz build "$t" >/dev/null 2>&1 || cargo +nightly fuzz build "$t"; done
fi
# FUZZ_SEED=N: libFuzzer's random seed (default: a fresh one per run), and no comparison-guided
# mutations (-use_cmp=0: the operands it records include addresses, which differ from run to
# run). Then a run replays the same corpus and tries the same inputs in the same order on any
# machine (a slower machine stops earlier in the same sequence): a CI run that passed here for
# as long passes there, and a crash it reports reproduces with the same command. The long
# campaigns leave it unset.
seed_arg=()
if [ -n "${FUZZ_SEED:-}" ]; then seed_arg=(-seed="$FUZZ_SEED" -use_cmp=0); fi
logs=$(mktemp -d)
fuzz_one() { # target -> $logs/$t.log, $logs/$t.out
  local t="$1" scratch
  scratch=$(mktemp -d)
  # -timeout: one input taking over 10 s is a finding (restore_bytes must be
  # linear in the buffer, world_ops bounded by MAX_STEPS).
  cargo +nightly fuzz run "$t" "$scratch" "corpus/$t" -- -max_total_time="$secs" -timeout=10 -print_final_stats=1 "${seed_arg[@]}" \
    >"$logs/$t.log" 2>&1 || true
  rm -rf "$scratch"
}
running=0
for t in $targets; do
  echo "=== fuzz $t for ${secs}s"
  if ((jobs > 1)); then
    while ((running >= jobs)); do wait -n || true; running=$((running - 1)); done
    fuzz_one "$t" & running=$((running + 1))
  else
    fuzz_one "$t"
  fi
done
wait
total=0
crashed=0
for t in $targets; do
  grep -E '^(Done|stat::number_of_executed_units|==|thread)' "$logs/$t.log" || true
  if grep -q 'panicked\|ERROR: libFuzzer' "$logs/$t.log"; then
    echo "fuzz target $t crashed: see fuzz/artifacts/$t/"; tail -40 "$logs/$t.log"; crashed=1
  fi
  n=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$logs/$t.log" | grep -o '[0-9]*$' || echo 0)
  echo "fuzz $t: $n executions"
  total=$((total + n))
done
rm -rf "$logs"
echo "fuzz: $total executions in total"
exit "$crashed"
