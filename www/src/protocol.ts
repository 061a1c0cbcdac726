/**
 * Types shared by the page and its worker: the core's JSON shapes (as serialised by
 * serde-wasm-bindgen) and the messages between the two threads.
 */

/** A leg of the quadruped, in the canonical order FL, FR, HL, HR. */
export type Leg = 'FL' | 'FR' | 'HL' | 'HR';
/** A joint: Hip1 (ab/adduction), Hip2 (hip pitch), Knee. */
export type Joint = 'hip1' | 'hip2' | 'knee';
/** The leg and joint the core's classifier (`data::legs`) reads in a column name. */
export interface Channel {
  leg: Leg | null;
  joint: Joint | null;
}

/** A terrain class; readout targets 0 / 0.5 / 1. */
export type Terrain = 'downhill' | 'flat' | 'uphill';

/** Which columns feed the reservoir, which are targets, which holds the terrain label. */
export interface ColumnMapping {
  inputs: string[];
  targets: string[];
  terrain: string | null;
}

/** What a file is used for: `train` (first `split` trains, tail held out), `test`, `validation` (chooses the leak rate; scored apart from the test data) or `off` (kept, unused). */
export type Role = 'train' | 'test' | 'validation' | 'off';

/** The core's summary of a loaded log. */
export interface FileSummary {
  name: string;
  rows: number;
  columns: string[];
  numeric: boolean[];
  role: Role;
  terrain: Terrain | null;
  suggested: ColumnMapping;
  fits_mapping: boolean;
  /** What the reader skipped and why (comment lines, a units row), a sentence each. */
  notes: string[];
  /** The log file it came from: its own name, or for one run of a log of several the log's. */
  source: string;
}

/** Reservoir hyperparameters (the core's `ReservoirParams`). */
export interface ReservoirParams {
  units: number;
  leak_rate: number;
  spectral_radius: number;
  input_scaling: number;
  input_connectivity: number;
  recurrent_connectivity: number;
  sparsity_convention: 'connectivity' | 'sparsity';
  bias_range: number;
  state_noise: number;
  washout: number;
  seed: number;
}

/** What every readout has, whatever its rule. */
interface ReadoutCommon {
  bias: boolean;
  direct_inputs: boolean;
}

/** An RLS readout (the core's `Rule::Rls`): forgetting factor λ, initial P = δI. */
export interface RlsReadout extends ReadoutCommon {
  kind: 'rls';
  forgetting: number;
  delta: number;
}

/** A ridge readout (the core's `Rule::Ridge`): β on the weights. */
export interface RidgeReadout extends ReadoutCommon {
  kind: 'ridge';
  ridge: number;
}

/** Readout hyperparameters (the core's `ReadoutParams`): only the rule's own parameters. */
export type ReadoutParams = RlsReadout | RidgeReadout;

/** Everything the core trains with. */
export interface TrainConfig {
  reservoir: ReservoirParams;
  readout: ReadoutParams;
  scaling: 'min_max' | 'z_score';
  /** A causal low-pass on every input before it is scaled; absent or null: none. */
  input_filter?: InputFilter | null;
}

/** The core's `InputFilter`: a Butterworth low-pass of this order and cutoff at the inputs' rate. */
export interface InputFilter {
  order: number;
  cutoff_hz: number;
  sample_rate_hz: number;
}

/** What a broken sensor reads (the core's `FaultKind`). */
export type FaultKindName = 'zero' | 'minimum' | 'frozen' | 'noisy' | 'missing';

/** A fault kind as the core lists it (`FaultKind::catalogue`). */
export interface FaultKindInfo {
  name: FaultKindName;
  /** One line on what it means physically. */
  meaning: string;
  default: boolean;
}

/** Options beyond the hyperparameters. */
export interface TrainOptions {
  split: number;
  train_with_faults: boolean;
  fault_period: number;
  fault_length: number;
  /** What the training faults read. */
  fault_kind: FaultKindName;
  terrain_window: number;
  sample_rate: number;
  /** `validated`: training chooses the leak rate and direct inputs on validation rows (echoleg's default); `as_given`: the configuration's (the paper's network). */
  method: Method;
}

/** How training sets the leak rate and direct inputs (the core's `Method`). */
export type Method = 'validated' | 'as_given';

