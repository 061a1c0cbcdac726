// Generated from the Rust types by `ts-rs` (src/app/typescript.rs); do not edit.
// `ECHOLEG_BLESS=1 cargo test --test suite typescript` rewrites it.

/**
 * A leg of a quadruped.
 */
export type Leg = "FL" | "FR" | "HL" | "HR";

/**
 * A joint of a leg.
 */
export type Joint = "hip1" | "hip2" | "knee";

/**
 * The leg and joint a column name refers to, each if recognised.
 */
export type Channel = { 
/**
 * The leg, if the name says.
 */
leg: Leg | null, 
/**
 * The joint, if the name says.
 */
joint: Joint | null, };

/**
 * How the columns `names` spell each leg and joint they name: the page labels legs and
 * joints so (a Unitree log's hind right leg is `RR`, its knee `calf`), the first column of
 * each deciding. A leg's short token is shown in capitals (`rr`: `RR`), as are ANYmal's
 * joint acronyms (`KFE`); words as they are (`front left`, `calf`, `hip`); what no column
 * names keeps echoleg's name.
 */
export type Spelling = { 
/**
 * Each leg's label, FL, FR, HL, HR (echoleg's order).
 */
legs: [string, string, string, string], 
/**
 * Each joint's label, Hip1, Hip2, Knee.
 */
joints: [string, string, string], };

/**
 * A channel the server advertised, and whether echoleg reads it.
 */
export type ChannelInfo = { 
/**
 * The server's channel id.
 */
id: number, 
/**
 * The topic.
 */
topic: string, 
/**
 * The message type (`sensor_msgs/msg/JointState`).
 */
schema_name: string, 
/**
 * The message encoding (`cdr` for ROS 2).
 */
encoding: string, 
/**
 * Why echoleg does not read it (a type it does not know, another encoding, a schema
 * that does not parse); absent where it reads it.
 */
unread?: string, };

/**
 * What a text frame said.
 */
export type LinkEvent = { "kind": "serverInfo", 
/**
 * The server's name.
 */
name: string, 
/**
 * Whether the server takes client messages.
 */
publish: boolean, } | { "kind": "channels", 
/**
 * Every channel known, with whether it is read.
 */
channels: Array<ChannelInfo>, } | { "kind": "status", 
/**
 * Its level.
 */
level: number, 
/**
 * Its text.
 */
message: string, } | { "kind": "ignored", 
/**
 * The `op`.
 */
op: string, };

/**
 * What a link has done since it started: the page's status.
 */
export type LinkCounts = { 
/**
 * Rows stepped.
 */
rows: number, 
/**
 * Rows made with a quiet input's last value held.
 */
late_rows: number, 
/**
 * Samples dropped (older than their column's last, or past a column's history).
 */
dropped: number, 
/**
 * Frames refused (a truncated frame, a message that does not decode, …).
 */
errors: number, 
/**
 * Messages published back.
 */
published: number, };

/**
 * One target's scores over the last [`WINDOW_SECONDS`] (null where the stream carries no
 * measured force, or it is constant).
 */
export type WindowScore = { 
/**
 * Pearson's r of estimate and measured force.
 */
r: number | null, 
/**
 * RMSE in the target's own units.
 */
rmse: number | null, 
/**
 * Rows with a measured force in the window.
 */
samples: number, };

/**
 * The latency from a message's arrival on the page to its estimate back on the page,
 * over the last [`LATENCIES`] rows.
 */
export type LinkLatency = { 
/**
 * Median (ms).
 */
p50_ms: number, 
/**
 * 99th percentile (ms).
 */
p99_ms: number, 
/**
 * The largest (ms).
 */
max_ms: number, 
/**
 * Rows measured.
 */
rows: number, };

/**
 * What a batch of binary frames did.
 */
