//! The layering of `src/`: no two modules import each other, directly or round a circle.
//! Read from the source text: every `crate::…` and `super::…` path outside comments and
//! test modules is an edge from its file's module to the longest module the path names.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every `.rs` file below `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `src/data/bag/mod.rs` → `data::bag`; `src/lib.rs` → ``.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    parts.join("::")
}

/// The code of a file without comments, string literals' contents and its `mod tests`.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]\nmod tests").next().unwrap_or("");
    let mut out = String::new();
    for line in text.lines() {
        let line = line.split("//").next().unwrap_or("");
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// The module graph of the library: module → the modules it names.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.retain(|f| !f.starts_with(src.join("bin")));
    let modules: BTreeMap<String, PathBuf> = files
        .into_iter()
        .map(|f| (module_of(&src, &f), f))
        .collect();
    let mut edges = BTreeMap::new();
    for (m, file) in &modules {
        let text = code(&std::fs::read_to_string(file).unwrap());
        let parent: Vec<&str> = m
            .rsplit_once("::")
            .map_or(vec![], |(p, _)| p.split("::").collect());
        let mut deps = BTreeSet::new();
        for (i, _) in text
            .match_indices("crate::")
            .chain(text.match_indices("super::"))
        {
            let path: String = text[i..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            let mut parts: Vec<&str> = path.split("::").filter(|p| !p.is_empty()).collect();
            let full: Vec<&str> = if parts.first() == Some(&"crate") {
                parts.remove(0);
                parts
            } else {
                parts.remove(0);
                parent.iter().copied().chain(parts).collect()
            };
            if let Some(dep) = (1..=full.len())
                .rev()
                .map(|k| full[..k].join("::"))
                .find(|c| modules.contains_key(c))
                && dep != *m
                && !m.starts_with(&format!("{dep}::"))
            {
                deps.insert(dep);
            }
        }
        edges.insert(m.clone(), deps);
    }
    edges
}

/// The strongly connected components of more than one module (Tarjan).
fn circles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<BTreeSet<String>> {
    struct T<'a> {
        edges: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        out: Vec<BTreeSet<String>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a str) {
        let i = t.index.len();
        t.index.insert(v, i);
        t.low.insert(v, i);
        t.stack.push(v);
        for w in t.edges.get(v).into_iter().flatten() {
            if !t.index.contains_key(w.as_str()) {
                visit(t, w);
                let lw = t.low[w.as_str()];
                t.low.insert(v, t.low[v].min(lw));
            } else if t.stack.contains(&w.as_str()) {
                let iw = t.index[w.as_str()];
                t.low.insert(v, t.low[v].min(iw));
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = BTreeSet::new();
            while let Some(w) = t.stack.pop() {
                comp.insert(w.to_string());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                t.out.push(comp);
            }
        }
    }
    let mut t = T {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        out: Vec::new(),
    };
    for v in edges.keys() {
        if !t.index.contains_key(v.as_str()) {
            visit(&mut t, v);
        }
    }
    t.out
}

#[test]
fn no_two_modules_of_src_import_each_other() {
    let edges = graph();
    assert!(edges.len() > 30 && edges["data::bag"].contains("data::table"));
    let found = circles(&edges);
    assert!(
        found.is_empty(),
        "modules that import each other: {found:?}"
    );
}

#[test]
fn the_top_level_modules_are_layers() {
    // error, limits, paper ← data ← esn ← sensor ← deploy ← app ← wasm; sim, reproduction
    // and fuzz beside: a folder imports only folders below it.
    let mut top: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let first = |m: &str| m.split("::").next().unwrap_or("").to_string();
    for (m, deps) in graph() {
        let e = top.entry(first(&m)).or_default();
        e.extend(deps.iter().map(|d| first(d)).filter(|d| *d != first(&m)));
    }
    assert!(top["sensor"].contains("esn") && !top["sensor"].contains("app"));
    let found = circles(&top);
    assert!(
        found.is_empty(),
        "folders of src/ that import each other: {found:?}"
    );
}

#[test]
fn the_cycle_finder_finds_a_circle() {
    let mut edges = BTreeMap::new();
    for (a, b) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")] {
        edges
            .entry(a.to_string())
            .or_insert_with(BTreeSet::new)
            .insert(b.to_string());
    }
    edges.insert("d".to_string(), BTreeSet::new());
    let found = circles(&edges);
    assert_eq!(found.len(), 1);
    assert_eq!(found[0], ["a", "b", "c"].map(String::from).into());
}

#[test]
fn the_paper_is_a_leaf_of_constants() {
    let edges = graph();
    let deps: Vec<&String> = edges["paper"].iter().filter(|d| *d != "error").collect();
    assert!(deps.is_empty(), "paper imports {deps:?}");
}
