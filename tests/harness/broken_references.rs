//! A corrupt reference never passes: each corruption of a real recording (LIGGGHTS's and
//! YADE's two-sphere run, copied to a temporary folder) is an error that names the file, the
//! line where there is one, and the reason. The corpus: empty and truncated files, a frame
//! missing, written twice or extra, NaN and inf in each column the comparison reads, ids
//! duplicated, missing or not integers, counts that disagree with their rows, a reference
//! that ran fewer or more steps than the case, the pairs and energy files broken alike; and
//! outputs a live run did not write (missing, or stale from an earlier run).
//!
//! Each corruption runs the comparison's whole read path (`load_reference`, `compare`,
//! `closed_forms`, as `gbpm compare` does), and the untouched copy must pass it, so that a
//! corruption's error is the corruption's, not the fixture's.

use gbpm::case::Case;
use gbpm::harness::compare::{self, Code};
use gbpm::integrate::IntegratorKind;
use gbpm::neighbour::SearchKind;
use std::path::{Path, PathBuf};

fn recording(code: Code) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("reference")
        .join(code.name())
        .join("two-sphere")
}

/// The two-sphere case, with `overrides` (`time.steps`...).
fn case(overrides: &[(&str, &str)]) -> Case {
    let path = compare::suite::find("two-sphere").unwrap();
    let sets: Vec<(String, String)> = overrides
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    gbpm::case::load::load_with(&path, &sets).unwrap().remove(0)
}

/// A copy of `code`'s recording under `root/CODE/two-sphere` (the layout of `reference/`).
fn copy(code: Code, root: &Path) -> PathBuf {
    let dir = root.join(code.name()).join("two-sphere");
    std::fs::create_dir_all(&dir).unwrap();
    for entry in std::fs::read_dir(recording(code)).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), dir.join(entry.file_name())).unwrap();
    }
    dir
}

/// The comparison of gbpm with the outputs in `dir`: its rows, or the error's text.
fn outcome(code: Code, case: &Case, dir: &Path) -> Result<Vec<compare::Metric>, String> {
    let ours =
        compare::run_gbpm(case, IntegratorKind::Verlet, SearchKind::NeighbourhoodGrid).unwrap();
    let theirs = compare::load_reference(code, case, dir).map_err(|e| e.to_string())?;
    let mut rows = compare::compare(case, code, &ours, &theirs).map_err(|e| e.to_string())?;
    rows.extend(compare::closed_forms(case, &ours, &[(code, &theirs)]).map_err(|e| e.to_string())?);
    Ok(rows)
}

/// A text edit: the file's text in, the corrupted text out.
type Edit = Box<dyn Fn(&str) -> String>;

/// One corruption of one file and the pieces its error must hold (the file's name first).
struct Corruption {
    name: &'static str,
    file: &'static str,
    edit: Edit,
    expect: Vec<String>,
}

fn lines(text: &str) -> Vec<String> {
    text.lines().map(String::from).collect()
}

fn join(lines: &[String]) -> String {
    lines.iter().map(|l| format!("{l}\n")).collect()
}

/// Field `col` (0-based, whitespace-separated) of line `n` (1-based) set to `value`.
fn set_field(n: usize, col: usize, value: &'static str) -> Edit {
    Box::new(move |t| {
        let mut l = lines(t);
        let mut f: Vec<String> = l[n - 1].split_whitespace().map(String::from).collect();
        f[col] = value.to_string();
        l[n - 1] = f.join(" ");
        join(&l)
    })
}

/// Line `n` replaced by `value`.
fn set_line(n: usize, value: &'static str) -> Edit {
    Box::new(move |t| {
        let mut l = lines(t);
        l[n - 1] = value.to_string();
        join(&l)
    })
}

/// Lines `a..=b` removed.
fn remove(a: usize, b: usize) -> Edit {
    Box::new(move |t| {
        let mut l = lines(t);
        l.drain(a - 1..b);
        join(&l)
    })
}

/// Lines `a..=b` written again right after themselves.
fn duplicate(a: usize, b: usize) -> Edit {
    Box::new(move |t| {
        let mut l = lines(t);
        let copy: Vec<String> = l[a - 1..b].to_vec();
        l.splice(b..b, copy);
        join(&l)
    })
}

/// Lines `a..=b` appended at the end with `from` replaced by `to`.
fn append(a: usize, b: usize, from: &'static str, to: &'static str) -> Edit {
    Box::new(move |t| {
        let l = lines(t);
        let extra: Vec<String> = l[a - 1..b].iter().map(|x| x.replace(from, to)).collect();
        join(&l) + &join(&extra)
    })
}

/// The text cut `back` bytes before its end.
fn cut(back: usize) -> Edit {
    Box::new(move |t| t[..t.len() - back].to_string())
}

/// The text cut halfway through its last line.
fn cut_last_line() -> Edit {
    Box::new(|t| {
        let body = t.trim_end_matches('\n');
        let start = body.rfind('\n').map_or(0, |k| k + 1);
        body[..start + (body.len() - start) / 2].to_string()
    })
}

/// The text's first `n` lines.
fn head(n: usize) -> Edit {
    Box::new(move |t| join(&lines(t)[..n]))
}

fn empty() -> Edit {
    Box::new(|_| String::new())
}

/// The 1-based line of `needle` (a whole line, trimmed) in `file` of `code`'s recording.
fn line_of(code: Code, file: &str, needle: &str) -> usize {
    let text = std::fs::read_to_string(recording(code).join(file)).unwrap();
    text.lines()
        .position(|l| l.trim() == needle)
        .unwrap_or_else(|| panic!("{file} has no line `{needle}`"))
        + 1
}

fn c(name: &'static str, file: &'static str, edit: Edit, expect: &[&str]) -> Corruption {
    Corruption {
        name,
        file,
        edit,
        expect: std::iter::once(file.to_string())
            .chain(expect.iter().map(|s| s.to_string()))
            .collect(),
    }
}

