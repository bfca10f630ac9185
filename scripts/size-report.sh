#!/usr/bin/env bash
# Size report of firmware images: what each image's code and static RAM are made of, and how many
# copies of the solver's entry points it links.
#
# usage: scripts/size-report.sh [options] [IMAGE...]
#   IMAGE...        ELF files or .wasm modules to report on (any build, any target)
#   --build         build the standard set and report on it: the release images of
#                   scripts/target-matrix.sh, with its commands, features and profiles, each in a
#                   target dir of its own under target/size-report/ (cargo rebuilds only what is
#                   stale; the matrix's own target/matrix/ is never touched):
#                     cortex-m4f     firmware/cortex-m4f, thumbv7em-none-eabihf, every scene x 3 scalars
#                     cortex-m4f-cc  the same with --no-default-features --features chain-cloth (the
#                                    32 KiB flash budget build: chain + cloth in f32, opt-level "s")
#                     riscv32        firmware/riscv32, riscv32imac-unknown-none-elf, every scene x 3 scalars
#                     cortex-m0      firmware/cortex-m0, thumbv6m-none-eabi, every scene in f32 + Q16.16
#                     cortex-m0-q32  firmware/cortex-m0, every scene in Q32.32 (the second M0 image)
#                     x86_64         firmware/host, x86_64-unknown-linux-gnu, every scene x 3 scalars
#   --matrix        report on the same set as scripts/target-matrix.sh built it into target/matrix/
#                   (no build; images it has not built are skipped with a note)
#   --only LIST     comma-separated subset of the standard set (with --build or --matrix)
#   --ci-prefix     the bare-metal images with feature ci-prefix (what CI builds and measures),
#                   with --build or --matrix (the matrix's --ci-prefix dirs)
#   --jobs N        with --build: up to N cargo builds at once (default 2, the machine's cores)
#   --check         exit 1 if an image links more than one copy of the solver's step per scalar
#                   and kind: at most one step::<false> (particle-only worlds) and one
#                   step::<true> (worlds with body or joint capacity) per scalar, so at most 2 per
#                   scalar. 0 (inlined into its only caller) is fine; a copy inlined into two
#                   callers is two copies. Copies whose scalar cannot be read (no debug info, legacy
#                   symbols) are only held to 6 in all (2 for each of 3 scalars).
#   --verbose       also list every copy counted (its name and bytes, or where it was inlined)
#   -h, --help      this text
#
# For each image it prints:
#   - text (code + read-only data: the flash image), data and bss: llvm-size -A, summed with the
#     matrix's footprint rules (debug info, attributes and riscv-rt's NOLOAD .stack/.heap not counted);
#   - bytes per crate: the symbol sizes of llvm-nm --print-size, grouped by the first path segment
#     of the demangled Rust name (smolpbd, smolpbd_targets, core, libm, compiler_builtins, ...;
#     `<T as Trait>::f` counts for T's crate, or Trait's when T is a primitive; `other` = symbols that
#     are not mangled Rust: memcpy, the vector table, #[no_mangle] exports, anonymous constants);
#   - entry point -> copies, per scalar (f32, Q16 = Q16.16, Q32 = Q32.32):
#       step                 a smolpbd path whose last segment is `step`, other than World's
#                            (today `Core<R>::step::<RIGID>`), one row per RIGID (true/false)
#       World::step          the public method, one per world type (it sets up the world's views
#                            and calls the solver), not checked; when an image has no step below it
#                            (the solver before it moved into Core), World::step is the solver:
#                            its rows then count per scalar and RIGID (B > 0 or J > 0) and are checked
#       Broadphase::pairs, body::pair::project, body::pair::generate, collision::contact::generate
#       write_state / read_state (world)   Core's or World's (the whole state stream)
#       write_state / read_state (parts)   every other smolpbd ...::write_state / read_state
#     copies = out-of-line symbols (distinct names after demangling, the legacy hash `::h<16 hex>`
#     removed, generic arguments kept) + inlined copies (DW_TAG_inlined_subroutine in the debug info).
#
# Generic arguments: the default (legacy) symbol mangling drops them (`...Core<R>>::step::h1234`):
# they come from the debug info then, whose DW_AT_name carries them (`step<f32, false>`,
# `step<smolpbd::fixed::Q16, true>`; the firmware has debug = 2, the host debug = 1, both enough).
# Images built with -C symbol-mangling-version=v0 carry them in the symbol itself
# (`<smolpbd::engine::Core<f32>>::step::<false>`). An image with neither (the .wasm module: a name
# section, no debug info) has its copies counted by symbol hash, scalar `?`, inlined copies unseen;
# a module without a name section (or a stripped ELF) gets no per-crate bytes and no copy count.
#
# Tools: llvm-nm and llvm-size of rustup's llvm-tools component ($(rustc --print sysroot)/lib/
# rustlib/<host>/bin), else /usr/bin or PATH; llvm-dwarfdump from the same places (llvm-tools does
# not ship it; Debian's llvm package does; without it: no generic arguments from debug info, no
# inlined copies). python3.
# Exit status: 0 ok; 1 a failed --check, a failed build or an unreadable image; 2 usage.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ALL_COLUMNS=(cortex-m4f cortex-m4f-cc riscv32 cortex-m0 cortex-m0-q32 x86_64)
build=0
matrix=0
check=0
verbose=0
ci_prefix=0
jobs=2
columns=("${ALL_COLUMNS[@]}")
images=()

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
note() { echo "size-report: $*" >&2; }
while (($#)); do
    case "$1" in
        --build) build=1; shift ;;
        --matrix) matrix=1; shift ;;
        --only) IFS=, read -r -a columns <<<"${2:-}"; shift 2 ;;
        --ci-prefix) ci_prefix=1; shift ;;
        --jobs) jobs="${2:-}"; shift 2
                [[ $jobs =~ ^[1-9][0-9]*$ ]] || { note "--jobs N: N >= 1"; exit 2; } ;;
        --check) check=1; shift ;;
        --verbose) verbose=1; shift ;;
        -h|--help) usage; exit 0 ;;
        --) shift; images+=("$@"); break ;;
        -*) note "unknown option $1 (see --help)"; exit 2 ;;
        *) images+=("$1"); shift ;;
    esac
