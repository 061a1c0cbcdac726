//! docs/RESULTS.md and its SVG figures from a [`Report`]: pure text building, beside the
//! paper's values (FACTS.md).

use crate::paper;
use std::fmt::Write;

use super::reproduce::{
    BaselineFaults, FaultKindReport, FaultRobustnessEntry, Report, TerrainVariantEntry,
};
use crate::data::faults::FaultKind;
use crate::data::terrain::Terrain;

/// Training times measured by the CLI (the core has no clock).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timings {
    /// RLS readout training on the flat training rows (ms).
    pub rls_ms: f64,
    /// Ridge readout training on the same rows (ms).
    pub ridge_ms: f64,
    /// The whole reproduce run (s).
    pub total_s: f64,
}

/// A round tick step (1, 2 or 5 × 10ᵏ) of at least `raw`, and the decimals it needs.
fn nice_step(raw: f64) -> (f64, usize) {
    let raw = if raw.is_finite() && raw > 0.0 {
        raw
    } else {
        1.0
    };
    let k = raw.log10().floor();
    let base = 10f64.powf(k);
    let m = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|m| m * base >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0);
    (m * base, (-(m * base).log10().floor()).max(0.0) as usize)
}

/// An SVG line chart: `series` of (label, colour, values) over sample index, with an
/// optional shaded span of indices.
pub fn line_svg(
    title: &str,
    y_label: &str,
    series: &[(&str, &str, &[f64])],
    shade: Option<[usize; 2]>,
    dt: f64,
) -> String {
    let (w, h, left, top, pw, ph) = (760.0, 300.0, 60.0, 30.0, 680.0, 220.0);
    let n = series.iter().map(|s| s.2.len()).max().unwrap_or(0).max(2);
    let finite = series
        .iter()
        .flat_map(|s| s.2.iter().copied())
        .filter(|v| v.is_finite());
    let (mut lo, mut hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() || hi <= lo {
        lo = 0.0;
        hi = 1.0;
    }
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let x = |i: f64| left + i / (n - 1) as f64 * pw;
    let y = |v: f64| top + ph - (v - lo) / (hi - lo) * ph;
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12"><rect width="{w}" height="{h}" fill="white"/>"#
    );
    let _ = write!(
        s,
        r#"<text x="{left}" y="18" font-size="13" font-weight="bold">{title}</text>"#
    );
    if let Some([a, b]) = shade {
        let _ = write!(
            s,
            r#"<rect x="{:.1}" y="{top}" width="{:.1}" height="{ph}" fill="rgba(213,94,0,0.18)"/>"#,
            x(a as f64),
            x(b as f64) - x(a as f64)
        );
    }
    let _ = write!(
        s,
        r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#999"/>"##
    );
    let (step, decimals) = nice_step((hi - lo) / 5.0);
    // Integer multiples of the step, so that the labels do not drift (or print −0).
    let mut k = (lo / step).ceil() as i64;
    while k as f64 * step <= hi {
        let v = k as f64 * step;
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="end">{v:.decimals$}</text><line x1="{left}" x2="{:.1}" y1="{:.1}" y2="{:.1}" stroke="#eee"/>"##,
            left - 4.0,
            y(v) + 4.0,
            left + pw,
            y(v),
            y(v)
        );
        k += 1;
    }
    for k in 0..=4 {
        let i = (n - 1) as f64 * k as f64 / 4.0;
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{:.1} s</text>"#,
            x(i),
            top + ph + 16.0,
            i * dt
        );
    }
    let _ = write!(
        s,
        r#"<text x="14" y="{:.1}" transform="rotate(-90 14 {:.1})" text-anchor="middle">{y_label}</text>"#,
        top + ph / 2.0,
        top + ph / 2.0
    );
    for (k, (label, color, v)) in series.iter().enumerate() {
        let pts: Vec<String> = v
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite())
            .map(|(i, &v)| format!("{:.1},{:.1}", x(i as f64), y(v)))
            .collect();
        let _ = write!(
            s,
            r#"<polyline fill="none" stroke="{color}" stroke-width="1.5" points="{}"/>"#,
            pts.join(" ")
        );
        let lx = left + k as f64 * 200.0;
        let _ = write!(
            s,
            r#"<rect x="{lx}" y="{:.1}" width="12" height="12" fill="{color}"/><text x="{:.1}" y="{:.1}">{label}</text>"#,
            top + ph + 28.0,
            lx + 16.0,
            top + ph + 39.0
        );
    }
    s.push_str("</svg>\n");
    s
}

/// One bar: label, colour, value.
pub type Bar<'a> = (&'a str, &'a str, f64);

