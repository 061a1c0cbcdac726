//! The entry points of the cargo-fuzz targets (`fuzz/`), here so that the corpus replay
//! test (`tests/suite/fuzz_corpus.rs`) runs exactly what the fuzzer runs, on stable, in CI.
//! Each takes any bytes and must return without panicking; what it returns is not judged.

pub mod c_lex;

use crate::app::session::Session;
use crate::data::mapping::suggest_mapping;
use crate::data::table::Table;

/// A short log in the canonical column names, loaded before a fuzzed model is imported so
/// that the import also maps and runs a file.
const LOG: &str = "t,FL_hip2_tau,FL_knee_tau,FR_hip2_tau,FR_knee_tau,HL_hip2_tau,HL_knee_tau,\
                   HR_hip2_tau,HR_knee_tau,FL_grf,FR_grf,HL_grf,HR_grf,terrain\n\
                   0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,1,2,3,4,flat\n\
                   0.05,0.2,0.1,0.4,0.3,0.6,0.5,0.8,0.7,2,1,4,3,flat\n\
                   0.1,0.3,0.2,0.1,0.4,0.7,0.6,0.5,0.8,3,2,1,4,uphill\n";

/// Any bytes through the log parser and the mapping suggested from their header.
pub fn parse_log(data: &[u8]) {
    if let Ok(t) = Table::parse("fuzz.csv", data) {
        let m = suggest_mapping(t.header());
        let _ = t.dataset(&m);
    }
}

/// Any bytes as a ROS 2 bag (the MCAP magic put in front when they lack it, so that the
/// fuzzer explores the bag reader rather than the CSV one), then the suggested mapping.
pub fn read_bag(data: &[u8]) {
    let bytes = if crate::data::bag::is_mcap(data) {
        std::borrow::Cow::Borrowed(data)
    } else {
        std::borrow::Cow::Owned([mcap::MAGIC, data].concat())
    };
    if let Ok(t) = crate::data::bag::read("fuzz.mcap", &bytes, crate::paper::SAMPLE_RATE) {
        let m = suggest_mapping(t.header());
        let _ = t.dataset(&m);
    }
}

/// Any bytes as a model file, imported into a session with a file loaded (the page's path).
pub fn import_model(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut s = Session::new();
    if s.load("walk.csv", LOG.as_bytes()).is_ok() {
        let _ = s.import_model("fuzz.json", text);
    }
}

/// Any bytes as the column names, file name and numbers of a small model, exported as C
/// ([`crate::deploy::c::export`]). The export may refuse (a NUL in a name, a number C
/// cannot hold); what it writes must hold: the same tokens with trigraphs on and off, the
/// same tokens as the export of the same model with plain names but for the contents of
/// string literals, the header and demo unchanged, and the name tables decoding to the
/// names exactly ([`c_lex`]). A violation panics, which is what the fuzzer looks for.
pub fn export_c(data: &[u8]) {
    use crate::deploy::c::export;
    let Some((sensor, model)) = fuzzed_sensor(data) else {
        return;
    };
    let Ok(hostile) = export(&sensor, &model, crate::paper::SAMPLE_RATE) else {
        return;
    };
    let mut plain_sensor = sensor.clone();
    for (i, n) in plain_sensor.input_names.iter_mut().enumerate() {
        *n = format!("in{i}");
    }
    for (i, n) in plain_sensor.target_names.iter_mut().enumerate() {
        *n = format!("out{i}");
    }
    let plain = match export(&plain_sensor, "model", crate::paper::SAMPLE_RATE) {
        Ok(p) => p,
        Err(e) => panic!("the model with plain names is refused: {e}"),
    };
    assert_eq!(hostile.header, plain.header, "a name reached the header");
    assert_eq!(hostile.demo, plain.demo, "a name reached the demo");
    let masked = |tokens: Vec<c_lex::CToken>| -> Vec<c_lex::CToken> {
        (tokens.into_iter())
            .map(|t| match t {
                c_lex::CToken::Str(_) => c_lex::CToken::Str(Vec::new()),
                t => t,
            })
            .collect()
    };
    let lex = |text: &str, trigraphs: bool| match c_lex::c_tokens(text, trigraphs) {
        Ok(t) => t,
        Err(e) => panic!("the export is not valid C ({e})"),
    };
    let on = lex(&hostile.source, true);
    assert_eq!(
        on,
        lex(&hostile.source, false),
        "trigraphs change the tokens"
    );
    assert_eq!(
        masked(on.clone()),
        masked(lex(&plain.source, true)),
        "a name changed tokens outside its string literal"
    );
    let bytes = |names: &[String]| -> Vec<Vec<u8>> {
        names.iter().map(|n| n.as_bytes().to_vec()).collect()
    };
    let outputs = crate::deploy::output_names(&sensor);
    for (table, want) in [
        ("echoleg_input_names", bytes(&sensor.input_names)),
        ("echoleg_output_names", bytes(&outputs)),
        ("echoleg_model_name", vec![model.as_bytes().to_vec()]),
    ] {
        assert_eq!(
            c_lex::initialiser_strings(&on, table),
            Some(want),
            "{table} does not decode to the names"
        );
    }
}

