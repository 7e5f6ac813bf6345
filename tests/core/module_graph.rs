//! The crate's modules are layered one way, as the design has them (docs/design.md): the
//! core (particles, geometry, contact, search with its narrow phase, integration, the step)
//! <- the scene (case files, limits) <- the run (jobs, gbpm's own files) <- the harness
//! (reference codes, compare, bench, study) <- the command line (`main.rs`). No module uses
//! one of a higher layer, and no module or folder uses one that uses it back, directly or
//! through others (a loop between two folders, such as contact/ <-> flow.rs once, counts:
//! the graph is checked at every depth of folders). A module is one file (`mod.rs` for a
//! folder); a submodule using its parent (or an ancestor) is not an edge, as Rust's own
//! nesting is not. Paths are read from the code with comments removed (doc links may point
//! anywhere).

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

fn module(s: &str) -> Module {
    s.split('/').map(str::to_string).collect()
}

/// The layers, lowest first, by top-level module. A module may use modules of its own layer
/// and of lower ones; every top-level module must be in one.
const LAYERS: [(&str, &[&str]); 4] = [
    (
        "core",
        &[
            "error",
            "vector",
            "parallel",
            "fs",
            "particles",
            "metrics",
            "domain",
            "mesh",
            "walls",
            "contact",
            "neighbour",
            "integrate",
            "forces",
            "flow",
            "simulation",
            "snapshot",
        ],
    ),
    ("scene", &["case", "limits", "scenario", "sandfill"]),
    ("run", &["run", "io"]),
    ("harness", &["harness"]),
];

/// Uses of a higher layer that remain, each in another part of the work on issue 36 that
/// removes it (and then this list's entry). Each is (from, to) by module path.
const ALLOWED_UPWARD: &[(&str, &str)] = &[
    // (none)
];

/// Uses that close a loop and remain, each in another part of the work on issue 36 that
/// removes it (and then this list's entry); left out of the graph the loops are sought in.
/// Each is (from, to) by module path.
const ALLOWED_LOOP_EDGES: &[(&str, &str)] = &[
    // One scene type (the scene and job part of issue 36): the sand fill becomes a shipped
    // case, `Scenario` and its conversions to and from a case go, and with them these uses.
    ("case", "scenario"),
    ("case", "sandfill"),
    ("case/load", "scenario"),
    ("case/materials", "scenario"),
    // The lattice generator of the sand fill, used by the case's particle generators.
    ("case/particles", "sandfill"),
];

fn layer(m: &Module) -> usize {
    LAYERS
        .iter()
        .position(|(_, mods)| mods.contains(&m[0].as_str()))
        .unwrap_or_else(|| panic!("module {} is in no layer of LAYERS", name(m)))
}

/// A cycle of `edges`, if there is one: a depth-first search meets a node on its own stack.
fn find_cycle(edges: &BTreeMap<Module, BTreeSet<Module>>) -> Option<Vec<Module>> {
    fn visit(
        m: &Module,
        edges: &BTreeMap<Module, BTreeSet<Module>>,
        state: &mut BTreeMap<Module, u8>,
        stack: &mut Vec<Module>,
    ) -> Option<Vec<Module>> {
        state.insert(m.clone(), 1);
        stack.push(m.clone());
        for t in edges.get(m).into_iter().flatten() {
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
    let mut cycle = None;
    for m in edges.keys() {
        if cycle.is_none() && !state.contains_key(m) {
            cycle = visit(m, edges, &mut state, &mut Vec::new());
        }
    }
    cycle
}

/// The graph with every module cut to its first `depth` path components (its folder at
/// that depth), edges inside one folder dropped.
fn folders(
    edges: &BTreeMap<Module, BTreeSet<Module>>,
    depth: usize,
) -> BTreeMap<Module, BTreeSet<Module>> {
    let cut = |m: &Module| m[..m.len().min(depth)].to_vec();
    let mut out: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    for (m, to) in edges {
        let from = cut(m);
        let targets = out.entry(from.clone()).or_default();
        for t in to.iter().map(cut) {
            // A folder and a module inside it are one (a child uses its ancestor freely).
            if !from.starts_with(&t) && !t.starts_with(&from) {
                targets.insert(t);
            }
        }
    }
    out
}

#[test]
fn no_module_or_folder_uses_one_that_uses_it_back() {
    let mut edges = edges(&modules());
    for (from, to) in ALLOWED_LOOP_EDGES {
        let gone = edges
            .get_mut(&module(from))
            .is_some_and(|t| t.remove(&module(to)));
        assert!(
            gone,
            "{from} -> {to} is allowed but no longer occurs: remove it from ALLOWED_LOOP_EDGES"
        );
    }
    let deepest = edges.keys().map(Vec::len).max().unwrap();
    for depth in (1..=deepest).rev() {
        let graph = folders(&edges, depth);
        let cycle = find_cycle(&graph);
        assert!(
            cycle.is_none(),
            "cycle at folder depth {depth}: {}",
            cycle
                .unwrap()
                .iter()
                .map(name)
                .collect::<Vec<_>>()
                .join(" -> ")
        );
    }
    // The graph is not empty: the reader found the paths.
    assert!(edges[&module("simulation")].contains(&module("forces")));
}

/// The check sees a folder-level loop that no module-level one shows: contact/store using
/// flow while flow uses contact/table (the loop this test once missed).
#[test]
fn a_loop_between_a_folder_and_a_module_is_a_cycle() {
    let mut edges: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    edges.insert(module("contact/store"), [module("flow")].into());
    edges.insert(module("flow"), [module("contact/table")].into());
    edges.insert(module("contact/table"), BTreeSet::new());
    assert!(find_cycle(&edges).is_none());
    let cycle = find_cycle(&folders(&edges, 1)).expect("the folder loop");
    assert_eq!(cycle.first(), cycle.last());
}

#[test]
fn no_module_uses_a_higher_layer() {
    let edges = edges(&modules());
    let mut upward = Vec::new();
    for (m, to) in &edges {
        for t in to {
            let allowed = ALLOWED_UPWARD.contains(&(name(m).as_str(), name(t).as_str()));
            if layer(t) > layer(m) && !allowed {
                upward.push(format!(
                    "{} ({}) uses {} ({})",
                    name(m),
                    LAYERS[layer(m)].0,
                    name(t),
                    LAYERS[layer(t)].0
                ));
            }
        }
    }
    assert!(
        upward.is_empty(),
        "uses of a higher layer:\n{}",
        upward.join("\n")
    );
    // An allowed entry that no longer occurs is removed from the list.
    for (from, to) in ALLOWED_UPWARD {
        assert!(
            edges
                .get(&module(from))
                .is_some_and(|t| t.contains(&module(to))),
            "{from} -> {to} is allowed but no longer occurs: remove it from ALLOWED_UPWARD"
        );
    }
    assert!(layer(&module("harness/compare")) > layer(&module("case")));
}

#[test]
fn the_two_adapters_do_not_use_each_other() {
    let edges = edges(&modules());
    let m = |s: &str| s.split('/').map(str::to_string).collect::<Module>();
    assert!(!edges[&m("harness/codes/yade")].contains(&m("harness/codes/liggghts")));
    assert!(!edges[&m("harness/codes/liggghts")].contains(&m("harness/codes/yade")));
}
