//! The paper's experiments on the default dataset ([`reproduce`]) and their report with
//! its figures ([`report`]): what `echoleg reproduce` writes to docs/RESULTS.md. Built on
//! the soft sensor; nothing imports it but the command line.

pub mod report;
pub mod reproduce;
