/** The Train panel: the parameter fields (read from and written to the model's config), Train, Cancel and the presets. */
import { CONFIG_PRESETS, CONFIG_PRESET_NAMES, type ConfigPreset, choiceSummary, presetConfig } from '../logic';
import type { InputFilter, ReadoutParams, Snapshot, TrainConfig, TrainOptions } from '../protocol';
import { applyFaults, kindNamed } from './faults';
import { stopLive } from './live';
import { syncSliders } from './reservoir';
import { refreshView } from './results';
import { updateUrl } from './share';
import { render } from '../render';
import { app, client, keptOf, run, send, setBusy, showError, status } from '../state';
import { $, control } from '../ui';

/** A field of the Train panel; `help` is its tooltip: what it is and what raising it does. */
export type Field = { key: string; label: string; part: 'reservoir' | 'readout' | 'options' | 'top'; kind: 'number' | 'select'; options?: string[]; step?: string; min?: string; max?: string; help: string };

export const FIELDS: Field[] = [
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

export function buildParams(): void {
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

/** The readout fields each rule has; the other rule's fields are disabled. */
export const RULE_FIELDS: Record<ReadoutParams['kind'], string[]> = { rls: ['forgetting', 'delta'], ridge: ['ridge'] };

/** A readout's parameters with the other rule's fields at the core's defaults, for the form. */
export function readoutView(r: ReadoutParams): Record<string, unknown> {
  const [rls, ridge] = app.readoutDefaults ?? [{}, {}];
  return { ...rls, ...ridge, ...r };
}

/** Enables the fields of the chosen readout rule only: the model has no value for the others. */
export function syncRuleFields(): void {
  const kind = readoutKind();
  for (const [rule, keys] of Object.entries(RULE_FIELDS)) {
    for (const key of keys) {
      const el = $(`param-${key}`, HTMLInputElement);
      el.disabled = rule !== kind;
      el.title = rule === kind ? '' : `${rule === 'rls' ? 'RLS' : 'Ridge'} readouts only`;
    }
  }
}

export function readoutKind(): ReadoutParams['kind'] {
  return $('param-kind', HTMLSelectElement).value === 'ridge' ? 'ridge' : 'rls';
}

/** Refuses an empty or out-of-range number field, naming it and its range. */
export function checkField(f: Field): void {
  const el = $(`param-${f.key}`, HTMLInputElement);
  const raw = el.value.trim();
  if (raw === '') throw new Error(`${f.label} is empty`);
  const v = Number(raw);
  if (!Number.isFinite(v)) throw new Error(`${f.label}: '${raw}' is not a number`);
  const lo = el.min === '' ? -Infinity : Number(el.min);
  const hi = el.max === '' ? Infinity : Number(el.max);
  if (v < lo || v > hi) throw new Error(`${f.label} = ${raw} is outside ${el.min || '−∞'} … ${el.max || '∞'}`);
}

export function fieldValue(f: Field): string | number {
  const el = control(`param-${f.key}`);
  return f.kind === 'select' ? el.value : Number(el.value);
}

/** Each field's text for a configuration, as the form shows it. */
export function fieldTexts(config: TrainConfig, options: TrainOptions): Record<string, string> {
  const src: Record<Field['part'], Record<string, unknown>> = {
    reservoir: { ...config.reservoir },
    readout: readoutView(config.readout),
    options: { ...options },
    top: { ...config },
  };
  return Object.fromEntries(FIELDS.map((f) => [f.key, String(src[f.part]?.[f.key] ?? '')]));
}

export function fillParams(s: Snapshot): void {
  const texts = fieldTexts(s.config, s.options);
  for (const f of FIELDS) {
    const el = control(`param-${f.key}`);
    el.value = texts[f.key] ?? '';
  }
  $('train-faults', HTMLInputElement).checked = s.options.train_with_faults;
  $('train-fault-kind', HTMLSelectElement).value = s.options.fault_kind;
  $('choose-leak', HTMLInputElement).checked = s.options.method === 'validated';
  $('direct-inputs', HTMLInputElement).checked = s.config.readout.direct_inputs;
  const filter = s.config.input_filter;
  $('input-filter', HTMLInputElement).checked = !!filter;
  if (filter) {
    $('input-filter-order', HTMLInputElement).value = String(filter.order);
    $('input-filter-hz', HTMLInputElement).value = String(filter.cutoff_hz);
  }
  syncFilterFields();
  syncRuleFields();
  syncSliders(s.config);
  syncChosenFields();
}

/** The filter's order and cutoff can be set only while the filter is on. */
export function syncFilterFields(): void {
  const on = $('input-filter', HTMLInputElement).checked;
  for (const id of ['input-filter-order', 'input-filter-hz']) $(id, HTMLInputElement).disabled = !on;
}

/** The input low-pass the boxes ask for at `rate` Hz, or null; an empty or non-numeric box is refused by name (the core checks the ranges). */
export function readFilter(rate: number): InputFilter | null {
  if (!$('input-filter', HTMLInputElement).checked) return null;
  const num = (id: string, label: string): number => {
    const raw = $(id, HTMLInputElement).value.trim();
    const v = Number(raw);
    if (raw === '' || !Number.isFinite(v)) throw new Error(`Input low-pass ${label}: '${raw}' is not a number`);
    return v;
  };
  return { order: num('input-filter-order', 'order'), cutoff_hz: num('input-filter-hz', 'cutoff'), sample_rate_hz: rate };
}

/** While training chooses them, the leak rate and direct-inputs controls show the model's values and cannot be set. */
export function syncChosenFields(): void {
  const chosen = $('choose-leak', HTMLInputElement).checked;
  const why = chosen ? 'Chosen on validation rows by each training: untick "Choose leak rate and direct inputs" to set it' : '';
  for (const id of ['param-leak_rate', 'direct-inputs', 'leak-slider']) {
    const el = $(id, HTMLInputElement);
    el.disabled = chosen;
    el.title = why;
  }
}

export function readParams(): { config: TrainConfig; options: TrainOptions } {
  if (!app.snap) throw new Error('not ready');
  const config: TrainConfig = structuredClone(app.snap.config);
  const options: TrainOptions = { ...app.snap.options };
  const readout: Record<string, unknown> = {};
  for (const f of FIELDS) {
    if (f.part === 'readout' && f.key !== 'kind' && !RULE_FIELDS[readoutKind()].includes(f.key)) continue;
    const v = fieldValue(f);
    if (f.kind === 'number') checkField(f);
    // The core checks every value's type and range when the config is set (`setConfig`).
    if (f.part === 'reservoir') Object.assign(config.reservoir, { [f.key]: v });
    else if (f.part === 'readout') readout[f.key] = v;
    else if (f.part === 'options') Object.assign(options, { [f.key]: v });
    else Object.assign(config, { [f.key]: v });
  }
  const common = { bias: app.snap.config.readout.bias, direct_inputs: $('direct-inputs', HTMLInputElement).checked };
  config.readout =
    readoutKind() === 'ridge'
      ? { kind: 'ridge', ridge: Number(readout.ridge), ...common }
      : { kind: 'rls', forgetting: Number(readout.forgetting), delta: Number(readout.delta), ...common };
  options.train_with_faults = $('train-faults', HTMLInputElement).checked;
  options.fault_kind = kindNamed($('train-fault-kind', HTMLSelectElement).value);
  options.method = $('choose-leak', HTMLInputElement).checked ? 'validated' : 'as_given';
  config.input_filter = readFilter(options.sample_rate);
  return { config, options };
}

/** Whatever ran last has finished: a Train asked for meanwhile runs now. */
export function runQueued(): void {
  if (app.trainQueued && app.ready && !app.busy) {
    app.trainQueued = false;
    void train();
  }
  setBusy(app.busy);
}

export async function train(): Promise<void> {
  if (app.busy || !app.ready || !app.snap) {
    app.trainQueued = true;
    setBusy(app.busy);
    status(app.ready ? 'Training will start when the current step finishes…' : 'Training will start once the default data are loaded…');
    return;
  }
  stopLive(); // a new model ends the live run
  setBusy(true);
  const params = await run('Parameters', async () => readParams());
  if (!params) {
    setBusy(false);
    return;
  }
  const progress = $('progress', HTMLProgressElement);
  const cancel = $('cancel-button');
  const button = $('train-button', HTMLButtonElement);
  button.disabled = true;
  progress.value = 0;
  const showCancel = setTimeout(() => (cancel.hidden = false), 300);
  status('Training…');
  const t0 = performance.now();
  const ok = await run('Training', async () => {
    await send({ kind: 'setConfig', config: params.config, options: params.options });
    const v = await send({ kind: 'train' }, (f) => (progress.value = f));
    const model = await send({ kind: 'exportModel' });
    if (app.snap) keptOf(app.snap.dataset).model = model;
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
    if (Object.keys(app.toggles).length > 0) await applyFaults();
    await refreshView();
    render();
    status('Trained. Toggle a leg under Faults to take its sensors away.');
    updateUrl();
    app.learn?.modelChanged();
    if (app.snap) {
      syncSliders(app.snap.config);
      // What training chose; the other fields may hold edits a queued retrain will read.
      if (app.snap.evaluation?.choice) {
        $('param-leak_rate', HTMLInputElement).value = String(app.snap.config.reservoir.leak_rate);
        $('direct-inputs', HTMLInputElement).checked = app.snap.config.readout.direct_inputs;
      }
    }
  } else {
    render();
    status('Training failed or was cancelled; the previous model (if any) is kept.');
  }
  runQueued();
}

export async function cancelTraining(): Promise<void> {
  stopLive();
  app.loadCancelled = true;
  const s = await run('Cancel', () => client.cancel());
  if (s) app.snap = s;
  setBusy(false);
  $('train-button', HTMLButtonElement).disabled = false;
  $('cancel-button').hidden = true;
  $('progress', HTMLProgressElement).value = 0;
  status('Request cancelled; the files and the model you had (if any) are kept.');
  app.trainQueued = false;
  // The fields show what the session holds again, not the values of the cancelled request.
  if (app.snap) fillParams(app.snap);
  app.toggles = {};
  await refreshView();
  render();
}

/** The kind named `name`, or the core's default (a select only holds the core's names). */
/** The preset a button names (the HTML's `data-config-preset`), Table 1 when unknown. */
export function configPresetNamed(v: string): ConfigPreset {
  return CONFIG_PRESET_NAMES.find((n) => n === v) ?? 'paper';
}

/** Connects the panel's controls. */
export function wireTrain(): void {
  $('train-button').onclick = () => void train();
  $('cancel-button').onclick = () => void cancelTraining();
  for (const b of document.querySelectorAll<HTMLButtonElement>('[data-config-preset]')) {
    const name = configPresetNamed(b.dataset.configPreset ?? '');
    b.title = CONFIG_PRESETS[name];
    b.onclick = () => {
      if (!app.table1 || !app.snap) return;
      // The fields show the preset, and training makes them the model's.
      fillParams({ ...app.snap, ...presetConfig(name, app.table1) });
      status(`${b.textContent ?? name}: training…`);
      void train();
    };
  }
  $('choose-leak').addEventListener('change', syncChosenFields);
  $('input-filter').addEventListener('change', syncFilterFields);
}

/** The Train panel's report of what training chose. */
export function renderTrain(s: Snapshot): void {
  const choice = $('choice-summary');
  choice.textContent = choiceSummary(s.evaluation?.choice);
  choice.hidden = choice.textContent === '';
}
