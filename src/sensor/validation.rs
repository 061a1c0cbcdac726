//! The validated choice made: training parts cut for validation ([`ValidationSplit`]), each
//! candidate leak rate and direct-inputs setting trained on the rest and scored on them, the
//! least kept ([`choose`]). What it keeps is a [`Choice`].

use super::choice::{CHOICE_LEAKS, Candidate, Choice, Scheme};
use super::pipeline::{SoftSensor, TrainConfig, TrainPart, fit_fir, pooled_scores};
use super::run::{Run, split_point};
use super::warm_up::WarmUpRule;
use crate::data::mapping::Dataset;
use crate::error::{Error, Result};
use crate::paper;

/// The training parts cut for validation: each part's rows after its warm-up up to
/// `train_end` split [`paper::TRAIN_SPLIT`] / rest; parts too short to split train on
/// whole and are not scored. Or, with files of their own for validation
/// ([`ValidationSplit::on_files`]), the parts train whole and those files' rows after
/// their warm-up are the validation rows.
#[derive(Debug, Clone)]
pub struct ValidationSplit<'a> {
    /// The parts as given.
    pub parts: Vec<TrainPart<'a>>,
    /// The same parts ending at their cut: what a candidate trains on.
    pub short: Vec<TrainPart<'a>>,
    /// Where each part's validation rows start (its `train_end` when it has none).
    pub cuts: Vec<usize>,
    /// Validation rows over all parts (or files).
    pub rows: usize,
    /// Files that only validate: scored after their warm-up, never trained on.
    pub held: Vec<&'a Dataset>,
    /// The warm-up before a held file's scored rows.
    pub warm_up: WarmUpRule,
    /// Which rows validate.
    pub scheme: Scheme,
    /// For the leave-one-out schemes, the parts held out together in each fold (each
    /// part's rows after its warm-up validate; the other parts train whole).
    pub folds: Vec<Vec<usize>>,
}

/// At most this many folds: more runs are held out in contiguous groups.
pub const MAX_FOLDS: usize = 10;