/// A grouped bar chart: `groups` of (label, bars).
pub fn bars_svg(title: &str, y_label: &str, groups: &[(&str, Vec<Bar<'_>>)]) -> String {
    let (w, h, left, top, pw, ph) = (560.0, 300.0, 60.0, 30.0, 480.0, 210.0);
    let hi = groups
        .iter()
        .flat_map(|g| g.1.iter().map(|b| b.2))
        .fold(0.0f64, f64::max)
        .max(1e-9)
        * 1.1;
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12"><rect width="{w}" height="{h}" fill="white"/>"#
    );
    let _ = write!(
        s,
        r#"<text x="{left}" y="18" font-size="13" font-weight="bold">{title}</text>"#
    );
    let _ = write!(
        s,
        r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#999"/>"##
    );
    for k in 0..=4 {
        let v = hi * k as f64 / 4.0;
        let yy = top + ph - v / hi * ph;
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="end">{v:.3}</text><line x1="{left}" x2="{:.1}" y1="{yy:.1}" y2="{yy:.1}" stroke="#eee"/>"##,
            left - 4.0,
            yy + 4.0,
            left + pw
        );
    }
    let _ = write!(
        s,
        r#"<text x="14" y="{:.1}" transform="rotate(-90 14 {:.1})" text-anchor="middle">{y_label}</text>"#,
        top + ph / 2.0,
        top + ph / 2.0
    );
    let gw = pw / groups.len().max(1) as f64;
    for (gi, (label, bars)) in groups.iter().enumerate() {
        let bw = gw * 0.7 / bars.len().max(1) as f64;
        for (bi, (_, color, v)) in bars.iter().enumerate() {
            let bx = left + gi as f64 * gw + gw * 0.15 + bi as f64 * bw;
            let bh = v / hi * ph;
            let _ = write!(
                s,
                r#"<rect x="{bx:.1}" y="{:.1}" width="{:.1}" height="{bh:.1}" fill="{color}"/>"#,
                top + ph - bh,
                bw * 0.9
            );
        }
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{label}</text>"#,
            left + gi as f64 * gw + gw / 2.0,
            top + ph + 16.0
        );
    }
    if let Some((_, bars)) = groups.first() {
        for (bi, (bl, color, _)) in bars.iter().enumerate() {
            let lx = left + bi as f64 * 200.0;
            let _ = write!(
                s,
                r#"<rect x="{lx}" y="{:.1}" width="12" height="12" fill="{color}"/><text x="{:.1}" y="{:.1}">{bl}</text>"#,
                top + ph + 28.0,
                lx + 16.0,
                top + ph + 39.0
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

/// The three figures: (file name, SVG text).
pub fn figures(r: &Report) -> Vec<(String, String)> {
    let f = &r.figures;
    let shade = [f.fault_window[0] - f.rows[0], f.fault_window[1] - f.rows[0]];
    let fig45 = line_svg(
        "Front right GRF, FR Hip2 + Knee off (shaded): ESN trained without and with faults",
        "FR GRF (N)",
        &[
            ("actual", "#000000", &f.fr_actual),
            ("trained without faults", "#E69F00", &f.fr_untrained),
            ("trained with faults", "#0072B2", &f.fr_trained),
        ],
        Some(shade),
        0.05,
    );
    let fig11_title = format!(
        "Terrain readout, {}-order {} Hz Butterworth (causal): test rows of downhill, flat, uphill",
        ordinal(paper::TERRAIN_FILTER_ORDER),
        paper::TERRAIN_FILTER_HZ
    );
    let fig11 = line_svg(
        &fig11_title,
        "terrain output",
        &[
            ("target", "#000000", &f.terrain_target),
            ("filtered output", "#E69F00", &f.terrain_filtered),
        ],
        None,
        0.05,
    );
    let k = &r.fault_kinds;
    let fig7 = bars_svg(
        "NMSE under a front right fault (fault windows)",
        "NMSE",
        &["hip2", "knee", "both"]
            .iter()
            .enumerate()
            .map(|(i, name)| {
                (
                    *name,
                    vec![
                        ("trained without faults", "#E69F00", k[i].nmse_mean),
                        ("trained with faults", "#0072B2", k[i + 3].nmse_mean),
                    ],
                )
            })
            .collect::<Vec<_>>(),
    );
    vec![
        ("results-fig4-5.svg".into(), fig45),
        ("results-fig7.svg".into(), fig7),
        ("results-fig11.svg".into(), fig11),
    ]
}

/// Why the default fault kind is what it is: physics, not the scores above.
const DEFAULT_KIND_ARGUMENT: &str = "### Choosing the default fault kind

The paper's faults are the \"unavailability of the sensory signals\" of a leg's Hip2 and Knee: the sensors read nothing. On the robot the torques are estimated from the motor currents, so what a broken channel reads is what the current path reports when it is cut: a disconnected shunt or Hall sensor, a broken phase wire or a dead driver gives 0 A, hence 0 N·m. That is `zero`, echoleg's default for the CLI, the page and the live robot.

The other kinds are kept because real robots show them too, each less often for this failure: `minimum` needs a sensor pinned at the bottom of the range this gait produced, which is not where a bipolar torque signal rests when it reads nothing (it was echoleg's only kind before version 2, hence its place here); `frozen` is a stalled bus or driver that keeps sending its last value; `noisy` is a loose connector; `missing` is not a reading but a decision of the estimator (replace the channel by its training mean), which needs a fault detector to know the sensor is broken. The scores are reported beside the physics and did not choose it.
";

/// The paper's Table 2 MSEs (train × test faults: no/no, no/yes, yes/no, yes/yes).
const PAPER_TABLE2_MSE: [f64; 4] = [0.0036, 0.0175, 0.0056, 0.0074];
/// The paper's terrain accuracies: no faults, test faults, trained with faults.
const PAPER_TERRAIN: [f64; 3] = [1.0, 0.766, 0.976];

/// How far one kind's fault results are from the paper's: the mean |log10| ratio of its
/// four Table 2 MSEs to the paper's (0.3 is a factor of 2 on average).
pub fn paper_distance(k: &FaultKindReport) -> f64 {
    let logs: Vec<f64> = k
        .table2
        .iter()
        .zip(PAPER_TABLE2_MSE)
        .map(|(e, p)| (e.mse_mean / p).log10().abs())
        .collect();
    logs.iter().sum::<f64>() / logs.len().max(1) as f64
}

/// FR's MSE over the mean of the other legs' under the FR fault: how concentrated the
/// damage is on the faulty leg (Fig. 6).
pub fn fr_share(k: &FaultKindReport, trained: bool) -> f64 {
    share_of_fr(k.fig6.iter().map(|e| {
        let mse = if trained {
            e.mse_trained_with
        } else {
            e.mse_trained_without
        };
        (e.leg.as_str(), mse)
    }))
}

/// FR's MSE over the mean of the other legs' MSE, from (leg, MSE) pairs; NaN without both.
fn share_of_fr<'a>(legs: impl Iterator<Item = (&'a str, f64)>) -> f64 {
    let (fr, others): (Vec<_>, Vec<_>) = legs.partition(|(leg, _)| *leg == "FR");
    match (fr.first(), others.is_empty()) {
        (Some((_, f)), false) => {
            f / (others.iter().map(|o| o.1).sum::<f64>() / others.len() as f64)
        }
        _ => f64::NAN,
    }
}

/// One sentence: the cases where the ESN's `measure` is below the FIR's, and the rest.
fn versus_fir(s: &mut String, measure: &str, wins: &[String], losses: &[String]) {
    let list = |v: &[String]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join("; ")
        }
    };
    let _ = writeln!(
        s,
        "\nThe ESN's {measure} (ESN vs FIR) is below the FIR's when {}; not when {}.",
        list(wins),
        list(losses)
    );
}

/// The baselines' names with their windows, in the order the report lists them.
fn baseline_models(b: &BaselineFaults) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    for e in &b.table2 {
        if !out.iter().any(|(n, _)| *n == e.name) {
            out.push((e.name.clone(), e.lags));
        }
    }
    out
}

/// One baseline's Fig. 7 NMSE, fitted without → with faults, for FR fault `fault`.
fn baseline_fig7(b: &BaselineFaults, name: &str, fault: &str) -> String {
    let of = |with: bool| {
        b.fig7
            .iter()
            .find(|e| e.name == name && e.fault == fault && e.train_faults == with)
            .map_or(f64::NAN, |e| e.nmse)
    };
    format!("{:.4} → {:.4}", of(false), of(true))
}

