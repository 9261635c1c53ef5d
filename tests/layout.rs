//! The house's rooms point one way (closed-form tier: the source itself). Read from `src/`:
//! which module imports which (`crate::…` and `super::…` paths outside comments and test
//! modules), and where `unsafe` is written.
//!
//! - The dispatcher (`pipeline`) and the CPU references (`reference`, which use the sections'
//!   physics models) sit above the sections: no section, and nothing below them, names either.
//! - The kit (`kit`), the shared room of §4 and §5 (`water_light`), `scene`, `surface`,
//!   `optics`, `illumination` and `gl` sit below the sections: none of them names a section.
//! - §5 (`surface_caustics`) imports nothing from §4 (`underwater`), nor §4 from §5.
//! - No two files import each other, directly or round a loop.
//! - `unsafe` is written in `src/gl/` only (and in the binary's `main.rs`, whose one libc call
//!   sets the allocator's thresholds before any thread exists).
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const SECTIONS: [&str; 4] = ["above_water", "sea_colour", "underwater", "surface_caustics"];
const BELOW: [&str; 7] = ["kit", "water_light", "scene", "surface", "optics", "illumination", "gl"];

/// Module path (`["underwater", "shafts"]`) → the file's text without comments and test modules.
fn modules() -> BTreeMap<Vec<String>, String> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    walk(&src, &mut files);
    files
        .into_iter()
        .map(|p| {
            let rel = p.strip_prefix(&src).unwrap().with_extension("");
            let mut m: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
            // The binary's main.rs is its own room ("main"); lib.rs and mod.rs name their folder.
            if matches!(m.last().map(String::as_str), Some("mod" | "lib")) {
                m.pop();
            }
            (m, code_of(&std::fs::read_to_string(&p).unwrap()))
        })
        .collect()
}

/// The text without `//` comments and without what follows `#[cfg(test)]` (test modules sit
/// at the end of a file in this project).
fn code_of(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) if !l[..i].contains('"') => &l[..i],
            _ => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The paths a file names after `crate::` or `super::` (resolved against `module`), as module
/// paths of files that exist (the longest prefix that is a file).
fn imports(module: &[String], code: &str, all: &BTreeSet<Vec<String>>) -> BTreeSet<Vec<String>> {
    let mut out = BTreeSet::new();
    let ident = |c: char| c.is_alphanumeric() || c == '_' || c == ':';
    for (prefix, base) in [
        ("crate::", Vec::new()),
        ("super::", module[..module.len().saturating_sub(1)].to_vec()),
    ] {
        let mut rest = code;
        while let Some(i) = rest.find(prefix) {
            let before = rest[..i].chars().last();
            rest = &rest[i + prefix.len()..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                continue;
            }
            let path: String = rest.chars().take_while(|&c| ident(c)).collect();
            let mut full = base.clone();
            full.extend(path.split("::").filter(|s| !s.is_empty()).map(str::to_string));
            // `use crate::x::{a, b}`: the braces name items or submodules of x.
            let mut heads = vec![full.clone()];
            if rest[path.len()..].starts_with('{') {
                let group: String = rest[path.len() + 1..].chars().take_while(|&c| c != '}').collect();
                for item in group.split(',') {
                    let item = item.trim().split(" as ").next().unwrap_or("").trim();
                    let mut f = full.clone();
                    f.extend(
                        item.split("::")
                            .filter(|s| !s.is_empty() && *s != "self")
                            .map(str::to_string),
                    );
                    heads.push(f);
                }
            }
            for h in heads {
                for k in (1..=h.len()).rev() {
                    if all.contains(&h[..k]) {
                        let t = h[..k].to_vec();
                        // A module's own descendants and ancestors are not imports between files.
                        if t != module && !module.starts_with(&t) {
                            out.insert(t);
                        }
                        break;
                    }
                }
            }
        }
    }
    out
}

fn graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mods = modules();
    let all: BTreeSet<Vec<String>> = mods.keys().cloned().collect();
    mods.iter()
        .map(|(m, code)| (m.clone(), imports(m, code, &all)))
        .collect()
}

fn room(m: &[String]) -> &str {
    m.first().map_or("crate", String::as_str)
}

fn name(m: &[String]) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