/// Every corruption of the recording of LIGGGHTS or LAMMPS, whose dumps and logs share their
/// format. The dump holds 41 frames of 11 lines (frame k from line 11 k + 1, its atoms at
/// 11 k + 10 and 11 k + 11); step 200 is frame 2.
fn lammps_family(code: Code) -> Vec<Corruption> {
    let (d, p) = ("dump.txt", "pairs.txt");
    let (l, program) = match code {
        Code::Liggghts => ("log.liggghts", "LIGGGHTS"),
        Code::Lammps => ("log.lammps", "LAMMPS"),
        Code::Yade => unreachable!("YADE writes its own formats"),
    };
    // The pairs file: step 200's block, its one row (atoms 1 and 2), the last block.
    let p200 = line_of(code, p, "200") - 1;
    let p200_row = p200 + 9;
    let p300 = line_of(code, p, "300") - 1;
    let p4000 = line_of(code, p, "4000") - 1;
    let p_end = std::fs::read_to_string(recording(code).join(p))
        .unwrap()
        .lines()
        .count();
    // The log: the thermo rows of steps 200 and 4000, and the loop time.
    let log = std::fs::read_to_string(recording(code).join(l)).unwrap();
    let row = |step: &str| {
        log.lines()
            .position(|x| x.split_whitespace().next() == Some(step) && x.contains("e-"))
            .unwrap()
            + 1
    };
    let (t200, t4000) = (row("200"), row("4000"));
    let loop_line = log
        .lines()
        .position(|x| x.starts_with("Loop time"))
        .unwrap()
        + 1;
    let loop_time: &'static str = String::leak(
        log.lines().nth(loop_line - 1).unwrap()["Loop time of ".len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .to_string(),
    );
    // The log's first line, where an ERROR line is appended.
    let first: &'static str = String::leak(log.lines().next().unwrap().to_string());
    let stopped: &'static str = String::leak(format!("{program} stopped with `ERROR: Lost atoms"));
    let leak = |n: usize| -> &'static str { String::leak(format!("line {n}:")) };
    vec![
        c("empty dump", d, empty(), &["empty file"]),
        c(
            "dump cut mid-line",
            d,
            cut_last_line(),
            &["line 451:", "fields where the header names 11"],
        ),
        c(
            "dump cut inside its last number",
            d,
            cut(2),
            &["line 451:", "no newline", "truncated"],
        ),
        c(
            "dump cut mid-number",
            d,
            cut(4),
            // LIGGGHTS's last number cut to `...e+`, LAMMPS's (a trailing blank) to `...e`.
            &[
                "line 451:",
                "omegaz `0.0000000000000000e",
                "is not a number",
            ],
        ),
        c(
            "dump cut mid-frame",
            d,
            head(449),
            &["line 450:", "2 rows announced, fewer present"],
        ),
        c(
            "dump cut after a frame's header",
            d,
            head(444),
            &["line 445:", "file ends where `ITEM: BOX BOUNDS`"],
        ),
        c(
            "dump frame removed",
            d,
            remove(23, 33),
            &["no frame at step 200"],
        ),
        c(
            "dump last frame removed",
            d,
            remove(441, 451),
            &["no frame at step 4000", "stopped early"],
        ),
        c(
            "dump frame written twice",
            d,
            duplicate(23, 33),
            &["line 35:", "step 200 after step 200"],
        ),
        c(
            "dump extra frame",
            d,
            append(441, 451, "4000", "4100"),
            &["frame at step 4100", "past the case's 4000 steps"],
        ),
        c(
            "dump NaN position",
            d,
            set_field(32, 2, "nan"),
            &["line 32:", "x `nan` is not a finite number"],
        ),
        c(
            "dump NaN position (NaN)",
            d,
            set_field(32, 3, "NaN"),
            &["line 32:", "y `NaN` is not a finite number"],
        ),
        c(
            "dump inf position",
            d,
            set_field(33, 4, "inf"),
            &["line 33:", "z `inf` is not a finite number"],
        ),
        c(
            "dump NaN velocity",
            d,
            set_field(32, 5, "nan"),
            &["line 32:", "vx `nan` is not a finite number"],
        ),
        c(
            "dump -inf velocity",
            d,
            set_field(33, 7, "-inf"),
            &["line 33:", "vz `-inf` is not a finite number"],
        ),
        c(
            "dump NaN omega",
            d,
            set_field(32, 8, "nan"),
            &["line 32:", "omegax `nan` is not a finite number"],
        ),
        c(
            "dump infinity omega",
            d,
            set_field(33, 10, "infinity"),
            &["line 33:", "omegaz `infinity` is not a finite number"],
        ),
        c(
            "dump NaN radius",
            d,
            set_field(32, 1, "nan"),
            &["line 32:", "radius `nan` is not a finite number"],
        ),
        c(
            "dump inf radius",
            d,
            set_field(33, 1, "inf"),
            &["line 33:", "radius `inf` is not a finite number"],
        ),
        c(
            "dump negative radius",
            d,
            set_field(33, 1, "-1e-3"),
            &["line 33:", "radius `-0.001` is not positive"],
        ),
        c(
            "dump duplicate id",
            d,
            set_field(33, 0, "1"),
            &[
                "line 33:",
                "step 200: id 1 appears twice (first at line 32)",
            ],
        ),
        c(
            "dump missing id",
            d,
            set_field(33, 0, "3"),
            &["line 33:", "id 3 is not one of the case's atoms 1 to 2"],
        ),
        c(
            "dump id 0",
            d,
            set_field(32, 0, "0"),
            &["line 32:", "id 0 is not one of the case's atoms"],
        ),
        c(
            "dump id 1.5",
            d,
            set_field(32, 0, "1.5"),
            &["line 32:", "id `1.5` is not an integer"],
        ),
        c(
            "dump id x",
            d,
            set_field(32, 0, "x"),
            &["line 32:", "id `x` is not an integer"],
        ),
        c(
            "dump id -1",
            d,
            set_field(32, 0, "-1"),
            &["line 32:", "id `-1` is not an integer"],
        ),
        c(
            "dump row with an extra field",
            d,
            set_line(32, "1 1e-3 0 0 0 0 0 0 0 0 0 0"),
            &["line 32:", "12 fields where the header names 11"],
        ),
        c(
            "dump count above its rows",
            d,
            set_line(26, "3"),
            &["line 32:", "3 rows announced, fewer present"],
        ),
        c(
            "dump count below its rows",
            d,
            set_line(26, "1"),
            &["line 33:", "expected `ITEM: TIMESTEP`"],
        ),
        c(
            "dump last count above its rows",
            d,
            set_line(444, "3"),
            &["line 450:", "3 rows announced"],
        ),
        c(
            "dump step not a number",
            d,
            set_line(24, "2x0"),
            &["line 24:", "expected a whole number"],
        ),
        c(
            "dump column missing",
            d,
            set_line(31, "ITEM: ATOMS id radius x y z vx vy vz omegax omegay"),
            &["line 31:", "missing column `omegaz`"],
        ),
        c("empty pairs", p, empty(), &["empty file"]),
        c(
            "pairs cut mid-line",
            p,
            cut_last_line(),
            &[leak(p_end), "expected two id columns, found [\"c_"],
        ),
        c(
            "pairs cut inside a row",
            p,
            Box::new(move |t| {
                join(&lines(t)[..p200_row])
                    .trim_end_matches([' ', '\n'])
                    .trim_end_matches(char::is_numeric)
                    .to_string()
            }),
            &[leak(p200_row), "1 fields where the header names 2"],
        ),
        c(
            "pairs cut mid-frame",
            p,
            head(p200 + 3),
            &[leak(p200 + 4), "file ends where `ITEM: BOX BOUNDS`"],
        ),
        c(
            "pairs frame removed",
            p,
            remove(p200, p300 - 1),
            &["no frame of contact pairs at step 200"],
        ),
        c(
            "pairs last frame removed",
            p,
            head(p4000 - 1),
            &["no frame of contact pairs at step 4000", "stopped early"],
        ),
        c(
            "pairs frame written twice",
            p,
            duplicate(p200, p300 - 1),
            &[leak(p300 + 1), "step 200 after step 200"],
        ),
        c(
            "pairs extra frame",
            p,
            append(p4000, p_end, "4000", "4100"),
            &[
                "frame of contact pairs at step 4100",
                "past the case's 4000",
            ],
        ),
        c(
            "pairs NaN id",
            p,
            set_field(p200_row, 0, "nan"),
            &[leak(p200_row), "id `nan` is not an integer"],
        ),
        c(
            "pairs inf id",
            p,
            set_field(p200_row, 1, "inf"),
            &[leak(p200_row), "id `inf` is not an integer"],
        ),
        c(
            "pairs id 0",
            p,
            set_field(p200_row, 0, "0"),
            &[leak(p200_row), "id 0 is not one of the case's atoms 1 to 2"],
        ),
        c(
            "pairs id out of range",
            p,
            set_field(p200_row, 1, "3"),
            &[leak(p200_row), "id 3 is not one of the case's atoms"],
        ),
        c(
            "pairs id 1.5",
            p,
            set_field(p200_row, 0, "1.5"),
            &[leak(p200_row), "id `1.5` is not an integer"],
        ),
        c(
            "pairs id x",
            p,
            set_field(p200_row, 1, "x"),
            &[leak(p200_row), "id `x` is not an integer"],
        ),
        c(
            "pairs self pair",
            p,
            set_line(p200_row, "2 2"),
            &[leak(p200_row), "atom 2 paired with itself"],
        ),
        c(
            "pairs pair twice",
            p,
            Box::new(move |t| {
                let mut l = lines(t);
                l[p200 + 2] = "2".into();
                l.insert(p200_row, "2 1".into());
                join(&l)
            }),
            &[leak(p200_row + 1), "the pair (2, 1) appears twice"],
        ),
        c(
            "pairs count above its rows",
            p,
            set_line(p200 + 3, "2"),
            &[leak(p200_row), "2 rows announced, fewer present"],
        ),
        c(
            "pairs count below its rows",
            p,
            set_line(p200 + 3, "0"),
            &[leak(p200_row), "expected `ITEM: TIMESTEP`, found `1 2"],
        ),
        c(
            "pairs row with one field",
            p,
            set_line(p200_row, "1"),
            &[leak(p200_row), "1 fields where the header names 2"],
        ),
        c("empty log", l, empty(), &["empty file"]),
        c(
            "log NaN kinetic energy",
            l,
            set_field(t200, 2, "nan"),
            &[leak(t200), "ket `nan` is not a finite number"],
        ),
        c(
            "log inf kinetic energy",
            l,
            set_field(t200, 2, "inf"),
            &[leak(t200), "ket `inf` is not a finite number"],
        ),
        c(
            "log NaN rotational energy",
            l,
            set_field(t4000, 3, "NaN"),
            &[leak(t4000), "rke `NaN` is not a finite number"],
        ),
        c(
            "log -inf rotational energy",
            l,
            set_field(t200, 3, "-inf"),
            &[leak(t200), "rke `-inf` is not a finite number"],
        ),
        c(
            "log thermo row cut",
            l,
            set_line(t200, "     200        2 1.6943653623175856e-06"),
            &[leak(t200), "thermo row of 3 fields under a header of 4"],
        ),
        c(
            "log thermo row removed",
            l,
            remove(t200, t200),
            &["no thermo row at step 200"],
        ),
        c(
            "log thermo row written twice",
            l,
            duplicate(t200, t200),
            &[leak(t200 + 1), "step 200 after step 200"],
        ),
        c(
            "log thermo atoms not an integer",
            l,
            set_field(t200, 1, "2.5"),
            &[leak(t200), "atom count `2.5` is not an integer"],
        ),
        c(
            "log cut before the loop time",
            l,
            head(t4000),
            &["did not finish"],
        ),
        c(
            "log cut mid-line",
            l,
            cut_last_line(),
            &["no newline", "truncated"],
        ),
        c(
            "log NaN loop time",
            l,
            Box::new(move |t| {
                let mut x = lines(t);
                x[loop_line - 1] = x[loop_line - 1].replacen(loop_time, "nan", 1);
                join(&x)
            }),
            &[leak(loop_line), "loop time `nan` is not a finite number"],
        ),
        c(
            "log with an ERROR",
            l,
            append(1, 1, first, "ERROR: Lost atoms: original 2 current 1 ("),
            &[stopped],
        ),
    ]
}