/// Table 2, Fig. 6, Fig. 7 and terrain for every fault kind, with the paper beside.
fn fault_kinds_section(s: &mut String, r: &Report) {
    let _ = writeln!(s, "## Fault kinds: what a broken sensor reads\n");
    let _ = writeln!(
        s,
        "Each kind is used in training (the paper's schedule) and in the test windows alike. MSE over the FR fault windows; \"FR share\" is the FR leg's MSE over the other legs' mean under the FR fault (Fig. 6: the paper finds the damage \"concentrated on the corresponding leg\"); \"distance\" is the mean |log10| ratio of the four Table 2 MSEs to the paper's (0.30 = a factor of 2).\n"
    );
    let _ = writeln!(
        s,
        "| kind | the sensor … | Table 2 MSE: no/no, no/yes, yes/no, yes/yes | R no/yes → yes/yes | FR share, trained without → with | terrain: none, test faults, trained with | distance |\n|---|---|---|---|---|---|---|"
    );
    for k in &r.by_fault_kind {
        let t = &k.table2;
        let _ = writeln!(
            s,
            "| `{}` | {} | {:.4}, {:.4}, {:.4}, {:.4} | {:.3} → {:.3} | {:.1}× → {:.1}× | {}, {}, {} | {:.2} |",
            k.kind.name(),
            k.meaning,
            t[0].mse_mean,
            t[1].mse_mean,
            t[2].mse_mean,
            t[3].mse_mean,
            t[1].pearson_r,
            t[3].pearson_r,
            fr_share(k, false),
            fr_share(k, true),
            pct(k.terrain[0].accuracy),
            pct(k.terrain[1].accuracy),
            pct(k.terrain[2].accuracy),
            paper_distance(k)
        );
    }
    let _ = writeln!(
        s,
        "| the paper | (\"unavailability of the sensory signals\") | {}, {}, {}, {} | 0.67 → 0.93 | concentrated → shared | {}, {}, {} | 0 |\n",
        PAPER_TABLE2_MSE[0],
        PAPER_TABLE2_MSE[1],
        PAPER_TABLE2_MSE[2],
        PAPER_TABLE2_MSE[3],
        pct(PAPER_TERRAIN[0]),
        pct(PAPER_TERRAIN[1]),
        pct(PAPER_TERRAIN[2])
    );
    if let Some(best) = r
        .by_fault_kind
        .iter()
        .min_by(|a, b| paper_distance(a).total_cmp(&paper_distance(b)))
    {
        let _ = writeln!(
            s,
            "Closest to the paper's Table 2: `{}` (distance {:.2}).\n",
            best.kind.name(),
            paper_distance(best)
        );
    }
    let _ = writeln!(
        s,
        "The baselines under each kind, fitted on the same rows with and without the same training faults (they do not depend on the reservoir's seed):\n\n| kind | model | Table 2 MSE: no/no, no/yes, yes/no, yes/yes | FR share, trained without → with | Fig. 7 NMSE, both joints, without → with |\n|---|---|---|---|---|"
    );
    for k in &r.by_fault_kind {
        let Some(b) = &k.baselines else { continue };
        for (name, lags) in baseline_models(b) {
            let mse = |train: bool, test: bool| {
                b.table2
                    .iter()
                    .find(|e| e.name == name && e.train_faults == train && e.test_faults == test)
                    .map_or(f64::NAN, |e| e.mse)
            };
            let share = |with: bool| {
                share_of_fr(b.fig6.iter().filter(|e| e.name == name).map(|e| {
                    (
                        e.leg.as_str(),
                        if with {
                            e.mse_trained_with
                        } else {
                            e.mse_trained_without
                        },
                    )
                }))
            };
            let _ = writeln!(
                s,
                "| `{}` | `{name}`{} | {:.4}, {:.4}, {:.4}, {:.4} | {:.1}× → {:.1}× | {} |",
                k.kind.name(),
                samples_of(lags),
                mse(false, false),
                mse(false, true),
                mse(true, false),
                mse(true, true),
                share(false),
                share(true),
                baseline_fig7(b, &name, "both")
            );
        }
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "### Fig. 6: per-leg MSE under the FR fault (fault windows, normalised units)\n"
    );
    let legs: Vec<&str> = r
        .by_fault_kind
        .first()
        .map(|k| k.fig6.iter().map(|e| e.leg.as_str()).collect())
        .unwrap_or_default();
    let _ = writeln!(
        s,
        "| kind | {} |\n|---|{}",
        legs.iter()
            .map(|l| format!("{l} without → with"))
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(legs.len())
    );
    for k in &r.by_fault_kind {
        let _ = writeln!(
            s,
            "| `{}` | {} |",
            k.kind.name(),
            k.fig6
                .iter()
                .map(|e| format!("{:.4} → {:.4}", e.mse_trained_without, e.mse_trained_with))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        let Some(b) = &k.baselines else { continue };
        for (name, lags) in baseline_models(b) {
            let _ = writeln!(
                s,
                "| `{}` · `{name}`{} | {} |",
                k.kind.name(),
                samples_of(lags),
                b.fig6
                    .iter()
                    .filter(|e| e.name == name)
                    .map(|e| format!("{:.4} → {:.4}", e.mse_trained_without, e.mse_trained_with))
                    .collect::<Vec<_>>()
                    .join(" | ")
            );
        }
    }
    let _ = writeln!(
        s,
        "\n### Fig. 7 by kind (NMSE over the fault windows, trained without → with faults)\n"
    );
    let _ = writeln!(s, "| kind | hip2 | knee | both |\n|---|---|---|---|");
    for k in &r.by_fault_kind {
        let cell = |i: usize| {
            format!(
                "{:.4} → {:.4}",
                k.fig7[i].nmse_mean,
                k.fig7[i + 3].nmse_mean
            )
        };
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} |",
            k.kind.name(),
            cell(0),
            cell(1),
            cell(2)
        );
        let Some(b) = &k.baselines else { continue };
        for (name, lags) in baseline_models(b) {
            let _ = writeln!(
                s,
                "| `{}` · `{name}`{} | {} | {} | {} |",
                k.kind.name(),
                samples_of(lags),
                baseline_fig7(b, &name, "hip2"),
                baseline_fig7(b, &name, "knee"),
                baseline_fig7(b, &name, "both")
            );
        }
    }
    let _ = writeln!(s);
}

