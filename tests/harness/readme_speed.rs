//! The README's speed table against LAMMPS and LIGGGHTS is the `summary.csv` of the bench it
//! names (run I, recorded under reference/results/I-11350/): every ratio printed, to the two
//! digits printed, is that file's, and every row of the file is printed. A number edited in
//! the README, or a bench re-recorded without the README, fails here.

use crate::common;

use common::read_csv;
use std::collections::BTreeMap;
use std::path::Path;

const SUMMARY: &str = "reference/results/I-11350/summary.csv";

/// The rows of `summary.csv`, each a map from column to text.
fn summary() -> Vec<BTreeMap<String, String>> {
    read_csv(&Path::new(env!("CARGO_MANIFEST_DIR")).join(SUMMARY)).1
}

/// The cells of the README's table whose header has "over LAMMPS", row by row.
fn readme_rows() -> Vec<Vec<String>> {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let mut lines = text.lines().skip_while(|l| !l.contains("| over LAMMPS |"));
    assert!(
        lines.next().is_some(),
        "no speed table with an `over LAMMPS` column"
    );
    lines
        .skip(1)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

/// A ratio as the README prints it.
fn two_digits(row: &BTreeMap<String, String>, column: &str) -> String {
    format!("{:.2}", row[column].parse::<f64>().unwrap())
}

#[test]
fn the_speed_table_is_the_recorded_bench() {
    let rows = summary();
    let find = |code: &str, integrator: Option<&str>, threads: &str| {
        rows.iter()
            .find(|r| {
                r["code"] == code
                    && r["threads"] == threads
                    && integrator.is_none_or(|k| r["integrator"] == k)
            })
            .unwrap_or_else(|| panic!("{SUMMARY}: no {code} {integrator:?} {threads} row"))
    };
    let mut printed = 0;
    for cells in readme_rows() {
        let [label, cores, lammps, liggghts, speedup] = &cells[..] else {
            panic!("a speed row of 5 cells: {cells:?}")
        };
        let integrator = match label.as_str() {
            l if l.starts_with("Gear-5") => Some("gear5"),
            l if l.starts_with("velocity Verlet") => Some("verlet"),
            _ => None,
        };
        if let Some(k) = integrator {
            let r = find("gbpm", Some(k), cores);
            assert_eq!(
                *lammps,
                two_digits(r, "time_over_lammps"),
                "{label}, {cores}"
            );
            assert_eq!(
                *liggghts,
                two_digits(r, "time_over_liggghts"),
                "{label}, {cores}"
            );
            let expected = match cores.as_str() {
                "1" => String::new(),
                _ => two_digits(r, "speedup"),
            };
            assert_eq!(*speedup, expected, "{label}, {cores}");
            printed += 1;
            continue;
        }
        let code = match label.as_str() {
            "(LAMMPS itself)" => "lammps",
            "(LIGGGHTS itself)" => "liggghts",
            other => panic!("a speed row of neither gbpm nor a reference code: {other}"),
        };
        assert_eq!(cores, "1, 2", "{label}");
        let (one, two) = (find(code, None, "1"), find(code, None, "2"));
        let over_liggghts = match code {
            "lammps" => format!(
                "{}, {}",
                two_digits(one, "time_over_liggghts"),
                two_digits(two, "time_over_liggghts")
            ),
            _ => String::new(),
        };
        assert_eq!((lammps.as_str(), liggghts), ("", &over_liggghts), "{label}");
        assert_eq!(*speedup, two_digits(two, "speedup"), "{label}");
        printed += 2;
    }
    assert_eq!(printed, rows.len(), "every row of {SUMMARY} is printed");
}