/// Every corruption of YADE's recording. frames.txt holds, per dump, `frame STEP 2`, two
/// sphere rows, `pairs STEP N` and N rows; thermo.txt one row per dump.
fn yade() -> Vec<Corruption> {
    let (f, t, w) = ("frames.txt", "thermo.txt", "timing.txt");
    let code = Code::Yade;
    let f200 = line_of(code, f, "frame 200 2");
    let f300 = line_of(code, f, "frame 300 2");
    let f4000 = line_of(code, f, "frame 4000 2");
    let frames = std::fs::read_to_string(recording(code).join(f)).unwrap();
    let f_end = frames.lines().count();
    // Step 200's pairs header and its one row.
    let (p200, p200_row) = (f200 + 3, f200 + 4);
    assert_eq!(frames.lines().nth(p200 - 1), Some("pairs 200 1"));
    let t200 = 3;
    let leak = |n: usize| -> &'static str { String::leak(format!("line {n}:")) };
    vec![
        c("empty frames", f, empty(), &["empty file"]),
        c(
            "frames cut mid-line",
            f,
            cut_last_line(),
            &[leak(f_end), "expected `pairs STEP COUNT`"],
        ),
        c(
            "frames cut inside its last number",
            f,
            cut(1),
            &[leak(f_end), "no newline"],
        ),
        c(
            "frames cut mid-frame",
            f,
            head(f4000 + 1),
            &[leak(f4000 + 2), "file ends after 1 of 2 spheres"],
        ),
        c(
            "frames frame removed",
            f,
            remove(f200, f300 - 1),
            &["no frame at step 200"],
        ),
        c(
            "frames last frame removed",
            f,
            head(f4000 - 1),
            &["no frame at step 4000", "stopped early"],
        ),
        c(
            "frames frame written twice",
            f,
            duplicate(f200, f300 - 1),
            &[leak(f300), "step 200 after step 200"],
        ),
        c(
            "frames extra frame",
            f,
            append(f4000, f_end, "4000", "4100"),
            &["frame at step 4100", "past the case's 4000"],
        ),
        c(
            "frames NaN position",
            f,
            set_field(f200 + 1, 1, "nan"),
            &[leak(f200 + 1), "x `nan` is not a finite number"],
        ),
        c(
            "frames inf position",
            f,
            set_field(f200 + 2, 3, "inf"),
            &[leak(f200 + 2), "z `inf` is not a finite number"],
        ),
        c(
            "frames NaN velocity",
            f,
            set_field(f200 + 1, 4, "nan"),
            &[leak(f200 + 1), "vx `nan` is not a finite number"],
        ),
        c(
            "frames -inf velocity",
            f,
            set_field(f200 + 2, 6, "-inf"),
            &[leak(f200 + 2), "vz `-inf` is not a finite number"],
        ),
        c(
            "frames NaN omega",
            f,
            set_field(f200 + 1, 7, "nan"),
            &[leak(f200 + 1), "wx `nan` is not a finite number"],
        ),
        c(
            "frames inf omega",
            f,
            set_field(f200 + 2, 9, "inf"),
            &[leak(f200 + 2), "wz `inf` is not a finite number"],
        ),
        c(
            "frames NaN radius",
            f,
            set_field(f200 + 1, 10, "nan"),
            &[leak(f200 + 1), "radius `nan` is not a finite number"],
        ),
        c(
            "frames inf radius",
            f,
            set_field(f200 + 2, 10, "inf"),
            &[leak(f200 + 2), "radius `inf` is not a finite number"],
        ),
        c(
            "frames zero radius",
            f,
            set_field(f200 + 2, 10, "0"),
            &[leak(f200 + 2), "radius `0` is not positive"],
        ),
        c(
            "frames duplicate id",
            f,
            set_field(f200 + 2, 0, "0"),
            &[leak(f200 + 2), "step 200: id 0 appears twice"],
        ),
        c(
            "frames missing id",
            f,
            set_field(f200 + 2, 0, "2"),
            &[
                leak(f200 + 2),
                "id 2 is out of range: the case has 2 spheres",
            ],
        ),
        c(
            "frames id 1.5",
            f,
            set_field(f200 + 1, 0, "1.5"),
            &[leak(f200 + 1), "id `1.5` is not an integer"],
        ),
        c(
            "frames id x",
            f,
            set_field(f200 + 1, 0, "x"),
            &[leak(f200 + 1), "id `x` is not an integer"],
        ),
        c(
            "frames row with an extra field",
            f,
            Box::new(move |t| {
                let mut l = lines(t);
                l[f200] += " 0.0";
                join(&l)
            }),
            &[leak(f200 + 1), "expected 11 columns", "found 12"],
        ),
        c(
            "frames count above its rows",
            f,
            set_line(f200, "frame 200 3"),
            &[leak(f200), "3 spheres, expected 2"],
        ),
        c(
            "frames count below its rows",
            f,
            set_line(f200, "frame 200 1"),
            &[leak(f200), "1 spheres, expected 2"],
        ),
        c(
            "frames pairs count above its rows",
            f,
            set_line(p200, "pairs 200 2"),
            &[leak(f300), "expected two sphere ids, found 3 fields"],
        ),
        c(
            "frames pairs count below its rows",
            f,
            set_line(p200, "pairs 200 0"),
            &[leak(p200_row), "expected `frame STEP COUNT`, found `0 1`"],
        ),
        c(
            "frames pairs of another step",
            f,
            set_line(p200, "pairs 300 1"),
            &[
                leak(p200),
                "the pairs of step 300 follow the frame of step 200",
            ],
        ),
        c(
            "frames pair NaN id",
            f,
            set_line(p200_row, "nan 1"),
            &[leak(p200_row), "id `nan` is not an integer"],
        ),
        c(
            "frames pair id 1.5",
            f,
            set_line(p200_row, "0 1.5"),
            &[leak(p200_row), "id `1.5` is not an integer"],
        ),
        c(
            "frames pair out of range",
            f,
            set_line(p200_row, "0 2"),
            &[
                leak(p200_row),
                "the pair (0, 2) is not two different spheres",
            ],
        ),
        c(
            "frames self pair",
            f,
            set_line(p200_row, "1 1"),
            &[
                leak(p200_row),
                "the pair (1, 1) is not two different spheres",
            ],
        ),
        c(
            "frames pair twice",
            f,
            Box::new(move |t| {
                let mut l = lines(t);
                l[p200 - 1] = "pairs 200 2".into();
                l.insert(p200_row, "1 0".into());
                join(&l)
            }),
            &[leak(p200_row + 1), "the pair (1, 0) appears twice"],
        ),
        c(
            "frames pair with three ids",
            f,
            set_line(p200_row, "0 1 1"),
            &[leak(p200_row), "expected two sphere ids, found 3 fields"],
        ),
        c("empty thermo", t, empty(), &["empty file"]),
        c(
            "thermo NaN kinetic energy",
            t,
            set_field(t200, 1, "nan"),
            &["line 3:", "ke `nan` is not a finite number"],
        ),
        c(
            "thermo inf rotational energy",
            t,
            set_field(t200, 2, "inf"),
            &["line 3:", "rke `inf` is not a finite number"],
        ),
        c(
            "thermo row removed",
            t,
            remove(t200, t200),
            &["no thermo row at step 200"],
        ),
        c(
            "thermo row written twice",
            t,
            duplicate(t200, t200),
            &["line 4:", "step 200 after step 200"],
        ),
        c(
            "thermo row cut",
            t,
            set_line(t200, "200 1.694365362317584e-06"),
            &["line 3:", "expected `step ke rke [tx ty tz]`"],
        ),
        c(
            "thermo step 2.5",
            t,
            set_field(t200, 0, "2.5"),
            &["line 3:", "step `2.5` is not an integer"],
        ),
        c(
            "thermo cut inside its last number",
            t,
            cut(1),
            &["line 41:", "no newline"],
        ),
        c(
            "thermo last row removed",
            t,
            remove(41, 41),
            &["no thermo row at step 4000", "stopped early"],
        ),
        c("empty timing", w, empty(), &["did not finish"]),
        c(
            "timing NaN",
            w,
            set_line(1, "nan"),
            &["line 1:", "wall time `nan` is not a finite number"],
        ),
        c(
            "timing inf",
            w,
            set_line(1, "inf"),
            &["line 1:", "wall time `inf` is not a finite number"],
        ),
        c("timing cut", w, cut(1), &["line 1:", "no newline"]),
    ]
}

