/** The Faults panel: which sensors of which leg are broken and what they read, and playback of the test data. */
import { type FaultToggles, JOINTS, type Joint, LEGS, type Leg, describeFaults, faultWindows, jointLabel, legLabel } from '../logic';
import { type ModelCause, app, channelOf, kindNamed, modelChanged, on, run, send, showError } from '../store';
import { $ } from '../ui';

/** Fills a select with the core's fault kinds, each with its meaning as a tooltip. */
export function fillKinds(sel: HTMLSelectElement, prefix: string): void {
  sel.replaceChildren(
    ...app.faultKinds.map((k) => {
      const o = new Option(`${prefix}${k.name}`, k.name, k.default, k.default);
      o.title = k.meaning;
      return o;
    }),
  );
  const sync = () => (sel.title = app.faultKinds.find((k) => k.name === sel.value)?.meaning ?? '');
  sel.addEventListener('change', sync);
  sync();
}

export function buildFaults(): void {
  const root = $('faults');
  fillKinds($('train-fault-kind', HTMLSelectElement), '');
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
        if (app.toggles[leg]) void toggleLeg(leg, true);
      };
      const name = document.createElement('span');
      name.id = `fault-${leg}-${j}-name`;
      name.textContent = ` ${j}`;
      l.append(c, name);
      box.append(l);
    }
    const kind = document.createElement('select');
    kind.id = `fault-kind-${leg}`;
    kind.dataset.testid = `fault-kind-${leg}`;
    kind.setAttribute('aria-label', `What ${leg}'s broken sensors read`);
    fillKinds(kind, 'reads ');
    kind.onchange = () => {
      if (app.toggles[leg]) void toggleLeg(leg, true);
    };
    box.append(kind);
    root.append(box);
  }
}

export function chosenJoints(leg: Leg): Joint[] {
  return JOINTS.filter((j) => $(`fault-${leg}-${j}`, HTMLInputElement).checked);
}

export async function toggleLeg(leg: Leg, refresh = false): Promise<void> {
  if (!app.snap?.inputNames) {
    showError('Faults: train a model first');
    return;
  }
  const on = refresh ? true : !app.toggles[leg];
  const next: FaultToggles = { ...app.toggles };
  if (on) next[leg] = { joints: chosenJoints(leg), kind: kindNamed($(`fault-kind-${leg}`, HTMLSelectElement).value) };
  else delete next[leg];
  if (Object.keys(app.toggles).length === 0 && on) app.faultStart = app.playhead ?? 0;
  app.toggles = next;
  await modelChanged('faults');
}

/** Sends the toggles' fault windows to the worker: the model sees the sensors the page shows broken. */
export async function applyFaults(): Promise<void> {
  if (!app.snap?.inputNames) return;
  const windows = faultWindows(app.snap.inputNames, channelOf, app.toggles, app.faultStart, FAULT_END);
  await run('Faults', () => send({ kind: 'setFaults', faults: windows }));
}

/** The broken sensors after the model changed for `cause`: applied to a new model or a new set of toggles; none on another model, dataset or a rebuilt worker. */
export async function followModel(cause: ModelCause): Promise<void> {
  if (cause === 'faults' || (cause === 'trained' && Object.keys(app.toggles).length > 0)) await applyFaults();
  else if (cause === 'imported' || cause === 'cancelled' || cause === 'dataset') app.toggles = {};
}

/** "To the end of every file": the largest index a 32-bit Wasm usize holds. */
export const FAULT_END = 0x7fffffff;

/** Shows the broken sensors a shared link carries; they are applied after the first training, as a toggle before training would be. */
export function showSharedFaults(faults: FaultToggles): void {
  for (const [leg, f] of Object.entries(faults)) {
    for (const j of JOINTS) $(`fault-${leg}-${j}`, HTMLInputElement).checked = f.joints.includes(j);
    $(`fault-kind-${leg}`, HTMLSelectElement).value = f.kind;
  }
  app.toggles = faults;
}

/** Connects the panel's controls. */
export function wireFaults(): void {
  on('model', followModel);
  on('redraw', renderFaults);
}

/** The Faults panel: which legs are broken, as the toggles say. */
export function renderFaults(): void {
  const spelling = app.snap?.spelling;
  for (const leg of LEGS) {
    const b = $(`fault-${leg}`);
    b.setAttribute('aria-pressed', app.toggles[leg] ? 'true' : 'false');
    // The data's own names: a Unitree log's legs are FR/FL/RR/RL, its joints thigh and calf.
    b.textContent = `${legLabel(leg, spelling)} sensors`;
    for (const j of JOINTS) $(`fault-${leg}-${j}-name`).textContent = ` ${jointLabel(j, spelling)}`;
  }
  const said = describeFaults(app.toggles, spelling);
  $('fault-summary').textContent = said ? `Broken: ${said}.` : 'No sensor is broken.';
}
