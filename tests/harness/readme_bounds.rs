//! The README's validation table states the bounds the comparisons use: every bound printed in
//! a LIGGGHTS, YADE, LAMMPS or closed-form cell (a parenthesised group of numbers, "the bound in
//! parentheses") is a tolerance of that code in one of the row's case files, to the digits
//! printed, and every numeric tolerance of that code in the row's case files is printed there.
//! A tolerance changed in a case file without the README (or the reverse) fails here.

use std::path::PathBuf;

/// The tolerances of one code over a row's case files: the numbers, and whether any is
/// `"lever-arm"` (printed as "delta_max / 2R").
#[derive(Default, Debug)]
struct Tolerances {
    numbers: Vec<(f64, String)>,
    lever_arm: bool,
}

/// A bound printed in the README: its value and half a unit of its last printed digit.
#[derive(Debug, Clone)]
struct Printed {
    value: f64,
    half_unit: f64,
    text: String,
}

impl Printed {
    fn matches(&self, t: f64) -> bool {
        (t - self.value).abs() <= self.half_unit * (1.0 + 1e-9)
    }
}

/// Bounds the README prints that a test sets rather than a case file: (a text of the row, the
/// code, the bound, the test file, the text that sets it there).
const SET_IN_TESTS: &[(&str, &str, f64, &str, &str)] = &[(
    "Chung & Ooi",
    "yade",
    1e-4,
    "tests/live/cross_code.rs",
    "rel <= 1e-4,\n                \"{name}: YADE",
)];

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The case files a row's first cell names: backticked names (`-edge` after `sphere-mesh-face`
/// is `sphere-mesh-edge`; `cases/chung-ooi/` is every file there).
fn cases_of(cell: &str) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut last = String::new();
    for (i, token) in cell.split('`').enumerate() {
        if i % 2 == 0 {
            continue;
        }
        if let Some(dir) = token.strip_suffix('/') {
            let mut inside: Vec<PathBuf> = std::fs::read_dir(repo().join(dir))
                .unwrap_or_else(|e| panic!("README names the folder {dir}: {e}"))
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                .collect();
            inside.sort();
            assert!(
                !inside.is_empty(),
                "README names {dir}, which holds no case file"
            );
            files.extend(inside);
            continue;
        }
        let name = match token.strip_prefix('-') {
            Some(rest) => {
                let stem = last.rsplit_once('-').map_or("", |(s, _)| s);
                format!("{stem}-{rest}")
            }
            None => token.to_string(),
        };
        let path = repo().join("cases").join(format!("{name}.toml"));
        assert!(
            path.exists(),
            "README's validation table names `{name}`, not in cases/"
        );
        files.push(path);
        last = name;
    }
    files
}

fn tolerances(files: &[PathBuf], code: &str) -> Tolerances {
    let mut out = Tolerances::default();
    for file in files {
        let text = std::fs::read_to_string(file).unwrap();
        let doc: toml::Table = toml::from_str(&text).unwrap();
        let Some(observes) = doc.get("observe").and_then(|o| o.as_array()) else {
            continue;
        };
        for observe in observes {
            let Some(t) = observe.get("tolerance").and_then(|t| t.get(code)) else {
                continue;
            };
            let quantity = observe
                .get("quantity")
                .and_then(|q| q.as_str())
                .unwrap_or("?");
            let at = format!("{} {quantity}", file.file_name().unwrap().to_string_lossy());
            match t {
                toml::Value::Float(x) => out.numbers.push((*x, at)),
                toml::Value::Integer(x) => out.numbers.push((*x as f64, at)),
                toml::Value::String(s) if s == "lever-arm" => out.lever_arm = true,
                _ => {}
            }
        }
    }
    out
}

/// The top-level parenthesised groups of a cell.
fn groups(cell: &str) -> Vec<&str> {
    let (mut out, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, c) in cell.char_indices() {
        match c {
            '(' => {
                if depth == 0 {
                    start = i + 1;
                }
                depth += 1;
            }
            ')' if depth > 0 => {
                depth -= 1;
                if depth == 0 {
                    out.push(&cell[start..i]);
                }
            }
            _ => {}
        }
    }
    out
}

/// Words a group of bounds may hold besides numbers; any other word makes the group a remark
/// (e.g. "(a push per facet: 4e-2 to 7e-1)" gives measured values, not bounds).
const BOUND_WORDS: &[&str] = &[
    "seed",
    "spread",
    "the",
    "hopper's",
    "normal",
    "motion",
    "delta_max",
    "/",
    "2R",
    "sets",
    "equal",
];