/** One leak rate and direct-inputs setting tried on the validation rows. */
export interface Candidate {
  leak_rate: number;
  direct_inputs: boolean;
  /** Mean NMSE over targets on the validation rows. */
  nmse: number;
}

/** What the last training tried and kept (the core's `Choice`). */
export interface Choice {
  candidates: Candidate[];
  /** Index of the kept candidate. */
  chosen: number;
  /** Validation rows scored. */
  rows: number;
  /** The FIR baseline's NMSE on the same rows (null in older model files). */
  fir_nmse: number | null;
}

/** Scores of one channel. */
export interface Scores {
  name: string;
  mse: number;
  nmse: number;
  pearson_r: number;
  rmse: number;
  /** Share of estimates below `below_zero_threshold` when no measured value is below 0 (a GRF cannot pull); null otherwise. */
  below_zero: number | null;
  /** −5 % of the measured peak (original units): estimates below it are flagged; null as above. */
  below_zero_threshold: number | null;
}

/** Which baseline (the core's `BaselineKind`). */
export type BaselineKind = 'fir' | 'linear' | 'static_knee';

/** A model without a reservoir scored on the same rows (the core's `BaselineScore`). */
export interface BaselineScore {
  /** Samples of each input it reads (1: instantaneous). */
  lags: number;
  mse: number;
  nmse: number;
  pearson_r: number;
  targets: Scores[];
}

/** Each baseline's scores, where it was fitted (a static knee model needs each target leg's knee torque). */
export interface BaselineScores {
  fir?: BaselineScore;
  linear?: BaselineScore;
  static_knee?: BaselineScore;
}

/** Scores of one file. */
export interface FileResult {
  name: string;
  scored_from: number;
  scores: {
    name: string;
    samples: number;
    mse: number;
    nmse: number;
    pearson_r: number;
    targets: Scores[];
    baselines: BaselineScores;
    /** What makes these scores less than they seem (a constant target, …), a sentence each. */
    warnings: string[];
  };
  /** The terrain readout is scored from this row; the rows before it trained it, whatever the file's role (0: no terrain readout). */
  terrain_scored_from: number;
  terrain_accuracy: number | null;
  /** The terrain baselines' accuracy over the same windows. */
  terrain_baselines: TerrainBaselines;
}

/** Each terrain baseline's accuracy, where it was fitted (the core's `TerrainBaselines`). */
export interface TerrainBaselines {
  fir?: number;
  linear?: number;
}

/** A 3 × 3 confusion matrix, `counts[true][predicted]`. */
export interface Confusion {
  labels: string[];
  counts: number[][];
}

/** The core's evaluation after training or a fault change. */
export interface Evaluation {
  files: FileResult[];
  target_r: number[];
  mse: number;
  nmse: number;
  pearson_r: number;
  terrain: Confusion | null;
  /** How the last training chose the leak rate and direct inputs, or null when they were as given. */
  choice: Choice | null;
  /** The terrain baselines' accuracy over the terrain test windows of all files. */
  terrain_baselines: TerrainBaselines;
  /** The baselines' scores over all scored rows of all files, pooled as the ESN's are. */
  baselines: BaselineScores;
}

/** Input channels `channels` fail over samples `start .. end`. */
export interface FaultWindow {
  channels: number[];
  start: number;
  end: number;
  /** What the channels read; the core's default kind when absent. */
  kind?: FaultKindName;
  /** Seed of the noise (`noisy` only). */
  seed?: number;
}

/** The series the plots draw for one file, in original units. */
export interface ViewData {
  file: string;
  /** Seconds from the file's start. */
  time: Float64Array;
  targetNames: string[];
  predicted: Float64Array[];
  actual: Float64Array[];
  /** The FIR baseline's estimate of each target from the same (faulted) inputs, or null when no FIR was fitted. */
  fir: Float64Array[] | null;
  /** Samples of each input the FIR reads (0 without one). */
  firLags: number;
  /** Raw, filtered, true target, window decision. */
  terrain: Float64Array[] | null;
  /** The terrain plot's y-range: at least −0.3 … 1.3, and all of the raw and filtered output. */
  terrainRange: [number, number];
  scoredFrom: number;
  /** The time span (s) whose samples trained the terrain readout, whatever the file's role; null: none did. */
  terrainTrained: [number, number] | null;
}

