//! The scene-key reference (`talus scene --reference`, docs/scenes.md), built from the code
//! so that it cannot drift from it:
//!
//! - the keys and their meaning: the spec structs' fields and doc comments, read from the
//!   source files themselves (the same text `cargo doc` shows);
//! - the units: the unit suffix of each key's name (`_m`, `_pa`, `_deg`, `_n_per_m`, …);
//! - the defaults: the `Default` impls, as a minimal scene serialises them;
//! - the valid ranges: the loader's own error text for a value out of range (NaN for a
//!   number, the largest integer, an unknown word), so that the range is the one the
//!   validators check.

use super::common::{DEFAULT_CHECKPOINT_INTERVAL_S, DEFAULT_CREEP_FRACTION};
use super::loader::{SceneErrorKind, SceneSource};
use super::{Method, SceneSpec};
use std::collections::BTreeMap;
use std::path::Path;

/// One scene key.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyDoc {
    /// Dotted TOML path, e.g. `material.poisson_ratio`.
    pub key: String,
    /// SI unit from the key's name; `—` for a pure number, flag or word.
    pub unit: &'static str,
    /// The default as TOML, `required`, or `none` (an optional key left out).
    pub default: String,
    /// The valid values, as the loader states them.
    pub range: String,
    /// The field's doc comment (and its enum's variants).
    pub meaning: String,
}

/// The spec sources every method shares, then each method's own.
const COMMON: &str = include_str!("common.rs");
const SPH: &str = include_str!("../sph/scene.rs");
const DEM: &str = include_str!("../dem/scene.rs");
const DEM_ROTATION: &str = include_str!("../dem/rotational_resistance.rs");

/// The smallest scene of each method: the keys it must write are the required ones.
pub fn minimal_scene(method: Method) -> &'static str {
    match method {
        Method::Sph => {
            "[scene]\nmethod = \"sph\"\n[geometry]\naspect_ratio = 2.0\nr_i_m = 0.0498\n"
        }
        Method::Dem => {
            "[scene]\nmethod = \"dem\"\n[geometry]\naspect_ratio = 0.55\nr_i_m = 0.00568\n"
        }
    }
}

const REQUIRED: [&str; 3] = ["scene.method", "geometry.aspect_ratio", "geometry.r_i_m"];

/// Defaults that the serialisation leaves out (so that older scene hashes keep), as the
/// `Default` impls set them.
fn unserialised_default(key: &str) -> Option<String> {
    match key {
        "stop.creep_fraction" => Some(toml_number(DEFAULT_CREEP_FRACTION)),
        "output.checkpoint_interval_s" => Some(toml_number(DEFAULT_CHECKPOINT_INTERVAL_S)),
        "output.vtu_format" => Some("\"binary\"".into()),
        "numerics.wall_stress" => Some("\"geostatic\"".into()),
        _ => None,
    }
}

fn toml_number(x: f64) -> String {
    toml::Value::Float(x).to_string()
}

/// Unit suffixes of key names, longest first.
const UNITS: [(&str, &str); 9] = [
    ("_kg_per_m3", "kg/m³"),
    ("_n_per_m", "N/m"),
    ("_m_per_s", "m/s"),
    ("_per_s", "1/s"),
    ("_over_dx", "Δx"),
    ("_pa", "Pa"),
    ("_deg", "°"),
    ("_m", "m"),
    ("_s", "s"),
];

fn unit_of(key: &str) -> &'static str {
    let name = key.rsplit('.').next().unwrap_or(key);
    UNITS
        .iter()
        .find(|(suffix, _)| name.ends_with(suffix))
        .map_or("—", |(_, u)| u)
}

/// A field of a spec struct as its source declares it.
#[derive(Debug, Clone)]
struct Field {
    name: String,
    ty: String,
    doc: String,
}

