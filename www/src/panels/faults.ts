/** The Faults panel: which sensors of which leg are broken and what they read, and playback of the test data. */
import { type FaultToggles, JOINTS, type Joint, LEGS, type Leg, describeFaults, faultWindows } from '../logic';
import type { FaultKindName } from '../protocol';
import { grf, refreshView, spans, windowRange } from './results';
import { updateUrl } from './share';
import { render } from '../render';
import { app, channelOf, run, send, showError } from '../state';
import { $ } from '../ui';

export function kindNamed(name: string): FaultKindName {
  const k = app.faultKinds.find((f) => f.name === name) ?? app.faultKinds.find((f) => f.default);
  return k?.name ?? 'zero';
}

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
      l.append(c, ` ${j}`);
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
  if (Object.keys(app.toggles).length === 0 && on) app.faultStart = playback.timer !== null ? playback.sample : 0;
  app.toggles = next;
  await applyFaults();
  await refreshView();
  render();
  updateUrl();
}

export async function applyFaults(): Promise<void> {
  if (!app.snap?.inputNames) return;
  const windows = faultWindows(app.snap.inputNames, channelOf, app.toggles, app.faultStart, FAULT_END);
  await run('Faults', () => send({ kind: 'setFaults', faults: windows }));
  app.learn?.modelChanged();
}

/** "To the end of every file": the largest index a 32-bit Wasm usize holds. */
export const FAULT_END = 0x7fffffff;

export const playback: { timer: number | null; sample: number } = { timer: null, sample: 0 };

export function togglePlay(): void {
  const b = $('play-button');
  if (playback.timer !== null) {
    clearInterval(playback.timer);
    playback.timer = null;
    b.textContent = '▶ Play';
    grf.cursor(null);
    return;
  }
  if (!app.view) return;
  playback.sample = app.view.scoredFrom;
  b.textContent = '■ Stop';
  const fs = app.snap?.options.sample_rate ?? 20;
  playback.timer = window.setInterval(() => {
    if (!app.view) return;
    const speed = Number($('play-speed', HTMLSelectElement).value);
    playback.sample += Math.max(1, Math.round((speed * fs) / 20));
    if (playback.sample >= app.view.time.length) playback.sample = app.view.scoredFrom;
    const now = app.view.time[playback.sample] ?? 0;
    grf.range(windowRange(now));
    grf.cursor(now, spans());
  }, 50);
}

/** Connects the panel's controls. */
export function wireFaults(): void {
  $('play-button').onclick = togglePlay;
}

/** The Faults panel: which legs are broken, as the toggles say. */
export function renderFaults(): void {
  for (const leg of LEGS) $(`fault-${leg}`).setAttribute('aria-pressed', app.toggles[leg] ? 'true' : 'false');
  const said = describeFaults(app.toggles);
  $('fault-summary').textContent = said ? `Broken: ${said}.` : 'No sensor is broken.';
}
