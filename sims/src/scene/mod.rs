//! Scene files: serde specs (data), validated once into what the solvers run (runtime).
//!
//! A scene is a TOML file. The sections every method shares are in [`common`]; the
//! method-specific ones (`[material]`, `[effects]`, `[numerics]`) belong to `sph::scene`
//! and `dem::scene`. Specs never hold particle arrays, and runtime types never derive
//! `Deserialize`.

pub mod common;
pub mod limits;
pub mod loader;
pub mod locate;
pub mod reference;

pub use common::{
    validate_common, CostEstimate, FieldError, GeometrySpec, Method, OutputSpec, ReferenceSpec,
    SceneHeader, SceneSpec, StopSpec, VtuFormat, WallMotion, WallSpec,
    DEFAULT_CHECKPOINT_INTERVAL_S, GRAVITY,
};
pub use loader::{load_file, peek_method, Place, SceneError, SceneErrorKind, SceneSource};