/// docs/RESULTS.md: every table beside the paper's values, the figures, the discussion.
pub fn markdown(r: &Report, t: &Timings, command: &str) -> String {
    let mut s = String::new();
    let seeds = r.seeds.len();
    let _ = writeln!(
        s,
        "# Results: the paper's experiments on echoleg's simulated robot\n"
    );
    let _ = writeln!(
        s,
        "Generated by `{command}` ({seeds} reservoir seeds: {}–{}; whole run {:.1} s on the 2-core machine). Data: the default simulated dataset (`www/data/`, {} flat, {} uphill, {} downhill samples). Each number is the mean ± sd over seeds; MSE and NMSE are in the paper's [0, 1]-normalised units, averaged over the four legs. How data are split and where faults go is in `src/reproduction/reproduce.rs` (module doc).\n",
        r.seeds.first().copied().unwrap_or(0),
        r.seeds.last().copied().unwrap_or(0),
        t.total_s,
        r.samples.flat,
        r.samples.uphill,
        r.samples.downhill
    );

    let kind = r.default_fault_kind;
    let _ = writeln!(
        s,
        "## Table 2: fault training (front right leg's Hip2 + Knee fail for 200 samples)\n"
    );
    let _ = writeln!(
        s,
        "Faults of the default kind, `{}`: the sensor {} (every kind is in [Fault kinds](#fault-kinds-what-a-broken-sensor-reads)). Scored over the fault windows (200 samples in each of the three test sets), healthy and faulty alike.\n",
        kind.name(),
        kind.meaning()
    );
    let _ = writeln!(
        s,
        "| train with faults | test with faults | MSE (echoleg) | R (echoleg) | MSE (paper) | R (paper) |\n|---|---|---|---|---|---|"
    );
    let paper = [
        ("0.0036 ± 0.0015", "0.98"),
        ("0.0175 ± 0.0229", "0.67"),
        ("0.0056 ± 0.0004", "0.96"),
        ("0.0074 ± 0.0031", "0.93"),
    ];
    for (e, p) in r.table2.iter().zip(paper) {
        let yn = |b: bool| if b { "yes" } else { "no" };
        let _ = writeln!(
            s,
            "| {} | {} | {:.4} ± {:.4} | {:.3} ± {:.3} | {} | {} |",
            yn(e.train_faults),
            yn(e.test_faults),
            e.mse_mean,
            e.mse_std,
            e.pearson_r,
            e.pearson_r_std,
            p.0,
            p.1
        );
    }
    if !r.baselines_table2.is_empty() {
        let _ = writeln!(
            s,
            "\nThe baselines on the same rows, trained with the same faults (they do not depend on the seed):\n\n| model | train with faults | test with faults | MSE | R |\n|---|---|---|---|---|"
        );
        let mut undefined = false;
        for b in &r.baselines_table2 {
            let yn = |v: bool| if v { "yes" } else { "no" };
            let pearson = if b.pearson_r.is_finite() {
                format!("{:.3}", b.pearson_r)
            } else {
                undefined = true;
                "—".to_string()
            };
            let _ = writeln!(
                s,
                "| `{}`{} | {} | {} | {:.4} | {pearson} |",
                b.name,
                samples_of(b.lags),
                yn(b.train_faults),
                yn(b.test_faults),
                b.mse,
            );
        }
        if undefined {
            let _ = writeln!(
                s,
                "\n—: R is undefined, an estimate being constant over the fault windows (the physics baselines read a leg's own torques only, so the gated one holds FR at 0 there)."
            );
        }
        // Case by case, where the ESN's mean MSE is below the FIR's.
        let yn = |v: bool| if v { "with" } else { "without" };
        let (mut wins, mut losses) = (Vec::new(), Vec::new());
        for e in &r.table2 {
            let fir = r.baselines_table2.iter().find(|b| {
                b.name == "fir"
                    && b.train_faults == e.train_faults
                    && b.test_faults == e.test_faults
            });
            if let Some(f) = fir {
                let case = format!(
                    "trained {} faults, tested {} ({:.4} vs {:.4})",
                    yn(e.train_faults),
                    yn(e.test_faults),
                    e.mse_mean,
                    f.mse
                );
                if e.mse_mean < f.mse {
                    wins.push(case)
                } else {
                    losses.push(case)
                }
            }
        }
        versus_fir(&mut s, "MSE", &wins, &losses);
    }
    let _ = writeln!(s, "\n![FR GRF under the fault](results-fig4-5.svg)\n");

    let _ = writeln!(
        s,
        "## Terrain classification (100-sample windows, nearest target of the window's mean filtered output)\n"
    );
    let _ = writeln!(
        s,
        "| case | accuracy (echoleg) | windows per seed | accuracy (paper) |\n|---|---|---|---|"
    );
    let paper_t = PAPER_TERRAIN.map(pct);
    let names = [
        "no faults",
        "FR Hip2 + Knee off over the 2 000 uphill/downhill test samples, trained without faults",
        "the same, trained with faults",
    ];
    for ((e, p), n) in r.terrain.iter().zip(&paper_t).zip(names) {
        let _ = writeln!(
            s,
            "| {n} | {} ± {} | {} | {p} |",
            pct(e.accuracy),
            pct(e.accuracy_std),
            e.windows
        );
    }
    let _ = writeln!(
        s,
        "\nConfusion matrices summed over seeds (rows: true downhill / flat / uphill; columns: decided):\n"
    );
    for e in &r.terrain {
        let _ = writeln!(s, "- `{}`: {:?}", e.case, e.confusion);
    }
    if !r.baselines_terrain.is_empty() {
        let _ = writeln!(
            s,
            "\nThe baselines that can classify, each fitted as the terrain readout is (same rows, targets, filter and windows; the training faults for the last case), beside the ESN:\n\n| model | no faults | test faults | trained with faults |\n|---|---|---|---|"
        );
        let esn: Vec<String> = r.terrain.iter().map(|e| pct(e.accuracy)).collect();
        let _ = writeln!(s, "| ESN (Table 1) | {} |", esn.join(" | "));
        let mut names: Vec<(&str, usize)> = Vec::new();
        for b in &r.baselines_terrain {
            if !names.iter().any(|(n, _)| *n == b.name) {
                names.push((&b.name, b.lags));
            }
        }
        for (name, lags) in names {
            let cell = |case: &str| {
                r.baselines_terrain
                    .iter()
                    .find(|b| b.name == name && b.case == case)
                    .map_or("—".to_string(), |b| pct(b.accuracy))
            };
            let _ = writeln!(
                s,
                "| `{name}`{} | {} | {} | {} |",
                samples_of(lags),
                cell("no_faults"),
                cell("test_faults"),
                cell("trained_with_faults")
            );
        }
        let _ = writeln!(s, "\nTheir confusion matrices:\n");
        for b in &r.baselines_terrain {
            let _ = writeln!(s, "- `{}`, `{}`: {:?}", b.name, b.case, b.confusion);
        }
    }
    let _ = writeln!(s, "\n![Terrain output](results-fig11.svg)\n");
    let _ = writeln!(
        s,
        "### The terrain readout under faults: variants tried\n\nEach variant retrains only the terrain readout, on the same fault-trained reservoir states (default kind, the paper's schedule) of every seed, and is tested as above under the FR fault over the slopes' test rows; `missing` and `missing_mask` read instead the states of the network trained and tested with the `missing` kind. The first row is the paper's method and equals the last row of the table above.\n"
    );
    let _ = writeln!(
        s,
        "| variant | what changes | accuracy under the FR fault | confusion (summed over seeds) |\n|---|---|---|---|"
    );
    for v in &r.terrain_variants {
        let _ = writeln!(
            s,
            "| `{}` | {} | {} ± {} | {:?} |",
            v.name,
            v.description,
            pct(v.accuracy),
            pct(v.accuracy_std),
            v.confusion
        );
    }
    if let (Some(best), Some(paper)) = (
        r.terrain_variants
            .iter()
            .max_by(|a, b| a.accuracy.total_cmp(&b.accuracy)),
        r.terrain_variants.first(),
    ) {
        let verdict = if best.accuracy >= 0.95 {
            format!(
                "`{}` reaches {}, at the paper's level",
                best.name,
                pct(best.accuracy)
            )
        } else {
            let gain = best.accuracy - paper.accuracy;
            format!(
                "No variant reaches the paper's 97.6 % (the best, `{}`, {}, is {} the paper's method{}), so the paper's method is kept",
                best.name,
                pct(best.accuracy),
                if gain <= paper.accuracy_std {
                    "within one sd over seeds of"
                } else {
                    "more than one sd over seeds above"
                },
                if gain <= paper.accuracy_std {
                    ""
                } else {
                    ", but still short of the paper"
                }
            )
        };
        // The most frequent wrong decision of the paper's method.
        let labels = Terrain::LABELS;
        let worst = (0..3)
            .flat_map(|t| (0..3).map(move |d| (t, d)))
            .filter(|(t, d)| t != d)
            .max_by_key(|&(t, d)| paper.confusion[t][d]);
        let lost = worst.map_or(String::new(), |(t, d)| {
            format!(
                " The windows lost are mostly {} ones decided as {} ({} of them).",
                labels[t], labels[d], paper.confusion[t][d]
            )
        });
        let _ = writeln!(
            s,
            "\n{verdict}.{lost} Under the FR fault the slope is read from the other legs alone, and the FR-fault rows are 1 in 20 of the rows the readout learns (one leg in four fault slots, each 100 of 500 samples).\n"
        );
        // Whether telling the readout which sensors are out serves (issue 20: decide the
        // `missing` kind's mask by measurement).
        let by = |n: &str| r.terrain_variants.iter().find(|v| v.name == n);
        if let (Some(mask), Some(missing), Some(both)) =
            (by("mask"), by("missing"), by("missing_mask"))
        {
            let moved = |a: &TerrainVariantEntry, b: &TerrainVariantEntry| {
                let d = a.accuracy - b.accuracy;
                let within = d.abs() <= a.accuracy_std.max(b.accuracy_std);
                format!(
                    "{}{} ({} vs {}{})",
                    if d >= 0.0 { "+" } else { "−" },
                    pct(d.abs()),
                    pct(a.accuracy),
                    pct(b.accuracy),
                    if within {
                        ", within one sd over seeds"
                    } else {
                        ""
                    }
                )
            };
            let _ = writeln!(
                s,
                "A mask of which sensors are out, beside the states, changes the accuracy by {} against the paper's readout, and by {} against `missing` without it. A weight on the mask can only shift the output while a sensor is out, so what the fault costs the terrain readout is not a shift such a weight could undo; the mask is not kept, for the `missing` kind either.\n",
                moved(mask, r.terrain_variants.first().unwrap_or(mask)),
                moved(both, missing)
            );
        }
    }
    let _ = writeln!(s, "## Fig. 3: which joints to feed (NMSE, no faults)\n");
    let _ = writeln!(
        s,
        "| inputs | flat (held-out 20 %) | uphill | downhill |\n|---|---|---|---|"
    );
    for e in &r.inputs {
        let label = if e.joints == super::reproduce::ANGLES {
            "8 joints + their angles".to_string()
        } else {
            format!("{} joints", e.joints)
        };
        let _ = writeln!(
            s,
            "| {label} | {:.4} ± {:.4} | {:.4} ± {:.4} | {:.4} ± {:.4} |",
            e.nmse.flat,
            e.nmse_std.flat,
            e.nmse.uphill,
            e.nmse_std.uphill,
            e.nmse.downhill,
            e.nmse_std.downhill
        );
    }
    for b in &r.baselines_by_terrain {
        let _ = writeln!(
            s,
            "| baseline `{}`{}, 8 joints | {:.4} | {:.4} | {:.4} |",
            b.name,
            samples_of(b.lags),
            b.nmse.flat,
            b.nmse.uphill,
            b.nmse.downhill
        );
    }
    let _ = writeln!(
        s,
        "\nThe paper: 8 joints (Hip2 + Knee) best, 12 close, 4 (one joint a leg) much worse. The baselines read the same 8 normalised torques without a reservoir and do not depend on its seed (section [Baselines](#baselines-no-faults-all-three-test-sets)).\n"
    );
    if let Some(line) = esn_against_fir(r) {
        let _ = writeln!(s, "{line}\n");
    }
    angles_paragraph(&mut s, r);
    esn_variants_section(&mut s, r);
    validated_section(&mut s, r);
    fault_robustness_section(&mut s, r);
    readout_bank_section(&mut s, r);

    let _ = writeln!(
        s,
        "## Fig. 7: kind of fault (NMSE over the fault windows)\n"
    );
    let _ = writeln!(
        s,
        "| FR fault | trained without faults | trained with faults |\n|---|---|---|"
    );
    for i in 0..3 {
        let (a, b) = (&r.fault_kinds[i], &r.fault_kinds[i + 3]);
        let _ = writeln!(
            s,
            "| {} | {:.4} ± {:.4} | {:.4} ± {:.4} |",
            a.fault, a.nmse_mean, a.nmse_std, b.nmse_mean, b.nmse_std
        );
    }
    let default_baselines = r
        .by_fault_kind
        .iter()
        .find(|k| k.kind == r.default_fault_kind)
        .and_then(|k| k.baselines.as_ref());
    if let Some(b) = default_baselines {
        let _ = writeln!(
            s,
            "\nThe baselines on the same fault windows, fitted without → with the same training faults:\n\n| model | hip2 | knee | both |\n|---|---|---|---|"
        );
        for (name, lags) in baseline_models(b) {
            let _ = writeln!(
                s,
                "| `{name}`{} | {} | {} | {} |",
                samples_of(lags),
                baseline_fig7(b, &name, "hip2"),
                baseline_fig7(b, &name, "knee"),
                baseline_fig7(b, &name, "both")
            );
        }
        // Cell by cell, where the ESN's mean NMSE is below the FIR's.
        let (mut wins, mut losses) = (Vec::new(), Vec::new());
        for e in &r.fault_kinds {
            let fir = b.fig7.iter().find(|f| {
                f.name == "fir" && f.fault == e.fault && f.train_faults == e.train_faults
            });
            if let Some(f) = fir {
                let case = format!(
                    "{} failing, trained {} faults ({:.4} vs {:.4})",
                    e.fault,
                    if e.train_faults { "with" } else { "without" },
                    e.nmse_mean,
                    f.nmse
                );
                if e.nmse_mean < f.nmse {
                    wins.push(case);
                } else {
                    losses.push(case);
                }
            }
        }
        versus_fir(&mut s, "NMSE", &wins, &losses);
    }
    let _ = writeln!(s, "\n![NMSE by fault](results-fig7.svg)\n");
    fault_kinds_section(&mut s, r);
    let _ = writeln!(s, "{DEFAULT_KIND_ARGUMENT}");

    let _ = writeln!(s, "## Baselines (no faults, all three test sets)\n");
    let _ = writeln!(s, "| model | MSE | R |\n|---|---|---|");
    for e in &r.baselines {
        let lags = e.lags.map(samples_of).unwrap_or_default();
        let _ = writeln!(
            s,
            "| {}{lags} | {:.4} | {:.3} |",
            e.name, e.mse, e.pearson_r
        );
    }
    let esn = r.baselines.iter().find(|b| b.name == "esn");
    for b in r.baselines.iter().filter(|b| b.name != "esn") {
        if let Some(e) = esn {
            let _ = if b.mse >= e.mse {
                writeln!(
                    s,
                    "\nThe ESN's MSE is {:.1}× lower than `{}`'s.",
                    b.mse / e.mse,
                    b.name
                )
            } else {
                writeln!(
                    s,
                    "\n`{}`'s MSE is {:.2}× lower than the ESN's.",
                    b.name,
                    e.mse / b.mse
                )
            };
        }
    }
    let _ = writeln!(
        s,
        "\n`static_knee`: each leg's GRF from its own instantaneous knee torque by least squares (Sun et al. 2020); `linear_8`: all 8 instantaneous torques to all 4 GRFs; `fir`: all 8 torques and their last k − 1 samples to all 4 GRFs (ridge, β = {:e}), a linear filter with memory but no reservoir, its window k chosen from {:?} samples on the last {:.0} % of the flat training rows; `physics`: each leg's vertical force from the statics of its Hip2 and Knee, F = −J(q)⁻ᵀ τ, from the logged torques and angles, its thigh and shank lengths fitted by least squares (no dynamics, no memory); `physics_gated`: the same, 0 wherever its own contact trigger says swing. All are fitted on the ESN's training rows.\n",
        crate::sensor::baselines::BETA,
        crate::sensor::baselines::FIR_WINDOWS,
        (1.0 - paper::TRAIN_SPLIT) * 100.0
    );

    let _ = writeln!(s, "## RLS against ridge (same reservoir, no faults)\n");
    let _ = writeln!(
        s,
        "| readout | MSE | R | training time (first seed, whole flat training part) |\n|---|---|---|---|"
    );
    for (e, ms) in r.readouts.iter().zip([t.rls_ms, t.ridge_ms]) {
        let _ = writeln!(
            s,
            "| {} | {:.4} | {:.3} | {ms:.0} ms |",
            e.name, e.mse, e.pearson_r
        );
    }
    if let Some(fir) = r.baselines.iter().find(|b| b.name == "fir") {
        let _ = writeln!(
            s,
            "| `fir`{} (no reservoir, the same rows) | {:.4} | {:.3} | — |",
            fir.lags.map(samples_of).unwrap_or_default(),
            fir.mse,
            fir.pearson_r
        );
    }
    let _ = writeln!(
        s,
        "\n## §3.2's small network ({} units, FR leg only)\n\nFR Hip2 + Knee torques with sensor noise (sd {} N·m), {}-order {} Hz Butterworth (causal), z-score, {} patterns split {:.0} / {:.0}, to the FR GRF: MSE {:.3} (z-score units), R {:.3}; the FIR baseline on the same inputs and rows: MSE {:.3}, R {:.3}. The paper, on the real robot with motor currents: MSE 0.5, R 0.72.\n",
        r.small_network.units,
        r.small_network.noise_sd,
        ordinal(paper::REAL_ROBOT_FILTER_ORDER),
        paper::REAL_ROBOT_FILTER_HZ,
        r.small_network.samples,
        paper::TRAIN_SPLIT * 100.0,
        (1.0 - paper::TRAIN_SPLIT) * 100.0,
        r.small_network.mse,
        r.small_network.pearson_r,
        r.small_network.fir_mse,
        r.small_network.fir_pearson_r
    );

    short_runs_section(&mut s, r);

    let _ = writeln!(s, "## Discussion\n");
    let t2 = &r.table2;
    let checks = [
        (
            t2[0].pearson_r >= 0.95,
            format!("no-fault R ≥ 0.95: {:.3}", t2[0].pearson_r),
        ),
        (
            t2[3].mse_mean < t2[1].mse_mean,
            format!(
                "fault training lowers the faulty-test MSE: {:.4} → {:.4}",
                t2[1].mse_mean, t2[3].mse_mean
            ),
        ),
        (
            t2[3].pearson_r >= 0.9,
            format!(
                "fault-trained R under the fault ≥ 0.9: {:.3}",
                t2[3].pearson_r
            ),
        ),
        (
            r.terrain[0].accuracy >= 0.97,
            format!(
                "terrain accuracy without faults ≥ 97 %: {}",
                pct(r.terrain[0].accuracy)
            ),
        ),
        (
            r.terrain[2].accuracy >= 0.95 && r.terrain[2].accuracy > r.terrain[1].accuracy,
            format!(
                "with fault training ≥ 95 % and above the untrained case: {} vs {}",
                pct(r.terrain[2].accuracy),
                pct(r.terrain[1].accuracy)
            ),
        ),
        (
            esn.zip(r.baselines.first())
                .is_some_and(|(e, b)| e.mse < b.mse),
            "the ESN beats the static knee model".to_string(),
        ),
        (
            r.inputs[2].nmse.flat > r.inputs[1].nmse.flat,
            format!(
                "4 joints worse than 8 (flat NMSE {:.4} vs {:.4})",
                r.inputs[2].nmse.flat, r.inputs[1].nmse.flat
            ),
        ),
    ];
    for (ok, text) in checks {
        let _ = writeln!(
            s,
            "- {} {text}",
            if ok { "✔" } else { "✘ **not reproduced:**" }
        );
    }
    let _ = writeln!(
        s,
        "\nWhere echoleg's numbers differ from the paper's: our robot is simulated (no sensor noise on these logs, a stiffer and more regular gait), so healthy errors are lower; our fault windows are scored on their own, which makes the faulty MSE larger than an average over a whole test set would; the terrain test here has fewer windows than the paper's 124, so one window is 2 % of accuracy."
    );
    let fir = r.baselines_by_terrain.iter().find(|b| b.name == "fir");
    if let (Some(line), Some(fir)) = (esn_against_fir(r), fir) {
        let windows = crate::sensor::baselines::FIR_WINDOWS;
        let longest = fir.lags == windows.iter().copied().max().unwrap_or(0);
        let chose = if longest {
            format!(
                " Its window is the longest it was offered ({} samples, {:.1} s), so a longer one may do better still.",
                fir.lags,
                fir.lags as f64 / paper::SAMPLE_RATE
            )
        } else {
            String::new()
        };
        let validated = r
            .esn_variants
            .iter()
            .find(|v| v.name == "validated")
            .map(|v| {
                let beats = [
                    v.nmse.flat < fir.nmse.flat,
                    v.nmse.uphill < fir.nmse.uphill,
                    v.nmse.downhill < fir.nmse.downhill,
                ]
                .iter()
                .filter(|b| **b)
                .count();
                format!(
                    " With its leak rate and direct inputs chosen on the flat training part's validation rows (`validated` in Fig. 3's section), the ESN beats the FIR on {beats} of 3 test sets ({:.4} / {:.4} / {:.4}).",
                    v.nmse.flat, v.nmse.uphill, v.nmse.downhill
                )
            })
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "\nWhat the reservoir buys, without faults (the paper compares only with the static knee model): {line}{chose}{validated}"
        );
    }
    let of = |kind: FaultKind| r.by_fault_kind.iter().find(|k| k.kind == kind);
    if let (Some(def), Some(min)) = (of(r.default_fault_kind), of(FaultKind::Minimum)) {
        let _ = writeln!(
            s,
            "\nWhat a broken sensor reads decides how an ESN trained without faults fails. The default kind, `{}`, is the physical reading of a torque or current sensor that reads nothing (0 N·m): the healthy legs keep their accuracy and the damage stays on the faulty leg (FR share {:.1}×; faulty-window MSE {:.4} against the paper's 0.0175). Before version 2 echoleg's only kind was `minimum`, the bottom of the training range: a strong false signal, not a missing one, which throws every leg's estimate off (MSE {:.4}, FR share {:.1}×). The choice of default is argued from physics in the section [Choosing the default fault kind](#choosing-the-default-fault-kind), not from these scores.",
            def.kind.name(),
            fr_share(def, false),
            def.table2[1].mse_mean,
            min.table2[1].mse_mean,
            fr_share(min, false)
        );
    }
    let _ = writeln!(
        s,
        "\nWhat does not match the paper: fault training helps the *terrain* readout {} ({} → {}; the paper 76.6 % → 97.6 %). Under a long (1 000-sample) FR fault the filtered output drifts away from the slope's target and some slope windows are decided wrongly (see the confusion matrices). The schedule drops the FR leg in only 1 of 4 fault slots (5 % of the training rows), so the least-squares terrain readout mostly learns healthy data; the GRF readout, which can lean on the other legs' torques, recovers (R {:.3} under the fault). We report this as measured and did not tune the schedule to pass.",
        if r.terrain[2].accuracy - r.terrain[1].accuracy < 0.05 {
            "only a little"
        } else {
            "but less than in the paper"
        },
        pct(r.terrain[1].accuracy),
        pct(r.terrain[2].accuracy),
        r.table2[3].pearson_r
    );
    s
}

