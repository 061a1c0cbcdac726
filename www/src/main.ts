/**
 * Wiring of the page: the controls send requests to the ESN worker through `EsnClient`,
 * and every answer (a snapshot of the session) is drawn. File names and column names are
 * always set as text, never as HTML.
 */
import 'uplot/dist/uPlot.min.css';
import './style.css';
import { dataUrls, makeSweepWorker, makeWorker, wasmUrls } from 'virtual:echoleg-assets';
import { Cancelled, EsnClient, WorkerRestarted } from './client';
import {
  BASELINE_LABELS,
  JOINTS,
  LEGS,
  faultWindows,
  baselineSummary,
  choiceSummary,
  terrainBaselineSummary,
  describeFaults,
  liveFaults,
  fmt,
  gunzip,
  legTargets,
  predictionsCsv,
  decodeShare,
  encodeShare,
  presetConfig,
  presetInputs,
  CONFIG_PRESETS,
  CONFIG_PRESET_NAMES,
  type ConfigPreset,
  type ShareState,
  type FaultToggles,
  type Joint,
  type Leg,
} from './logic';
import type { Channel, ColumnMapping, Evaluation, FaultKindInfo, FaultKindName, Kind, LiveFrame, ReadoutParams, Replies, Request, RequestOf, RidgeReadout, RlsReadout, Role, Scores, Snapshot, Terrain, TrainConfig, TrainOptions, ViewData } from './protocol';
import { COLORS } from './plots/palette';
import { GrfPlots, type Span } from './plots/grf';
import { TerrainPlot } from './plots/terrain';
import { drawEigenvalues, drawStates, stateAt, type StatesView } from './plots/teach';
import { LiveView } from './plots/live-view';
import { Learn, lessonOf } from './learn';
import { renderConfusion } from './confusion';

const $ = <T extends HTMLElement = HTMLElement>(id: string): T => {
  const el = document.getElementById(id);
  if (!el) throw new Error(`missing #${id}`);
  return el as T;
};

/** What the page keeps of one dataset, so a fresh worker can rebuild it after Cancel. */
interface KeptDataset {
  bytes: Map<string, ArrayBuffer>;
  model: string | null;
  /** The name the page gave it, if any. */
  name: string | null;
  /** Its files' roles and terrains, mapping and parameters, as its last snapshot said. */
  state: Pick<Snapshot, 'files' | 'mapping' | 'config' | 'options'> | null;
}

/** Everything the page keeps, by dataset id. */
const kept = new Map<number, KeptDataset>();

/** The page's record of dataset `id`, made on first use. */
function keptOf(id: number): KeptDataset {
  let k = kept.get(id);
  if (!k) {
    k = { bytes: new Map(), model: null, name: null, state: null };
    kept.set(id, k);
  }
  return k;
}

/** The demo dataset's name: the simulated robot's logs the page loads at start. */
const DEMO_NAME = 'Simulated quadruped (demo)';
let snap: Snapshot | null = null;
let view: ViewData | null = null;
let toggles: FaultToggles = {};
let faultStart = 0;
let busy = false;

/** Marks the page busy or idle; `data-busy` on the body says whether work is running or queued. */
function setBusy(b: boolean): void {
  busy = b;
  document.body.dataset.busy = String(busy || trainQueued);
}
/** Set once the default data are loaded: until then Train is queued, not dropped. */
let ready = false;
/** A Train asked for while busy or before ready: run once, with the fields as they are then. */
let trainQueued = false;

const client = new EsnClient(makeWorker, wasmUrls, replay);
const grf = new GrfPlots($('grf-plots'), LEGS);
const terrainPlot = new TerrainPlot($('terrain-plot'));

// ---------- status and errors ----------

function status(text: string): void {
  $('status').textContent = text;
}

function showError(message: string | null): void {
  $('error-text').textContent = message ?? '';
  $('error-message').hidden = message === null;
}

async function run<T>(what: string, f: () => Promise<T>): Promise<T | undefined> {
  try {
    const v = await f();
    return v;
  } catch (e) {
    if (e instanceof Cancelled) return undefined;
    if (e instanceof WorkerRestarted) {
      // The new worker has no live robot; the rest of the state was replayed.
      stopLive();
      status('The ESN worker was restarted; your files, parameters and model are restored.');
    }
    showError(`${what}: ${e instanceof Error ? e.message : String(e)}`);
    return undefined;
  }
}

/** The leg and joint of a name, from the core's classifier (carried by the snapshot). */
function channelOf(name: string): Channel {
  return snap?.channels[name] ?? { leg: null, joint: null };
}

async function send<K extends Kind>(r: RequestOf<K>, progress?: (f: number) => void): Promise<Replies[K]> {
  const { snapshot, value } = await client.send<K>(r, progress);
  snap = snapshot;
  const { files, mapping, config, options } = snapshot;
  keptOf(snapshot.dataset).state = { files, mapping, config, options };
  return value;
}

// ---------- parameters ----------

/** A field of the Train panel; `help` is its tooltip: what it is and what raising it does. */
type Field = { key: string; label: string; part: 'reservoir' | 'readout' | 'options' | 'top'; kind: 'number' | 'select'; options?: string[]; step?: string; min?: string; max?: string; help: string };

const FIELDS: Field[] = [
  { key: 'units', label: 'Units N', part: 'reservoir', kind: 'number', step: '1', min: '1', help: 'Units N: neurons in the reservoir (Table 1: 100). More units, more features for the readout: a better fit, slower training, and overfitting past some size.' },
  { key: 'leak_rate', label: 'Leak rate', part: 'reservoir', kind: 'number', step: '0.05', min: '0.01', max: '1', help: "Leak rate a in eq. 1 (Table 1: 0.3): the share of each step's new tanh state; 1 − a of the old state is kept. Lower = slower, smoother memory; 1 = no leak." },
  { key: 'spectral_radius', label: 'Spectral radius', part: 'reservoir', kind: 'number', step: '0.05', min: '0.01', max: '10', help: 'Spectral radius ρ: W is scaled so its largest |eigenvalue| is ρ (Table 1: 0.95). Higher = longer echoes of past inputs; too high and the state stops depending on the inputs alone (lesson 2).' },
  { key: 'input_scaling', label: 'Input scaling', part: 'reservoir', kind: 'number', step: '0.1', min: '0.01', help: 'Input scaling: W_in is uniform in ± this. Higher drives the tanh units harder (more nonlinear, less memory); lower keeps them near linear.' },
  { key: 'input_connectivity', label: 'Input connectivity', part: 'reservoir', kind: 'number', step: '0.05', min: '0', max: '1', help: "Input connectivity: the share of W_in's entries that are non-zero (Table 1: 20 %)." },
  { key: 'recurrent_connectivity', label: 'Recurrent connectivity', part: 'reservoir', kind: 'number', step: '0.05', min: '0', max: '1', help: "Recurrent connectivity: the share of W's entries that are non-zero (Table 1: 50 %)." },
  { key: 'sparsity_convention', label: 'Density reads as', part: 'reservoir', kind: 'select', options: ['connectivity', 'sparsity'], help: "Whether the two densities above are read as connectivity (the share of non-zero weights, ReservoirPy's convention) or as sparsity (the share of zeros)." },
  { key: 'bias_range', label: 'Bias range (noise bias)', part: 'reservoir', kind: 'number', step: '0.001', min: '0', help: "Bias range: each unit's fixed bias b is uniform in ± this (Table 1's noise bias: 0.001). Larger biases shift the units' operating points." },
  { key: 'state_noise', label: 'State noise', part: 'reservoir', kind: 'number', step: '0.001', min: '0', help: "State noise: uniform noise of this size added to each unit's input every step (a regulariser; 0 by default)." },
  { key: 'washout', label: 'Washout', part: 'reservoir', kind: 'number', step: '1', min: '0', help: 'Washout: samples at the start of each file the readout neither learns nor is scored on, while the state forgets its zero start (Table 1: 100 = 5 s).' },
  { key: 'seed', label: 'Seed', part: 'reservoir', kind: 'number', step: '1', min: '0', help: 'Seed of every random draw (W_in, W, bias, noise): the same seed gives the same model, natively and in the browser.' },
  { key: 'kind', label: 'Readout', part: 'readout', kind: 'select', options: ['rls', 'ridge'], help: "Readout rule: RLS (recursive least squares, the paper's, one pass a sample) or ridge (one solve of the accumulated XᵀX)." },
  { key: 'ridge', label: 'Ridge β', part: 'readout', kind: 'number', step: 'any', min: '0', help: 'Ridge β: the penalty on the squared size of the readout weights. Higher = smaller weights, smoother estimates, more bias (lesson 4).' },
  { key: 'forgetting', label: 'RLS forgetting λ', part: 'readout', kind: 'number', step: '0.001', min: '0.9', max: '1', help: "RLS forgetting factor λ: 1 remembers every sample equally (the paper's); below 1, old samples count less — it tracks change but is noisier." },
  { key: 'delta', label: 'RLS δ (P₀ = δI)', part: 'readout', kind: 'number', step: 'any', min: '0', help: 'RLS δ: the initial inverse-correlation matrix P₀ = δI. Large δ trusts the first samples fully; small δ starts cautious.' },
  { key: 'scaling', label: 'Normalisation', part: 'top', kind: 'select', options: ['min_max', 'z_score'], help: 'How inputs and targets are normalised on the training rows: min–max to 0 … 1, or z-score (mean 0, s.d. 1).' },
  { key: 'split', label: 'Train split', part: 'options', kind: 'number', step: '0.05', min: '0.05', max: '0.95', help: "Train split: the share of each training file's rows the readout learns; the rest is held out and scored." },
];

