#!/usr/bin/env bash
# The web package (web/): builds its two wasm32 modules, checks their sizes, runs the node tests, the
# headless-Chromium test of the demo page and `npm pack`. CI runs `scripts/web.sh --install` then
# `scripts/web.sh` in the background beside the cross-target matrix.
#
#   scripts/web.sh --install   chromium (Debian package, as root), the npm dev dependencies
#                              (puppeteer-core, from web/package-lock.json), the wasm32 rustup target
#   scripts/web.sh --build     only build web/smolpbd.wasm and web/smolpbd-demo.wasm
#   scripts/web.sh             build, sizes, fmt/clippy of web/rust, type check of the .d.ts, node
#                              tests, browser test, npm pack
#   scripts/web.sh --bench     pyramid and cloth ms/frame: native x86_64 (the harness), node, Chromium
#   scripts/web.sh --sizes     the module's size for each set of scalars and C ABI classes
#
# Modules (web/rust, features in its Cargo.toml):
#   smolpbd.wasm       the package's: scenes and C ABI worlds in f32, Q16.16 and Q32.32; C ABI classes
#                      small, medium, rigid, mixed
#   smolpbd-demo.wasm  the demo page's: f32; the rigid class (the sandbox); within the
#                      page's budget of 400 000 B, 150 000 B gzip (checked here)
# Screenshots and the packed tarball go to out/web/ (git-ignored).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
OUT=$ROOT/out/web
mode=${1:-test}
t0=$(date +%s)
say() { printf '[web.sh t=%ss] %s\n' "$(( $(date +%s) - t0 ))" "$*"; }

install() {
    if ! command -v chromium >/dev/null; then
        [[ $(id -u) == 0 ]] || { echo "web.sh: chromium missing; run --install as root (apt-get)" >&2; exit 1; }
        say "apt-get install chromium"
        # Another apt job may hold the lock (CI installs the cross tools at the same time): wait.
        apt-get -o DPkg::Lock::Timeout=900 update -qq
        DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=900 install -y -qq chromium >/dev/null
    fi
    say "chromium: $(chromium --version 2>/dev/null | head -1)"
    (cd web && npm ci --no-audit --no-fund --loglevel=error)
    rustup target add wasm32-unknown-unknown >/dev/null 2>&1 || true
    say "installed"
}

build() {
    ( cd web/rust
      cargo build --release --locked -q
      cp target/wasm32-unknown-unknown/release/smolpbd_web.wasm ../smolpbd.wasm
      cargo build --release --locked -q --no-default-features --features class-rigid
      cp target/wasm32-unknown-unknown/release/smolpbd_web.wasm ../smolpbd-demo.wasm )
    for m in smolpbd smolpbd-demo; do
        say "size web/$m.wasm: $(stat -c %s "web/$m.wasm") B, gzip -9 $(gzip -9c "web/$m.wasm" | wc -c) B"
    done
    local raw gz
    raw=$(stat -c %s web/smolpbd-demo.wasm)
    gz=$(gzip -9c web/smolpbd-demo.wasm | wc -c)
    if ((raw > 400000 || gz > 150000)); then
        echo "web.sh: smolpbd-demo.wasm is $raw B ($gz B gzip), over the budget of 400000 B (150000 B gzip)" >&2
        exit 1
    fi
}

case $mode in
--install) install ;;
--build) build ;;
--sizes)
    # (built into their own target dir, so that the modules of --build stay as they are)
    echo "| scalars (scenes and C ABI worlds) | C ABI classes | .wasm bytes | gzip -9 bytes |"
    echo "|---|---|---:|---:|"
    for scalars in "" q16 q16,q32; do
        for classes in class-rigid class-small,class-medium,class-rigid,class-mixed; do
            (cd web/rust && CARGO_TARGET_DIR=target/sizes cargo build --release --locked -q --no-default-features \
                --features "${scalars:+$scalars,}$classes")
            m=web/rust/target/sizes/wasm32-unknown-unknown/release/smolpbd_web.wasm
            sc="f32${scalars:+,$scalars}"; cl=${classes//class-/}
            echo "| ${sc//,/ + } | ${cl//,/ + } | $(stat -c %s $m) | $(gzip -9c $m | wc -c) |"
        done
    done
    ;;
--bench)
    build
    [[ -x target/release/smolpbd-harness ]] || cargo build --release -q -p smolpbd-harness
    node web/bench.mjs
    ;;
test)
    mkdir -p "$OUT"
    say "build"
    build
    say "fmt and clippy of web/rust"
    (cd web/rust && cargo fmt --check && cargo clippy --release --locked -q -- -D warnings)
    say "type check of smolpbd.d.ts (tsc --strict on web/test/types.ts)"
    (cd web && node_modules/.bin/tsc --noEmit --strict --target es2022 --module nodenext --moduleResolution nodenext test/types.ts)
    say "node tests (node --test web/test/api.test.mjs)"
    node --test web/test/api.test.mjs
    say "browser test (headless Chromium)"
    node web/test/browser.mjs --out "$OUT"
    say "npm pack"
    (cd web && npm pack --pack-destination "$OUT" --loglevel=error >/dev/null)
    tgz="$OUT/smolpbd-$(node -p 'require("./web/package.json").version').tgz"
    listing=$(tar -tzf "$tgz")
    for f in smolpbd.js smolpbd.d.ts smolpbd.wasm smolpbd-demo.wasm demo/index.html demo/demo.js package.json README.md; do
        grep -qx "package/$f" <<<"$listing" || { echo "web.sh: $f missing from $tgz" >&2; exit 1; }
    done
    say "npm pack: $tgz ($(stat -c %s "$tgz") B)"
    say "PASS"
    ;;
*) sed -n 2,20p "$0" >&2; exit 2 ;;
esac
