//! Writes `docs/gait.svg`: 4 s of flat trotting (after settling), the four legs' GRFs and
//! the front right leg's torques, straight from the simulator.
//! `cargo run --release --example gait_svg -- [OUT.svg]`
use echoleg::sim::{SimParams, Simulator};
use std::fmt::Write;

/// A plotting panel: its top and height (px) and its y range.
struct Panel {
    top: f64,
    h: f64,
    y0: f64,
    y1: f64,
}

fn polyline(out: &mut String, xs: &[f64], ys: &[f64], p: &Panel, color: &str, dash: &str) {
    let (left, w) = (60.0, 700.0);
    let t0 = xs[0];
    let t1 = xs[xs.len() - 1];
    let pts: Vec<String> = xs
        .iter()
        .zip(ys)
        .map(|(&x, &y)| {
            format!(
                "{:.1},{:.1}",
                left + (x - t0) / (t1 - t0) * w,
                p.top + p.h - (y - p.y0) / (p.y1 - p.y0) * p.h
            )
        })
        .collect();
    let _ = writeln!(
        out,
        r#"<polyline fill="none" stroke="{color}" stroke-width="1.6" {dash} points="{}"/>"#,
        pts.join(" ")
    );
}

fn axes(out: &mut String, top: f64, h: f64, y0: f64, y1: f64, ticks: &[f64], label: &str) {
    let _ = writeln!(
        out,
        r##"<rect x="60" y="{top}" width="700" height="{h}" fill="none" stroke="#999"/>"##
    );
    for &t in ticks {
        let y = top + h - (t - y0) / (y1 - y0) * h;
        let _ = writeln!(
            out,
            r##"<line x1="56" x2="760" y1="{y:.1}" y2="{y:.1}" stroke="#eee"/><text x="52" y="{:.1}" text-anchor="end" font-size="11">{t}</text>"##,
            y + 4.0
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="14" y="{:.1}" font-size="12" transform="rotate(-90 14 {:.1})" text-anchor="middle">{label}</text>"#,
        top + h / 2.0,
        top + h / 2.0
    );
}

fn main() {
    let out_path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/gait.svg".into());
    let mut sim = Simulator::new(SimParams::default()).expect("simulator");
    let _ = sim.run(10.0).expect("settle");
    let s = sim.run(4.0).expect("run");
    let t: Vec<f64> = s.iter().map(|x| x.t - s[0].t).collect();
    let colors = ["#0072B2", "#E69F00", "#009E73", "#D55E00"];
    let dashes = [
        "",
        "",
        r#"stroke-dasharray="5 3""#,
        r#"stroke-dasharray="5 3""#,
    ];
    let grf_panel = Panel {
        top: 30.0,
        h: 190.0,
        y0: 0.0,
        y1: 25.0,
    };
    let tau_panel = Panel {
        top: 250.0,
        h: 170.0,
        y0: -2.5,
        y1: 2.5,
    };
    let mut svg = String::from(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="800" height="470" font-family="sans-serif" font-size="12"><rect width="800" height="470" fill="white"/>"#,
    );
    svg.push_str(r#"<text x="60" y="18" font-size="14" font-weight="bold">Simulated trot on flat ground (echoleg simulate, seed 1): 4 s, 20 Hz samples</text>"#);
    axes(
        &mut svg,
        30.0,
        190.0,
        0.0,
        25.0,
        &[0.0, 10.0, 20.0],
        "normal GRF (N)",
    );
    for l in 0..4 {
        let g: Vec<f64> = s.iter().map(|x| x.grf[l]).collect();
        polyline(&mut svg, &t, &g, &grf_panel, colors[l], dashes[l]);
    }
    axes(
        &mut svg,
        250.0,
        170.0,
        -2.5,
        2.5,
        &[-2.0, 0.0, 2.0],
        "FR torque (N·m)",
    );
    for (j, c) in [(0, "#999999"), (1, "#CC79A7"), (2, "#D55E00")] {
        let tau: Vec<f64> = s.iter().map(|x| x.tau[1][j]).collect();
        polyline(&mut svg, &t, &tau, &tau_panel, c, "");
    }
    for k in 0..=4 {
        let x = 60.0 + k as f64 * 175.0;
        let _ = write!(
            svg,
            r#"<text x="{x}" y="436" text-anchor="middle">{k} s</text>"#
        );
    }
    let legend = [
        ("FL", colors[0]),
        ("FR", colors[1]),
        ("HL (dashed)", colors[2]),
        ("HR (dashed)", colors[3]),
        ("FR hip1", "#999999"),
        ("FR hip2", "#CC79A7"),
        ("FR knee", "#D55E00"),
    ];
    for (i, (name, c)) in legend.iter().enumerate() {
        let x = 60.0 + i as f64 * 100.0;
        let _ = write!(
            svg,
            r#"<rect x="{x}" y="448" width="12" height="12" fill="{c}"/><text x="{}" y="459">{name}</text>"#,
            x + 16.0
        );
    }
    svg.push_str("</svg>\n");
    std::fs::write(&out_path, svg).expect("write svg");
    println!("wrote {out_path}");
}