export type LinkUpdate = { 
/**
 * Rows the batch completed.
 */
rows: number, 
/**
 * For each of those rows, the index (in the batch) of the frame that completed it: the
 * page times each row's latency from that frame's arrival.
 */
completed_by: Array<number>, 
/**
 * The last row, `[t, outputs…, measured targets…]` (none before the first).
 */
last: number[] | null, 
/**
 * Each target's scores over the window.
 */
scores: Array<WindowScore>, 
/**
 * The latency the page reported, once it has.
 */
latency: LinkLatency | null, 
/**
 * What the link has done since it started.
 */
counts: LinkCounts, 
/**
 * The first few frames this batch refused, each naming what and where.
 */
errors: Array<string>, 
/**
 * Rows recorded, while recording.
 */
recorded: number | null, };

/**
 * What the page shows of a link before any data: the columns and the topics it would
 * publish.
 */
export type LinkPlan = { 
/**
 * The model's inputs, which every row needs.
 */
inputs: Array<string>, 
/**
 * The model's targets: the measured forces, where the stream carries them.
 */
targets: Array<string>, 
/**
 * The topic each target's estimate is published on, then the terrain's (if trained).
 */
topics: Array<string>, 
/**
 * The window's length (s).
 */
window_seconds: number, 
/**
 * The WebSocket subprotocol to ask the server for.
 */
subprotocol: string, };

/**
 * Terrain classes and their readout targets.
 */
export type Terrain = "downhill" | "flat" | "uphill";

/**
 * What a loaded file is used for.
 */
export type Role = "train" | "test" | "validation" | "off";

/**
 * Which columns are inputs, which are targets, which (if any) holds the terrain label.
 * Entries are column names or globs (`*_knee_tau`), case-insensitive.
 */
export type ColumnMapping = { 
/**
 * Input columns.
 */
inputs: Array<string>, 
/**
 * Target columns.
 */
targets: Array<string>, 
/**
 * Terrain label column.
 */
terrain: string | null, };

/**
 * What the page shows of a loaded file.
 */
export type FileSummary = { 
/**
 * File name.
 */
name: string, 
/**
 * Data rows.
 */
rows: number, 
/**
 * Header.
 */
columns: Array<string>, 
/**
 * Which columns hold numbers.
 */
numeric: Array<boolean>, 
/**
 * Role.
 */
role: Role, 
/**
 * Whole-file terrain, if set.
 */
terrain: Terrain | null, 
/**
 * A mapping suggested from this file's header.
 */
suggested: ColumnMapping, 
/**
 * Whether the session's mapping finds all its input and target columns here.
 */
fits_mapping: boolean, 
/**
 * What the reader skipped and why (comment lines, a units row), a sentence each.
 */
notes: Array<string>, 
/**
 * The log file it came from: its own name, or for one run of a log of several the
 * log's ([`Table::source`]).
 */
source: string, };

/**
 * How the two connectivity numbers of [`ReservoirParams`] are read.
 *
 * The paper's text calls the 20 % "the probability of connections from the input to the
 * network"; the authors' `ESNetwork` code treats "sparsity" as the percentage of
 * connections that are *absent* (`rand() % 100 >= sparsity` keeps a weight). The two
 * readings agree for the recurrent 50 % and differ for the input 20 % (20 % vs 80 % of
 * input weights present). echoleg's default is [`SparsityConvention::Connectivity`], the
 * paper's own words.
 */
export type SparsityConvention = "connectivity" | "sparsity";

/**
 * Hyperparameters of an echo state network reservoir.
 *
 * | Name | Default | Meaning | Range |
 * |---|---|---|---|
 * | `units` | 100 | reservoir neurons N | 1 ..= 4000 |
 * | `leak_rate` | 0.3 | λ in x(n) = λ·tanh(·) + (1−λ)·x(n−1) | [1e-6, 1] |
 * | `spectral_radius` | 0.95 | largest eigenvalue modulus of W after scaling | (0, 10] |
 * | `input_scaling` | 1.0 | W_in entries uniform in ±input_scaling | (0, 100] |
 * | `input_connectivity` | 0.2 | input → reservoir density, read per `sparsity_convention` | [0, 1] |
 * | `recurrent_connectivity` | 0.5 | reservoir → reservoir density, read per `sparsity_convention` | [0, 1] |
 * | `sparsity_convention` | `connectivity` | how the two densities above are read | `connectivity`, `sparsity` |
 * | `bias_range` | 0.001 | fixed per-neuron bias uniform in ±bias_range (Table 1's "noise bias") | [0, 10] |
 * | `state_noise` | 0.0 | uniform noise in ±state_noise added inside tanh every step | [0, 1] |
 * | `washout` | 100 | samples at the start of each sequence left out of training and scores | 0 ..= 100 000 |
 * | `seed` | 42 | seeds W_in, W, the bias and the noise stream | any u64 |
 */
