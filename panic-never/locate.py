#!/usr/bin/env python3
"""Lists the call sites of the panic machinery in an `llvm-objdump -d -C` listing
(used by scripts/panic-never.sh --locate).

The panic calls sit in cold blocks whose own line info is usually 0, so for
each call the start of its block is found (the instruction after the previous
unconditional transfer), then every branch that jumps to that block is resolved
with `addr2line -i`, and the innermost frame inside this repository is printed:
  count | innermost smolpbd source line | outermost smolpbd function
usage: locate.py LISTING REPO_ROOT BINARY [ADDR2LINE]"""
import re, sys, collections, subprocess
listing, root, binary = sys.argv[1], sys.argv[2], sys.argv[3]
a2l = sys.argv[4] if len(sys.argv) > 4 else 'addr2line'
ins = re.compile(r'^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$')
panic = re.compile(r'<(core::panicking::|core::slice::sort::shared::smallsort::panic|core::option::unwrap_failed|core::result::unwrap_failed|core::slice::index|core::slice::copy_from_slice_impl)')
code = []
for l in open(listing):
    m = ins.match(l)
    if m:
        code.append((int(m.group(1), 16), m.group(2), m.group(3)))
ender = re.compile(r'^(b|b\.w|bl|bx|pop|pop\.w|udf|blx)$')
branch_to = collections.defaultdict(list)
for a, op, rest in code:
    if op.startswith('b') or op.startswith('cb'):
        t = re.search(r'0x([0-9a-f]+)', rest)
        if t:
            branch_to[int(t.group(1), 16)].append(a)
sites = []
for i, (a, op, rest) in enumerate(code):
    if op in ('bl', 'b', 'b.w') and panic.search(rest):
        j = i
        while j > 0 and not (ender.match(code[j - 1][1]) or 'pc' in code[j - 1][2].split(',')[0]):
            j -= 1
        srcs = branch_to.get(code[j][0], []) or [a]
        sites.append(srcs)
flat = sorted({s for ss in sites for s in ss})
res = subprocess.run([a2l, '-a', '-f', '-i', '-C', '-e', binary] + [hex(s) for s in flat],
                     capture_output=True, text=True).stdout.split('\n')
info, cur = {}, None
k = 0
while k < len(res):
    l = res[k]
    if l.startswith('0x'):
        cur = int(l, 16); info[cur] = []; k += 1; continue
    if cur is not None and k + 1 < len(res):
        info[cur].append((l, res[k + 1])); k += 2; continue
    k += 1
out = collections.Counter()
for ss in sites:
    for s in ss:
        frames = info.get(s, [])
        ours = [(f.split('::h')[0], loc.replace(root, '')) for f, loc in frames if loc.startswith(root)]
        if ours:
            out[(ours[0][1], ours[-1][0][:70])] += 1
        else:
            out[(frames[0][1] if frames else '?', frames[-1][0][:70] if frames else '?')] += 1
for (s, f), n in sorted(out.items()):
    print(n, '|', s, '|', f)
print('panic call sites:', len(sites), ' branches into them:', sum(out.values()))
