//! Reading a case file: the sweep's points, the expressions (`"= ..."`) evaluated at each,
//! and every check, before anything runs. Errors name the file, the line and the field.
//!
//! A point is made by editing the file's TOML in place (a swept field set to its value, an
//! expression replaced by its number) and parsing the result, so that the parser's own line
//! numbers stay the file's.

use super::Case;
use super::file::{CaseFile, SweepFile, SweepMode};
use super::materials::{Material, Materials, PairValues};
use super::particles::{self, Sphere};
use super::validate;
use crate::case::observables::Observable;
use crate::contact::NormalKind;
use crate::error::number;
use crate::particles::Particles;
use crate::simulation::Domain;
use crate::walls::Wall;
use crate::{Error, Real, Result, Vec3};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Largest admissible dt as a fraction of the shortest contact time, unless a case sets its
/// own (see [`crate::scenario::MAX_DT_FRACTION_OF_COLLISION`]).
pub const DEFAULT_DT_FRACTION: Real = crate::scenario::MAX_DT_FRACTION_OF_COLLISION;

/// Reads `path` and expands its sweep: one case per point, checked.
pub fn load(path: &Path) -> Result<Vec<Case>> {
    load_with(path, &[])
}

/// [`load`] with `overrides`: (dotted field, TOML value) pairs set before the sweep, as
/// `--set FIELD=VALUE` does on the command line.
pub fn load_with(path: &Path, overrides: &[(String, String)]) -> Result<Vec<Case>> {
    sweep(path, overrides)?.cases().collect()
}

/// [`load_with`] on a file's text; `path` names it in errors and locates its data files.
pub fn load_str(text: &str, path: &Path, overrides: &[(String, String)]) -> Result<Vec<Case>> {
    Sweep::new(text, path, overrides)?.cases().collect()
}

/// Reads `path` and counts its sweep's points (at most [`crate::limits::MAX_SWEEP_POINTS`]),
/// making none yet: [`Sweep::cases`] makes them one at a time.
pub fn sweep(path: &Path, overrides: &[(String, String)]) -> Result<Sweep> {
    Sweep::new(&read(path)?, path, overrides)
}

/// The text of the case file at `path`; a file that is not UTF-8 is refused with its line.
pub fn read(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    String::from_utf8(bytes).map_err(|e| {
        let (line, reason) = crate::error::not_utf8(&e);
        Error::CaseFile {
            path: super::shown(path),
            line: Some(line),
            field: String::new(),
            reason,
        }
    })
}

/// The points of a file's sweep, each with the file as it reads there (swept fields set,
/// expressions evaluated), parsed but not yet checked.
pub fn expand(
    text: &str,
    path: &Path,
    overrides: &[(String, String)],
) -> Result<Vec<(Point, CaseFile)>> {
    let sweep = Sweep::new(text, path, overrides)?;
    (0..sweep.len).map(|k| sweep.file(k)).collect()
}

/// What the points of a sweep read before they are made.
#[derive(serde::Deserialize)]
struct Header {
    #[serde(default)]
    parameters: BTreeMap<String, Real>,
    #[serde(default)]
    sweep: SweepFile,
    #[serde(default)]
    derive: BTreeMap<String, String>,
}

/// A case file with its `--set` overrides, its sweep counted and bounded: point `k` is made
/// (edited, parsed, checked) only when asked for, so a sweep holds one case at a time.
pub struct Sweep {
    source: Source,
    doc: toml_edit::DocumentMut,
    header: Header,
    len: usize,
}

impl Sweep {
    fn new(text: &str, path: &Path, overrides: &[(String, String)]) -> Result<Sweep> {
        let source = Source::new(text, path)?;
        let mut doc = source.doc.clone();
        for (field, value) in overrides {
            let item = parse_value(value).map_err(|reason| {
                source.error(None, field, format!("--set {field}={value}: {reason}"))
            })?;
            set_field(&mut doc, field, item)
                .map_err(|reason| source.error(None, field, format!("--set: {reason}")))?;
        }
        let expanded = doc.to_string();
        let header: Header =
            toml::from_str(&expanded).map_err(|e| source.parse_error(&e, &expanded))?;
        let len =
            count(&header.sweep).map_err(|(f, r)| source.error(source.line(f.as_str()), &f, r))?;
        Ok(Sweep {
            source,
            doc,
            header,
            len,
        })
    }

    /// The number of points (1 without a sweep).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Never: a file without a sweep is one point.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Every point's case, made and checked in turn.
    pub fn cases(&self) -> impl Iterator<Item = Result<Case>> + '_ {
        (0..self.len).map(|k| self.case(k))
    }

    /// Makes and checks every point, keeping only its name: bad input is refused before
    /// anything runs.
    pub fn check(&self) -> Result<Vec<String>> {
        self.cases().map(|c| c.map(|c| c.name)).collect()
    }

    /// The case of point `k`, checked; its name has the point appended (`NAME/p=v,q=w`).
    pub fn case(&self, k: usize) -> Result<Case> {
        let (point, file) = self.file(k)?;
        let mut case = resolve(&file, &self.source)?;
        if !point.is_empty() {
            let label: Vec<String> = point.iter().map(|(k, v)| format!("{k}={v}")).collect();
            case.name = format!("{}/{}", case.name, label.join(","));
            let field = "sweep.values";
            crate::limits::check_component(&case.folder_name(), crate::limits::MAX_FOLDER_BYTES)
                .map_err(|r| self.source.error(self.source.line(field), field, r))?;
        }
        case.point = point;
        Ok(case)
    }

    /// Point `k` and the file as it reads there.
    fn file(&self, k: usize) -> Result<(Point, CaseFile)> {
        let source = &self.source;
        let point = point(&self.header.sweep, k);
        let mut d = self.doc.clone();
        let mut vars = self.header.parameters.clone();
        for (name, value) in &point {
            let field = format!("sweep.values.{name}");
            if name.contains('.') {
                set_field(&mut d, name, toml_edit::value(*value))
                    .map_err(|r| source.error(source.line(&field), &field, r))?;
            } else if vars.insert(name.clone(), *value).is_some() {
                return Err(source.error(
                    source.line(&field),
                    &field,
                    format!("`{name}` is also a [parameters] value: give it in one place"),
                ));
            }
        }
        let mut not_finite = Vec::new();
        derive(&self.header.derive, &mut vars, &mut not_finite)
            .map_err(|(f, r)| source.error(source.line(&f), &f, r))?;
        substitute(d.as_table_mut(), "", &vars, &mut not_finite)
            .map_err(|(f, r)| source.error(source.line(&f), &f, r))?;
        let expanded = d.to_string();
        let parsed = toml::from_str::<CaseFile>(&expanded);
        if let Some(e) = refuse_not_finite(&not_finite, parsed.as_ref().ok(), source) {
            return Err(e);
        }
        let file = parsed.map_err(|e| source.parse_error(&e, &expanded))?;
        Ok((point, file))
    }
}