function buildParams(): void {
  const root = $('params');
  for (const f of FIELDS) {
    const label = document.createElement('label');
    label.textContent = f.label + ' ';
    let input: HTMLInputElement | HTMLSelectElement;
    if (f.kind === 'select') {
      input = document.createElement('select');
      for (const o of f.options ?? []) input.append(new Option(o, o));
    } else {
      input = document.createElement('input');
      input.type = 'number';
      if (f.step) input.step = f.step;
      if (f.min) input.min = f.min;
      if (f.max) input.max = f.max;
    }
    input.id = `param-${f.key}`;
    input.dataset.testid = `param-${f.key}`;
    label.title = f.help;
    label.append(input);
    root.append(label);
  }
  $('param-kind').addEventListener('change', syncRuleFields);
}

/** The core's readout of each rule at its defaults (`Session.readoutDefaults`), filled at start. */
let readoutDefaults: [RlsReadout, RidgeReadout] | null = null;

/** The readout fields each rule has; the other rule's fields are disabled. */
const RULE_FIELDS: Record<ReadoutParams['kind'], string[]> = { rls: ['forgetting', 'delta'], ridge: ['ridge'] };

/** A readout's parameters with the other rule's fields at the core's defaults, for the form. */
function readoutView(r: ReadoutParams): Record<string, unknown> {
  const [rls, ridge] = readoutDefaults ?? [{}, {}];
  return { ...rls, ...ridge, ...r };
}

/** Enables the fields of the chosen readout rule only: the model has no value for the others. */
function syncRuleFields(): void {
  const kind = readoutKind();
  for (const [rule, keys] of Object.entries(RULE_FIELDS)) {
    for (const key of keys) {
      const el = document.getElementById(`param-${key}`) as HTMLInputElement;
      el.disabled = rule !== kind;
      el.title = rule === kind ? '' : `${rule === 'rls' ? 'RLS' : 'Ridge'} readouts only`;
    }
  }
}

function readoutKind(): ReadoutParams['kind'] {
  return ($('param-kind') as HTMLSelectElement).value === 'ridge' ? 'ridge' : 'rls';
}

/** Refuses an empty or out-of-range number field, naming it and its range. */
function checkField(f: Field): void {
  const el = document.getElementById(`param-${f.key}`) as HTMLInputElement;
  const raw = el.value.trim();
  if (raw === '') throw new Error(`${f.label} is empty`);
  const v = Number(raw);
  if (!Number.isFinite(v)) throw new Error(`${f.label}: '${raw}' is not a number`);
  const lo = el.min === '' ? -Infinity : Number(el.min);
  const hi = el.max === '' ? Infinity : Number(el.max);
  if (v < lo || v > hi) throw new Error(`${f.label} = ${raw} is outside ${el.min || '−∞'} … ${el.max || '∞'}`);
}

function fieldValue(f: Field): string | number {
  const el = document.getElementById(`param-${f.key}`) as HTMLInputElement | HTMLSelectElement;
  return f.kind === 'select' ? el.value : Number(el.value);
}

/** Each field's text for a configuration, as the form shows it. */
function fieldTexts(config: TrainConfig, options: TrainOptions): Record<string, string> {
  const src: Record<string, Record<string, unknown>> = {
    reservoir: config.reservoir as unknown as Record<string, unknown>,
    readout: readoutView(config.readout),
    options: options as unknown as Record<string, unknown>,
    top: config as unknown as Record<string, unknown>,
  };
  return Object.fromEntries(FIELDS.map((f) => [f.key, String(src[f.part]?.[f.key] ?? '')]));
}

function fillParams(s: Snapshot): void {
  const texts = fieldTexts(s.config, s.options);
  for (const f of FIELDS) {
    const el = document.getElementById(`param-${f.key}`) as HTMLInputElement | HTMLSelectElement;
    el.value = texts[f.key] ?? '';
  }
  ($('train-faults') as HTMLInputElement).checked = s.options.train_with_faults;
  ($('train-fault-kind') as HTMLSelectElement).value = s.options.fault_kind;
  ($('choose-leak') as HTMLInputElement).checked = s.options.method === 'validated';
  ($('direct-inputs') as HTMLInputElement).checked = s.config.readout.direct_inputs;
  syncRuleFields();
  syncSliders(s.config);
  syncChosenFields();
}

/** While training chooses them, the leak rate and direct-inputs controls show the model's values and cannot be set. */
function syncChosenFields(): void {
  const chosen = ($('choose-leak') as HTMLInputElement).checked;
  const why = chosen ? 'Chosen on validation rows by each training: untick "Choose leak rate and direct inputs" to set it' : '';
  for (const id of ['param-leak_rate', 'direct-inputs', 'leak-slider']) {
    const el = $(id) as HTMLInputElement;
    el.disabled = chosen;
    el.title = why;
  }
}

function readParams(): { config: TrainConfig; options: TrainOptions } {
  if (!snap) throw new Error('not ready');
  const config: TrainConfig = structuredClone(snap.config);
  const options: TrainOptions = { ...snap.options };
  const readout: Record<string, unknown> = {};
  for (const f of FIELDS) {
    if (f.part === 'readout' && f.key !== 'kind' && !RULE_FIELDS[readoutKind()].includes(f.key)) continue;
    const v = fieldValue(f);
    if (f.kind === 'number') checkField(f);
    if (f.part === 'reservoir') (config.reservoir as unknown as Record<string, unknown>)[f.key] = v;
    else if (f.part === 'readout') readout[f.key] = v;
    else if (f.part === 'options') (options as unknown as Record<string, unknown>)[f.key] = v;
    else (config as unknown as Record<string, unknown>)[f.key] = v;
  }
  const common = { bias: snap.config.readout.bias, direct_inputs: ($('direct-inputs') as HTMLInputElement).checked };
  config.readout =
    readoutKind() === 'ridge'
      ? { kind: 'ridge', ridge: Number(readout.ridge), ...common }
      : { kind: 'rls', forgetting: Number(readout.forgetting), delta: Number(readout.delta), ...common };
  options.train_with_faults = ($('train-faults') as HTMLInputElement).checked;
  options.fault_kind = kindNamed(($('train-fault-kind') as HTMLSelectElement).value);
  options.method = ($('choose-leak') as HTMLInputElement).checked ? 'validated' : 'as_given';
  return { config, options };
}

