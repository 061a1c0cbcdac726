/**
 * The page's one store: the state every panel reads (`app`), what the page keeps so that a
 * fresh worker can be rebuilt (`kept`), the one channel to the worker (`send`, `run`), and
 * the events through which a change reaches every view of it (`on`, `publish`).
 *
 * State flows one way: a panel changes the worker's state by a request, then publishes what
 * changed (`modelChanged`, `redraw`, …); every panel that shows it has subscribed. Panels
 * import this module and the UI helpers, never each other (`make lint` runs
 * `madge --circular` on `www/src`).
 */
import { Cancelled, EsnClient, WorkerRestarted } from './client';
import type { Channel, ColumnMapping, FaultKindInfo, FaultKindName, Kind, Replies, Request, RequestOf, RidgeReadout, RlsReadout, Snapshot, TrainConfig, TrainOptions, ViewData } from './messages';
import { faultWindows, liveFaults, type FaultToggles } from './logic';
import type { Learn } from './learn';
import { makeWorker, wasmUrls } from 'virtual:echoleg-assets';
import { EventBus, type Handler } from './events';
import { $ } from './ui';

/** Why the model's views must follow it. */
export type ModelCause =
  /** Training finished: the broken sensors are applied to the new model, the fields keep queued edits. */
  | 'trained'
  /** A model file was loaded: no leg is broken, the fields show its parameters. */
  | 'imported'
  /** A request was cancelled: the worker was rebuilt from the kept state, with no leg broken. */
  | 'cancelled'
  /** Another dataset is active: its model, fields and files, with no leg broken. */
  | 'dataset'
  /** The broken sensors changed (`app.toggles`): they are applied, the plots and scores follow. */
  | 'faults'
  /** A file was removed: its plots and scores go. */
  | 'files';

/** The store's events and what each carries. Handlers run one after another, in the order they subscribed (the order `index.ts` wires the panels), each awaited. */
export interface StoreEvents {
  /** The model, its faults or its files changed; every view of the model refreshes (the panels' redraw follows). */
  model: ModelCause;
  /** The snapshot changed: every panel draws what it holds. */
  redraw: Snapshot;
  /** A model is about to be replaced, or the worker was rebuilt: what runs on the old one (the live robot) stops. */
  leaving: void;
  /** The file shown in the plots changed (its name; '' before any training). */
  view: string;
  /** A control asked for a training with the fields as they are. */
  trainRequested: void;
  /** A step that held the page busy finished: a Train queued meanwhile may run. */
  idle: void;
  /** Files to load as if dropped on the page (a recording of the robot link). */
  addFiles: File[];
}

const bus = new EventBus<StoreEvents>();

/** Subscribes `f` to event `k`; handlers run in the order they subscribed. */
export function on<K extends keyof StoreEvents>(k: K, f: Handler<StoreEvents, K>): void {
  bus.on(k, f);
}

/** Publishes event `k`: each subscriber runs in turn, one that asks the worker awaited before the next. */
export function publish<K extends keyof StoreEvents>(k: K, payload: StoreEvents[K]): Promise<void> {
  return bus.publish(k, payload);
}

let revision = 0;

/** Every panel draws the snapshot; `data-revision` on the body counts the redraws (tests, and screen readers via #status, can tell a new state is drawn). */
export function redraw(): void {
  const s = app.snap;
  if (!s) return;
  document.body.dataset.revision = String(++revision);
  // A panel draws what it holds and asks the worker nothing: every one has drawn on return.
  bus.publishSync('redraw', s);
}

/** The model (or its faults, or its files) changed for `cause`: every view of it follows, then the panels redraw. */
export async function modelChanged(cause: ModelCause): Promise<void> {
  await publish('model', cause);
  redraw();
}

/** Everything the panels share. */
export interface AppState {
  /** The worker's state after the last request: the datasets, and the active one's files, mapping, parameters and model. */
  snap: Snapshot | null;
  /** The series of the file shown in the GRF and terrain plots. */
  view: ViewData | null;
  /** The legs whose sensors are broken, and how. */
  toggles: FaultToggles;
  /** The sample from which the broken sensors read wrong. */
  faultStart: number;
  /** A request is running. */
  busy: boolean;
  /** Set once the default data are loaded: until then Train is queued, not dropped. */
  ready: boolean;
  /** A Train asked for while busy or before ready: run once, with the fields as they are then. */
  trainQueued: boolean;
  /** A mapping suggested for a newly loaded file, shown until the user applies one. */
  pendingMapping: ColumnMapping | null;
  /** Set by Cancel while files load: the files not yet loaded are skipped. */
  loadCancelled: boolean;
  /** The core's fault kinds (`Workbench.faultKinds`), the default first; filled at start. */
  faultKinds: FaultKindInfo[];
  /** The core's readout of each rule at its defaults (`Workbench.readoutDefaults`), filled at start. */
  readoutDefaults: [RlsReadout, RidgeReadout] | null;
  /** The core's defaults (Table 1), from the fresh session's first snapshot. */
  table1: { config: TrainConfig; options: TrainOptions } | null;
  /** The inputs the page maps by default (the 8 Hip2 + Knee torques of the default data). */
  defaultInputs: string[];
  /** The default dataset's id and its files' names, as loaded at start: lesson texts that quote its figures say so elsewhere. */
  defaultData: { id: number; files: string[] } | null;
  /** The Learn view, made once the core has said its lessons' sizes. */
  learn: Learn | null;
  /** The sample the playback cursor is at, or null while the playback is stopped. */
  playhead: number | null;
}

