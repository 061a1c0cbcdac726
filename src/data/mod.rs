//! What turns logs into matrices and matrices into numbers.

pub mod bag;
pub mod calibration;
pub mod contact;
pub mod csv;
pub mod faults;
pub mod filter;
pub mod joints;
pub mod legs;
pub mod link;
pub mod mapping;
pub mod metrics;
pub mod normalize;
pub mod read;
pub mod resample;
pub mod runs;
pub mod table;
pub mod terrain;

pub use mapping::{ColumnMapping, Dataset, suggest_mapping};
pub use read::read_table;
pub use table::{Table, TableBuilder};
pub use terrain::Terrain;