done
((build && matrix)) && { note "--build and --matrix exclude each other (--matrix only reads)"; exit 2; }
for c in "${columns[@]}"; do
    [[ " ${ALL_COLUMNS[*]} " == *" $c "* ]] || { note "unknown image $c (--only: ${ALL_COLUMNS[*]})"; exit 2; }
done
if ((!build && !matrix && ${#images[@]} == 0)); then usage >&2; exit 2; fi

# --- tools ---------------------------------------------------------------------------------------
HOST="$(rustc -vV 2>/dev/null | sed -n 's/^host: //p')"
RUSTUP_BIN="$(rustc --print sysroot 2>/dev/null)/lib/rustlib/${HOST:-x86_64-unknown-linux-gnu}/bin"
tool() { # name -> path (rustup llvm-tools, /usr/bin, PATH, PATH with a version suffix)
    local t="$1" v
    if [[ -x $RUSTUP_BIN/$t ]]; then echo "$RUSTUP_BIN/$t"; return; fi
    if [[ -x /usr/bin/$t ]]; then echo "/usr/bin/$t"; return; fi
    if command -v "$t" >/dev/null; then command -v "$t"; return; fi
    for v in 20 19 18 17 16 15 14; do
        if command -v "$t-$v" >/dev/null; then command -v "$t-$v"; return; fi
    done
}
NM="$(tool llvm-nm)"; SIZE="$(tool llvm-size)"; DWARFDUMP="$(tool llvm-dwarfdump)"
[[ -n $NM && -n $SIZE ]] || { note "needs llvm-nm and llvm-size (rustup component add llvm-tools)"; exit 1; }
command -v python3 >/dev/null || { note "needs python3"; exit 1; }
[[ -n $DWARFDUMP ]] || note "no llvm-dwarfdump: generic arguments only from v0-mangled symbols, no inlined copies"

# --- the standard set: the matrix's columns, commands, target dirs ---------------------------------
# (scripts/target-matrix.sh: base_of, features_of, no_default_of, tdir_of, crate_of, triple_of)
base_of() { case "$1" in cortex-m4f-cc) echo cortex-m4f ;; cortex-m0-q32) echo cortex-m0 ;; *) echo "$1" ;; esac; }
is_bare() { [[ $1 != x86_64 ]]; }
features_of() {
    local f=""
    case "$1" in
        cortex-m4f-cc) f=chain-cloth ;;
        cortex-m0) f=smolpbd-targets/all-scenes,smolpbd-targets/scalar-f32,smolpbd-targets/scalar-q16 ;;
        cortex-m0-q32) f=smolpbd-targets/all-scenes,smolpbd-targets/scalar-q32 ;;
    esac
    if ((ci_prefix)) && is_bare "$1"; then f="${f:+$f,}ci-prefix"; fi
    echo "$f"
}
no_default_of() { case "$1" in cortex-m4f-cc|cortex-m0|cortex-m0-q32) echo --no-default-features ;; esac; }
crate_of() { case "$1" in x86_64) echo firmware/host ;; *) echo "firmware/$(base_of "$1")" ;; esac; }
triple_of() {
    case "$(base_of "$1")" in
        x86_64) echo x86_64-unknown-linux-gnu ;; cortex-m4f) echo thumbv7em-none-eabihf ;;
        cortex-m0) echo thumbv6m-none-eabi ;; riscv32) echo riscv32imac-unknown-none-elf ;;
    esac
}
bin_name_of() { case "$1" in x86_64) echo smolpbd-fw-host ;; *) echo "smolpbd-fw-$(base_of "$1")" ;; esac; }
if ((matrix)); then TDIR="${CARGO_TARGET_DIR:-$ROOT/target}/matrix"; else TDIR="${CARGO_TARGET_DIR:-$ROOT/target}/size-report"; fi
tdir_of() {
    local d="$TDIR/$(base_of "$1")"
    [[ $1 == "$(base_of "$1")" ]] || d+="/variant-$1"
    if ((ci_prefix)) && is_bare "$1"; then d+="/ci-prefix"; fi
    echo "$d"
}
bin_of() { echo "$(tdir_of "$1")/$(triple_of "$1")/release/$(bin_name_of "$1")"; }