/// " (k samples)" for a baseline that reads a window, nothing for an instantaneous one.
/// The logs cut into 5 s runs: each warm-up against the same rows uncut.
fn short_runs_section(s: &mut String, r: &Report) {
    use crate::reproduction::short_runs::RUN_SECONDS;
    let _ = writeln!(
        s,
        "## Short runs: the logs cut into {RUN_SECONDS} s runs\n\nA force-plate trial lasts a few strides. The flat log's first {:.0} % is cut into {RUN_SECONDS} s runs ({} samples), each trained from a zero state; the flat tail and the slopes after their first run are cut alike and scored. Beside each warm-up, the same rows scored by Table 1's network trained on the logs uncut (its state carried from run to run). Table 1's network as given, RLS, 8 joints, no faults; mean ± sd over seeds. `auto`, the default warm-up, drops the washout of a run at least {} washouts long and replays the opening cycle of a shorter one (`src/sensor/warm_up.rs`).\n",
        paper::TRAIN_SPLIT * 100.0,
        (RUN_SECONDS * paper::SAMPLE_RATE).round(),
        crate::sensor::warm_up::AUTO_RUNS_PER_WASHOUT,
    );
    let _ = writeln!(
        s,
        "| warm-up | samples lost per run | test rows scored | NMSE (cut) | NMSE (uncut, same rows) | cut / uncut |\n|---|---|---|---|---|---|"
    );
    for e in &r.short_runs {
        match &e.refused {
            Some(why) => {
                let _ = writeln!(
                    s,
                    "| {} | {} | refused: {} | — | — | — |",
                    e.warm_up,
                    e.lost_per_run,
                    why.split(':').nth(1).unwrap_or(why).trim()
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {:.4} ± {:.4} | {:.4} ± {:.4} | {:.2} |",
                    e.warm_up,
                    e.lost_per_run,
                    pct(e.scored_share),
                    e.nmse.mean,
                    e.nmse.std,
                    e.uncut_nmse.mean,
                    e.uncut_nmse.std,
                    e.nmse.mean / e.uncut_nmse.mean
                );
            }
        }
    }
    let replay = r
        .short_runs
        .iter()
        .find(|e| e.warm_up.starts_with("replay"));
    let cold = r
        .short_runs
        .iter()
        .find(|e| e.warm_up.contains("cold start"));
    if let (Some(replay), Some(cold)) = (replay, cold) {
        let _ = writeln!(
            s,
            "\nThe replay loses no sample and scores {:.2}× the uncut logs on the same rows; a cold start, which loses none either, {:.2}×; a washout of a quarter of each run gives up a quarter of the samples. So a run too short for its washout is primed: its state at its first sample is close to the state the robot had, walking, before the trial began. (The first run of each slope is left out of the test rows because the uncut model spends it on its own washout; the replay also scores it.)",
            replay.nmse.mean / replay.uncut_nmse.mean,
            cold.nmse.mean / cold.uncut_nmse.mean,
        );
    }
    let _ = writeln!(s);
}

