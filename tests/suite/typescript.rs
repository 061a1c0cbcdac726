//! The page's TypeScript of the core's shapes (`www/src/core.ts`) is what `ts-rs` makes of
//! the Rust types today: a field, an enum value or a doc line changed in Rust fails here
//! until `ECHOLEG_BLESS=1` rewrites the file, and then the page's type check says where
//! the page must follow.

#[test]
fn the_pages_typescript_of_the_core_is_generated_from_the_rust_types() {
    let path = format!("{}/www/src/core.ts", env!("CARGO_MANIFEST_DIR"));
    let fresh = echoleg::app::typescript::declarations();
    if std::env::var("ECHOLEG_BLESS").is_ok() {
        std::fs::write(&path, &fresh).unwrap();
    }
    let pinned = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        pinned == fresh,
        "www/src/core.ts is not what the Rust types generate: rerun with ECHOLEG_BLESS=1 \
         (then `npm --prefix www run typecheck` says what the page must change)"
    );
}

#[test]
fn the_generated_typescript_holds_every_enum_by_value_and_every_optional_field() {
    let ts = echoleg::app::typescript::declarations();
    for decl in [
        r#"export type Role = "train" | "test" | "validation" | "off";"#,
        r#"export type FaultKind = "zero" | "minimum" | "frozen" | "noisy" | "missing";"#,
        r#"export type BaselineKind = "fir" | "linear" | "static_knee" | "physics" | "physics_gated";"#,
        "export type ReadoutParams = RlsReadout | RidgeReadout;",
    ] {
        assert!(ts.contains(decl), "missing: {decl}");
    }
    // A baseline that was not fitted is absent from the JSON, not null.
    assert!(ts.contains("fir?: BaselineScore"), "{ts}");
    // serde-wasm-bindgen writes u64 as a number: no bigint reaches the page.
    assert!(!ts.contains("bigint"));
}
