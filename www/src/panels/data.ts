/** The Data panel: datasets (one per robot's column layout), their files and roles, the column mapping, and loading logs. */
import { ROLES, TERRAINS, presetInputs } from '../logic';
import type { Snapshot } from '../messages';
import { app, channelOf, keptOf, modelChanged, on, publish, redraw, run, send, setBusy, showError, status } from '../store';
import { $, type CellLike, table } from '../ui';

/** The demo dataset's name: the simulated robot's logs the page loads at start. */
export const DEMO_NAME = 'Simulated quadruped (demo)';

/** The name dataset `id` goes by in the snapshot. */
export function datasetName(id: number): string {
  return app.snap?.datasets.find((d) => d.id === id)?.name ?? `dataset ${id + 1}`;
}

export function renderDatasets(s: Snapshot): void {
  const sel = $('dataset-select', HTMLSelectElement);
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
export async function datasetChanged(): Promise<void> {
  await publish('leaving', undefined);
  app.pendingMapping = null;
  await modelChanged('dataset');
}

export async function switchDataset(id: number): Promise<void> {
  if (!app.snap || id === app.snap.dataset) return;
  if (app.busy) {
    // Never a silent drop: the select goes back to what the page shows.
    renderDatasets(app.snap);
    status('Switching datasets waits for the current step: try again when it finishes.');
    return;
  }
  setBusy(true);
  const ok = await run('Dataset', async () => {
    // The broken sensors belong to the dataset left behind: it keeps none.
    if (Object.keys(app.toggles).length > 0 && app.snap?.inputNames) await send({ kind: 'setFaults', faults: [] });
    await send({ kind: 'selectDataset', id });
    return true;
  });
  setBusy(false);
  if (!ok) return;
  await datasetChanged();
  const d = app.snap?.datasets.find((x) => x.id === id);
  status(d ? `Dataset '${d.name}': ${d.files} file${d.files === 1 ? '' : 's'}, ${d.trained ? 'its model and scores as you left them.' : 'not trained yet: press Train.'}` : 'Dataset switched.');
  await publish('idle', undefined);
}

export function renderFiles(s: Snapshot): void {
  const rows = s.files.map((f): CellLike[] => {
    const role = document.createElement('select');
    role.setAttribute('aria-label', `Role of ${f.name}`);
    // Short labels, so that the select shows them whole in the narrow column.
    role.title = "train: the GRF readout learns its first part (Train split) and its tail is scored as held-out data; test: the GRF readout only scores it, but a file with a terrain label also lends its first part (Train split) to the terrain readout, shaded on the terrain plot; validation: chooses the leak rate and direct inputs in place of the training files' tails (when training chooses them), is never learned, and is scored apart from the test data; not used: ignored";
    for (const [v, t] of [
      ['train', 'train'],
      ['test', 'test'],
      ['validation', 'validation'],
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
        await send({ kind: 'setFile', name: f.name, role: ROLES.find((r) => r === role.value) ?? f.role, terrain: TERRAINS.find((t) => t === terr.value) ?? null });
        showError(null);
        redraw();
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
        const k = keptOf(s.dataset);
        // A run's log stays kept while another of its runs is loaded.
        if (f.source !== f.name) k.removed.set(f.name, f.source);
        if (!app.snap?.files.some((g) => g.source === f.source && g.name !== f.name)) {
          k.bytes.delete(f.source);
          for (const [r, source] of [...k.removed]) if (source === f.source) k.removed.delete(r);
        }
        // The removed file's plots and scores go with it.
        if (app.view?.file === f.name) app.view = null;
        await modelChanged('files');
      });
    return [{ text: f.name, scope: 'row' }, { text: String(f.rows), title: f.notes.length ? `The reader ${f.notes.join('; ')}` : '' }, { node: role }, { node: terr }, { node: rm }];
  });
  table($('file-list'), null, rows);
}

export function renderMapping(s: Snapshot): void {
  const m = app.pendingMapping ?? s.mapping;
  $('map-inputs', HTMLInputElement).value = m.inputs.join(', ');
  $('map-targets', HTMLInputElement).value = m.targets.join(', ');
  $('map-terrain', HTMLInputElement).value = m.terrain ?? '';
}

export function readMapping(): { inputs: string[]; targets: string[]; terrain: string | null } {
  const list = (id: string) =>
    $(id, HTMLInputElement).value
      .split(',')
      .map((x) => x.trim())
      .filter((x) => x.length > 0);
  const terrain = $('map-terrain', HTMLInputElement).value.trim();
  return { inputs: list('map-inputs'), targets: list('map-targets'), terrain: terrain || null };
}

export async function loadFiles(files: File[]): Promise<void> {
  if (app.busy) return;
  setBusy(true);
  app.loadCancelled = false;
  const cancel = $('cancel-button');
  const showCancel = setTimeout(() => (cancel.hidden = false), 300);
  try {
    await loadEach(files);
  } finally {
    clearTimeout(showCancel);
    cancel.hidden = true;
    setBusy(false);
  }
  redraw();
  await publish('idle', undefined);
}

export async function loadEach(files: File[]): Promise<void> {
  for (const file of files) {
    if (app.loadCancelled) {
      status(`Loading cancelled; ${file.name} and the files after it were not loaded.`);
      return;
    }
    status(`Loading ${file.name}…`);
    const before = app.snap?.dataset;
    const loaded = await run('Could not load the file', async () => {
      // The core's size limit, asked before the file is read into memory.
      await send({ kind: 'checkSize', name: file.name, size: file.size });
      const b = await file.arrayBuffer();
      const where = await send({ kind: 'load', name: file.name, bytes: b.slice(0) });
      return { bytes: b, where };
    });
    if (!loaded || !app.snap) {
      status(`${file.name} was not loaded; what you had stays loaded.`);
      continue;
    }
    const { bytes, where } = loaded;
    keptOf(where.dataset).bytes.set(file.name, bytes);
    // Loaded again: every run of it is back.
    for (const [r, source] of [...keptOf(where.dataset).removed]) if (source === file.name) keptOf(where.dataset).removed.delete(r);
    showError(null);
    // The core's name: a log of several runs is loaded as '<name> · run k', one file a run.
    const summary = app.snap.files.find((f) => f.name === where.file.name) ?? where.file;
    const dataset = `'${datasetName(where.dataset)}'`;
    if (where.dataset !== before) await datasetChanged();
    // What the reader skipped (comment lines, a units row), said once on load.
    const skipped = summary?.notes.length ? ` The reader ${summary.notes.join('; ')}.` : '';
    if (where.created) {
      // A robot of its own: a new dataset, its mapping suggested from its header.
      status(`${file.name} has its own column names: it starts dataset ${dataset}, and the other datasets stay as they were (switch with Dataset). Check the mapping (pre-filled from its header) and press Apply mapping, or Train.${skipped}`);
      $('mapping').scrollIntoView({ block: 'nearest' });
    } else if (where.dataset !== before) {
      status(`${file.name} has the columns of dataset ${dataset}: it joins it (${summary?.rows ?? 0} rows) as a ${summary?.role ?? 'test'} file, and Dataset now shows it.${skipped}`);
    } else if (summary && !summary.fits_mapping) {
      // Pre-fill the mapping from this file's header; the user checks it and applies.
      app.pendingMapping = summary.suggested;
      status(`${file.name} has its own column names: check the mapping (pre-filled from its header) and press Apply mapping.${skipped}`);
      $('mapping', HTMLFieldSetElement).scrollIntoView({ block: 'nearest' });
    } else {
      status(`${file.name} loaded (${summary?.rows ?? 0} rows) as a ${summary?.role ?? 'test'} file of dataset ${dataset}.${skipped}`);
    }
  }
}

/** Connects the panel's controls. */
export function wireData(): void {
  $('dataset-select', HTMLSelectElement).onchange = (e) => {
    if (e.target instanceof HTMLSelectElement) void switchDataset(Number(e.target.value));
  };
  const input = $('file-input', HTMLInputElement);
  input.onchange = () => {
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
      app.pendingMapping = null;
      showError(null);
      status('Mapping applied. Press Train.');
      redraw();
    });
  for (const b of document.querySelectorAll<HTMLButtonElement>('[data-preset]')) {
    b.onclick = () => {
      const all = app.pendingMapping?.inputs ?? app.snap?.files.find((f) => f.role !== 'off')?.suggested.inputs ?? [];
      const joints = ([12, 8, 4] as const).find((n) => n === Number(b.dataset.preset)) ?? 8;
      $('map-inputs', HTMLInputElement).value = presetInputs(all, channelOf, joints).join(', ');
      $('apply-mapping').click();
    };
  }
  on('redraw', renderData);
  on('addFiles', (files) => loadFiles(files));
}

/** The Data panel: datasets, files and the mapping. */
export function renderData(s: Snapshot): void {
  renderDatasets(s);
  renderFiles(s);
  renderMapping(s);
}
