//! The lessons' figures on the page's default data show what their text says.

use crate::common;

use echoleg::app::session::Session;
use echoleg::esn::probe::mean_step_change;
use echoleg::sensor::Method;

/// The page's default session: the three simulated logs, flat trains, the slopes test,
/// the 8 Hip2 + Knee inputs, the paper's network as given (Table 1).
fn default_session() -> Session {
    session_with(Method::AsGiven)
}

/// The default session trained by `method`.
fn session_with(method: Method) -> Session {
    common::page_session(100, method)
}

/// `echo_distance` on the flat log over 100 s, the lesson's figure.
fn distance(s: &Session, spectral_radius: f64, leak_rate: f64) -> Vec<f64> {
    s.echo_distance("flat.csv", spectral_radius, leak_rate, 2000, 1)
        .unwrap()
}

fn max(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, &b| a.max(b))
}

fn min(v: &[f64]) -> f64 {
    v.iter().fold(f64::INFINITY, |a, &b| a.min(b))
}

#[test]
fn the_copies_meet_up_to_a_spectral_radius_of_about_1_8_and_part_from_2() {
    // What the echo state property lesson says: at leak 0.3 on the default data the two
    // copies meet (down to the f32 rounding floor) well past ρ = 1 and stay apart at 2;
    // without leak (leak 1) they already part at 1.5.
    let s = default_session();
    for rho in [0.5, 0.95, 1.5, 1.7] {
        let d = distance(&s, rho, 0.3);
        assert!(d[0] > 1.0, "ρ {rho}: the copies start apart ({})", d[0]);
        assert!(
            max(&d[1500..]) < 1e-5,
            "ρ {rho}: still {} apart",
            max(&d[1500..])
        );
    }
    assert!(max(&distance(&s, 1.8, 0.3)[1500..]) < 1e-4);
    for (rho, leak) in [(2.0, 0.3), (2.5, 0.3), (1.5, 1.0)] {
        let d = distance(&s, rho, leak);
        assert!(
            min(&d[1000..]) > 1.0,
            "ρ {rho}, leak {leak}: the copies came within {}",
            min(&d[1000..])
        );
    }
    // Below 1 they meet within the washout (100 samples, 5 s).
    assert!(distance(&s, 0.95, 0.3)[100] < 1e-3);
}

#[test]
fn memory_capacity_grows_with_the_leak_rate_and_stays_below_the_units() {
    let s = default_session();
    let mc = |leak: f64| s.memory_capacity(0.95, leak, 0, 100, 4000, 1).unwrap();
    let (slow, table1, fast) = (mc(0.1), mc(0.3), mc(1.0));
    for m in [&slow, &table1, &fast] {
        assert!(m.total > 0.0 && m.total <= 100.0, "{}", m.total);
    }
    assert!(
        slow.total < table1.total && table1.total < fast.total,
        "{} {} {}",
        slow.total,
        table1.total,
        fast.total
    );
    // What the lesson's "try this" says: at leak 1 MC(1 … 5) are about 1 and the sum
    // roughly doubles Table 1's; at 0.1 MC(1) is below ½; at ρ = 2.5 it collapses.
    assert!(
        fast.by_delay[..5].iter().all(|&m| m > 0.98),
        "{:?}",
        &fast.by_delay[..5]
    );
    assert!(
        fast.total > 1.6 * table1.total,
        "{} vs {}",
        fast.total,
        table1.total
    );
    assert!(slow.by_delay[0] < 0.5, "{}", slow.by_delay[0]);
    let wild = s.memory_capacity(2.5, 0.3, 0, 100, 4000, 1).unwrap();
    assert!(
        wild.total < 0.2 * table1.total,
        "{} vs {}",
        wild.total,
        table1.total
    );
}

#[test]
fn the_leak_rate_sets_how_fast_the_units_follow_the_torques() {
    // Lesson 1's slider: at the model's leak rate the traces are the model's states; at 1
    // the units follow each torque step at once, at 0.1 they move several times less.
    let s = default_session();
    let (from, count) = (100, 120);
    let own = s.states_at_leak("flat.csv", 0.3, from, count).unwrap();
    assert_eq!(own, s.states("flat.csv", from, count).unwrap());
    let at = |a| mean_step_change(&s.states_at_leak("flat.csv", a, from, count).unwrap(), 100);
    let (slow, table1, fast) = (at(0.1), at(0.3), at(1.0));
    println!("mean |Δx| a step: leak 0.1 {slow:.4}, 0.3 {table1:.4}, 1 {fast:.4}");
    assert!(slow < table1 && table1 < fast, "{slow} {table1} {fast}");
    assert!(
        fast > 3.0 * slow,
        "leak 1 moves {fast}, leak 0.1 {slow} a step"
    );
}