export type ReservoirParams = { 
/**
 * Reservoir neurons N.
 */
units: number, 
/**
 * Leak rate λ of eq. (1).
 */
leak_rate: number, 
/**
 * Target spectral radius of W.
 */
spectral_radius: number, 
/**
 * Scale of the input weights.
 */
input_scaling: number, 
/**
 * Input density (see [`SparsityConvention`]).
 */
input_connectivity: number, 
/**
 * Recurrent density (see [`SparsityConvention`]).
 */
recurrent_connectivity: number, 
/**
 * How the densities are read.
 */
sparsity_convention: SparsityConvention, 
/**
 * Half-width of the fixed per-neuron bias.
 */
bias_range: number, 
/**
 * Half-width of the per-step state noise (0 = none).
 */
state_noise: number, 
/**
 * Samples dropped at the start of each sequence.
 */
washout: number, 
/**
 * Seed of every random draw of the reservoir.
 */
seed: number, };

/**
 * An RLS readout's JSON: forgetting factor λ, initial P = δI.
 */
export type RlsReadout = { kind: 'rls', 
/**
 * Forgetting factor λ.
 */
forgetting: number, 
/**
 * Initial inverse-correlation scale δ.
 */
delta: number, 
/**
 * Learn a bias term.
 */
bias: boolean, 
/**
 * Also use the raw inputs as readout features.
 */
direct_inputs: boolean, };

/**
 * A ridge readout's JSON: β on the weights.
 */
export type RidgeReadout = { kind: 'ridge', 
/**
 * Regularisation β.
 */
ridge: number, 
/**
 * Learn a bias term.
 */
bias: boolean, 
/**
 * Also use the raw inputs as readout features.
 */
direct_inputs: boolean, };

/**
 * [`ReadoutParams`]' JSON as TypeScript reads it (the generated `www/src/core.ts`): one
 * shape per rule, each with only its own parameters. Never built: the wire form above is
 * what serde writes, and the shapes test holds the two to each other.
 */
export type ReadoutParams = RlsReadout | RidgeReadout;

/**
 * How columns are scaled.
 */
export type Scaling = "min_max" | "z_score";

/**
 * A causal Butterworth low-pass applied to every input of a model before it is
 * normalised: in training, testing, the live robot, `echoleg predict` and the exported C
 * alike, each run's filter starting at the steady state of its first sample. The paper's
 * real robot filters its motor currents so (§3.2: 5th order, 1.5 Hz). Recorded in the
 * model file (`config.input_filter`); absent, the inputs are used as logged.
 *
 * | Name | Default | Meaning | Range |
 * |---|---|---|---|
 * | `order` | 5 | filter order (§3.2) | 1 ..= 8 |
 * | `cutoff_hz` | 1.5 | −3 dB frequency, Hz (§3.2) | above 0, below half the sample rate |
 * | `sample_rate_hz` | 20 | the rate the inputs are sampled at, Hz (the logs', the controller's) | above 0, at most [`crate::limits::SAMPLE_RATE_MAX`] |
 */
export type InputFilter = { 
/**
 * Filter order.
 */
order: number, 
/**
 * Cutoff (−3 dB), Hz.
 */
cutoff_hz: number, 
/**
 * Sample rate of the inputs, Hz.
 */
sample_rate_hz: number, };

/**
 * How each run (a log, or one run of a log) starts.
 *
 * | Name | Meaning |
 * |---|---|
 * | `auto` (default) | `washout` where it takes at most a quarter of the run, `replay` where it would take more |
 * | `washout` | the first `washout` samples of each run are stepped but neither learned nor scored (Table 1) |
 * | `replay` | the run's opening gait cycle is played into the reservoir until `washout` steps have run; every sample is learned and scored |
 *
 * Replay is offline only: on the robot the reservoir runs on from its start, and
 * `predict` and the C step start from a zero state as the robot does.
 */