/// The bounds a group prints, or None when it is a remark. "delta_max / 2R" stands for the
/// lever-arm bound (its numbers are that bound resolved, not tolerances of a file); "sets equal"
/// is the bound 0; 4060 and 706 name the fills.
fn bounds(group: &str) -> Option<(Vec<Printed>, bool)> {
    let tokens: Vec<&str> = group
        .split(|c: char| c.is_whitespace() || ",;:=".contains(c))
        .filter(|t| !t.is_empty())
        .collect();
    let lever = group.contains("delta_max / 2R");
    let mut printed = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let t = tokens[i];
        if let Ok(x) = t.parse::<f64>() {
            let percent = tokens.get(i + 1) == Some(&"%");
            if !percent && !t.contains(['.', 'e']) && (t == "4060" || t == "706") {
                i += 1;
                continue;
            }
            let (mantissa, exponent) = t.split_once('e').unwrap_or((t, "0"));
            let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
            let scale = if percent { 1e-2 } else { 1.0 };
            let unit = 10f64.powi(exponent.parse::<i32>().unwrap() - decimals) * scale;
            if !lever {
                printed.push(Printed {
                    value: x * scale,
                    half_unit: unit / 2.0,
                    text: format!("{t}{}", if percent { " %" } else { "" }),
                });
            }
            i += if percent { 2 } else { 1 };
        } else if BOUND_WORDS.contains(&t) {
            i += 1;
        } else {
            return None;
        }
    }
    if group.contains("sets equal") {
        printed.push(Printed {
            value: 0.0,
            half_unit: 0.0,
            text: "sets equal".into(),
        });
    }
    Some((printed, lever))
}

/// The rows of the table under "## Validation", each with its line number in the README.
fn table(readme: &str) -> Vec<(usize, Vec<String>)> {
    let lines: Vec<&str> = readme.lines().collect();
    let start = lines
        .iter()
        .position(|l| *l == "## Validation")
        .expect("a Validation section");
    let end = lines[start + 1..]
        .iter()
        .position(|l| l.starts_with("## "))
        .map_or(lines.len(), |k| start + 1 + k);
    (start..end)
        .filter(|&n| lines[n].starts_with('|'))
        .map(|n| {
            let cells = lines[n]
                .trim_matches('|')
                .split(" | ")
                .map(|c| c.trim().to_string());
            (n + 1, cells.collect::<Vec<_>>())
        })
        .filter(|(_, cells)| cells[0] != "case" && !cells[0].starts_with("---"))
        .collect()
}

/// Checks one README text against the case files; the errors, one per mismatch.
fn check(readme: &str) -> Vec<String> {
    let mut errors = Vec::new();
    let rows = table(readme);
    assert!(
        rows.len() >= 10,
        "README's validation table has {} rows",
        rows.len()
    );
    for (line, cells) in rows {
        assert_eq!(cells.len(), 6, "README.md:{line}: {} cells", cells.len());
        let files = cases_of(&cells[0]);
        assert!(!files.is_empty(), "README.md:{line} names no case");
        let mut columns: Vec<(Vec<Printed>, bool)> = Vec::new();
        for (column, code) in [
            (2, "liggghts"),
            (3, "yade"),
            (4, "lammps"),
            (5, "closed-form"),
        ] {
            let mut tol = tolerances(&files, code);
            for (row, c, bound, file, text) in SET_IN_TESTS {
                if cells[0].contains(row) && *c == code {
                    let source = std::fs::read_to_string(repo().join(file)).unwrap();
                    assert!(
                        source.contains(text),
                        "{file} no longer sets {code}'s {bound:e}"
                    );
                    tol.numbers.push((*bound, (*file).to_string()));
                }
            }
            let mut printed: Vec<Printed> = Vec::new();
            let mut lever = false;
            for group in groups(&cells[column]) {
                // "(the same bounds)": the LIGGGHTS column's.
                if group.trim() == "the same bounds" && (column == 3 || column == 4) {
                    let (liggghts, l) = &columns[0];
                    printed.extend(liggghts.iter().cloned());
                    lever |= l;
                } else if let Some((b, l)) = bounds(group) {
                    printed.extend(b);
                    lever |= l;
                }
            }
            for p in &printed {
                if !tol.numbers.iter().any(|(t, _)| p.matches(*t)) {
                    errors.push(format!(
                        "README.md:{line}: {code} bound {} is no {code} tolerance of {:?} ({:?})",
                        p.text,
                        files
                            .iter()
                            .map(|f| f.file_name().unwrap())
                            .collect::<Vec<_>>(),
                        tol.numbers.iter().map(|t| t.0).collect::<Vec<_>>()
                    ));
                }
            }
            for (t, at) in &tol.numbers {
                if !printed.iter().any(|p| p.matches(*t)) {
                    errors.push(format!(
                        "README.md:{line}: {at}'s {code} tolerance {t} is not printed in its row"
                    ));
                }
            }
            if lever && !tol.lever_arm {
                errors.push(format!(
                    "README.md:{line}: {code} prints a lever-arm bound no case has"
                ));
            }
            if tol.lever_arm && !lever {
                errors.push(format!(
                    "README.md:{line}: a {code} lever-arm bound is not printed"
                ));
            }
            columns.push((printed, lever));
        }
    }
    errors
}

#[test]
fn the_readme_prints_the_bounds_the_case_files_test() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let errors = check(&readme);
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}

/// The check can fail: a bound changed in the README's text, in a test's cell and in a
/// closed form's, each is caught.
#[test]
fn a_changed_bound_is_caught() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    for (from, to) in [
        ("(seed spread, 5.5 %)", "(seed spread, 7.5 %)"),
        ("3e-16 oblique (1e-9)", "3e-16 oblique (1e-8)"),
        ("5.7e-4 (1e-3)", "5.7e-4 (2e-3)"),
    ] {
        assert!(readme.contains(from), "the README no longer holds {from}");
        let errors = check(&readme.replacen(from, to, 1));
        assert!(!errors.is_empty(), "changing {from} to {to} went unnoticed");
    }
}
