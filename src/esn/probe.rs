//! What a reservoir does with its inputs, measured: the echo state property (two copies
//! started from different states and driven alike), the response to one impulse, and the
//! memory capacity (how well a linear readout recalls the input k steps back), and how fast
//! the states move.
//!
//! These are the lessons' figures; each takes a reservoir and inputs and returns numbers.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha12Rng;

use super::Reservoir;
use crate::data::metrics::pearson_r;
use crate::error::{Error, Result};
use crate::esn::params::DEFAULT_BETA;
use crate::esn::readout::Ridge;

/// A state with every unit uniform in ±1, drawn from `seed`.
pub fn random_state(units: usize, seed: u64) -> Vec<f32> {
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    (0..units).map(|_| rng.random_range(-1.0f32..1.0)).collect()
}

fn distance(a: &[f32], b: &[f32]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = f64::from(*x) - f64::from(*y);
            d * d
        })
        .sum::<f64>()
        .sqrt()
}

/// ‖x_a(t) − x_b(t)‖₂ at every step of two copies of `reservoir`, one from state 0 and one
/// from `start`, driven by the same `inputs` (T × inputs) and the same state noise. With
/// the echo state property it falls towards 0 whatever `start` is.
pub fn echo_distance(reservoir: &Reservoir, inputs: &[f64], start: &[f32]) -> Result<Vec<f64>> {
    let mut a = reservoir.clone();
    a.reset();
    let mut b = a.clone();
    b.set_state(start)?;
    let n = reservoir.units();
    let mut xa = Vec::with_capacity(inputs.len() / reservoir.inputs().max(1) * n);
    a.run(inputs, |_, x| xa.extend_from_slice(x))?;
    let mut out = Vec::with_capacity(xa.len() / n.max(1));
    b.run(inputs, |t, x| {
        out.push(distance(&xa[t * n..(t + 1) * n], x))
    })?;
    Ok(out)
}

/// How fast states move: the mean |x(n) − x(n − 1)| over the units and the rows of
/// `states` (T × `units`, row-major); 0 with fewer than two rows.
pub fn mean_step_change(states: &[f64], units: usize) -> f64 {
    let t = states.len() / units.max(1);
    if t < 2 {
        return 0.0;
    }
    let total: f64 = states
        .chunks_exact(units)
        .zip(states.chunks_exact(units).skip(1))
        .map(|(a, b)| a.iter().zip(b).map(|(x, y)| (y - x).abs()).sum::<f64>())
        .sum();
    total / ((t - 1) * units) as f64
}

/// How far one impulse moves the states: ‖x′(t) − x(t)‖₂ for t ≥ `at`, where x′ is driven
/// by `inputs` with `amplitude` added to channel `channel` at step `at` alone. Both runs start
/// from state 0 with the same noise, so every difference is the impulse's.
pub fn impulse_response(
    reservoir: &Reservoir,
    inputs: &[f64],
    channel: usize,
    at: usize,
    amplitude: f64,
) -> Result<Vec<f64>> {
    let width = reservoir.inputs();
    let t = inputs.len() / width.max(1);
    if channel >= width || at >= t {
        return Err(Error::Shape(format!(
            "an impulse on channel {channel} at step {at}, for {width} channels and {t} steps"
        )));
    }
    let mut kicked = inputs.to_vec();
    kicked[at * width + channel] += amplitude;
    let mut a = reservoir.clone();
    a.reset();
    let mut b = a.clone();
    let n = reservoir.units();
    let mut xa = Vec::with_capacity(t * n);
    a.run(inputs, |_, x| xa.extend_from_slice(x))?;
    let mut out = Vec::with_capacity(t - at);
    b.run(&kicked, |s, x| {
        if s >= at {
            out.push(distance(&xa[s * n..(s + 1) * n], x));
        }
    })?;
    Ok(out)
}