export type WarmUp = "auto" | "washout" | "replay";

/**
 * A leg's two sagittal segments, m.
 */
export type LegGeometry = { 
/**
 * Hip-to-knee length.
 */
thigh: number, 
/**
 * Knee-to-contact length.
 */
shank: number, };

/**
 * The static model of a log's robot: its geometry and how its joints count.
 */
export type Statics = { 
/**
 * The legs' segments.
 */
geometry: LegGeometry, 
/**
 * Whether the geometry was fitted on the training rows (else given).
 */
fitted: boolean, 
/**
 * +1 where the Knee's angle and torque count the way the Hip2's do (the simulator's
 * convention), −1 the other way.
 */
knee_axis: number, 
/**
 * −1 where the logged torque is the reaction (so τ = −Jᵀ F).
 */
torque_sign: number, };

/**
 * Everything that decides a trained model apart from the data.
 */
export type TrainConfig = { 
/**
 * Reservoir hyperparameters.
 */
reservoir: ReservoirParams, 
/**
 * Readout hyperparameters.
 */
readout: ReadoutParams, 
/**
 * Input and target scaling (min–max to [0, 1] as in the paper).
 */
scaling: Scaling, 
/**
 * A causal low-pass on every input before it is scaled (none: the inputs as logged).
 */
input_filter: InputFilter | null, 
/**
 * How each run starts: its washout dropped, or its opening cycle replayed first
 * ([`WarmUp`]; model files before it read `auto`, which drops the washout of every
 * run at least four washouts long, as they did).
 */
warm_up: WarmUp, 
/**
 * The legs' segments the physics baseline reads the joints with (none: fitted on the
 * training rows, [`super::physics`]).
 */
leg_lengths?: LegGeometry, };

/**
 * What a failed channel reads.
 */
export type FaultKind = "zero" | "minimum" | "frozen" | "noisy" | "missing";

/**
 * A fault kind as the page and the CLI list it.
 */
export type FaultKindInfo = { 
/**
 * The kind; its JSON is [`FaultKind::name`].
 */
name: FaultKind, 
/**
 * [`FaultKind::meaning`].
 */
meaning: string, 
/**
 * Whether it is the default.
 */
default: boolean, };

/**
 * How a training run sets the leak rate and the direct inputs.
 */
export type Method = "validated" | "as_given";

/**
 * Training options beyond the hyperparameters.
 */
export type TrainOptions = { 
/**
 * Fraction of each training file (and of each labelled file, for the terrain
 * readout) used for training.
 */
split: number, 
/**
 * Inject the paper's fault schedule into the training inputs.
 */
train_with_faults: boolean, 
/**
 * Fault period (samples).
 */
fault_period: number, 
/**
 * Fault length (samples).
 */
fault_length: number, 
/**
 * What the training faults read.
 */
fault_kind: FaultKind, 
/**
 * Terrain classification window (samples).
 */
terrain_window: number, 
/**
 * Sampling rate of the logs (Hz), for the terrain filter.
 */
sample_rate: number, 
/**
 * Whether training chooses the leak rate and direct inputs on validation rows
 * (echoleg's default) or takes them from the configuration (the paper's network).
 */
method: Method, };

/**
 * One configuration tried on the validation rows.
 */
export type Candidate = { 
/**
 * Its leak rate.
 */
leak_rate: number, 
/**
 * Whether the normalised inputs were readout features beside the states.
 */
direct_inputs: boolean, 
/**
 * Mean NMSE over targets on the validation rows (normalised units).
 */
nmse: number, };

/**
 * Which rows validated the candidates: named in the output and kept in the model file.
 */
export type Scheme = "tails" | "files" | "leave_one_run_out" | "leave_one_terrain_out";

/**
 * The outcome of [`choose`](super::validation::choose): every candidate in the order
 * tried, and the one kept.
 */
