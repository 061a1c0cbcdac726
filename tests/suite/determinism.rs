//! The same seed gives the same model natively and in Wasm: this test pins the native
//! values in `tests/fixtures/determinism.json`; `tests/web.rs` checks Wasm against them.
//! Regenerate (after a deliberate change of the algorithm) with ECHOLEG_BLESS=1.

use crate::common;

use echoleg::esn::bench::determinism_probe;

#[test]
fn native_probe_matches_the_pinned_fixture() {
    let v = determinism_probe(7, 2000).unwrap();
    common::assert_pinned("determinism.json", &v);
}
