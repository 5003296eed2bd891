//! Reading a scene file: TOML → `--set` overrides → serde (`deny_unknown_fields`) →
//! [`SceneSpec::validate`]. Every failure is a [`SceneError`] naming the file, the line
//! and column (or the `--set` argument), the dotted field, the value and what is valid.

use std::fmt;
use std::path::{Path, PathBuf};

use super::locate::{find_key, key_at_line, line_col, LineCol};
use super::{FieldError, Method, SceneSpec};

/// What went wrong, for callers that branch on it (the message says the rest).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneErrorKind {
    /// The file cannot be read.
    Io,
    /// Not valid TOML.
    Syntax,
    /// Valid TOML that does not match the scene schema (unknown key, wrong type, missing key).
    Schema,
    /// A value outside its valid range ([`SceneSpec::validate`]).
    Invalid,
    /// A malformed `--set` argument.
    Set,
}

/// A scene that cannot be loaded. Displays as
/// `FILE:LINE:COL: field = value: message` (or `FILE: --set ARG: …` when an override is
/// at fault, or `FILE: field = value (default, not in the file): …`).
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    pub kind: SceneErrorKind,
    pub file: PathBuf,
    /// Why it is wrong and what is valid.
    pub message: String,
    /// Where and what (boxed: errors stay small to pass around).
    pub place: Box<Place>,
}