/// A model of 6 units whose names and file name are `data`'s text and whose readout and
/// scalings are its numbers: the first byte chooses the shape (inputs, targets, terrain,
/// input filter, direct inputs); the rest, split at 0xFF bytes (never in UTF-8), gives
/// the names, the file name, then the numbers as little-endian f64.
fn fuzzed_sensor(data: &[u8]) -> Option<(crate::sensor::pipeline::SoftSensor, String)> {
    use crate::data::normalize::{Normalizer, Scaling};
    use crate::esn::{LinearMap, reservoir::Reservoir};
    use crate::sensor::pipeline::{SoftSensor, TrainConfig};
    let (&shape, rest) = data.split_first()?;
    let n_in = 1 + usize::from(shape & 3);
    let n_t = 1 + usize::from((shape >> 2) & 1);
    let mut parts = rest.split(|&b| b == 0xFF);
    let mut text = || String::from_utf8_lossy(parts.next().unwrap_or_default()).into_owned();
    let input_names: Vec<String> = (0..n_in).map(|_| text()).collect();
    let target_names: Vec<String> = (0..n_t).map(|_| text()).collect();
    let model = text();
    let numbers: Vec<u8> = parts.flatten().copied().collect();
    let mut numbers =
        (numbers.chunks_exact(8)).map(|c| f64::from_le_bytes(c.try_into().unwrap_or_default()));
    let mut config = TrainConfig::default();
    config.reservoir.units = 6;
    config.readout.direct_inputs = shape & 32 != 0;
    if shape & 16 != 0 {
        config.input_filter = Some(crate::data::filter::InputFilter::default());
    }
    let reservoir = Reservoir::new(&config.reservoir, n_in).ok()?;
    let features = 6 + if config.readout.direct_inputs {
        n_in
    } else {
        0
    };
    let mut map = |outputs: usize| {
        let mut m = LinearMap {
            features,
            outputs,
            weights: vec![0.25; features * outputs],
            bias: vec![0.0; outputs],
        };
        for v in m.weights.iter_mut().chain(&mut m.bias) {
            *v = numbers.next().unwrap_or(*v);
        }
        m
    };
    let readout = map(n_t);
    let terrain = (shape & 8 != 0).then(|| map(1));
    let norm = |n: usize| Normalizer {
        scaling: Scaling::MinMax,
        offset: vec![0.5; n],
        scale: vec![2.0; n],
        stats: None,
    };
    let sensor = SoftSensor {
        reservoir,
        config,
        input_names,
        target_names,
        input_norm: norm(n_in),
        target_norm: norm(n_t),
        readout,
        terrain,
        training_faults: Default::default(),
        choice: None,
        sample_rate: Some(crate::paper::SAMPLE_RATE),
        contact: Vec::new(),
    };
    Some((sensor, model))
}