fn samples_of(lags: usize) -> String {
    if lags > 1 {
        format!(" ({lags} samples)")
    } else {
        String::new()
    }
}

/// The ESN's variants against the FIR baseline, test set by test set.
fn esn_variants_section(s: &mut String, r: &Report) {
    let Some(fir) = r.baselines_by_terrain.iter().find(|b| b.name == "fir") else {
        return;
    };
    let _ = writeln!(
        s,
        "### Changes to the ESN against the FIR baseline (NMSE, no faults, 8 joints)\n\nEach row changes one thing of Table 1's network, the same for every seed; the test sets never choose anything. ✔ marks a test set where the variant's mean NMSE is below the FIR's (`fir`, {} samples: {:.4} / {:.4} / {:.4}).\n",
        fir.lags, fir.nmse.flat, fir.nmse.uphill, fir.nmse.downhill
    );
    let _ = writeln!(
        s,
        "| variant | what changes | flat | uphill | downhill |\n|---|---|---|---|---|"
    );
    let mark = |v: f64, f: f64| if v < f { "✔ " } else { "" };
    for v in &r.esn_variants {
        let _ = writeln!(
            s,
            "| `{}` | {} | {}{:.4} ± {:.4} | {}{:.4} ± {:.4} | {}{:.4} ± {:.4} |",
            v.name,
            v.description,
            mark(v.nmse.flat, fir.nmse.flat),
            v.nmse.flat,
            v.nmse_std.flat,
            mark(v.nmse.uphill, fir.nmse.uphill),
            v.nmse.uphill,
            v.nmse_std.uphill,
            mark(v.nmse.downhill, fir.nmse.downhill),
            v.nmse.downhill,
            v.nmse_std.downhill
        );
    }
    for v in r.esn_variants.iter().filter(|v| !v.chosen.is_empty()) {
        let _ = writeln!(s, "\n`{}` chose {}.", v.name, choices(&v.chosen));
    }
    let _ = writeln!(s);
}