// ---------- the shareable link ----------

/** The inputs the page maps by default (the 8 Hip2 + Knee torques of the default data). */
let defaultInputs: string[] = [];

/** What the page shows now, as a link carries it: only what differs from Table 1 and the default inputs. */
function shareState(): ShareState {
  const t1 = table1 ? fieldTexts(table1.config, table1.options) : {};
  const fields: Record<string, string> = {};
  for (const f of FIELDS) {
    const el = document.getElementById(`param-${f.key}`) as HTMLInputElement | HTMLSelectElement;
    if (el.value !== t1[f.key]) fields[f.key] = el.value;
  }
  const method = $<HTMLInputElement>('choose-leak').checked ? 'validated' : 'as_given';
  const direct = $<HTMLInputElement>('direct-inputs').checked;
  const tf = $<HTMLInputElement>('train-faults').checked;
  const tfk = kindNamed($<HTMLSelectElement>('train-fault-kind').value);
  const inputs = snap?.mapping.inputs ?? [];
  return {
    lesson: lessonOf(location.hash),
    fields,
    method: method !== table1?.options.method ? method : null,
    directInputs: direct !== table1?.config.readout.direct_inputs ? direct : null,
    trainFaults: tf !== table1?.options.train_with_faults ? tf : null,
    trainFaultKind: tfk !== table1?.options.fault_kind ? tfk : null,
    inputs: inputs.join(',') !== defaultInputs.join(',') ? inputs : null,
    faults: toggles,
    lessonParams: learn?.shareParams() ?? {},
  };
}

/** Makes `location.href` the link to what the page shows (no new history entry). */
function updateUrl(): void {
  if (!ready) return;
  const hash = encodeShare(shareState());
  history.replaceState(null, '', hash ? `#${hash}` : `${location.pathname}${location.search}`);
}

/** Restores the fields, inputs and broken sensors a shared link carries; true if it carried any. */
async function restoreShared(): Promise<boolean> {
  const shared = decodeShare(location.hash, FIELDS.map((f) => f.key));
  if (shared.inputs && snap) await run('Mapping', () => send({ kind: 'setMapping', mapping: { ...snap!.mapping, inputs: shared.inputs ?? [] } }));
  for (const [k, v] of Object.entries(shared.fields)) {
    const el = document.getElementById(`param-${k}`);
    if (el instanceof HTMLInputElement || el instanceof HTMLSelectElement) el.value = v;
  }
  if (shared.method) $<HTMLInputElement>('choose-leak').checked = shared.method === 'validated';
  if (shared.directInputs !== null) $<HTMLInputElement>('direct-inputs').checked = shared.directInputs;
  if (shared.trainFaults !== null) $<HTMLInputElement>('train-faults').checked = shared.trainFaults;
  if (shared.trainFaultKind) $<HTMLSelectElement>('train-fault-kind').value = shared.trainFaultKind;
  syncRuleFields();
  syncChosenFields();
  // The broken sensors, applied after the first training (as a toggle before training would be).
  for (const [leg, f] of Object.entries(shared.faults)) {
    for (const j of JOINTS) $<HTMLInputElement>(`fault-${leg}-${j}`).checked = f.joints.includes(j);
    $<HTMLSelectElement>(`fault-kind-${leg}`).value = f.kind;
  }
  toggles = shared.faults;
  return Object.keys(shared.fields).length > 0 || shared.inputs !== null || shared.method !== null || shared.directInputs !== null || shared.trainFaults !== null || Object.keys(shared.faults).length > 0;
}

// ---------- datasets ----------

/** The name dataset `id` goes by in the snapshot. */
function datasetName(id: number): string {
  return snap?.datasets.find((d) => d.id === id)?.name ?? `dataset ${id + 1}`;
}

function renderDatasets(s: Snapshot): void {
  const sel = $<HTMLSelectElement>('dataset-select');
  sel.replaceChildren(
    ...s.datasets.map((d) => {
      const files = `${d.files} file${d.files === 1 ? '' : 's'}`;
      return new Option(`${d.name} (${files}${d.trained ? ', trained' : ''})`, String(d.id), false, d.active);
    }),
  );
  sel.value = String(s.dataset);
  sel.disabled = s.datasets.length < 2;
  sel.title = sel.disabled ? 'Load a log of another robot (other columns) to start a second dataset' : '';
}

/** What the page shows of the active dataset, redrawn after it changed: its fields, plots and scores; no leg is broken. */
async function datasetChanged(): Promise<void> {
  stopLive();
  toggles = {};
  pendingMapping = null;
  if (snap) fillParams(snap);
  await refreshView();
  render();
  learn?.modelChanged();
  updateUrl();
}

async function switchDataset(id: number): Promise<void> {
  if (!snap || id === snap.dataset) return;
  if (busy) {
    // Never a silent drop: the select goes back to what the page shows.
    renderDatasets(snap);
    status('Switching datasets waits for the current step: try again when it finishes.');
    return;
  }
  setBusy(true);
  const ok = await run('Dataset', async () => {
    // The broken sensors belong to the dataset left behind: it keeps none.
    if (Object.keys(toggles).length > 0 && snap?.inputNames) await send({ kind: 'setFaults', faults: [] });
    await send({ kind: 'selectDataset', id });
    return true;
  });
  setBusy(false);
  if (!ok) return;
  await datasetChanged();
  const d = snap?.datasets.find((x) => x.id === id);
  status(d ? `Dataset '${d.name}': ${d.files} file${d.files === 1 ? '' : 's'}, ${d.trained ? 'its model and scores as you left them.' : 'not trained yet: press Train.'}` : 'Dataset switched.');
  runQueued();
}

// ---------- files and mapping ----------

function renderFiles(s: Snapshot): void {
  const body = $('file-list');
  body.replaceChildren();
  for (const f of s.files) {
    const tr = document.createElement('tr');
    const name = document.createElement('td');
    name.textContent = f.name;
    const rows = document.createElement('td');
    rows.textContent = String(f.rows);
    const role = document.createElement('select');
    role.setAttribute('aria-label', `Role of ${f.name}`);
    // Short labels, so that the select shows them whole in the narrow column.
    role.title = "train: the GRF readout learns its first part (Train split) and its tail is scored as held-out data; test: the GRF readout only scores it, but a file with a terrain label also lends its first part (Train split) to the terrain readout, shaded on the terrain plot; not used: ignored";
    for (const [v, t] of [
      ['train', 'train'],
      ['test', 'test'],
      ['off', 'not used'],
    ])
      role.append(new Option(t, v));
    role.value = f.role;
    const terr = document.createElement('select');
    terr.setAttribute('aria-label', `Terrain of ${f.name}`);
    for (const [v, t] of [
      ['', s.mapping.terrain && f.columns.includes(s.mapping.terrain) ? 'from column' : 'unknown'],
      ['flat', 'flat'],
      ['uphill', 'uphill'],
      ['downhill', 'downhill'],
    ])
      terr.append(new Option(t, v));
    terr.value = f.terrain ?? '';
    const change = () =>
      run('File settings', async () => {
        await send({ kind: 'setFile', name: f.name, role: role.value as Role, terrain: (terr.value || null) as Terrain | null });
        showError(null);
        render();
      });
    role.onchange = change;
    terr.onchange = change;
    const rm = document.createElement('button');
    rm.type = 'button';
    rm.textContent = '✕';
    rm.className = 'small';
    rm.setAttribute('aria-label', `Remove ${f.name}`);
    rm.onclick = () =>
      run('Remove', async () => {
        await send({ kind: 'remove', name: f.name });
        keptOf(s.dataset).bytes.delete(f.name);
        // The removed file's plots and scores go with it.
        if (view?.file === f.name) view = null;
        await refreshView();
        render();
      });
    const cells = [name, rows, td(role), td(terr), td(rm)];
    tr.append(...cells);
    body.append(tr);
  }
}