export type Choice = { 
/**
 * Candidates in the order tried.
 */
candidates: Array<Candidate>, 
/**
 * Index of the kept one (least NMSE; the first on a tie).
 */
chosen: number, 
/**
 * Validation rows scored, over all parts.
 */
rows: number, 
/**
 * The FIR baseline's NMSE on the same rows
 * ([`ValidationSplit::fir_nmse`](super::validation::ValidationSplit::fir_nmse)), what
 * the candidates are worth against; absent in model files before it was recorded.
 */
fir_nmse: number | null, 
/**
 * Which rows validated.
 */
scheme: Scheme, 
/**
 * How many times a candidate was trained and scored (1 but for the leave-one-out
 * schemes).
 */
folds: number, };

/**
 * A target's contact trigger, in its own units (newtons for a force).
 */
export type ContactThreshold = { 
/**
 * The measured force is in contact above this.
 */
measured: number, 
/**
 * The estimate enters contact above this …
 */
on: number, 
/**
 * … and leaves it below this.
 */
off: number, };

/**
 * How well the estimate's contact follows the measured force's.
 */
export type ContactScores = { 
/**
 * Share of the samples the estimate calls contact that are.
 */
precision: number, 
/**
 * Share of the contact samples the estimate calls contact.
 */
recall: number, 
/**
 * Harmonic mean of precision and recall.
 */
f1: number, 
/**
 * Mean |estimated − measured| touchdown time over matched touchdowns, ms.
 */
touchdown_ms: number | null, 
/**
 * Mean |estimated − measured| lift-off time over matched lift-offs, ms.
 */
liftoff_ms: number | null, 
/**
 * Measured touchdowns, and how many the estimate matched within
 * [`MATCH_SAMPLES`].
 */
touchdowns: number, 
/**
 * Of them, matched.
 */
matched: number, 
/**
 * The trigger used (original units).
 */
threshold: ContactThreshold, };

/**
 * Scores of one output channel.
 */
export type Scores = { 
/**
 * Channel name.
 */
name: string, 
/**
 * MSE in normalised units.
 */
mse: number, 
/**
 * NMSE (MSE / variance of the truth).
 */
nmse: number, 
/**
 * Pearson R.
 */
pearson_r: number, 
/**
 * RMSE in original units (e.g. newtons).
 */
rmse: number, 
/**
 * The 95th percentile of |estimate − truth| in original units (nearest rank): the
 * error a controller must expect on one sample in twenty.
 */
p95_abs_error: number, 
/**
 * The largest |estimate − truth| in original units.
 */
peak_abs_error: number, 
/**
 * The share of estimates below [`Scores::below_zero_threshold`] when no measured
 * value is below 0: a ground reaction force cannot pull. `None` for a target that does
 * go below 0.
 */
below_zero: number | null, 
/**
 * −[`BELOW_ZERO_MARGIN`] × the largest measured value (original units), under which
 * an estimate of a never-negative target is flagged; `None` as for `below_zero`.
 */
below_zero_threshold: number | null, 
/**
 * Stance and swing from the estimate against the measured force's, where the model
 * has a contact trigger for this target ([`super::contact`]).
 */
contact: ContactScores | null, };

/**
 * Which baseline.
 */
export type BaselineKind = "fir" | "linear" | "static_knee" | "physics" | "physics_gated";

/**
 * One baseline's scores of an [`EvalEntry`]'s rows.
 */
export type BaselineScore = { 
/**
 * Samples of each input the model reads (1: instantaneous).
 */
lags: number, 
/**
 * Mean MSE over targets (normalised units).
 */
mse: number, 
/**
 * Mean NMSE over targets.
 */
nmse: number, 
/**
 * Mean Pearson R over targets.
 */
pearson_r: number, 
/**
 * Per-target scores.
 */
targets: Array<Scores>, 
/**
 * The statics a physics baseline read the joints with: the geometry, given or fitted.
 */
statics?: Statics, };

/**
 * Each baseline's scores; absent where it was not fitted (a static knee model needs a
 * knee torque of every target's leg; the physics baselines each target's leg's Hip2 and
 * Knee torques and angles).
 */
