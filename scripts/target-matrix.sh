#!/usr/bin/env bash
# Same bits everywhere (issue 7): builds the scene runner for every target, runs it, and prints a
# matrix target x scene x scalar. Every target's hash sequence (frames 60, 120, ..., last) must
# equal the x86_64 reference, and every final hash must equal its golden constant where one is
# recorded (smolpbd::scenes::golden). Also checks firmware footprint against firmware/footprint.txt
# and that every lock file pins the same libm as the root Cargo.lock.
#
# usage: scripts/target-matrix.sh [options]
#   --targets LIST      comma-separated subset of: x86_64,aarch64,wasm32,cortex-m4f,cortex-m0,riscv32,
#                       i686,i586,s390x,riscv64,ppc64le
#                       (default: all; x86_64 is always run, it is the reference)
#   --profile P         release (default), dev, small, a comma-separated list of them, both
#                       (release,dev) or all (release,dev,small). Every target runs release (the firmware's release profile is
#                       opt-level "s" + LTO); dev (debug assertions + overflow checks) and small
#                       (opt-level "z" + LTO) run on x86_64 only: the emulated targets are too slow
#                       for a second full pass. Every column of every profile is compared with
#                       x86_64 release (when it runs).
#   --ci-prefix         build the bare-metal firmware with feature ci-prefix (what CI runs): an
#                       instruction budget per (scene, scalar) and target: frame 1 runs alone and is
#                       counted (instructions), then the run takes the most of frames 1, 10, 60,
#                       120, ... or all of them that fit 50 M instructions at that cost (frame 1
#                       always runs; firmware/common budget_frames). A cut run's hashes are compared
#                       as a prefix of the x86_64 sequence (pre@N; x86_64 runs full length, and
#                       full-length runs still compare their final hash with the golden); the
#                       matrix prints each run's frame-1 cost and N
#   --dev-prefix N      the x86_64 dev column runs each (scene, scalar) for its first min(frames, N)
#                       frames only (N = 1, 10 or a multiple of 60, frames the reference prints),
#                       compared as a prefix of x86_64 release (pre@N): the debug build runs all
#                       scenes in ~220 s here, ~14x release; CI passes --dev-prefix 10
#   --bare-debug-info   build the bare-metal firmware with full debug info (CARGO_PROFILE_RELEASE_DEBUG=2,
#                       not in the loaded image, so the footprint is the same), which
#                       scripts/size-report.sh reads; the other columns keep the caller's setting
#   --core-tests        also run the core crate's `cargo test` (lib + tests) under qemu-aarch64
#   --full-hosted       aarch64, i686, i586, wasm32 and x86_64 small run every scene full length
#                       (pyramid_large 10 frames) instead of HOSTED_PREFIX / I586_PREFIX (what CI
#                       runs: 120 frames, the contact-heavy scenes 60, pyramid_large 10; i586:
#                       pyramid, bin, cloth, cloth_box and pour 60, pyramid_large 10, the rest full)
#   --update-footprint  rewrite firmware/footprint.txt from this build instead of checking it
#   --budget-open       report cortex-m4f-cc over its 32 KiB flash budget as an OPEN item (printed
#                       in the footprint table and the last line) instead of failing; the footprint
#                       growth check against firmware/footprint.txt still fails. CI no longer
#                       passes it: the budget is met (firmware/README.md).
#   --self-test         only check the check: build the x86_64 runner a second time with the
#                       chain's gravity one ulp stronger (feature perturb-gravity), and patch one
#                       mid-run hash line of a correct run; the comparison must report each as a
#                       mismatch (exit status 0 when it does, 1 when it does not)
#   --timeout SECS      per run (default 1500: wasm32 took 855 s at load 8)
#   --jobs N            build and run up to N columns at once (default 2, the machine's cores)
#   -h, --help          this text
#
# Hosted Linux columns besides x86_64 and aarch64 (firmware/host cross-built; qemu-user 10.0.2
# from .tools/qemu-user, the version install-tools.sh pins, for every emulated column):
# - i686 (32-bit usize, SSE2) and i586 (32-bit, no SSE2: f32 through the x87 FPU) run natively,
#   statically linked (the x86_64 kernel runs 32-bit programs). i686 runs like x86_64 small.
#   i586 runs Q16.16 and Q32.32 only (I586_PREFIX: ten scenes full length against the goldens),
#   and its build with f32 must fail to compile with smolpbd's x87 message (the x87 rule:
#   Real::TARGET_CHECK), which the column checks.
# - s390x (big-endian), riscv64 (riscv64gc) and ppc64le run under qemu-user, ~20x slower than
#   native: every (scene, scalar) for its first 60 frames, the contact-heavy scenes (cloth,
#   pyramid, bin, cloth_box) for 10 and pyramid_large for 1 (EMU_PREFIX below).
# - xsnap: a snapshot written on s390x must restore on x86_64 (and one written on x86_64 on
#   s390x) to the same bytes and the same hashes for the next 60 frames (firmware/host xsnap).
# aarch64, wasm32 and the small profile run pyramid_large's first 10 frames only (pre@10,
# PYRAMID_LARGE_CUT below); x86_64 release runs it full length.
# The Cortex-M0 is two columns, two firmware images: cortex-m0 (every scene in f32 and Q16.16) and
# cortex-m0-q32 (every scene in Q32.32): all three scalars in one thumbv6m image (soft float, 64-bit
# products by library calls) are ~4.85 MB, more than the mps2-an385's 4 MiB of code memory.
# Columns: the six targets, plus cortex-m4f-cc in release: the Cortex-M4F firmware restricted to
# the chain and the cloth in f32 (feature chain-cloth), whose flash (text + data) must stay within
# 32 KiB (FLASH_BUDGET below).
#
# Needs (scripts/install-tools.sh installs all of it, as root, on Debian 12):
#   x86_64      the host toolchain
#   aarch64     rustup target aarch64-unknown-linux-gnu; apt gcc-aarch64-linux-gnu (linker and
#               /usr/aarch64-linux-gnu sysroot); apt qemu-user (qemu-aarch64)
#   wasm32      rustup target wasm32-unknown-unknown; node >= 18
#   cortex-m4f  rustup target thumbv7em-none-eabihf; qemu-system-arm (mps2-an386) in .tools/qemu
#   cortex-m0   rustup target thumbv6m-none-eabi; qemu-system-arm (mps2-an385) in .tools/qemu
#   riscv32     rustup target riscv32imac-unknown-none-elf; qemu-system-riscv32 (virt) in .tools/qemu
#   footprint   rustup component llvm-tools (llvm-size, llvm-objdump); python3
# Output of each run: out/targets/<column>.<profile>.txt (line format: firmware/README.md).
# The crates' own Cargo.lock files are updated by the build when the core's dependencies change:
# commit them (the libm pin check compares each with the root Cargo.lock).
# Exit status: 0 all equal; 1 a mismatch, difference, error, failed build/run, footprint growth
# or a blown flash budget.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ALL_TARGETS=(x86_64 aarch64 s390x wasm32 cortex-m4f cortex-m0 riscv32 riscv64 ppc64le i586 i686)
QU="$ROOT/.tools/qemu-user/usr/bin"
# The emulated s390x, riscv64 and ppc64le columns: frame caps (host runner arguments).
EMU_PREFIX=(--prefix 60 --prefix-scene pyramid_large 1 --prefix-scene pyramid 10 --prefix-scene bin 10
            --prefix-scene cloth 10 --prefix-scene cloth_box 10)
