/**
 * Types shared by the page and its worker: the messages between the two threads and the
 * series the worker builds from typed arrays. The core's JSON shapes are generated from
 * the Rust types into `core.ts` (src/app/typescript.rs) and re-exported here.
 */
import type { BaselineKind, CDownload, ColumnMapping, FaultKind, FaultKindInfo, FaultWindow, Grid, Leg, LessonSizes, Limits, LinkEvent, LinkPlan, LinkUpdate, LiveStatus, Loaded, RidgeReadout, RlsReadout, Role, Snapshot, Terrain, TrainConfig, TrainOptions, TrialScore } from './core';

export type * from './core';

/** What a broken sensor reads (the core's `FaultKind`). */
export type FaultKindName = FaultKind;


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
  /** The gated physics baseline's estimate of each target (statics of the log's joint angles and torques, 0 in swing), or null where the log has no joint angles. */
  statics: Float64Array[] | null;
  /** Raw, filtered, true target, window decision. */
  terrain: Float64Array[] | null;
  /** The terrain plot's y-range: at least −0.3 … 1.3, and all of the raw and filtered output. */
  terrainRange: [number, number];
  scoredFrom: number;
  /** Its first samples the warm-up took (neither learned nor scored; 0 where it was primed). */
  warmUp: number;
  /** Stretches of samples with an input beyond the training range: [first, end, first, end, …]. */
  outOfRange: Uint32Array;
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
  /**
   * Connects the worker to a robot's server at `url` for the current model (the core's
   * `Session::link_start`); `faults` as for `liveTick`. The socket lives in the worker:
   * what it hears comes back as `notice` messages.
   */
  linkConnect: { url: string; faults: [number, FaultKindName][] };
  /** A serial link for the current model: the page reads the port and sends its text as `serialText`. */
  serialStart: { name: string; faults: [number, FaultKindName][] };
  /** A piece of the serial stream, in arrival order. */
  serialText: { text: string };
  /** The serial port closed (`reason`): a `closed` notice follows. */
  serialEnd: { reason: string };
  /** The broken sensors the link applies from now on. */
  linkFaults: { faults: [number, FaultKindName][] };
  /** Starts or stops publishing the estimates back. */
  linkPublish: { on: boolean };
  /** Closes the socket (a `closed` notice follows); the link's state stays until `linkStop`. */
  linkDisconnect: {};
  linkRecord: {};
  /** The recording so far as an MCAP bag of the stream's messages (a Foxglove link's). */
  linkRecordingMcap: {};
  /** Ends the recording: its CSV. */
  linkRecording: {};
  /** Ends the link's state in the core. */
  linkStop: {};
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
  linkConnect: LinkPlan;
  serialStart: LinkPlan;
  serialText: undefined;
  serialEnd: undefined;
  linkFaults: undefined;
  linkPublish: undefined;
  /** Whether a socket was open (its `closed` notice follows). */
  linkDisconnect: boolean;
  linkRecord: undefined;
  linkRecordingMcap: ArrayBuffer;
  linkRecording: string;
  linkStop: undefined;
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
  /** The last sample's flags and each target's contact, as the model holds them. */
  status: LiveStatus;
}

/** The robot link's last 10 s and what it has done, sent ten times a second while connected. */
export interface LinkBatch {
  /** Scores, latency and counts (its `rows` and `completed_by` are empty: the rows are counted in `counts`). */
  update: LinkUpdate;
  /** The last 10 s as columns (time, each output's estimate, each target's measured force, the fault flag). */
  window: Float64Array[];
  /** The window's stretches (s) with a sensor broken, from its last column. */
  faultSpans: [number, number][];
  /** Frames refused so far (the core's reason for the last in `lastError`). */
  refused: number;
  lastError: string | null;
  /** Since the last frame came (ms). */
  quietMs: number;
}

/** What the worker's socket to the robot heard, unasked. */
export type LinkNotice =
  | { type: 'opened' }
  /** A text frame of the server's, read by the core. */
  | { type: 'said'; event: LinkEvent }
  | { type: 'update'; batch: LinkBatch }
  | { type: 'closed'; code: number; reason: string };

/** Worker → page. */
export type Response =
  | { kind: 'ok'; id: number; snapshot: Snapshot; value?: unknown }
  /** `fatal`: the Wasm module trapped, and its instance can no longer be used. */
  | { kind: 'error'; id: number; message: string; fatal: boolean; errorKind: string | null }
  | { kind: 'progress'; id: number; fraction: number }
  /** Unasked: the robot link's socket heard something. */
  | { kind: 'notice'; notice: LinkNotice };

/** A request with its id. */
export type Envelope = { id: number; request: Request };
