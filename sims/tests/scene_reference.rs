//! The scene-key reference (`talus scene --reference`, docs/scenes.md) against the loader:
//! it names every key a scene may hold, and only keys the loader knows.

use std::path::Path;
use talus_sims::scene::reference::{minimal_scene, reference, set_key, KeyDoc};
use talus_sims::scene::{Method, SceneSource};

/// Leaf keys of a TOML table, dotted.
fn leaves(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in t {
        match v {
            toml::Value::Table(inner) => leaves(inner, &format!("{prefix}{k}."), out),
            _ => out.push(format!("{prefix}{k}")),
        }
    }
}

/// The reference covers `key`: the key itself, or a tagged table that holds it
/// (`effects.rotational_resistance.factor`).
fn covered(refs: &[KeyDoc], key: &str) -> bool {
    refs.iter()
        .any(|r| r.key == key || key.starts_with(&format!("{}.", r.key)))
}

fn load(method: Method, text: String) -> Result<(), talus_sims::scene::SceneError> {
    let s = SceneSource::from_text(Path::new("scene.toml"), text, &[])?;
    match method {
        Method::Sph => s.scene::<talus_sims::sph::SphScene>().map(|_| ()),
        Method::Dem => s.scene::<talus_sims::dem::DemScene>().map(|_| ()),
    }
}

/// Every key the default scene serialises to, and every key of every preset, is in the
/// reference.
#[test]
fn every_serialised_and_preset_key_is_in_the_reference() {
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    for method in [Method::Sph, Method::Dem] {
        let refs = reference(method);
        let text = match method {
            Method::Sph => toml::to_string(
                &toml::from_str::<talus_sims::sph::SphScene>(minimal_scene(method)).unwrap(),
            ),
            Method::Dem => toml::to_string(
                &toml::from_str::<talus_sims::dem::DemScene>(minimal_scene(method)).unwrap(),
            ),
        }
        .unwrap();
        let mut keys = Vec::new();
        leaves(&text.parse().unwrap(), "", &mut keys);
        assert!(keys.len() > 30, "{keys:?}");
        for k in &keys {
            assert!(
                covered(&refs, k),
                "{}: `{k}` is not in the reference",
                method.as_str()
            );
        }
        let mut presets = 0;
        for entry in std::fs::read_dir(&scenes).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_none_or(|e| e != "toml") {
                continue;
            }
            let t: toml::Table = std::fs::read_to_string(&p).unwrap().parse().unwrap();
            let m = t
                .get("scene")
                .and_then(|s| s.get("method"))
                .and_then(|m| m.as_str());
            if m != Some(method.as_str()) {
                continue;
            }
            presets += 1;
            let mut keys = Vec::new();
            leaves(&t, "", &mut keys);
            for k in &keys {
                assert!(
                    covered(&refs, k),
                    "{}: `{k}` is not in the reference",
                    p.display()
                );
            }
        }
        assert!(
            presets > 0,
            "no {} preset in {}",
            method.as_str(),
            scenes.display()
        );
    }
}

/// Every key of the reference is one the loader knows (no `unknown field`), with a meaning
/// and a valid range.
#[test]
fn every_reference_key_is_known_to_the_loader_and_documented() {
    for method in [Method::Sph, Method::Dem] {
        let refs = reference(method);
        assert!(refs.len() > 40, "{}", refs.len());
        let base: toml::Table = minimal_scene(method).parse().unwrap();
        for r in &refs {
            assert!(!r.meaning.is_empty(), "{}: no meaning", r.key);
            assert!(
                !r.range.is_empty() && r.range != "any",
                "{}: no range",
                r.key
            );
            assert!(!r.default.is_empty(), "{}: no default", r.key);
            let mut t = base.clone();
            set_key(&mut t, &r.key, toml::Value::String("?".into()));
            if let Err(e) = load(method, toml::to_string(&t).unwrap()) {
                assert!(
                    !e.message.contains("unknown field"),
                    "{}: {}",
                    r.key,
                    e.message
                );
            }
        }
    }
}

/// Units come from the key names, defaults from the `Default` impls, ranges from the
/// validators.
#[test]
fn units_defaults_and_ranges_come_from_the_code() {
    let sph = reference(Method::Sph);
    let key = |refs: &[KeyDoc], k: &str| refs.iter().find(|r| r.key == k).cloned().unwrap();
    let nu = key(&sph, "material.poisson_ratio");
    assert_eq!((nu.unit, nu.default.as_str()), ("—", "0.3"));
    assert_eq!(nu.range, "a number in (0, 0.5)");
    let rho = key(&sph, "material.density_kg_per_m3");
    assert_eq!((rho.unit, rho.default.as_str()), ("kg/m³", "1540.0"));
    assert_eq!(key(&sph, "geometry.r_i_m").default, "required");
    let dem = reference(Method::Dem);
    let u = key(&dem, "wall.u_r_m_per_s");
    assert_eq!((u.unit, u.default.as_str()), ("m/s", "none"));
    let motion = key(&dem, "wall.motion");
    assert!(
        motion.range.contains("`radial`") && motion.range.contains("`release`"),
        "{motion:?}"
    );
    assert_eq!(key(&dem, "stop.creep_fraction").default, "0.05");
}