/// A struct's fields, or an enum's variants (with their fields), as the source declares them.
#[derive(Debug, Clone, Default)]
struct Item {
    fields: Vec<Field>,
    is_enum: bool,
    tagged: bool,
    rename: Rename,
    variants: Vec<(String, String, Vec<Field>)>,
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
enum Rename {
    #[default]
    AsIs,
    Lowercase,
    SnakeCase,
}

impl Rename {
    fn apply(self, name: &str) -> String {
        match self {
            Rename::AsIs => name.to_string(),
            Rename::Lowercase => name.to_lowercase(),
            Rename::SnakeCase => {
                let mut s = String::new();
                for (i, c) in name.chars().enumerate() {
                    if c.is_uppercase() && i > 0 {
                        s.push('_');
                    }
                    s.extend(c.to_lowercase());
                }
                s
            }
        }
    }
}

/// Doc text for Markdown: one line, intra-doc links as code.
fn clean_doc(lines: &[String]) -> String {
    lines
        .join(" ")
        .replace("[`", "`")
        .replace("`]", "`")
        .replace('|', "\\|")
        .trim()
        .to_string()
}

/// The `pub struct` and `pub enum` items of `src` by name (top-level ones, written as
/// rustfmt writes them).
fn parse_items(src: &str) -> BTreeMap<String, Item> {
    let mut items = BTreeMap::new();
    let (mut doc, mut attrs): (Vec<String>, Vec<String>) = (Vec::new(), Vec::new());
    let mut current: Option<(String, Item)> = None;
    let mut variant: Option<(String, String, Vec<Field>)> = None;
    for line in src.lines() {
        let t = line.trim();
        if let Some((name, item)) = current.as_mut() {
            if line == "}" {
                items.insert(name.clone(), std::mem::take(item));
                current = None;
                continue;
            }
            if let Some(d) = t.strip_prefix("///") {
                doc.push(d.trim().to_string());
            } else if t.starts_with("#[") {
                continue;
            } else if let Some(f) = t.strip_prefix("pub ").and_then(parse_field) {
                item.fields.push(Field {
                    doc: clean_doc(&doc),
                    ..f
                });
                doc.clear();
            } else if item.is_enum {
                let in_variant = variant.is_some();
                if in_variant && (t == "}," || t == "}") {
                    item.variants.extend(variant.take());
                } else if in_variant {
                    if let Some(f) = parse_field(t) {
                        variant.as_mut().unwrap().2.push(Field {
                            doc: clean_doc(&doc),
                            ..f
                        });
                    }
                    doc.clear();
                } else if let Some(v) = t.strip_suffix(" {") {
                    variant = Some((v.to_string(), clean_doc(&doc), Vec::new()));
                    doc.clear();
                } else if let Some((v, rest)) = t.split_once(" { ") {
                    let fields = rest
                        .trim_end_matches(['}', ',', ' '])
                        .split(',')
                        .filter_map(|f| parse_field(f.trim()))
                        .collect();
                    item.variants.push((v.to_string(), clean_doc(&doc), fields));
                    doc.clear();
                } else if let Some(v) = t.strip_suffix(',') {
                    item.variants
                        .push((v.to_string(), clean_doc(&doc), Vec::new()));
                    doc.clear();
                }
            }
            continue;
        }
        if let Some(d) = t.strip_prefix("///") {
            doc.push(d.trim().to_string());
        } else if t.starts_with("#[") {
            attrs.push(t.to_string());
        } else {
            let header = line
                .strip_prefix("pub struct ")
                .map(|n| (n, false))
                .or_else(|| line.strip_prefix("pub enum ").map(|n| (n, true)));
            if let Some((n, is_enum)) = header.filter(|(n, _)| n.ends_with(" {")) {
                let serde = attrs.join(" ");
                let rename = if serde.contains("rename_all = \"lowercase\"") {
                    Rename::Lowercase
                } else if serde.contains("rename_all = \"snake_case\"") {
                    Rename::SnakeCase
                } else {
                    Rename::AsIs
                };
                let item = Item {
                    is_enum,
                    tagged: serde.contains("tag = "),
                    rename,
                    ..Item::default()
                };
                current = Some((n.trim_end_matches(" {").to_string(), item));
            }
            doc.clear();
            attrs.clear();
        }
    }
    items
}

/// `name: Type,` → the field (doc filled in by the caller).
fn parse_field(t: &str) -> Option<Field> {
    let (name, ty) = t.split_once(": ")?;
    let name = name.trim();
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c == '_' || c.is_ascii_digit())
    {
        return None;
    }
    Some(Field {
        name: name.to_string(),
        ty: ty.trim().trim_end_matches(',').to_string(),
        doc: String::new(),
    })
}

fn strip_option(ty: &str) -> (&str, bool) {
    match ty.strip_prefix("Option<").and_then(|t| t.strip_suffix('>')) {
        Some(inner) => (inner, true),
        None => (ty, false),
    }
}