function td(el: HTMLElement): HTMLTableCellElement {
  const c = document.createElement('td');
  c.append(el);
  return c;
}

/** A mapping suggested for a newly loaded file, shown until the user applies one. */
let pendingMapping: ColumnMapping | null = null;

function renderMapping(s: Snapshot): void {
  const m = pendingMapping ?? s.mapping;
  ($('map-inputs') as HTMLInputElement).value = m.inputs.join(', ');
  ($('map-targets') as HTMLInputElement).value = m.targets.join(', ');
  ($('map-terrain') as HTMLInputElement).value = m.terrain ?? '';
}

function readMapping(): { inputs: string[]; targets: string[]; terrain: string | null } {
  const list = (id: string) =>
    ($(id) as HTMLInputElement).value
      .split(',')
      .map((x) => x.trim())
      .filter((x) => x.length > 0);
  const terrain = ($('map-terrain') as HTMLInputElement).value.trim();
  return { inputs: list('map-inputs'), targets: list('map-targets'), terrain: terrain || null };
}

/** Set by Cancel while files load: the files not yet loaded are skipped. */
let loadCancelled = false;

async function loadFiles(files: File[]): Promise<void> {
  if (busy) return;
  setBusy(true);
  loadCancelled = false;
  const cancel = $('cancel-button');
  const showCancel = setTimeout(() => (cancel.hidden = false), 300);
  try {
    await loadEach(files);
  } finally {
    clearTimeout(showCancel);
    cancel.hidden = true;
    setBusy(false);
  }
  render();
  runQueued();
}

async function loadEach(files: File[]): Promise<void> {
  for (const file of files) {
    if (loadCancelled) {
      status(`Loading cancelled; ${file.name} and the files after it were not loaded.`);
      return;
    }
    status(`Loading ${file.name}…`);
    const before = snap?.dataset;
    const loaded = await run('Could not load the file', async () => {
      // The core's size limit, asked before the file is read into memory.
      await send({ kind: 'checkSize', name: file.name, size: file.size });
      const b = await file.arrayBuffer();
      const where = await send({ kind: 'load', name: file.name, bytes: b.slice(0) });
      return { bytes: b, where };
    });
    if (!loaded || !snap) {
      status(`${file.name} was not loaded; what you had stays loaded.`);
      continue;
    }
    const { bytes, where } = loaded;
    keptOf(where.dataset).bytes.set(file.name, bytes);
    showError(null);
    const summary = snap.files.find((f) => f.name === file.name);
    const dataset = `'${datasetName(where.dataset)}'`;
    if (where.dataset !== before) await datasetChanged();
    if (where.created) {
      // A robot of its own: a new dataset, its mapping suggested from its header.
      status(`${file.name} has its own column names: it starts dataset ${dataset}, and the other datasets stay as they were (switch with Dataset). Check the mapping (pre-filled from its header) and press Apply mapping, or Train.`);
      $('mapping').scrollIntoView({ block: 'nearest' });
    } else if (where.dataset !== before) {
      status(`${file.name} has the columns of dataset ${dataset}: it joins it (${summary?.rows ?? 0} rows) as a ${summary?.role ?? 'test'} file, and Dataset now shows it.`);
    } else if (summary && !summary.fits_mapping) {
      // Pre-fill the mapping from this file's header; the user checks it and applies.
      pendingMapping = summary.suggested;
      status(`${file.name} has its own column names: check the mapping (pre-filled from its header) and press Apply mapping.`);
      ($('mapping') as HTMLFieldSetElement).scrollIntoView({ block: 'nearest' });
    } else {
      status(`${file.name} loaded (${summary?.rows ?? 0} rows) as a ${summary?.role ?? 'test'} file of dataset ${dataset}.`);
    }
  }
}

// ---------- training ----------

/** Whatever ran last has finished: a Train asked for meanwhile runs now. */
function runQueued(): void {
  if (trainQueued && ready && !busy) {
    trainQueued = false;
    void train();
  }
  setBusy(busy);
}

async function train(): Promise<void> {
  if (busy || !ready || !snap) {
    trainQueued = true;
    setBusy(busy);
    status(ready ? 'Training will start when the current step finishes…' : 'Training will start once the default data are loaded…');
    return;
  }
  stopLive(); // a new model ends the live run
  setBusy(true);
  const params = await run('Parameters', async () => readParams());
  if (!params) {
    setBusy(false);
    return;
  }
  const progress = $('progress') as HTMLProgressElement;
  const cancel = $('cancel-button');
  const button = $('train-button') as HTMLButtonElement;
  button.disabled = true;
  progress.value = 0;
  const showCancel = setTimeout(() => (cancel.hidden = false), 300);
  status('Training…');
  const t0 = performance.now();
  const ok = await run('Training', async () => {
    await send({ kind: 'setConfig', config: params.config, options: params.options });
    const v = await send({ kind: 'train' }, (f) => (progress.value = f));
    const model = await send({ kind: 'exportModel' });
    if (snap) keptOf(snap.dataset).model = model;
    return v;
  });
  clearTimeout(showCancel);
  cancel.hidden = true;
  button.disabled = false;
  setBusy(false);
  if (ok) {
    progress.value = 1;
    $('train-time').textContent = `trained in ${((performance.now() - t0) / 1000).toFixed(2)} s (ESN ${(ok.ms / 1000).toFixed(2)} s)`;
    showError(null);
    if (Object.keys(toggles).length > 0) await applyFaults();
    await refreshView();
    render();
    status('Trained. Toggle a leg under Faults to take its sensors away.');
    updateUrl();
    learn?.modelChanged();
    if (snap) {
      syncSliders(snap.config);
      // What training chose; the other fields may hold edits a queued retrain will read.
      if (snap.evaluation?.choice) {
        ($('param-leak_rate') as HTMLInputElement).value = String(snap.config.reservoir.leak_rate);
        ($('direct-inputs') as HTMLInputElement).checked = snap.config.readout.direct_inputs;
      }
    }
  } else {
    render();
    status('Training failed or was cancelled; the previous model (if any) is kept.');
  }
  runQueued();
}

/** The requests that rebuild every dataset in a fresh worker: each one's files load into it (the core groups them by columns again), then its settings and model; the active one last. */
function replay(): Request[] {
  const out: Request[] = [];
  if (!snap) return out;
  for (const d of snap.datasets) {
    const k = kept.get(d.id);
    const state = k?.state;
    if (!k || !state || state.files.length === 0) continue;
    for (const f of state.files) {
      const b = k.bytes.get(f.name);
      if (!b) continue;
      out.push({ kind: 'load', name: f.name, bytes: b.slice(0) });
      out.push({ kind: 'setFile', name: f.name, role: f.role, terrain: f.terrain });
    }
    if (k.name) out.push({ kind: 'renameDataset', id: d.id, name: k.name });
    out.push({ kind: 'setMapping', mapping: state.mapping });
    out.push({ kind: 'setConfig', config: state.config, options: state.options });
    if (k.model) out.push({ kind: 'importModel', name: 'previous model', text: k.model });
  }
  out.push({ kind: 'selectDataset', id: snap.dataset });
  return out;
}