/// Each choice once, with how many seeds made it, in the order first made.
fn choices(chosen: &[String]) -> String {
    let mut counts: Vec<(&str, usize)> = Vec::new();
    for c in chosen {
        match counts.iter_mut().find(|(n, _)| n == c) {
            Some((_, k)) => *k += 1,
            None => counts.push((c, 1)),
        }
    }
    counts
        .iter()
        .map(|(c, k)| format!("{c} ({k} of {} seeds)", chosen.len()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// echoleg's default method under faults, beside Table 1's network and the FIR.
fn validated_section(s: &mut String, r: &Report) {
    let v = &r.validated.faults;
    let _ = writeln!(
        s,
        "## echoleg's default method under faults\n\nThe CLI's `evaluate` and the page train Table 1's network with its leak rate and direct inputs chosen on validation rows of the training part (`--method validated`, the `validated` row above); `--method as-given` trains Table 1's network as the paper does. Here each network is chosen with the faults it is trained with (default kind, `{}`), then tested as Table 2 is.\n",
        v.kind.name()
    );
    let _ = writeln!(
        s,
        "| train with faults | test with faults | MSE (default method) | R | MSE (Table 1) | MSE (`fir`) | MSE (paper) |\n|---|---|---|---|---|---|---|"
    );
    let paper = ["0.0036", "0.0175", "0.0056", "0.0074"];
    let yn = |b: bool| if b { "yes" } else { "no" };
    let mut beats = Vec::new();
    for ((e, t1), p) in v.table2.iter().zip(&r.table2).zip(paper) {
        let fir = r.baselines_table2.iter().find(|b| {
            b.name == "fir" && b.train_faults == e.train_faults && b.test_faults == e.test_faults
        });
        let fir_mse = fir.map_or("—".to_string(), |f| format!("{:.4}", f.mse));
        if let Some(f) = fir {
            let case = format!(
                "trained {} faults, tested {} ({:.4} vs {:.4})",
                if e.train_faults { "with" } else { "without" },
                if e.test_faults { "with" } else { "without" },
                e.mse_mean,
                f.mse
            );
            beats.push((e.mse_mean < f.mse, case));
        }
        let _ = writeln!(
            s,
            "| {} | {} | {:.4} ± {:.4} | {:.3} ± {:.3} | {:.4} | {fir_mse} | {p} |",
            yn(e.train_faults),
            yn(e.test_faults),
            e.mse_mean,
            e.mse_std,
            e.pearson_r,
            e.pearson_r_std,
            t1.mse_mean
        );
    }
    let losses: Vec<&str> = beats
        .iter()
        .filter(|(won, _)| !won)
        .map(|(_, c)| c.as_str())
        .collect();
    let _ = writeln!(
        s,
        "\nThe default method's MSE is below the FIR's in {} of {} cases{}. Terrain accuracy (default method vs Table 1): {}.\n",
        beats.len() - losses.len(),
        beats.len(),
        if losses.is_empty() {
            String::new()
        } else {
            format!("; not when {}", losses.join("; "))
        },
        v.terrain
            .iter()
            .zip(&r.terrain)
            .map(|(a, b)| format!(
                "{} {} ± {} vs {}",
                a.case.replace('_', " "),
                pct(a.accuracy),
                pct(a.accuracy_std),
                pct(b.accuracy)
            ))
            .collect::<Vec<_>>()
            .join("; ")
    );
    let _ = writeln!(
        s,
        "Chosen without faults: {}. Chosen with faults: {}.\n",
        choices(&r.validated.chosen_without_faults),
        choices(&r.validated.chosen_with_faults)
    );
    if let (Some(a), Some(b)) = (v.terrain.get(2), r.terrain.get(2))
        && a.accuracy + a.accuracy_std < b.accuracy
    {
        let _ = writeln!(
            s,
            "The choice scores the GRF readout only. The terrain readout reads the same reservoir, and the choice costs it accuracy under the FR fault after fault training ({} against Table 1's {}). For a robot that needs the terrain under faults, `--method as-given` keeps Table 1's leak rate.\n",
            pct(a.accuracy),
            pct(b.accuracy)
        );
    }
}

/// Why a network trained without faults fails harder than the FIR under an untrained
/// fault: the same networks with a ridge readout at several β, beside the FIR.
fn fault_robustness_section(s: &mut String, r: &Report) {
    if r.fault_robustness.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "### Why the FIR holds up better under a fault it never saw\n\nEach network is trained without faults, with a ridge readout at the β shown, and scored over the FR fault windows of Table 2 (default kind): without the fault, then with it, FR's own MSE and the other legs' mean. The FIR (20 samples at most, its window chosen on validation rows) is the same for every seed. Normalised units, mean over seeds.\n"
    );
    let _ = writeln!(
        s,
        "| network | β | MSE without the fault | FR's MSE under it | other legs' MSE under it |\n|---|---|---|---|---|"
    );
    for e in &r.fault_robustness {
        let _ = writeln!(
            s,
            "| `{}` | {:e} | {:.4} | {:.4} | {:.4} |",
            e.network, e.beta, e.healthy_mse, e.fault_mse_fr, e.fault_mse_others
        );
    }
    let of = |net: &str| -> Vec<&FaultRobustnessEntry> {
        r.fault_robustness
            .iter()
            .filter(|e| e.network == net)
            .collect()
    };
    let (Some(fir), default) = (of("fir").first().copied(), of("default")) else {
        return;
    };
    let (Some(lo), Some(hi)) = (default.first(), default.last()) else {
        return;
    };
    let _ = writeln!(s);
    // How near the most regularised network comes to the FIR under the fault, on FR.
    let gap = hi.fault_mse_fr / fir.fault_mse_fr - 1.0;
    let verdict = if gap <= 0.1 {
        format!(
            "So most of the gap is regularisation: a readout with little β leans on small differences between states, and zeroed inputs shift every state; at β = {:e} the network is within {:.0} % of the FIR on FR under the fault, at the cost of {:.0} % more error without it. No β chosen on healthy validation rows would pick that (they cannot see a fault); training with faults closes the gap instead, without the cost (the table above).",
            hi.beta,
            100.0 * gap,
            100.0 * (hi.healthy_mse / lo.healthy_mse - 1.0)
        )
    } else {
        format!(
            "Regularisation closes only part of the gap (at β = {:e} FR's error under the fault is still {:.0} % above the FIR's): the reservoir spreads the zeroed inputs over every state, which a linear filter does not. Training with faults closes it (the table above).",
            hi.beta,
            100.0 * gap
        )
    };
    let _ = writeln!(
        s,
        "Raising the default network's β from {:e} to {:e} moves its MSE without the fault from {:.4} to {:.4}, FR's under the fault from {:.4} to {:.4} and the other legs' from {:.4} to {:.4}; the FIR's are {:.4}, {:.4} and {:.4}. {verdict}\n",
        lo.beta,
        hi.beta,
        lo.healthy_mse,
        hi.healthy_mse,
        lo.fault_mse_fr,
        hi.fault_mse_fr,
        lo.fault_mse_others,
        hi.fault_mse_others,
        fir.healthy_mse,
        fir.fault_mse_fr,
        fir.fault_mse_others,
    );
}

/// Where the 8-joint ESN beats the FIR baseline on NMSE and where it does not, test set
/// by test set.
fn esn_against_fir(r: &Report) -> Option<String> {
    let esn = r.inputs.iter().find(|e| e.joints == 8)?;
    let fir = r.baselines_by_terrain.iter().find(|b| b.name == "fir")?;
    let sets = [
        ("flat", esn.nmse.flat, fir.nmse.flat),
        ("uphill", esn.nmse.uphill, fir.nmse.uphill),
        ("downhill", esn.nmse.downhill, fir.nmse.downhill),
    ];
    let list = |win: bool| {
        sets.iter()
            .filter(|(_, e, f)| (e < f) == win)
            .map(|(n, e, f)| format!("{n} ({e:.4} vs {f:.4})"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (wins, losses) = (list(true), list(false));
    Some(match (wins.is_empty(), losses.is_empty()) {
        (false, true) => format!(
            "Against a linear filter of the same inputs with {} samples of memory (`fir`), the ESN's NMSE is lower on every test set: {wins}.",
            fir.lags
        ),
        (true, false) => format!(
            "A linear filter of the same inputs with {} samples of memory (`fir`) beats the ESN on every test set (ESN vs FIR NMSE): {losses}.",
            fir.lags
        ),
        _ => format!(
            "Against a linear filter of the same inputs with {} samples of memory (`fir`), the ESN's NMSE is lower on {wins}, and higher on {losses} (ESN vs FIR).",
            fir.lags
        ),
    })
}

/// "1st", "2nd", "3rd", "5th", … for a filter's order in the report's text.
fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (1, r) if r != 11 => "st",
        (2, r) if r != 12 => "nd",
        (3, r) if r != 13 => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// What the joints' angles beside the torques do to the ESN (Fig. 3's [`ANGLES`] row
/// against its 8 joints), terrain by terrain.
///
/// [`ANGLES`]: super::reproduce::ANGLES
fn angles_paragraph(s: &mut String, r: &Report) {
    let find = |j: usize| r.inputs.iter().find(|e| e.joints == j);
    let (Some(with), Some(without)) = (find(super::reproduce::ANGLES), find(8)) else {
        return;
    };
    let cell = |name: &str, a: f64, b: f64| {
        format!(
            "{name} {a:.4} vs {b:.4} ({})",
            if a < b { "better" } else { "worse" }
        )
    };
    let _ = writeln!(
        s,
        "The angles the physics baseline reads, given to the ESN beside the 8 torques (NMSE with vs without): {}, {}, {}.{}\n",
        cell("flat", with.nmse.flat, without.nmse.flat),
        cell("uphill", with.nmse.uphill, without.nmse.uphill),
        cell("downhill", with.nmse.downhill, without.nmse.downhill),
        if with.nmse.uphill > without.nmse.uphill && with.nmse.downhill > without.nmse.downhill {
            " Trained on flat ground only, the slopes hold postures (angles) the training never saw, so the angles are not kept as inputs: the physics baseline uses them through the legs' geometry, which holds on any slope."
        } else {
            ""
        },
    );
}

/// The bank of readouts under the FR fault against the single readouts.
fn readout_bank_section(s: &mut String, r: &Report) {
    let b = &r.readout_bank;
    let _ = writeln!(
        s,
        "### A bank of readouts: one per fault condition, on the same reservoir\n\nBeside the healthy readouts, a GRF and a terrain readout trained on a harvest with FR's Hip2 and Knee reading `{}` over every training row, used wherever the fault mask says FR is out (a fault detector's answer, as the mask variant assumes); the healthy readouts elsewhere. Unlike a mask input, which can only shift the output, it changes the weights. Per-leg MSE over the FR fault windows (normalised units, mean over seeds), and the terrain accuracy with FR out over the slopes' test rows:\n\n| | {} | terrain |\n|---|{}---|",
        r.default_fault_kind.name(),
        b.legs.join(" | "),
        "---|".repeat(b.legs.len())
    );
    let rows = [
        ("trained without faults", &b.mse_plain, b.terrain[0]),
        (
            "trained with the paper's schedule",
            &b.mse_trained,
            b.terrain[1],
        ),
        (
            "bank (FR readout under the fault)",
            &b.mse_bank,
            b.terrain[2],
        ),
    ];
    for (name, mse, acc) in rows {
        let cells: Vec<String> = mse.iter().map(|v| format!("{v:.4}")).collect();
        let _ = writeln!(
            s,
            "| {name} | {} | {:.1} % |",
            cells.join(" | "),
            acc * 100.0
        );
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let (bank, trained) = (mean(&b.mse_bank), mean(&b.mse_trained));
    let verdict = if bank < trained && b.terrain[2] > b.terrain[1] {
        "wins on both"
    } else if bank < trained {
        "wins on the GRF, not on the terrain"
    } else if b.terrain[2] > b.terrain[1] {
        "wins on the terrain, not on the GRF"
    } else {
        "wins on neither"
    };
    let _ = writeln!(
        s,
        "\nAgainst the paper's fault-trained readout the bank {verdict}: mean MSE over the legs {bank:.4} against {trained:.4}, terrain {:.1} % against {:.1} % (the paper's 97.6 %).\n",
        b.terrain[2] * 100.0,
        b.terrain[1] * 100.0
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_steps_are_round() {
        assert_eq!(nice_step(4.4), (5.0, 0));
        assert_eq!(nice_step(1.0), (1.0, 0));
        assert_eq!(nice_step(0.27), (0.5, 1));
        assert_eq!(nice_step(0.011), (0.02, 2));
        assert_eq!(nice_step(130.0), (200.0, 0));
        assert_eq!(nice_step(f64::NAN), (1.0, 0));
    }

    #[test]
    fn a_chart_labels_round_ticks() {
        let v: Vec<f64> = (0..50).map(|i| (i as f64 * 0.2).sin() * 17.0).collect();
        let svg = line_svg("t", "y", &[("a", "#000", &v)], None, 0.05);
        assert!(
            svg.contains(">10<") && svg.contains(">0<") && svg.contains(">-10<"),
            "{svg}"
        );
    }

    #[test]
    fn the_paper_is_at_distance_zero_and_fr_share_is_a_ratio() {
        use crate::reproduction::reproduce::{Fig6Entry, Table2Entry};
        let entry = |mse| Table2Entry {
            train_faults: false,
            test_faults: false,
            mse_mean: mse,
            mse_std: 0.0,
            pearson_r: 1.0,
            pearson_r_std: 0.0,
        };
        let leg = |leg: &str, without, with| Fig6Entry {
            leg: leg.into(),
            mse_trained_without: without,
            mse_trained_with: with,
        };
        let mut k = FaultKindReport {
            kind: FaultKind::Zero,
            meaning: String::new(),
            table2: PAPER_TABLE2_MSE.map(entry).to_vec(),
            terrain: vec![],
            fig6: vec![
                leg("FL", 1.0, 1.0),
                leg("FR", 8.0, 2.0),
                leg("HL", 3.0, 1.0),
            ],
            fig7: vec![],
            baselines: None,
        };
        assert_eq!(paper_distance(&k), 0.0);
        assert_eq!((fr_share(&k, false), fr_share(&k, true)), (4.0, 2.0));
        // Every MSE ten times the paper's: one decade.
        k.table2 = PAPER_TABLE2_MSE.map(|m| entry(10.0 * m)).to_vec();
        assert!((paper_distance(&k) - 1.0).abs() < 1e-12);
    }
}
