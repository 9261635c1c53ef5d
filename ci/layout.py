#!/usr/bin/env python3
"""The house's figures, read from src/: functions over 100 lines, `pub` items, and the groups of
files that import each other (`crate::` and `super::` paths outside comments and test modules).
Usage: python3 ci/layout.py [src]. The rooms' rules are asserted by tests/layout.rs."""
import os, re, sys, collections
root = sys.argv[1] if len(sys.argv) > 1 else 'src'
files = []
for d, _, fs in os.walk(root):
    for f in fs:
        if f.endswith('.rs'): files.append(os.path.join(d, f))
files.sort()
# function lengths
fnre = re.compile(r'^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(unsafe\s+)?fn\s+(\w+)')
lens = []
for p in files:
    L = open(p).read().split('\n')
    i = 0
    while i < len(L):
        m = fnre.match(L[i])
        if m:
            depth = 0; started = False; j = i
            while j < len(L):
                s = re.sub(r'"(\\.|[^"\\])*"', '""', L[j]); s = re.sub(r"'.'", "", s); s = s.split('//')[0]
                if not started and ';' in s and '{' not in s and depth == 0: break
                depth += s.count('{') - s.count('}')
                if '{' in s: started = True
                if started and depth <= 0: break
                j += 1
            if started: lens.append((j - i + 1, p, m.group(5)))
        i += 1
lens.sort(reverse=True)
print('functions over 100 lines:', sum(1 for l in lens if l[0] > 100))
for l in lens[:12]: print('  %4d %s %s' % l)
pubs = 0
for p in files:
    for line in open(p):
        if re.match(r'^\s*pub\s+(fn|struct|enum|trait|const|type|static|mod|use)\b', line): pubs += 1
print('pub items (lines declaring pub ...):', pubs)
print('pub fn:', sum(len(re.findall(r'^\s*pub\s+(const\s+)?fn\b', open(p).read(), re.M)) for p in files))
# module graph
def modpath(p):
    rel = os.path.relpath(p, root)[:-3].split(os.sep)
    if rel[-1] in ('mod', 'lib', 'main'): rel = rel[:-1]
    return tuple(rel)
mods = {modpath(p): p for p in files}
g = collections.defaultdict(set)
for m, p in mods.items():
    txt = open(p).read()
    # strip test modules
    txt = txt.split('#[cfg(test)]')[0]
    txt = '\n'.join(l.split('//')[0] if '"' not in l.split('//')[0] else l for l in txt.split('\n'))
    for use in re.findall(r'crate::((?:\w+::)*\w+)', txt):
        parts = tuple(use.split('::'))
        # longest prefix that is a module
        for k in range(len(parts), 0, -1):
            if parts[:k] in mods:
                t = parts[:k]
                if t != m and not (len(t) < len(m) and m[:len(t)] == t): g[m].add(t)
                break
    for use in re.findall(r'\bsuper::((?:\w+::)*\w+)', txt):
        base = m[:-1] if not p.endswith('mod.rs') else m[:-1]
        parts = base + tuple(use.split('::'))
        for k in range(len(parts), 0, -1):
            if parts[:k] in mods:
                t = parts[:k]
                if t != m and not (len(t) < len(m) and m[:len(t)] == t): g[m].add(t)
                break
# SCCs (Tarjan)
idx = {}; low = {}; st = []; on = set(); sccs = []; c = [0]
sys.setrecursionlimit(10000)
def sc(v):
    idx[v] = low[v] = c[0]; c[0] += 1; st.append(v); on.add(v)
    for w in g[v]:
        if w not in idx: sc(w); low[v] = min(low[v], low[w])
        elif w in on: low[v] = min(low[v], idx[w])
    if low[v] == idx[v]:
        comp = []
        while True:
            w = st.pop(); on.discard(w); comp.append(w)
            if w == v: break
        if len(comp) > 1: sccs.append(comp)
for v in list(mods):
    if v not in idx: sc(v)
print('import cycles (strongly connected groups of files):', len(sccs))
for s in sccs: print('  ', ', '.join(sorted('::'.join(x) or 'crate' for x in s)))
print('files:', len(files), 'lines:', sum(len(open(p).read().split('\n')) - 1 for p in files))