async function cancelTraining(): Promise<void> {
  stopLive();
  loadCancelled = true;
  const s = await run('Cancel', () => client.cancel());
  if (s) snap = s;
  setBusy(false);
  ($('train-button') as HTMLButtonElement).disabled = false;
  $('cancel-button').hidden = true;
  ($('progress') as HTMLProgressElement).value = 0;
  status('Request cancelled; the files and the model you had (if any) are kept.');
  trainQueued = false;
  // The fields show what the session holds again, not the values of the cancelled request.
  if (snap) fillParams(snap);
  toggles = {};
  await refreshView();
  render();
}

// ---------- faults and playback ----------

/** The core's fault kinds (`Session.faultKinds`), the default first; filled at start. */
let faultKinds: FaultKindInfo[] = [];

/** The kind named `name`, or the core's default (a select only holds the core's names). */
/** The preset a button names (the HTML's `data-config-preset`), Table 1 when unknown. */
function configPresetNamed(v: string): ConfigPreset {
  return CONFIG_PRESET_NAMES.find((n) => n === v) ?? 'paper';
}

function kindNamed(name: string): FaultKindName {
  const k = faultKinds.find((f) => f.name === name) ?? faultKinds.find((f) => f.default);
  return k?.name ?? 'zero';
}

/** Fills a select with the core's fault kinds, each with its meaning as a tooltip. */
function fillKinds(sel: HTMLSelectElement, prefix: string): void {
  sel.replaceChildren(
    ...faultKinds.map((k) => {
      const o = new Option(`${prefix}${k.name}`, k.name, k.default, k.default);
      o.title = k.meaning;
      return o;
    }),
  );
  const sync = () => (sel.title = faultKinds.find((k) => k.name === sel.value)?.meaning ?? '');
  sel.addEventListener('change', sync);
  sync();
}

function buildFaults(): void {
  const root = $('faults');
  fillKinds($('train-fault-kind') as HTMLSelectElement, '');
  for (const leg of LEGS) {
    const box = document.createElement('div');
    box.className = 'leg';
    const b = document.createElement('button');
    b.type = 'button';
    b.dataset.testid = `fault-${leg}`;
    b.id = `fault-${leg}`;
    b.setAttribute('aria-pressed', 'false');
    b.textContent = `${leg} sensors`;
    b.onclick = () => void toggleLeg(leg);
    box.append(b);
    for (const j of JOINTS) {
      const l = document.createElement('label');
      const c = document.createElement('input');
      c.type = 'checkbox';
      c.id = `fault-${leg}-${j}`;
      c.checked = j !== 'hip1'; // the paper's faults take Hip2 and Knee
      c.onchange = () => {
        if (toggles[leg]) void toggleLeg(leg, true);
      };
      l.append(c, ` ${j}`);
      box.append(l);
    }
    const kind = document.createElement('select');
    kind.id = `fault-kind-${leg}`;
    kind.dataset.testid = `fault-kind-${leg}`;
    kind.setAttribute('aria-label', `What ${leg}'s broken sensors read`);
    fillKinds(kind, 'reads ');
    kind.onchange = () => {
      if (toggles[leg]) void toggleLeg(leg, true);
    };
    box.append(kind);
    root.append(box);
  }
}

function chosenJoints(leg: Leg): Joint[] {
  return JOINTS.filter((j) => (document.getElementById(`fault-${leg}-${j}`) as HTMLInputElement).checked);
}

async function toggleLeg(leg: Leg, refresh = false): Promise<void> {
  if (!snap?.inputNames) {
    showError('Faults: train a model first');
    return;
  }
  const on = refresh ? true : !toggles[leg];
  const next: FaultToggles = { ...toggles };
  if (on) next[leg] = { joints: chosenJoints(leg), kind: kindNamed(($(`fault-kind-${leg}`) as HTMLSelectElement).value) };
  else delete next[leg];
  if (Object.keys(toggles).length === 0 && on) faultStart = playback.timer !== null ? playback.sample : 0;
  toggles = next;
  await applyFaults();
  await refreshView();
  render();
  updateUrl();
}

async function applyFaults(): Promise<void> {
  if (!snap?.inputNames) return;
  const windows = faultWindows(snap.inputNames, channelOf, toggles, faultStart, FAULT_END);
  await run('Faults', () => send({ kind: 'setFaults', faults: windows }));
  learn?.modelChanged();
}

/** "To the end of every file": the largest index a 32-bit Wasm usize holds. */
const FAULT_END = 0x7fffffff;

const playback = { timer: null as number | null, sample: 0 };

function togglePlay(): void {
  const b = $('play-button');
  if (playback.timer !== null) {
    clearInterval(playback.timer);
    playback.timer = null;
    b.textContent = '▶ Play';
    grf.cursor(null);
    return;
  }
  if (!view) return;
  playback.sample = view.scoredFrom;
  b.textContent = '■ Stop';
  const fs = snap?.options.sample_rate ?? 20;
  playback.timer = window.setInterval(() => {
    if (!view) return;
    const speed = Number(($('play-speed') as HTMLSelectElement).value);
    playback.sample += Math.max(1, Math.round((speed * fs) / 20));
    if (playback.sample >= view.time.length) playback.sample = view.scoredFrom;
    const now = view.time[playback.sample] ?? 0;
    grf.range(windowRange(now));
    grf.cursor(now, spans());
  }, 50);
}

// ---------- live robot ----------

const liveState = { running: false, seed: 1 };
const liveView = new LiveView({
  stage: $('live-stage'),
  host3d: $('live-3d'),
  canvas: $('live-canvas') as HTMLCanvasElement,
  legend: $('live-legend'),
  select: $('live-view') as HTMLSelectElement,
});

/** [model input, what it reads] for every broken sensor under the current toggles. */
function brokenInputs(): [number, FaultKindName][] {
  if (!snap?.inputNames) return [];
  return liveFaults(faultWindows(snap.inputNames, channelOf, toggles, 0, 1), kindNamed(''));
}

function renderLiveTable(f: LiveFrame): void {
  const table = $('live-table');
  const head = document.createElement('tr');
  const baselineTip = "The same (faulted) torques through a model without a reservoir, fitted on the ESN's training rows: FIR reads each input's last samples, linear the inputs now, static knee the leg's own knee torque.";
  const cols: [string, string][] = [
    ['Leg', ''],
    ['physics (N)', 'The simulated ground reaction force'],
    ['ESN (N)', "The ESN's estimate from the torques"],
    ...f.baselines.map((b): [string, string] => [`${BASELINE_LABELS[b.kind]} (N)`, baselineTip]),
  ];
  for (const [t, tip] of cols) {
    const th = document.createElement('th');
    th.textContent = t;
    if (tip) th.title = tip;
    head.append(th);
  }
  const rows = [head];
  const idx = legTargets(f.targetNames, channelOf);
  for (const leg of LEGS) {
    const k = idx[leg];
    if (k < 0) continue;
    const tr = document.createElement('tr');
    const name = document.createElement('td');
    name.textContent = toggles[leg] ? `${leg} ⚠ sensors read ${toggles[leg]?.kind}` : leg;
    const a = document.createElement('td');
    a.textContent = fmt(f.actual[k], 1);
    const e = document.createElement('td');
    const est = f.estimate[k] ?? NaN;
    // A ground reaction force cannot pull: an estimate under the core's threshold for this
    // target (−5 % of its measured peak) is flagged, not hidden.
    const threshold = worstOverFiles(snap?.evaluation ?? null, k, (t) => t.below_zero_threshold);
    const pulls = threshold !== null && est < threshold;
    e.textContent = `${fmt(est, 1)}${pulls ? ' ⚠' : ''}`;
    e.title = pulls ? `Below ${fmt(threshold, 1)} N: a foot cannot pull on the ground` : '';
    tr.append(name, a, e);
    for (const b of f.baselines) {
      const td = document.createElement('td');
      td.textContent = fmt(b.estimate[k], 1);
      td.className = 'baseline';
      tr.append(td);
    }
    rows.push(tr);
  }
  if (f.estimate.length > f.targetNames.length) {
    const tr = document.createElement('tr');
    const name = document.createElement('td');
    name.textContent = 'terrain (raw)';
    const v = document.createElement('td');
    v.colSpan = 2 + f.baselines.length;
    v.textContent = `${fmt(f.estimate[f.targetNames.length], 2)} (0 down, 0.5 flat, 1 up)`;
    tr.append(name, v);
    rows.push(tr);
  }
  table.replaceChildren(...rows);
}

