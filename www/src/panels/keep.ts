/** The Keep panel: the model file out and in, the predictions as CSV, the plots as PNG. */
import { describeFaults, predictionsCsv } from '../logic';
import { stopLive } from './live';
import { exportPng, refreshView } from './results';
import { fillParams } from './train';
import { render } from '../render';
import { app, keptOf, run, send, showError, status } from '../state';
import { $, download } from '../ui';

/** Connects the panel's controls. */
export function wireKeep(): void {
  $('export-model').onclick = () =>
    void run('Export', async () => {
      const text = await send({ kind: 'exportModel' });
      download('echoleg-model.json', new Blob([text], { type: 'application/json' }));
    });
  const input = $('import-model', HTMLInputElement);
  input.onchange = () => {
    const file = input.files?.[0];
    if (!file) return;
    void run(`Importing ${file.name}`, async () => {
      // The core's size limit, asked before the file is read into memory.
      await send({ kind: 'checkModelSize', name: file.name, size: file.size });
      const text = await file.text();
      stopLive();
      await send({ kind: 'importModel', name: file.name, text });
      if (app.snap) keptOf(app.snap.dataset).model = text;
      app.toggles = {};
      showError(null);
      if (app.snap) fillParams(app.snap);
      status(`Model ${file.name} loaded.`);
      app.learn?.modelChanged();
      await refreshView();
      render();
    }).then(() => (input.value = ''));
  };
  $('export-csv').onclick = () => {
    if (app.view) {
      const said = describeFaults(app.toggles);
      const faults = said ? { from: Math.max(app.faultStart, app.view.scoredFrom), text: said } : null;
      download(`echoleg-predictions-${app.view.file}`, new Blob([predictionsCsv(app.view, faults)], { type: 'text/csv' }));
    }
  };
  $('export-png').onclick = exportPng;
}
