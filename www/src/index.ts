/**
 * The page's entry: loads the ESN worker and the default data, then hands the page to its
 * panels (`panels/`), which share one state (`state.ts`) and draw through `render()`.
 * File names and column names are always set as text, never as HTML.
 */
import 'uplot/dist/uPlot.min.css';
import './style.css';
import { Learn } from './learn';
import { decodeShare, gunzip, presetInputs } from './logic';
import type { Terrain } from './protocol';
import { dataUrls, makeSweepWorker, wasmUrls } from 'virtual:echoleg-assets';
import { DEMO_NAME, wireData } from './panels/data';
import { wireKeep } from './panels/keep';
import { wireResults } from './panels/results';
import { buildFaults, wireFaults } from './panels/faults';
import { liveView, wireLive } from './panels/live';
import { refreshTeach, wireReservoir } from './panels/reservoir';
import { restoreShared, updateUrl, wireShare } from './panels/share';
import { FIELDS, buildParams, fillParams, runQueued, train, wireTrain } from './panels/train';
import { render } from './render';
import { app, channelOf, client, keptOf, run, send, showError, status } from './state';
import { $ } from './ui';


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
  if (app.snap) {
    const demo = app.snap.dataset;
    keptOf(demo).name = DEMO_NAME;
    await run('Dataset', () => send({ kind: 'renameDataset', id: demo, name: DEMO_NAME }));
  }
  // A new session holds the core's defaults, Table 1.
  app.table1 = { config: init.snapshot.config, options: init.snapshot.options };
  app.learn = new Learn({ send, run, snapshot: () => app.snap, sizes: value.lessonSizes, table1: app.table1.config, train: () => train(), makeSweepWorker, wasmUrls, showError });
  const shared = await restoreShared();
  app.learn.restore(decodeShare(location.hash, FIELDS.map((f) => f.key)).lessonParams);
  render();
  app.learn.start();
  await refreshTeach('');
  status(shared ? 'Ready: the shared link set the fields, inputs and faults. Press Train to reproduce its model.' : 'Ready: the default data are loaded. Press Train (the defaults: 8 torques → 4 GRFs).');
  app.ready = true;
  updateUrl();
  document.body.dataset.ready = 'true';
  runQueued();
}

wireShare();
wireData();
wireTrain();
wireFaults();
wireResults();
wireReservoir();
wireLive();
wireKeep();
$('error-close').onclick = () => showError(null);
void start();