/** Teaching data: eigenvalues of W and a slice of reservoir states. */
export interface TeachData {
  eigRe: Float64Array;
  eigIm: Float64Array;
  spectralRadius: number;
  /** T × N states minus each unit's mean over the window, row-major. */
  deviation: Float64Array;
  /** The largest |deviation|: the colour scale's ends. */
  scale: number;
  units: number;
  statesFrom: number;
  /** Units top to bottom: by the phase of their gait-rhythm oscillation (the core's `rhythm_order`). */
  order: number[];
  /** Samples per second. */
  rate: number;
}

/** The sizes of the lessons' figures, from the core (`LessonSizes`). */
export interface LessonSizes {
  /** The β slider's range, log10 of β. */
  log10_beta: [number, number];
  echo_steps: number;
  memory_steps: number;
  memory_delays: number;
  impulse_steps: number;
}

/** The update equation lesson: a few units' states and the torques that drive them. */
export interface UpdateData {
  /** Seconds from the file's start. */
  time: Float64Array;
  inputNames: string[];
  /** Each input's normalised values over `time`. */
  inputs: Float64Array[];
  /** The units shown, 0-based. */
  units: number[];
  /** Each shown unit's state over `time`. */
  traces: Float64Array[];
  /** The mean |x(n) − x(n − 1)| over all units and `time`: how fast the states move. */
  stepChange: number;
}

/** The echo state property lesson: two copies' distance at each step. */
export interface EchoData {
  /** Seconds from the start of the drive. */
  time: Float64Array;
  distance: Float64Array;
}

/** The fading memory lesson: one impulse's effect over time and the memory capacity curve. */
export interface MemoryData {
  /** Seconds after the impulse. */
  impulseTime: Float64Array;
  impulse: Float64Array;
  /** k = 1 … K (samples back). */
  delay: Float64Array;
  /** MC(k). */
  capacity: Float64Array;
  /** Σ MC(k). */
  total: number;
  units: number;
  inputName: string;
}

/** The readout lesson's curve: mean NMSE over targets against β (the core's `BetaCurve`). */
export interface BetaCurveData {
  beta: Float64Array;
  train: Float64Array;
  test: Float64Array;
}

/** The ridge readout at one β: each target's weights over the features. */
export interface BetaWeightsData {
  beta: number;
  /** Feature index 0 … F − 1 (the states, then direct inputs). */
  feature: Float64Array;
  targetNames: string[];
  weights: Float64Array[];
  units: number;
  /** A y-range every target's bars fit in at any β of the slider, symmetric about 0. */
  range: [number, number];
}

/** The fault lesson: one leg's GRF around a fault window, by the plain and the fault-trained network. */
export interface FaultLessonData {
  /** Seconds from the file's start, over the window shown. */
  time: Float64Array;
  truth: Float64Array;
  plain: Float64Array;
  trained: Float64Array;
  /** The FIR baseline trained with the same faults as `trained`. */
  fir: Float64Array;
  /** NMSE of each over the fault window. */
  plainNmse: number;
  trainedNmse: number;
  firNmse: number;
  /** The FIR trained without faults, over the same window. */
  plainFirNmse: number;
  /** The fault window, in seconds. */
  fault: [number, number];
  /** The model inputs that read zero, and the target shown. */
  broken: string[];
  target: string;
}

/** The fault lesson's series as the core returns them (the core's `FaultPair`), original units over the whole file. */
export interface FaultPair {
  truth: number[];
  plain: number[];
  trained: number[];
  /** The FIR baseline fitted on the fault-trained network's rows. */
  fir: number[];
  plain_nmse: number;
  trained_nmse: number;
  fir_nmse: number;
  /** The FIR fitted without training faults. */
  plain_fir_nmse: number;
}

/** The model as C99 for a robot's controller (the core's `CDownload`). */
export interface CDownload {
  /** `echoleg_model.h`, `echoleg_model.c`, `echoleg_demo.c`. */
  files: { name: string; text: string }[];
  /** Its memory and multiply-adds per sample, in a sentence. */
  summary: string;
}

/** The hyperparameter grid (the core's `Grid`). */
export interface Grid {
  spectral_radius: number[];
  leak_rate: number[];
  units: number[];
  seeds: number;
}

