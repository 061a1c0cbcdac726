//! The same seed gives the same model natively and in Wasm: this test pins the native
//! values in `tests/fixtures/determinism.json`; `tests/web.rs` checks Wasm against them.
//! Regenerate (after a deliberate change of the algorithm) with ECHOLEG_BLESS=1.
#![cfg(not(target_arch = "wasm32"))]

use echoleg::experiments::bench::determinism_probe;

#[test]
fn native_probe_matches_the_pinned_fixture() {
    let v = determinism_probe(7, 2000).unwrap();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/determinism.json"
    );
    if std::env::var("ECHOLEG_BLESS").is_ok() {
        std::fs::write(path, serde_json::to_string(&v).unwrap()).unwrap();
    }
    let pinned: Vec<f64> = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(pinned.len(), v.len());
    for (i, (a, b)) in v.iter().zip(&pinned).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1.0),
            "value {i}: {a} vs pinned {b}"
        );
    }
    // And the probe is not trivially constant.
    assert!(v.iter().any(|x| x.abs() > 0.1));
}
