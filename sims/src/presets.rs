//! The preset scenes of `scenes/`, embedded in the binary so `talus reproduce` runs from a
//! fresh clone anywhere. (name, TOML text); the name is the file stem.

macro_rules! preset {
    ($name:literal) => {
        (
            $name,
            include_str!(concat!("../../scenes/", $name, ".toml")),
        )
    };
}

/// Small scenes that each finish in 5 to 100 s on 2 cores (docs/performance.md, *What each
/// preset costs*): the paper's physics, except that the DEM ones use rolling friction for the
/// rotational resistance, since the paper's angular-velocity factor never lets a deposit come
/// to rest (docs/rotational-resistance.md, *A decay alone gives no deposit at rest*).
pub fn quick() -> &'static [(&'static str, &'static str)] {
    &[
        preset!("quick-sph-a0.55"),
        preset!("quick-sph-a2"),
        preset!("quick-sph-a5.5"),
        preset!("quick-dem-a0.55"),
        preset!("quick-dem-a2"),
    ]
}

/// The paper's resolutions (§2.1.2, §2.2.3): hours each on 2 cores.
pub fn paper() -> &'static [(&'static str, &'static str)] {
    &[
        preset!("paper-sph-a0.55"),
        preset!("paper-sph-a1"),
        preset!("paper-sph-a2"),
        preset!("paper-sph-a3"),
        preset!("paper-sph-a4"),
        preset!("paper-sph-a5.5"),
        preset!("paper-dem-a0.55"),
        preset!("paper-dem-a1"),
        preset!("paper-dem-a2"),
    ]
}

/// Dynamic-collapse companions (wall removed at t = 0) of the quick presets.
pub fn release() -> &'static [(&'static str, &'static str)] {
    &[
        preset!("quick-sph-release-a2"),
        preset!("quick-dem-release-a2"),
    ]
}

/// Every preset: the quick, paper and release ones, in that order.
pub fn all() -> impl Iterator<Item = &'static (&'static str, &'static str)> {
    quick().iter().chain(paper()).chain(release())
}

/// A preset by name.
pub fn find(name: &str) -> Option<&'static str> {
    all().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

#[cfg(test)]
mod tests {
    /// Every embedded preset names itself and its method, so the sweep can label runs.
    #[test]
    fn presets_are_named_after_their_files() {
        for (name, text) in super::all() {
            assert!(text.contains(&format!("name = \"{name}\"")), "{name}");
            let method = if name.contains("-sph-") { "sph" } else { "dem" };
            assert!(text.contains(&format!("method = \"{method}\"")), "{name}");
        }
    }
}