export type BaselineScores = { 
/**
 * Ridge on the inputs and their recent past.
 */
fir?: BaselineScore, 
/**
 * Ridge on the instantaneous inputs.
 */
linear?: BaselineScore, 
/**
 * Each leg's target from its own knee torque.
 */
static_knee?: BaselineScore, 
/**
 * Each leg's vertical force from its joints' statics.
 */
physics?: BaselineScore, 
/**
 * The statics, 0 where its contact trigger says swing.
 */
physics_gated?: BaselineScore, };

/**
 * A terrain readout's accuracy over windows.
 */
export type TerrainScore = { 
/**
 * Share of the windows decided right.
 */
accuracy: number, 
/**
 * Windows of one terrain scored.
 */
windows: number, };

/**
 * Scores of one evaluated sequence (the CLI's `--json` entry).
 */
export type EvalEntry = { 
/**
 * Which data.
 */
name: string, 
/**
 * Scored samples.
 */
samples: number, 
/**
 * Mean MSE over targets (normalised units).
 */
mse: number, 
/**
 * Mean NMSE over targets.
 */
nmse: number, 
/**
 * Mean Pearson R over targets.
 */
pearson_r: number, 
/**
 * Per-target scores (RMSE in original units).
 */
targets: Array<Scores>, 
/**
 * The share of its scored samples with an input beyond the training range by more
 * than [`super::shift::OUT_OF_RANGE_MARGIN`] of it; absent where the model records no
 * training range (model files before version 2).
 */
out_of_range: number | null, 
/**
 * What makes these scores less than they seem (a constant target, scored rows that
 * were also trained on), each one sentence; printed by the CLI, carried by `--json`.
 */
warnings: Array<string>, 
/**
 * The same rows scored by models without a reservoir ([`super::baselines`]), where
 * they were fitted (`echoleg evaluate`).
 */
baselines: BaselineScores, 
/**
 * The terrain readout's accuracy over the log's 100-sample windows after the rows it
 * learned, where it was trained and the log has labels (`echoleg evaluate
 * --terrain`; the page keeps its own per file).
 */
terrain: TerrainScore | null, };

/**
 * Each baseline's terrain accuracy over some windows; absent where it was not fitted.
 */
export type TerrainBaselines = { 
/**
 * Ridge on the inputs and their recent past.
 */
fir?: number, 
/**
 * Ridge on the instantaneous inputs.
 */
linear?: number, };

/**
 * Scores and series of one file after prediction.
 */
export type FileResult = { 
/**
 * File name.
 */
name: string, 
/**
 * First scored sample.
 */
scored_from: number, 
/**
 * Its first samples neither learned nor scored while the reservoir forgot its zero
 * start (the washout; 0 where the file was primed).
 */
warm_up_lost: number, 
/**
 * Where the file was primed instead ([`crate::sensor::warm_up`]): the samples of its
 * opening cycle that were replayed into the reservoir before its first sample.
 */
warm_up_cycle: number | null, 
/**
 * Scores over the scored rows.
 */
scores: EvalEntry, 
/**
 * The terrain readout is scored from this row on; the rows before it are its
 * training part (training fits it there), whatever the file's role: a labelled test
 * file lends it its first `split`. 0 without a terrain readout.
 */
terrain_scored_from: number, 
/**
 * Terrain accuracy over the file's terrain test windows, if any.
 */
terrain_accuracy: number | null, 
/**
 * The terrain baselines' accuracy over the same windows.
 */
terrain_baselines: TerrainBaselines, };

/**
 * A k × k confusion matrix, rows = true class, columns = predicted class.
 */
export type Confusion = { 
/**
 * Class labels.
 */
labels: Array<string>, 
/**
 * Counts, `counts[true][predicted]`.
 */
counts: Array<Array<number>>, };

/**
 * Summary of the last evaluation. The pooled scores are of the test data: every scored
 * row of every file but the validation files (which chose the model), scored per file.
 */
