//! `[scene.reference]` of a run's scene.toml: the deposit of the same column without the
//! scene's shortcuts, measured (the quick presets carry one, docs/scenes.md).

use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::error::ReportError;

/// The reference deposit as the scene states it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneReference {
    /// The `--set` arguments that undo the shortcuts.
    pub overrides: Vec<String>,
    /// Where the measured pair of runs is kept.
    pub measured_in: String,
    pub repose_deg: f64,
    pub final_height_ratio: f64,
    pub runout_ratio: f64,
}

/// The `[scene.reference]` table of `scene_toml` (the text of `dir`/scene.toml), `None`
/// when it has none; an error naming the file when the table is malformed.
pub fn read(dir: &Path, scene_toml: &str) -> Result<Option<SceneReference>, ReportError> {
    let path = dir.join("scene.toml");
    let table: toml::Table = scene_toml.parse().map_err(|e: toml::de::Error| {
        ReportError::corrupt(&path, format!("not TOML: {}", e.message()))
    })?;
    let Some(value) = table.get("scene").and_then(|s| s.get("reference")) else {
        return Ok(None);
    };
    value
        .clone()
        .try_into()
        .map(Some)
        .map_err(|e: toml::de::Error| {
            ReportError::corrupt(&path, format!("[scene.reference]: {}", e.message()))
        })
}