/** Ticks the live robot every 50 ms of wall time (× speed); one request in flight at most. */
async function liveLoop(): Promise<void> {
  while (liveState.running) {
    const t0 = performance.now();
    const samples = Number(($('live-speed') as HTMLSelectElement).value);
    const frame = await run('Live robot', () => send({ kind: 'liveTick', samples, faults: brokenInputs() }));
    if (!frame || !liveState.running) break;
    const broken = new Set<string>(LEGS.filter((l) => toggles[l]));
    await liveView.draw(frame, legTargets(frame.targetNames, channelOf), broken);
    renderLiveTable(frame);
    document.body.dataset.liveT = frame.t.toFixed(2);
    await new Promise((r) => setTimeout(r, Math.max(0, 50 - (performance.now() - t0))));
  }
  stopLive();
}

function stopLive(): void {
  if (!liveState.running) return;
  liveState.running = false;
  $('live-button').textContent = '▶ Walk';
  $('live-status').textContent = 'Stopped.';
  void client.send({ kind: 'liveStop' }).catch(() => undefined);
}

async function toggleLive(): Promise<void> {
  if (liveState.running) {
    stopLive();
    return;
  }
  const slope = Number(($('live-terrain') as HTMLSelectElement).value);
  $('live-status').textContent = 'Standing up…';
  const ok = await run('Live robot', async () => {
    liveView.start(await send({ kind: 'liveStart', slope, seed: liveState.seed++ }));
    return true;
  });
  if (!ok) {
    $('live-status').textContent = 'Could not start.';
    return;
  }
  liveState.running = true;
  $('live-button').textContent = '■ Stop';
  $('live-status').textContent = 'Walking: the ESN sees only the torques it was trained on.';
  void liveLoop();
}

// ---------- drawing ----------

/** The GRF plots' time window: its length from the select, its start from the slider. */
function windowRange(at?: number): [number, number] {
  if (!view) return [0, 1];
  const t = view.time;
  const t0 = t[view.scoredFrom] ?? 0;
  const t1 = t[t.length - 1] ?? 1;
  const len = Number(($('grf-window') as HTMLSelectElement).value);
  if (!(len > 0) || len >= t1 - t0) return [t0, t1];
  const pos = $('grf-pos') as HTMLInputElement;
  if (at !== undefined) pos.value = String(Math.min(1, Math.max(0, (at - t0 - len / 2) / (t1 - t0 - len))));
  const start = t0 + Number(pos.value) * (t1 - t0 - len);
  return [start, start + len];
}

function spans(): Span[][] {
  if (!view) return [];
  const t = view.time;
  const end = t[t.length - 1] ?? 0;
  const trained: Span[] = view.scoredFrom > 0 ? [{ from: 0, to: t[view.scoredFrom] ?? 0, color: COLORS.train }] : [];
  return LEGS.map((leg) => {
    const out = [...trained];
    if (toggles[leg]) out.push({ from: t[Math.max(faultStart, view?.scoredFrom ?? 0)] ?? 0, to: end, color: COLORS.fault });
    return out;
  });
}

async function refreshView(): Promise<void> {
  if (!snap?.evaluation) {
    view = null;
    grf.clear(snap && snap.files.length > 0 ? 'Not trained yet: press Train to plot the estimates of this dataset.' : 'No files in this dataset.');
    terrainPlot.clear('No terrain readout yet.');
    return;
  }
  const sel = $('view-file') as HTMLSelectElement;
  const names = snap.evaluation.files.map((f) => f.name);
  const file = names.includes(sel.value) ? sel.value : (names[0] ?? '');
  const v = await run('Plot', () => send({ kind: 'view', file }));
  if (!v) return;
  view = v;
  const idx = legTargets(v.targetNames, channelOf);
  const order = LEGS.map((l) => idx[l]);
  grf.set(
    v.time,
    order.map((i) => v.actual[i] ?? new Float64Array(v.time.length)),
    order.map((i) => v.predicted[i] ?? new Float64Array(v.time.length)),
    v.fir ? order.map((i) => v.fir?.[i] ?? new Float64Array(v.time.length).fill(NaN)) : null,
    LEGS.map((l, k) => `${l} — ${v.targetNames[order[k] ?? -1] ?? 'no target'}${toggles[l] ? ` (sensors read ${toggles[l]?.kind})` : ''}`),
    spans(),
    windowRange(),
  );
  if (v.terrain) {
    const [raw, filt, truth, dec] = v.terrain;
    terrainPlot.set(v.time, raw!, filt!, truth!, dec!, v.terrainRange, v.terrainTrained);
  } else {
    terrainPlot.clear('No terrain readout: the training data need terrain labels (a terrain column, or a terrain per file) of at least two classes.');
  }
  await refreshTeach(file);
}

/** The heatmap as last drawn, for its hover read-out. */
let statesView: StatesView | null = null;

async function refreshTeach(file: string): Promise<void> {
  // 6 s after the washout: a few trot cycles, each sample still a visible column.
  const t = await run('Teaching panel', () => send({ kind: 'teach', file, count: 120 }));
  if (!t) return;
  drawEigenvalues($<HTMLCanvasElement>('eigen-canvas'), t.eigRe, t.eigIm, t.spectralRadius);
  statesView = { deviation: t.deviation, scale: t.scale, units: t.units, order: t.order, from: t.statesFrom / t.rate, rate: t.rate };
  drawStates($<HTMLCanvasElement>('states-canvas'), statesView);
}

function hoverStates(e: MouseEvent): void {
  const canvas = $<HTMLCanvasElement>('states-canvas');
  const out = $('states-readout');
  const r = canvas.getBoundingClientRect();
  const k = Number(canvas.dataset.designWidth ?? canvas.width) / Math.max(1, r.width);
  const at = statesView ? stateAt(canvas, statesView, (e.clientX - r.left) * k, (e.clientY - r.top) * k) : null;
  out.textContent = at ? `unit ${at.unit}, t = ${at.seconds.toFixed(2)} s: x − its mean = ${at.value >= 0 ? '+' : ''}${at.value.toFixed(3)}` : 'Point at the heatmap to read a state.';
}

/** The largest of `pick(target i's scores)` over the files that have it, or null. */
function worstOverFiles(ev: Evaluation | null, i: number, pick: (t: Scores) => number | null): number | null {
  const values = (ev?.files ?? []).map((f) => f.scores.targets[i]).flatMap((t) => (t ? [pick(t)] : [])).filter((v): v is number => v !== null);
  return values.length > 0 ? Math.max(...values) : null;
}

/** The worst file's share of estimates below 0 N for target `i`, flagged from 10 % (a healthy model has a few per cent, feet in the air estimated just below 0); "—" when the target may be negative. */
function belowZero(ev: Evaluation | null, i: number): string {
  const worst = worstOverFiles(ev, i, (t) => t.below_zero);
  if (worst === null) return '—';
  return `${(100 * worst).toFixed(1)} %${worst >= 0.1 ? ' ⚠' : ''}`;
}