/// Applies each corruption to a fresh copy and collects every one whose outcome is not the
/// expected error: a pass, a failed row, a panic or another error.
fn check_corpus(code: Code, corpus: Vec<Corruption>) {
    let case = case(&[]);
    let root = tempfile::tempdir().unwrap();
    let clean = copy(code, root.path());
    let rows = outcome(code, &case, &clean).expect("the untouched recording loads");
    assert!(
        rows.iter().all(|m| m.pass()),
        "the untouched recording fails: {rows:?}"
    );
    let mut wrong = Vec::new();
    for corruption in &corpus {
        let root = tempfile::tempdir().unwrap();
        let dir = copy(code, root.path());
        let path = dir.join(corruption.file);
        let text = std::fs::read_to_string(&path).unwrap();
        let broken = (corruption.edit)(&text);
        assert_ne!(
            broken, text,
            "{}: the edit changes nothing",
            corruption.name
        );
        std::fs::write(&path, broken).unwrap();
        let got = std::panic::catch_unwind(|| outcome(code, &case, &dir))
            .unwrap_or_else(|_| Err("PANIC".into()));
        let verdict = match &got {
            Err(e) if corruption.expect.iter().all(|s| e.contains(s.as_str())) => continue,
            Err(e) => format!("another error: {e}"),
            Ok(rows) if rows.iter().all(|m| m.pass()) => "PASSES".to_string(),
            Ok(rows) => format!(
                "a failed row ({}), not the error",
                rows.iter()
                    .filter(|m| !m.pass())
                    .map(|m| m.metric.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        wrong.push(format!(
            "{} ({}): {verdict}; expected an error with {:?}",
            corruption.name, corruption.file, corruption.expect
        ));
    }
    assert!(
        wrong.is_empty(),
        "{} of {} corruptions of the {} recording are not the expected error:\n{}",
        wrong.len(),
        corpus.len(),
        code.name(),
        wrong.join("\n")
    );
}

#[test]
fn every_corruption_of_a_liggghts_recording_is_an_error_at_its_line() {
    check_corpus(Code::Liggghts, lammps_family(Code::Liggghts));
}

#[test]
fn every_corruption_of_a_lammps_recording_is_an_error_at_its_line() {
    check_corpus(Code::Lammps, lammps_family(Code::Lammps));
}

#[test]
fn every_corruption_of_a_yade_recording_is_an_error_at_its_line() {
    check_corpus(Code::Yade, yade());
}

/// A reference that ran another number of steps than the case: longer (frames past the
/// case's end) or shorter (the case's last dumps missing), in every file it wrote.
#[test]
fn a_reference_of_another_run_length_is_an_error() {
    for code in Code::ALL {
        let root = tempfile::tempdir().unwrap();
        let dir = copy(code, root.path());
        let (dump, thermo) = match code {
            Code::Liggghts => ("dump.txt", "log.liggghts"),
            Code::Yade => ("frames.txt", "thermo.txt"),
            Code::Lammps => ("dump.txt", "log.lammps"),
        };
        let e = outcome(code, &case(&[("time.steps", "3000")]), &dir).unwrap_err();
        assert!(
            e.contains(dump) && e.contains("step 3100, past the case's 3000 steps"),
            "{}: {e}",
            code.name()
        );
        let e = outcome(code, &case(&[("time.steps", "5000")]), &dir).unwrap_err();
        assert!(
            e.contains(dump) && e.contains("no frame at step 4100: the reference stopped early"),
            "{}: {e}",
            code.name()
        );
        // The frames right but the energies of a longer run: the thermo file is checked too.
        let path = dir.join(thermo);
        let text = std::fs::read_to_string(&path).unwrap();
        let last = text
            .lines()
            .rfind(|l| l.split_whitespace().next() == Some("4000"))
            .unwrap()
            .to_string();
        let extra = last.replacen("4000", "4100", 1);
        std::fs::write(&path, text.replacen(&last, &format!("{last}\n{extra}"), 1)).unwrap();
        let e = outcome(code, &case(&[]), &dir).unwrap_err();
        assert!(
            e.contains(thermo) && e.contains("thermo row at step 4100, past the case's 4000"),
            "{}: {e}",
            code.name()
        );
    }
}

/// Serialises the tests that start processes: a script still open for writing in one thread
/// while another forks cannot be executed (ETXTBSY).
static SPAWN: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// An executable shell script `name` in `dir` running `body`.
fn script(dir: &Path, name: &str, body: &str) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let path = dir.join(name);
    std::fs::write(&path, format!("#!/bin/sh\n{body}\n")).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    path
}

/// `code`'s recorded outputs copied into `dir`, last modified long ago (2001).
fn old_outputs(code: Code, dir: &Path) {
    std::fs::create_dir_all(dir).unwrap();
    let then = std::time::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000_000);
    for name in compare::outputs(code) {
        let path = dir.join(name);
        std::fs::copy(recording(code).join(name), &path).unwrap();
        let f = std::fs::File::options().write(true).open(&path).unwrap();
        f.set_modified(then).unwrap();
    }
}

/// Each reference program runs with a temporary folder of its own, given as TMPDIR and as
/// Open MPI's session base, there while it runs and removed after it: two runs that shared
/// Open MPI's session directory could fail each other (open-mpi/ompi#3818).
#[test]
fn a_reference_run_has_a_temporary_folder_of_its_own() {
    let _spawn = SPAWN.lock().unwrap_or_else(|e| e.into_inner());
    let case = case(&[]);
    let bin = tempfile::tempdir().unwrap();
    let program = script(
        bin.path(),
        "tells",
        "test -d \"$TMPDIR\" && echo \"$TMPDIR\" > tmp.txt; \
         echo \"$OMPI_MCA_orte_tmpdir_base\" > session.txt; exit 1",
    );
    let mut seen = Vec::new();
    for code in Code::ALL {
        let dir = tempfile::tempdir().unwrap();
        assert!(compare::run_reference_with(code, program.as_os_str(), &case, dir.path()).is_err());
        let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
        let tmp = PathBuf::from(read("tmp.txt").trim());
        assert_eq!(
            read("session.txt").trim(),
            tmp.to_str().unwrap(),
            "{}",
            code.name()
        );
        assert_eq!(
            tmp.parent().unwrap(),
            std::env::temp_dir(),
            "{}",
            code.name()
        );
        assert!(
            !tmp.exists(),
            "{} left its folder {}",
            code.name(),
            tmp.display()
        );
        seen.push(tmp);
    }
    seen.dedup();
    assert_eq!(seen.len(), Code::ALL.len(), "a folder shared: {seen:?}");
}

#[test]
fn remove_outputs_removes_what_a_run_writes_and_nothing_else() {
    let dir = tempfile::tempdir().unwrap();
    let keep = [
        "deck.in",
        "data.lmp",
        "PROVENANCE",
        "notes.txt",
        "script.py",
    ];
    for code in Code::ALL {
        let mut owned: Vec<&str> = compare::outputs(code).to_vec();
        owned.push(compare::STDOUT);
        for name in owned.iter().chain(&keep) {
            std::fs::write(dir.path().join(name), "x\n").unwrap();
        }
        compare::remove_outputs(code, dir.path()).unwrap();
        for name in &owned {
            assert!(
                !dir.path().join(name).exists(),
                "{}: {name} left",
                code.name()
            );
        }
        for name in keep {
            assert!(
                dir.path().join(name).exists(),
                "{}: {name} removed",
                code.name()
            );
        }
        // Nothing to remove is no error.
        compare::remove_outputs(code, dir.path()).unwrap();
    }
}

#[test]
fn check_written_refuses_outputs_missing_or_older_than_the_run() {
    for code in Code::ALL {
        let dir = tempfile::tempdir().unwrap();
        let first = compare::outputs(code)[0];
        let e = compare::check_written(code, dir.path(), std::time::UNIX_EPOCH)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(first) && e.contains(&format!("{} did not write it", code.name())),
            "{e}"
        );
        old_outputs(code, dir.path());
        compare::check_written(code, dir.path(), std::time::UNIX_EPOCH).unwrap();
        let e = compare::check_written(code, dir.path(), std::time::SystemTime::now())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(first) && e.contains("before this run started") && e.contains("stale"),
            "{e}"
        );
    }
}

