/**
 * The worker owns the ESN session: the page sends typed requests (`protocol.ts`) and
 * receives a snapshot of the session's state after each one, so the page never blocks.
 */
import { initEsn, Session, Simulation } from './wasm';
import type {
  BaselineKind,
  Channel,
  ColumnMapping,
  Envelope,
  Evaluation,
  FaultKindInfo,
  FaultKindName,
  FileSummary,
  InitValue,
  Limits,
  LiveFrame,
  Response,
  RidgeReadout,
  RlsReadout,
  Snapshot,
  TeachData,
  TrainConfig,
  TrainOptions,
  ViewData,
} from './protocol';

let session: Session | null = null;
/** The snapshot last sent: a live tick changes nothing in it, so it is sent again as is. */
let lastSnapshot: Snapshot | null = null;

/** The live robot: the simulator and where the model's targets are in its rows. */
let live: { sim: Simulation; slope: number; targetCols: number[]; targetNames: string[] } | null = null;

function liveStart(s: Session, slope: number, seed: number): void {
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
}

function liveStop(): void {
  live?.sim.free();
  live = null;
}

function liveTick(s: Session, samples: number, faults: [number, FaultKindName][]): LiveFrame {
  if (!live) throw new Error('the live robot is not running');
  let row: Float64Array = new Float64Array(0);
  let estimate: Float64Array = new Float64Array(0);
  for (let k = 0; k < samples; k++) {
    row = live.sim.tick();
    estimate = s.liveStep(row, faults);
  }
  const actual = Float64Array.from(live.targetCols, (c) => (c >= 0 ? (row[c] ?? NaN) : NaN));
  return { t: row[0] ?? 0, slope: live.slope, pose: live.sim.pose(), targetNames: live.targetNames, actual, estimate };
}

function post(msg: Response, transfer: Transferable[] = []): void {
  (self as unknown as Worker).postMessage(msg, transfer);
}

function snapshot(s: Session): Snapshot {
  const { config, options } = s.config() as { config: TrainConfig; options: TrainOptions };
  let inputNames: string[] | null = null;
  let targetNames: string[] | null = null;
  let evaluation: Evaluation | null = null;
  try {
    inputNames = s.inputNames() as string[];
    targetNames = s.targetNames() as string[];
    evaluation = s.evaluation() as Evaluation;
  } catch {
    // Not trained yet: the snapshot says so with nulls.
  }
  const files = s.files() as FileSummary[];
  const names = [...new Set([...files.flatMap((f) => f.columns), ...(inputNames ?? []), ...(targetNames ?? [])])];
  const classified = Session.classifyColumns(names) as Channel[];
  const channels: Record<string, Channel> = {};
  names.forEach((n, i) => (channels[n] = classified[i] ?? { leg: null, joint: null }));
  const tick = Simulation.tickColumns() as string[];
  const liveMissing = inputNames?.find((n) => !tick.includes(n)) ?? null;
  return {
    liveMissing,
    files,
    mapping: s.mapping() as ColumnMapping,
    config,
    options,
    inputNames,
    targetNames,
    evaluation,
    channels,
  };
}

function view(s: Session, file: string, ev: Evaluation | null): ViewData {
  const names = s.targetNames() as string[];
  const predicted = names.map((_, i) => s.series(file, i, true));
  const actual = names.map((_, i) => s.series(file, i, false));
  const fitted = s.baselines() as [BaselineKind, number][];
  const firLags = fitted.find(([k]) => k === 'fir')?.[1] ?? 0;
  const fir = firLags > 0 ? names.map((_, i) => s.baselineSeries(file, i, 'fir')) : null;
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
  const scoredFrom = ev?.files.find((f) => f.name === file)?.scored_from ?? 0;
  // The y-range the terrain plot needs: the class targets with a margin, and all of the
  // raw and filtered output after the washout (a fault drives it far past the targets; the
  // start-up from a zero state before the washout is not output worth scaling to).
  let lo = -0.3;
  let hi = 1.3;
  const { config } = s.config() as { config: TrainConfig };
  for (const series of terrain?.slice(0, 2) ?? [])
    for (const v of series.subarray(config.reservoir.washout))
      if (Number.isFinite(v)) {
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
  return { file, time, targetNames: names, predicted, actual, fir, firLags, terrain, terrainRange: [lo, hi], scoredFrom };
}

function teach(s: Session, file: string, count: number): TeachData {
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
  let states: Float64Array = new Float64Array(0);
  const from = config.reservoir.washout;
  try {
    states = s.states(file, from, count);
  } catch {
    // Untrained: eigenvalues only.
  }
  return { eigRe, eigIm, spectralRadius: radius, states, units, statesFrom: from };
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

self.onmessage = async (e: MessageEvent<Envelope>) => {
  const { id, request: r } = e.data;
  try {
    if (r.kind === 'init') {
      const build = await initEsn(r.wasmUrls);
      session = new Session();
      lastSnapshot = snapshot(session);
      const value: InitValue = { build, limits: Session.limits() as Limits, faultKinds: Session.faultKinds() as FaultKindInfo[], readoutDefaults: Session.readoutDefaults() as [RlsReadout, RidgeReadout] };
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
        value = s.loadCsv(r.name, new Uint8Array(r.bytes));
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
        value = { ms: performance.now() - t0 };
        break;
      }
      case 'setFaults':
        s.setFaults(r.faults);
        break;
      case 'view':
        snap = snapshot(s);
        value = view(s, r.file, snap.evaluation);
        break;
      case 'teach':
        value = teach(s, r.file, r.count);
        break;
      case 'exportModel':
        value = s.exportModel();
        break;
      case 'importModel':
        s.importModel(r.name, r.text);
        break;
      case 'liveStart':
        liveStart(s, r.slope, r.seed);
        break;
      case 'liveTick':
        value = liveTick(s, r.samples, r.faults);
        snap = lastSnapshot; // 20 ticks a second: no re-summarising of files and scores
        break;
      case 'liveStop':
        liveStop();
        break;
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