/// Where in the scene an error is, and the field and value at fault.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Place {
    /// Where in the file, when the file is at fault.
    pub at: Option<LineCol>,
    /// The `--set` argument at fault, as given.
    pub set_arg: Option<String>,
    /// Dotted path of the field.
    pub field: Option<String>,
    /// The value as written.
    pub value: Option<String>,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(at) = self.place.at {
            write!(f, ":{}:{}", at.line, at.col)?;
        }
        if let Some(arg) = &self.place.set_arg {
            write!(f, ": --set {arg}")?;
        }
        if let Some(field) = &self.place.field {
            write!(f, ": {field}")?;
            if let Some(v) = &self.place.value {
                write!(f, " = {v}")?;
            }
            let default = self.kind == SceneErrorKind::Invalid
                && self.place.at.is_none()
                && self.place.set_arg.is_none();
            if default {
                write!(f, " (default, not in the file)")?;
            }
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for SceneError {}

impl SceneError {
    fn new(kind: SceneErrorKind, file: &Path, message: impl Into<String>) -> Self {
        Self {
            kind,
            file: file.to_path_buf(),
            message: message.into(),
            place: Box::default(),
        }
    }
}

/// Largest scene file read: 1 MiB, hundreds of times the presets (1–5 KiB).
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

/// One `--set key.path=value`.
#[derive(Debug, Clone, PartialEq)]
struct Override {
    arg: String,
    key: Vec<String>,
    value: toml::Value,
}

impl Override {
    /// `[scene.reference]` was measured for the scene as written: an override keeps it only
    /// when it cannot change the deposit (`[output]`, `scene.name`) or writes the reference.
    fn keeps_reference(&self) -> bool {
        let k: Vec<&str> = self.key.iter().map(String::as_str).collect();
        matches!(
            k.as_slice(),
            ["output", ..] | ["scene", "name"] | ["scene", "reference", ..]
        )
    }
}

/// A scene file read and parsed, with its `--set` overrides applied, not yet typed.
#[derive(Debug, Clone)]
pub struct SceneSource {
    pub path: PathBuf,
    pub text: String,
    file_table: toml::Table,
    overrides: Vec<Override>,
    table: toml::Table,
}

impl SceneSource {
    /// Read `path` (at most [`MAX_SCENE_BYTES`]) and apply `sets` (each `key.path=value`).
    pub fn read(path: &Path, sets: &[String]) -> Result<Self, SceneError> {
        use std::io::Read;
        let io = |m: String| SceneError::new(SceneErrorKind::Io, path, m);
        let file = std::fs::File::open(path)
            .map_err(|e| io(format!("cannot read the scene file: {e}")))?;
        // Read one byte past the cap, so that a device or a pipe without end (/dev/zero) is
        // refused as soon as it passes it.
        let mut bytes = Vec::new();
        file.take(MAX_SCENE_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| io(format!("cannot read the scene file: {e}")))?;
        if bytes.len() as u64 > MAX_SCENE_BYTES {
            return Err(io(format!(
                "the scene file is larger than {} MiB; a scene is a few hundred lines of TOML",
                MAX_SCENE_BYTES >> 20
            )));
        }
        let text = String::from_utf8(bytes)
            .map_err(|e| io(format!("the scene file is not UTF-8 text: {e}")))?;
        Self::from_text(path, text, sets)
    }

    /// As [`read`](Self::read), from text already in memory; `path` names it in errors.
    pub fn from_text(path: &Path, text: String, sets: &[String]) -> Result<Self, SceneError> {
        let file_table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            let mut err = SceneError::new(
                SceneErrorKind::Syntax,
                path,
                format!("invalid TOML: {}", e.message().trim()),
            );
            err.place.at = e.span().map(|s| line_col(&text, s.start));
            err
        })?;
        let overrides = sets
            .iter()
            .map(|arg| parse_set(path, arg))
            .collect::<Result<Vec<_>, _>>()?;
        let mut table = file_table.clone();
        for o in &overrides {
            apply(&mut table, o).map_err(|m| set_error(path, o, m))?;
        }
        if overrides.iter().any(|o| !o.keeps_reference()) {
            if let Some(toml::Value::Table(header)) = table.get_mut("scene") {
                header.remove("reference");
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            text,
            file_table,
            overrides,
            table,
        })
    }

    /// The scene's TOML table, after the overrides, not yet typed.
    pub fn table(&self) -> &toml::Table {
        &self.table
    }

    /// `[scene] method`, after the overrides.
    pub fn method(&self) -> Result<Method, SceneError> {
        let value = self.table.get("scene").and_then(|s| s.get("method"));
        let Some(value) = value else {
            let mut err = SceneError::new(
                SceneErrorKind::Schema,
                &self.path,
                "missing; expected \"sph\" or \"dem\" in the [scene] table",
            );
            err.place.field = Some("scene.method".into());
            err.place.at = find_key(&self.text, "scene");
            return Err(err);
        };
        value.clone().try_into::<Method>().map_err(|_| {
            let mut err = SceneError::new(
                SceneErrorKind::Schema,
                &self.path,
                "expected \"sph\" or \"dem\"",
            );
            err.place.field = Some("scene.method".into());
            err.place.value = Some(value.to_string());
            self.blame(&mut err, "scene.method");
            err
        })
    }

    /// The typed, validated scene.
    pub fn scene<S: SceneSpec>(&self) -> Result<S, SceneError> {
        let mut scene: S = self
            .table
            .clone()
            .try_into()
            .map_err(|e| self.schema_error::<S>(e))?;
        if let Some(dir) = self.path.parent() {
            scene.resolve_paths(dir);
        }
        validate_all(&scene).map_err(|e| self.field_error::<S>(e))?;
        Ok(scene)
    }

    /// Find who is to blame for a schema error of the combined table.
    fn schema_error<S: SceneSpec>(&self, combined: toml::de::Error) -> SceneError {
        if let Err(e) = toml::from_str::<S>(&self.text) {
            let mut err = self.file_schema_error(&e);
            // A --set that switched the method made the file's own keys wrong: name it too.
            let method = |t: &toml::Table| t.get("scene").and_then(|s| s.get("method")).cloned();
            if method(&self.file_table) != method(&self.table) {
                let o = self.overrides.iter().rev().find(|o| {
                    let mut t = self.file_table.clone();
                    apply(&mut t, o).is_ok() && method(&t) != method(&self.file_table)
                });
                if let Some(o) = o {
                    err.place.set_arg = Some(o.arg.clone());
                }
            }
            return err;
        }
        let mut table = self.file_table.clone();
        for o in &self.overrides {
            // Already applied once in `from_text`, so this cannot fail here.
            let _ = apply(&mut table, o);
            if let Err(e) = table.clone().try_into::<S>() {
                let mut err = set_error(&self.path, o, e.message().trim());
                err.kind = SceneErrorKind::Schema;
                err.place.field = Some(o.key.join("."));
                err.place.value = Some(o.value.to_string());
                return err;
            }
        }
        SceneError::new(
            SceneErrorKind::Schema,
            &self.path,
            combined.message().trim(),
        )
    }

    /// A serde error of the file itself, with its span turned into line, column and field.
    fn file_schema_error(&self, e: &toml::de::Error) -> SceneError {
        let message = e.message().trim().to_string();
        let mut err = SceneError::new(SceneErrorKind::Schema, &self.path, message.clone());
        let missing = message
            .strip_prefix("missing field `")
            .and_then(|m| m.split('`').next())
            .map(str::to_string);
        err.place.at = e.span().map(|s| line_col(&self.text, s.start));
        let written = err.place.at.and_then(|at| key_at_line(&self.text, at.line));
        match (written, missing) {
            (Some((table, None)), Some(m)) => err.place.field = Some(format!("{table}.{m}")),
            (None, Some(m)) => err.place.field = Some(m),
            (Some((path, value)), _) => {
                err.place.field = Some(path);
                err.place.value = value;
            }
            (None, None) => {}
        }
        err
    }

    /// A [`FieldError`] from `validate`, placed in the file or on the `--set` that wrote it.
    fn field_error<S: SceneSpec>(&self, e: FieldError) -> SceneError {
        let mut err = SceneError::new(
            SceneErrorKind::Invalid,
            &self.path,
            format!("expected {}", e.expected),
        );
        err.place.field = Some(e.field.clone());
        err.place.value = Some(e.value);
        self.blame(&mut err, &e.field);
        if err.place.set_arg.is_none() {
            // A range that depends on another field (e.g. spacing ≤ r_i/4): when the file
            // alone is valid, the first --set after which it is not is to blame.
            if let Some(o) = self.first_invalidating_set::<S>() {
                err.place.set_arg = Some(o.arg.clone());
            }
        }
        err
    }

    /// The first override after which the scene no longer validates, when the file alone does.
    fn first_invalidating_set<S: SceneSpec>(&self) -> Option<&Override> {
        let valid = |t: &toml::Table| {
            t.clone().try_into::<S>().is_ok_and(|mut s| {
                if let Some(dir) = self.path.parent() {
                    s.resolve_paths(dir);
                }
                validate_all(&s).is_ok()
            })
        };
        let mut table = self.file_table.clone();
        if self.overrides.is_empty() || !valid(&table) {
            return None;
        }
        self.overrides.iter().find(|o| {
            let _ = apply(&mut table, o);
            !valid(&table)
        })
    }

    /// Point `err` at the last `--set` that wrote `field`, else at the field in the file.
    fn blame(&self, err: &mut SceneError, field: &str) {
        let hit = self.overrides.iter().rev().find(|o| {
            let key = o.key.join(".");
            key == field
                || field.starts_with(&format!("{key}."))
                || key.starts_with(&format!("{field}."))
        });
        match hit {
            Some(o) => err.place.set_arg = Some(o.arg.clone()),
            None => err.place.at = find_key(&self.text, field),
        }
    }
}