/// `run_reference_with` and a stand-in program: one that writes nothing while an earlier
/// run's outputs lie in the folder, one that leaves old files, one that fails, and one that
/// writes the recorded outputs afresh (which must pass, so that the others fail for their
/// own reason).
#[test]
fn a_live_run_must_write_every_output_itself() {
    let _spawn = SPAWN.lock().unwrap_or_else(|e| e.into_inner());
    let case = case(&[]);
    for code in Code::ALL {
        let bin = tempfile::tempdir().unwrap();
        let stage = bin.path().join("old");
        old_outputs(code, &stage);
        let names = compare::outputs(code).join(" ");
        let silent = script(bin.path(), "silent", "exit 0");
        let stale = script(
            bin.path(),
            "stale",
            &format!("cd '{}' && cp -p {names} \"$OLDPWD\"", stage.display()),
        );
        let fails = script(
            bin.path(),
            "fails",
            "echo boom; echo; echo -----; echo ERROR: why >&2; exit 3",
        );
        let fresh = script(
            bin.path(),
            "fresh",
            &format!("cd '{}' && cp {names} \"$OLDPWD\"", stage.display()),
        );
        let run = |program: &Path, dir: &Path| {
            compare::run_reference_with(code, program.as_os_str(), &case, dir)
        };

        // An earlier run's outputs in the folder, a program that writes nothing.
        let dir = tempfile::tempdir().unwrap();
        old_outputs(code, dir.path());
        std::fs::write(dir.path().join(compare::STDOUT), "old\n").unwrap();
        let e = run(&silent, dir.path()).unwrap_err().to_string();
        let first = compare::outputs(code)[0];
        assert!(
            e.contains(first) && e.contains(&format!("{} did not write it", code.name())),
            "{}: {e}",
            code.name()
        );
        for name in compare::outputs(code) {
            assert!(
                !dir.path().join(name).exists(),
                "the stale {name} is still there"
            );
        }
        assert_eq!(
            std::fs::read_to_string(dir.path().join(compare::STDOUT)).unwrap(),
            ""
        );

        let e = run(&stale, dir.path()).unwrap_err().to_string();
        assert!(
            e.contains(first) && e.contains("before this run started"),
            "{}: {e}",
            code.name()
        );
        let e = run(&fails, dir.path()).unwrap_err().to_string();
        assert!(
            e.contains("stdout.txt")
                && e.contains("exited with")
                && e.contains("ends:\n  boom\n  ERROR: why"),
            "{}: {e}",
            code.name()
        );
        assert!(
            std::fs::read_to_string(dir.path().join(compare::STDOUT))
                .unwrap()
                .contains("boom")
        );

        let theirs = run(&fresh, dir.path()).unwrap();
        let ours = compare::run_gbpm(&case, IntegratorKind::Verlet, SearchKind::NeighbourhoodGrid)
            .unwrap();
        let rows = compare::compare(&case, code, &ours, &theirs).unwrap();
        assert!(
            !rows.is_empty() && rows.iter().all(|m| m.pass()),
            "{rows:?}"
        );
    }
}