/// The error of a point whose expressions gave a value that is not finite (`not_finite`:
/// field, reason), if any. The first such value is the error, unless the point's checks
/// (`file`, when it parses) fail on a field it did not fill: a count of 0 that the box's
/// expressions divide by is named as the count.
fn refuse_not_finite(
    not_finite: &[(String, String)],
    file: Option<&CaseFile>,
    source: &Source,
) -> Option<Error> {
    let (field, reason) = not_finite.first()?;
    let filled =
        |f: &str| (not_finite.iter()).any(|(n, _)| n == f || n.starts_with(&format!("{f}.")));
    match file.map(|f| resolve(f, source)) {
        Some(Err(e @ Error::CaseFile { .. }))
            if !matches!(&e, Error::CaseFile { field, reason, .. }
                if filled(field) || reason.split(|c: char| !c.is_alphanumeric())
                    .any(|w| w == "NaN" || w == "inf")) =>
        {
            Some(e)
        }
        _ => Some(source.error(source.line(field), field, reason.clone())),
    }
}

/// The file, its path and its parsed TOML, for line numbers.
struct Source {
    path: PathBuf,
    /// The path errors and `Case::source` name ([`super::shown`]: a shipped case's
    /// `cases/NAME.toml`, not the build machine's folder).
    shown: PathBuf,
    text: String,
    doc: toml_edit::DocumentMut,
    spans: toml_edit::Document<String>,
}

impl Source {
    fn new(text: &str, path: &Path) -> Result<Self> {
        let spans = toml_edit::Document::parse(text.to_string()).map_err(|e| Error::CaseFile {
            path: super::shown(path),
            line: e.span().map(|s| line_at(text, s.start)),
            field: String::new(),
            reason: e.message().to_string(),
        })?;
        Ok(Source {
            path: path.into(),
            shown: super::shown(path),
            text: text.into(),
            doc: spans.clone().into_mut(),
            spans,
        })
    }

    fn error(&self, line: Option<usize>, field: &str, reason: impl Into<String>) -> Error {
        Error::CaseFile {
            path: self.shown.clone(),
            line,
            field: field.into(),
            reason: super::shown_in(&reason.into()),
        }
    }

    /// A schema error of `expanded`, the file's text after `--set` and the expressions: the
    /// error's offset is into that text, whose lines need not be the file's (an edited value
    /// can take more or fewer lines). The line is the file's line of the field that holds the
    /// offset; else that of the nearest key before it, moved by as many lines as the offset is
    /// below that key in `expanded`.
    fn parse_error(&self, e: &toml::de::Error, expanded: &str) -> Error {
        let line = e.span().map(|s| match key_at(expanded, s.start) {
            Some((field, _, true)) => self.line(&field).unwrap_or(1),
            Some((field, start, false)) => {
                let below = line_at(expanded, s.start) - line_at(expanded, start);
                self.line(&field)
                    .map_or(line_at(expanded, s.start), |l| l + below)
            }
            None => line_at(expanded, s.start),
        });
        self.error(line, "", e.message().trim().to_string())
    }

    /// The line of a dotted field (`pair.1.friction`), or of its nearest parent that exists.
    fn line(&self, field: &str) -> Option<usize> {
        let keys: Vec<&str> = field.split('.').filter(|k| !k.is_empty()).collect();
        find(self.spans.as_item(), &keys).map(|b| line_at(&self.text, b))
    }
}

/// The byte offset of `keys` below `item`, or of the deepest of them that exists.
fn find(item: &toml_edit::Item, keys: &[&str]) -> Option<usize> {
    use toml_edit::{Item, Value};
    let here = item.span().map(|s| s.start);
    let Some((key, rest)) = keys.split_first() else {
        return here;
    };
    let index = key.parse::<usize>().ok();
    let (child, key_span) = match item {
        Item::ArrayOfTables(a) => (
            index.and_then(|k| a.get(k)).map(|t| Item::Table(t.clone())),
            None,
        ),
        Item::Value(Value::Array(a)) => (
            index.and_then(|k| a.get(k)).map(|v| Item::Value(v.clone())),
            None,
        ),
        Item::Table(t) => (
            t.get(key).cloned(),
            t.key(key).and_then(|k| k.span()).map(|s| s.start),
        ),
        Item::Value(Value::InlineTable(t)) => (
            t.get(key).map(|v| Item::Value(v.clone())),
            t.key(key).and_then(|k| k.span()).map(|s| s.start),
        ),
        _ => (None, None),
    };
    match child {
        Some(c) => find(&c, rest).or(key_span).or(here),
        None => here,
    }
}

/// The key of the TOML `text` at byte `offset`: the deepest whose key or value holds it
/// (true), else the last key starting before it (false); with the key's dotted field
/// (`pair.1.friction`) and its start.
fn key_at(text: &str, offset: usize) -> Option<(String, usize, bool)> {
    use toml_edit::{Item, Value};
    type Found = Option<(String, usize, bool)>;
    fn consider(best: &mut Found, offset: usize, field: String, start: usize, end: Option<usize>) {
        let holds = end.is_some_and(|end| (start..end).contains(&offset));
        let better = match best {
            _ if start > offset => false,
            None => true,
            Some((_, s, held)) => holds || (!*held && start >= *s),
        };
        if better {
            *best = Some((field, start, holds));
        }
    }
    fn walk(item: &Item, path: &str, offset: usize, best: &mut Found) {
        let child = |k: &str| match path {
            "" => k.to_string(),
            _ => format!("{path}.{k}"),
        };
        match item {
            Item::Table(t) => {
                for (k, v) in t.iter() {
                    if let Some(start) = t.key(k).and_then(|k| k.span()).map(|s| s.start) {
                        consider(best, offset, child(k), start, v.span().map(|s| s.end));
                    }
                    walk(v, &child(k), offset, best);
                }
            }
            Item::ArrayOfTables(a) => {
                for (i, t) in a.iter().enumerate() {
                    walk(
                        &Item::Table(t.clone()),
                        &child(&i.to_string()),
                        offset,
                        best,
                    );
                }
            }
            Item::Value(Value::InlineTable(t)) => {
                for (k, v) in t.iter() {
                    if let Some(start) = t.key(k).and_then(|k| k.span()).map(|s| s.start) {
                        consider(best, offset, child(k), start, v.span().map(|s| s.end));
                    }
                }
            }
            _ => {}
        }
    }
    let doc = toml_edit::Document::parse(text.to_string()).ok()?;
    let mut best = None;
    walk(doc.as_item(), "", offset, &mut best);
    best
}

