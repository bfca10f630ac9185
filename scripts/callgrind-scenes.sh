#!/usr/bin/env bash
# Instructions per frame of every canonical scene in f32, Q16.16 and Q32.32
# (valgrind callgrind): repeatable on a loaded machine, unlike wall time.
#
#   scripts/callgrind-scenes.sh [scene ...]      (default: every scene)
#   SCALARS="q16" FRAMES=60 scripts/callgrind-scenes.sh chain
#
# FRAMES (default: each scene's canonical count) cuts every run to its first
# FRAMES frames (callgrind runs ~50x slower than native: the full canonical
# runs of all scenes in all three scalars take ~15 min).
#
# For each (scene, scalar) it runs benches/scalar.rs twice under callgrind:
# `--profile` collects only `profiled_run` (build + the canonical frames +
# the final hash), `--profile-build` only `profiled_build` (build + one
# hash); Ir/frame = (run - build) / frames. Output files: target/callgrind/.
set -euo pipefail
cd "$(dirname "$0")/.."
scalars=(${SCALARS:-f32 q16 q32})
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(chain cloth pour soft_block cradle spin capsule_chain door drop cloth_bar)

# FEATURES (e.g. FEATURES=micromath) builds the bench with those core features.
bin=$(cargo bench --bench scalar --no-run ${FEATURES:+--features "$FEATURES"} --message-format=json 2>/dev/null |
    sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -1)
[ -x "$bin" ] || { echo "could not build the scalar bench" >&2; exit 1; }
mkdir -p target/callgrind

ir_of() { # mode scene scalar [frames] -> total Ir collected
    local out=target/callgrind/scene-$2-$3-$1.out fn=profiled_run
    [ "$1" = --profile-build ] && fn=profiled_build
    valgrind --tool=callgrind --callgrind-out-file="$out" \
        --toggle-collect="*${fn}*" "$bin" "$@" >/dev/null 2>&1
    sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$out"
}

printf '%-14s %-4s %6s %14s %14s %12s\n' scene scal frames Ir/run Ir/build Ir/frame
for sc in "${scenes[@]}"; do
    for s in "${scalars[@]}"; do
        frames=$("$bin" --profile-build "$sc" "$s" ${FRAMES:-} | sed -n 's/.*: \([0-9]*\) frames.*/\1/p')
        run=$(ir_of --profile "$sc" "$s" ${FRAMES:-})
        build=$(ir_of --profile-build "$sc" "$s")
        awk -v sc="$sc" -v s="$s" -v f="$frames" -v r="$run" -v b="$build" \
            'BEGIN { printf "%-14s %-4s %6d %14.0f %14.0f %12.0f\n", sc, s, f, r, b, (r - b) / f }'
    done
done