/// A key with its declared type, doc, and the enum it takes its words from (if any).
#[derive(Debug, Clone)]
struct Leaf {
    key: String,
    ty: String,
    optional: bool,
    meaning: String,
}

fn walk(items: &BTreeMap<String, Item>, root: &str, prefix: &str, out: &mut Vec<Leaf>) {
    let Some(item) = items.get(root) else { return };
    for f in &item.fields {
        let key = format!("{prefix}{}", f.name);
        let (ty, optional) = strip_option(&f.ty);
        match items.get(ty) {
            Some(inner) if !inner.is_enum => walk(items, ty, &format!("{key}."), out),
            Some(e) => out.push(Leaf {
                key,
                ty: ty.to_string(),
                optional,
                meaning: with_variants(&f.doc, e),
            }),
            None => out.push(Leaf {
                key,
                ty: ty.to_string(),
                optional,
                meaning: f.doc.clone(),
            }),
        }
    }
}

/// The field's doc, then each variant's word (and fields, for a tagged table) and doc.
fn with_variants(doc: &str, e: &Item) -> String {
    let mut s = doc.to_string();
    for (name, vdoc, fields) in e.variants.iter().filter(|v| !v.1.is_empty()) {
        let word = e.rename.apply(name);
        let head = if e.tagged {
            let fs: Vec<String> = fields.iter().map(|f| f.name.clone()).collect();
            if fs.is_empty() {
                format!("`{{ model = \"{word}\" }}`")
            } else {
                format!("`{{ model = \"{word}\", {} }}`", fs.join(", "))
            }
        } else {
            format!("`\"{word}\"`")
        };
        s.push_str(&format!(" {head}: {vdoc}"));
        if e.tagged {
            for f in fields.iter().filter(|f| !f.doc.is_empty()) {
                s.push_str(&format!(" (`{}`: {})", f.name, f.doc));
            }
        }
    }
    s.trim().to_string()
}

fn sources(method: Method) -> Vec<&'static str> {
    match method {
        Method::Sph => vec![COMMON, SPH],
        Method::Dem => vec![COMMON, DEM, DEM_ROTATION],
    }
}

fn root(method: Method) -> &'static str {
    match method {
        Method::Sph => "SphScene",
        Method::Dem => "DemScene",
    }
}

fn get<'a>(t: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let mut v = t.get(parts.next()?)?;
    for p in parts {
        v = v.get(p)?;
    }
    Some(v)
}

/// Set the dotted `key` of `t` to `value`, making the tables on the way.
pub fn set_key(t: &mut toml::Table, key: &str, value: toml::Value) {
    let parts: Vec<&str> = key.split('.').collect();
    let mut table = t;
    for p in &parts[..parts.len() - 1] {
        let entry = table
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let toml::Value::Table(next) = entry else {
            return;
        };
        table = next;
    }
    table.insert(parts[parts.len() - 1].to_string(), value);
}

/// What the loader says about `key` set to `value` in `base`: the validator's range, or
/// (`words`) the schema's expected words.
fn loader_says<S: SceneSpec>(
    base: &toml::Table,
    key: &str,
    value: toml::Value,
    words: bool,
) -> Option<String> {
    let mut t = base.clone();
    set_key(&mut t, key, value);
    let text = toml::to_string(&t).ok()?;
    let e = SceneSource::from_text(Path::new("scene.toml"), text, &[])
        .and_then(|s| s.scene::<S>())
        .err()?;
    match e.kind {
        SceneErrorKind::Invalid if e.place.field.as_deref() == Some(key) => {
            Some(e.message.trim_start_matches("expected ").to_string())
        }
        SceneErrorKind::Schema if words => e
            .message
            .split_once(", expected ")
            .map(|(_, words)| words.to_string()),
        _ => None,
    }
}

/// Values outside every range a key of type `ty` may have, tried in turn.
fn probes(ty: &str, tagged: bool) -> Vec<toml::Value> {
    use toml::Value as V;
    match ty {
        "f64" => vec![V::Float(f64::NAN)],
        "u32" => vec![V::Integer(0), V::Integer(u32::MAX as i64)],
        "u64" => vec![V::Integer(0), V::Integer(i64::MAX)],
        _ if tagged => {
            let mut t = toml::Table::new();
            t.insert("model".into(), V::String("?".into()));
            vec![V::Table(t)]
        }
        _ => vec![V::String("?".into())],
    }
}