# aarch64 (qemu-user, ~3x native) and x86_64 small: every scene's first 120 frames (the
# contact-heavy scenes 60, pyramid_large 10); the full lengths run by hand (--full-hosted).
HOSTED_PREFIX=(--prefix 120 --prefix-scene pyramid_large 10 --prefix-scene pyramid 60 --prefix-scene bin 60
               --prefix-scene cloth 60 --prefix-scene cloth_box 60)
# i586 (Q16.16 and Q32.32, 32-bit integer arithmetic): ten scenes full length against their
# goldens, the six costliest for their first 60 frames (pyramid_large 10).
I586_PREFIX=(--prefix-scene pyramid_large 10 --prefix-scene pyramid 60 --prefix-scene bin 60
             --prefix-scene cloth 60 --prefix-scene cloth_box 60 --prefix-scene pour 60)
full_hosted=0
# The aarch64 (qemu-user, ~10x native), wasm32 (node) and x86_64 small columns run every (scene,
# scalar) full length but the 465-box pyramid_large benchmark, cut to its first 10 frames (pre@10):
# its full 120 frames in three scalars are more than half of every column's run time; the same code
# (the rigid pipeline) runs the 55-box pyramid and the bin full length there, and pyramid_large
# runs full length on x86_64 release (the reference, compared with its golden).
PYRAMID_LARGE_CUT=10
FLASH_BUDGET=32768   # bytes (32 KiB): cortex-m4f-cc text + data (chain + cloth, f32, opt-level "s")
targets=("${ALL_TARGETS[@]}")
profiles=(release)
core_tests=0
ci_prefix=0
update_footprint=0
self_test=0
budget_open=0
bare_debug_info=0
dev_prefix=""
timeout_s=1500
jobs=2

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
while (($#)); do
    case "$1" in
        --targets) IFS=, read -r -a targets <<<"$2"; shift 2 ;;
        --profile) case "$2" in both) profiles=(release dev) ;; all) profiles=(release dev small) ;;
                   *) IFS=, read -r -a profiles <<<"$2"
                      for p in "${profiles[@]}"; do case "$p" in release|dev|small) ;;
                          *) echo "target-matrix: --profile release|dev|small (comma-separated), both or all" >&2; exit 2 ;;
                      esac; done ;; esac; shift 2 ;;
        --core-tests) core_tests=1; shift ;;
        --full-hosted) full_hosted=1; shift ;;
        --ci-prefix) ci_prefix=1; shift ;;
        --bare-debug-info) bare_debug_info=1; shift ;;
        --update-footprint) update_footprint=1; shift ;;
        --self-test) self_test=1; shift ;;
        --budget-open) budget_open=1; shift ;;
        --dev-prefix) dev_prefix="$2"; shift 2
                      [[ $dev_prefix =~ ^[0-9]+$ ]] && { ((dev_prefix == 1 || dev_prefix == 10)) ||
                          ((dev_prefix > 0 && dev_prefix % 60 == 0)); } ||
                          { echo "target-matrix: --dev-prefix N: N = 1, 10 or a multiple of 60" >&2; exit 2; } ;;
        --timeout) timeout_s="$2"; shift 2 ;;
        --jobs) jobs="$2"; shift 2
                [[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "target-matrix: --jobs N: N >= 1" >&2; exit 2; } ;;
        -h|--help) usage; exit 0 ;;
        *) echo "target-matrix: unknown option $1 (see --help)" >&2; exit 2 ;;
    esac
done
for t in "${targets[@]}"; do
    [[ " ${ALL_TARGETS[*]} " == *" $t "* ]] || { echo "target-matrix: unknown target $t" >&2; exit 2; }
done
[[ " ${targets[*]} " == *" x86_64 "* ]] || targets=(x86_64 "${targets[@]}")

