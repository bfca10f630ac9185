#!/usr/bin/env bash
# Link-time proof that World::step (and restore, once wired in) cannot panic:
# builds panic-never/ for thumbv7em-none-eabihf in release with LTO; its panic
# handler references an undefined symbol, so the link fails if any panic path
# survives optimisation. Exit status 0 = proved panic-free.
#   scripts/panic-never.sh            the proof (fails while a panic path remains)
#   scripts/panic-never.sh --locate   links anyway and lists the remaining
#                                     panic call sites by source line
set -euo pipefail
cd "$(dirname "$0")/../panic-never"
# The log goes into target/, which a fresh checkout does not have yet.
mkdir -p target
rustup target add thumbv7em-none-eabihf >/dev/null 2>&1 || true
if [ "${1:-}" = "--locate" ]; then
  cargo build --release --features locate
  bin=target/thumbv7em-none-eabihf/release/smolpbd-panic-never
  objdump=$(command -v llvm-objdump || echo "$(rustc --print sysroot)/lib/rustlib/x86_64-unknown-linux-gnu/bin/llvm-objdump")
  "$objdump" -d -C -l --no-show-raw-insn "$bin" > target/panic-never.asm
  a2l=$(command -v addr2line || command -v llvm-addr2line)
  python3 locate.py target/panic-never.asm "$(cd .. && pwd)/" "$bin" "$a2l"
  exit 0
fi
if cargo build --release 2>target/panic-never.log; then
  echo "panic-never: OK, no panic path in the linked step/restore"
else
  grep -m3 'undefined symbol\|referenced by' target/panic-never.log || tail -20 target/panic-never.log
  echo "panic-never: FAILED, a panic path remains (run with --locate to list them)"
  exit 1
fi
