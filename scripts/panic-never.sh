#!/usr/bin/env bash
# Link-time proof that World::step, World::restore, World::snapshot,
# World::load_state, World::save_state, Input::decode, World::apply and World::apply_encoded
# (decode + apply) cannot panic: builds panic-never/
# for thumbv7em-none-eabihf in release with LTO at opt-level 3, "s" and "z"
# (each in its own target dir, panic-never/target/opt-*);
# its panic handler references an undefined symbol, so the link fails if any
# panic path survives optimisation. Exit status 0 = proved at every level.
#   scripts/panic-never.sh                  the proof at opt-level 3, s and z
#   scripts/panic-never.sh --locate [LEVEL] links anyway (LEVEL 3, s or z;
#                                           default 3) and lists the remaining
#                                           panic call sites by source line
set -euo pipefail
cd "$(dirname "$0")/../panic-never"
# The logs go into target/, which a fresh checkout does not have yet.
mkdir -p target
rustup target add thumbv7em-none-eabihf >/dev/null 2>&1 || true
levels="3 s z"
check_level() {
  case "$1" in
    3 | s | z) ;;
    *)
      echo "panic-never: unknown opt-level '$1' (expected one of: $levels)" >&2
      exit 2
      ;;
  esac
}
if [ "${1:-}" = "--locate" ]; then
  level=${2:-3}
  check_level "$level"
  dir=target/opt-$level
  CARGO_PROFILE_RELEASE_OPT_LEVEL=$level cargo build --release --features locate --target-dir "$dir"
  bin=$dir/thumbv7em-none-eabihf/release/smolpbd-panic-never
  objdump=$(command -v llvm-objdump || echo "$(rustc --print sysroot)/lib/rustlib/x86_64-unknown-linux-gnu/bin/llvm-objdump")
  "$objdump" -d -C -l --no-show-raw-insn "$bin" > "$dir/panic-never.asm"
  a2l=$(command -v addr2line || command -v llvm-addr2line)
  echo "panic-never: opt-level $level"
  python3 locate.py "$dir/panic-never.asm" "$(cd .. && pwd)/" "$bin" "$a2l"
  exit 0
fi
[ $# -eq 0 ] || { echo "usage: $0 [--locate [3|s|z]]" >&2; exit 2; }
# The three levels build at once (each in its own target dir; each ends in a single-threaded LTO
# link, so on two cores they overlap well).
for level in $levels; do
  CARGO_PROFILE_RELEASE_OPT_LEVEL=$level cargo build --release --target-dir "target/opt-$level" \
    2>"target/panic-never-opt-$level.log" &
  echo $! >"target/panic-never-opt-$level.pid"
done
failed=0
for level in $levels; do
  log=target/panic-never-opt-$level.log
  if wait "$(cat "target/panic-never-opt-$level.pid")"; then
    echo "panic-never: opt-level $level OK, no panic path in the linked step/restore/snapshot/load_state/save_state/Input::decode/apply/apply_encoded"
  else
    grep -m3 'undefined symbol\|referenced by' "$log" || tail -20 "$log"
    echo "panic-never: opt-level $level FAILED, a panic path remains (run with --locate $level to list them)"
    failed=1
  fi
done
exit "$failed"
