/** Inside the reservoir: eigenvalues, the state heatmap and the two teaching sliders that retrain. */
import { type StatesView, drawEigenvalues, drawStates, stateAt } from '../plots/teach';
import type { Snapshot } from '../messages';
import { on, publish, run, send } from '../store';
import { $ } from '../ui';

/** The heatmap as last drawn, for its hover read-out. */
export let statesView: StatesView | null = null;

export async function refreshTeach(file: string): Promise<void> {
  // 6 s after the washout: a few trot cycles, each sample still a visible column.
  const t = await run('Teaching panel', () => send({ kind: 'teach', file, count: 120 }));
  if (!t) return;
  drawEigenvalues($('eigen-canvas', HTMLCanvasElement), t.eigRe, t.eigIm, t.spectralRadius);
  statesView = { deviation: t.deviation, scale: t.scale, units: t.units, order: t.order, from: t.statesFrom / t.rate, rate: t.rate };
  drawStates($('states-canvas', HTMLCanvasElement), statesView);
}

export function hoverStates(e: MouseEvent): void {
  const canvas = $('states-canvas', HTMLCanvasElement);
  const out = $('states-readout');
  const r = canvas.getBoundingClientRect();
  const k = Number(canvas.dataset.designWidth ?? canvas.width) / Math.max(1, r.width);
  const at = statesView ? stateAt(canvas, statesView, (e.clientX - r.left) * k, (e.clientY - r.top) * k) : null;
  out.textContent = at ? `unit ${at.unit}, t = ${at.seconds.toFixed(2)} s: x − its mean = ${at.value >= 0 ? '+' : ''}${at.value.toFixed(3)}` : 'Point at the heatmap to read a state.';
}

/** Sets a slider to `v`, widening its range when the field went past it, so that it never shows another value than the model's. */
export function setSlider(id: string, out: string, v: number): void {
  const el = $(id, HTMLInputElement);
  el.dataset.max ??= el.max;
  el.max = String(Math.max(Number(el.dataset.max), v));
  el.value = String(v);
  $(out).textContent = v.toFixed(2);
}

/** The teaching sliders show the model's leak rate and spectral radius. */
export function renderReservoir(s: Snapshot): void {
  setSlider('leak-slider', 'leak-out', s.config.reservoir.leak_rate);
  setSlider('sr-slider', 'sr-out', s.config.reservoir.spectral_radius);
}

export function sliderRetrain(slider: string, param: string, out: string): void {
  const el = $(slider, HTMLInputElement);
  el.oninput = () => ($(out).textContent = Number(el.value).toFixed(2));
  el.onchange = () => {
    $(`param-${param}`, HTMLInputElement).value = el.value;
    void publish('trainRequested', undefined);
  };
}

/** Connects the panel's controls. */
export function wireReservoir(): void {
  $('states-canvas').addEventListener('mousemove', hoverStates);
  sliderRetrain('leak-slider', 'leak_rate', 'leak-out');
  sliderRetrain('sr-slider', 'spectral_radius', 'sr-out');
  on('view', refreshTeach);
  on('redraw', renderReservoir);
}