export type Evaluation = { 
/**
 * One entry per file.
 */
files: Array<FileResult>, 
/**
 * Mean Pearson R per target over all scored rows of the test data.
 */
target_r: Array<number>, 
/**
 * Each target's scores over all scored rows of the test data pooled, with its errors
 * in its own units (RMSE, 95th-percentile and peak |error|: newtons for a force).
 */
targets: Array<Scores>, 
/**
 * Mean MSE / NMSE / R over targets and files (weighted by samples).
 */
mse: number, 
/**
 * See `mse`.
 */
nmse: number, 
/**
 * See `mse`.
 */
pearson_r: number, 
/**
 * Terrain confusion over the terrain test windows of the test data.
 */
terrain: Confusion | null, 
/**
 * How the last training chose the leak rate and direct inputs, if it did.
 */
choice: Choice | null, 
/**
 * The terrain baselines' accuracy over the terrain test windows of the test data.
 */
terrain_baselines: TerrainBaselines, 
/**
 * The baselines' scores over all scored rows of the test data, pooled as `mse`, `nmse`
 * and `pearson_r` are.
 */
baselines: BaselineScores, };

/**
 * What the page lists of a dataset.
 */
export type DatasetSummary = { 
/**
 * Stable identifier (the order of creation, from 0).
 */
id: number, 
/**
 * The user's name for it, or its first file's name without the extension.
 */
name: string, 
/**
 * Loaded files.
 */
files: number, 
/**
 * Whether it holds a trained model.
 */
trained: boolean, 
/**
 * Whether every call but the dataset ones acts on it.
 */
active: boolean, };

/**
 * What the page mirrors after every request: the datasets, and the active one's files,
 * mapping, parameters and model. One call, so the page never assembles it from pieces
 * that could disagree.
 */
export type Snapshot = { 
/**
 * Every dataset, in the order they were made.
 */
datasets: Array<DatasetSummary>, 
/**
 * The active dataset's id.
 */
dataset: number, 
/**
 * The active dataset's files.
 */
files: Array<FileSummary>, 
/**
 * Its column mapping.
 */
mapping: ColumnMapping, 
/**
 * Its hyperparameters.
 */
config: TrainConfig, 
/**
 * Its options.
 */
options: TrainOptions, 
/**
 * The trained model's inputs, or null before training.
 */
inputNames: Array<string> | null, 
/**
 * The trained model's targets, or null before training.
 */
targetNames: Array<string> | null, 
/**
 * The model's scores on every file, or null before training.
 */
evaluation: Evaluation | null, 
/**
 * The leg and joint of every name above (files' columns, the model's inputs and targets).
 */
channels: { [key in string]: Channel }, 
/**
 * The first input of the model that the simulated robot does not produce (then the
 * live robot cannot run), or null.
 */
liveMissing: string | null, 
/**
 * How the data name each leg and joint (the model's columns first, then the files'):
 * the page's labels.
 */
spelling: Spelling, };

/**
 * Where a loaded log went.
 */
export type Loaded = { 
/**
 * The file as its dataset's session summarises it.
 */
file: FileSummary, 
/**
 * The dataset that holds it, now the active one.
 */
dataset: number, 
/**
 * Whether its layout started a new dataset.
 */
created: boolean, };

/**
 * Channels `channels` fail over samples `start .. end`.
 */
export type FaultWindow = { 
/**
 * Input column indices.
 */
channels: Array<number>, 
/**
 * First faulty sample.
 */
start: number, 
/**
 * One past the last faulty sample.
 */
end: number, 
/**
 * What the channels read.
 */
kind: FaultKind, 
/**
 * Seed of the noise ([`FaultKind::Noisy`] only).
 */
seed: number, };

/**
 * The last live sample's flags and contact ([`Session::live_status`]).
 */
export type LiveStatus = { 
/**
 * The reservoir is still inside its washout since the live robot started.
 */
warmup: boolean, 
/**
 * An input was beyond the training range by more than 10 % of it.
 */
out_of_range: boolean, 
/**
 * Each target's contact from its estimate (`null`: the target has no trigger).
 */
contact: Array<boolean | null>, 
/**
 * The force above which each target's measured value is in contact (training units).
 */
measured_above: Array<number | null>, };