fn line_at(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

fn parse_value(s: &str) -> std::result::Result<toml_edit::Item, String> {
    let doc: toml_edit::DocumentMut = format!("v = {s}")
        .parse()
        .or_else(|_| format!("v = {s:?}").parse())
        .map_err(|e: toml_edit::TomlError| e.to_string())?;
    Ok(doc["v"].clone())
}

/// Sets the existing field `dotted` of `doc` to `value`; a field that does not exist is an
/// error (a sweep or `--set` over a misspelt field would otherwise do nothing).
fn set_field(
    doc: &mut toml_edit::DocumentMut,
    dotted: &str,
    value: toml_edit::Item,
) -> std::result::Result<(), String> {
    let keys: Vec<&str> = dotted.split('.').collect();
    let value = value
        .into_value()
        .map_err(|_| format!("`{dotted}` can only be set to a value"))?;
    set_in_table(doc.as_table_mut(), &keys, value).map_err(|n| {
        format!(
            "the file has no field `{}`",
            keys[..=n.min(keys.len() - 1)].join(".")
        )
    })
}

/// Sets `keys` below `table`; the error is the index of the first key not found.
fn set_in_table(
    table: &mut dyn toml_edit::TableLike,
    keys: &[&str],
    value: toml_edit::Value,
) -> std::result::Result<(), usize> {
    use toml_edit::Item;
    let (key, rest) = keys.split_first().ok_or(0usize)?;
    let deeper = |r: std::result::Result<(), usize>| r.map_err(|n| n + 1);
    match table.get_mut(key).ok_or(0usize)? {
        Item::Value(v) => deeper(set_in_value(v, rest, value)),
        Item::Table(t) => deeper(set_in_table(t, rest, value)),
        Item::ArrayOfTables(a) => {
            let (k, rest) = rest.split_first().ok_or(1usize)?;
            let t = k
                .parse::<usize>()
                .ok()
                .and_then(|k| a.get_mut(k))
                .ok_or(1usize)?;
            set_in_table(t, rest, value).map_err(|n| n + 2)
        }
        Item::None => Err(0),
    }
}

fn set_in_value(
    slot: &mut toml_edit::Value,
    keys: &[&str],
    value: toml_edit::Value,
) -> std::result::Result<(), usize> {
    use toml_edit::Value;
    let Some((key, rest)) = keys.split_first() else {
        let decor = slot.decor().clone();
        *slot = value;
        *slot.decor_mut() = decor;
        return Ok(());
    };
    let deeper = |r: std::result::Result<(), usize>| r.map_err(|n| n + 1);
    match slot {
        Value::Array(a) => {
            let v = key
                .parse::<usize>()
                .ok()
                .and_then(|k| a.get_mut(k))
                .ok_or(0usize)?;
            deeper(set_in_value(v, rest, value))
        }
        Value::InlineTable(t) => deeper(set_in_value(t.get_mut(key).ok_or(0usize)?, rest, value)),
        _ => Err(0),
    }
}

/// One point of a sweep: each parameter's value.
pub type Point = Vec<(String, Real)>;

/// The number of points of a sweep, its lists checked: a grid's is the product of their
/// lengths, computed before any point is made and bounded by
/// [`crate::limits::MAX_SWEEP_POINTS`].
fn count(s: &SweepFile) -> std::result::Result<usize, (String, String)> {
    if s.values.is_empty() {
        return Ok(1);
    }
    for (name, values) in &s.values {
        let field = format!("sweep.values.{name}");
        if values.is_empty() {
            return Err((field, "lists no value".into()));
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err((field, format!("{v} is not finite")));
        }
    }
    let lengths: Vec<u64> = s.values.values().map(|v| v.len() as u64).collect();
    let (n, how) = match s.mode {
        SweepMode::Grid => {
            let n = lengths.iter().fold(1u64, |n, &l| n.saturating_mul(l));
            let product: Vec<String> = lengths.iter().map(u64::to_string).collect();
            (n, format!("a grid of {} = {n} points", product.join(" x ")))
        }
        SweepMode::Zip => {
            let len = lengths[0];
            if let Some((name, v)) = s.values.iter().find(|(_, v)| v.len() as u64 != len) {
                return Err((
                    format!("sweep.values.{name}"),
                    format!(
                        "has {} values where the others have {len} (mode = \"zip\")",
                        v.len()
                    ),
                ));
            }
            (len, format!("{len} points"))
        }
    };
    let max = crate::limits::MAX_SWEEP_POINTS;
    if n > max {
        return Err((
            "sweep.values".into(),
            format!("{how}: at most {max} (each point is a run); sweep fewer values"),
        ));
    }
    Ok(n as usize)
}

/// Point `k` of a sweep whose lists [`count`] checked: for a grid the last list varies
/// fastest (the lists in name order), for a zip the `k`-th value of each.
fn point(s: &SweepFile, k: usize) -> Point {
    let mut point: Point = Vec::with_capacity(s.values.len());
    let mut rest = k;
    for (name, values) in s.values.iter().rev() {
        let i = match s.mode {
            SweepMode::Grid => {
                let i = rest % values.len();
                rest /= values.len();
                i
            }
            SweepMode::Zip => k,
        };
        point.push((name.clone(), values[i]));
    }
    point.reverse();
    point
}

mod literal {
    use exmex::MatchLiteral;
    exmex::literal_matcher_from_pattern!(Literal, r"^(\.?[0-9]+(\.[0-9]+)?([eE][+-]?[0-9]+)?)");
}
use literal::Literal;

/// Evaluates an expression with the variables `vars` (and the constants of exmex: PI, E).
/// Numbers may be written in scientific notation (`1e-3`, `2.5E+4`), which exmex's own
/// literals ([`exmex::NumberMatcher`]) do not read. The value may be non-finite: the field it
/// fills refuses it (see [`expand_source`]).
fn evaluate(expr: &str, vars: &BTreeMap<String, Real>) -> std::result::Result<Real, String> {
    use exmex::Express;
    let expr = expr.trim();
    let e = exmex::FlatEx::<Real, exmex::FloatOpsFactory<Real>, Literal>::parse(expr)
        .map_err(|e| format!("`{expr}` is not an expression: {}", syntax(e.msg())))?;
    let mut values = Vec::new();
    for name in e.var_names() {
        values.push(*vars.get(name.as_str()).ok_or_else(|| {
            let known: Vec<&str> = vars.keys().map(String::as_str).collect();
            format!(
                "`{expr}`: unknown name `{name}` (known: {})",
                known.join(", ")
            )
        })?);
    }
    e.eval(&values)
        .map_err(|e| format!("`{expr}`: {}", syntax(e.msg())))
}

/// exmex's message of a syntax error, without the tokens it appends (their `Debug`, with
/// function pointers) and in the terms of the expression.
fn syntax(message: &str) -> String {
    if message.starts_with("we have ") {
        return "two values without an operator between them, or an operator without its \
                value"
            .into();
    }
    let plain = message
        .split(", left: ")
        .next()
        .unwrap_or(message)
        .trim_start_matches("wlog ");
    match plain.split_once(", Operator {") {
        Some((head, _)) => head.to_string(),
        None if plain.contains("0x") => "an operator where it cannot stand".into(),
        None => plain.to_string(),
    }
}

/// An expression's value, finite, or why not.
fn finite_value(expr: &str, v: Real) -> std::result::Result<Real, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{}` = {v}, not a finite number", expr.trim()))
    }
}

/// Adds the derived values to `vars`, each once the names it reads are known; a value that
/// is not finite is added too, and its (field, reason) pushed on `not_finite`.
fn derive(
    derive: &BTreeMap<String, String>,
    vars: &mut BTreeMap<String, Real>,
    not_finite: &mut Vec<(String, String)>,
) -> std::result::Result<(), (String, String)> {
    let mut left: Vec<(&String, &String)> = derive.iter().collect();
    while !left.is_empty() {
        let before = left.len();
        let mut error = None;
        left.retain(|(name, expr)| match evaluate(expr, vars) {
            Ok(v) => {
                if let Err(reason) = finite_value(expr, v) {
                    not_finite.push((format!("derive.{name}"), reason));
                }
                vars.insert((*name).clone(), v);
                false
            }
            Err(e) => {
                error = Some((format!("derive.{name}"), e));
                true
            }
        });
        if left.len() == before {
            return Err(error.expect("an expression left has its error"));
        }
    }
    Ok(())
}

/// Replaces every string `"= EXPR"` below `table` (but in `[derive]`) by its value; a value
/// that is not finite is written as it is (`nan`, `inf`) and its (field, reason) pushed on
/// `not_finite`.
fn substitute(
    table: &mut dyn toml_edit::TableLike,
    prefix: &str,
    vars: &BTreeMap<String, Real>,
    not_finite: &mut Vec<(String, String)>,
) -> std::result::Result<(), (String, String)> {
    for (key, item) in table.iter_mut() {
        let field = if prefix.is_empty() {
            key.to_string()
        } else {
            format!("{prefix}.{key}")
        };
        if field == "derive" {
            continue;
        }
        match item {
            toml_edit::Item::Value(v) => substitute_value(v, &field, vars, not_finite)?,
            toml_edit::Item::Table(t) => substitute(t, &field, vars, not_finite)?,
            toml_edit::Item::ArrayOfTables(a) => {
                for (k, t) in a.iter_mut().enumerate() {
                    substitute(t, &format!("{field}.{k}"), vars, not_finite)?;
                }
            }
            toml_edit::Item::None => {}
        }
    }
    Ok(())
}

fn substitute_value(
    v: &mut toml_edit::Value,
    field: &str,
    vars: &BTreeMap<String, Real>,
    not_finite: &mut Vec<(String, String)>,
) -> std::result::Result<(), (String, String)> {
    match v {
        toml_edit::Value::String(s) => {
            if let Some(expr) = s.value().trim().strip_prefix('=') {
                let x = evaluate(expr, vars).map_err(|e| (field.to_string(), e))?;
                if let Err(reason) = finite_value(expr, x) {
                    not_finite.push((field.to_string(), reason));
                }
                let decor = v.decor().clone();
                // Whole numbers stay integers, so that counts and seeds may be computed too.
                *v = if x.fract() == 0.0 && x.abs() < 9.0e15 {
                    toml_edit::Value::from(x as i64)
                } else {
                    toml_edit::Value::from(x)
                };
                *v.decor_mut() = decor;
            }
        }
        toml_edit::Value::Array(a) => {
            for (k, v) in a.iter_mut().enumerate() {
                substitute_value(v, &format!("{field}.{k}"), vars, not_finite)?;
            }
        }
        toml_edit::Value::InlineTable(t) => substitute(t, field, vars, not_finite)?,
        _ => {}
    }
    Ok(())
}

fn vec3(v: [Real; 3]) -> Vec3 {
    Vec3::new(v[0], v[1], v[2])
}

/// The `[domain]` section: the box, its periodic axes (each long enough for the search, no
/// wall cutting it) and its outlets.
fn domain(f: &CaseFile, src: &Source, largest: Real, walls: &[Wall]) -> Result<Domain> {
    let err = |field: &str, reason: String| src.error(src.line(field), field, reason);
    let mut domain = Domain::new(vec3(f.domain.min), vec3(f.domain.max));
    for (n, &axis) in f.domain.periodic.iter().enumerate() {
        let k = axis as usize;
        if domain.periodic[k] {
            return Err(err(
                "domain.periodic",
                format!("names axis {} twice (entry {n})", ["x", "y", "z"][k]),
            ));
        }
        domain.periodic[k] = true;
        // The search's rule, checked here to name the line.
        validate::periodic_length(k, domain.max[k] - domain.min[k], largest)
            .map_err(|r| err("domain.periodic", r))?;
        if let Some((w, wall)) = walls.iter().enumerate().find(|(_, w)| w.blocks_axis(k)) {
            return Err(err(
                &format!("wall.{w}"),
                format!(
                    "{} would cut the box along axis {}, which is periodic: particles \
                     crossing it come back through the opposite face",
                    wall.describe(),
                    ["x", "y", "z"][k]
                ),
            ));
        }
    }
    for (n, &face) in f.domain.outlets.iter().enumerate() {
        let (k, side) = face.axis_side();
        let axis = ["x", "y", "z"][k];
        if domain.outlets[k][side] {
            return Err(err(
                "domain.outlets",
                format!("names a face twice (entry {n})"),
            ));
        }
        if domain.periodic[k] {
            return Err(err(
                "domain.outlets",
                format!("a face of axis {axis} is an outlet, but the axis is periodic"),
            ));
        }
        domain.outlets[k][side] = true;
    }
    for k in 0..3 {
        for (field, x) in [("domain.min", domain.min[k]), ("domain.max", domain.max[k])] {
            crate::limits::check_domain_coordinate(validate::finite(x).map_err(|r| err(field, r))?)
                .map_err(|r| err(field, r))?;
        }
        if domain.max[k] <= domain.min[k] {
            return Err(err(
                "domain.max",
                format!(
                    "must exceed domain.min on every axis ({} <= {} on axis {k})",
                    number(domain.max[k]),
                    number(domain.min[k])
                ),
            ));
        }
    }
    Ok(domain)
}

/// Checks a parsed point and builds its case.
fn resolve(f: &CaseFile, src: &Source) -> Result<Case> {
    let err = |field: &str, reason: String| src.error(src.line(field), field, reason);
    let finite = |field: &str, v: Real| validate::finite(v).map_err(|r| err(field, r));
    let positive = |field: &str, v: Real| validate::positive(v).map_err(|r| err(field, r));
    let non_negative = |field: &str, v: Real| validate::non_negative(v).map_err(|r| err(field, r));
    crate::limits::check_component(f.name.trim(), crate::limits::MAX_NAME_BYTES)
        .and(crate::limits::check_component(
            &f.name,
            crate::limits::MAX_NAME_BYTES,
        ))
        .map_err(|reason| err("name", reason))?;
    let hertz = f.model.normal == NormalKind::Hertz;

    // Materials, in name order.
    if f.materials.is_empty() {
        return Err(err("materials", "the case defines no material".into()));
    }
    let names: Vec<&String> = f.materials.keys().collect();
    let mut list = Vec::new();
    for (name, m) in &f.materials {
        let field = |k: &str| format!("materials.{name}.{k}");
        positive(&field("density"), m.density)?;
        let (e, nu) = match (hertz, m.youngs_modulus, m.poisson_ratio) {
            (true, Some(e), Some(nu)) => {
                positive(&field("youngs_modulus"), e)?;
                validate::poisson_ratio(nu).map_err(|r| err(&field("poisson_ratio"), r))?;
                (e, nu)
            }
            (true, None, _) => {
                return Err(err(
                    &format!("materials.{name}"),
                    "hertz needs `youngs_modulus` (Pa)".into(),
                ));
            }
            (true, _, None) => {
                return Err(err(
                    &format!("materials.{name}"),
                    "hertz needs `poisson_ratio`".into(),
                ));
            }
            (false, None, None) => (Real::NAN, Real::NAN),
            (false, _, _) => {
                return Err(err(
                    &format!("materials.{name}"),
                    "`youngs_modulus` and `poisson_ratio` are read by hertz only; hooke takes kn, kt, gamma_n, gamma_t per [[pair]]".into(),
                ));
            }
        };
        list.push(Material {
            name: name.clone(),
            density: m.density,
            youngs_modulus: e,
            poisson_ratio: nu,
        });
    }
    let index = |field: &str, name: &str| {
        names.iter().position(|n| *n == name).ok_or_else(|| {
            err(
                field,
                format!(
                    "unknown material `{name}`; the case defines: {}",
                    names
                        .iter()
                        .map(|s| s.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
    };

    // Particles: listed spheres, files, lattices, in that order.
    let mut spheres: Vec<(Sphere, String)> = Vec::new();
    for (k, s) in f.spheres.iter().enumerate() {
        spheres.push((
            Sphere {
                material: s.material.clone(),
                radius: s.radius,
                position: vec3(s.position),
                velocity: vec3(s.velocity),
                spin: vec3(s.spin),
                density: None,
            },
            format!("sphere.{k}"),
        ));
    }
    let dir = src.path.parent().unwrap_or(Path::new("."));
    for (k, pf) in f.particle_files.iter().enumerate() {
        let table = format!("particles_file.{k}");
        let read =
            particles::from_file(pf, dir).map_err(|(f, r)| err(&format!("{table}.{f}"), r))?;
        spheres.extend(read.into_iter().map(|s| (s, table.clone())));
    }
    // The count (ids are u32) and the memory a run needs, before a lattice allocates: the
    // spheres listed, generated and to insert (a run is sized for all of them).
    let counts: Vec<(String, usize)> = (f.lattices.iter().enumerate())
        .map(|(k, l)| (format!("lattice.{k}.count"), l.count))
        .chain(f.insertions.iter().enumerate().map(|(k, i)| {
            let n = usize::try_from(i.count).unwrap_or(usize::MAX);
            (format!("insert.{k}.count"), n)
        }))
        .collect();
    let generated = (counts.iter()).fold(0usize, |n, (_, c)| n.saturating_add(*c));
    let largest = (counts.iter()).rev().max_by_key(|(_, c)| *c);
    crate::limits::check_particles(
        spheres.len().saturating_add(generated),
        crate::limits::available_bytes(),
    )
    .map_err(|reason| err(largest.map_or("sphere", |(f, _)| f.as_str()), reason))?;
    for (k, l) in f.lattices.iter().enumerate() {
        let table = format!("lattice.{k}");
        let made = particles::lattice(l).map_err(|(f, r)| err(&format!("{table}.{f}"), r))?;
        spheres.extend(made.into_iter().map(|s| (s, table.clone())));
    }
    if spheres.is_empty() && f.insertions.is_empty() {
        return Err(err(
            "sphere",
            "the case has no particle: add [[sphere]], [[particles_file]], [[lattice]] or \
             [[insert]]"
                .into(),
        ));
    }
    if spheres.len() > u32::MAX as usize {
        return Err(err(
            "sphere",
            format!("{} particles: at most {}", spheres.len(), u32::MAX),
        ));
    }
    let mut p = Particles::new();
    for (id, (s, table)) in spheres.iter().enumerate() {
        let m = index(&format!("{table}.material"), &s.material)?;
        let what = |k: &str| format!("{table}.{k}");
        positive(&what("radius"), s.radius).map_err(|e| with_particle(e, id))?;
        for (name, v) in [
            ("position", s.position),
            ("velocity", s.velocity),
            ("spin", s.spin),
        ] {
            for c in v.iter() {
                finite(&what(name), *c).map_err(|e| with_particle(e, id))?;
            }
        }
        let density = list[m].density;
        if let Some(d) = s.density
            && d != density
        {
            return Err(err(
                &what("path"),
                format!(
                    "particle {id}: density {d} differs from material `{}`'s {density}",
                    s.material
                ),
            ));
        }
        p.push_material(m as u16, s.radius, density, s.position, s.velocity, s.spin);
    }

    // Insertions, and the probe spheres that stand for their spheres in the checks below.
    let density = |m: usize| list[m].density;
    let boxed = Domain::new(vec3(f.domain.min), vec3(f.domain.max));
    let insertions = super::insert::resolve(&f.insertions, &err, &index, &density, &boxed)?;
    let probe = super::insert::with_probes(&p, &insertions);

    // Walls.
    let dir = src.path.parent().unwrap_or(Path::new("."));
    let walls = super::walls::resolve(&f.walls, &err, &index, dir, 2.0 * probe.max_radius())?;

    // Pairs: every pair that can meet must be given, once.
    let n = list.len();
    let mut given: Vec<Option<(PairValues, usize)>> = vec![None; n * n];
    for (k, pr) in f.pairs.iter().enumerate() {
        let field = |x: &str| format!("pair.{k}.{x}");
        let a = index(&field("materials"), &pr.materials[0])?;
        let b = index(&field("materials"), &pr.materials[1])?;
        if let Some((_, first)) = given[a * n + b] {
            return Err(err(
                &field("materials"),
                format!(
                    "the pair ({}, {}) is given twice (first as [[pair]] {first})",
                    pr.materials[0], pr.materials[1]
                ),
            ));
        }
        non_negative(&field("friction"), pr.friction)?;
        let need = |name: &str, v: Option<Real>| {
            v.ok_or_else(|| {
                err(
                    &format!("pair.{k}"),
                    format!("{} needs `{name}`", if hertz { "hertz" } else { "hooke" }),
                )
            })
        };
        let refuse = |name: &str, v: Option<Real>| match v {
            Some(_) => Err(err(
                &field(name),
                format!(
                    "`{name}` is not read by {}",
                    if hertz {
                        "hertz (it takes restitution)"
                    } else {
                        "hooke (it takes kn, kt, gamma_n, gamma_t)"
                    }
                ),
            )),
            None => Ok(()),
        };
        let values = if hertz {
            for (name, v) in [
                ("kn", pr.kn),
                ("kt", pr.kt),
                ("gamma_n", pr.gamma_n),
                ("gamma_t", pr.gamma_t),
            ] {
                refuse(name, v)?;
            }
            let e = validate::restitution(need("restitution", pr.restitution)?)
                .map_err(|r| err(&field("restitution"), r))?;
            PairValues {
                friction: pr.friction,
                restitution: e,
                kn: Real::NAN,
                kt: Real::NAN,
                gamma_n: Real::NAN,
                gamma_t: Real::NAN,
            }
        } else {
            refuse("restitution", pr.restitution)?;
            let gamma_t = match pr.gamma_t {
                Some(g) => non_negative(&field("gamma_t"), g)?,
                None if f.model.tangential_damping => {
                    return Err(err(
                        &format!("pair.{k}"),
                        "tangential_damping on needs `gamma_t`".into(),
                    ));
                }
                None => 0.0,
            };
            PairValues {
                friction: pr.friction,
                restitution: Real::NAN,
                kn: positive(&field("kn"), need("kn", pr.kn)?)?,
                kt: non_negative(&field("kt"), need("kt", pr.kt)?)?,
                gamma_n: non_negative(&field("gamma_n"), need("gamma_n", pr.gamma_n)?)?,
                gamma_t,
            }
        };
        given[a * n + b] = Some((values, k));
        given[b * n + a] = Some((values, k));
    }
    let count: Vec<usize> = (0..n)
        .map(|m| probe.material.iter().filter(|&&x| x as usize == m).count())
        .collect();
    let wall_used: Vec<bool> = (0..n)
        .map(|m| walls.iter().any(|w| w.material as usize == m))
        .collect();
    let spheres_meet = |a: usize, b: usize| {
        if a == b {
            count[a] >= 2
        } else {
            count[a] > 0 && count[b] > 0
        }
    };
    let meets = |a: usize, b: usize| {
        spheres_meet(a, b) || (count[a] > 0 && wall_used[b]) || (wall_used[a] && count[b] > 0)
    };
    let mut first_given = None;
    for a in 0..n {
        for b in a..n {
            match given[a * n + b] {
                None if meets(a, b) => {
                    return Err(err(
                        "pair",
                        format!(
                            "no [[pair]] gives the values of ({}, {}), which meet in this case",
                            list[a].name, list[b].name
                        ),
                    ));
                }
                Some((v, _)) if first_given.is_none() => first_given = Some(v),
                _ => {}
            }
        }
    }
    let Some(fill) = first_given else {
        return Err(err("pair", "the case gives no [[pair]]".into()));
    };
    // Pairs that never meet (two walls) take the first pair's values: the decks' tables are full.
    let pairs = given.iter().map(|g| g.map_or(fill, |(v, _)| v)).collect();
    let meets = (0..n * n).map(|k| meets(k / n, k % n)).collect();
    let materials = Materials {
        meets,
        normal: f.model.normal,
        tangential: f.model.tangential,
        limit_force: f.model.limit_force,
        tangential_damping: f.model.tangential_damping,
        conventions: f.model.conventions,
        list,
        pairs,
    };

    // Domain, overlaps.
    let domain = domain(f, src, probe.max_radius(), &walls)?;
    // A mesh wall must meet the domain at the start: one wholly outside touches no sphere.
    for (k, w) in walls.iter().enumerate() {
        if let crate::walls::Shape::Mesh(mesh) = &w.shape {
            let (lo, hi) = mesh.bounds();
            if let Some(a) = (0..3).find(|&a| hi[a] < domain.min[a] || lo[a] > domain.max[a]) {
                return Err(err(
                    &format!("wall.{k}.file"),
                    format!(
                        "the mesh spans [{}, {}] m along {}, outside the domain's [{}, {}] m: \
                         a mesh wall must meet the domain",
                        number(lo[a]),
                        number(hi[a]),
                        ["x", "y", "z"][a],
                        number(domain.min[a]),
                        number(domain.max[a])
                    ),
                ));
            }
        }
    }
    for (id, (s, table)) in spheres.iter().enumerate() {
        let x = s.position;
        if (0..3).any(|k| x[k] < domain.min[k] || x[k] > domain.max[k]) {
            return Err(err(
                &format!("{table}.position"),
                format!(
                    "particle {id} at {:?} lies outside the domain",
                    [x.x, x.y, x.z]
                ),
            ));
        }
        // The whole sphere, but along a periodic axis (where it reaches through the face).
        for k in (0..3).filter(|&k| !domain.periodic[k]) {
            let (lo, hi) = (x[k] - s.radius, x[k] + s.radius);
            let past = if lo < domain.min[k] {
                Some(("domain.min", domain.min[k] - lo))
            } else if hi > domain.max[k] {
                Some(("domain.max", hi - domain.max[k]))
            } else {
                None
            };
            if let Some((face, by)) = past {
                return Err(err(
                    &format!("{table}.position"),
                    format!(
                        "particle {id} (radius {}) reaches {by:.3e} m past {face} along {}: \
                         a sphere starts inside the domain (but along a periodic axis)",
                        number(s.radius),
                        ["x", "y", "z"][k]
                    ),
                ));
            }
        }
        for (k, w) in walls.iter().enumerate() {
            let d = w.at(0.0).shape.distance(&x);
            if d < s.radius {
                return Err(err(
                    &format!("wall.{k}"),
                    format!(
                        "particle {id} ({table}) overlaps the wall by {:.3e} m at the start (or lies behind it)",
                        s.radius - d
                    ),
                ));
            }
        }
    }
    if let Some((i, j, overlap)) = first_overlap(&p) {
        return Err(err(
            &spheres[j].1,
            format!(
                "particles {i} ({}) and {j} ({}) overlap by {overlap:.3e} m at the start",
                spheres[i].1, spheres[j].1
            ),
        ));
    }

    // Time.
    let t = &f.time;
    let dt = positive("time.dt", t.dt)?;
    let steps = match (t.steps, t.duration) {
        (Some(s), None) => {
            crate::limits::check_fresh_steps(s as Real).map_err(|r| err("time.steps", r))?;
            s
        }
        (None, Some(d)) => {
            let d = positive("time.duration", d)?;
            let s = (d / dt).round();
            crate::limits::check_fresh_steps(s).map_err(|r| {
                let (d, dt) = (number(d), number(dt));
                err("time.duration", format!("{d} s of {dt} s steps is {r}"))
            })?;
            s as u64
        }
        _ => {
            return Err(err(
                "time",
                "give exactly one of `steps` and `duration`".into(),
            ));
        }
    };
    let gravity = vec3(t.gravity);
    for c in gravity.iter() {
        finite("time.gravity", *c)?;
    }
    let fraction = match t.max_dt_fraction {
        Some(x) if !(x > 0.0 && x <= 0.5) => {
            return Err(err(
                "time.max_dt_fraction",
                format!("must be in (0, 0.5] (velocity Verlet is unstable past 0.64), got {x}"),
            ));
        }
        Some(x) => x,
        None => DEFAULT_DT_FRACTION,
    };
    let (tc, how) = shortest_contact_time(&materials, &probe, &walls, gravity, &domain);
    if dt > fraction * tc {
        return Err(err(
            "time.dt",
            format!(
                "{dt:e} s is above {fraction} of the shortest contact time {tc:.3e} s ({how}) = {:.3e} s; \
                 lower dt, or set time.max_dt_fraction if the case needs coarser steps",
                fraction * tc
            ),
        ));
    }
    // The damped contact's own stability (integrate::stability), for every contact that can
    // occur; the error names the pair's damping field.
    let v = impact_speed(&probe, gravity, &domain);
    let damping = if hertz { "restitution" } else { "gamma_n" };
    // Parsed here, refused below where the name was always checked: an unknown integrator
    // has no stability bound to check.
    let integrator = crate::integrate::IntegratorKind::by_name(&f.run.integrator);
    for c in meeting(&materials, &probe, &walls) {
        let Ok(kind) = integrator else { break };
        if !c.wall && !spheres_meet(c.a, c.b) {
            continue;
        }
        let field =
            given[c.a * n + c.b].map_or("pair".into(), |(_, k)| format!("pair.{k}.{damping}"));
        crate::integrate::stability::check_contact(
            &materials.law(c.a, c.b).normal,
            c.m_eff,
            c.r_eff,
            v,
            kind,
            f.run.corrector,
            dt,
            &c.what,
        )
        .map_err(|r| err(&field, r))?;
    }
    if f.output.dump_every == 0 {
        return Err(err("output.dump_every", "must be >= 1".into()));
    }
    if !steps.is_multiple_of(f.output.dump_every) {
        return Err(err(
            "output.dump_every",
            format!(
                "{steps} steps are not a multiple of {}: the last step would not be dumped",
                f.output.dump_every
            ),
        ));
    }
    let snapshots = crate::case::output::Snapshots {
        vtk_every: f.output.vtk_every,
        vtk_format: vtk_format(&f.output.vtk_format).map_err(|r| err("output.vtk_format", r))?,
        liggghts_every: f.output.liggghts_every,
    };
    let integrator = integrator.map_err(|e| err("run.integrator", e.to_string()))?;
    let search = crate::neighbour::SearchKind::by_name(&f.run.search)
        .map_err(|e| err("run.search", e.to_string()))?;

    let mut observables = Vec::new();
    let flow = !insertions.is_empty() || domain.has_outlets();
    for (k, o) in f.observables.iter().enumerate() {
        let field = format!("observe.{k}");
        let o = Observable::from_file(o).map_err(|(x, r)| err(&format!("{field}{x}"), r))?;
        use crate::case::observables::Quantity;
        let reads_counts = matches!(o.quantity, Quantity::DischargeRate | Quantity::Speed);
        if flow && !reads_counts {
            return Err(err(
                &format!("{field}.quantity"),
                format!(
                    "`{}` reads frames of the same spheres; a case whose spheres come and go \
                     ([[insert]], [domain] outlets) compares discharge-rate and speed",
                    o.quantity.name()
                ),
            ));
        }
        if o.quantity == Quantity::DischargeRate && !domain.has_outlets() {
            return Err(err(
                &format!("{field}.quantity"),
                "`discharge-rate` needs an outlet: [domain] outlets = [\"-z\"]".into(),
            ));
        }
        if o.quantity == Quantity::DischargeRate {
            discharge_reachable(&p, &insertions, steps, dt, f.output.dump_every)
                .map_err(|r| err(&format!("{field}.quantity"), r))?;
        }
        observables.push(o);
    }
    Ok(Case {
        name: f.name.clone(),
        source: Some(src.shown.clone()),
        point: Vec::new(),
        particles: p,
        materials,
        walls,
        gravity,
        dt,
        steps,
        dump_every: f.output.dump_every,
        snapshots,
        domain,
        integrator,
        search,
        corrector: f.run.corrector,
        observables,
        insertions,
        parameters: f.parameters.clone(),
        dt_fraction_raised: (fraction > DEFAULT_DT_FRACTION).then_some(fraction),
        clock: false,
        ranks: 1,
        classic_lammps: false,
        contact_time: (tc, how),
    })
}

/// Checks what a run can know before it steps of its `discharge-rate` (see
/// [`crate::case::observables::STEADY_DISCHARGE`]): five thermo rows or more, and insertions
/// that can put in the mass it is measured over by the last step (a batch after step 1 and
/// every `every` steps, at `rate`; `count` beyond that is never inserted but counts in the
/// mass the run holds). A shortened hopper failed only after its run.
fn discharge_reachable(
    p: &Particles,
    insertions: &[crate::flow::Insertion],
    steps: u64,
    dt: Real,
    dump_every: u64,
) -> std::result::Result<(), String> {
    let rows = steps / dump_every + 1;
    if rows < 5 {
        return Err(format!(
            "`discharge-rate` is fitted over five thermo rows or more; the run writes {rows} \
             (time.steps / output.dump_every + 1)"
        ));
    }
    let initial: Real = p.mass.iter().sum();
    let mass = |n: u64, i: &crate::flow::Insertion| n as Real * i.mean_mass();
    let held = initial + insertions.iter().map(|i| mass(i.count, i)).sum::<Real>();
    let reached = |i: &crate::flow::Insertion| i.target((steps - 1) / i.every, dt);
    let inserted = initial + insertions.iter().map(|i| mass(reached(i), i)).sum::<Real>();
    let wanted = crate::case::observables::STEADY_DISCHARGE.1;
    if inserted >= wanted * held {
        return Ok(());
    }
    let (k, short) = (insertions.iter().enumerate())
        .max_by_key(|(_, i)| i.count - reached(i))
        .expect("a shortfall comes from an insertion");
    Err(format!(
        "`discharge-rate` is measured while the discharged mass passes {:.0} % of the {held:.4e} \
         kg the run holds; by its last step insert.{k} has put in at most {} of its count {} \
         ({:.1} % of that mass in all): run longer (time.duration), or insert fewer",
        100.0 * wanted,
        reached(short),
        short.count,
        100.0 * inserted / held
    ))
}

fn with_particle(e: Error, id: usize) -> Error {
    match e {
        Error::CaseFile {
            path,
            line,
            field,
            reason,
        } => Error::CaseFile {
            path,
            line,
            field,
            reason: format!("particle {id}: {reason}"),
        },
        e => e,
    }
}

/// The first overlapping pair (i < j) and its overlap, by a sweep along x.
fn first_overlap(p: &Particles) -> Option<(usize, usize, Real)> {
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| p.position[a].x.total_cmp(&p.position[b].x));
    let r_max = p.max_radius();
    let mut found: Option<(usize, usize, Real)> = None;
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if p.position[j].x - p.position[i].x > p.radius[i] + r_max {
                break;
            }
            let overlap = p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm();
            if overlap >= 0.0 {
                let (a, b) = (i.min(j), i.max(j));
                if found.is_none_or(|(fa, fb, _)| (a, b) < (fa, fb)) {
                    found = Some((a, b, overlap));
                }
            }
        }
    }
    found
}

/// The fastest impact a case can give, m/s: twice its largest initial speed (translation
/// plus spin at the surface) plus the free fall across the domain, at least 1 mm/s.
fn impact_speed(p: &Particles, gravity: Vec3, domain: &Domain) -> Real {
    let v_max = p
        .velocity
        .iter()
        .zip(&p.omega)
        .zip(&p.radius)
        .map(|((v, w), r)| v.norm() + w.norm() * r)
        .fold(0.0, Real::max);
    let fall = (2.0 * gravity.norm() * (domain.max - domain.min).norm()).sqrt();
    (2.0 * (v_max + fall)).max(1e-3)
}

/// One kind of contact a case may have: materials `a` and `b` (of the wall when `wall`), with
/// the lightest and smallest spheres of each.
struct Meeting {
    a: usize,
    b: usize,
    wall: bool,
    m_eff: Real,
    r_eff: Real,
    what: String,
}

/// Every pair of materials with spheres (`a` <= `b`, also `a` with itself) and every sphere
/// material on every wall, in that order.
fn meeting(m: &Materials, p: &Particles, walls: &[Wall]) -> Vec<Meeting> {
    let n = m.len();
    let lightest = |a: usize| {
        (0..p.len())
            .filter(|&i| p.material[i] as usize == a)
            .map(|i| (p.mass[i], p.radius[i]))
            .fold(None, |acc: Option<(Real, Real)>, (mi, ri)| {
                Some(acc.map_or((mi, ri), |(m0, r0)| (m0.min(mi), r0.min(ri))))
            })
    };
    let mut out = Vec::new();
    for a in 0..n {
        let Some((ma, ra)) = lightest(a) else {
            continue;
        };
        for b in a..n {
            if let Some((mb, rb)) = lightest(b) {
                out.push(Meeting {
                    a,
                    b,
                    wall: false,
                    m_eff: ma * mb / (ma + mb),
                    r_eff: ra * rb / (ra + rb),
                    what: format!("{}-{} spheres", m.list[a].name, m.list[b].name),
                });
            }
        }
        for w in walls {
            let b = w.material as usize;
            out.push(Meeting {
                a,
                b,
                wall: true,
                m_eff: ma,
                r_eff: ra,
                what: format!("{} sphere on a {} wall", m.list[a].name, m.list[b].name),
            });
        }
    }
    out
}

/// The shortest contact time among the pairs that meet, s, and how it was estimated: the
/// lightest and smallest spheres of each material, at the fastest impact the case can give
/// (its largest initial speed, plus the free fall across the domain).
fn shortest_contact_time(
    m: &Materials,
    p: &Particles,
    walls: &[Wall],
    gravity: Vec3,
    domain: &Domain,
) -> (Real, String) {
    let v = impact_speed(p, gravity, domain);
    let mut best = (Real::INFINITY, String::new());
    for c in meeting(m, p, walls) {
        let t = m.contact_time(c.a, c.b, c.m_eff, c.r_eff, v);
        if t < best.0 {
            best = (t, format!("{} at {v:.3} m/s", c.what));
        }
    }
    best
}

/// The VTK format named `name` in `[output]` `vtk_format`.
pub fn vtk_format(name: &str) -> std::result::Result<crate::case::output::VtkFormat, String> {
    use crate::case::output::VtkFormat;
    match name {
        "xml" => Ok(VtkFormat::Xml),
        "legacy" => Ok(VtkFormat::Legacy),
        _ => Err(format!(
            "unknown VTK format `{name}`: {}",
            VtkFormat::NAMES.join(" or ")
        )),
    }
}
