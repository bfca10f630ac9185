#!/usr/bin/env bash
# Same bits everywhere (issue 7): builds the scene runner for every target, runs it, and prints a
# matrix target x scene x scalar. Every target's hash sequence (frames 60, 120, ..., last) must
# equal the x86_64 reference, and every final hash must equal its golden constant where one is
# recorded (smolpbd::scenes::golden). Also checks firmware footprint against firmware/footprint.txt
# and that every lock file pins the same libm as the root Cargo.lock.
#
# usage: scripts/target-matrix.sh [options]
#   --targets LIST      comma-separated subset of: x86_64,aarch64,wasm32,cortex-m4f,cortex-m0,riscv32
#                       (default: all; x86_64 is always run, it is the reference)
#   --profile P         release (default), dev, or both (dev = debug assertions + overflow checks)
#   --core-tests        also run the core crate's `cargo test` (lib + tests) under qemu-aarch64
#   --update-footprint  rewrite firmware/footprint.txt from this build instead of checking it
#   --timeout SECS      per run (default 900)
#   -h, --help          this text
#
# Needs (scripts/install-tools.sh installs all of it, as root, on Debian 12):
#   x86_64      the host toolchain
#   aarch64     rustup target aarch64-unknown-linux-gnu; apt gcc-aarch64-linux-gnu (linker and
#               /usr/aarch64-linux-gnu sysroot); apt qemu-user (qemu-aarch64)
#   wasm32      rustup target wasm32-unknown-unknown; node >= 18
#   cortex-m4f  rustup target thumbv7em-none-eabihf; qemu-system-arm (mps2-an386) in .tools/qemu
#   cortex-m0   rustup target thumbv6m-none-eabi; qemu-system-arm (mps2-an385) in .tools/qemu
#   riscv32     rustup target riscv32imac-unknown-none-elf; qemu-system-riscv32 (virt) in .tools/qemu
#   footprint   rustup component llvm-tools (llvm-size)
# Output of each run: out/targets/<target>.<profile>.txt (line format: firmware/README.md).
# The crates' own Cargo.lock files are updated by the build when the core's dependencies change:
# commit them (the libm pin check compares each with the root Cargo.lock).
# Exit status: 0 all equal; 1 a mismatch, difference, error, failed build/run or footprint growth.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ALL_TARGETS=(x86_64 aarch64 wasm32 cortex-m4f cortex-m0 riscv32)
targets=("${ALL_TARGETS[@]}")
profiles=(release)
core_tests=0
update_footprint=0
timeout_s=900

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
while (($#)); do
    case "$1" in
        --targets) IFS=, read -r -a targets <<<"$2"; shift 2 ;;
        --profile) case "$2" in release|dev) profiles=("$2") ;; both) profiles=(release dev) ;;
                   *) echo "target-matrix: --profile release|dev|both" >&2; exit 2 ;; esac; shift 2 ;;
        --core-tests) core_tests=1; shift ;;
        --update-footprint) update_footprint=1; shift ;;
        --timeout) timeout_s="$2"; shift 2 ;;
        -h|--help) usage; exit 0 ;;
        *) echo "target-matrix: unknown option $1 (see --help)" >&2; exit 2 ;;
    esac
done
for t in "${targets[@]}"; do
    [[ " ${ALL_TARGETS[*]} " == *" $t "* ]] || { echo "target-matrix: unknown target $t" >&2; exit 2; }
done
[[ " ${targets[*]} " == *" x86_64 "* ]] || targets=(x86_64 "${targets[@]}")

