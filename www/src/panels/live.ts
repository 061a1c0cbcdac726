/** The live robot: the simulator in the worker walks, the trained ESN estimates its GRFs a sample at a time. */
import { BASELINE_LABELS, LEGS, fmt, legLabel, legTargets, worstOverFiles } from '../logic';
import { LiveView } from '../plots/live-view';
import type { LiveFrame, Snapshot } from '../messages';
import { app, brokenInputs, channelOf, client, on, run, send } from '../store';
import { $, type CellLike, table } from '../ui';

export const liveState = { running: false, seed: 1 };

export const liveView = new LiveView({
  stage: $('live-stage'),
  host3d: $('live-3d'),
  canvas: $('live-canvas', HTMLCanvasElement),
  legend: $('live-legend'),
  select: $('live-view', HTMLSelectElement),
});

export function renderLiveTable(f: LiveFrame): void {
  const baselineTip = "The same (faulted) torques through a model without a reservoir, fitted on the ESN's training rows: FIR reads each input's last samples, linear the inputs now, static knee the leg's own knee torque; statics J⁻ᵀτ the leg's vertical force from the row's joint angles beside its torques (as the sensor read them), gated statics the same at 0 where its contact trigger says swing.";
  const contactTip = "Stance or swing: the ESN's estimate through the model's contact trigger (a threshold with hysteresis chosen on the training rows), then the simulated force's (above 10 % of its training span).";
  const head: CellLike[] = ['Leg', { text: 'simulated (N)', title: "The simulator's ground reaction force (rapier's contact impulse)" }, { text: 'ESN (N)', title: "The ESN's estimate from the torques" }, ...f.baselines.map((b) => ({ text: `${BASELINE_LABELS[b.kind]} (N)`, title: baselineTip })), { text: 'contact (ESN / simulated)', title: contactTip }];
  const idx = legTargets(f.targetNames, channelOf);
  const rows: CellLike[][] = [];
  for (const leg of LEGS) {
    const k = idx[leg];
    if (k < 0) continue;
    const est = f.estimate[k] ?? NaN;
    // A ground reaction force cannot pull: an estimate under the core's threshold for this
    // target (−5 % of its measured peak) is flagged, not hidden.
    const threshold = worstOverFiles(app.snap?.evaluation ?? null, k, (t) => t.below_zero_threshold);
    const pulls = threshold !== null && est < threshold;
    rows.push([
      { text: `${legLabel(leg, app.snap?.spelling)}${app.toggles[leg] ? ` ⚠ sensors read ${app.toggles[leg]?.kind}` : ''}`, scope: 'row' },
      fmt(f.actual[k], 1),
      { text: `${fmt(est, 1)}${pulls ? ' ⚠' : ''}`, title: pulls ? `Below ${fmt(threshold, 1)} N: a foot cannot pull on the ground` : '' },
      ...f.baselines.map((b) => ({ text: fmt(b.estimate[k], 1), className: 'baseline' })),
      { text: contactText(f.status.contact[k], f.status.measured_above[k], f.actual[k]), testid: `live-contact-${leg}` },
    ]);
  }
  if (f.estimate.length > f.targetNames.length) rows.push([{ text: 'terrain (raw)', scope: 'row' }, { text: `${fmt(f.estimate[f.targetNames.length], 2)} (0 down, 0.5 flat, 1 up)`, colSpan: 2 + f.baselines.length }]);
  table($('live-table'), head, rows);
  // What the estimate is worth right now: inside the washout, or fed what training never saw.
  const flags = $('live-flags');
  flags.dataset.warmup = String(f.status.warmup);
  flags.dataset.outOfRange = String(f.status.out_of_range);
  const said = [
    f.status.warmup ? 'Warming up: the reservoir is still inside its washout since the start, so the estimate is not yet to be trusted.' : '',
    f.status.out_of_range ? '⚠ An input is beyond the training range by more than 10 % of it: the estimate extrapolates.' : '',
  ].filter((x) => x !== '');
  flags.textContent = said.length > 0 ? said.join(' ') : 'Past the washout, every input within the training range.';
}

/** Stance or swing from the model's trigger, then from the measured force ("—" without one). */
function contactText(estimated: boolean | null | undefined, above: number | null | undefined, actual: number | undefined): string {
  if (estimated == null || above == null) return '—';
  const word = (c: boolean) => (c ? 'stance' : 'swing');
  return `${word(estimated)} / ${actual === undefined || Number.isNaN(actual) ? '—' : word(actual > above)}`;
}

/** Ticks the live robot every 50 ms of wall time (× speed); one request in flight at most. */
export async function liveLoop(): Promise<void> {
  while (liveState.running) {
    const t0 = performance.now();
    const samples = Number($('live-speed', HTMLSelectElement).value);
    const frame = await run('Live robot', () => send({ kind: 'liveTick', samples, faults: brokenInputs() }));
    if (!frame || !liveState.running) break;
    const broken = new Set<string>(LEGS.filter((l) => app.toggles[l]));
    await liveView.draw(frame, legTargets(frame.targetNames, channelOf), broken);
    renderLiveTable(frame);
    document.body.dataset.liveT = frame.t.toFixed(2);
    await new Promise((r) => setTimeout(r, Math.max(0, 50 - (performance.now() - t0))));
  }
  stopLive();
}

export function stopLive(): void {
  if (!liveState.running) return;
  liveState.running = false;
  $('live-button').textContent = '▶ Walk';
  $('live-status').textContent = 'Stopped.';
  void client.send({ kind: 'liveStop' }).catch(() => undefined);
}

export async function toggleLive(): Promise<void> {
  if (liveState.running) {
    stopLive();
    return;
  }
  const slope = Number($('live-terrain', HTMLSelectElement).value);
  $('live-status').textContent = 'Standing up…';
  const ok = await run('Live robot', async () => {
    liveView.start(await send({ kind: 'liveStart', slope, seed: liveState.seed++ }));
    return true;
  });
  if (!ok) {
    $('live-status').textContent = 'Could not start.';
    return;
  }
  liveState.running = true;
  $('live-button').textContent = '■ Stop';
  $('live-status').textContent = 'Walking: the ESN sees only the torques it was trained on.';
  void liveLoop();
}

/** Connects the panel's controls. */
export function wireLive(): void {
  $('live-button').onclick = () => void toggleLive();
  on('leaving', stopLive);
  on('redraw', renderLive);
}

/** The live robot's Walk button: off, with the reason, until a model the simulator can feed is trained. */
export function renderLive(s: Snapshot): void {
  const trained = s.inputNames !== null;
  const walk = $('live-button', HTMLButtonElement);
  // Walk needs every model input among the simulator's columns; say why when it cannot run.
  walk.disabled = !trained || s.liveMissing !== null;
  walk.title = !trained ? 'Train a model first' : s.liveMissing !== null ? `The model needs '${s.liveMissing}', which the simulated robot does not have` : '';
  if (!liveState.running)
    liveView.hint(
      !trained
        ? 'Train a model, then press Walk: the robot walks here and the ESN estimates its GRFs.'
        : s.liveMissing === null
          ? 'Press Walk: the robot walks here and the ESN estimates its GRFs.'
          : 'Walk is off for this model: it reads a column the simulated robot does not have.',
    );
  if (trained && !liveState.running)
    $('live-status').textContent =
      s.liveMissing === null
        ? 'Press Walk to run the trained ESN on the live robot.'
        : `Walk is off: this model reads '${s.liveMissing}', a column the simulated robot does not have. Train on the default data (or on logs with its column names) to walk it.`;
}