/// The memory capacity of a reservoir on one input channel.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MemoryCapacity {
    /// MC(k) for k = 1 … K: the squared correlation between u(t − k) and its linear
    /// recall from x(t) on held-out steps (0 where the correlation is negative).
    pub by_delay: Vec<f64>,
    /// Σₖ MC(k); at most the number of units (Jaeger 2001).
    pub total: f64,
    /// Steps the recall was fitted on, and scored on.
    pub fit_rows: usize,
    /// See `fit_rows`.
    pub scored_rows: usize,
}

/// The memory capacity of `reservoir` on input `channel`: the channel is driven by white
/// noise uniform in [0, 1] (the range of min–max normalised inputs; the other channels read
/// 0) for `steps` steps from `seed`; after the washout, one ridge readout (β =
/// [`DEFAULT_BETA`], with a bias) recalls u(t − 1) … u(t − `max_delay`) from x(t), fitted
/// on the first half of the steps and scored on the second.
pub fn memory_capacity(
    reservoir: &Reservoir,
    channel: usize,
    max_delay: usize,
    steps: usize,
    seed: u64,
) -> Result<MemoryCapacity> {
    let width = reservoir.inputs();
    if channel >= width {
        return Err(Error::Shape(format!(
            "memory capacity of channel {channel} of a reservoir with {width} inputs"
        )));
    }
    if max_delay == 0 {
        return Err(Error::param("max_delay", max_delay, "must be at least 1"));
    }
    let skip = reservoir.params().washout + max_delay;
    let usable = steps.saturating_sub(skip);
    if usable < 4 * max_delay.max(reservoir.units()) {
        return Err(Error::NotEnoughData(format!(
            "{steps} steps leave {usable} after the washout and {max_delay} delays; memory capacity needs at least {}",
            4 * max_delay.max(reservoir.units())
        )));
    }
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    let u: Vec<f64> = (0..steps).map(|_| rng.random_range(0.0..1.0)).collect();
    let mut inputs = vec![0.0; steps * width];
    for (row, v) in inputs.chunks_exact_mut(width).zip(&u) {
        row[channel] = *v;
    }
    let mut res = reservoir.clone();
    res.reset();
    let states = res.harvest(&inputs)?;
    let n = res.units();
    let targets: Vec<f64> = (skip..steps)
        .flat_map(|t| (1..=max_delay).map(move |k| (t, k)))
        .map(|(t, k)| u[t - k])
        .collect();
    let x = &states[skip * n..];
    let fit_rows = usable / 2;
    let mut ridge = Ridge::new(DEFAULT_BETA, true, n, max_delay);
    ridge.partial_fit(&x[..fit_rows * n], &targets[..fit_rows * max_delay])?;
    let map = ridge.finish()?;
    let pred = map.predict(&x[fit_rows * n..])?;
    let truth = &targets[fit_rows * max_delay..];
    let by_delay: Vec<f64> = (0..max_delay)
        .map(|k| {
            let p: Vec<f64> = pred.iter().skip(k).step_by(max_delay).copied().collect();
            let a: Vec<f64> = truth.iter().skip(k).step_by(max_delay).copied().collect();
            let r = pearson_r(&p, &a);
            if r.is_finite() && r > 0.0 { r * r } else { 0.0 }
        })
        .collect();
    Ok(MemoryCapacity {
        total: by_delay.iter().sum(),
        by_delay,
        fit_rows,
        scored_rows: usable - fit_rows,
    })
}

/// The lowest and highest frequency (Hz) [`rhythm_order`] looks for a rhythm in: a walk's
/// strides, not the drift of a slope or the jitter of a sample.
pub const RHYTHM_HZ: (f64, f64) = (0.3, 5.0);

