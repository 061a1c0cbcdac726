//! What turns logs into matrices and matrices into numbers.

pub mod bag;
pub mod faults;
pub mod filter;
pub mod legs;
pub mod log;
pub mod metrics;
pub mod normalize;
pub mod read;
pub mod resample;

pub use log::{ColumnMapping, Dataset, Table, Terrain};
pub use read::read_table;