OUT="$ROOT/out/targets"
mkdir -p "$OUT"
rm -f "$OUT"/*.txt "$OUT"/*.rc "$OUT"/*.size
# One target dir for all the crates (each is its own workspace; cargo keeps triples apart).
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}/matrix"
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUNNER="qemu-aarch64 -L /usr/aarch64-linux-gnu"
LLVM_SIZE="$(rustc --print sysroot)/lib/rustlib/x86_64-unknown-linux-gnu/bin/llvm-size"
failures=()
start_all=$SECONDS

note() { echo "target-matrix: $*" >&2; }
profile_dir() { [[ $1 == dev ]] && echo debug || echo release; }
profile_flag() { [[ $1 == dev ]] && echo "" || echo "--release"; }

# crate dir, triple, binary name for each target
crate_of() { case "$1" in x86_64|aarch64) echo firmware/host ;; wasm32) echo wasm ;; *) echo "firmware/$1" ;; esac; }
triple_of() {
    case "$1" in
        x86_64) echo x86_64-unknown-linux-gnu ;; aarch64) echo aarch64-unknown-linux-gnu ;;
        wasm32) echo wasm32-unknown-unknown ;; cortex-m4f) echo thumbv7em-none-eabihf ;;
        cortex-m0) echo thumbv6m-none-eabi ;; riscv32) echo riscv32imac-unknown-none-elf ;;
    esac
}
bin_of() { case "$1" in x86_64|aarch64) echo smolpbd-fw-host ;; wasm32) echo smolpbd_wasm.wasm ;; *) echo "smolpbd-fw-$1" ;; esac; }

build() { # target profile -> 0/1
    local t="$1" p="$2" crate triple log
    crate="$(crate_of "$t")"; triple="$(triple_of "$t")"; log="$OUT/$t.$p.build.log"
    # shellcheck disable=SC2046
    if ! (cd "$ROOT/$crate" && cargo build $(profile_flag "$p") --target "$triple") >"$log" 2>&1; then
        tail -30 "$log" >&2; note "BUILD FAILED: $t ($p), log $log"; return 1
    fi
}

run() { # target profile -> writes $OUT/$t.$p.txt and .rc
    local t="$1" p="$2" triple bin rc=0 crate
    triple="$(triple_of "$t")"; crate="$(crate_of "$t")"
    bin="$CARGO_TARGET_DIR/$triple/$(profile_dir "$p")/$(bin_of "$t")"
    local cmd
    case "$t" in
        x86_64)  cmd=("$bin" x86_64) ;;
        aarch64) cmd=(qemu-aarch64 -L /usr/aarch64-linux-gnu "$bin" aarch64) ;;
        wasm32)  cmd=(node "$ROOT/wasm/run.mjs" "$bin") ;;
        *)       # the runner of the crate's .cargo/config.toml, so there is one source of truth
                 local runner
                 runner="$(sed -n 's/^runner = "\(.*\)"$/\1/p' "$ROOT/$crate/.cargo/config.toml")"
                 read -r -a cmd <<<"$runner"; cmd[0]="$ROOT/$crate/${cmd[0]}"; cmd+=("$bin") ;;
    esac
    local t0=$SECONDS
    timeout "$timeout_s" "${cmd[@]}" >"$OUT/$t.$p.txt" 2>"$OUT/$t.$p.stderr" </dev/null || rc=$?
    echo "$rc" >"$OUT/$t.$p.rc"
    note "ran $t ($p): exit $rc, $((SECONDS - t0)) s, $(grep -c '^hash ' "$OUT/$t.$p.txt" || true) hash lines"
    ((rc == 124)) && note "TIMEOUT after ${timeout_s}s: $t ($p)"
    return 0
}

# --- build and run ------------------------------------------------------------------------------
for p in "${profiles[@]}"; do
    for t in "${targets[@]}"; do
        note "build $t ($p)"
        if build "$t" "$p"; then run "$t" "$p"; else echo 1 >"$OUT/$t.$p.rc"; : >"$OUT/$t.$p.txt"; failures+=("build $t $p"); fi
    done
done

# --- libm pin (checked after the builds, which may have updated the lock files) ---------------
libm_of() { awk '/^name = "libm"$/{getline; print $3; exit}' "$1" | tr -d '"'; }
root_libm="$(libm_of "$ROOT/Cargo.lock")"
for lock in "$ROOT"/firmware/*/Cargo.lock "$ROOT"/wasm/Cargo.lock; do
    [[ -f $lock ]] || continue
    l="$(libm_of "$lock")"
    if [[ -n $l && $l != "$root_libm" ]]; then
        note "LIBM PIN DIFFERS: ${lock#"$ROOT"/} has libm $l, Cargo.lock has $root_libm"
        failures+=("libm pin ${lock#"$ROOT"/}")
    fi
done

# --- footprint (release builds of the bare-metal firmware and the wasm module) -------------------
if [[ " ${profiles[*]} " == *" release "* ]]; then
    for t in "${targets[@]}"; do
        case "$t" in x86_64|aarch64) continue ;; esac
        bin="$CARGO_TARGET_DIR/$(triple_of "$t")/release/$(bin_of "$t")"
        [[ -f $bin ]] || continue
        if [[ $t == wasm32 ]]; then
            echo "$t $(stat -c %s "$bin") 0 0" >"$OUT/$t.size"   # whole module as "text"
        else
            # sysv sections: text = what is loaded and read-only (vectors, code, rodata, eh_frame),
            # data = .data/.sdata, bss = .bss/.sbss/.uninit. Not counted: riscv-rt's .stack and
            # .heap (NOLOAD placeholders for "the rest of RAM"), debug info and attributes.
            "$LLVM_SIZE" -A "$bin" | awk -v t="$t" '
                NR <= 2 || $1 == "Total" || NF < 3 { next }
                $1 ~ /^\.(debug|comment|ARM\.attributes|riscv\.attributes|stack|heap)/ { next }
                $1 ~ /^\.(s?data)/ { d += $2; next }
                $1 ~ /^\.(s?bss|uninit)/ { b += $2; next }
                { x += $2 }
                END { print t, x + 0, d + 0, b + 0 }' >"$OUT/$t.size"
        fi
    done
