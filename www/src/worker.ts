/**
 * The worker owns the ESN session: the page sends typed requests (`messages.ts`) and
 * receives a snapshot of the session's state after each one, so the page never blocks.
 */
import { initEsn, Workbench, Simulation, wasmBytes } from './wasm';
import { LinkSocket, SerialFeed } from './link-socket';
import type {
  BaselineKind,
  LiveStatus,
  LinkPlan,
  BetaCurveData,
  BetaWeightsData,
  EchoData,
  FaultLessonData,
  FaultPair,
  CDownload,
  Grid,
  Leg,
  Kind,
  LessonSizes,
  MemoryData,
  Replies,
  UpdateData,
  Channel,
  Loaded,
  Envelope,
  Evaluation,
  FaultKindInfo,
  FaultKindName,
  InitValue,
  Limits,
  LiveFrame,
  Response,
  RidgeReadout,
  RlsReadout,
  RobotBody,
  Snapshot,
  TeachData,
  TrainConfig,
  TrainOptions,
  ViewData,
} from './messages';

let session: Workbench | null = null;
/** The lessons' figure sizes, read from the core once. */
let sizes: LessonSizes | null = null;

function lessonSizes(): LessonSizes {
  if (!sizes) throw new Error('the ESN module is not loaded yet');
  return sizes;
}
/** The snapshot last sent: a live tick changes nothing in it, so it is sent again as is. */
let lastSnapshot: Snapshot | null = null;

/** The robot link's socket, while connected. */
let linkSocket: LinkSocket | null = null;
/** A serial link's feed, while reading. */
let serialFeed: SerialFeed | null = null;

/** The live robot: the simulator and where the model's targets are in its rows. */
let live: { sim: Simulation; slope: number; targetCols: number[]; targetNames: string[] } | null = null;

function liveStart(s: Workbench, slope: number, seed: number): RobotBody {
  liveStop();
  const columns = Simulation.tickColumns() as string[];
  const sim = new Simulation(slope, BigInt(seed));
  try {
    s.liveStart(columns);
  } catch (e) {
    sim.free();
    throw e;
  }
  const targetNames = s.targetNames() as string[];
  live = { sim, slope, targetNames, targetCols: targetNames.map((n) => columns.indexOf(n)) };
  const [length = 0, height = 0, width = 0, footRadius = 0] = sim.body();
  return { trunk: [length, height, width], footRadius };
}

function liveStop(): void {
  live?.sim.free();
  live = null;
}

function liveTick(s: Workbench, samples: number, faults: [number, FaultKindName][]): LiveFrame {
  if (!live) throw new Error('the live robot is not running');
  let row: Float64Array = new Float64Array(0);
  let estimate: Float64Array = new Float64Array(0);
  for (let k = 0; k < samples; k++) {
    row = live.sim.tick();
    estimate = s.liveStep(row, faults);
  }
  const actual = Float64Array.from(live.targetCols, (c) => (c >= 0 ? (row[c] ?? NaN) : NaN));
  const baselines = (s.liveBaselines() as [BaselineKind, number[]][]).map(([kind, v]) => ({ kind, estimate: Float64Array.from(v) }));
  const status = s.liveStatus() as LiveStatus;
  return { t: row[0] ?? 0, slope: live.slope, pose: live.sim.pose(), pose3d: live.sim.pose3d(), targetNames: live.targetNames, actual, estimate, baselines, status };
}

function post(msg: Response, transfer: Transferable[] = []): void {
  (self as unknown as Worker).postMessage(msg, transfer);
}

/** The worker's state as the core reports it (`Workbench::snapshot`). */
function snapshot(s: Workbench): Snapshot {
  return s.snapshot() as Snapshot;
}