/** One trial of the grid and its validation NMSE (the core's `TrialScore`). */
export interface TrialScore {
  spectral_radius: number;
  leak_rate: number;
  units: number;
  seed: number;
  validation_nmse: number;
}

/** What the sweep workers receive: the core's `TuneData`, passed through untouched. */
export interface TuneDataValue {
  /** The core's `TuneData` as serde-wasm-bindgen made it. */
  data: unknown;
  grid: Grid;
  trials: number;
}

/** The heat map's cells: mean validation NMSE over seeds, ρ slowest (NaN: not scored yet). */
export interface SweepCells {
  cells: Float64Array;
  /** Index of the least cell scored so far, or −1. */
  best: number;
  /** Cells scored so far (at least one seed). */
  filled: number;
  /** The least and the largest scored cell: the colour scale's ends. */
  range: [number, number];
}

/** Page → sweep worker. */
export type SweepIn = { kind: 'start'; wasmUrls: WasmUrls; data: unknown } | { kind: 'trial'; index: number };
/** Sweep worker → page. */
export type SweepOut = { kind: 'ready'; trials: number } | { kind: 'score'; index: number; score: TrialScore } | { kind: 'error'; message: string };

/**
 * Where the two builds of the module are: `strict` runs in every browser with SIMD128;
 * `relaxed` (cargo feature `relaxed-simd`, ridge's XᵀX with fused multiply-adds) only
 * where relaxed SIMD is supported, and is absent (`null`) from the single-file build.
 * Both share one JavaScript glue (`pkg/echoleg.js`): they export the same functions.
 */
export interface WasmUrls {
  strict: string;
  relaxed: string | null;
}

/** The core's budgets (`src/limits.rs`), which the page's fields and checks read. */
export interface Limits {
  log_bytes: number;
  model_bytes: number;
  columns: number;
  cells: number;
  inputs: number;
  targets: number;
  units: number;
  states: number;
  magnitude: number;
  datasets: number;
}

/** The value of the `init` reply: the Wasm build that runs, the core's limits and fault kinds. */
export interface InitValue {
  build: 'strict' | 'relaxed';
  limits: Limits;
  faultKinds: FaultKindInfo[];
  /** Each rule at its defaults, RLS first (`Workbench.readoutDefaults`). */
  readoutDefaults: [RlsReadout, RidgeReadout];
  lessonSizes: LessonSizes;
}

/** Each request's fields beyond its kind. */
export interface Requests {
  init: { wasmUrls: WasmUrls };
  checkSize: { name: string; size: number };
  checkModelSize: { name: string; size: number };
  load: { name: string; bytes: ArrayBuffer };
  selectDataset: { id: number };
  renameDataset: { id: number; name: string };
  remove: { name: string };
  setFile: { name: string; role: Role; terrain: Terrain | null };
  setMapping: { mapping: ColumnMapping };
  setConfig: { config: TrainConfig; options: TrainOptions };
  train: {};
  setFaults: { faults: FaultWindow[] };
  view: { file: string };
  teach: { file: string; count: number };
  exportModel: {};
  exportC: {};
  importModel: { name: string; text: string };
  liveStart: { slope: number; seed: number };
  /** `faults`: [model input, what it reads] for every broken sensor. */
  liveTick: { samples: number; faults: [number, FaultKindName][] };
  liveStop: {};
  /** `leakRate`: the lesson's slider; the model's other parameters and draws. */
  lessonUpdate: { file: string; count: number; units: number[]; leakRate: number };
  lessonEcho: { file: string; spectralRadius: number; leakRate: number; seed: number };
  lessonMemory: { file: string; spectralRadius: number; leakRate: number; channel: number };
  betaCurve: { betas: number[] };
  betaWeights: { beta: number };
  /** The training parts and grid for the sweep workers; `grid` as `echoleg tune --grid` ("" = default). */
  tuneData: { grid: string };
  sweepBaseline: {};
  sweepCells: { grid: Grid; scores: TrialScore[] };
  /** Samples `start .. end` of `file`: `leg`'s Hip2 and Knee read zero. */
  lessonFaults: { file: string; leg: Leg; start: number; end: number };
}

/** Page → worker. Every request carries an id (in its envelope); the worker answers with the same id. */
export type Request = { [K in Kind]: RequestOf<K> }[Kind];