OUT="$ROOT/out/targets"
((self_test)) && OUT="$ROOT/out/targets-self-test"
mkdir -p "$OUT"
rm -f "$OUT"/*.txt "$OUT"/*.rc "$OUT"/*.size "$OUT"/*.stderr "$OUT"/*.log "$OUT"/*.failed
# One target dir for all the crates (each is its own workspace; cargo keeps triples apart).
# Variant builds (other features, same binary name) get a directory of their own.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}/matrix"
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUNNER="$QU/qemu-aarch64 -L /usr/aarch64-linux-gnu"
export CARGO_TARGET_S390X_UNKNOWN_LINUX_GNU_LINKER=s390x-linux-gnu-gcc
export CARGO_TARGET_RISCV64GC_UNKNOWN_LINUX_GNU_LINKER=riscv64-linux-gnu-gcc
export CARGO_TARGET_POWERPC64LE_UNKNOWN_LINUX_GNU_LINKER=powerpc64le-linux-gnu-gcc
# 32-bit x86: linked statically, so they run natively without a 32-bit C library installed.
export CARGO_TARGET_I686_UNKNOWN_LINUX_GNU_LINKER=i686-linux-gnu-gcc
export CARGO_TARGET_I686_UNKNOWN_LINUX_GNU_RUSTFLAGS="-C target-feature=+crt-static"
export CARGO_TARGET_I586_UNKNOWN_LINUX_GNU_LINKER=i686-linux-gnu-gcc
export CARGO_TARGET_I586_UNKNOWN_LINUX_GNU_RUSTFLAGS="-C target-feature=+crt-static"
LLVM_BIN="$(rustc --print sysroot)/lib/rustlib/x86_64-unknown-linux-gnu/bin"
LLVM_SIZE="$LLVM_BIN/llvm-size"
failures=()
start_all=$SECONDS

note() { echo "target-matrix: $*" >&2; }
profile_dir() { case "$1" in dev) echo debug ;; *) echo "$1" ;; esac; }
profile_flag() { case "$1" in dev) echo "" ;; release) echo "--release" ;; *) echo "--profile $1" ;; esac; }

# A column is a target, or a target with a variant suffix (other cargo features).
base_of() { case "$1" in cortex-m4f-cc) echo cortex-m4f ;; cortex-m0-q32) echo cortex-m0 ;; x86_64-perturbed) echo x86_64 ;; *) echo "$1" ;; esac; }
is_bare() { case "$(base_of "$1")" in cortex-m4f|cortex-m0|riscv32) return 0 ;; *) return 1 ;; esac; }
features_of() {
    local f=""
    case "$1" in cortex-m4f-cc) f=chain-cloth ;;
        cortex-m0) f=smolpbd-targets/all-scenes,smolpbd-targets/scalar-f32,smolpbd-targets/scalar-q16 ;;
        cortex-m0-q32) f=smolpbd-targets/all-scenes,smolpbd-targets/scalar-q32 ;;
        x86_64-perturbed) f=perturb-gravity,smolpbd-targets/scene-chain,smolpbd-targets/scalar-f32 ;;
        i586) f=smolpbd-targets/all-scenes,smolpbd-targets/scalar-q16,smolpbd-targets/scalar-q32 ;; esac
    if ((ci_prefix)) && is_bare "$1"; then f="${f:+$f,}ci-prefix"; fi
    echo "$f"
}
# cortex-m4f-cc picks its scenes and scalar (features are additive, so the defaults go off)
# (and the self-test's perturbed build runs only the chain in f32, the run it perturbs)
no_default_of() { case "$1" in cortex-m4f-cc|cortex-m0|cortex-m0-q32|x86_64-perturbed|i586) echo --no-default-features ;; esac; }
is_linux() { case "$(base_of "$1")" in x86_64|aarch64|i686|i586|s390x|riscv64|ppc64le) return 0 ;; *) return 1 ;; esac; }
# Each column builds in a directory of its own, so that two builds can run at once (--jobs) without
# waiting on each other's cargo lock; the dependencies they would share are a few small crates.
tdir_of() {
    local d="$CARGO_TARGET_DIR/$(base_of "$1")"
    [[ $1 == "$(base_of "$1")" ]] || d+="/variant-$1"
    if ((ci_prefix)) && is_bare "$1"; then d+="/ci-prefix"; fi
    echo "$d"
}
# crate dir, triple, binary name for each target
crate_of() { if is_linux "$1"; then echo firmware/host; else case "$(base_of "$1")" in wasm32) echo wasm ;; *) echo "firmware/$(base_of "$1")" ;; esac; fi; }
triple_of() {
    case "$(base_of "$1")" in
        x86_64) echo x86_64-unknown-linux-gnu ;; aarch64) echo aarch64-unknown-linux-gnu ;;
        i686) echo i686-unknown-linux-gnu ;; i586) echo i586-unknown-linux-gnu ;;
        s390x) echo s390x-unknown-linux-gnu ;; riscv64) echo riscv64gc-unknown-linux-gnu ;;
        ppc64le) echo powerpc64le-unknown-linux-gnu ;;
        wasm32) echo wasm32-unknown-unknown ;; cortex-m4f) echo thumbv7em-none-eabihf ;;
        cortex-m0) echo thumbv6m-none-eabi ;; riscv32) echo riscv32imac-unknown-none-elf ;;
    esac
}
bin_name_of() { if is_linux "$1"; then echo smolpbd-fw-host; else case "$(base_of "$1")" in wasm32) echo smolpbd_wasm.wasm ;; *) echo "smolpbd-fw-$(base_of "$1")" ;; esac; fi; }
# qemu-user binary and sysroot of an emulated column
qemu_of() { case "$(base_of "$1")" in aarch64) echo "$QU/qemu-aarch64 -L /usr/aarch64-linux-gnu" ;;
    s390x) echo "$QU/qemu-s390x -L /usr/s390x-linux-gnu" ;; riscv64) echo "$QU/qemu-riscv64 -L /usr/riscv64-linux-gnu" ;;
    ppc64le) echo "$QU/qemu-ppc64le -L /usr/powerpc64le-linux-gnu" ;; esac; }
bin_of() { echo "$(tdir_of "$1")/$(triple_of "$1")/$(profile_dir "$2")/$(bin_name_of "$1")"; }

build() { # column profile -> 0/1
    local c="$1" p="$2" crate triple log feats
    crate="$(crate_of "$c")"; triple="$(triple_of "$c")"; log="$OUT/$c.$p.build.log"; feats="$(features_of "$c")"
    # shellcheck disable=SC2046
    local dbg=()
    if ((bare_debug_info)) && is_bare "$c"; then dbg=(CARGO_PROFILE_RELEASE_DEBUG=2); fi
    if ! (cd "$ROOT/$crate" && env "${dbg[@]}" CARGO_TARGET_DIR="$(tdir_of "$c")" cargo build $(profile_flag "$p") \
            --target "$triple" $(no_default_of "$c") ${feats:+--features "$feats"}) >"$log" 2>&1; then
        tail -30 "$log" >&2; note "BUILD FAILED: $c ($p), log $log"; return 1
    fi
    if [[ $c == i586 ]]; then x87_check "$p" || return 1; fi
}

# The x87 rule: the i586 runner built with f32 must not compile, and say why.
X87_MESSAGE='f32 is not bit-exact on x86 without SSE2'
x87_check() { # profile -> 0 when the f32 build fails with the message
    local log="$OUT/i586-f32.$1.build.log"
    if (cd "$ROOT/firmware/host" && CARGO_TARGET_DIR="$(tdir_of i586)" cargo build $(profile_flag "$1") \
            --target i586-unknown-linux-gnu --no-default-features \
            --features smolpbd-targets/scene-chain,smolpbd-targets/scalar-f32) >"$log" 2>&1; then
        note "X87 RULE NOT ENFORCED: an f32 world compiled for i586 ($1)"; return 1
    elif grep -q "$X87_MESSAGE" "$log"; then
        note "x87 rule: the f32 build for i586 fails to compile with: $X87_MESSAGE"
    else
        tail -20 "$log" >&2; note "X87 RULE: the f32 build for i586 failed without the message, log $log"; return 1
    fi
}

run() { # column profile -> writes $OUT/$c.$p.txt and .rc
    local c="$1" p="$2" bin rc=0 crate cmd
    crate="$(crate_of "$c")"; bin="$(bin_of "$c" "$p")"
    case "$(base_of "$c")" in
        x86_64)  cmd=("$bin" "$c")
                 if [[ $p == dev && -n $dev_prefix ]]; then cmd+=(--prefix "$dev_prefix"); fi
                 if [[ $p == small ]]; then
                     if ((full_hosted)); then cmd+=(--prefix-scene pyramid_large "$PYRAMID_LARGE_CUT")
                     else cmd+=("${HOSTED_PREFIX[@]}"); fi
                 fi
                 # the self-test's reference run: the chain (which it perturbs) full length, the
                 # costly scenes cut (compared as prefixes, like any cut run)
                 if ((self_test)) && [[ $c == x86_64 ]]; then
                     local sc
                     for sc in pyramid_large bin pyramid cloth_box dominoes pour cloth stack soft_block; do
                         cmd+=(--prefix-scene "$sc" 10)
                     done
                 fi ;;
        aarch64) read -r -a cmd <<<"$(qemu_of "$c")"
                 if ((full_hosted)); then cmd+=("$bin" "$c" --prefix-scene pyramid_large "$PYRAMID_LARGE_CUT")
                 else cmd+=("$bin" "$c" "${HOSTED_PREFIX[@]}"); fi ;;
        s390x|riscv64|ppc64le) read -r -a cmd <<<"$(qemu_of "$c")"; cmd+=("$bin" "$c" "${EMU_PREFIX[@]}") ;;
        i686|i586) cmd=("$bin" "$c")
                   if ((full_hosted)); then cmd+=(--prefix-scene pyramid_large "$PYRAMID_LARGE_CUT")
                   elif [[ $c == i586 ]]; then cmd+=("${I586_PREFIX[@]}")
                   else cmd+=("${HOSTED_PREFIX[@]}"); fi ;;
        wasm32)  cmd=(node "$ROOT/wasm/run.mjs" "$bin" --prefix-scene pyramid_large "$PYRAMID_LARGE_CUT")
                 # run.mjs takes per-scene caps only: HOSTED_PREFIX spelled out per scene
                 if ((full_hosted == 0)); then
                     local sc
                     for sc in chain pour soft_block cradle spin capsule_chain door drop cloth_bar stack dominoes; do
                         cmd+=(--prefix-scene "$sc" 120)
                     done
                     for sc in pyramid bin cloth cloth_box; do cmd+=(--prefix-scene "$sc" 60); done
                 fi ;;
        *)       # the runner of the crate's .cargo/config.toml, so there is one source of truth
                 local runner
                 runner="$(sed -n 's/^runner = "\(.*\)"$/\1/p' "$ROOT/$crate/.cargo/config.toml")"
                 read -r -a cmd <<<"$runner"; cmd[0]="$ROOT/$crate/${cmd[0]}"; cmd+=("$bin") ;;
    esac
    local t0=$SECONDS
    timeout "$timeout_s" "${cmd[@]}" >"$OUT/$c.$p.txt" 2>"$OUT/$c.$p.stderr" </dev/null || rc=$?
    echo "$rc" >"$OUT/$c.$p.rc"
    note "ran $c ($p): exit $rc, $((SECONDS - t0)) s, $(grep -c '^hash ' "$OUT/$c.$p.txt" || true) hash lines"
    ((rc == 124)) && note "TIMEOUT after ${timeout_s}s: $c ($p)"
    return 0
}

build_and_run() { # column profile
    note "build $1 ($2)"
    local t0=$SECONDS
    if build "$1" "$2"; then note "built $1 ($2) in $((SECONDS - t0)) s"; run "$1" "$2"
    else echo 1 >"$OUT/$1.$2.rc"; : >"$OUT/$1.$2.txt"; echo "build $1 $2" >"$OUT/$1.$2.failed"; fi
}

# Up to $jobs columns build and run at once (each build ends in one single-threaded LTO/codegen
# unit, each run is one qemu or node process): background jobs, collected by collect_jobs. A
# failed build leaves $OUT/<column>.<profile>.failed, read back into failures by collect_jobs.
running=0
spawn() { # column profile
    if ((jobs <= 1)); then build_and_run "$1" "$2"; collect_failed; return; fi
    while ((running >= jobs)); do wait -n || true; running=$((running - 1)); done
    build_and_run "$1" "$2" &
    running=$((running + 1))
}
collect_failed() {
    local f
    for f in "$OUT"/*.failed; do [[ -f $f ]] && failures+=("$(cat "$f")") && rm -f "$f"; done
    return 0
}
collect_jobs() { wait; running=0; collect_failed; }

# --- the comparison (python, below) ------------------------------------------------------------
# compare SPEC [update_footprint] [prior_failures]: SPEC = "profile=col,col;profile=col,..."
compare() {
    python3 - "$OUT" "$ROOT/firmware/footprint.txt" "${2:-0}" "${3:-0}" "$1" "$FLASH_BUDGET" "$budget_open" <<'PY'
import os, sys
out, fp_path, update_fp, prior_failures, spec, budget, budget_open = sys.argv[1:8]
budget = int(budget)
open_items = []
bad = int(prior_failures)
groups = [(g.split('=')[0], g.split('=')[1].split(',')) for g in spec.split(';') if g]
BARE = ('cortex-m4f', 'cortex-m4f-cc', 'cortex-m0', 'cortex-m0-q32', 'riscv32')
# Columns that run a subset of the (scene, scalar) pairs by design: the rest print '-'.
SUBSET = {'cortex-m4f-cc': lambda k: k[0] in ('chain', 'cloth') and k[1] == 'f32',
          'x86_64-perturbed': lambda k: k == ('chain', 'f32'),
          'cortex-m0': lambda k: k[1] != 'q32_32', 'cortex-m0-q32': lambda k: k[1] == 'q32_32',
          'i586': lambda k: k[1] != 'f32'}
# perf lines: clock ticks -> instructions. Cortex-M: CMSDK timer 0 on the mps2 boards' 25 MHz clock
# under `-icount shift=0` (1 instruction = 1 ns of virtual time, 1 tick = 40 ns). RISC-V: minstret.
INSN_PER_TICK = {'cortex-m4f': 40, 'cortex-m4f-cc': 40, 'cortex-m0': 40, 'cortex-m0-q32': 40, 'riscv32': 1}

def parse(path):
    """-> dict with runs[(scene, scalar)] = {...}, done, errors, info, sizes"""
    d = {'runs': {}, 'done': None, 'errors': [], 'info': {}, 'sizes': []}
    for line in open(path, errors='replace'):
        f = line.split()
        if not f: continue
        k = f[0]
        if k in ('hash', 'result', 'skip', 'error', 'stack', 'perf', 'budget') and len(f) >= 3 and f[1] != '-':
            r = d['runs'].setdefault((f[1], f[2]), {'hashes': [], 'result': None, 'skip': None,
                                                    'error': None, 'stack': None, 'perf': None,
                                                    'budget': None})
            if k == 'hash': r['hashes'].append((int(f[3]), f[4]))
            elif k == 'result': r['result'] = f[3:]
            elif k == 'skip': r['skip'] = ' '.join(f[3:])
            elif k == 'error': r['error'] = ' '.join(f[3:])
            elif k == 'stack': r['stack'] = int(f[3])
            elif k == 'perf': r['perf'] = tuple(map(int, f[3:6]))
            elif k == 'budget': r['budget'] = tuple(map(int, f[3:6]))
        elif k in ('error', 'panic'): d['errors'].append(line.strip())
        elif k == 'done': d['done'] = int(f[1])
        elif k == 'info' and len(f) >= 3: d['info'][f[1]] = ' '.join(f[2:])
        elif k == 'size': d['sizes'].append(f[1:])
    return d

data = {}
for p, cols in groups:
    for c in cols:
        path = os.path.join(out, f'{c}.{p}.txt')
        try: rc = int(open(os.path.join(out, f'{c}.{p}.rc')).read().strip() or 1)
        except FileNotFoundError: rc = 1
        d = parse(path) if os.path.exists(path) else parse(os.devnull)
        d['rc'] = rc
        data[(c, p)] = d
        if d['done'] is None:
            print(f'{c} ({p}): no "done" line (exit {rc}); last lines of {path}:', flush=True)
            os.system(f"tail -5 '{path}' '{path[:-4]}.stderr' 2>/dev/null")
            bad += 1
        for e in d['errors']:
            print(f'{c} ({p}): {e}'); bad += 1
        if d['done'] is not None and (rc != 0) != (d['done'] != 0):
            print(f'{c} ({p}): exit status {rc} disagrees with "done {d["done"]}"'); bad += 1

profiles = [p for p, _ in groups]
refp = 'release' if 'release' in profiles else profiles[0]
ref = data[('x86_64', refp)]['runs']
for p, cols in groups:
    keys = sorted({k for c in cols for k in data[(c, p)]['runs']},
                  key=lambda k: [list(ref).index(k) if k in ref else 999, k])
    w = max([10] + [len(c) for c in cols])
    print(f'\nprofile {p}: hash sequence (every 60 frames and the last) vs x86_64 {refp}, final hash vs golden')
    print('  ok = equal to x86_64 and to the golden (smolpbd::scenes::golden); same = equal to x86_64, no golden'
          ' recorded yet; DIFF@f = first differing frame; MISMATCH = differs from the golden;'
          ' pre@N = cut to N frames (ci-prefix), equal to the first N frames of x86_64')
    print(f'{"scene":<12} {"scalar":<7} ' + ' '.join(f'{c:<{w}}' for c in cols) + '  final (x86_64)  golden')
    for key in keys:
        cells, final, gold = [], '-', '-'
        rr = ref.get(key)
        if rr and rr['result']: final, gold = rr['result'][2], rr['result'][3]
        for c in cols:
            r = data[(c, p)]['runs'].get(key)
            if c in SUBSET and not SUBSET[c](key): c_ = '-'
            elif r is None: c_ = 'missing'; bad += 1
            elif r['skip'] is not None: c_ = 'skip'
            elif r['error'] is not None: c_ = 'ERROR'; bad += 1; print(f'{c} ({p}) {key}: error {r["error"]}')
            elif r['result'] is None: c_ = 'noresult'; bad += 1
            else:
                verdict = r['result'][0]
                # a run cut short (ci-prefix) is compared as a prefix: the x86_64 frames up to its
                # last one, which x86_64 must have printed too (1, 10 or a multiple of 60)
                cut = int(r['result'][1]) if verdict == 'prefix' else None
                diff = None
                if rr is None or rr['result'] is None:
                    if (c, p) != ('x86_64', refp): diff = 'ref'
                elif (c, p) != ('x86_64', refp):
                    a, b = dict(rr['hashes']), dict(r['hashes'])
                    if cut is not None and cut not in a: diff = cut
                    for fr in sorted(set(a) | set(b)):
                        if diff is not None: break
                        if cut is not None and fr > cut: continue
                        if a.get(fr) != b.get(fr): diff = fr
                if verdict == 'mismatch': c_ = 'MISMATCH'; bad += 1
                elif diff is not None: c_ = f'DIFF@{diff}'; bad += 1
                elif verdict == 'prefix': c_ = f'pre@{cut}'
                elif verdict == 'ok': c_ = 'ok'
                else: c_ = 'same'
            cells.append(c_)
        print(f'{key[0]:<12} {key[1]:<7} ' + ' '.join(f'{x:<{w}}' for x in cells) + f'  {final}  {gold}')
    skips = sorted({(c, k, data[(c, p)]['runs'][k]['skip']) for c in cols for k in data[(c, p)]['runs']
                    if data[(c, p)]['runs'][k]['skip']})
    for why in sorted({s[2] for s in skips}):
        who = sorted({s[0] for s in skips if s[2] == why})
        print(f'  skip: {why} ({sum(1 for s in skips if s[2] == why)} cells: {", ".join(who)})')

# stack: the stated rule, and the numbers
for p, cols in groups:
    bare = [c for c in cols if c in BARE]
    if p != 'release' or not bare: continue
    print('\nstack (bytes, release): the worlds live on the stack. Rule (firmware/common STACK_NEED): a'
          ' bare-metal target skips a scene when its measured need + 25 % exceeds the stack region;'
          ' an overflow is an error')
    print(f'{"scene":<12} {"scalar":<7} ' + ' '.join(f'{c:>14}' for c in bare))
    print(f'{"(region)":<20} ' + ' '.join(f'{data[(c, p)]["info"].get("stack_bytes", "?"):>14}' for c in bare))
    keys = sorted({k for c in bare for k in data[(c, p)]['runs']}, key=lambda k: [list(ref).index(k) if k in ref else 999, k])
    for key in keys:
        row = []
        for c in bare:
            r = data[(c, p)]['runs'].get(key)
            row.append('-' if r is None else ('skip' if r['skip'] else str(r['stack'] if r['stack'] is not None else '?')))
        if any(x not in ('-', 'skip') for x in row):
            print(f'{key[0]:<12} {key[1]:<7} ' + ' '.join(f'{x:>14}' for x in row))

# instructions per frame on the bare-metal targets
for p, cols in groups:
    bare = [c for c in cols if c in BARE]
    if p != 'release' or not bare: continue
    rows = []
    for c in bare:
        for key, r in data[(c, p)]['runs'].items():
            if r['perf'] and r['perf'][0] > 1:
                frames, s, mx = r['perf']
                k = INSN_PER_TICK[c]
                rows.append((key, c, s * k / (frames - 1), mx * k))
    if rows:
        print('\ninstructions per frame (release; step + state_hash, frames 2..N; Cortex-M: timer 0 at 25 MHz'
              ' under qemu -icount shift=0, 40 instructions per tick; RISC-V: minstret)')
        print(f'{"scene":<12} {"scalar":<7} {"target":<14} {"mean":>12} {"max":>12}')
        for key, c, mean, mx in sorted(rows, key=lambda x: ([list(ref).index(x[0]) if x[0] in ref else 999], x[1])):
            print(f'{key[0]:<12} {key[1]:<7} {c:<14} {mean:>12.0f} {mx:>12}')

# the ci-prefix instruction budget: what each bare-metal run measured and how far it ran
for p, cols in groups:
    bare = [c for c in cols if c in BARE]
    keys = sorted({k for c in bare for k, r in data[(c, p)]['runs'].items() if r.get('budget')},
                  key=lambda k: [list(ref).index(k) if k in ref else 999, k])
    if not keys: continue
    budgets = {r['budget'][1] for c in bare for r in data[(c, p)]['runs'].values() if r.get('budget')}
    print(f'\nci-prefix instruction budget ({p}): frame 1 run alone and counted (M instructions), then'
          f' the most of frames 1, 10, 60k, ... or all that fit {"/".join(str(b // 10**6) for b in sorted(budgets))} M'
          ' instructions at that cost (frame 1 always runs); cell = frame-1 cost / frames run')
    print(f'{"scene":<13} {"scalar":<7} ' + ' '.join(f'{c:>16}' for c in bare) + '  frames')
    for key in keys:
        row = []
        for c in bare:
            r = data[(c, p)]['runs'].get(key)
            b = r and r.get('budget')
            row.append(f'{b[0] / 1e6:.1f}M/{b[2]}' if b else ('skip' if r and r['skip'] else '-'))
        full = ref.get(key, {}).get('result')
        print(f'{key[0]:<13} {key[1]:<7} ' + ' '.join(f'{x:>16}' for x in row) + f'  {full[1] if full else "?"}')

# RAM of the world types (size_of on each target: usize fields and alignment differ between the
# 64-bit hosts and the 32-bit firmware)
for p, cols in groups:
    if p != refp: continue
    have = [c for c in cols if data[(c, p)]['sizes'] and c != 'cortex-m4f-cc']
    rows = {}
    for c in have:
        for f in data[(c, p)]['sizes']:
            rows.setdefault((f[0], f[1]), {})[c] = f[2]
    if rows:
        print(f'\nRAM of the world types (size_of, bytes, {p}; world_<scene> = that scene\'s whole world)')
        print(f'{"what":<18} {"scalar":<7} ' + ' '.join(f'{c:>11}' for c in have))
        for (what, scalar), v in rows.items():
            print(f'{what:<18} {scalar:<7} ' + ' '.join(f'{v.get(c, "-"):>11}' for c in have))

# STACK_NEED (firmware/common/src/lib.rs) against the measured stack lines: a warning, not a failure
# (the table only decides skips; an overflow is caught as an error either way)
import re
src = open(os.path.join(os.path.dirname(fp_path), 'common/src/lib.rs')).read()
table = re.search(r'pub const STACK_NEED[^=]*= &\[(.*?)\];', src, re.S)
need = {n: int(b.replace('_', '')) for n, b in re.findall(r'\("(\w+)",\s*([0-9_]+)\)', table.group(1))} if table else {}
for p, cols in groups:
    if p != 'release': continue
    meas = {}
    for c in cols:
        if c not in BARE: continue
        for (scene, _), r in data[(c, p)]['runs'].items():
            if r['stack'] is not None: meas[scene] = max(meas.get(scene, 0), r['stack'])
    for scene, m in meas.items():
        if m > need.get(scene, 0):
            print(f'warning: STACK_NEED of {scene} is {need.get(scene, "not listed")}, measured {m}:'
                  ' update firmware/common/src/lib.rs')
    # A scene not in STACK_NEED runs everywhere (an overflow is an error, never silent); say ahead
    # when its world alone (x86_64's size_of in f32, doubled for Q32.32, + 25 %) exceeds a region.
    worlds = {f[0][len('world_'):]: int(f[2]) for f in data[('x86_64', refp)]['sizes']
              if f[0].startswith('world_') and f[1] == 'f32'}
    for c in cols:
        if c not in BARE: continue
        region = int(data[(c, p)]['info'].get('stack_bytes', '0') or 0)
        for scene, wb in worlds.items():
            if scene not in need and region and 2 * wb * 5 // 4 > region:
                print(f'warning: {scene} is not in STACK_NEED and its world ({wb} B in f32, ~{2 * wb} B in'
                      f' Q32.32) + 25 % exceeds the {region} B stack of {c}: expect an overflow error;'
                      ' measure it and list it (a listed need over the region is a stated skip)')

# footprint: text and static RAM (data + bss); fail on > 10 % growth (with 64 bytes of slack
# so tiny sections do not trip it); the flash budget of cortex-m4f-cc
sizes = {}
for p, cols in groups:
    for c in cols:
        f = os.path.join(out, f'{c}.size')
        if os.path.exists(f):
            n, text, data_, bss = open(f).read().split()
            sizes[n] = (int(text), int(data_), int(bss))
if sizes:
    old = {}
    if os.path.exists(fp_path):
        for line in open(fp_path):
            f = line.split()
            if f and not f[0].startswith('#'): old[f[0]] = tuple(map(int, f[1:4]))
    print('\nfootprint (bytes; llvm-size -A of the release ELF, wasm32 = .wasm file size; flash = text + data,'
          ' static RAM = data + bss; the stack is extra, see above)')
    print(f'{"target":<14} {"text":>8} {"data":>7} {"bss":>7} {"flash":>8}   checked-in text/data/bss')
    for t, (text, d, b) in sizes.items():
        o = old.get(t)
        verdict = ''
        if o and update_fp != '1':
            grew = [(name, new, was) for name, new, was in (('text', text, o[0]), ('ram', d + b, o[1] + o[2]))
                    if new > was * 1.10 and new - was > 64]
            if grew:
                verdict = '  GREW >10%: ' + ', '.join(f'{n} {w}->{v}' for n, v, w in grew); bad += 1
        elif not o and update_fp != '1':
            verdict = '  NOT IN footprint.txt: run with --update-footprint'; bad += 1
        if t == 'cortex-m4f-cc':
            if text + d > budget and budget_open == '1':
                verdict += f'  OVER THE {budget // 1024} KiB FLASH BUDGET (open item, --budget-open)'
                open_items.append(f'cortex-m4f-cc flash {text + d} B > {budget} B budget')
            elif text + d > budget: verdict += f'  OVER THE {budget // 1024} KiB FLASH BUDGET'; bad += 1
            else: verdict += f'  within the {budget // 1024} KiB flash budget'
        ostr = '/'.join(map(str, o)) if o else '-'
        print(f'{t:<14} {text:>8} {d:>7} {b:>7} {text + d:>8}   {ostr}{verdict}')
    if update_fp == '1':
        old.update(sizes)
        with open(fp_path, 'w') as fh:
            fh.write('# Firmware footprint in bytes: target text data bss. Written by\n'
                     '# `scripts/target-matrix.sh --update-footprint` (llvm-size -A of the release ELF, sections summed;\n'
                     '# wasm32: the .wasm file size as text). The matrix fails if text or data+bss grows by\n'
                     '# more than 10 % (and 64 bytes): update this file in the commit that explains why.\n'
                     '# cortex-m4f-c (the C firmware of ffi/) is written and checked by scripts/ffi.sh.\n')
            for t in sorted(old): fh.write(f'{t} {old[t][0]} {old[t][1]} {old[t][2]}\n')
        print(f'wrote {fp_path}')
print(f'\n{"PASS" if bad == 0 else "FAIL"}: {bad} problem(s)'
      + (f'; OPEN (not failing): {"; ".join(open_items)}' if open_items else ''))
sys.exit(0 if bad == 0 else 1)
PY
}

# --- self-test: the check must be able to fail ---------------------------------------------------
if ((self_test)); then
    # the two builds and runs at once (--jobs), as the matrix does
    spawn x86_64 release
    spawn x86_64-perturbed release
    collect_jobs
    # A correct run with one hash line changed in the middle of the chain's sequence (the final
    # hash untouched): a difference only the sequence comparison can see.
    awk '!done && $1 == "hash" && $2 == "chain" && $3 == "f32" && $4 == 120 {
             $5 = substr($5, 1, 15) (substr($5, 16, 1) == "0" ? "1" : "0"); done = 1 } { print }' \
        "$OUT/x86_64.release.txt" >"$OUT/x86_64-patched.release.txt"
    cp "$OUT/x86_64.release.rc" "$OUT/x86_64-patched.release.rc"
    ok=1
    for col in x86_64-perturbed x86_64-patched; do
        set +e; compare "release=x86_64,$col" >"$OUT/self-test-$col.log" 2>&1; rc=$?; set -e
        row="$(awk '$1 == "chain" && $2 == "f32" {print $4; exit}' "$OUT/self-test-$col.log")"
        if ((rc == 1)) && [[ $row == DIFF@* || $row == MISMATCH ]]; then
            note "self-test: $col caught: chain f32 -> $row, matrix exit 1"
        else
            note "self-test: $col NOT caught (matrix exit $rc, chain f32 cell '$row'); log:"
            cat "$OUT/self-test-$col.log" >&2; ok=0
        fi
    done
    # The control: the same comparison of the correct run with itself must pass.
    cp "$OUT/x86_64.release.txt" "$OUT/x86_64-copy.release.txt"; cp "$OUT/x86_64.release.rc" "$OUT/x86_64-copy.release.rc"
    set +e; compare "release=x86_64,x86_64-copy" >"$OUT/self-test-control.log" 2>&1; rc=$?; set -e
    if ((rc == 0)); then note "self-test: control (x86_64 against itself) passes"
    else note "self-test: control FAILED (exit $rc)"; cat "$OUT/self-test-control.log" >&2; ok=0; fi
    if ((ok)); then echo "self-test: 3 passed, 0 failed"; exit 0; else echo "self-test: FAILED"; exit 1; fi
fi

# --- build and run ------------------------------------------------------------------------------
columns_of() { # profile -> the columns that profile runs
    local t
    for t in "${targets[@]}"; do
        if [[ $1 != release && $t != x86_64 ]]; then continue; fi
        echo "$t"
        if [[ $1 == release && $t == cortex-m4f ]]; then echo cortex-m4f-cc; fi
        if [[ $t == cortex-m0 ]]; then echo cortex-m0-q32; fi
    done
}
spec=""
for p in "${profiles[@]}"; do
    mapfile -t cols < <(columns_of "$p")
    for c in "${cols[@]}"; do spawn "$c" "$p"; done
    spec+="${spec:+;}$p=$(IFS=,; echo "${cols[*]}")"
done

collect_jobs

# --- cross-endian snapshots: written on s390x, restored on x86_64, and the reverse ---------------
XSNAP_SCENES=(cloth_box capsule_chain)
XSNAP_FRAMES=30
if [[ " ${targets[*]} " == *" s390x "* && " ${profiles[*]} " == *" release "* ]]; then
    xa="$(bin_of x86_64 release)"; xb="$(bin_of s390x release)"
    read -r -a xq <<<"$(qemu_of s390x)"
    if [[ -x $xa && -f $xb ]]; then
        xs_ok=0; xs_bad=0
        for sc in "${XSNAP_SCENES[@]}"; do
            for k in f32 q16_16 q32_32; do
                fa="$OUT/xsnap-$sc-$k.x86_64.bin"; fb="$OUT/xsnap-$sc-$k.s390x.bin"
                ha="$("$xa" xsnap write "$sc" "$k" "$XSNAP_FRAMES" "$fa" 2>&1)" || true
                hb="$("${xq[@]}" "$xb" xsnap write "$sc" "$k" "$XSNAP_FRAMES" "$fb" 2>&1)" || true
                ra="$("$xa" xsnap read "$sc" "$k" "$fb" 2>&1)" || true      # s390x's bytes on x86_64
                rb="$("${xq[@]}" "$xb" xsnap read "$sc" "$k" "$fa" 2>&1)" || true  # and the reverse
                if [[ $ha == "xsnap "???????????????? && $ha == "$hb" && $ha == "$ra" && $ha == "$rb" ]] &&
                        cmp -s "$fa" "$fb"; then
                    xs_ok=$((xs_ok + 1))
                else
                    note "XSNAP DIFFERS: $sc $k: x86_64 write '$ha', s390x write '$hb', x86_64 read of s390x's '$ra', s390x read of x86_64's '$rb', bytes $(cmp -s "$fa" "$fb" && echo equal || echo differ)"
                    xs_bad=$((xs_bad + 1)); failures+=("xsnap $sc $k")
                fi
            done
        done
        note "xsnap: snapshots written on s390x and x86_64 are byte-identical and restore on the other to the same bytes and the same state hash 60 frames later: $xs_ok ok, $xs_bad differ (${XSNAP_SCENES[*]} x f32, q16_16, q32_32)"
    else
        note "XSNAP: missing runner ($xa or $xb)"; failures+=("xsnap runners")
    fi
fi

# --- libm pin (checked after the builds, which may have updated the lock files) ---------------
libm_of() { awk '/^name = "libm"$/{getline; print $3; exit}' "$1" | tr -d '"'; }
root_libm="$(libm_of "$ROOT/Cargo.lock")"
for lock in "$ROOT"/firmware/*/Cargo.lock "$ROOT"/wasm/Cargo.lock "$ROOT"/ffi/Cargo.lock; do
    [[ -f $lock ]] || continue
    l="$(libm_of "$lock")"
    if [[ -n $l && $l != "$root_libm" ]]; then
        note "LIBM PIN DIFFERS: ${lock#"$ROOT"/} has libm $l, Cargo.lock has $root_libm"
        failures+=("libm pin ${lock#"$ROOT"/}")
    fi
