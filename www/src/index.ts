/**
 * The page's entry: wires the panels (`panels/`) to the store (`store.ts`) in the order
 * their handlers run, loads the ESN worker and the default data, and restores a shared
 * link. The only module that imports panels. File names and column names are always set
 * as text, never as HTML.
 */
import 'uplot/dist/uPlot.min.css';
import './style.css';
import { Learn } from './learn';
import { type ShareState, decodeShare, gunzip, presetInputs } from './logic';
import { FIELDS } from './params';
import type { Terrain } from './messages';
import { dataUrls, makeSweepWorker, wasmUrls } from 'virtual:echoleg-assets';
import { DEMO_NAME, wireData } from './panels/data';
import { wireKeep } from './panels/keep';
import { wireResults } from './panels/results';
import { buildFaults, showSharedFaults, wireFaults } from './panels/faults';
import { wireLessonNotes } from './panels/lesson-notes';
import { wireLink } from './panels/link';
import { liveView, wireLive } from './panels/live';
import { refreshTeach, wireReservoir } from './panels/reservoir';
import { updateUrl, wireShare } from './panels/share';
import { buildParams, fillParams, runQueued, showShared, train, wireTrain } from './panels/train';
import { app, channelOf, client, keptOf, on, redraw, run, send, showError, status } from './store';
import { $ } from './ui';

/** The link's state: its inputs become the mapping, its fields and broken sensors are shown; true if it carried any. */
async function restoreShared(shared: ShareState): Promise<boolean> {
  if (shared.inputs && app.snap) await run('Mapping', () => send({ kind: 'setMapping', mapping: { ...app.snap!.mapping, inputs: shared.inputs ?? [] } }));
  showShared(shared);
  showSharedFaults(shared.faults);
  return Object.keys(shared.fields).length > 0 || shared.inputs !== null || shared.method !== null || shared.directInputs !== null || shared.trainFaults !== null || shared.inputFilter !== null || Object.keys(shared.faults).length > 0;
}


/** Starts the page: the worker, the core's catalogues, the default dataset, a shared link's state. */
async function start(): Promise<void> {
  buildParams();
  liveView.placeholder('Train a model, then press Walk: the robot walks here and the ESN estimates its GRFs.');
  const init = await run('Starting', () => client.init());
  if (!init) return;
  app.snap = init.snapshot;
  const value = init.value;
  // Which Wasm build runs (strict or relaxed SIMD): for the tests and the curious.
  document.body.dataset.wasm = value.build;
  // The units field's ceiling is the core's, not a copy of it.
  $('param-units', HTMLInputElement).max = String(value.limits.units);
  app.faultKinds = value.faultKinds;
  app.readoutDefaults = value.readoutDefaults;
  buildFaults();
  fillParams(app.snap);
  status('Loading the default simulated dataset…');
  for (const [terrain, url] of Object.entries(dataUrls) as [Terrain, string][]) {
    const name = `${terrain}.csv`;
    const ok = await run(`Default data ${name}`, async () => {
      const bytes = await gunzip(await (await fetch(url)).arrayBuffer());
      await send({ kind: 'load', name, bytes: bytes.slice(0) });
      await send({ kind: 'setFile', name, role: terrain === 'flat' ? 'train' : 'test', terrain: null });
      if (app.snap) keptOf(app.snap.dataset).bytes.set(name, bytes);
      return true;
    });
    if (!ok) break;
  }
  if (app.snap && app.snap.files.length > 0) {
    const cols = app.snap.files[0]?.suggested.inputs ?? [];
    const mapping = { ...app.snap.mapping, inputs: presetInputs(cols.length ? cols : app.snap.mapping.inputs, channelOf, 8) };
    await run('Mapping', () => send({ kind: 'setMapping', mapping }));
  }
  app.defaultInputs = app.snap?.mapping.inputs ?? [];
  if (app.snap) app.defaultData = { id: app.snap.dataset, files: app.snap.files.map((f) => f.name) };
  if (app.snap) {
    const demo = app.snap.dataset;
    keptOf(demo).name = DEMO_NAME;
    await run('Dataset', () => send({ kind: 'renameDataset', id: demo, name: DEMO_NAME }));
  }
  // A new session holds the core's defaults, Table 1.
  app.table1 = { config: init.snapshot.config, options: init.snapshot.options };
  app.learn = new Learn({ send, run, snapshot: () => app.snap, sizes: value.lessonSizes, table1: app.table1.config, train: () => train(), makeSweepWorker, wasmUrls, showError });
  const link = decodeShare(location.hash, FIELDS.map((f) => f.key));
  const shared = await restoreShared(link);
  app.learn.restore(link.lessonParams);
  redraw();
  app.learn.start();
  await refreshTeach('');
  status(shared ? 'Ready: the shared link set the fields, inputs and faults. Press Train to reproduce its model.' : 'Ready: the default data are loaded. Press Train (the defaults: 8 torques → 4 GRFs).');
  app.ready = true;
  updateUrl();
  document.body.dataset.ready = 'true';
  runQueued();
}

// Handlers run in this order: the broken sensors are applied to a new model before the
// fields follow it, the plots are drawn from both, then the lessons, and the link last.
wireData();
wireLive();
wireLink();
wireFaults();
wireLessonNotes();
wireTrain();
wireResults();
wireReservoir();
wireKeep();
on('model', () => app.learn?.modelChanged());
wireShare();
$('error-close').onclick = () => showError(null);
void start();
