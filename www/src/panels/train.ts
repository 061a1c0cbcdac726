/** The Train panel: the parameter fields (read from and written to the model's config), Train, Cancel and the presets. */
import { CONFIG_PRESETS, CONFIG_PRESET_NAMES, type ConfigPreset, type ShareState, choiceSummary, presetConfig } from '../logic';
import { FIELDS, type Field, RULE_FIELDS, fieldTexts } from '../params';
import type { InputFilter, ReadoutParams, Snapshot, TrainConfig, TrainOptions } from '../messages';
import { type ModelCause, app, client, keptOf, kindNamed, modelChanged, on, publish, redraw, run, send, setBusy, showError, status } from '../store';
import { $, control } from '../ui';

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
  await publish('leaving', undefined); // a new model ends the live run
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
    await modelChanged('trained');
    status('Trained. Toggle a leg under Faults to take its sensors away.');
  } else {
    redraw();
    status('Training failed or was cancelled; the previous model (if any) is kept.');
  }
  runQueued();
}

export async function cancelTraining(): Promise<void> {
  await publish('leaving', undefined);
  app.loadCancelled = true;
  const s = await run('Cancel', () => client.cancel());
  if (s) app.snap = s;
  setBusy(false);
  $('train-button', HTMLButtonElement).disabled = false;
  $('cancel-button').hidden = true;
  $('progress', HTMLProgressElement).value = 0;
  app.trainQueued = false;
  await modelChanged('cancelled');
  // Said once every view shows the kept model again.
  status('Request cancelled; the files and the model you had (if any) are kept.');
}

/** What the fields show after the model changed for `cause`. */
export function followModel(cause: ModelCause): void {
  if (!app.snap) return;
  if (cause === 'trained') {
    // What training chose; the other fields may hold edits a queued retrain will read.
    if (app.snap.evaluation?.choice) {
      $('param-leak_rate', HTMLInputElement).value = String(app.snap.config.reservoir.leak_rate);
      $('direct-inputs', HTMLInputElement).checked = app.snap.config.readout.direct_inputs;
    }
  } else if (cause === 'imported' || cause === 'cancelled' || cause === 'dataset') {
    // The fields show what the session holds again, not the values of another model or request.
    fillParams(app.snap);
  }
}

/** Shows the fields a shared link carries (the rest keep the defaults); training makes them the model's. */
export function showShared(shared: ShareState): void {
  for (const [k, v] of Object.entries(shared.fields)) {
    const el = document.getElementById(`param-${k}`);
    if (el instanceof HTMLInputElement || el instanceof HTMLSelectElement) el.value = v;
  }
  if (shared.method) $('choose-leak', HTMLInputElement).checked = shared.method === 'validated';
  if (shared.directInputs !== null) $('direct-inputs', HTMLInputElement).checked = shared.directInputs;
  if (shared.trainFaults !== null) $('train-faults', HTMLInputElement).checked = shared.trainFaults;
  if (shared.trainFaultKind) $('train-fault-kind', HTMLSelectElement).value = shared.trainFaultKind;
  if (shared.inputFilter) {
    const [order = '', hz = ''] = shared.inputFilter.split(':');
    $('input-filter', HTMLInputElement).checked = shared.inputFilter !== 'off';
    if (shared.inputFilter !== 'off') {
      $('input-filter-order', HTMLInputElement).value = order;
      $('input-filter-hz', HTMLInputElement).value = hz;
    }
    syncFilterFields();
  }
  syncRuleFields();
  syncChosenFields();
}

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
  on('model', followModel);
  on('redraw', renderTrain);
  on('trainRequested', train);
  on('idle', runQueued);
}

/** The Train panel's report of what training chose. */
export function renderTrain(s: Snapshot): void {
  const choice = $('choice-summary');
  choice.textContent = choiceSummary(s.evaluation?.choice);
  choice.hidden = choice.textContent === '';
}