function renderMetrics(ev: Evaluation | null, targetNames: string[] | null): void {
  const table = $('leg-metrics');
  table.replaceChildren();
  const head = document.createElement('tr');
  const cols = ['Leg', 'R (all test data)', ...(ev?.files.map((f) => `R · ${f.name}`) ?? []), ...(ev?.files.map((f) => `NMSE · ${f.name}`) ?? []), 'below 0 N'];
  for (const c of cols) {
    const th = document.createElement('th');
    th.textContent = c;
    if (c === 'below 0 N') th.title = "Share of the ESN's estimates below 0 N by more than 5 % of the measured peak, in the worst file (⚠ from 10 %): a foot cannot pull on the ground";
    head.append(th);
  }
  table.append(head);
  const idx = legTargets(targetNames ?? [], channelOf);
  for (const leg of LEGS) {
    const tr = document.createElement('tr');
    const i = idx[leg];
    const cells = [
      leg + (toggles[leg] ? ` ⚠ ${toggles[leg]?.kind}` : ''),
      fmt(ev ? ev.target_r[i] : null),
      ...(ev?.files.map((f) => fmt(f.scores.targets[i]?.pearson_r)) ?? []),
      // Each file's NMSE with the FIR baseline's for the same leg beside it.
      ...(ev?.files.map((f) => {
        const fir = f.scores.baselines.fir?.targets[i];
        return `${fmt(f.scores.targets[i]?.nmse, 4)}${fir ? `\nFIR ${fmt(fir.nmse, 4)}` : ''}`;
      }) ?? []),
      belowZero(ev, i),
    ];
    cells.forEach((c, k) => {
      const cell = document.createElement('td');
      cell.textContent = c;
      if (c.includes('\n')) cell.className = 'lines';
      if (k === 1) cell.dataset.testid = `metric-r-${leg}`;
      if (k === cells.length - 1) cell.dataset.testid = `metric-below-zero-${leg}`;
      tr.append(cell);
    });
    table.append(tr);
  }
  const without = ev ? baselineSummary(ev.baselines).replaceAll('\n', ', ') : '—';
  $('overall').textContent = ev
    ? `All legs: R ${fmt(ev.pearson_r)} · MSE ${fmt(ev.mse, 4)} · NMSE ${fmt(ev.nmse, 4)} (normalised units)${without === '—' ? '' : ` · without a reservoir, NMSE: ${without}`}`
    : 'Not trained yet: press Train.';

  const ft = $('file-metrics');
  ft.replaceChildren();
  const h = document.createElement('tr');
  for (const c of ['File', 'Scored samples', 'MSE', 'NMSE', 'R', 'vs baselines (NMSE)', 'Terrain accuracy']) {
    const th = document.createElement('th');
    th.textContent = c;
    if (c === 'Terrain accuracy') th.title = "The terrain readout's accuracy over the file's test windows, then the same windows decided by models without a reservoir fitted as the readout is (FIR: the inputs' last samples; linear: the inputs now).";
    if (c.startsWith('vs baselines')) th.title = "The same rows predicted without a reservoir, by ridge regression on the ESN's training rows (and its training faults): FIR reads each input's last samples (window chosen on the training part), linear the inputs now, static knee each leg's own knee torque. Lower NMSE is better.";
    h.append(th);
  }
  ft.append(h);
  for (const f of ev?.files ?? []) {
    const tr = document.createElement('tr');
    const cells = [f.name + (f.scored_from > 0 && snap?.files.find((x) => x.name === f.name)?.role === 'train' ? ' (held-out tail)' : ''), String(f.scores.samples), fmt(f.scores.mse, 4), fmt(f.scores.nmse, 4), fmt(f.scores.pearson_r), baselineSummary(f.scores.baselines), f.terrain_accuracy === null ? '—' : [`${(f.terrain_accuracy * 100).toFixed(1)} %`, terrainBaselineSummary(f.terrain_baselines, '\n')].filter((x) => x !== '').join('\n')];
    cells.forEach((c, k) => {
      const cell = document.createElement('td');
      cell.textContent = c;
      // The baselines' cell: one line per baseline, each kept whole.
      if (k === 5 || k === 6) cell.className = 'lines';
      tr.append(cell);
    });
    ft.append(tr);
  }

  // The core's caveats on the scores (an undefined NMSE of a constant target, …), said
  // beside them rather than left as a silent "—".
  const warnings = $('score-warnings');
  const lines = ev?.files.flatMap((f) => f.scores.warnings) ?? [];
  warnings.replaceChildren(...lines.map((w) => Object.assign(document.createElement('li'), { textContent: `⚠ ${w}` })));
  warnings.hidden = lines.length === 0;

  renderConfusion($('confusion-matrix'), ev);
}

let revision = 0;

function render(): void {
  if (!snap) return;
  // Tests (and screen readers via #status) can tell when a new state is drawn.
  document.body.dataset.revision = String(++revision);
  renderDatasets(snap);
  renderFiles(snap);
  renderMapping(snap);
  renderMetrics(snap.evaluation, snap.targetNames);
  const sel = $('view-file') as HTMLSelectElement;
  const cur = sel.value;
  sel.replaceChildren();
  for (const f of snap.evaluation?.files ?? []) sel.append(new Option(f.name, f.name));
  if (cur && [...sel.options].some((o) => o.value === cur)) sel.value = cur;
  for (const leg of LEGS) {
    const b = document.getElementById(`fault-${leg}`);
    b?.setAttribute('aria-pressed', toggles[leg] ? 'true' : 'false');
  }
  const choice = $('choice-summary');
  choice.textContent = choiceSummary(snap.evaluation?.choice);
  choice.hidden = choice.textContent === '';
  const said = describeFaults(toggles);
  $('fault-summary').textContent = said ? `Broken: ${said}.` : 'No sensor is broken.';
  const trained = snap.inputNames !== null;
  const walk = $('live-button') as HTMLButtonElement;
  // Walk needs every model input among the simulator's columns; say why when it cannot run.
  walk.disabled = !trained || snap.liveMissing !== null;
  walk.title = !trained ? 'Train a model first' : snap.liveMissing !== null ? `The model needs '${snap.liveMissing}', which the simulated robot does not have` : '';
  if (trained && !liveState.running)
    $('live-status').textContent =
      snap.liveMissing === null
        ? 'Press Walk to run the trained ESN on the live robot.'
        : `Walk is off: this model reads '${snap.liveMissing}', a column the simulated robot does not have. Train on the default data (or on logs with its column names) to walk it.`;
}

// ---------- teaching sliders ----------

/** Sets a slider to `v`, widening its range when the field went past it, so that it never shows another value than the model's. */
function setSlider(id: string, out: string, v: number): void {
  const el = $(id) as HTMLInputElement;
  el.dataset.max ??= el.max;
  el.max = String(Math.max(Number(el.dataset.max), v));
  el.value = String(v);
  $(out).textContent = v.toFixed(2);
}

function syncSliders(c: TrainConfig): void {
  setSlider('leak-slider', 'leak-out', c.reservoir.leak_rate);
  setSlider('sr-slider', 'sr-out', c.reservoir.spectral_radius);
}

function sliderRetrain(slider: string, param: string, out: string): void {
  const el = $(slider) as HTMLInputElement;
  el.oninput = () => ($(out).textContent = Number(el.value).toFixed(2));
  el.onchange = () => {
    (document.getElementById(`param-${param}`) as HTMLInputElement).value = el.value;
    void train();
  };
}

// ---------- keep: export / import ----------

function download(name: string, blob: Blob): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