/// The units of `states` (T × N, f32) ordered by the phase of their oscillation at the
/// states' strongest rhythm: the frequency in [`RHYTHM_HZ`] at which the sum over units of
/// the (mean-removed) power is greatest. Drawn in this order a gait shows as slanting
/// stripes. Units that do not oscillate at it (less than 1 % of the strongest unit's
/// amplitude) come last, in index order.
pub fn rhythm_order(states: &[f32], units: usize, sample_rate: f64) -> Vec<usize> {
    let t = states.len() / units.max(1);
    let identity: Vec<usize> = (0..units).collect();
    if t < 4 || sample_rate.is_nan() || sample_rate <= 0.0 {
        return identity;
    }
    let mean: Vec<f64> = (0..units)
        .map(|n| {
            (0..t)
                .map(|k| f64::from(states[k * units + n]))
                .sum::<f64>()
                / t as f64
        })
        .collect();
    // The DFT of each unit at bin b: Σ_k (x_k − x̄)·e^(−2πi·b·k/T).
    let coefficient = |n: usize, b: usize| -> (f64, f64) {
        let w = -2.0 * std::f64::consts::PI * b as f64 / t as f64;
        (0..t).fold((0.0, 0.0), |(re, im), k| {
            let v = f64::from(states[k * units + n]) - mean[n];
            let a = w * k as f64;
            (re + v * a.cos(), im + v * a.sin())
        })
    };
    let hz = |b: usize| b as f64 * sample_rate / t as f64;
    let bins: Vec<usize> = (1..=t / 2)
        .filter(|&b| (RHYTHM_HZ.0..=RHYTHM_HZ.1).contains(&hz(b)))
        .collect();
    let power = |b: usize| -> f64 {
        (0..units)
            .map(|n| {
                let (re, im) = coefficient(n, b);
                re * re + im * im
            })
            .sum()
    };
    let Some(best) = bins
        .iter()
        .copied()
        .map(|b| (b, power(b)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(b, _)| b)
    else {
        return identity;
    };
    let at: Vec<(f64, f64)> = (0..units)
        .map(|n| {
            let (re, im) = coefficient(n, best);
            (im.atan2(re), re.hypot(im))
        })
        .collect();
    let top = at.iter().fold(0.0f64, |a, p| a.max(p.1));
    let mut order = identity;
    order.sort_by(|&a, &b| {
        let (pa, aa) = at[a];
        let (pb, ab) = at[b];
        let (quiet_a, quiet_b) = (aa < 0.01 * top, ab < 0.01 * top);
        quiet_a.cmp(&quiet_b).then(if quiet_a {
            a.cmp(&b)
        } else {
            pa.total_cmp(&pb)
        })
    });
    order
}

/// A window of states as the teaching heatmap draws them: each unit's deviation from its
/// mean over the window (the rhythm, without the offset that would hide it), the units in
/// [`rhythm_order`], and the largest deviation (the colour scale's end).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RhythmView {
    /// Units top to bottom.
    pub order: Vec<usize>,
    /// x(t) − mean over the window, T × N row-major, columns in unit index order.
    pub deviation: Vec<f64>,
    /// max |deviation| (1 when every unit is flat).
    pub scale: f64,
}