/// `gbpm compare CASE --reference DIR`: the recorded outputs under DIR/CODE/RUN, nothing run;
/// a clean copy passes (exit 0), a corrupt one is exit code 2 with the file and line.
#[test]
fn gbpm_compare_reads_a_reference_folder() {
    let _spawn = SPAWN.lock().unwrap_or_else(|e| e.into_inner());
    let root = tempfile::tempdir().unwrap();
    copy(Code::Liggghts, root.path());
    copy(Code::Yade, root.path());
    let out = tempfile::tempdir().unwrap();
    let gbpm = |root: &Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_gbpm"))
            .args([
                "compare",
                "two-sphere",
                "--code",
                "liggghts,yade",
                "--reference",
            ])
            .arg(root)
            .arg("--out")
            .arg(out.path())
            .arg("--replace")
            .output()
            .unwrap()
    };
    let o = gbpm(root.path());
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(stdout.contains("compare.csv: pass"), "{stdout}");
    let run = out.path().join("two-sphere");
    assert!(
        run.join("liggghts").join("deck.in").is_file(),
        "the deck is written"
    );
    assert!(
        !run.join("liggghts").join("dump.txt").exists(),
        "nothing ran"
    );

    let dump = root.path().join("liggghts/two-sphere/dump.txt");
    let text = std::fs::read_to_string(&dump).unwrap();
    std::fs::write(&dump, set_field(32, 0, "1.5")(&text)).unwrap();
    let o = gbpm(root.path());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("dump.txt: line 32: id `1.5` is not an integer"),
        "{stderr}"
    );

    let empty = tempfile::tempdir().unwrap();
    let o = gbpm(empty.path());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("no recorded liggghts outputs of two-sphere"),
        "{stderr}"
    );
}

/// The checks refuse only what is broken: every recording under `reference/` (each code, each
/// point of each shipped case it ran) loads under them.
#[test]
fn every_recorded_reference_passes_the_checks() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("reference");
    let mut cases = Vec::new();
    for name in compare::suite::list() {
        cases.extend(gbpm::case::load(&compare::suite::find(&name).unwrap()).unwrap());
    }
    for k in [2, 4] {
        cases.push(case(&[]).with_dt_scale(k));
        let wall = gbpm::case::load(&compare::suite::find("sphere-wall").unwrap()).unwrap();
        cases.push(wall[0].clone().with_dt_scale(k));
    }
    let mut loaded = 0;
    for code in Code::ALL {
        for case in &cases {
            let dir = compare::recorded_dir(&root, code, case);
            if dir.is_dir() {
                compare::load_reference(code, case, &dir)
                    .unwrap_or_else(|e| panic!("{} of {}: {e}", code.name(), case.name));
                loaded += 1;
            }
        }
    }
    let folders = ["liggghts", "yade", "lammps"]
        .iter()
        .map(|c| std::fs::read_dir(root.join(c)).unwrap().count())
        .sum::<usize>();
    assert_eq!(loaded, folders, "every recording folder belongs to a case");
}

/// The frames of a LAMMPS-style dump (from `ITEM: TIMESTEP`) or of YADE's `frames.txt` (from
/// `frame STEP N`): (step, lines).
fn frame_blocks(text: &str) -> Vec<(u64, Vec<String>)> {
    let mut blocks: Vec<(u64, Vec<String>)> = Vec::new();
    let lines: Vec<&str> = text.lines().collect();
    for (k, l) in lines.iter().enumerate() {
        let step = match l.strip_prefix("frame ") {
            Some(rest) => rest.split_whitespace().next(),
            None if l.starts_with("ITEM: TIMESTEP") => lines.get(k + 1).copied(),
            None => None,
        };
        match step.and_then(|s| s.trim().parse().ok()) {
            Some(s) => blocks.push((s, vec![l.to_string()])),
            None => blocks
                .last_mut()
                .expect("a frame first")
                .1
                .push(l.to_string()),
        }
    }
    blocks
}

