//! The terrain classes and their readout targets (downhill 0, flat 0.5, uphill 1).

use serde::{Deserialize, Serialize};
use ts_rs::TS;

/// Terrain classes and their readout targets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS)]
#[serde(rename_all = "snake_case")]
pub enum Terrain {
    /// Target 0.
    Downhill,
    /// Target 0.5.
    Flat,
    /// Target 1.
    Uphill,
}

impl Terrain {
    /// All three, in target order.
    pub const ALL: [Terrain; 3] = [Terrain::Downhill, Terrain::Flat, Terrain::Uphill];
    /// Labels in target order.
    pub const LABELS: [&'static str; 3] = ["downhill", "flat", "uphill"];
    /// The readout target: 0, 0.5, 1.
    pub fn target(self) -> f64 {
        match self {
            Terrain::Downhill => 0.0,
            Terrain::Flat => 0.5,
            Terrain::Uphill => 1.0,
        }
    }
    /// Index 0, 1, 2.
    pub fn index(self) -> usize {
        match self {
            Terrain::Downhill => 0,
            Terrain::Flat => 1,
            Terrain::Uphill => 2,
        }
    }
    /// The lowercase label.
    pub fn label(self) -> &'static str {
        Self::LABELS[self.index()]
    }
    /// The class whose target is nearest to `v`.
    pub fn nearest(v: f64) -> Terrain {
        if v < 0.25 {
            Terrain::Downhill
        } else if v < 0.75 {
            Terrain::Flat
        } else {
            Terrain::Uphill
        }
    }
    /// Parses a label: `flat`/`level`, `uphill`/`up`, `downhill`/`down`, or 0 / 0.5 / 1.
    pub fn parse(s: &str) -> Option<Terrain> {
        match s.trim().to_ascii_lowercase().as_str() {
            "flat" | "level" | "0.5" => Some(Terrain::Flat),
            "uphill" | "up" | "1" | "1.0" => Some(Terrain::Uphill),
            "downhill" | "down" | "0" | "0.0" => Some(Terrain::Downhill),
            _ => None,
        }
    }
}
