//! Shared by the criterion benches: reading back the estimates of this run.

/// Criterion's mean estimate (ns) of `group/id/param` from this run's files.
pub fn mean_ns(group: &str, id: &str, param: impl std::fmt::Display) -> Option<f64> {
    let path = format!("target/criterion/{group}/{id}/{param}/new/estimates.json");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    v["mean"]["point_estimate"].as_f64()
}