function view(s: Workbench, file: string, ev: Evaluation | null): ViewData {
  const names = s.targetNames() as string[];
  const predicted = names.map((_, i) => s.series(file, i, true));
  const actual = names.map((_, i) => s.series(file, i, false));
  const fitted = s.baselines() as [BaselineKind, number][];
  const firLags = fitted.find(([k]) => k === 'fir')?.[1] ?? 0;
  const fir = firLags > 0 ? names.map((_, i) => s.baselineSeries(file, i, 'fir')) : null;
  const statics = fitted.some(([k]) => k === 'physics_gated') ? names.map((_, i) => s.baselineSeries(file, i, 'physics_gated')) : null;
  const n = actual[0]?.length ?? 0;
  const { options } = s.config() as { options: TrainOptions };
  const time = new Float64Array(n);
  for (let i = 0; i < n; i++) time[i] = i / options.sample_rate;
  let terrain: Float64Array[] | null = null;
  try {
    terrain = [0, 1, 2, 3].map((k) => s.terrainSeries(file, k));
  } catch {
    terrain = null; // no terrain readout
  }
  const result = ev?.files.find((f) => f.name === file);
  const scoredFrom = result?.scored_from ?? 0;
  const terrainFrom = terrain ? Math.min(n, result?.terrain_scored_from ?? 0) : 0;
  const terrainTrained: [number, number] | null = terrainFrom > 0 ? [0, terrainFrom / options.sample_rate] : null;
  // The y-range the terrain plot needs: the class targets with a margin, and all of the
  // raw and filtered output after the warm-up (a fault drives it far past the targets; the
  // start-up from a zero state before the washout is not output worth scaling to; a
  // primed file has none).
  let lo = -0.3;
  let hi = 1.3;
  const { config } = s.config() as { config: TrainConfig };
  for (const series of terrain?.slice(0, 2) ?? [])
    for (const v of series.subarray(result?.warm_up_lost ?? config.reservoir.washout))
      if (Number.isFinite(v)) {
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
  const warmUp = Math.min(n, result?.warm_up_lost ?? 0);
  const outOfRange = s.outOfRangeSpans(file);
  return { file, time, targetNames: names, predicted, actual, fir, firLags, statics, terrain, terrainRange: [lo, hi], scoredFrom, warmUp, outOfRange, terrainTrained };
}

function teach(s: Workbench, file: string, count: number): TeachData {
  const ev = s.eigenvalues();
  const m = ev.length / 2;
  const eigRe = new Float64Array(m);
  const eigIm = new Float64Array(m);
  let radius = 0;
  for (let i = 0; i < m; i++) {
    eigRe[i] = ev[2 * i] ?? 0;
    eigIm[i] = ev[2 * i + 1] ?? 0;
    radius = Math.max(radius, Math.hypot(eigRe[i] ?? 0, eigIm[i] ?? 0));
  }
  const { config } = s.config() as { config: TrainConfig };
  const units = config.reservoir.units;
  let deviation: Float64Array = new Float64Array(0);
  let order: number[] = [];
  let scale = 1;
  const from = config.reservoir.washout;
  try {
    const v = s.rhythmView(file, from, count) as { order: number[]; deviation: number[]; scale: number };
    deviation = Float64Array.from(v.deviation);
    order = v.order;
    scale = v.scale;
  } catch {
    // Untrained: eigenvalues only.
  }
  const { options } = s.config() as { options: TrainOptions };
  return { eigRe, eigIm, spectralRadius: radius, deviation, scale, units, statesFrom: from, order, rate: options.sample_rate };
}

/** The column `c` of a T × width row-major matrix. */
function column(m: Float64Array, width: number, c: number): Float64Array {
  const t = Math.floor(m.length / Math.max(1, width));
  const out = new Float64Array(t);
  for (let i = 0; i < t; i++) out[i] = m[i * width + c] ?? NaN;
  return out;
}

function seconds(n: number, from: number, rate: number): Float64Array {
  return Float64Array.from({ length: n }, (_, i) => (from + i) / rate);
}

function lessonUpdate(s: Workbench, file: string, count: number, units: number[], leakRate: number): UpdateData {
  const { config, options } = s.config() as { config: TrainConfig; options: TrainOptions };
  const from = config.reservoir.washout;
  const inputNames = s.inputNames() as string[];
  const x = s.inputs(file, from, count);
  const states = s.statesAtLeak(file, leakRate, from, count);
  const n = config.reservoir.units;
  const t = Math.floor(states.length / n);
  return {
    time: seconds(t, from, options.sample_rate),
    inputNames,
    inputs: inputNames.map((_, c) => column(x, inputNames.length, c)),
    units,
    traces: units.map((u) => column(states, n, u)),
    stepChange: Workbench.meanStepChange(states, n),
  };
}

function lessonEcho(s: Workbench, file: string, spectralRadius: number, leakRate: number, seed: number): EchoData {
  const { options } = s.config() as { options: TrainOptions };
  const distance = s.echoDistance(file, spectralRadius, leakRate, lessonSizes().echo_steps, seed);
  return { time: seconds(distance.length, 0, options.sample_rate), distance };
}

function lessonMemory(s: Workbench, file: string, spectralRadius: number, leakRate: number, channel: number): MemoryData {
  const { config, options } = s.config() as { config: TrainConfig; options: TrainOptions };
  // The impulse comes after the washout, on a reservoir the torques already drive.
  const at = config.reservoir.washout;
  const impulse = s.impulseResponse(file, spectralRadius, leakRate, channel, at, at + lessonSizes().impulse_steps);
  const mc = s.memoryCapacity(spectralRadius, leakRate, channel, lessonSizes().memory_delays, lessonSizes().memory_steps, 1) as { by_delay: number[]; total: number };
  return {
    impulseTime: seconds(impulse.length, 0, options.sample_rate),
    impulse,
    delay: Float64Array.from(mc.by_delay, (_, k) => k + 1),
    capacity: Float64Array.from(mc.by_delay),
    total: mc.total,
    units: config.reservoir.units,
    inputName: (s.inputNames() as string[])[channel] ?? `input ${channel}`,
  };
}

function betaCurve(s: Workbench, betas: number[]): BetaCurveData {
  const c = s.betaCurve(Float64Array.from(betas)) as { beta: number[]; train_nmse: number[]; test_nmse: number[] };
  return { beta: Float64Array.from(c.beta), train: Float64Array.from(c.train_nmse), test: Float64Array.from(c.test_nmse) };
}

function betaWeights(s: Workbench, beta: number): BetaWeightsData {
  const targetNames = s.targetNames() as string[];
  const w = s.betaWeights(beta);
  const f = Math.floor(w.length / Math.max(1, targetNames.length));
  const { config } = s.config() as { config: TrainConfig };
  // One scale for every β (the core's: the largest weight at the slider's least β), so the
  // bars visibly shrink as β grows; 5 % of room.
  const largest = s.betaWeightScale();
  const top = largest > 0 ? largest * 1.05 : 1;
  return {
    beta,
    feature: Float64Array.from({ length: f }, (_, i) => i),
    targetNames,
    weights: targetNames.map((_, o) => w.slice(o * f, (o + 1) * f)),
    units: config.reservoir.units,
    range: [-top, top],
  };
}

function lessonFaults(s: Workbench, file: string, leg: Leg, start: number, end: number): FaultLessonData {
  const inputs = s.inputNames() as string[];
  const targets = s.targetNames() as string[];
  const inCh = Workbench.classifyColumns(inputs) as Channel[];
  const tCh = Workbench.classifyColumns(targets) as Channel[];
  // The paper's faults: the leg's Hip2 and Knee sensors.
  const channels = inputs.flatMap((_, i) => (inCh[i]?.leg === leg && (inCh[i]?.joint === 'hip2' || inCh[i]?.joint === 'knee') ? [i] : []));
  const target = tCh.findIndex((c) => c.leg === leg);
  if (channels.length === 0 || target < 0) throw new Error(`the model has no ${leg} Hip2/Knee inputs or no ${leg} target`);
  const p = s.faultPair(file, Uint32Array.from(channels), target, start, end) as FaultPair;
  const { options } = s.config() as { options: TrainOptions };
  const rate = options.sample_rate;
  // The fault and as long again on each side.
  const span = end - start;
  const a = Math.max(0, start - span);
  const b = Math.min(p.truth.length, end + span);
  return {
    time: seconds(b - a, a, rate),
    truth: Float64Array.from(p.truth.slice(a, b)),
    plain: Float64Array.from(p.plain.slice(a, b)),
    trained: Float64Array.from(p.trained.slice(a, b)),
    fir: Float64Array.from(p.fir.slice(a, b)),
    plainNmse: p.plain_nmse,
    trainedNmse: p.trained_nmse,
    firNmse: p.fir_nmse,
    plainFirNmse: p.plain_fir_nmse,
    fault: [start / rate, end / rate],
    broken: channels.map((c) => inputs[c] ?? ''),
    target: targets[target] ?? '',
  };
}

/** A reply's value, checked against the request kind's entry in `Replies`. */
function reply<K extends Kind>(_kind: K, v: Replies[K]): Replies[K] {
  return v;
}

function buffers(v: unknown): Transferable[] {
  const out: Transferable[] = [];
  const walk = (x: unknown): void => {
    if (x instanceof Float64Array) out.push(x.buffer);
    else if (Array.isArray(x)) x.forEach(walk);
    else if (x && typeof x === 'object') Object.values(x).forEach(walk);
  };
  walk(v);
  return out;
}

// The module's memory, for a look from the browser's console (and the end-to-end tests):
// a hostile file must leave it where it was.
(self as unknown as { echolegWasmBytes: () => number }).echolegWasmBytes = wasmBytes;

self.onmessage = async (e: MessageEvent<Envelope>) => {
  const { id, request: r } = e.data;
  try {
    if (r.kind === 'init') {
      const build = await initEsn(r.wasmUrls);
      session = new Workbench();
      lastSnapshot = snapshot(session);
      const lessons = Workbench.lessonSizes() as LessonSizes;
      sizes = lessons;
      const value: InitValue = {
        build,
        limits: Workbench.limits() as Limits,
        faultKinds: Workbench.faultKinds() as FaultKindInfo[],
        readoutDefaults: Workbench.readoutDefaults() as [RlsReadout, RidgeReadout],
        lessonSizes: lessons,
      };
      post({ kind: 'ok', id, snapshot: lastSnapshot, value });
      return;
    }
    const s = session;
    if (!s) throw new Error('the ESN module is not loaded yet');
    let value: unknown;
    // Taken once per request: scoring every file is the costly part of a snapshot.
    let snap: Snapshot | null = null;
    switch (r.kind) {
      case 'checkSize':
        s.checkSize(r.name, r.size);
        snap = lastSnapshot; // nothing changed
        break;
      case 'checkModelSize':
        s.checkModelSize(r.name, r.size);
        snap = lastSnapshot;
        break;
      case 'load':
        value = reply(r.kind, s.loadLog(r.name, new Uint8Array(r.bytes)) as Loaded);
        break;
      case 'selectDataset':
        liveStop(); // the live robot runs the model of the dataset it started with
        s.selectDataset(r.id);
        break;
      case 'renameDataset':
        s.renameDataset(r.id, r.name);
        break;
      case 'remove':
        s.removeFile(r.name);
        break;
      case 'setFile':
        s.setFile(r.name, r.role, r.terrain ?? undefined);
        break;
      case 'setMapping':
        s.setMapping(r.mapping);
        break;
      case 'setConfig':
        s.setConfig(r.config, r.options);
        break;
      case 'train': {
        const t0 = performance.now();
        s.train((fraction: number) => {
          post({ kind: 'progress', id, fraction });
          return true;
        });
        value = reply(r.kind, { ms: performance.now() - t0 });
        break;
      }
      case 'setFaults':
        s.setFaults(r.faults);
        break;
      case 'view':
        snap = snapshot(s);
        value = reply(r.kind, view(s, r.file, snap.evaluation));
        break;
      case 'teach':
        value = reply(r.kind, teach(s, r.file, r.count));
        break;
      case 'exportModel':
        value = reply(r.kind, s.exportModel());
        break;
      case 'exportC':
        value = reply(r.kind, s.exportC() as CDownload);
        break;
      case 'importModel':
        s.importModel(r.name, r.text);
        break;
      case 'liveStart':
        value = reply(r.kind, liveStart(s, r.slope, r.seed));
        break;
      case 'liveTick':
        value = reply(r.kind, liveTick(s, r.samples, r.faults));
        snap = lastSnapshot; // 20 ticks a second: no re-summarising of files and scores
        break;
      case 'liveStop':
        liveStop();
        break;
      case 'linkConnect': {
        linkSocket?.close();
        serialFeed?.close(null);
        serialFeed = null;
        const plan = s.linkStart() as LinkPlan;
        linkSocket = new LinkSocket(s, r.url, plan, r.faults, (notice) => post({ kind: 'notice', notice }, notice.type === 'update' ? buffers(notice.batch.window) : []));
        value = reply(r.kind, plan);
        snap = lastSnapshot;
        break;
      }
      case 'serialStart': {
        linkSocket?.close();
        linkSocket = null;
        serialFeed?.close(null);
        const plan = s.serialStart(r.name) as LinkPlan;
        serialFeed = new SerialFeed(s, r.faults, (notice) => post({ kind: 'notice', notice }, notice.type === 'update' ? buffers(notice.batch.window) : []));
        value = reply(r.kind, plan);
        snap = lastSnapshot;
        break;
      }
      case 'serialText':
        serialFeed?.text(r.text);
        snap = lastSnapshot;
        break;
      case 'serialEnd':
        serialFeed?.close(r.reason);
        serialFeed = null;
        snap = lastSnapshot;
        break;
      case 'linkFaults':
        linkSocket?.setFaults(r.faults);
        serialFeed?.setFaults(r.faults);
        snap = lastSnapshot;
        break;
      case 'linkPublish': {
        const frame = s.linkPublish(r.on);
        if (frame) linkSocket?.send(frame);
        snap = lastSnapshot;
        break;
      }
      case 'linkDisconnect':
        value = reply(r.kind, linkSocket !== null || serialFeed !== null);
        serialFeed?.close('closed by you');
        serialFeed = null;
        linkSocket?.close();
        snap = lastSnapshot;
        break;
      case 'linkRecord':
        s.linkRecord();
        snap = lastSnapshot;
        break;
      case 'linkRecordingMcap': {
        const bytes = s.linkRecordingMcap();
        value = reply(r.kind, bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer);
        snap = lastSnapshot;
        break;
      }
      case 'linkRecording':
        value = reply(r.kind, s.linkRecording());
        snap = lastSnapshot;
        break;
      case 'linkStop':
        linkSocket?.close();
        linkSocket = null;
        serialFeed?.close(null);
        serialFeed = null;
        s.linkStop();
        snap = lastSnapshot;
        break;
      case 'lessonUpdate':
        value = reply(r.kind, lessonUpdate(s, r.file, r.count, r.units, r.leakRate));
        snap = lastSnapshot; // a lesson's figure changes nothing in the session
        break;
      case 'lessonEcho':
        value = reply(r.kind, lessonEcho(s, r.file, r.spectralRadius, r.leakRate, r.seed));
        snap = lastSnapshot;
        break;
      case 'lessonMemory':
        value = reply(r.kind, lessonMemory(s, r.file, r.spectralRadius, r.leakRate, r.channel));
        snap = lastSnapshot;
        break;
      case 'betaCurve':
        value = reply(r.kind, betaCurve(s, r.betas));
        snap = lastSnapshot;
        break;
      case 'betaWeights':
        value = reply(r.kind, betaWeights(s, r.beta));
        snap = lastSnapshot;
        break;
      case 'lessonFaults':
        value = reply(r.kind, lessonFaults(s, r.file, r.leg, r.start, r.end));
        snap = lastSnapshot;
        break;
      case 'tuneData': {
        const data = s.tuneData(r.grid) as { grid: Grid };
        const g = data.grid;
        value = reply(r.kind, { data, grid: g, trials: Workbench.trialCount(g) });
        snap = lastSnapshot;
        break;
      }
      case 'sweepBaseline':
        value = reply(r.kind, s.tuneFirNmse());
        break;
      case 'sweepCells': {
        const cells = Workbench.sweepCells(r.grid, r.scores);
        let best = -1;
        let filled = 0;
        let [lo, hi] = [Infinity, -Infinity];
        cells.forEach((v, i) => {
          if (!Number.isFinite(v)) return;
          filled++;
          [lo, hi] = [Math.min(lo, v), Math.max(hi, v)];
          if (best < 0 || v < (cells[best] ?? Infinity)) best = i;
        });
        value = reply(r.kind, { cells, best, filled, range: filled > 0 ? [lo, hi] : [0, 1] });
        snap = lastSnapshot;
        break;
      }
    }
    lastSnapshot = snap ?? snapshot(s);
    post({ kind: 'ok', id, snapshot: lastSnapshot, value }, buffers(value));
  } catch (err) {
    const message = err instanceof Error ? err.message : String(err);
    // A trap (out of memory, a panic) leaves the instance unusable: every later call would
    // fail with "recursive use of an object". The page replaces this worker.
    const fatal = err instanceof WebAssembly.RuntimeError || message.includes('recursive use of an object');
    if (fatal) session = null;
    // The core's errors carry their variant (`Error::kind` in src/error.rs).
    const errorKind = err instanceof Error && 'kind' in err && typeof err.kind === 'string' ? err.kind : null;
    post({ kind: 'error', id, message, fatal, errorKind });
  }
};
