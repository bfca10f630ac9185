#!/usr/bin/env bash
# smolpbd's `defmt` feature on a Cortex-M4F: builds firmware/defmt (the chain scene in f32, its
# configuration, step statistics, a handle, a position and an error logged with defmt over
# semihosting), runs it under the project's qemu-system-arm (mps2-an386; scripts/install-tools.sh),
# decodes the log and checks the decoded lines: a derived `StepStats` and the result line, whose
# hash must equal the chain's golden. The decoder is firmware/defmt-decode (defmt-decoder, the
# library defmt-print is built on, without defmt-print's async runtime, serial ports and CLI: a
# quarter of its build); by hand, `defmt-print -e ELF --log-format '{L} {s}'` prints the same lines.
#   scripts/defmt.sh            build, run, decode, check; prints the decoded log and the size
#   scripts/defmt.sh --install  only build the decoder (CI starts it early, in the background)
set -euo pipefail
cd "$(dirname "$0")/../firmware"
decoder=defmt-decode/target/debug/smolpbd-defmt-decode
(cd defmt-decode && cargo build -q)
[ "${1:-}" = "--install" ] && exit 0
cd defmt
rustup target add thumbv7em-none-eabihf >/dev/null 2>&1 || true
cargo build --release -q
elf=target/thumbv7em-none-eabihf/release/smolpbd-fw-defmt
rc=0
timeout 120 ../../scripts/qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
  -semihosting-config enable=on,target=native -kernel "$elf" >target/defmt.bin </dev/null || rc=$?
drc=0
"../$decoder" "$elf" <target/defmt.bin >target/defmt.log 2>&1 || drc=$?
cat target/defmt.log
size=$(llvm-size "$elf" 2>/dev/null | awk 'NR == 2 {print "text " $1 " data " $2 " bss " $3}' || true)
echo "defmt firmware: ${size:-size unknown}, $(wc -c <target/defmt.bin) bytes of defmt frames"
fail() { echo "defmt: FAILED: $*" >&2; exit 1; }
((rc == 0)) || fail "the firmware exited with $rc (1: the hash is not the golden, 2: a panic)"
((drc == 0)) || fail "the log did not decode (exit $drc)"
grep -q '^INFO frame 60 stats StepStats { ' target/defmt.log || fail "no decoded StepStats line"
read -r hash golden < <(sed -n 's/^INFO result chain f32 [0-9]* \([0-9a-f]\{16\}\) golden \([0-9a-f]\{16\}\)$/\1 \2/p' target/defmt.log)
[[ -n ${hash:-} && $hash == "$golden" ]] || fail "the decoded result line is missing or its hash is not the golden"
echo "defmt: OK, decoded result: chain f32 hash $hash = golden"