/// [`RhythmView`] of `states` (T × N).
pub fn rhythm_view(states: &[f32], units: usize, sample_rate: f64) -> RhythmView {
    let t = states.len() / units.max(1);
    let mean: Vec<f64> = (0..units)
        .map(|n| {
            (0..t)
                .map(|k| f64::from(states[k * units + n]))
                .sum::<f64>()
                / t.max(1) as f64
        })
        .collect();
    let deviation: Vec<f64> = states[..t * units]
        .iter()
        .enumerate()
        .map(|(i, &v)| f64::from(v) - mean[i % units])
        .collect();
    let top = deviation.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    RhythmView {
        order: rhythm_order(states, units, sample_rate),
        deviation,
        scale: if top > 0.0 { top } else { 1.0 },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::esn::ReservoirParams;

    #[test]
    fn the_mean_step_change_of_a_ramp_is_its_slope() {
        // Two units, three rows: unit 0 climbs 0.1 a step, unit 1 falls 0.3.
        let x = [0.0, 1.0, 0.1, 0.7, 0.2, 0.4];
        assert!((mean_step_change(&x, 2) - 0.2).abs() < 1e-12);
        assert_eq!(mean_step_change(&x[..2], 2), 0.0);
        assert_eq!(mean_step_change(&[], 0), 0.0);
    }

    fn reservoir(spectral_radius: f64, leak_rate: f64, inputs: usize) -> Reservoir {
        let p = ReservoirParams {
            spectral_radius,
            leak_rate,
            ..ReservoirParams::default()
        };
        Reservoir::new(&p, inputs).unwrap()
    }

    fn drive(t: usize, width: usize) -> Vec<f64> {
        (0..t * width)
            .map(|i| {
                let (s, c) = ((i / width) as f64, (i % width) as f64);
                0.5 + 0.4 * (s * 0.31 + c).sin()
            })
            .collect()
    }

    #[test]
    fn rhythm_order_sorts_units_by_their_phase_at_the_gait_frequency() {
        // Unit n peaks at phase 2π·p(n)/5 of a 1.25 Hz rhythm, plus a slow drift; unit 3 is
        // flat. Sorted, the phases rise and the flat unit comes last.
        let (units, t, rate) = (5, 160, 20.0);
        let phase = [3usize, 0, 4, 0, 1];
        let states: Vec<f32> = (0..t)
            .flat_map(|k| {
                (0..units).map(move |n| {
                    if n == 3 {
                        0.2
                    } else {
                        let s = k as f64 / rate;
                        let p = 2.0 * std::f64::consts::PI * phase[n] as f64 / 5.0;
                        ((2.0 * std::f64::consts::PI * 1.25 * s - p).cos() + 0.05 * s) as f32
                    }
                })
            })
            .collect();
        assert_eq!(rhythm_order(&states, units, rate), vec![4, 1, 2, 0, 3]);
        assert_eq!(
            rhythm_order(&states[..3 * units], units, rate),
            vec![0, 1, 2, 3, 4]
        );
    }

    #[test]
    fn two_copies_converge_below_unit_spectral_radius() {
        let r = reservoir(0.5, 0.3, 3);
        let d = echo_distance(&r, &drive(400, 3), &random_state(100, 7)).unwrap();
        assert_eq!(d.len(), 400);
        assert!(d[0] > 1.0, "the copies start apart: {}", d[0]);
        assert!(d[399] < 1e-5, "and meet: {}", d[399]);
    }

    #[test]
    fn a_copy_from_its_own_state_stays_at_distance_zero() {
        let r = reservoir(0.95, 0.3, 2);
        let d = echo_distance(&r, &drive(50, 2), &[0.0; 100]).unwrap();
        assert!(d.iter().all(|&v| v == 0.0));
    }

    #[test]
    fn an_impulse_fades() {
        let r = reservoir(0.9, 0.5, 2);
        let d = impulse_response(&r, &drive(300, 2), 1, 100, 1.0).unwrap();
        assert_eq!(d.len(), 200);
        assert!(d[0] > 0.01, "{}", d[0]);
        assert!(d[199] < 1e-3 * d[0], "{} then {}", d[0], d[199]);
        assert!(impulse_response(&r, &drive(300, 2), 2, 0, 1.0).is_err());
        assert!(impulse_response(&r, &drive(300, 2), 0, 300, 1.0).is_err());
    }

    #[test]
    fn memory_capacity_is_at_most_the_units_and_recent_inputs_are_recalled() {
        let r = reservoir(0.95, 1.0, 2);
        let mc = memory_capacity(&r, 0, 60, 3000, 1).unwrap();
        assert_eq!(mc.by_delay.len(), 60);
        assert!(mc.total <= 100.0, "{}", mc.total);
        assert!(mc.by_delay[0] > 0.9, "MC(1) = {}", mc.by_delay[0]);
        assert!(mc.by_delay[59] < 0.2, "MC(60) = {}", mc.by_delay[59]);
        // The same seed, the same figure.
        assert_eq!(memory_capacity(&r, 0, 60, 3000, 1).unwrap(), mc);
        assert!(memory_capacity(&r, 2, 10, 3000, 1).is_err());
        assert!(memory_capacity(&r, 0, 10, 200, 1).is_err());
    }
}