done

# --- footprint (release builds of the bare-metal firmware and the wasm module) -------------------
if [[ " ${profiles[*]} " == *" release "* ]]; then
    mapfile -t cols < <(columns_of release)
    for c in "${cols[@]}"; do
        if is_linux "$c"; then continue; fi
        bin="$(bin_of "$c" release)"
        [[ -f $bin ]] || continue
        if [[ $c == wasm32 ]]; then
            echo "$c $(stat -c %s "$bin") 0 0" >"$OUT/$c.size"   # whole module as "text"
        else
            # sysv sections: text = what is loaded and read-only (vectors, code, rodata, eh_frame),
            # data = .data/.sdata, bss = .bss/.sbss/.uninit. Not counted: riscv-rt's .stack and
            # .heap (NOLOAD placeholders for "the rest of RAM"), debug info and attributes.
            "$LLVM_SIZE" -A "$bin" | awk -v t="$c" '
                NR <= 2 || $1 == "Total" || NF < 3 { next }
                $1 ~ /^\.(debug|comment|ARM\.attributes|riscv\.attributes|stack|heap)/ { next }
                $1 ~ /^\.(s?data)/ { d += $2; next }
                $1 ~ /^\.(s?bss|uninit)/ { b += $2; next }
                { x += $2 }
                END { print t, x + 0, d + 0, b + 0 }' >"$OUT/$c.size"
        fi
    done