failed_builds=()
if ((build)); then
    LOGS="$TDIR/logs"; mkdir -p "$LOGS"
    build_one() { # column -> 0/1, log in $LOGS/<column>.log
        local c="$1" feats t0=$SECONDS
        feats="$(features_of "$c")"
        # shellcheck disable=SC2046
        if (cd "$ROOT/$(crate_of "$c")" && CARGO_TARGET_DIR="$(tdir_of "$c")" cargo build --release \
                --target "$(triple_of "$c")" $(no_default_of "$c") ${feats:+--features "$feats"}) \
                >"$LOGS/$c.log" 2>&1; then
            note "built $c in $((SECONDS - t0)) s"
        else
            tail -20 "$LOGS/$c.log" >&2; note "BUILD FAILED: $c ($((SECONDS - t0)) s), log $LOGS/$c.log"
            return 1
        fi
    }
    t_build=$SECONDS
    note "building ${columns[*]} (up to $jobs at once, target dirs under ${TDIR#"$ROOT"/})"
    declare -A pid_of=()
    for c in "${columns[@]}"; do
        while (($(jobs -rp | wc -l) >= jobs)); do wait -n || true; done
        build_one "$c" & pid_of[$c]=$!
    done
    for c in "${columns[@]}"; do wait "${pid_of[$c]}" || failed_builds+=("$c"); done
    note "builds: $((SECONDS - t_build)) s wall"
fi

# --- the images: label, path ---------------------------------------------------------------------
list=()
if ((build || matrix)); then
    for c in "${columns[@]}"; do
        b="$(bin_of "$c")"
        label="$c"; if ((ci_prefix)) && is_bare "$c"; then label+=" (ci-prefix)"; fi
        if [[ " ${failed_builds[*]} " == *" $c "* ]]; then continue   # not the stale image of an older build
        elif [[ -f $b ]]; then list+=("$label" "$b")
        else note "no image for $c: ${b#"$ROOT"/} (not built)"; fi
    done
fi
for i in "${images[@]}"; do
    [[ -f $i ]] || { note "no such file: $i"; exit 1; }
    # a path in a matrix-style target dir is named after its column
    label="$(sed -nE 's#.*/(size-report|matrix)/([^/]+)/(variant-([^/]+)/)?(ci-prefix/)?[^/]+/[^/]+/[^/]+$#\2|\4|\5#p' <<<"$i")"
    if [[ -n $label ]]; then
        IFS='|' read -r base var ci <<<"$label"
        label="${var:-$base}${ci:+ (ci-prefix)}"
    else label="$(basename "$i")"; fi
    list+=("$label" "$i")
