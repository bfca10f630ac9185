#!/usr/bin/env python3
"""Lists the call sites of the panic machinery in an `llvm-objdump -d -C -l` listing: count, function, source line (used by scripts/panic-never.sh --locate)."""
import re,sys,collections
lines=open(sys.argv[1]).read().split('\n')
src=None; fn=None; out=collections.Counter()
for l in lines:
    m=re.match(r'^[0-9a-f]+ <(.*)>:$',l)
    if m: fn=m.group(1)[:90]; src=None
    if l.startswith('; /'): src=l[2:]
    if re.search(r'\sb(l|\.w)?\s.*<(core::panicking::|core::slice::sort::shared::smallsort::panic|core::option::unwrap_failed|core::result::unwrap_failed|core::slice::index)',l):
        out[(fn, src and src.replace(sys.argv[2],''))]+=1
for (f,s),n in out.most_common(): print(n, f, '|', s)
