/** The Keep panel: the model file out and in, the predictions as CSV, the plots as PNG. */
import { describeFaults, downloadName, predictionsCsv } from '../logic';
import { app, keptOf, modelChanged, publish, run, send, showError, status } from '../store';
import { zipSync, strToU8 } from 'fflate';
import { $, download } from '../ui';

/** Connects the panel's controls. */
export function wireKeep(): void {
  $('export-model').onclick = () =>
    void run('Export', async () => {
      const text = await send({ kind: 'exportModel' });
      download('echoleg-model.json', new Blob([text], { type: 'application/json' }));
    });
  $('export-c').onclick = () =>
    void run('Export C', async () => {
      const c = await send({ kind: 'exportC' });
      // One download: the three files the C code names, in a folder of their own.
      const zip = zipSync(Object.fromEntries(c.files.map((f) => [`echoleg_c/${f.name}`, strToU8(f.text)])));
      download('echoleg_c.zip', new Blob([zip], { type: 'application/zip' }));
      status(`C export: ${c.summary}. Build the demo with cc -std=c99 -O2 echoleg_c/*.c -lm (docs/deploy.md).`);
    });
  const input = $('import-model', HTMLInputElement);
  input.onchange = () => {
    const file = input.files?.[0];
    if (!file) return;
    void run(`Importing ${file.name}`, async () => {
      // The core's size limit, asked before the file is read into memory.
      await send({ kind: 'checkModelSize', name: file.name, size: file.size });
      const text = await file.text();
      await publish('leaving', undefined);
      await send({ kind: 'importModel', name: file.name, text });
      if (app.snap) keptOf(app.snap.dataset).model = text;
      showError(null);
      await modelChanged('imported');
      status(`Model ${file.name} loaded.`);
    }).then(() => (input.value = ''));
  };
  $('export-csv').onclick = () => {
    if (app.view) {
      const said = describeFaults(app.toggles, app.snap?.spelling);
      const faults = said ? { from: Math.max(app.faultStart, app.view.scoredFrom), text: said } : null;
      download(downloadName('echoleg-predictions', app.view.file, 'csv'), new Blob([predictionsCsv(app.view, faults)], { type: 'text/csv' }));
    }
  };
}