/** What each request's reply carries as its value. */
export interface Replies {
  init: InitValue;
  checkSize: undefined;
  checkModelSize: undefined;
  load: Loaded;
  selectDataset: undefined;
  renameDataset: undefined;
  remove: undefined;
  setFile: undefined;
  setMapping: undefined;
  setConfig: undefined;
  train: { ms: number };
  setFaults: undefined;
  view: ViewData;
  teach: TeachData;
  exportModel: string;
  exportC: CDownload;
  importModel: undefined;
  liveStart: RobotBody;
  liveTick: LiveFrame;
  liveStop: undefined;
  lessonUpdate: UpdateData;
  lessonEcho: EchoData;
  lessonMemory: MemoryData;
  betaCurve: BetaCurveData;
  betaWeights: BetaWeightsData;
  tuneData: TuneDataValue;
  /** The FIR baseline's NMSE on the sweep's validation rows. */
  sweepBaseline: number;
  sweepCells: SweepCells;
  lessonFaults: FaultLessonData;
}

/** A request's kind. */
export type Kind = keyof Requests;
/** The request of one kind. */
export type RequestOf<K extends Kind> = { kind: K } & Requests[K];
/** Sends a request of kind K and resolves with its reply's value. */
export type Send = <K extends Kind>(r: RequestOf<K>) => Promise<Replies[K]>;

/** The simulated robot's drawn sizes (m), for the 3D view. */
export interface RobotBody {
  /** Trunk box length (x), height (y) and width (z). */
  trunk: [number, number, number];
  footRadius: number;
}

/** The live robot after a tick: the last simulated sample and the model's estimate. */
export interface LiveFrame {
  /** Simulated time (s). */
  t: number;
  /** Slope (degrees, + uphill). */
  slope: number;
  /** Trunk x, y, pitch, then per leg (FL, FR, HL, HR) hip, knee, foot (x, y), in metres. */
  pose: Float64Array;
  /**
   * The same in 3D: trunk centre (x, y, z), rotation quaternion (x, y, z, w), then per leg
   * hip, knee, foot (x, y, z); x forward, y up from the ground, z to the robot's right.
   */
  pose3d: Float64Array;
  /** The model's target names. */
  targetNames: string[];
  /** Each target's simulated value (NaN if the simulator has no such column). */
  actual: Float64Array;
  /** The ESN's estimate of each target, then the raw terrain output if trained. */
  estimate: Float64Array;
  /** The baselines' estimates of each target from the same (faulted) inputs. */
  baselines: { kind: BaselineKind; estimate: Float64Array }[];
}

/** A dataset: the logs of one robot (one column layout), with their own mapping and model (the core's `DatasetSummary`). */
export interface DatasetSummary {
  id: number;
  /** The user's name for it, or its first file's name without the extension. */
  name: string;
  files: number;
  trained: boolean;
  active: boolean;
}

/** Where a loaded log went (the core's `Loaded`): its dataset, now the active one. */
export interface Loaded {
  file: FileSummary;
  dataset: number;
  /** Whether its column layout started a new dataset. */
  created: boolean;
}

/** The state the page mirrors after every request: the datasets, and the active one's files, mapping, parameters and model. */
export interface Snapshot {
  datasets: DatasetSummary[];
  /** The active dataset's id. */
  dataset: number;
  files: FileSummary[];
  mapping: ColumnMapping;
  config: TrainConfig;
  options: TrainOptions;
  inputNames: string[] | null;
  targetNames: string[] | null;
  evaluation: Evaluation | null;
  /** The leg and joint of every name above (files' columns, the model's inputs and targets). */
  channels: Record<string, Channel>;
  /** The first input of the model that the live simulator does not produce (then Walk cannot run), or null. */
  liveMissing: string | null;
}

/** Worker → page. */
export type Response =
  | { kind: 'ok'; id: number; snapshot: Snapshot; value?: unknown }
  /** `fatal`: the Wasm module trapped, and its instance can no longer be used. */
  | { kind: 'error'; id: number; message: string; fatal: boolean; errorKind: string | null }
  | { kind: 'progress'; id: number; fraction: number };

/** A request with its id. */
export type Envelope = { id: number; request: Request };
