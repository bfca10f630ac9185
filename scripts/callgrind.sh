#!/usr/bin/env bash
# Instruction counts per frame (valgrind callgrind): repeatable, unlike wall
# time on a shared machine, so they are the figures to compare before/after.
#
#   scripts/callgrind.sh [world ...]      (default: every world below)
#
# Worlds (benches/common/mod.rs): chain, cloth, cloth_coloured, cloth_distance_only,
# kernel_chain, kernel_cloth, kernel_cloth_coloured. Each runs 10 warm-up frames, then FRAMES frames
# (default 20) inside `profiled_frames`, the only function collected
# (--toggle-collect), so building the world is not counted. Prints Ir per
# frame and Ir per constraint-iteration. Output files: target/callgrind/.
# Annotate one with: callgrind_annotate --inclusive=yes target/callgrind/<world>.out
# BENCH=contacts scripts/callgrind.sh pyramid_large: the same from benches/contacts.rs (the
# large pyramid of the contact scenes; "ci" is then contact-iterations).
set -euo pipefail
cd "$(dirname "$0")/.."
FRAMES=${FRAMES:-20}
worlds=("$@")
[ ${#worlds[@]} -gt 0 ] || worlds=(chain cloth cloth_coloured cloth_distance_only kernel_chain kernel_cloth kernel_cloth_coloured)

BENCH=${BENCH:-kernels}
bin=$(cargo bench --bench "$BENCH" --no-run --message-format=json 2>/dev/null |
    sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -1)
[ -x "$bin" ] || { echo "could not build the $BENCH bench" >&2; exit 1; }
mkdir -p target/callgrind

printf '%-22s %14s %14s %10s\n' world Ir/frame ci/frame Ir/ci
for w in "${worlds[@]}"; do
    out=target/callgrind/$w.out
    line=$(valgrind --tool=callgrind --callgrind-out-file="$out" \
        --toggle-collect='*profiled_frames*' "$bin" --profile "$w" "$FRAMES" 2>/dev/null)
    ci=${line##*: }; ci=${ci%% *}
    ir=$(sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$out")
    awk -v w="$w" -v ir="$ir" -v f="$FRAMES" -v ci="$ci" \
        'BEGIN { printf "%-22s %14.0f %14d %10.2f\n", w, ir / f, ci, ir / f / ci }'
done