fi

# --- no fused multiply-add in the machine code (DETERMINISM.md: "No fused multiply-add") --------
# VMLA/VMLS (Cortex-M4F) are not fused: they round the product, like VMUL then VADD.
OBJDUMP="$LLVM_BIN/llvm-objdump"
fma_pattern() {
    case "$(base_of "$1")" in
        cortex-m4f) printf '%s' '\bv(fma|fms|fnma|fnms)\.f' ;;
        aarch64) printf '%s' '\b(fmadd|fmsub|fnmadd|fnmsub|fmla|fmls)\b' ;;
        riscv64) printf '%s' '\bf(n?m(add|sub))\.[sd]\b' ;;
        s390x) printf '%s' '\b(ma[ed]br?|ms[ed]br?|[vw]fn?m[as][sd]?b?)\b' ;;
        ppc64le) printf '%s' '\b(f(n?m(add|sub))s?|xs(n?m(add|sub))[am][sd]p|xv(n?m(add|sub))[am][sd]p)\b' ;;
        i686) printf '%s' '\bv?f(n?m(add|sub))[0-9]{3}' ;;
        x86_64) printf '%s' '\bv?f(n?m(add|sub))[0-9]{3}' ;;
    esac
}
for p in "${profiles[@]}"; do
    mapfile -t cols < <(columns_of "$p")
    for c in "${cols[@]}"; do
        pat="$(fma_pattern "$c")"; [[ -n $pat ]] || continue
        bin="$(bin_of "$c" "$p")"
        [[ -f $bin ]] || continue
        n="$("$OBJDUMP" -d --no-show-raw-insn "$bin" | grep -cE "$pat" || true)"
        if ((n > 0)); then
            note "FUSED MULTIPLY-ADD: $n instructions matching /$pat/ in $c ($p)"
            failures+=("fma $c $p")
        fi
    done
done

# --- core test suite under qemu-aarch64 -----------------------------------------------------------
if ((core_tests)); then
    note "core tests: cargo test --target aarch64-unknown-linux-gnu (lib + tests) under qemu-aarch64"
    if (cd "$ROOT" && cargo test -p smolpbd --lib --tests --target aarch64-unknown-linux-gnu) \
        >"$OUT/core-tests-aarch64.log" 2>&1; then
        note "core tests on aarch64: $(grep -E '^test result' "$OUT/core-tests-aarch64.log" | tr '\n' ' ')"
    else
        tail -30 "$OUT/core-tests-aarch64.log" >&2; failures+=("core tests aarch64")
    fi
fi

# --- matrix ---------------------------------------------------------------------------------------
set +e
compare "$spec" "$update_footprint" "${#failures[@]}"
rc=$?
for f in "${failures[@]}"; do note "failed: $f"; done
note "total $((SECONDS - start_all)) s"
exit "$rc"
