//! The crate's modules form no cycle and the core never reaches into the harness: no module
//! uses another that uses it back, directly or through others, and no file outside
//! `src/harness/` names `crate::harness`. A module is one file (`mod.rs` for a folder); a
//! submodule using its parent (or an ancestor) is not an edge, as Rust's own nesting is not.
//! Paths are read from the code with comments removed (doc links may point anywhere).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type Module = Vec<String>;

/// Every module of `src/` (but the crate roots) with its file's text, comments removed.
fn modules() -> BTreeMap<Module, String> {
    fn walk(dir: &Path, prefix: &[String], out: &mut BTreeMap<Module, String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_stem().unwrap().to_string_lossy().to_string();
            if path.is_dir() {
                let mut p = prefix.to_vec();
                p.push(path.file_name().unwrap().to_string_lossy().to_string());
                walk(&path, &p, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let mut m = prefix.to_vec();
                if name != "mod" {
                    m.push(name.clone());
                }
                if m == ["lib"] || m == ["main"] {
                    continue;
                }
                let text = std::fs::read_to_string(&path).unwrap();
                let code: Vec<&str> = text
                    .lines()
                    .map(|l| l.split("//").next().unwrap())
                    .collect();
                out.insert(m, code.join("\n"));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &[],
        &mut out,
    );
    out
}

/// The paths a file names: `crate::a::b` and `super::a`, with `use` braces expanded.
fn paths(code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let bytes: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < bytes.len() {
        let rest: String = bytes[i..bytes.len().min(i + 7)].iter().collect();
        let boundary = i == 0 || !(bytes[i - 1].is_alphanumeric() || bytes[i - 1] == '_');
        let root = ["crate::", "super::"]
            .into_iter()
            .find(|r| rest.starts_with(r));
        if let (true, Some(root)) = (boundary, root) {
            // The path up to the end of its `use` tree or expression.
            let mut j = i;
            let mut depth = 0;
            while j < bytes.len() {
                match bytes[j] {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    c if depth == 0 && !(c.is_alphanumeric() || c == '_' || c == ':') => break,
                    _ => {}
                }
                j += 1;
            }
            let tree: String = bytes[i..j].iter().collect();
            expand(&tree, &mut Vec::new(), &mut out);
            let _ = root;
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    out
}

/// Expands a `use` tree (`a::{b, c::{d}}`) into its paths.
fn expand(tree: &str, prefix: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    let tree = tree.trim();
    if let Some(open) = tree.find('{') {
        let head: Vec<String> = (tree[..open].split("::"))
            .filter(|s| !s.is_empty())
            .map(|s| s.trim().to_string())
            .collect();
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let (mut depth, mut start) = (0, 0);
        let mut parts = Vec::new();
        for (k, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    parts.push(&inner[start..k]);
                    start = k + 1;
                }
                _ => {}
            }
        }
        parts.push(&inner[start..]);
        let n = prefix.len();
        prefix.extend(head);
        for p in parts.into_iter().filter(|p| !p.trim().is_empty()) {
            expand(p.split(" as ").next().unwrap(), prefix, out);
        }
        prefix.truncate(n);
    } else {
        let mut p = prefix.clone();
        p.extend(
            (tree.split("::"))
                .filter(|s| !s.is_empty())
                .map(str::to_string),
        );
        out.push(p);
    }
}

/// Module -> the modules it uses (the longest module prefix of each path it names).
fn edges(mods: &BTreeMap<Module, String>) -> BTreeMap<Module, BTreeSet<Module>> {
    let mut edges = BTreeMap::new();
    for (m, code) in mods {
        let mut to = BTreeSet::new();
        for p in paths(code) {
            let full: Vec<String> = match p[0].as_str() {
                "crate" => p[1..].to_vec(),
                _ => {
                    let ups = p.iter().take_while(|s| *s == "super").count();
                    let mut base = m[..m.len().saturating_sub(ups)].to_vec();
                    base.extend(p[ups..].iter().cloned());
                    base
                }
            };
            let target = (1..=full.len())
                .rev()
                .map(|k| full[..k].to_vec())
                .find(|k| mods.contains_key(k));
            if let Some(t) = target.filter(|t| t != m && !m.starts_with(t)) {
                to.insert(t);
            }
        }
        edges.insert(m.clone(), to);
    }
    edges
}

fn name(m: &Module) -> String {
    m.join("/")
}

#[test]
fn no_module_uses_one_that_uses_it_back() {
    let mods = modules();
    let edges = edges(&mods);
    // A cycle exists iff a depth-first search meets a module on its own stack.
    fn visit(
        m: &Module,
        edges: &BTreeMap<Module, BTreeSet<Module>>,
        state: &mut BTreeMap<Module, u8>,
        stack: &mut Vec<Module>,
    ) -> Option<Vec<Module>> {
        state.insert(m.clone(), 1);
        stack.push(m.clone());
        for t in &edges[m] {
            match state.get(t) {
                Some(1) => {
                    let at = stack.iter().position(|s| s == t).unwrap();
                    let mut cycle = stack[at..].to_vec();
                    cycle.push(t.clone());
                    return Some(cycle);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(t, edges, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(m.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in edges.keys() {
        if !state.contains_key(m) {
            let cycle = visit(m, &edges, &mut state, &mut Vec::new());
            assert!(
                cycle.is_none(),
                "cycle: {}",
                cycle
                    .unwrap()
                    .iter()
                    .map(name)
                    .collect::<Vec<_>>()
                    .join(" -> ")
            );
        }
    }
    // The graph is not empty: the reader found the paths.
    assert!(edges[&vec!["simulation".to_string()]].contains(&vec!["forces".to_string()]));
}

#[test]
fn the_core_never_uses_the_harness() {
    let mods = modules();
    let edges = edges(&mods);
    for (m, to) in &edges {
        if m[0] == "harness" {
            continue;
        }
        let into: Vec<String> = to.iter().filter(|t| t[0] == "harness").map(name).collect();
        assert!(into.is_empty(), "{} uses {}", name(m), into.join(", "));
    }
    assert!(
        edges[&vec!["harness".to_string(), "compare".to_string()]]
            .contains(&vec!["case".to_string()])
    );
}

#[test]
fn the_two_adapters_do_not_use_each_other() {
    let edges = edges(&modules());
    let m = |s: &str| s.split('/').map(str::to_string).collect::<Module>();
    assert!(!edges[&m("harness/codes/yade")].contains(&m("harness/codes/liggghts")));
    assert!(!edges[&m("harness/codes/liggghts")].contains(&m("harness/codes/yade")));
}