/// The reference of every key of `method`'s scenes, in the order the specs declare them.
pub fn reference(method: Method) -> Vec<KeyDoc> {
    match method {
        Method::Sph => reference_of::<crate::sph::SphScene>(method),
        Method::Dem => reference_of::<crate::dem::DemScene>(method),
    }
}

fn reference_of<S: SceneSpec>(method: Method) -> Vec<KeyDoc> {
    let mut items = BTreeMap::new();
    for src in sources(method) {
        items.extend(parse_items(src));
    }
    let mut leaves = Vec::new();
    walk(&items, root(method), "", &mut leaves);
    let spec: S = toml::from_str(minimal_scene(method)).expect("the minimal scene loads");
    let defaults: toml::Table =
        toml::from_str(&toml::to_string(&spec).unwrap_or_default()).unwrap_or_default();
    // Probes change one key of the whole default scene (a table such as `contact.floor`
    // needs all its keys).
    let mut base = defaults.clone();
    // The keys of an optional table left out (DEM `effects.layer_tags`, `scene.reference`)
    // are probed with the table present, its other keys at 1 (or a string, a list of one).
    for l in leaves.iter().filter(|l| !l.optional) {
        let parent = l.key.rsplit_once('.').map_or("", |(p, _)| p);
        if !parent.is_empty() && get(&defaults, parent).is_none() && get(&base, &l.key).is_none() {
            let one = match l.ty.as_str() {
                "f64" => toml::Value::Float(1.0),
                "String" => toml::Value::String("x".into()),
                "Vec<String>" => toml::Value::Array(vec![toml::Value::String("x.y=1".into())]),
                _ => toml::Value::Integer(1),
            };
            set_key(&mut base, &l.key, one);
        }
    }
    leaves
        .into_iter()
        .map(|l| {
            let tagged = items.get(&l.ty).is_some_and(|i| i.tagged);
            let default = if REQUIRED.contains(&l.key.as_str()) {
                "required".to_string()
            } else if let Some(v) = get(&defaults, &l.key) {
                v.to_string()
            } else if let Some(d) = unserialised_default(&l.key) {
                d
            } else {
                "none".to_string()
            };
            let range = match l.ty.as_str() {
                "bool" => "true or false".to_string(),
                "String" => "a string".to_string(),
                "Vec<String>" => "a list of strings".to_string(),
                ty => {
                    let numeric = matches!(ty, "f64" | "u32" | "u64");
                    probes(ty, tagged)
                        .into_iter()
                        .find_map(|p| loader_says::<S>(&base, &l.key, p, !numeric))
                        .unwrap_or_else(|| match ty {
                            "u32" | "u64" => "an integer ≥ 0".to_string(),
                            _ => "any".to_string(),
                        })
                }
            };
            KeyDoc {
                unit: unit_of(&l.key),
                key: l.key,
                default,
                range,
                meaning: if l.optional && l.meaning.is_empty() {
                    "optional".into()
                } else {
                    l.meaning
                },
            }
        })
        .collect()
}

/// docs/scenes.md: the reference of both methods as Markdown tables.
pub fn markdown() -> String {
    let mut s = String::from(
        "# Scene keys\n\n\
         Every key of a scene file, with its unit, default, valid range and meaning. \
         Generated from the code by `talus scene --reference > docs/scenes.md` \
         (a test fails when this file is out of date); do not edit it by hand.\n\n\
         A scene is a TOML file whose `[scene] method` is `\"sph\"` or `\"dem\"`; a key \
         `a.b` is the key `b` of the table `[a]`. `talus run SCENE --set a.b=VALUE` \
         overrides one key. The ranges are the loader's: a value outside them is an \
         error naming the file, the key and the range. `required`: the key has no \
         default; `none`: the key may be left out, with the meaning given.\n",
    );
    for (method, title) in [(Method::Sph, "SPH scenes"), (Method::Dem, "DEM scenes")] {
        s.push_str(&format!(
            "\n## {title} (`method = \"{}\"`)\n\n| key | unit | default | valid range | meaning |\n|---|---|---|---|---|\n",
            method.as_str()
        ));
        for k in reference(method) {
            s.push_str(&format!(
                "| `{}` | {} | `{}` | {} | {} |\n",
                k.key,
                k.unit,
                k.default.replace('|', "\\|"),
                k.range.replace('|', "\\|"),
                k.meaning
            ));
        }
    }
    s
}
