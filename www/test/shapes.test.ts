/**
 * The page's types of the core's JSON (`src/core.ts`, generated) against what the core writes:
 * `tests/fixtures/shapes.json` holds one example of each shape, kept current by
 * `tests/suite/shapes.rs`. Each list below must name exactly the keys of its type (tsc refuses a
 * missing or an extra one), and this test holds the lists to the core's keys; so a field
 * added, renamed or dropped on either side fails here, naming the shape.
 */
import { describe, expect, it } from 'vitest';
import shapes from '../../tests/fixtures/shapes.json';
import type { BaselineScore, CDownload, BaselineScores, Candidate, Channel, Choice, ColumnMapping, Confusion, DatasetSummary, Evaluation, FaultKindInfo, FaultPair, FaultWindow, FileResult, FileSummary, Grid, InputFilter, LessonSizes, Limits, Loaded, ReservoirParams, RidgeReadout, RlsReadout, Scores, TerrainBaselines, TrainConfig, TrainOptions } from '../src/messages';

/** The keys of `T`, listed as an object of 1s: every key, and no other, or tsc fails. */
function keysOf<T>() {
  return <K extends { [P in keyof T]-?: 1 }>(k: K & Record<Exclude<keyof K, keyof T>, never>): string[] => Object.keys(k).sort();
}

const PAGE: Record<string, string[]> = {
  FileSummary: keysOf<FileSummary>()({ name: 1, rows: 1, columns: 1, numeric: 1, role: 1, terrain: 1, suggested: 1, fits_mapping: 1, notes: 1, source: 1 }),
  ColumnMapping: keysOf<ColumnMapping>()({ inputs: 1, targets: 1, terrain: 1 }),
  TrainConfig: keysOf<TrainConfig>()({ reservoir: 1, readout: 1, scaling: 1, input_filter: 1, warm_up: 1, leg_lengths: 1 }),
  InputFilter: keysOf<InputFilter>()({ order: 1, cutoff_hz: 1, sample_rate_hz: 1 }),
  ReservoirParams: keysOf<ReservoirParams>()({ units: 1, leak_rate: 1, spectral_radius: 1, input_scaling: 1, input_connectivity: 1, recurrent_connectivity: 1, sparsity_convention: 1, bias_range: 1, state_noise: 1, washout: 1, seed: 1 }),
  RlsReadout: keysOf<RlsReadout>()({ kind: 1, forgetting: 1, delta: 1, bias: 1, direct_inputs: 1 }),
  RidgeReadout: keysOf<RidgeReadout>()({ kind: 1, ridge: 1, bias: 1, direct_inputs: 1 }),
  TrainOptions: keysOf<TrainOptions>()({ split: 1, train_with_faults: 1, fault_period: 1, fault_length: 1, fault_kind: 1, terrain_window: 1, sample_rate: 1, method: 1 }),
  Evaluation: keysOf<Evaluation>()({ files: 1, target_r: 1, targets: 1, mse: 1, nmse: 1, pearson_r: 1, terrain: 1, choice: 1, terrain_baselines: 1, baselines: 1 }),
  FileResult: keysOf<FileResult>()({ name: 1, scored_from: 1, warm_up_lost: 1, warm_up_cycle: 1, scores: 1, terrain_scored_from: 1, terrain_accuracy: 1, terrain_baselines: 1 }),
  EvalEntry: keysOf<FileResult['scores']>()({ name: 1, samples: 1, mse: 1, nmse: 1, pearson_r: 1, targets: 1, out_of_range: 1, baselines: 1, warnings: 1, terrain: 1 }),
  Scores: keysOf<Scores>()({ name: 1, mse: 1, nmse: 1, pearson_r: 1, rmse: 1, p95_abs_error: 1, peak_abs_error: 1, below_zero: 1, below_zero_threshold: 1, contact: 1 }),
  BaselineScores: keysOf<BaselineScores>()({ fir: 1, linear: 1, static_knee: 1, physics: 1, physics_gated: 1 }),
  BaselineScore: keysOf<BaselineScore>()({ lags: 1, mse: 1, nmse: 1, pearson_r: 1, targets: 1, statics: 1 }),
  TerrainBaselines: keysOf<TerrainBaselines>()({ fir: 1, linear: 1 }),
  Confusion: keysOf<Confusion>()({ labels: 1, counts: 1 }),
  Choice: keysOf<Choice>()({ candidates: 1, chosen: 1, rows: 1, fir_nmse: 1, scheme: 1, folds: 1 }),
  Candidate: keysOf<Candidate>()({ leak_rate: 1, direct_inputs: 1, nmse: 1 }),
  DatasetSummary: keysOf<DatasetSummary>()({ id: 1, name: 1, files: 1, trained: 1, active: 1 }),
  Loaded: keysOf<Loaded>()({ file: 1, dataset: 1, created: 1 }),
  Limits: keysOf<Limits>()({ log_bytes: 1, model_bytes: 1, columns: 1, cells: 1, inputs: 1, targets: 1, units: 1, states: 1, magnitude: 1, datasets: 1 }),
  FaultKindInfo: keysOf<FaultKindInfo>()({ name: 1, meaning: 1, default: 1 }),
  LessonSizes: keysOf<LessonSizes>()({ log10_beta: 1, echo_steps: 1, memory_steps: 1, memory_delays: 1, impulse_steps: 1 }),
  Channel: keysOf<Channel>()({ leg: 1, joint: 1 }),
  FaultWindow: keysOf<FaultWindow>()({ channels: 1, start: 1, end: 1, kind: 1, seed: 1 }),
  Grid: keysOf<Grid>()({ spectral_radius: 1, leak_rate: 1, units: 1, seeds: 1 }),
  CDownload: keysOf<CDownload>()({ files: 1, summary: 1 }),
  FaultPair: keysOf<FaultPair>()({ truth: 1, plain: 1, trained: 1, fir: 1, plain_nmse: 1, trained_nmse: 1, fir_nmse: 1, plain_fir_nmse: 1 }),
};

const core: Record<string, Record<string, unknown>> = shapes;

describe("the page's types of the core's JSON", () => {
  it('cover every shape of the fixture, and no other', () => {
    expect(Object.keys(PAGE).sort()).toEqual(Object.keys(core).sort());
  });
  for (const [name, keys] of Object.entries(PAGE)) {
    it(`${name} has the core's keys`, () => {
      expect(keys).toEqual(Object.keys(core[name] ?? {}).sort());
    });
  }
});