/// Every import from a file of a room in `from` to a room in `to`, as lines to print.
fn crossings(from: &[&str], to: &[&str]) -> Vec<String> {
    let g = graph();
    let mut bad = Vec::new();
    for (m, deps) in &g {
        if !from.contains(&room(m)) {
            continue;
        }
        for d in deps {
            if to.contains(&room(d)) && room(d) != room(m) {
                bad.push(format!("{} imports {}", name(m), name(d)));
            }
        }
    }
    bad
}

#[test]
fn no_section_and_nothing_below_them_names_the_dispatcher_or_the_references() {
    let mut from: Vec<&str> = SECTIONS.to_vec();
    from.extend(BELOW);
    let bad = crossings(&from, &["pipeline", "reference"]);
    assert!(bad.is_empty(), "{bad:#?}");
}

#[test]
fn nothing_below_the_sections_names_a_section() {
    let bad = crossings(&BELOW, &SECTIONS);
    assert!(bad.is_empty(), "{bad:#?}");
}

#[test]
fn the_sections_do_not_reach_into_each_other() {
    let mut bad = Vec::new();
    for s in SECTIONS {
        let others: Vec<&str> = SECTIONS.iter().copied().filter(|o| *o != s).collect();
        bad.extend(crossings(&[s], &others));
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

#[test]
fn no_import_cycles_between_files() {
    // Tarjan's strongly connected components over the file graph.
    let g = graph();
    let nodes: Vec<&Vec<String>> = g.keys().collect();
    let index_of: BTreeMap<&Vec<String>, usize> = nodes.iter().enumerate().map(|(i, m)| (*m, i)).collect();
    let adj: Vec<Vec<usize>> = nodes
        .iter()
        .map(|m| g[*m].iter().filter_map(|d| index_of.get(d).copied()).collect())
        .collect();
    struct T<'a> {
        adj: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        sccs: Vec<Vec<usize>>,
    }
    fn visit(t: &mut T, v: usize) {
        t.index[v] = Some(t.next);
        t.low[v] = t.next;
        t.next += 1;
        t.stack.push(v);
        t.on[v] = true;
        for k in 0..t.adj[v].len() {
            let w = t.adj[v][k];
            match t.index[w] {
                None => {
                    visit(t, w);
                    t.low[v] = t.low[v].min(t.low[w]);
                }
                Some(iw) if t.on[w] => t.low[v] = t.low[v].min(iw),
                _ => {}
            }
        }
        if Some(t.low[v]) == t.index[v] {
            let mut c = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on[w] = false;
                c.push(w);
                if w == v {
                    break;
                }
            }
            if c.len() > 1 {
                t.sccs.push(c);
            }
        }
    }
    let n = nodes.len();
    let mut t = T {
        adj: &adj,
        index: vec![None; n],
        low: vec![0; n],
        on: vec![false; n],
        stack: Vec::new(),
        next: 0,
        sccs: Vec::new(),
    };
    for v in 0..n {
        if t.index[v].is_none() {
            visit(&mut t, v);
        }
    }
    let cycles: Vec<String> = t
        .sccs
        .iter()
        .map(|c| {
            let mut names: Vec<String> = c.iter().map(|&i| name(nodes[i])).collect();
            names.sort();
            names.join(" ↔ ")
        })
        .collect();
    assert!(cycles.is_empty(), "files that import each other: {cycles:#?}");
}

#[test]
fn unsafe_is_written_in_the_gl_layer_only() {
    let bad: Vec<String> = modules()
        .into_iter()
        .filter(|(m, code)| {
            !matches!(room(m), "gl" | "main")
                && code
                    .split(|c: char| !c.is_alphanumeric() && c != '_')
                    .any(|w| w == "unsafe")
        })
        .map(|(m, _)| name(&m))
        .collect();
    assert!(bad.is_empty(), "unsafe outside src/gl: {bad:?}");
}

#[test]
fn the_graph_sees_imports() {
    // The check above would pass on an empty graph: it must see known imports.
    let g = graph();
    let has = |a: &[&str], b: &[&str]| {
        let a: Vec<String> = a.iter().map(|s| s.to_string()).collect();
        let b: Vec<String> = b.iter().map(|s| s.to_string()).collect();
        g.get(&a).is_some_and(|d| d.contains(&b))
    };
    assert!(has(&["pipeline"], &["kit"]), "pipeline → kit");
    let section_uses_kit = g
        .iter()
        .any(|(m, d)| room(m) == "surface_caustics" && d.iter().any(|t| room(t) == "kit"));
    assert!(section_uses_kit, "surface_caustics → kit");
    assert!(g.len() > 50, "only {} files found", g.len());
}