/** The page's state; see `AppState`. */
export const app: AppState = {
  snap: null,
  view: null,
  toggles: {},
  faultStart: 0,
  busy: false,
  ready: false,
  trainQueued: false,
  pendingMapping: null,
  loadCancelled: false,
  faultKinds: [],
  readoutDefaults: null,
  table1: null,
  defaultInputs: [],
  defaultData: null,
  learn: null,
  playhead: null,
};

/** What the page keeps of one dataset, so a fresh worker can rebuild it after Cancel. */
export interface KeptDataset {
  /** Each loaded log's bytes, by the name it was loaded under (a file's `source`). */
  bytes: Map<string, ArrayBuffer>;
  /** Runs removed from a log of several runs, by name, with their log: loading the log again brings them back. */
  removed: Map<string, string>;
  model: string | null;
  /** The name the page gave it, if any. */
  name: string | null;
  /** Its files' roles and terrains, mapping and parameters, as its last snapshot said. */
  state: Pick<Snapshot, 'files' | 'mapping' | 'config' | 'options'> | null;
}

/** Everything the page keeps, by dataset id. */
export const kept = new Map<number, KeptDataset>();

/** The page's record of dataset `id`, made on first use. */
export function keptOf(id: number): KeptDataset {
  let k = kept.get(id);
  if (!k) {
    k = { bytes: new Map(), removed: new Map(), model: null, name: null, state: null };
    kept.set(id, k);
  }
  return k;
}

/** Marks the page busy or idle; `data-busy` on the body says whether work is running or queued. */
export function setBusy(b: boolean): void {
  app.busy = b;
  document.body.dataset.busy = String(app.busy || app.trainQueued);
}

/** The worker's handle; after a Cancel or a trap it replays `replay()` into a fresh worker. */
export const client = new EsnClient(makeWorker, wasmUrls, replay);

/** Says `text` in the status line (a polite live region). */
export function status(text: string): void {
  $('status').textContent = text;
}

/** Shows `message` in the error bar, or hides it (null). */
export function showError(message: string | null): void {
  $('error-text').textContent = message ?? '';
  $('error-message').hidden = message === null;
}

/** Runs `f`; an error is shown under `what` and gives undefined, a Cancel gives undefined silently. */
export async function run<T>(what: string, f: () => Promise<T>): Promise<T | undefined> {
  try {
    const v = await f();
    return v;
  } catch (e) {
    if (e instanceof Cancelled) return undefined;
    if (e instanceof WorkerRestarted) {
      // The new worker has no live robot; the rest of the state was replayed.
      void publish('leaving', undefined);
      status('The ESN worker was restarted; your files, parameters and model are restored.');
    }
    showError(`${what}: ${e instanceof Error ? e.message : String(e)}`);
    return undefined;
  }
}

/** The core's fault kind named `name`, or its default (a select only holds the core's names). */
export function kindNamed(name: string): FaultKindName {
  const k = app.faultKinds.find((f) => f.name === name) ?? app.faultKinds.find((f) => f.default);
  return k?.name ?? 'zero';
}

/** [model input, what it reads] for every broken sensor under the current toggles: what the live robot and the robot link apply. */
export function brokenInputs(): [number, FaultKindName][] {
  if (!app.snap?.inputNames) return [];
  return liveFaults(faultWindows(app.snap.inputNames, channelOf, app.toggles, 0, 1), kindNamed(''));
}

/** The leg and joint of a name, from the core's classifier (carried by the snapshot). */
export function channelOf(name: string): Channel {
  return app.snap?.channels[name] ?? { leg: null, joint: null };
}

/** Sends a request; its snapshot becomes `app.snap` and the active dataset's kept state. */
export async function send<K extends Kind>(r: RequestOf<K>, progress?: (f: number) => void): Promise<Replies[K]> {
  const { snapshot, value } = await client.send<K>(r, progress);
  app.snap = snapshot;
  const { files, mapping, config, options } = snapshot;
  keptOf(snapshot.dataset).state = { files, mapping, config, options };
  return value;
}

/** The requests that rebuild every dataset in a fresh worker: each one's files load into it (the core groups them by columns again), then its settings and model; the active one last. */
export function replay(): Request[] {
  const out: Request[] = [];
  if (!app.snap) return out;
  for (const d of app.snap.datasets) {
    const k = kept.get(d.id);
    const state = k?.state;
    if (!k || !state || state.files.length === 0) continue;
    // A log of several runs is loaded once; it gives back every run, so the removed ones
    // are removed again.
    const loaded = new Set<string>();
    for (const f of state.files) {
      const b = k.bytes.get(f.source);
      if (!b) continue;
      if (!loaded.has(f.source)) out.push({ kind: 'load', name: f.source, bytes: b.slice(0) });
      loaded.add(f.source);
      out.push({ kind: 'setFile', name: f.name, role: f.role, terrain: f.terrain });
    }
    for (const [name, source] of k.removed) if (loaded.has(source)) out.push({ kind: 'remove', name });
    if (k.name) out.push({ kind: 'renameDataset', id: d.id, name: k.name });
    out.push({ kind: 'setMapping', mapping: state.mapping });
    out.push({ kind: 'setConfig', config: state.config, options: state.options });
    if (k.model) out.push({ kind: 'importModel', name: 'previous model', text: k.model });
  }
  out.push({ kind: 'selectDataset', id: app.snap.dataset });
  return out;
}
