//! Fits, figures and reports over talus run directories.
//!
//! `records` reads the files of docs/run-directory.md; `fit` makes the repose-angle fit (the
//! Huber line of `talus-fit`) and the power-law fit (argmin); `theory` is the one door to the
//! closed-form theory; `figures` draws the paper's Figs. 3–17 as SVG (plotters); `report`
//! assembles `report.json` and `html` the self-contained `index.html`. [`cli`] is the entry
//! point shared by `talus report` and the `talus-report` binary.

pub mod calibration;
pub mod error;
pub mod figures;
pub mod fit;
pub mod records;
pub mod report;
pub mod theory;

pub use error::ReportError;
pub mod cli;
pub mod html;
pub mod markdown;
pub mod output;
pub mod study;
pub mod sweep;
pub mod synthetic;

pub use output::{report_dirs, write_report, Outputs};