/**
 * All limits, as the page reads them.
 */
export type Limits = { 
/**
 * [`LOG_BYTES`].
 */
log_bytes: number, 
/**
 * [`MODEL_BYTES`].
 */
model_bytes: number, 
/**
 * [`COLUMNS`].
 */
columns: number, 
/**
 * [`CELLS`].
 */
cells: number, 
/**
 * [`INPUTS`].
 */
inputs: number, 
/**
 * [`TARGETS`].
 */
targets: number, 
/**
 * [`UNITS`].
 */
units: number, 
/**
 * [`STATES`].
 */
states: number, 
/**
 * [`MAGNITUDE`].
 */
magnitude: number, 
/**
 * [`DATASETS`].
 */
datasets: number, };

/**
 * The sizes of the lessons' figures, defined here once and read by the page
 * ([`LessonSizes::DEFAULT`]).
 */
export type LessonSizes = { 
/**
 * The β slider's range, log10 of β.
 */
log10_beta: [number, number], 
/**
 * Steps the echo state property's two copies are driven for (100 s at 20 Hz: the
 * slowest meeting the lesson shows, ρ = 1.6, takes about 50 s).
 */
echo_steps: number, 
/**
 * Steps of white noise the memory capacity is measured on.
 */
memory_steps: number, 
/**
 * Delays k = 1 … K of the memory capacity curve.
 */
memory_delays: number, 
/**
 * Steps of the impulse response (10 s at 20 Hz).
 */
impulse_steps: number, };

/**
 * The fault lesson (the paper's Fig. 4 against its Fig. 5): one target of one file under a
 * sensor fault, estimated by the lab's network trained without faults and with them.
 */
export type FaultPair = { 
/**
 * The measured target over the file, original units.
 */
truth: Array<number>, 
/**
 * The estimate of the network trained without faults.
 */
plain: Array<number>, 
/**
 * The estimate of the network trained with the paper's fault schedule.
 */
trained: Array<number>, 
/**
 * The FIR baseline's estimate, fitted on the fault-trained network's rows (with its
 * training faults): the fair comparison for `trained`.
 */
fir: Array<number>, 
/**
 * NMSE of each over the fault window.
 */
plain_nmse: number, 
/**
 * See `plain_nmse`.
 */
trained_nmse: number, 
/**
 * See `plain_nmse`.
 */
fir_nmse: number, 
/**
 * NMSE over the fault window of the FIR fitted without training faults.
 */
plain_fir_nmse: number, };

/**
 * One file of an export.
 */
export type CFile = { 
/**
 * Its name.
 */
name: string, 
/**
 * Its text.
 */
text: string, };

/**
 * The export as the page downloads it: the files and what the model costs.
 */
export type CDownload = { 
/**
 * `echoleg_model.h`, `echoleg_model.c`, `echoleg_demo.c`.
 */
files: Array<CFile>, 
/**
 * [`CCost::summary`].
 */
summary: string, };

/**
 * The grid searched: every combination of the axes, `seeds` reservoirs each.
 */
export type Grid = { 
/**
 * Spectral radii tried.
 */
spectral_radius: Array<number>, 
/**
 * Leak rates tried.
 */
leak_rate: Array<number>, 
/**
 * Unit counts tried.
 */
units: Array<number>, 
/**
 * Reservoir seeds per point: the configuration's seed and the next ones.
 */
seeds: number, };

/**
 * One point of the grid with one reservoir seed.
 */
export type Trial = { 
/**
 * Spectral radius.
 */
spectral_radius: number, 
/**
 * Leak rate.
 */
leak_rate: number, 
/**
 * Units.
 */
units: number, 
/**
 * Reservoir seed.
 */
seed: number, };

/**
 * One trial and its score.
 */
export type TrialScore = { 
/**
 * Mean NMSE over targets on the validation rows.
 */
validation_nmse: number, 
/**
 * Spectral radius.
 */
spectral_radius: number, 
/**
 * Leak rate.
 */
leak_rate: number, 
/**
 * Units.
 */
units: number, 
/**
 * Reservoir seed.
 */
seed: number, };
