/** The shareable link: what the page shows, as a URL hash, and its restoring at start. */
import { lessonOf } from '../learn';
import { JOINTS, type ShareState, decodeShare, encodeShare } from '../logic';
import { kindNamed } from './faults';
import { FIELDS, fieldTexts, syncChosenFields, syncFilterFields, syncRuleFields } from './train';
import { app, run, send } from '../state';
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

/** Restores the fields, inputs and broken sensors a shared link carries; true if it carried any. */
export async function restoreShared(): Promise<boolean> {
  const shared = decodeShare(location.hash, FIELDS.map((f) => f.key));
  if (shared.inputs && app.snap) await run('Mapping', () => send({ kind: 'setMapping', mapping: { ...app.snap!.mapping, inputs: shared.inputs ?? [] } }));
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
  // The broken sensors, applied after the first training (as a toggle before training would be).
  for (const [leg, f] of Object.entries(shared.faults)) {
    for (const j of JOINTS) $(`fault-${leg}-${j}`, HTMLInputElement).checked = f.joints.includes(j);
    $(`fault-kind-${leg}`, HTMLSelectElement).value = f.kind;
  }
  app.toggles = shared.faults;
  return Object.keys(shared.fields).length > 0 || shared.inputs !== null || shared.method !== null || shared.directInputs !== null || shared.trainFaults !== null || shared.inputFilter !== null || Object.keys(shared.faults).length > 0;
}

/** Connects the panel's controls. */
export function wireShare(): void {
  // Every edit of the Train panel, a fault toggle or a lesson change updates the link.
  $('controls').addEventListener('input', updateUrl);
  $('controls').addEventListener('change', updateUrl);
  $('learn').addEventListener('input', updateUrl);
  $('learn').addEventListener('change', updateUrl);
  window.addEventListener('hashchange', updateUrl);
}
