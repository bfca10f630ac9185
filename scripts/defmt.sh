#!/usr/bin/env bash
# smolpbd's `defmt` feature on a Cortex-M4F: builds firmware/defmt (the chain scene in f32, its
# configuration, step statistics, a handle, a position and an error logged with defmt over
# semihosting), runs it under the project's qemu-system-arm (mps2-an386; scripts/install-tools.sh),
# decodes the log with defmt-print (installed here when missing) and checks the decoded lines: a
# derived `StepStats` and the result line, whose hash must equal the chain's golden.
#   scripts/defmt.sh            build, run, decode, check; prints the decoded log and the size
#   scripts/defmt.sh --install  only install defmt-print (CI starts it early, in the background)
set -euo pipefail
cd "$(dirname "$0")/../firmware/defmt"
DEFMT_PRINT_VERSION=1.2.0
if ! defmt-print --version 2>/dev/null | grep -q "$DEFMT_PRINT_VERSION"; then
  # A host tool whose speed does not matter: built at opt-level 1 (about half the CPU time of
  # the release build it would otherwise get).
  CARGO_PROFILE_RELEASE_OPT_LEVEL=1 CARGO_PROFILE_RELEASE_LTO=false \
    cargo install defmt-print --locked --version "$DEFMT_PRINT_VERSION" >/dev/null 2>&1 ||
    cargo install defmt-print --locked --version "$DEFMT_PRINT_VERSION"
fi
[ "${1:-}" = "--install" ] && exit 0
rustup target add thumbv7em-none-eabihf >/dev/null 2>&1 || true
cargo build --release -q
elf=target/thumbv7em-none-eabihf/release/smolpbd-fw-defmt
rc=0
timeout 120 ../../scripts/qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
  -semihosting-config enable=on,target=native -kernel "$elf" >target/defmt.bin </dev/null || rc=$?
defmt-print -e "$elf" --log-format '{L} {s}' <target/defmt.bin >target/defmt.log 2>&1 || true
cat target/defmt.log
size=$(llvm-size "$elf" 2>/dev/null | awk 'NR == 2 {print "text " $1 " data " $2 " bss " $3}' || true)
echo "defmt firmware: ${size:-size unknown}, $(wc -c <target/defmt.bin) bytes of defmt frames"
fail() { echo "defmt: FAILED: $*" >&2; exit 1; }
((rc == 0)) || fail "the firmware exited with $rc (1: the hash is not the golden, 2: a panic)"
grep -Eq '^INFO +frame 60 stats StepStats \{ ' target/defmt.log || fail "no decoded StepStats line"
read -r hash golden < <(sed -n 's/^INFO  *result chain f32 [0-9]* \([0-9a-f]\{16\}\) golden \([0-9a-f]\{16\}\)$/\1 \2/p' target/defmt.log)
[[ -n ${hash:-} && $hash == "$golden" ]] || fail "the decoded result line is missing or its hash is not the golden"
echo "defmt: OK, decoded result: chain f32 hash $hash = golden"