/// The method's own rules, then the shared ones.
fn validate_all<S: SceneSpec>(s: &S) -> Result<(), FieldError> {
    s.validate()?;
    super::common::validate_common(s)
}

/// `sims::scene::load_file`: read, override, type and validate a scene.
pub fn load_file<S: SceneSpec>(path: &Path, sets: &[String]) -> Result<S, SceneError> {
    SceneSource::read(path, sets)?.scene()
}

/// The `[scene] method` of a file, to choose the solver before typing the rest.
pub fn peek_method(path: &Path) -> Result<Method, SceneError> {
    SceneSource::read(path, &[])?.method()
}

fn set_error(path: &Path, o: &Override, message: impl Into<String>) -> SceneError {
    let mut err = SceneError::new(SceneErrorKind::Set, path, message);
    err.place.set_arg = Some(o.arg.clone());
    err
}

/// `key.path=value`: the value is parsed as TOML (number, bool, string in quotes, array,
/// inline table), and taken as a plain string when it is not TOML.
fn parse_set(path: &Path, arg: &str) -> Result<Override, SceneError> {
    let bad = |m: &str| {
        let mut err = SceneError::new(SceneErrorKind::Set, path, m.to_string());
        err.place.set_arg = Some(arg.to_string());
        err
    };
    if arg.contains(['\n', '\r']) {
        return Err(bad(
            "a --set argument must be one line; this one holds a line break (TOML would read only a part of it)",
        ));
    }
    let (key, raw) = arg
        .split_once('=')
        .ok_or_else(|| bad("expected key.path=value (e.g. material.friction_deg=25)"))?;
    let key: Vec<String> = key
        .trim()
        .split('.')
        .map(|k| k.trim().to_string())
        .collect();
    let bare = |k: &String| {
        !k.is_empty()
            && k.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    };
    if !key.iter().all(bare) {
        return Err(bad(
            "the key must be a dotted path of letters, digits, `_` and `-` (e.g. wall.midi_number)",
        ));
    }
    let raw = raw.trim();
    let value = format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()));
    Ok(Override {
        arg: arg.to_string(),
        key,
        value,
    })
}