#[test]
fn an_impulse_fades_in_a_table_1_reservoir() {
    let s = default_session();
    let d = s
        .impulse_response("flat.csv", 0.95, 0.3, 2, 200, 600)
        .unwrap();
    assert_eq!(d.len(), 400);
    assert!(d[0] > 0.1, "{}", d[0]);
    assert!(d[200] < 1e-5 * d[0], "{} after 10 s", d[200]);
    // Past the echo state property the kick does not fade.
    let d = s
        .impulse_response("flat.csv", 2.5, 0.3, 0, 100, 300)
        .unwrap();
    assert!(d[199] > d[0], "{} then {}", d[0], d[199]);
}

#[test]
fn the_beta_path_equals_the_ridge_readout_it_re_solves() {
    let mut s = default_session();
    let (config, options) = s.config();
    let (mut config, options) = (config.clone(), options.clone());
    let beta = 1e-3;
    config.readout.rule = echoleg::esn::Rule::Ridge { beta };
    s.set_config(config, options).unwrap();
    let e = s.train(&mut |_| true).unwrap();
    let curve = s.beta_curve(&[beta, 1e-6, 1.0]).unwrap();
    assert!(
        (curve.test_nmse[0] - e.nmse).abs() <= 1e-9 * e.nmse,
        "{} vs {}",
        curve.test_nmse[0],
        e.nmse
    );
    let model: serde_json::Value = serde_json::from_str(&s.export_model().unwrap()).unwrap();
    let trained: Vec<f64> = model["readout"]["weights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let resolved = s.beta_weights(beta).unwrap();
    assert_eq!(trained.len(), resolved.len());
    for (a, b) in resolved.iter().zip(&trained) {
        assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} vs {b}");
    }
    // More β, more training error; β past the data's scale underfits the test rows too.
    assert!(curve.train_nmse[1] < curve.train_nmse[0] && curve.train_nmse[0] < curve.train_nmse[2]);
    assert!(curve.test_nmse[2] > curve.test_nmse[0]);
    // A fault toggled on changes the runs: the path follows them.
    let before = s.beta_curve(&[beta]).unwrap();
    s.set_faults(vec![echoleg::data::faults::FaultWindow {
        channels: vec![1, 2],
        start: 0,
        end: 2000,
        kind: echoleg::data::faults::FaultKind::Zero,
        seed: 0,
    }])
    .unwrap();
    assert!(s.beta_curve(&[beta]).unwrap().test_nmse[0] > before.test_nmse[0]);
}

#[test]
fn beta_trims_unneeded_weight_before_it_costs_error_on_the_page_model() {
    // What the readout lesson says of the page's default model (leak rate and direct
    // inputs chosen on validation): up to β = 10⁻² both errors stay put while the weights
    // shrink by a third; from 10⁻¹ both rise; at 10⁴ the NMSE is about 0.5.
    let mut s = session_with(Method::Validated);
    let betas: Vec<f64> = (-8..=4).map(|k| 10f64.powi(k)).collect();
    let c = s.beta_curve(&betas).unwrap();
    assert!(
        c.train_nmse.windows(2).all(|w| w[0] <= w[1] * (1.0 + 1e-9)),
        "{:?}",
        c.train_nmse
    );
    for i in 0..=6 {
        assert!(
            (c.test_nmse[i] / c.test_nmse[0] - 1.0).abs() < 0.01,
            "β {:e}: {:?}",
            c.beta[i],
            c.test_nmse
        );
    }
    assert!(c.test_nmse[7] > c.test_nmse[0] * 1.03 && c.train_nmse[7] > c.train_nmse[0] * 1.03);
    assert!((0.3..0.7).contains(&c.test_nmse[12]), "{}", c.test_nmse[12]);
    let norm = |b: f64, s: &mut Session| {
        s.beta_weights(b)
            .unwrap()
            .iter()
            .map(|w| w * w)
            .sum::<f64>()
            .sqrt()
    };
    let (small, trimmed) = (norm(1e-8, &mut s), norm(1e-2, &mut s));
    assert!(trimmed < 0.75 * small, "|W| {small} → {trimmed}");
    // The bars' one scale is the largest weight at the slider's least β, and no β of the
    // slider draws a bar past it.
    let largest = |b: f64, s: &mut Session| {
        s.beta_weights(b)
            .unwrap()
            .iter()
            .fold(0.0f64, |a, w| a.max(w.abs()))
    };
    let scale = s.beta_weight_scale().unwrap();
    assert_eq!(scale, largest(1e-8, &mut s));
    for b in [1e-6, 1e-2, 1.0, 1e4] {
        assert!(
            largest(b, &mut s) <= scale,
            "β {b:e}: a weight of {} past the scale {scale}",
            largest(b, &mut s)
        );
    }
}

