//! The TypeScript of every shape the page reads from the core, generated from the Rust
//! types by `ts-rs`: the page's `www/src/core.ts` is this text, and a test fails when the
//! file is not current (`ECHOLEG_BLESS=1` rewrites it). A field, an enum value or a doc
//! line changed here reaches the page's type checker instead of passing unnoticed.

use ts_rs::{Config, TS};

use super::lessons::{FaultPair, LessonSizes};
use super::session::link::{LinkCounts, LinkLatency, LinkPlan, LinkUpdate, WindowScore};
use super::session::{Evaluation, FileResult, FileSummary, LiveStatus, Role, TrainOptions};
use super::workbench::{DatasetSummary, Loaded, Snapshot};
use crate::data::contact::{ContactScores, ContactThreshold};
use crate::data::faults::{FaultKind, FaultKindInfo, FaultWindow};
use crate::data::filter::InputFilter;
use crate::data::legs::{Channel, Joint, Leg, Spelling};
use crate::data::link::{ChannelInfo, LinkEvent};
use crate::data::mapping::ColumnMapping;
use crate::data::metrics::{Confusion, Scores};
use crate::data::normalize::Scaling;
use crate::data::terrain::Terrain;
use crate::deploy::c::{CDownload, CFile};
use crate::esn::params::{ReadoutJson, RidgeReadout, RlsReadout};
use crate::esn::{ReservoirParams, SparsityConvention};
use crate::limits::Limits;
use crate::sensor::baselines::BaselineKind;
use crate::sensor::choice::{Candidate, Choice, Method, Scheme};
use crate::sensor::physics::{LegGeometry, Statics};
use crate::sensor::pipeline::{
    BaselineScore, BaselineScores, EvalEntry, TerrainBaselines, TerrainScore,
};
use crate::sensor::tune::{Grid, Trial, TrialScore};
use crate::sensor::{TrainConfig, WarmUp};

/// One exported declaration, its doc comment first.
fn declare<T: TS>(cfg: &Config) -> String {
    let docs = T::docs().unwrap_or_default();
    format!("{docs}export {}\n", T::decl(cfg))
}

/// The file `www/src/core.ts`: every shape, in the order of the page's reading (the
/// snapshot, then what requests return).
pub fn declarations() -> String {
    // serde-wasm-bindgen's JSON-compatible serializer writes u64 as a number.
    let cfg = Config::new().with_large_int("number");
    let decls = [
        declare::<Leg>(&cfg),
        declare::<Joint>(&cfg),
        declare::<Channel>(&cfg),
        declare::<Spelling>(&cfg),
        declare::<ChannelInfo>(&cfg),
        declare::<LinkEvent>(&cfg),
        declare::<LinkCounts>(&cfg),
        declare::<WindowScore>(&cfg),
        declare::<LinkLatency>(&cfg),
        declare::<LinkUpdate>(&cfg),
        declare::<LinkPlan>(&cfg),
        declare::<Terrain>(&cfg),
        declare::<Role>(&cfg),
        declare::<ColumnMapping>(&cfg),
        declare::<FileSummary>(&cfg),
        declare::<SparsityConvention>(&cfg),
        declare::<ReservoirParams>(&cfg),
        declare::<RlsReadout>(&cfg),
        declare::<RidgeReadout>(&cfg),
        declare::<ReadoutJson>(&cfg),
        declare::<Scaling>(&cfg),
        declare::<InputFilter>(&cfg),
        declare::<WarmUp>(&cfg),
        declare::<LegGeometry>(&cfg),
        declare::<Statics>(&cfg),
        declare::<TrainConfig>(&cfg),
        declare::<FaultKind>(&cfg),
        declare::<FaultKindInfo>(&cfg),
        declare::<Method>(&cfg),
        declare::<TrainOptions>(&cfg),
        declare::<Candidate>(&cfg),
        declare::<Scheme>(&cfg),
        declare::<Choice>(&cfg),
        declare::<ContactThreshold>(&cfg),
        declare::<ContactScores>(&cfg),
        declare::<Scores>(&cfg),
        declare::<BaselineKind>(&cfg),
        declare::<BaselineScore>(&cfg),
        declare::<BaselineScores>(&cfg),
        declare::<TerrainScore>(&cfg),
        declare::<EvalEntry>(&cfg),
        declare::<TerrainBaselines>(&cfg),
        declare::<FileResult>(&cfg),
        declare::<Confusion>(&cfg),
        declare::<Evaluation>(&cfg),
        declare::<DatasetSummary>(&cfg),
        declare::<Snapshot>(&cfg),
        declare::<Loaded>(&cfg),
        declare::<FaultWindow>(&cfg),
        declare::<LiveStatus>(&cfg),
        declare::<Limits>(&cfg),
        declare::<LessonSizes>(&cfg),
        declare::<FaultPair>(&cfg),
        declare::<CFile>(&cfg),
        declare::<CDownload>(&cfg),
        declare::<Grid>(&cfg),
        declare::<Trial>(&cfg),
        declare::<TrialScore>(&cfg),
    ];
    format!(
        "// Generated from the Rust types by `ts-rs` (src/app/typescript.rs); do not edit.\n\
         // `ECHOLEG_BLESS=1 cargo test --test suite typescript` rewrites it.\n\n{}",
        decls.join("\n")
    )
}