/// Write `o` into `table`, creating the tables on its path.
fn apply(table: &mut toml::Table, o: &Override) -> Result<(), String> {
    let (last, parents) = o.key.split_last().ok_or("empty key")?;
    let mut t = table;
    for (depth, k) in parents.iter().enumerate() {
        let entry = t
            .entry(k.clone())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{}` is a value, not a table", o.key[..=depth].join(".")))?;
    }
    t.insert(last.clone(), o.value.clone());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(arg: &str) -> Result<Override, SceneError> {
        parse_set(Path::new("s.toml"), arg)
    }

    #[test]
    fn set_values_parse_as_toml_else_as_strings() {
        assert_eq!(set("a.b=2.5").unwrap().value, toml::Value::Float(2.5));
        assert_eq!(set("a.b = 3").unwrap().value, toml::Value::Integer(3));
        assert_eq!(set("a.b=true").unwrap().value, toml::Value::Boolean(true));
        assert_eq!(
            set("scene.method=dem").unwrap().value,
            toml::Value::String("dem".into())
        );
        assert_eq!(
            set("a.b=\"x y\"").unwrap().value,
            toml::Value::String("x y".into())
        );
        assert_eq!(
            set("a . b=1").unwrap().key,
            vec!["a".to_string(), "b".to_string()]
        );
    }

    #[test]
    fn malformed_sets_name_the_argument() {
        for arg in [
            "novalue",
            "a..b=1",
            "=1",
            "a b=1",
            "a.b=1\nc = 2",
            "a.b=\"x\ny\"",
        ] {
            let e = set(arg).unwrap_err();
            assert_eq!(e.kind, SceneErrorKind::Set);
            assert!(e.to_string().contains(&format!("--set {arg}")), "{e}");
        }
    }

    #[test]
    fn apply_creates_tables_and_refuses_to_descend_into_values() {
        let mut t: toml::Table = "[a]\nb = 1\n".parse().unwrap();
        apply(&mut t, &set("c.d.e=2").unwrap()).unwrap();
        assert_eq!(t["c"]["d"]["e"].as_integer(), Some(2));
        let e = apply(&mut t, &set("a.b.c=3").unwrap()).unwrap_err();
        assert!(e.contains("`a.b` is a value"), "{e}");
    }
}