#[test]
fn the_sweep_on_the_page_model_says_what_the_lesson_says() {
    // Lesson 5 on the page's default model (validated: leak and direct inputs chosen), the
    // default grid, scored as the page's sweep workers score it.
    use echoleg::sensor::tune::{Grid, Sweeper, Tuned};
    let s = session_with(Method::Validated);
    let data = s.tune_data(&Grid::default()).unwrap();
    let grid = data.grid.clone();
    let sweeper = Sweeper::new(data).unwrap();
    let scores: Vec<_> = (0..sweeper.trials().len())
        .map(|i| sweeper.score(i).unwrap())
        .collect();
    let cells = Tuned::cells(&grid, &scores);
    let (nr, nl) = (grid.spectral_radius.len(), grid.leak_rate.len());
    let at = |r: usize, l: usize| cells[r * nl + l];
    let (best, least) =
        cells.iter().enumerate().fold(
            (0, f64::INFINITY),
            |b, (i, &v)| if v < b.1 { (i, v) } else { b },
        );
    let leak = |x: f64| grid.leak_rate.iter().position(|&l| l == x).unwrap();
    let slow: Vec<f64> = (0..nr).map(|r| at(r, leak(0.1))).collect();
    assert!(
        slow.iter()
            .all(|&v| v > 1.3 * least && (0.045..0.065).contains(&v)),
        "leak 0.1: {slow:?}, best {least}"
    );
    let seven: Vec<f64> = (0..nr).map(|r| at(r, leak(0.7))).collect();
    let (lo, hi) = (min(&seven), max(&seven));
    assert!(hi / lo < 1.2, "leak 0.7: {seven:?}");
    let (br, bl) = (grid.spectral_radius[best / nl], grid.leak_rate[best % nl]);
    assert!(bl >= 0.5 && br <= 1.0, "best cell ρ {br}, leak {bl}");
    for r in [0.75, 1.0] {
        let v = at(
            grid.spectral_radius.iter().position(|&x| x == r).unwrap(),
            leak(0.3),
        );
        assert!((0.038..0.047).contains(&v), "ρ {r}, leak 0.3: {v}");
    }
    // The FIR baseline on the same validation rows: about 0.050, above Table 1's point
    // and far above the best cell (the caption compares them after a run).
    let fir = sweeper.fir_nmse().unwrap();
    assert!((0.045..0.055).contains(&fir), "FIR {fir}");
    assert_eq!(fir, s.tune_fir_nmse().unwrap());
    let table1 = at(
        grid.spectral_radius.iter().position(|&x| x == 1.0).unwrap(),
        leak(0.3),
    );
    assert!(
        table1 < fir && cells[best] < 0.8 * fir,
        "{table1} {} {fir}",
        cells[best]
    );
}

#[test]
fn the_fault_trained_network_keeps_every_leg_the_plain_one_loses() {
    // Lesson 6 on the page's default model: each leg's Hip2 + Knee read zero over 40-60 s
    // of uphill.csv; the network trained with the paper's faults is the better one on every
    // leg, by a wide margin.
    let mut s = session_with(Method::Validated);
    let inputs = s.input_names().unwrap();
    let targets = s.target_names().unwrap();
    for (t, leg) in ["FL", "FR", "HL", "HR"].iter().enumerate() {
        assert!(targets[t].starts_with(leg));
        let channels: Vec<usize> = inputs
            .iter()
            .enumerate()
            .filter(|(_, n)| n.starts_with(leg))
            .map(|(i, _)| i)
            .collect();
        let p = s.fault_pair("uphill.csv", &channels, t, 800, 1200).unwrap();
        println!(
            "{leg}: plain {:.3}, fault-trained {:.3}, FIR fault-trained {:.3}, FIR plain {:.3}",
            p.plain_nmse, p.trained_nmse, p.fir_nmse, p.plain_fir_nmse
        );
        assert!(
            p.trained_nmse < 0.5 * p.plain_nmse,
            "{leg}: {} vs {}",
            p.trained_nmse,
            p.plain_nmse
        );
        assert_eq!(p.truth.len(), p.plain.len());
        // The FIR beside them: its own estimate over the same rows, finite and scored.
        assert_eq!(p.truth.len(), p.fir.len());
        assert!(p.fir_nmse.is_finite() && p.plain_fir_nmse.is_finite());
        // Fault training helps the FIR too (the same schedule, so the comparison is fair).
        assert!(
            p.fir_nmse < p.plain_fir_nmse,
            "{leg}: FIR {} vs {}",
            p.fir_nmse,
            p.plain_fir_nmse
        );
        // And the reservoir beats the FIR under the same fault: memory in the states helps.
        assert!(
            p.trained_nmse < p.fir_nmse,
            "{leg}: ESN {} vs FIR {}",
            p.trained_nmse,
            p.fir_nmse
        );
    }
}

#[test]
fn lesson_numbers_match_the_pinned_fixture() {
    // tests/web.rs checks the browser's numbers against the same fixture. Regenerate after a
    // deliberate change of the algorithm with ECHOLEG_BLESS=1.
    let v = common::lesson_numbers(&mut common::trained());
    common::assert_pinned("lessons.json", &v);
}