/// Every file of `tests/impossible/CODE/RUN/` (see its README) put into a copy of the
/// recording of RUN makes `gbpm compare --reference` fail with exit code 2 and the error the
/// file expects; the untouched copy passes, so that each failure is the edit's.
/// Reproduced before the fix: 13 of the 34 files passed (exit 0), the others failed by a
/// trajectory row at best, not for their reason.
#[test]
fn every_impossible_frame_fails_compare() {
    let _spawn = SPAWN.lock().unwrap_or_else(|e| e.into_inner());
    let corpus = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/impossible");
    // The shipped case of each run folder: its one point's folder name.
    let shipped: Vec<(String, String)> = (compare::suite::list().into_iter())
        .filter_map(|name| {
            let points = gbpm::case::load(&compare::suite::find(&name).unwrap()).unwrap();
            let [point] = &points[..] else { return None };
            Some((point.folder_name(), name))
        })
        .collect();
    let gbpm = |code: Code, run: &str, root: &Path| {
        let out = tempfile::tempdir().unwrap();
        let case = (shipped.iter().find(|(folder, _)| folder == run))
            .unwrap_or_else(|| panic!("tests/impossible: {run} is no shipped case's run"))
            .1
            .clone();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_gbpm"))
            .args(["compare", &case, "--code", code.name(), "--reference"])
            .arg(root)
            .arg("--out")
            .arg(out.path())
            .output()
            .unwrap();
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        (o.status.code(), text)
    };
    let mut wrong = Vec::new();
    let mut tried = 0;
    for code in Code::ALL {
        let runs = std::fs::read_dir(corpus.join(code.name())).unwrap();
        let mut of_code = 0;
        for run in runs {
            let run = run.unwrap();
            let name = run.file_name().to_string_lossy().to_string();
            let recorded = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("reference")
                .join(code.name())
                .join(&name);
            let fresh = || {
                let root = tempfile::tempdir().unwrap();
                let dir = root.path().join(code.name()).join(&name);
                std::fs::create_dir_all(&dir).unwrap();
                for e in std::fs::read_dir(&recorded).unwrap() {
                    let e = e.unwrap();
                    std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
                }
                (root, dir)
            };
            let (root, _) = fresh();
            let (rc, text) = gbpm(code, &name, root.path());
            assert_eq!(
                rc,
                Some(0),
                "the untouched {} {name} fails: {text}",
                code.name()
            );
            for entry in std::fs::read_dir(run.path()).unwrap() {
                let path = entry.unwrap().path();
                let text = std::fs::read_to_string(&path).unwrap();
                let header = |key: &str| -> Vec<String> {
                    (text.lines())
                        .filter_map(|l| l.strip_prefix(&format!("# {key}: ")))
                        .map(String::from)
                        .collect()
                };
                let (file, expect) = (header("file"), header("expect"));
                let body: String = (text.lines())
                    .filter(|l| !l.starts_with('#'))
                    .map(|l| format!("{l}\n"))
                    .collect();
                let [(step, block)] = &frame_blocks(&body)[..] else {
                    panic!("{}: not one frame", path.display());
                };
                assert!(file.len() == 1 && !expect.is_empty(), "{}", path.display());
                let (root, dir) = fresh();
                let target = dir.join(&file[0]);
                let old = std::fs::read_to_string(&target).unwrap();
                let mut blocks = frame_blocks(&old);
                let at = blocks.iter().position(|(s, _)| s == step);
                let at = at.unwrap_or_else(|| panic!("{}: no step {step}", path.display()));
                assert_ne!(
                    &blocks[at].1,
                    block,
                    "{}: the frame is the recording's",
                    path.display()
                );
                blocks[at].1 = block.clone();
                let new: String = (blocks.iter().flat_map(|(_, b)| b))
                    .map(|l| format!("{l}\n"))
                    .collect();
                std::fs::write(&target, new).unwrap();
                let (rc, got) = gbpm(code, &name, root.path());
                let must = ["error: ".to_string()];
                if rc != Some(2) || !must.iter().chain(&expect).all(|e| got.contains(e.as_str())) {
                    wrong.push(format!("{} (exit {rc:?}): {got}", path.display()));
                }
                tried += 1;
                of_code += 1;
            }
        }
        assert!(of_code > 0, "no impossible frame of {}", code.name());
    }
    assert!(
        wrong.is_empty(),
        "{} of {tried} impossible frames do not fail with their error:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

/// A comparison in which no row is tested is not a pass: LAMMPS cannot run sphere-mesh-face
/// (no mesh walls), so `gbpm compare sphere-mesh-face --code lammps` compares nothing and
/// fails (exit 1) saying so; a `gbpm run` of the same case, which has no closed form, is not a
/// comparison and succeeds, saying that nothing was compared. Reproduced before the fix:
/// both printed `compare.csv: pass` with exit 0.
#[test]
fn a_comparison_with_no_row_tested_fails() {
    let _spawn = SPAWN.lock().unwrap_or_else(|e| e.into_inner());
    let reference = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("reference");
    let out = tempfile::tempdir().unwrap();
    let gbpm = |args: &[&str], out: &Path| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_gbpm"))
            .args(args)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        (o.status.code(), text + &String::from_utf8_lossy(&o.stderr))
    };
    let (rc, text) = gbpm(
        &[
            "compare",
            "sphere-mesh-face",
            "--code",
            "lammps",
            "--reference",
            reference.to_str().unwrap(),
        ],
        &out.path().join("compare"),
    );
    assert_eq!(rc, Some(1), "{text}");
    assert!(
        text.contains("skipped: lammps")
            && text.contains("compare.csv: FAIL: no row tested")
            && !text.contains(": pass"),
        "{text}"
    );
    // The same case with a code that runs it: its rows tested, a pass.
    let (rc, text) = gbpm(
        &[
            "compare",
            "sphere-mesh-face",
            "--code",
            "liggghts,lammps",
            "--reference",
            reference.to_str().unwrap(),
        ],
        &out.path().join("both"),
    );
    assert_eq!(rc, Some(0), "{text}");
    assert!(text.contains("compare.csv: pass"), "{text}");
    let (rc, text) = gbpm(&["-q", "run", "sphere-mesh-face"], &out.path().join("run"));
    assert_eq!(rc, Some(0), "{text}");
    assert!(
        text.contains("no closed form to check: not a comparison") && !text.contains(": pass"),
        "{text}"
    );
}

/// True while process `pid` runs (a zombie, dead but not reaped by its parent, is not).
fn alive(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| {
            let state = s.rsplit_once(") ")?.1.chars().next()?;
            Some(!matches!(state, 'Z' | 'X'))
        })
        .unwrap_or(false)
}