fi

# --- no fused multiply-add in the machine code (DETERMINISM.md: "No fused multiply-add") --------
# VMLA/VMLS (Cortex-M4F) are not fused: they round the product, like VMUL then VADD.
OBJDUMP="$(rustc --print sysroot)/lib/rustlib/x86_64-unknown-linux-gnu/bin/llvm-objdump"
fma_pattern() {
    case "$1" in
        cortex-m4f) printf '%s' '\bv(fma|fms|fnma|fnms)\.f' ;;
        aarch64) printf '%s' '\b(fmadd|fmsub|fnmadd|fnmsub|fmla|fmls)\b' ;;
        x86_64) printf '%s' '\bv?f(n?m(add|sub))[0-9]{3}' ;;
    esac
}
for p in "${profiles[@]}"; do
    for t in "${targets[@]}"; do
        pat="$(fma_pattern "$t")"; [[ -n $pat ]] || continue
        bin="$CARGO_TARGET_DIR/$(triple_of "$t")/$(profile_dir "$p")/$(bin_of "$t")"
        [[ -f $bin ]] || continue
        n="$("$OBJDUMP" -d --no-show-raw-insn "$bin" | grep -cE "$pat" || true)"
        if ((n > 0)); then
            note "FUSED MULTIPLY-ADD: $n instructions matching /$pat/ in $t ($p)"
            failures+=("fma $t $p")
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
python3 - "$OUT" "$ROOT/firmware/footprint.txt" "$update_footprint" "${#failures[@]}" \
         "$(IFS=,; echo "${profiles[*]}")" "$(IFS=,; echo "${targets[*]}")" <<'PY'
import os, sys
out, fp_path, update_fp, prior_failures, profiles, targets = sys.argv[1:7]
profiles, targets = profiles.split(','), targets.split(',')
bad = int(prior_failures)

def parse(path):
    """-> (runs, done, errors): runs[(scene, scalar)] = {'hashes': [(frame, hex)], 'result': ..., 'skip': ...}"""
    runs, done, errors = {}, None, []
    for line in open(path, errors='replace'):
        f = line.split()
        if not f: continue
        k = f[0]
        if k in ('hash', 'result', 'skip', 'error', 'stack') and len(f) >= 3 and f[1] != '-':
            r = runs.setdefault((f[1], f[2]), {'hashes': [], 'result': None, 'skip': None, 'error': None})
            if k == 'hash': r['hashes'].append((int(f[3]), f[4]))
            elif k == 'result': r['result'] = f[3:]
            elif k == 'skip': r['skip'] = ' '.join(f[3:])
            elif k == 'error': r['error'] = ' '.join(f[3:])
        elif k == 'error' or k == 'panic': errors.append(line.strip())
        elif k == 'done': done = int(f[1])
    return runs, done, errors