impl<'a> ValidationSplit<'a> {
    /// Cuts `parts` after their warm-up (`rule`); no validation rows at all is an error.
    pub fn new(parts: &[TrainPart<'a>], rule: WarmUpRule) -> Result<Self> {
        let washout = rule.washout;
        let mut cuts = Vec::with_capacity(parts.len());
        for p in parts {
            let skip = rule.skipped(p.data.len());
            let learned = p.train_end.saturating_sub(skip);
            let cut = skip + split_point(learned, paper::TRAIN_SPLIT)?;
            // A part whose first rows cannot train keeps all its rows for training.
            cuts.push(if cut > skip && cut < p.train_end {
                cut
            } else {
                p.train_end
            });
        }
        let rows: usize = parts.iter().zip(&cuts).map(|(p, c)| p.train_end - c).sum();
        if rows == 0 {
            let files: Vec<String> = (parts.iter())
                .map(|p| format!("{} ({} rows to train on)", p.data.name, p.train_end))
                .collect();
            // Advice that works: as given trains when every part has rows past the washout;
            // otherwise only a lower washout (or more data) does.
            let trains = parts
                .iter()
                .all(|p| p.train_end > rule.skipped(p.data.len()));
            let shortest = parts.iter().map(|p| p.train_end).min().unwrap_or(0);
            let advice = if trains {
                "Train with the parameters as given (`--method as-given`; on the page, untick \
                 \"Choose leak rate and direct inputs\"), or give a longer training log"
                    .to_string()
            } else {
                format!(
                    "Set the washout to {} or less (`--washout`; the page's Washout field), \
                     which leaves three quarters of each file's training rows to learn and \
                     validate on, or replay each run's opening cycle instead of dropping its \
                     washout (`--warm-up replay`; the page's Warm-up field), or give a longer \
                     training log",
                    shortest / 4
                )
            };
            return Err(Error::NotEnoughData(format!(
                "choosing on validation needs training rows after the washout of {washout} to hold out; none of the training files has them: {}. {advice}",
                crate::limits::list_names(&files)
            )));
        }
        let short = parts
            .iter()
            .zip(&cuts)
            .map(|(p, &cut)| TrainPart {
                train_end: cut,
                ..*p
            })
            .collect();
        Ok(Self {
            parts: parts.to_vec(),
            short,
            cuts,
            rows,
            held: Vec::new(),
            warm_up: rule,
            scheme: Scheme::Tails,
            folds: Vec::new(),
        })
    }

    /// The split the training data call for: with several training runs, one held out at
    /// a time (leave one terrain out where their terrain labels differ, else leave one run
    /// out, in at most [`MAX_FOLDS`] contiguous groups); with one, its tail
    /// ([`ValidationSplit::new`]).
    pub fn auto(parts: &[TrainPart<'a>], rule: WarmUpRule) -> Result<Self> {
        let usable: Vec<usize> = (0..parts.len())
            .filter(|&i| parts[i].train_end > rule.skipped(parts[i].data.len()))
            .collect();
        if usable.len() < 2 {
            return Self::new(parts, rule);
        }
        // Each part's terrain: the most common label of its training rows.
        let terrain = |p: &TrainPart<'_>| -> Option<usize> {
            let labels = p.data.terrain.as_ref()?;
            let rows = rule.skipped(p.data.len())..p.train_end.min(labels.len());
            let mut counts = [0usize; 3];
            for t in &labels[rows] {
                counts[t.index()] += 1;
            }
            (0..3).filter(|&k| counts[k] > 0).max_by_key(|&k| counts[k])
        };
        let terrains: Vec<Option<usize>> = usable.iter().map(|&i| terrain(&parts[i])).collect();
        let mut kinds: Vec<usize> = terrains.iter().flatten().copied().collect();
        kinds.sort_unstable();
        kinds.dedup();
        let (scheme, folds) = if kinds.len() >= 2 && terrains.iter().all(Option::is_some) {
            let folds = kinds
                .iter()
                .map(|k| {
                    (usable.iter().zip(&terrains))
                        .filter(|(_, t)| **t == Some(*k))
                        .map(|(&i, _)| i)
                        .collect()
                })
                .collect();
            (Scheme::LeaveOneTerrainOut, folds)
        } else {
            let k = usable.len().min(MAX_FOLDS);
            let folds = (0..k)
                .map(|f| usable[f * usable.len() / k..(f + 1) * usable.len() / k].to_vec())
                .collect();
            (Scheme::LeaveOneRunOut, folds)
        };
        let rows = usable
            .iter()
            .map(|&i| parts[i].train_end - rule.skipped(parts[i].data.len()))
            .sum();
        Ok(Self {
            parts: parts.to_vec(),
            short: parts.to_vec(),
            cuts: parts.iter().map(|p| p.train_end).collect(),
            rows,
            held: Vec::new(),
            warm_up: rule,
            scheme,
            folds,
        })
    }

    /// The parts train whole; `held`'s rows after their warm-up validate (a file the user
    /// set aside for it). No validation rows at all is an error.
    pub fn on_files(
        parts: &[TrainPart<'a>],
        held: &[&'a Dataset],
        rule: WarmUpRule,
    ) -> Result<Self> {
        let rows: usize = held.iter().map(|d| d.len() - rule.skipped(d.len())).sum();
        if rows == 0 {
            return Err(Error::NotEnoughData(format!(
                "choosing on validation files needs rows after the washout of {}; the {} validation file(s) have none",
                rule.washout,
                held.len()
            )));
        }
        Ok(Self {
            parts: parts.to_vec(),
            short: parts.to_vec(),
            cuts: parts.iter().map(|p| p.train_end).collect(),
            rows,
            held: held.to_vec(),
            warm_up: rule,
            scheme: Scheme::Files,
            folds: Vec::new(),
        })
    }

    /// Trains `config` on the first rows and returns its mean NMSE over targets on the
    /// validation rows (scored with the training faults that fall there; infinite when
    /// no target varies there).
    pub fn nmse(&self, config: &TrainConfig) -> Result<f64> {
        Ok(self.scores(config, false)?.0)
    }

    /// The FIR baseline's mean NMSE over targets on the same validation rows: fitted, as
    /// the baselines beside every score are, on the rows `config` would learn (its
    /// normalisation and training faults), its window chosen inside them. What a cell of a
    /// search must beat to be worth a reservoir.
    pub fn fir_nmse(&self, config: &TrainConfig) -> Result<f64> {
        self.nmse_and_fir(config).map(|(_, fir)| fir)
    }

    /// [`ValidationSplit::nmse`] and [`ValidationSplit::fir_nmse`] from one training.
    pub fn nmse_and_fir(&self, config: &TrainConfig) -> Result<(f64, f64)> {
        let (nmse, fir) = self.scores(config, true)?;
        Ok((nmse, fir.unwrap_or(f64::INFINITY)))
    }

    /// The mean NMSE of `config` trained on the first rows, and the FIR's on the same rows
    /// when `with_fir` (fitted on the rows the network learned).
    fn scores(&self, config: &TrainConfig, with_fir: bool) -> Result<(f64, Option<f64>)> {
        if !self.folds.is_empty() {
            return self.fold_scores(config, with_fir);
        }
        let (mut sensor, runs) = SoftSensor::train_parts(&self.short, config)?;
        let fir = if with_fir {
            let rule = config.warm_up_rule();
            let learned: Vec<(&Run, std::ops::Range<usize>)> = runs
                .iter()
                .zip(&self.short)
                .map(|(r, p)| (r, rule.skipped(p.data.len()).min(p.train_end)..p.train_end))
                .collect();
            Some(fit_fir(&sensor, &learned)?)
        } else {
            None
        };
        let scored = self.validation_runs(&mut sensor, runs)?;
        let nt = sensor.target_names.len();
        let fir_nmse = match fir {
            Some(fir) => {
                let own = scored
                    .iter()
                    .map(|(run, a, b)| Ok((fir.run(run)?, *a, *b)))
                    .collect::<Result<Vec<_>>>()?;
                Some(mean_nmse(&own, nt))
            }
            None => None,
        };
        Ok((mean_nmse(&scored, nt), fir_nmse))
    }

    /// [`ValidationSplit::scores`] of a leave-one-out split: each fold's parts scored by a
    /// model of the other parts (and the FIR fitted on that model's learned rows), the
    /// folds' NMSEs averaged weighted by their rows (each fold has its own scaling).
    fn fold_scores(&self, config: &TrainConfig, with_fir: bool) -> Result<(f64, Option<f64>)> {
        let rule = config.warm_up_rule();
        let (mut esn, mut fir, mut weight) = (0.0, 0.0, 0usize);
        for held in &self.folds {
            let train: Vec<TrainPart<'a>> = (0..self.parts.len())
                .filter(|i| !held.contains(i))
                .map(|i| self.parts[i])
                .collect();
            let (mut sensor, runs) = SoftSensor::train_parts(&train, config)?;
            let mut scored = Vec::with_capacity(held.len());
            for &i in held {
                let p = &self.parts[i];
                let run = sensor.run(p.data, &p.faults_before(p.train_end))?;
                scored.push((run, rule.skipped(p.data.len()), p.train_end));
            }
            let nt = sensor.target_names.len();
            let rows: usize = scored.iter().map(|(_, a, b)| b - a).sum();
            esn += mean_nmse(&scored, nt) * rows as f64;
            if with_fir {
                let learned: Vec<(&Run, std::ops::Range<usize>)> = runs
                    .iter()
                    .zip(&train)
                    .map(|(r, p)| (r, rule.skipped(p.data.len()).min(p.train_end)..p.train_end))
                    .collect();
                let model = fit_fir(&sensor, &learned)?;
                let own = scored
                    .iter()
                    .map(|(run, a, b)| Ok((model.run(run)?, *a, *b)))
                    .collect::<Result<Vec<_>>>()?;
                fir += mean_nmse(&own, nt) * rows as f64;
            }
            weight += rows;
        }
        let w = weight.max(1) as f64;
        Ok((esn / w, with_fir.then_some(fir / w)))
    }

    /// The runs and rows scored on: each held file after its warm-up, each part's rows
    /// from its cut (with the training faults that fall there).
    fn validation_runs(
        &self,
        sensor: &mut SoftSensor,
        runs: Vec<Run>,
    ) -> Result<Vec<(Run, usize, usize)>> {
        let mut scored = Vec::new();
        for d in &self.held {
            scored.push((sensor.run(d, &[])?, self.warm_up.skipped(d.len()), d.len()));
        }
        for ((p, run), &cut) in self.parts.iter().zip(runs).zip(&self.cuts) {
            if cut == p.train_end {
                continue;
            }
            // Training faults reach past the cut: score the rows as training sees them.
            let past_cut = p
                .faults
                .iter()
                .any(|w| w.start < p.train_end && w.end > cut);
            let run = if past_cut {
                sensor.run(p.data, &p.faults_before(p.train_end))?
            } else {
                run
            };
            scored.push((run, cut, p.train_end));
        }
        Ok(scored)
    }
}

/// Mean NMSE over the targets that vary on the scored rows (infinite when none does).
fn mean_nmse(scored: &[(Run, usize, usize)], nt: usize) -> f64 {
    let pooled: Vec<_> = scored.iter().map(|(r, a, b)| (r, *a, *b)).collect();
    pooled_nmse(&pooled, nt)
}

/// What validation promised a model: the chosen candidate's NMSE on the validation rows,
/// else (a model trained as given) the NMSE of its training files' held-out `tails`;
/// `None` where neither is a number. What a test file's NMSE is held against.
pub fn promised_nmse(
    choice: Option<&super::choice::Choice>,
    tails: &[(&Run, usize, usize)],
    nt: usize,
) -> Option<f64> {
    choice
        .and_then(super::choice::Choice::best)
        .map(|b| b.nmse)
        .or_else(|| (!tails.is_empty()).then(|| pooled_nmse(tails, nt)))
        .filter(|v| v.is_finite())
}

/// The mean NMSE over the targets that vary on rows of runs held elsewhere (infinite when
/// none does).
pub fn pooled_nmse(pooled: &[(&Run, usize, usize)], nt: usize) -> f64 {
    let finite: Vec<f64> = pooled_scores(pooled, nt)
        .iter()
        .map(|s| s.1)
        .filter(|v| v.is_finite())
        .collect();
    if finite.is_empty() {
        f64::INFINITY
    } else {
        finite.iter().sum::<f64>() / finite.len() as f64
    }
}

/// Tries each candidate on `parts` ([`ValidationSplit::auto`]), as the FIR baseline's
/// windows are validated. `progress(f)` gets the fraction done and returns false to cancel.
pub fn choose(
    parts: &[TrainPart<'_>],
    config: &TrainConfig,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Choice> {
    choose_on(
        &ValidationSplit::auto(parts, config.warm_up_rule())?,
        config,
        progress,
    )
}

/// Tries each candidate on `split`: [`choose`] on a split made by the caller, e.g. with
/// validation files ([`ValidationSplit::on_files`]).
pub fn choose_on(
    split: &ValidationSplit<'_>,
    config: &TrainConfig,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Choice> {
    let rows = split.rows;
    let total = CHOICE_LEAKS.len() * 2;
    let mut candidates = Vec::with_capacity(total);
    let mut fir_nmse = None;
    for leak_rate in CHOICE_LEAKS {
        for direct_inputs in [false, true] {
            if !progress(candidates.len() as f64 / total as f64) {
                return Err(Error::Cancelled);
            }
            let mut c = config.clone();
            c.reservoir.leak_rate = leak_rate;
            c.readout.direct_inputs = direct_inputs;
            // The FIR reads only the inputs and their scaling, which no candidate changes:
            // fitted once, beside the first.
            let nmse = if fir_nmse.is_none() {
                let (nmse, fir) = split.nmse_and_fir(&c)?;
                fir_nmse = Some(fir);
                nmse
            } else {
                split.nmse(&c)?
            };
            candidates.push(Candidate {
                leak_rate,
                direct_inputs,
                nmse,
            });
        }
    }
    let mut chosen = 0;
    for (i, c) in candidates.iter().enumerate() {
        if c.nmse < candidates[chosen].nmse {
            chosen = i;
        }
    }
    if !candidates[chosen].nmse.is_finite() {
        return Err(Error::NotEnoughData(format!(
            "choosing the leak rate on validation: every target is constant over the {rows} validation rows, so no candidate can be scored: train with the leak rate as given"
        )));
    }
    let fir_nmse = fir_nmse.filter(|v| v.is_finite());
    progress(1.0);
    Ok(Choice {
        candidates,
        chosen,
        rows,
        fir_nmse,
        scheme: split.scheme,
        folds: split.folds.len().max(1),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::mapping::Dataset;

    /// Targets that follow the inputs at once: the direct inputs help, a fast leak does.
    fn follow(t: usize) -> Dataset {
        let mut inputs = Vec::new();
        let mut targets = Vec::new();
        for i in 0..t {
            let s = (i as f64 * 0.29).sin() + 0.3 * (i as f64 * 0.071).cos();
            let c = (i as f64 * 0.53).cos();
            inputs.extend([s, c]);
            targets.push(3.0 * s - c);
        }
        Dataset {
            name: "follow".into(),
            input_names: vec!["a".into(), "b".into()],
            target_names: vec!["y".into()],
            inputs,
            targets,
            terrain: None,
            joints: Vec::new(),
        }
    }

    #[test]
    fn several_runs_are_held_out_one_at_a_time_and_terrains_together() {
        use crate::data::terrain::Terrain;
        let rule = TrainConfig::default().warm_up_rule();
        let runs: Vec<Dataset> = (0..25)
            .map(|k| Dataset {
                name: format!("run {k}"),
                ..follow(600 + k)
            })
            .collect();
        let parts = |n: usize| -> Vec<TrainPart<'_>> {
            runs[..n]
                .iter()
                .map(|d| TrainPart {
                    data: d,
                    train_end: 480,
                    faults: &[],
                })
                .collect()
        };
        // One run: its tail.
        let one = ValidationSplit::auto(&parts(1), rule).unwrap();
        assert_eq!((one.scheme, one.folds.len()), (Scheme::Tails, 0));
        // Three: each held out, its rows after the washout scored whole.
        let three = ValidationSplit::auto(&parts(3), rule).unwrap();
        assert_eq!(three.scheme, Scheme::LeaveOneRunOut);
        assert_eq!(three.folds, [vec![0], vec![1], vec![2]]);
        assert_eq!(three.rows, 3 * (480 - 100));
        // Twenty-five: ten contiguous groups.
        let many = ValidationSplit::auto(&parts(25), rule).unwrap();
        assert_eq!(many.folds.len(), MAX_FOLDS);
        assert_eq!(many.folds.concat(), (0..25).collect::<Vec<_>>());
        // Runs labelled with two terrains: one terrain held out at a time.
        let labelled: Vec<Dataset> = runs[..4]
            .iter()
            .enumerate()
            .map(|(k, d)| Dataset {
                terrain: Some(vec![
                    if k % 2 == 0 {
                        Terrain::Flat
                    } else {
                        Terrain::Uphill
                    };
                    d.len()
                ]),
                ..d.clone()
            })
            .collect();
        let lparts: Vec<TrainPart<'_>> = labelled
            .iter()
            .map(|d| TrainPart {
                data: d,
                train_end: 480,
                faults: &[],
            })
            .collect();
        let split = ValidationSplit::auto(&lparts, rule).unwrap();
        assert_eq!(split.scheme, Scheme::LeaveOneTerrainOut);
        assert_eq!(split.folds, [vec![0, 2], vec![1, 3]]);
        // The choice records the scheme; each candidate's NMSE is over the folds.
        let c = choose_on(&three, &TrainConfig::default(), &mut |_| true).unwrap();
        assert_eq!(
            (c.scheme, c.folds, c.rows),
            (Scheme::LeaveOneRunOut, 3, 1140)
        );
        assert!(c.best().unwrap().nmse < 0.05, "{c:?}");
        assert!(c.fir_nmse.is_some());
    }

    #[test]
    fn the_kept_candidate_has_the_least_validation_nmse() {
        let d = follow(2000);
        let parts = [TrainPart {
            data: &d,
            train_end: 1600,
            faults: &[],
        }];
        let mut calls = 0;
        let choice = choose(&parts, &TrainConfig::default(), &mut |_| {
            calls += 1;
            true
        })
        .unwrap();
        assert_eq!(choice.candidates.len(), 6);
        assert_eq!(calls, 7);
        // Validation is the last 20 % of rows 100 .. 1600.
        assert_eq!(choice.rows, 1500 - 1200);
        let best = choice.best().unwrap();
        assert!(choice.candidates.iter().all(|c| best.nmse <= c.nmse));
        // A linear target of the inputs now: reading them directly must win.
        assert!(best.direct_inputs, "{choice:?}");
        let applied = choice.apply(&TrainConfig::default());
        assert_eq!(applied.reservoir.leak_rate, best.leak_rate);
        assert!(applied.readout.direct_inputs);
        // The FIR fitted beside the first candidate is the FIR of any configuration: it
        // reads only the inputs and their scaling.
        let split = ValidationSplit::new(&parts, TrainConfig::default().warm_up_rule()).unwrap();
        let mut other = TrainConfig::default();
        other.reservoir.leak_rate = 0.9;
        other.reservoir.units = 30;
        assert_eq!(choice.fir_nmse, Some(split.fir_nmse(&other).unwrap()));
    }

    #[test]
    fn table_1s_leak_rate_is_tried_first() {
        let table1 = crate::esn::ReservoirParams::default().leak_rate;
        assert_eq!(CHOICE_LEAKS[0], table1);
    }

    #[test]
    fn cancelling_and_too_few_rows_are_errors() {
        let d = follow(2000);
        let parts = [TrainPart {
            data: &d,
            train_end: 1600,
            faults: &[],
        }];
        let e = choose(&parts, &TrainConfig::default(), &mut |_| false).unwrap_err();
        assert!(matches!(e, Error::Cancelled));
        let tiny = [TrainPart {
            data: &d,
            train_end: 101,
            faults: &[],
        }];
        let e = choose(&tiny, &TrainConfig::default(), &mut |_| true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("as given"), "{e}");
    }
}