function exportPng(): void {
  const canvases = [...grf.canvases(), ...(terrainPlot.canvas() ? [terrainPlot.canvas() as HTMLCanvasElement] : [])];
  if (canvases.length === 0) return;
  const w = Math.max(...canvases.map((c) => c.width));
  const h = canvases.reduce((a, c) => a + c.height, 0);
  const out = document.createElement('canvas');
  out.width = w;
  out.height = h;
  const ctx = out.getContext('2d');
  if (!ctx) return;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, w, h);
  let y = 0;
  for (const c of canvases) {
    ctx.drawImage(c, 0, y);
    y += c.height;
  }
  out.toBlob((b) => b && download('echoleg-plots.png', b));
}

// ---------- start ----------

async function start(): Promise<void> {
  buildParams();
  liveView.placeholder('Train a model, then press Walk: the robot walks here and the ESN estimates its GRFs.');
  const init = await run('Starting', () => client.init());
  if (!init) return;
  snap = init.snapshot;
  const value = init.value;
  // Which Wasm build runs (strict or relaxed SIMD): for the tests and the curious.
  document.body.dataset.wasm = value.build;
  // The units field's ceiling is the core's, not a copy of it.
  ($('param-units') as HTMLInputElement).max = String(value.limits.units);
  faultKinds = value.faultKinds;
  readoutDefaults = value.readoutDefaults;
  buildFaults();
  fillParams(snap);
  status('Loading the default simulated dataset…');
  for (const [terrain, url] of Object.entries(dataUrls) as [Terrain, string][]) {
    const name = `${terrain}.csv`;
    const ok = await run(`Default data ${name}`, async () => {
      const bytes = await gunzip(await (await fetch(url)).arrayBuffer());
      await send({ kind: 'load', name, bytes: bytes.slice(0) });
      await send({ kind: 'setFile', name, role: terrain === 'flat' ? 'train' : 'test', terrain: null });
      if (snap) keptOf(snap.dataset).bytes.set(name, bytes);
      return true;
    });
    if (!ok) break;
  }
  if (snap && snap.files.length > 0) {
    const cols = snap.files[0]?.suggested.inputs ?? [];
    const mapping = { ...snap.mapping, inputs: presetInputs(cols.length ? cols : snap.mapping.inputs, channelOf, 8) };
    await run('Mapping', () => send({ kind: 'setMapping', mapping }));
  }
  defaultInputs = snap?.mapping.inputs ?? [];
  if (snap) {
    const demo = snap.dataset;
    keptOf(demo).name = DEMO_NAME;
    await run('Dataset', () => send({ kind: 'renameDataset', id: demo, name: DEMO_NAME }));
  }
  // A new session holds the core's defaults, Table 1.
  table1 = { config: init.snapshot.config, options: init.snapshot.options };
  learn = new Learn({ send, run, snapshot: () => snap, sizes: value.lessonSizes, table1: table1.config, train: () => train(), makeSweepWorker, wasmUrls, showError });
  const shared = await restoreShared();
  learn.restore(decodeShare(location.hash, FIELDS.map((f) => f.key)).lessonParams);
  render();
  learn.start();
  await refreshTeach('');
  status(shared ? 'Ready: the shared link set the fields, inputs and faults. Press Train to reproduce its model.' : 'Ready: the default data are loaded. Press Train (the defaults: 8 torques → 4 GRFs).');
  ready = true;
  updateUrl();
  document.body.dataset.ready = 'true';
  runQueued();
}

/** The Learn view, made once the core has said its lessons' sizes. */
let learn: Learn | null = null;
// Every edit of the Train panel, a fault toggle or a lesson change updates the link.
$('controls').addEventListener('input', updateUrl);
$('controls').addEventListener('change', updateUrl);
$('learn').addEventListener('input', updateUrl);
$('learn').addEventListener('change', updateUrl);
window.addEventListener('hashchange', updateUrl);
$('train-button').onclick = () => void train();
$<HTMLSelectElement>('dataset-select').onchange = (e) => {
  if (e.target instanceof HTMLSelectElement) void switchDataset(Number(e.target.value));
};
$('error-close').onclick = () => showError(null);
$('cancel-button').onclick = () => void cancelTraining();
$('play-button').onclick = togglePlay;
$('live-button').onclick = () => void toggleLive();
$('file-input').onchange = (e) => {
  const input = e.target as HTMLInputElement;
  void loadFiles([...(input.files ?? [])]).then(() => (input.value = ''));
};
const drop = $('drop');
drop.ondragover = (e) => {
  e.preventDefault();
  drop.classList.add('over');
};
drop.ondragleave = () => drop.classList.remove('over');
drop.ondrop = (e) => {
  e.preventDefault();
  drop.classList.remove('over');
  void loadFiles([...(e.dataTransfer?.files ?? [])]);
};
$('apply-mapping').onclick = () =>
  void run('Mapping', async () => {
    await send({ kind: 'setMapping', mapping: readMapping() });
    pendingMapping = null;
    showError(null);
    status('Mapping applied. Press Train.');
    render();
  });
/** The core's defaults (Table 1), from the fresh session's first snapshot. */
let table1: { config: TrainConfig; options: TrainOptions } | null = null;
for (const b of document.querySelectorAll<HTMLButtonElement>('[data-config-preset]')) {
  const name = configPresetNamed(b.dataset.configPreset ?? '');
  b.title = CONFIG_PRESETS[name];
  b.onclick = () => {
    if (!table1 || !snap) return;
    // The fields show the preset, and training makes them the model's.
    fillParams({ ...snap, ...presetConfig(name, table1) });
    status(`${b.textContent ?? name}: training…`);
    void train();
  };
}
for (const b of document.querySelectorAll<HTMLButtonElement>('[data-preset]')) {
  b.onclick = () => {
    const all = pendingMapping?.inputs ?? snap?.files.find((f) => f.role !== 'off')?.suggested.inputs ?? [];
    ($('map-inputs') as HTMLInputElement).value = presetInputs(all, channelOf, Number(b.dataset.preset) as 12 | 8 | 4).join(', ');
    $('apply-mapping').click();
  };
}
($('view-file') as HTMLSelectElement).onchange = () => void refreshView();
$('grf-window').onchange = () => grf.range(windowRange());
$('grf-pos').oninput = () => grf.range(windowRange());
$('export-model').onclick = () =>
  void run('Export', async () => {
    const text = await send({ kind: 'exportModel' });
    download('echoleg-model.json', new Blob([text], { type: 'application/json' }));
  });
$('import-model').onchange = (e) => {
  const input = e.target as HTMLInputElement;
  const file = input.files?.[0];
  if (!file) return;
  void run(`Importing ${file.name}`, async () => {
    // The core's size limit, asked before the file is read into memory.
    await send({ kind: 'checkModelSize', name: file.name, size: file.size });
    const text = await file.text();
    stopLive();
    await send({ kind: 'importModel', name: file.name, text });
    if (snap) keptOf(snap.dataset).model = text;
    toggles = {};
    showError(null);
    fillParams(snap as Snapshot);
    status(`Model ${file.name} loaded.`);
    learn?.modelChanged();
    await refreshView();
    render();
  }).then(() => (input.value = ''));
};
$('export-csv').onclick = () => {
  if (view) {
    const said = describeFaults(toggles);
    const faults = said ? { from: Math.max(faultStart, view.scoredFrom), text: said } : null;
    download(`echoleg-predictions-${view.file}`, new Blob([predictionsCsv(view, faults)], { type: 'text/csv' }));
  }
};
$('export-png').onclick = exportPng;
$('choose-leak').addEventListener('change', syncChosenFields);
$('states-canvas').addEventListener('mousemove', hoverStates);
sliderRetrain('leak-slider', 'leak_rate', 'leak-out');
sliderRetrain('sr-slider', 'spectral_radius', 'sr-out');
void start();