refs = {}
for p in profiles:
    data = {}
    for t in targets:
        path = os.path.join(out, f'{t}.{p}.txt')
        rc = int(open(os.path.join(out, f'{t}.{p}.rc')).read().strip() or 1)
        runs, done, errors = parse(path) if os.path.exists(path) else ({}, None, [])
        data[t] = (rc, runs, done, errors)
        if done is None:
            print(f'{t} ({p}): no "done" line (exit {rc}); last lines of {path}:')
            os.system(f"tail -5 '{path}' '{path[:-4]}.stderr' 2>/dev/null")
            bad += 1
        for e in errors:
            print(f'{t} ({p}): {e}'); bad += 1
        if done is not None and (rc != 0) != (done != 0):
            print(f'{t} ({p}): exit status {rc} disagrees with "done {done}"'); bad += 1
    ref = data['x86_64'][1]
    refs[p] = ref
    keys = sorted({k for t in targets for k in data[t][1]}, key=lambda k: [list(ref).index(k) if k in ref else 999, k])
    w = max([10] + [len(t) for t in targets])
    print(f'\nprofile {p}: hash sequence vs x86_64, final hash vs golden '
          '(ok = golden matches; same = equal to x86_64, no golden recorded)')
    print(f'{"scene":<12} {"scalar":<7} ' + ' '.join(f'{t:<{w}}' for t in targets) + '  final (x86_64)')
    for key in keys:
        cells, final = [], '-'
        rr = ref.get(key)
        if rr and rr['result']: final = rr['result'][2]
        for t in targets:
            r = data[t][1].get(key)
            if r is None: c = 'missing'; bad += 1
            elif r['skip'] is not None: c = 'skip'
            elif r['error'] is not None: c = 'ERROR'; bad += 1; print(f'{t} {key}: error {r["error"]}')
            elif r['result'] is None: c = 'noresult'; bad += 1
            else:
                verdict = r['result'][0]
                diff = None
                if rr is not None and rr['result'] is not None and t != 'x86_64':
                    a, b = dict(rr['hashes']), dict(r['hashes'])
                    for fr in sorted(set(a) | set(b)):
                        if a.get(fr) != b.get(fr): diff = fr; break
                if verdict == 'mismatch': c = 'MISMATCH'; bad += 1
                elif diff is not None: c = f'DIFF@{diff}'; bad += 1
                elif verdict == 'ok': c = 'ok'
                else: c = 'same'
            cells.append(c)
        print(f'{key[0]:<12} {key[1]:<7} ' + ' '.join(f'{c:<{w}}' for c in cells) + f'  {final}')
    skips = sorted({(t, k, data[t][1][k]['skip']) for t in targets for k in data[t][1] if data[t][1][k]['skip']})
    reasons = sorted({s[2] for s in skips})
    for why in reasons:
        print(f'  skip: {why} ({sum(1 for s in skips if s[2] == why)} cells)')

# debug and release must agree too (the contract covers both profiles)
if len(refs) == 2:
    a, b = refs['release'], refs['dev']
    differ = [k for k in sorted(set(a) & set(b)) if a[k]['hashes'] != b[k]['hashes']]
    for key in differ:
        print(f'x86_64 {key[0]} {key[1]}: dev and release hash sequences differ')
    bad += len(differ)
    print('\nx86_64 dev vs release: ' + ('identical' if not differ else f'{len(differ)} differ'))

# footprint: text and static RAM (data + bss); fail on > 10 % growth (with 64 bytes of slack
# so tiny sections do not trip it)
sizes = {}
for t in targets:
    f = os.path.join(out, f'{t}.size')
    if os.path.exists(f):
        n, text, data_, bss = open(f).read().split()
        sizes[n] = (int(text), int(data_), int(bss))
if sizes:
    old = {}
    if os.path.exists(fp_path):
        for line in open(fp_path):
            f = line.split()
            if f and not f[0].startswith('#'): old[f[0]] = tuple(map(int, f[1:4]))
    print('\nfootprint (bytes; llvm-size -A of the release ELF, wasm32 = .wasm file size)')
    print(f'{"target":<12} {"text":>8} {"data":>7} {"bss":>7}   checked-in text/data/bss')
    for t, (text, d, b) in sizes.items():
        o = old.get(t)
        verdict = ''
        if o and update_fp != '1':
            grew = [(name, new, was) for name, new, was in (('text', text, o[0]), ('ram', d + b, o[1] + o[2]))
                    if new > was * 1.10 and new - was > 64]
            if grew:
                verdict = '  GREW >10%: ' + ', '.join(f'{n} {w}->{v}' for n, v, w in grew); bad += 1
        elif not o and update_fp != '1':
            verdict = '  (not in footprint.txt: run with --update-footprint)'
        ostr = '/'.join(map(str, o)) if o else '-'
        print(f'{t:<12} {text:>8} {d:>7} {b:>7}   {ostr}{verdict}')
    if update_fp == '1':
        old.update(sizes)
        with open(fp_path, 'w') as fh:
            fh.write('# Firmware footprint in bytes: target text data bss. Written by\n'
                     '# `scripts/target-matrix.sh --update-footprint` (llvm-size -A of the release ELF, sections summed;\n'
                     '# wasm32: the .wasm file size as text). The matrix fails if text or data+bss grows by\n'
                     '# more than 10 % (and 64 bytes): update this file in the commit that explains why.\n')
            for t in sorted(old): fh.write(f'{t} {old[t][0]} {old[t][1]} {old[t][2]}\n')
        print(f'wrote {fp_path}')
print(f'\n{"PASS" if bad == 0 else "FAIL"}: {bad} problem(s)')
sys.exit(0 if bad == 0 else 1)
PY
rc=$?
for f in "${failures[@]}"; do note "failed: $f"; done
note "total $((SECONDS - start_all)) s"
exit "$rc"
