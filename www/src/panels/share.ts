/** The shareable link: what the page shows, as a URL hash, and its restoring at start. */
import { lessonOf } from '../learn';
import { type ShareState, encodeShare } from '../logic';
import { FIELDS, fieldTexts } from '../params';
import { app, kindNamed, on } from '../store';
import { $, control } from '../ui';

/** What the page shows now, as a link carries it: only what differs from Table 1 and the default inputs. */
export function shareState(): ShareState {
  const t1 = app.table1 ? fieldTexts(app.table1.config, app.table1.options) : {};
  const fields: Record<string, string> = {};
  for (const f of FIELDS) {
    const el = control(`param-${f.key}`);
    if (el.value !== t1[f.key]) fields[f.key] = el.value;
  }
  const method = $('choose-leak', HTMLInputElement).checked ? 'validated' : 'as_given';
  const direct = $('direct-inputs', HTMLInputElement).checked;
  const tf = $('train-faults', HTMLInputElement).checked;
  const tfk = kindNamed($('train-fault-kind', HTMLSelectElement).value);
  const inputs = app.snap?.mapping.inputs ?? [];
  const lp = $('input-filter', HTMLInputElement).checked ? `${$('input-filter-order', HTMLInputElement).value}:${$('input-filter-hz', HTMLInputElement).value}` : 'off';
  return {
    lesson: lessonOf(location.hash),
    fields,
    method: method !== app.table1?.options.method ? method : null,
    directInputs: direct !== app.table1?.config.readout.direct_inputs ? direct : null,
    trainFaults: tf !== app.table1?.options.train_with_faults ? tf : null,
    trainFaultKind: tfk !== app.table1?.options.fault_kind ? tfk : null,
    // Table 1 has no input filter.
    inputFilter: lp !== 'off' ? lp : null,
    inputs: inputs.join(',') !== app.defaultInputs.join(',') ? inputs : null,
    faults: app.toggles,
    lessonParams: app.learn?.shareParams() ?? {},
  };
}

/** Makes `location.href` the link to what the page shows (no new history entry). */
export function updateUrl(): void {
  if (!app.ready) return;
  const hash = encodeShare(shareState());
  history.replaceState(null, '', hash ? `#${hash}` : `${location.pathname}${location.search}`);
}

/** Connects the panel's controls. */
export function wireShare(): void {
  // Every edit of the Train panel, a fault toggle or a lesson change updates the link.
  $('controls').addEventListener('input', updateUrl);
  $('controls').addEventListener('change', updateUrl);
  $('learn').addEventListener('input', updateUrl);
  $('learn').addEventListener('change', updateUrl);
  window.addEventListener('hashchange', updateUrl);
  // What the model holds changed (a training, a fault toggle, another dataset, …).
  on('redraw', updateUrl);
}