done
((${#list[@]})) || { note "nothing to report"; exit 1; }

set +e
SR_NM="$NM" SR_SIZE="$SIZE" SR_DWARFDUMP="$DWARFDUMP" SR_CHECK="$check" SR_VERBOSE="$verbose" SR_ROOT="$ROOT" \
python3 - "${list[@]}" <<'PY'
import os, re, subprocess, sys
from collections import defaultdict

NM, SIZE, DWARFDUMP = os.environ['SR_NM'], os.environ['SR_SIZE'], os.environ['SR_DWARFDUMP']
CHECK, VERBOSE, ROOT = os.environ['SR_CHECK'] == '1', os.environ['SR_VERBOSE'] == '1', os.environ['SR_ROOT']
argv = sys.argv[1:]
images = list(zip(argv[0::2], argv[1::2]))

_runs = {}
def run(cmd):
    """A tool's (status, stdout, stderr); each command runs once (prefetch runs them in parallel)."""
    key = tuple(cmd)
    if key not in _runs:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, errors='replace')
        _runs[key] = (p.returncode, p.stdout, p.stderr)
    return _runs[key]

# --- names -----------------------------------------------------------------------------------------
LEGACY_ESC = {'SP': '@', 'BP': '*', 'RF': '&', 'LT': '<', 'GT': '>', 'LP': '(', 'RP': ')', 'C': ','}
def unescape_legacy(s):
    """What rustc-demangle does to a legacy (_ZN) name that llvm-nm only Itanium-demangled."""
    if '$' not in s and '..' not in s:
        return s
    def esc(m):
        e = m.group(1)
        if e in LEGACY_ESC:
            return LEGACY_ESC[e]
        if re.fullmatch(r'u[0-9a-f]{2,6}', e):
            return chr(int(e[1:], 16))
        return m.group(0)
    s = re.sub(r'\$([A-Za-z0-9]+)\$', esc, s.replace('..', '::'))
    return re.sub(r'(^|::)_(?=[<&*(\[{])', r'\1', s)

HASH = re.compile(r'::h[0-9a-f]{16}$')
def is_rust(raw, dem):
    """A Rust symbol: legacy (_ZN...) or v0 (_R...) mangling that llvm-nm could demangle."""
    return dem != raw and re.match(r'_{1,2}(ZN|R[0-9]*[NICMXYB])', raw) is not None

def split_top(s, sep):
    """Split s at sep where no <>, (), [] is open ('->' is not a bracket)."""
    out, depth, i, start = [], 0, 0, 0
    while i < len(s):
        ch = s[i]
        if ch in '<([':
            depth += 1
        elif ch in '>)]' and not (ch == '>' and i > 0 and s[i - 1] == '-'):
            depth -= 1
        elif depth == 0 and s.startswith(sep, i):
            out.append(s[start:i]); i += len(sep); start = i; continue
        i += 1
    out.append(s[start:])
    return out

PRIMITIVE = re.compile(r'^(&|\*|\[|\(|dyn |fn|[iu](8|16|32|64|128|size)$|f(32|64)$|bool$|char$|str$|!$)')
def self_type(inner):
    """<T as Trait> / <impl T> / <impl Trait for T> / <T>: the type the code belongs to."""
    inner = inner.strip()
    if inner.startswith('impl '):
        inner = inner[5:]
        parts = split_top(inner, ' for ')
        inner = parts[-1]
    parts = split_top(inner, ' as ')
    t = parts[0].strip()
    if len(parts) > 1 and PRIMITIVE.match(t):
        t = parts[1].strip()          # <f32 as smolpbd::Real>::...: the trait's crate
    t = re.sub(r'^(&(mut )?|\*(const|mut) |dyn )', '', t)
    return t

def plain_path(name):
    """Path segments of a demangled Rust name without generic arguments:
    '<smolpbd::engine::Core<f32>>::step::<true>' -> ['smolpbd', 'engine', 'Core', 'step'];
    'smolpbd::step::<impl smolpbd::world::World<R,_>>::step' -> ['smolpbd', 'world', 'World', 'step']."""
    name = HASH.sub('', name)
    segs = split_top(name, '::')
    path = []
    for k, seg in enumerate(segs):
        seg = seg.strip()
        if seg.startswith('<') and seg.endswith('>'):
            inner = seg[1:-1]
            if k == 0 or inner.startswith('impl '):
                t = self_type(inner)
                path = plain_path(t) if not PRIMITIVE.match(t) else [t]
            continue                                   # else a turbofish: generic arguments
        lt = seg.find('<')
        path.append(seg[:lt] if lt >= 0 else seg)
    return [p for p in path if p]

def crate_of(raw, dem, name):
    """The first path segment. A name that starts with <T as Trait> / <T> / <impl ...> (v0 impl
    paths, legacy trait impls at a crate root): T's crate, or Trait's when T is a primitive."""
    if not is_rust(raw, dem):
        return 'other'
    n = HASH.sub('', name)
    for _ in range(8):
        if not n.startswith('<'):
            break
        inner = split_top(n, '::')[0]
        inner = inner[1:-1] if inner.endswith('>') else inner[1:]
        if inner.startswith('impl '):
            inner = split_top(inner[5:], ' for ')[-1]
        parts = split_top(inner, ' as ')
        t = re.sub(r'^(&(mut )?|\*(const|mut) |dyn )+', '', parts[0].strip())
        if '::' not in t:      # a primitive or a generic parameter (legacy: <&T as Display>)
            if len(parts) < 2:
                return 'core'  # inherent impls of the primitives: <u128>::isqrt, <[u8]>::copy_within
            t = re.sub(r'^(&(mut )?|\*(const|mut) |dyn )+', '', parts[1].strip())
        n = t
    m = re.match(r'[A-Za-z_][A-Za-z0-9_]*', n)
    return m.group(0) if m and '::' in n else 'other'

SCALARS = [('f32', re.compile(r'(?<![\w])f32\b')), ('Q16', re.compile(r'\bQ16\b|I16F16|FixedI32<')),
           ('Q32', re.compile(r'\bQ32\b|I32F32|FixedI64<')), ('f64', re.compile(r'(?<![\w])f64\b'))]
def scalar_of(name):
    best = None
    for s, rx in SCALARS:
        m = rx.search(name)
        if m and (best is None or m.start() < best[1]):
            best = (s, m.start())
    return best[0] if best else '?'

def generic_args(name, ident):
    """The arguments of the first ident<...> in name, split at the top level."""
    i = name.find(ident + '<')
    if i < 0:
        return None
    j, depth = i + len(ident), 0
    for k in range(j, len(name)):
        ch = name[k]
        if ch in '<([':
            depth += 1
        elif ch in '>)]' and not (ch == '>' and name[k - 1] == '-'):
            depth -= 1
            if depth == 0:
                return [a.strip() for a in split_top(name[j + 1:k], ',')]
    return None

def rigid_of_step(name):
    b = re.findall(r'\b(true|false)\b', name)
    return b[-1] if b else '?'

def rigid_of_world(name):
    """World<R, P, C, K, S, B, J, BK>: rigid when B or J > 0 (v0 leaves out trailing defaults)."""
    for ident in ('World', 'step'):
        a = generic_args(name, ident)
        if a and len(a) >= 5:
            try:
                b = int(a[5].rstrip('usize')) if len(a) > 5 else 0
                j = int(a[6].rstrip('usize')) if len(a) > 6 else 0
            except ValueError:
                return '?'
            return 'true' if b or j else 'false'
    return '?'

# The entry points: (row, kind, test on the path). kind: how --check groups step copies.
def _sm(p):
    return len(p) >= 2 and p[0] == 'smolpbd'
ENTRIES = [
    ('step', lambda p: _sm(p) and p[-1] == 'step' and p[-2] != 'World'),
    ('World::step', lambda p: _sm(p) and p[-1] == 'step' and p[-2] == 'World'),
    ('Broadphase::pairs', lambda p: _sm(p) and p[-1] == 'pairs' and p[-2].startswith('Broadphase')),
    ('body::pair::project', lambda p: _sm(p) and p[-3:] == ['body', 'pair', 'project']),
    ('body::pair::generate', lambda p: _sm(p) and p[-3:] == ['body', 'pair', 'generate']),
    ('collision::contact::generate', lambda p: _sm(p) and p[-3:] == ['collision', 'contact', 'generate']),
    ('write_state (world)', lambda p: _sm(p) and p[-1] == 'write_state' and p[-2] in ('Core', 'World')),
    ('write_state (parts)', lambda p: _sm(p) and p[-1] == 'write_state' and p[-2] not in ('Core', 'World')),
    ('read_state (world)', lambda p: _sm(p) and p[-1] == 'read_state' and p[-2] in ('Core', 'World')),
    ('read_state (parts)', lambda p: _sm(p) and p[-1] == 'read_state' and p[-2] not in ('Core', 'World')),
]
ENTRY_NAMES = '^(step|pairs|project|generate|write_state|read_state)(<.*)?$'
def entry_of(name):
    p = plain_path(name)
    for row, test in ENTRIES:
        if test(p):
            return row
    return None

# --- tools on one image ------------------------------------------------------------------------------
def sections(path):
    rc, out, err = run([SIZE, '-A', path])
    if rc != 0:
        return None, err.strip()
    secs = []
    for line in out.splitlines()[2:]:
        f = line.split()
        if len(f) >= 2 and f[0] != 'Total' and f[1].isdigit():
            secs.append((f[0], int(f[1])))
    return secs, ''

# the matrix's footprint rules (text = loaded read-only: vectors, code, rodata; data = .data/.sdata;
# bss = .bss/.sbss/.uninit; riscv-rt's NOLOAD .stack/.heap, debug info and attributes not counted),
# plus what a hosted ELF has (.tdata/.got/... are data, .tbss is bss, symbol tables not loaded)
SKIP = re.compile(r'^\.(debug|comment|ARM\.attributes|riscv\.attributes|stack|heap|symtab|strtab|shstrtab'
                  r'|gnu_debuglink|gnu_debugdata|relro_padding|note\.gnu\.gold-version)')
DATA = re.compile(r'^\.(s?data|tdata|got|dynamic|init_array|fini_array|preinit_array)')
BSS = re.compile(r'^\.(s?bss|tbss|uninit|noinit)')
def footprint(secs, wasm):
    t = d = b = 0
    for n, s in secs:
        if wasm:   # wasm sections: CODE is code, DATA the data segments, the rest of the module text
            if n == 'DATA': d += s
            elif n in ('name', 'producers', 'target_features') or n.startswith('.debug'): pass
            else: t += s
        elif SKIP.match(n): pass
        elif DATA.match(n): d += s
        elif BSS.match(n): b += s
        else: t += s
    return t, d, b

def nm(path, demangle):
    cmd = [NM, '--print-size', '--defined-only', '--no-sort'] + (['--demangle'] if demangle else []) + [path]
    rc, out, err = run(cmd)
    if rc != 0:
        return None, err.strip()
    syms = []
    for line in out.splitlines():
        f = line.split(None, 3)
        if len(f) == 4 and len(f[1]) == len(f[0]) and len(f[2]) == 1 and re.fullmatch(r'[0-9a-fA-F]+', f[1]):
            syms.append((int(f[0], 16), int(f[1], 16), f[2], f[3]))
        elif len(f) >= 3 and len(f[1]) == 1:
            syms.append((int(f[0], 16) if re.fullmatch(r'[0-9a-fA-F]+', f[0]) else 0, 0, f[1],
                         line.split(None, 2)[2]))
    return syms, err.strip()

def parse_attr(v):
    m = re.search(r'"(.*)"\)\s*$', v)
    return m.group(1) if m else None

def dwarf(path):
    """From llvm-dwarfdump: linkage name -> qualified name with generic arguments, and the inlined
    instances of the entry points (origin linkage name, linkage name of the function they are in)."""
    qual, inlined = {}, []
    if not DWARFDUMP:
        return None
    rc, out, err = run([DWARFDUMP, '--regex', '--name=' + ENTRY_NAMES, '--show-parents', path])
    if rc != 0:
        return None
    results, cur, last = [], None, None
    for line in out.splitlines():
        m = re.match(r'^0x[0-9a-f]+:(\s+)(DW_TAG_\w+|NULL)', line)
        if m:
            tag = m.group(2)[7:]
            if tag == 'compile_unit':
                cur = []; results.append(cur)
            last = {'tag': tag, 'attrs': {}}
            if cur is not None:
                cur.append(last)
            continue
        m = re.match(r'^\s+DW_AT_(\w+)\s+\((.*)$', line)
        if m and last is not None:
            last['attrs'][m.group(1)] = m.group(2)
    def linkage(die):
        a = die['attrs']
        for k in ('linkage_name', 'specification', 'abstract_origin'):
            if k in a:
                v = parse_attr(a[k])
                if v and not v.startswith(('step', 'pairs', 'project', 'generate', 'write_state', 'read_state')):
                    return v
        return None
    for chain in results:
        if len(chain) < 2:
            continue
        die, parents = chain[-1], chain[1:-1]
        if die['tag'] == 'subprogram' and 'name' in die['attrs'] and 'linkage_name' in die['attrs']:
            if all(p['tag'] in ('namespace', 'structure_type', 'enumeration_type', 'union_type') for p in parents):
                names = [parse_attr(p['attrs'].get('name', '')) or '' for p in parents]
                qual[parse_attr(die['attrs']['linkage_name'])] = '::'.join(names + [parse_attr(die['attrs']['name'])])
        elif die['tag'] == 'inlined_subroutine':
            origin = parse_attr(die['attrs'].get('abstract_origin', ''))
            inside = next((linkage(p) for p in reversed(parents) if p['tag'] == 'subprogram'), None)
            via = [parse_attr(p['attrs'].get('abstract_origin', '')) for p in parents if p['tag'] == 'inlined_subroutine']
            if origin:
                inlined.append((origin, inside, via))
    return qual, inlined

# --- one image ---------------------------------------------------------------------------------------
def fmt_n(n):
    return f'{n:,}'.replace(',', ' ')

def report(label, path):
    """Prints the report of one image; returns (problems, step copies by (scalar, kind))."""
    rel = os.path.relpath(path, ROOT) if os.path.abspath(path).startswith(ROOT + '/') else path
    print(f'\n== {label}: {rel}')
    with open(path, 'rb') as fh:
        magic = fh.read(4)
    wasm = magic == b'\0asm'
    secs, err = sections(path)
    if secs is None:
        print(f'  llvm-size cannot read it: {err}')
        return 1, None
    t, d, b = footprint(secs, wasm)
    has_debug = any(n.startswith('.debug_info') for n, _ in secs)
    print(f'  text {fmt_n(t)} B   data {fmt_n(d)} B   bss {fmt_n(b)} B   flash (text + data) {fmt_n(t + d)} B'
          f'   static RAM (data + bss) {fmt_n(d + b)} B' + (f'   file {fmt_n(os.path.getsize(path))} B' if wasm else ''))
    raw, err = nm(path, False)
    dem, err2 = nm(path, True)
    if raw is None or dem is None or len(raw) != len(dem):
        print(f'  llvm-nm cannot read its symbols: {err or err2 or "raw and demangled lists differ"}')
        return (1 if not wasm else 0), None
    sized = [(r, dm) for r, dm in zip(raw, dem) if r[1] > 0 and r[2].lower() in 'tdrbwvu']
    if wasm and not any(n == 'name' for n, _ in secs):
        print(f'  no name section (llvm-nm sees only the {len(sized)} exports): no bytes per crate, no copy count')
        return 0, None
    if not sized:
        print('  no symbols (stripped?): no bytes per crate, no copy count')
        return 0, None
    # bytes per crate (aliases at the same address and size counted once)
    per = defaultdict(lambda: [0, 0])
    seen = set()
    for r, dm in sized:
        key = (r[0], r[1])
        if key in seen:
            continue
        seen.add(key)
        name = unescape_legacy(dm[3]) if r[3].startswith(('_ZN', '__ZN')) else dm[3]
        per[crate_of(r[3], dm[3], name)][0 if r[2] in 'tTwW' else 1] += r[1]
    total = sum(c + x for c, x in per.values())
    print(f'  bytes per crate (llvm-nm symbol sizes; code + data = total):')
    for crate, (code, data) in sorted(per.items(), key=lambda kv: -sum(kv[1])):
        print(f'    {crate:<24} {fmt_n(code):>11} + {fmt_n(data):>9} = {fmt_n(code + data):>11}  {100 * (code + data) / max(total, 1):5.1f} %')
    print(f'    {"(all symbols)":<24} {"":>11}   {"":>9}   {fmt_n(total):>11}'
          f'  (text + data + bss not in a sized symbol: {fmt_n(max(t + d + b - total, 0))})')
    # names: v0 symbols carry the generic arguments, legacy ones get them from the debug info
    dw = dwarf(path) if has_debug else None
    qual, inl = dw if dw else ({}, [])
    legacy = any(r[3].startswith(('_ZN', '__ZN')) for r, _ in sized)
    def best(raw_name, dem_name=None):
        if re.match(r'_{1,2}R', raw_name) and dem_name:
            return dem_name, True
        if raw_name in qual:
            return qual[raw_name], True
        if dem_name is None:
            return None, False
        n = unescape_legacy(dem_name) if raw_name.startswith(('_ZN', '__ZN')) else dem_name
        return n, False
    demangled = {r[3]: dm[3] for r, dm in sized}
    rows = defaultdict(lambda: {'sym': {}, 'inl': []})
    unresolved = 0
    for r, dm in sized:
        if not is_rust(r[3], dm[3]) or r[2] not in 'tTwW':
            continue
        name, resolved = best(r[3], dm[3])
        row = entry_of(name)
        if row is None:
            continue
        key = HASH.sub('', name) if resolved else name
        if not resolved:
            unresolved += 1
        e = rows[row]['sym'].setdefault(key, {'bytes': 0, 'n': 0, 'addr': set()})
        if r[0] not in e['addr']:
            e['addr'].add(r[0]); e['bytes'] += r[1]; e['n'] += 1
    for origin, inside, via in inl:
        name, resolved = best(origin)
        if name is None:
            continue
        row = entry_of(name)
        if row is None:
            continue
        iname = None
        if inside:
            iname = HASH.sub('', best(inside, demangled.get(inside))[0] or inside)
        rows[row]['inl'].append((HASH.sub('', name), iname))
    # old form: no solver below World::step, so World<..>::step is the solver (one per world type)
    old_form = not rows['step']['sym'] and not rows['step']['inl'] and (rows['World::step']['sym'] or rows['World::step']['inl'])
    src = 'v0 symbols' if not legacy else ('debug info' if dw else 'legacy symbols: no generic arguments, scalar ?')
    print(f'  entry points (copies = out-of-line symbols + inlined copies; generic arguments from {src}):')
    scal = ['f32', 'Q16', 'Q32']
    for row in rows.values():
        for k in list(row['sym']) + [n for n, _ in row['inl']]:
            s = scalar_of(k)
            if s not in scal:
                scal.append(s)
    hdr = f'    {"entry point":<40} {"copies":>6} {"symbols":>7} {"inlined":>7}  ' + ' '.join(f'{s:>4}' for s in scal) + f' {"sym bytes":>9}'
    print(hdr)
    def line(label, syms, inls):
        per_s = defaultdict(int)
        for k in syms: per_s[scalar_of(k)] += 1
        for k, _ in inls: per_s[scalar_of(k)] += 1
        nbytes = sum(v['bytes'] for v in syms.values())
        cells = ' '.join(f'{(per_s[s] if per_s[s] else "-"):>4}' for s in scal)
        print(f'    {label:<40} {len(syms) + len(inls):>6} {len(syms):>7} {len(inls):>7}  {cells} {fmt_n(nbytes):>9}')
        if VERBOSE:
            for k, v in sorted(syms.items()):
                extra = f' ({v["n"]} local copies)' if v['n'] > 1 else ''
                print(f'        {fmt_n(v["bytes"]):>9} B  {k}{extra}')
            for k, inside in inls:
                print(f'        inlined    {k}  in {inside}')
    step_copies = defaultdict(list)
    kinds = [('false', 'particle-only worlds'), ('true', 'body/joint worlds'), ('?', 'kind unknown')]
    for row, _ in ENTRIES:
        syms, inls = rows[row]['sym'], rows[row]['inl']
        solver = row == 'step' or (row == 'World::step' and old_form)
        if solver:
            rk = rigid_of_step if row == 'step' else rigid_of_world
            for kind, what in kinds:
                ks = {k: v for k, v in syms.items() if rk(k) == kind}
                ki = [(k, i) for k, i in inls if rk(k) == kind]
                if kind == '?' and not ks and not ki:
                    continue
                if row == 'step' and old_form:
                    continue
                line(f'{"step" if row == "step" else "World::step"}::<{kind}> ({what})', ks, ki)
                for k in ks: step_copies[(scalar_of(k), kind)].append(k)
                for k, i in ki: step_copies[(scalar_of(k), kind)].append(f'{k} (inlined in {i})')
        elif row == 'World::step':
            line('World::step (per world type)', syms, inls)
        else:
            line(row, syms, inls)
    if old_form:
        print('    (no smolpbd step below World::step: World<..>::step is the solver, one per world type)')
    if unresolved and legacy and not dw:
        print(f'    ({unresolved} symbols without generic arguments: no debug info; counted by symbol hash,'
              ' inlined copies not seen)')
    return 0, step_copies

def prefetch(path):
    secs, _ = sections(path)
    nm(path, False); nm(path, True)
    if secs and any(n.startswith('.debug_info') for n, _ in secs):
        dwarf(path)
from concurrent.futures import ThreadPoolExecutor
with ThreadPoolExecutor(max_workers=2) as pool:
    list(pool.map(prefetch, [p for _, p in images]))

problems = 0
check_fail, unchecked = [], []
for label, path in images:
    p, step_copies = report(label, path)
    problems += p
    if not CHECK:
        continue
    if step_copies is None:
        print('  check: not possible (no symbol names)')
        unchecked.append(label)
        continue
    order = {s: i for i, s in enumerate(['f32', 'Q16', 'Q32', 'f64'])}
    bad = [(s, k, v) for (s, k), v in sorted(step_copies.items(), key=lambda kv: (order.get(kv[0][0], 9), kv[0]))
           if s != '?' and k != '?' and len(v) > 1]
    unknown = sum(len(v) for (s, k), v in step_copies.items() if s == '?' or k == '?')
    total = sum(len(v) for v in step_copies.values())
    for s, k, v in bad:
        check_fail.append(f'{label}: {len(v)} copies of step::<{k}> in {s} (at most 1):')
        check_fail.extend(f'    {x}' for x in v)
    if unknown:
        if total > 6:
            check_fail.append(f'{label}: {total} copies of step, {unknown} of unknown scalar or kind'
                              ' (more than 2 per scalar for any 3 scalars)')
        else:
            print(f'  check: {unknown} copies of step of unknown scalar or kind; {total} in all is within'
                  ' 2 per scalar for 3 scalars')
    known = total - unknown
    if not bad and known:
        print(f'  check: ok, at most one step::<false> and one step::<true> per scalar'
              + (f' ({known} copies of known scalar and kind)' if unknown else ''))
    elif not bad and not unknown:
        print('  check: ok, no out-of-line or inlined copy of step')

print()
if check_fail:
    print('size-report --check: FAIL, more than one copy of the solver\'s step per scalar and kind'
          ' (at most one step::<false> and one step::<true> per scalar):')
    for f in check_fail:
        print('  ' + f)
elif CHECK:
    n = len(images) - len(unchecked)
    print(f'size-report --check: PASS ({n} image{"s" if n != 1 else ""}: at most one step::<false> and one'
          ' step::<true> per scalar' + (f'; not checkable: {", ".join(unchecked)}' if unchecked else '') + ')')
sys.exit(1 if check_fail or problems else 0)
PY
rc=$?
set -e
if ((${#failed_builds[@]})); then note "failed builds: ${failed_builds[*]}"; rc=1; fi
exit "$rc"