/// The pids a [`hang`] stand-in wrote in `dir` (itself and its background child), once it
/// has written them (waiting up to a minute).
fn hung_pids(dir: &Path) -> Vec<u32> {
    let path = dir.join("pids.txt");
    let start = std::time::Instant::now();
    loop {
        if let Ok(text) = std::fs::read_to_string(&path)
            && text.lines().count() == 2
        {
            return text.lines().map(|l| l.trim().parse().unwrap()).collect();
        }
        assert!(start.elapsed().as_secs() < 60, "the stand-in never started");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// A stand-in that never ends: a child of its own in the background (as mpirun's ranks),
/// both pids and its TMPDIR written to its folder, then a wait for ever.
fn hang(dir: &Path, name: &str) -> PathBuf {
    script(
        dir,
        name,
        "sleep 100000 & echo \"$TMPDIR\" > tmp.txt; echo $$ > pids.tmp; echo $! >> pids.tmp; \
         mv pids.tmp pids.txt; wait",
    )
}

/// A reference program that never exits is killed at its timeout, with its children (its
/// process group), its temporary folder removed, and an error naming the code and the
/// timeout. Reproduced before the fix: `run_reference_with` never returned.
#[test]
fn a_reference_run_that_never_ends_is_killed_at_its_timeout() {
    let _spawn = SPAWN.lock().unwrap_or_else(|e| e.into_inner());
    let case = case(&[]);
    let bin = tempfile::tempdir().unwrap();
    let program = hang(bin.path(), "hangs");
    for code in Code::ALL {
        let dir = tempfile::tempdir().unwrap();
        let watch = compare::Watch {
            timeout: Some(std::time::Duration::from_secs(1)),
            stop: None,
        };
        let start = std::time::Instant::now();
        let e =
            compare::run_reference_watched(code, program.as_os_str(), &case, dir.path(), &watch)
                .unwrap_err();
        assert!(start.elapsed().as_secs() < 30, "{:?}", start.elapsed());
        let text = e.to_string();
        assert!(
            text.contains(&format!(
                "stdout.txt: {} did not finish within its timeout of 1 s",
                code.name()
            )) && text.contains("--timeout"),
            "{text}"
        );
        assert_eq!(e.exit_code(), 2);
        for pid in hung_pids(dir.path()) {
            assert!(!alive(pid), "{}: process {pid} still runs", code.name());
        }
        let tmp = std::fs::read_to_string(dir.path().join("tmp.txt")).unwrap();
        assert!(
            !Path::new(tmp.trim()).exists(),
            "{} left {tmp}",
            code.name()
        );
    }
    // The default: floor plus the case's particle-steps at the slow rate.
    let t = compare::timeout(&case).as_secs_f64();
    let want = compare::TIMEOUT_FLOOR_S + compare::SLOW_S_PER_PARTICLE_STEP * 2.0 * 4000.0;
    assert!((t - want).abs() < 1e-6, "{t} {want}");
}

/// SIGINT or SIGTERM to `gbpm compare` while the reference program runs ends the program
/// and its children, removes its temporary folder, and exits 130 or 143; `--timeout` ends a
/// program that hangs, exit 2 with the code named. The stand-in is `liggghts` first on PATH.
/// Reproduced before the fix: gbpm died by the signal itself (no exit code), the stand-in and
/// its child kept running, and a `gbpm-session*` folder stayed in TMPDIR.
#[test]
fn an_interrupted_compare_ends_its_reference_run_and_cleans_up() {
    let _spawn = SPAWN.lock().unwrap_or_else(|e| e.into_inner());
    let bin = tempfile::tempdir().unwrap();
    hang(bin.path(), "liggghts");
    let path = std::env::join_paths(
        std::iter::once(bin.path().to_path_buf())
            .chain(std::env::split_paths(&std::env::var_os("PATH").unwrap())),
    )
    .unwrap();
    let gbpm = |tmp: &Path, out: &Path, extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_gbpm"))
            .args(["-q", "compare", "two-sphere", "--code", "liggghts", "--out"])
            .arg(out)
            .args(extra)
            .env("PATH", &path)
            .env("TMPDIR", tmp)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let sessions = |tmp: &Path| -> Vec<String> {
        (std::fs::read_dir(tmp).unwrap())
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .filter(|n| n.starts_with("gbpm-session"))
            .collect()
    };
    for (signal, rc) in [("INT", 130), ("TERM", 143)] {
        let tmp = tempfile::tempdir().unwrap();
        let out = tempfile::tempdir().unwrap();
        let child = gbpm(tmp.path(), out.path(), &[]);
        let pids = hung_pids(&out.path().join("two-sphere/liggghts"));
        assert_eq!(
            sessions(tmp.path()).len(),
            1,
            "the run's folder is there while it runs"
        );
        let kill = std::process::Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        let o = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(rc),
            "SIG{signal}: {:?} {stderr}",
            o.status
        );
        assert!(
            stderr.contains(&format!("interrupted by SIG{signal}")),
            "{stderr}"
        );
        for pid in pids {
            assert!(!alive(pid), "SIG{signal}: process {pid} still runs");
        }
        assert_eq!(sessions(tmp.path()), Vec::<String>::new(), "SIG{signal}");
    }
    let tmp = tempfile::tempdir().unwrap();
    let out = tempfile::tempdir().unwrap();
    let o = gbpm(tmp.path(), out.path(), &["--timeout", "1"])
        .wait_with_output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("stdout.txt: liggghts did not finish within its timeout of 1 s"),
        "{stderr}"
    );
    for pid in hung_pids(&out.path().join("two-sphere/liggghts")) {
        assert!(!alive(pid), "process {pid} still runs");
    }
    assert_eq!(sessions(tmp.path()), Vec::<String>::new());
}

/// A thermo row whose kinetic energy no energy of the case gives (1e3 J where two spheres of
/// 10 mg at 0.5 m/s hold 2.6e-6 J), or a negative one, is an error naming the code, file and
/// step, though no observable of two-sphere reads the energies. Reproduced before the fix:
/// both passed.
#[test]
fn an_impossible_kinetic_energy_is_an_error() {
    let case = case(&[]);
    for code in Code::ALL {
        let (file, column) = match code {
            Code::Liggghts => ("log.liggghts", 2),
            Code::Lammps => ("log.lammps", 2),
            Code::Yade => ("thermo.txt", 1),
        };
        for (value, why) in [("1e3", "outside [0, "), ("-1e-9", "outside [0, ")] {
            let root = tempfile::tempdir().unwrap();
            let dir = copy(code, root.path());
            let path = dir.join(file);
            let text = std::fs::read_to_string(&path).unwrap();
            let n = 1
                + (text.lines())
                    .position(|l| l.split_whitespace().next() == Some("2000"))
                    .unwrap();
            std::fs::write(&path, set_field(n, column, value)(&text)).unwrap();
            let e = outcome(code, &case, &dir).map(|_| "PASSES").unwrap_err();
            assert!(
                e.contains(file)
                    && e.contains(&format!(
                        "{}: step 2000: kinetic energy {value}",
                        code.name()
                    ))
                    && e.contains(why),
                "{}: {e}",
                code.name()
            );
        }
    }
}
