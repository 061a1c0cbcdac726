//! Property tests (proptest) of log parsing and normalisation: no input makes the parser
//! panic, clean numeric tables read back exactly, errors name the file, and the fitted
//! scalings do what they promise on any data. Native only: the Wasm test runner runs
//! `#[wasm_bindgen_test]`s, not these.
use echoleg::data::mapping::ColumnMapping;
use echoleg::data::normalize::{Normalizer, Scaling};
use echoleg::data::table::Table;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Any bytes: a table or an error naming the file — never a panic.
    #[test]
    fn parse_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        match Table::parse("fuzz.csv", &bytes) {
            Ok(t) => prop_assert!(!t.header().is_empty()),
            Err(e) => prop_assert!(e.to_string().contains("fuzz.csv"), "error without the file name: {e}"),
        }
    }

    /// CSV-like text built from delimiters, quotes, newlines and numbers: same promise.
    #[test]
    fn parse_csv_like_text_never_panics(text in "[a-c0-9,;\t\"\r\n.eE+-]{0,300}") {
        if let Err(e) = Table::parse("f.csv", text.as_bytes()) {
            prop_assert!(e.to_string().contains("f.csv"));
        }
    }

    /// A clean numeric table in any of the three delimiters reads back value for value.
    #[test]
    fn numeric_tables_round_trip(
        rows in proptest::collection::vec(proptest::collection::vec(-1e6f64..1e6, 3), 1..40),
        delim in prop::sample::select(vec![',', ';', '\t']),
        crlf in any::<bool>(),
    ) {
        let nl = if crlf { "\r\n" } else { "\n" };
        let d = delim.to_string();
        let mut text = ["a_tau", "b_tau", "c_grf"].join(&d) + nl;
        for r in &rows {
            text += &r.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(&d);
            text += nl;
        }
        let t = Table::parse("ok.csv", text.as_bytes()).expect("clean table");
        let m = ColumnMapping::from_lists("*_tau", "c_grf", None);
        let ds = t.dataset(&m).expect("mapped");
        prop_assert_eq!(ds.len(), rows.len());
        for (i, r) in rows.iter().enumerate() {
            prop_assert_eq!(ds.inputs[2 * i], r[0]);
            prop_assert_eq!(ds.inputs[2 * i + 1], r[1]);
            prop_assert_eq!(ds.targets[i], r[2]);
        }
    }

    /// Min–max maps the fitting data into [0, 1], touching both ends; inverting restores it.
    #[test]
    fn min_max_spans_zero_to_one_and_inverts(
        data in proptest::collection::vec(-1e3f64..1e3, 2..200)
    ) {
        prop_assume!(data.iter().any(|&v| (v - data[0]).abs() > 1e-6));
        let n = Normalizer::fit(&data, 1, Scaling::MinMax).expect("fit");
        let mut x = data.clone();
        n.apply(&mut x);
        let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        prop_assert!(lo.abs() < 1e-12 && (hi - 1.0).abs() < 1e-12, "range [{lo}, {hi}]");
        n.invert(&mut x);
        for (a, b) in x.iter().zip(&data) {
            prop_assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()));
        }
    }

    /// Z-score gives mean 0 and variance 1 on the fitting data.
    #[test]
    fn z_score_standardises(data in proptest::collection::vec(-1e3f64..1e3, 3..200)) {
        prop_assume!(data.iter().any(|&v| (v - data[0]).abs() > 1e-3));
        let n = Normalizer::fit(&data, 1, Scaling::ZScore).expect("fit");
        let x = n.transform(&data);
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
        prop_assert!(mean.abs() < 1e-9, "mean {mean}");
        prop_assert!((var - 1.0).abs() < 1e-6 || (var * x.len() as f64 / (x.len() - 1) as f64 - 1.0).abs() < 1e-6, "variance {var}");
    }
}
