//! The paper's experiments on the default dataset ([`reproduce`]) and their report with
//! its figures ([`report`]), and what a run too short for the washout costs
//! ([`short_runs`]): what `echoleg reproduce` writes to docs/RESULTS.md. Built on
//! the soft sensor; nothing imports it but the command line.

pub mod report;
pub mod reproduce;
pub mod short_runs;
pub mod stat;
