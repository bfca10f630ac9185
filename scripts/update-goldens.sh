#!/usr/bin/env bash
# Re-records every scene's golden hash in all three scalars and writes them
# into src/scenes/mod.rs (the `golden` table). Only for a change that is
# meant to change the simulation: say why in the commit message.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp)
for s in f32 q16 q32; do
  cargo run --release -q -p smolpbd-harness -- goldens --scalar "$s" >>"$tmp"
done
python3 - "$tmp" <<'PY'
import re, sys
new = {}
for line in open(sys.argv[1]):
    m = re.search(r'\((Scene::\w+), (ScalarKind::\w+)\) => (Some\(0x[0-9a-f]+\)|None)', line)
    if m:
        new[(m.group(1), m.group(2))] = m.group(3)
path = 'src/scenes/mod.rs'
src = open(path).read()
def sub(m):
    key = (m.group(1), m.group(2))
    return f'({key[0]}, {key[1]}) => {new.pop(key, m.group(3))}'
src = re.sub(r'\((Scene::\w+), (ScalarKind::\w+)\) => (Some\(0x[0-9a-f]+\)|None)', sub, src)
if new:
    # Scenes without a line yet: insert before the catch-all arm.
    add = ''.join(f'        ({k[0]}, {k[1]}) => {v},\n' for k, v in new.items())
    src = src.replace('        _ => None,\n', add + '        _ => None,\n', 1)
open(path, 'w').write(src)
print(f'updated {path}')
PY
rm -f "$tmp"
