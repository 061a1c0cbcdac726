/**
 * The Learn view: short lessons on reservoir computing, each with live figures computed by
 * the core from the model the lab holds (same worker, same session). Which lesson is open
 * lives in the URL's hash (`#lesson=esp`), so a link opens it.
 */
import type { Grid, LessonSizes, Replies, Send, Snapshot, TrainConfig, TrialScore, WasmUrls } from './messages';
import { drawSweep } from './plots/heatmap';
import { Sweep, SweepCancelled } from './sweep';
import { TerrainPlot } from './plots/terrain';
import { renderConfusion } from './confusion';
import { BarPlot, LinePlot } from './plots/lessons';
import { COLORS, ink } from './plots/palette';
import { $ } from './ui';

/** The lessons, in teaching order. */
export const LESSONS = ['update', 'esp', 'memory', 'readout', 'sweep', 'faults', 'terrain'] as const;
/** One lesson. */
export type Lesson = (typeof LESSONS)[number];

/** What the Learn view needs from the page. */
export interface LearnContext {
  /** Sends a request to the worker (the page's, which keeps the snapshot current). */
  send: Send;
  /** Runs `f`, showing a failure in the page's error line (then resolves undefined). */
  run<T>(what: string, f: () => Promise<T>): Promise<T | undefined>;
  /** The session as the worker last reported it. */
  snapshot(): Snapshot | null;
  /** The lessons' figure sizes (from the core). */
  sizes: LessonSizes;
  /** The paper's Table 1 configuration (the core's defaults). */
  table1: TrainConfig;
  /** Trains the lab's model with the lab's fields. */
  train(): Promise<void>;
  /** Starts a sweep worker, and where it loads the Wasm module from. */
  makeSweepWorker: () => Worker;
  wasmUrls: WasmUrls;
  /** Shows an error in the page's error line. */
  showError(message: string): void;
}

/** Eight colours told apart with the common colour-vision deficiencies (Okabe–Ito, grey for yellow; the last is the page's ink, black or white by scheme). */
const EIGHT = ['#0072B2', '#E69F00', '#009E73', '#CC79A7', '#56B4E9', '#D55E00', '#999999', 'ink'];
const colourOf = (c: string): string => (c === 'ink' ? ink().text : c);

/** The lesson named by a URL hash (`#lesson=esp`), or null for the lab. */
export function lessonOf(hash: string): Lesson | null {
  const v = new URLSearchParams(hash.replace(/^#/, '')).get('lesson');
  return LESSONS.find((l) => l === v) ?? null;
}


function slider(id: string): HTMLInputElement {
  return $(id, HTMLInputElement);
}

/** A lesson's ρ and leak sliders, their values shown beside them. */
function readSliders(which: 'esp' | 'memory'): { spectralRadius: number; leakRate: number } {
  const spectralRadius = Number(slider(`${which}-sr`).value);
  const leakRate = Number(slider(`${which}-leak`).value);
  $(`${which}-sr-out`).textContent = spectralRadius.toFixed(2);
  $(`${which}-leak-out`).textContent = leakRate.toFixed(2);
  return { spectralRadius, leakRate };
}

/**
 * Runs `f` with the latest arguments: while one run is in flight, further calls only record
 * their arguments, and the last recorded ones run when it ends (a dragged slider asks for
 * many figures; only the newest matters).
 */
function latest<A extends unknown[]>(f: (...a: A) => Promise<void>): (...a: A) => Promise<void> {
  let running: Promise<void> | null = null;
  let next: A | null = null;
  const go = async (...a: A): Promise<void> => {
    next = a;
    if (running) return running;
    running = (async () => {
      while (next) {
        const args = next;
        next = null;
        await f(...args);
      }
    })();
    try {
      await running;
    } finally {
      running = null;
    }
  };
  return go;
}

/** The Learn view's state and figures. */
export class Learn {
  private open: Lesson | null = null;
  private readonly updateInputs: LinePlot;
  private readonly updateUnits: LinePlot;
  private readonly echo: LinePlot;
  private readonly impulse: LinePlot;
  private readonly memory: LinePlot;
  private readonly betaCurve: LinePlot;
  private weights: BarPlot[] = [];
  private readonly terrain: TerrainPlot;
  private readonly faults: LinePlot;
  private readonly fir: LinePlot;
  /** Lesson controls a shared link set, applied once the model's values are in place. */
  private pendingParams: Record<string, string> = {};
  /** The lesson controls a link carries: id in the page → key in the link. */
  private static readonly SHARED: Record<string, string> = {
    'update-leak': 'update_leak',
    'esp-sr': 'esp_sr',
    'esp-leak': 'esp_leak',
    'memory-sr': 'memory_sr',
    'memory-leak': 'memory_leak',
    'beta-slider': 'beta',
    'fault-leg': 'fault_leg',
  };
  /** Where each shared control started with the current model: a link names only what moved. */
  private baseline: Record<string, string> = {};

  /** The open lesson's controls that moved from where they started, for the link. */
  shareParams(): Record<string, string> {
    const out: Record<string, string> = {};
    if (!this.open) return out;
    for (const [id, key] of Object.entries(Learn.SHARED)) {
      const e = document.getElementById(id);
      if (!(e instanceof HTMLInputElement || e instanceof HTMLSelectElement)) continue;
      if (!e.closest(`#lesson-${this.open}-panel`)) continue;
      const start = this.baseline[id];
      if (start !== undefined && e.value !== start) out[key] = e.value;
    }
    return out;
  }

  /** The lesson controls a shared link carries; they are set once the model is there. */
  restore(params: Record<string, string>): void {
    this.pendingParams = params;
  }

  /** Sets the controls a link carried (after the model's values), once. */
  private applyPending(): void {
    for (const [id, key] of Object.entries(Learn.SHARED)) {
      const v = this.pendingParams[key];
      const e = document.getElementById(id);
      if (v !== undefined && (e instanceof HTMLInputElement || e instanceof HTMLSelectElement)) e.value = v;
    }
    this.pendingParams = {};
  }

  /** The β curve of the current model, or null until asked for (a model change clears it). */
  private curve: Replies['betaCurve'] | null = null;
  /** What the figures were computed for: the model changes it. */
  private modelKey = '';

  constructor(private readonly ctx: LearnContext) {
    const inputs = [0, 1].map((i) => ({ label: `input ${i + 1}`, stroke: colourOf(EIGHT[i] ?? COLORS.predicted), width: 2 }));
    this.updateInputs = new LinePlot($('update-inputs'), { xLabel: 'time (s)', yLabel: 'torque (normalised)', lines: inputs, height: 200 });
    this.updateUnits = new LinePlot($('update-units'), { xLabel: 'time (s)', yLabel: 'state x(n)', lines: EIGHT.map((c, i) => ({ label: `unit ${i}`, stroke: colourOf(c), width: 1.5 })), height: 220 });
    this.echo = new LinePlot($('echo-plot'), { xLabel: 'time (s)', yLabel: '‖x_a − x_b‖', logY: true, yRange: [1e-8, 1e2], lines: [{ label: 'distance', stroke: COLORS.predicted }] });
    this.impulse = new LinePlot($('impulse-plot'), { xLabel: 'time after the impulse (s)', yLabel: '‖x′ − x‖', logY: true, yRange: [1e-8, 10], lines: [{ label: 'distance', stroke: COLORS.predicted }], height: 200 });
    this.memory = new LinePlot($('memory-plot'), { xLabel: 'delay k (samples)', yLabel: 'MC(k)', yRange: [0, 1.05], lines: [{ label: 'MC(k)', stroke: COLORS.decision }], height: 200 });
    this.betaCurve = new LinePlot($('beta-curve'), {
      xLabel: 'ridge β',
      yLabel: 'NMSE (mean over legs)',
      logX: true,
      logY: true,
      lines: [
        { label: 'training rows', stroke: COLORS.actual, width: 3 },
        { label: 'test rows', stroke: COLORS.predicted },
      ],
    });
    this.terrain = new TerrainPlot($('lesson-terrain'));
    this.faults = new LinePlot($('fault-plot'), {
      xLabel: 'time (s)',
      yLabel: 'GRF (N)',
      lines: [
        { label: 'measured', stroke: COLORS.actual, width: 3 },
        { label: 'trained without faults', stroke: COLORS.filtered },
        { label: 'trained with faults', stroke: COLORS.predicted },
        { label: 'FIR, trained with faults', stroke: COLORS.baseline, width: 1.5, dash: [6, 4] },
      ],
      height: 260,
    });
    this.fir = new LinePlot($('lesson-fir'), {
      xLabel: 'time (s)',
      yLabel: 'GRF (N)',
      lines: [
        { label: 'measured', stroke: COLORS.actual, width: 3 },
        { label: 'ESN', stroke: COLORS.predicted, width: 1.5 },
        { label: 'FIR', stroke: COLORS.baseline, width: 1.5, dash: [6, 4] },
      ],
      height: 240,
    });
    $('fir-leg', HTMLSelectElement).onchange = () => void this.drawFir();
    $('fir-file', HTMLSelectElement).onchange = () => void this.drawFir();
    $('fault-leg', HTMLSelectElement).onchange = () => void this.drawFaults();
    $('fault-file', HTMLSelectElement).onchange = () => void this.drawFaults();
    $('terrain-file', HTMLSelectElement).onchange = () => void this.drawTerrain();
    slider('update-leak').addEventListener('input', () => void this.drawUpdate());
    $('update-model', HTMLButtonElement).onclick = () => this.resetSliders('update', 'model');
    for (const id of ['esp-sr', 'esp-leak']) slider(id).addEventListener('input', () => void this.drawEcho());
    for (const id of ['memory-sr', 'memory-leak']) slider(id).addEventListener('input', () => void this.drawMemory());
    slider('beta-slider').addEventListener('input', () => void this.drawWeights());
    for (const which of ['esp', 'memory'] as const) {
      $(`${which}-model`, HTMLButtonElement).onclick = () => this.resetSliders(which, 'model');
      $(`${which}-table1`, HTMLButtonElement).onclick = () => this.resetSliders(which, 'table1');
    }
    for (const b of document.querySelectorAll<HTMLButtonElement>('[data-lesson-train]')) b.onclick = () => void this.ctx.train();
    $('sweep-run', HTMLButtonElement).onclick = () => void this.runSweep();
    $('sweep-cancel', HTMLButtonElement).onclick = () => this.sweep?.cancel();
    window.addEventListener('hashchange', () => this.show(lessonOf(location.hash)));
    // The nav changes the lesson only: the rest of the link (fields, faults) stays.
    for (const a of document.querySelectorAll<HTMLAnchorElement>('#lesson-nav a')) {
      a.addEventListener('click', (e) => {
        e.preventDefault();
        const q = new URLSearchParams(location.hash.replace(/^#/, ''));
        const lesson = lessonOf(a.hash);
        if (lesson) q.set('lesson', lesson);
        else q.delete('lesson');
        location.hash = q.toString();
      });
    }
  }

  /** Shows the lesson the URL names (or the lab) and draws its figures. */
  start(): void {
    const s = this.ctx.sizes;
    const beta = slider('beta-slider');
    beta.min = String(s.log10_beta[0]);
    beta.max = String(s.log10_beta[1]);
    this.show(lessonOf(location.hash));
  }

  /** The model or its runs changed (training, an import, a fault): redraw the open lesson. */
  modelChanged(): void {
    this.curve = null;
    this.modelKey = '';
    if (this.open) void this.draw();
  }

  private show(lesson: Lesson | null): void {
    this.open = lesson;
    $('learn').hidden = lesson === null;
    $('lab').hidden = lesson !== null;
    for (const l of LESSONS) $(`lesson-${l}-panel`).hidden = l !== lesson;
    for (const a of document.querySelectorAll<HTMLAnchorElement>('#lesson-nav a')) {
      const current = lessonOf(a.hash) === lesson;
      if (current) a.setAttribute('aria-current', 'page');
      else a.removeAttribute('aria-current');
    }
    if (lesson) void this.draw();
  }

  /** The file the lessons drive the reservoir with: the first training file. */
  private file(): string | null {
    const files = this.ctx.snapshot()?.files ?? [];
    return (files.find((f) => f.role === 'train') ?? files[0])?.name ?? null;
  }

  private trained(): boolean {
    return (this.ctx.snapshot()?.targetNames ?? null) !== null;
  }

  private async draw(): Promise<void> {
    const ready = this.trained();
    for (const n of document.querySelectorAll<HTMLElement>('.needs-model')) n.hidden = ready;
    for (const f of document.querySelectorAll<HTMLElement>('.lesson-figures')) f.hidden = !ready;
    if (!ready) return;
    const snap = this.ctx.snapshot();
    const r = snap?.config.reservoir;
    const key = JSON.stringify([snap?.config, snap?.evaluation?.nmse]);
    if (r && key !== this.modelKey) {
      // Each lesson's sliders start at the model's values, lesson 2's at Table 1's (the
      // network its text speaks of: a validated lab model may have another leak rate);
      // a shared link's then apply.
      this.modelKey = key;
      this.resetSliders('update');
      this.resetSliders('esp', 'table1');
      this.resetSliders('memory');
      for (const id of Object.keys(Learn.SHARED)) {
        const e = document.getElementById(id);
        if (e instanceof HTMLInputElement || e instanceof HTMLSelectElement) this.baseline[id] = e.value;
      }
      this.applyPending();
    }
    for (const n of document.querySelectorAll<HTMLElement>('[data-lesson-file]')) n.textContent = this.file() ?? '';
    if (this.open === 'update') await this.drawUpdate();
    else if (this.open === 'esp') await this.drawEcho();
    else if (this.open === 'memory') await this.drawMemory();
    else if (this.open === 'readout') await this.drawReadout();
    else if (this.open === 'sweep') $('sweep-run', HTMLButtonElement).disabled = this.sweep !== null;
    else if (this.open === 'faults') await this.drawFaults();
    else if (this.open === 'terrain') await this.drawTerrain();
  }

  /** Sets a lesson's sliders (ρ and leak; lesson 1 has leak only) to the model's values or Table 1's. */
  private resetSliders(which: 'update' | 'esp' | 'memory', to: 'model' | 'table1' = 'model'): void {
    const r = to === 'table1' ? this.ctx.table1.reservoir : this.ctx.snapshot()?.config.reservoir;
    if (!r) return;
    if (which !== 'update') slider(`${which}-sr`).value = String(r.spectral_radius);
    slider(`${which}-leak`).value = String(r.leak_rate);
    if (this.open === which) void (which === 'update' ? this.drawUpdate() : which === 'esp' ? this.drawEcho() : this.drawMemory());
  }

  private readonly drawUpdate = latest(async () => {
    const file = this.file();
    const snap = this.ctx.snapshot();
    if (!file || !snap) return;
    const n = snap.config.reservoir.units;
    const units = [...new Set(EIGHT.map((_, i) => Math.round((i * (n - 1)) / (EIGHT.length - 1))))];
    const leakRate = Number(slider('update-leak').value);
    $('update-leak-out').textContent = leakRate.toFixed(2);
    const d = await this.ctx.run('Lesson', () => this.ctx.send({ kind: 'lessonUpdate', file, count: 120, units, leakRate }));
    if (!d) return;
    // The first leg's two torques: all eight at once hide the rhythm in their tangle.
    this.updateInputs.set(d.time, d.inputs.slice(0, 2), null, d.inputNames.slice(0, 2));
    this.updateUnits.set(d.time, d.traces, null, d.units.map((u) => `unit ${u}`));
    $('update-legend').textContent = `The reservoir reads all ${d.inputNames.length} inputs (${d.inputNames.join(', ')}); the top plot shows the first two.`;
    $('update-speed').textContent = `now, at a = ${leakRate.toFixed(2)}, a unit moves ${d.stepChange.toFixed(4)} a sample on average (all ${n} units, these 6 s).`;
    $('update-inputs').dataset.stepChange = String(d.stepChange);
    $('update-inputs').dataset.state = 'ready';
  });

  private readonly drawEcho = latest(async () => {
    const file = this.file();
    if (!file || !this.trained()) return;
    const { spectralRadius, leakRate } = readSliders('esp');
    const d = await this.ctx.run('Lesson', () => this.ctx.send({ kind: 'lessonEcho', file, spectralRadius, leakRate, seed: 1 }));
    if (!d) return;
    this.echo.set(d.time, [d.distance]);
    const fig = $('lesson-esp');
    const last = d.distance[d.distance.length - 1] ?? NaN;
    fig.dataset.last = String(last);
    fig.dataset.spectralRadius = String(spectralRadius);
    fig.dataset.state = 'ready';
    const seconds = d.time[d.time.length - 1] ?? 0;
    // Whether the copies met, for tests and for anyone reading the page's state.
    $('esp-verdict').dataset.met = String(last < 1e-4);
    $('esp-verdict').textContent =
      last < 1e-4
        ? `ρ = ${spectralRadius.toFixed(2)}, leak ${leakRate.toFixed(2)}: after ${seconds.toFixed(0)} s the copies are ${last.toExponential(1)} apart — they met: the state forgot where it started.`
        : `ρ = ${spectralRadius.toFixed(2)}, leak ${leakRate.toFixed(2)}: after ${seconds.toFixed(0)} s the copies are still ${last.toPrecision(2)} apart — no echo state property here.`;
  });

  private readonly drawMemory = latest(async () => {
    const file = this.file();
    if (!file || !this.trained()) return;
    const { spectralRadius, leakRate } = readSliders('memory');
    const d = await this.ctx.run('Lesson', () => this.ctx.send({ kind: 'lessonMemory', file, spectralRadius, leakRate, channel: 0 }));
    if (!d) return;
    this.impulse.set(d.impulseTime, [d.impulse]);
    this.memory.set(d.delay, [d.capacity]);
    const fig = $('lesson-memory');
    fig.dataset.total = String(d.total);
    fig.dataset.state = 'ready';
    $('memory-total').textContent = `ρ = ${spectralRadius.toFixed(2)}, leak ${leakRate.toFixed(2)}, input ${d.inputName}: memory capacity Σ MC(k) = ${d.total.toFixed(1)} of at most ${d.units} (one per unit); MC(1) = ${(d.capacity[0] ?? 0).toFixed(2)}.`;
  });

  private async drawReadout(): Promise<void> {
    if (!this.curve) {
      const [lo, hi] = this.ctx.sizes.log10_beta;
      const betas = Array.from({ length: 49 }, (_, i) => 10 ** (lo + ((hi - lo) * i) / 48));
      const c = await this.ctx.run('Lesson', () => this.ctx.send({ kind: 'betaCurve', betas }));
      if (!c) return;
      this.curve = c;
      $('beta-curve').dataset.points = String(c.beta.length);
    }
    await this.drawWeights();
    await this.drawFir();
  }

  /** Lesson 4's last figure: the ESN and the FIR baseline on the same 10 s of scored rows. */
  private readonly drawFir = latest(async () => {
    const file = this.fillFiles($('fir-file', HTMLSelectElement));
    const snap = this.ctx.snapshot();
    const result = snap?.evaluation?.files.find((f) => f.name === file);
    if (!file || !snap || !result) return;
    const leg = $('fir-leg', HTMLSelectElement).value;
    const v = await this.ctx.run('Lesson', () => this.ctx.send({ kind: 'view', file }));
    if (!v) return;
    const k = v.targetNames.findIndex((n) => snap.channels[n]?.leg === leg);
    const fig = $('lesson-fir');
    const fir = v.fir?.[k];
    const esnScore = result.scores.targets[k];
    const firScore = result.scores.baselines.fir?.targets[k];
    if (k < 0 || !fir || !esnScore || !firScore) {
      $('fir-summary').textContent = k < 0 ? `The model has no ${leg} target.` : 'No FIR baseline was fitted for this model.';
      fig.dataset.state = 'none';
      return;
    }
    const rate = snap.options.sample_rate;
    const [a, b] = [v.scoredFrom, Math.min(v.time.length, v.scoredFrom + Math.round(10 * rate))];
    const cut = (x: Float64Array | undefined): Float64Array => (x ?? new Float64Array(0)).subarray(a, b);
    this.fir.set(cut(v.time), [cut(v.actual[k]), cut(v.predicted[k]), cut(fir)]);
    const [e, f] = [esnScore.nmse, firScore.nmse];
    const window = `${v.firLags} samples (${(v.firLags / rate).toFixed(2)} s)`;
    const verdict = e < f ? `the reservoir's states fit ${((1 - e / f) * 100).toFixed(0)} % less error than the torques' last ${window}` : `here the last ${window} of torques do as well as the reservoir or better: its memory buys nothing on this leg`;
    $('fir-summary').textContent = `${v.targetNames[k]} on ${file}'s scored rows (${result.scores.samples} samples): NMSE ${e.toFixed(4)} for the ESN, ${f.toFixed(4)} for the FIR — ${verdict}.`;
    fig.dataset.esnNmse = String(e);
    fig.dataset.firNmse = String(f);
    fig.dataset.state = 'ready';
  });

  private readonly drawWeights = latest(async () => {
    if (!this.trained()) return;
    const beta = 10 ** Number(slider('beta-slider').value);
    $('beta-out').textContent = beta.toExponential(0);
    const w = await this.ctx.run('Lesson', () => this.ctx.send({ kind: 'betaWeights', beta }));
    if (!w) return;
    const root = $('beta-weights');
    if (this.weights.length !== w.targetNames.length) {
      root.replaceChildren();
      this.weights = w.targetNames.map((name) => {
        const div = document.createElement('div');
        div.className = 'plot';
        root.append(div);
        return new BarPlot(div, `${name} weights`, 'weight');
      });
    }
    w.weights.forEach((ys, i) => this.weights[i]?.set(w.feature, ys, w.range));
    if (this.curve) {
      this.betaCurve.set(this.curve.beta, [this.curve.train, this.curve.test], beta);
      const i = this.nearest(this.curve.beta, beta);
      const best = this.nearest(this.curve.test, Math.min(...this.curve.test));
      $('beta-summary').textContent = `β = ${beta.toExponential(0)}: NMSE ${(this.curve.train[i] ?? NaN).toFixed(4)} on the training rows, ${(this.curve.test[i] ?? NaN).toFixed(4)} on the test rows. The test rows' least: ${(this.curve.test[best] ?? NaN).toFixed(4)} at β = ${(this.curve.beta[best] ?? NaN).toExponential(0)}.`;
    }
    $('beta-curve').dataset.beta = String(beta);
    $('beta-curve').dataset.state = 'ready';
  });

  /** Fills a file select with the evaluated files, keeping its choice, else the first test file. */
  private fillFiles(sel: HTMLSelectElement): string {
    const snap = this.ctx.snapshot();
    const files = snap?.evaluation?.files.map((f) => f.name) ?? [];
    if (files.join() !== [...sel.options].map((o) => o.value).join()) {
      const keep = sel.value;
      sel.replaceChildren(...files.map((f) => new Option(f, f)));
      // The first test file: the one the readouts never saw.
      const test = snap?.files.find((f) => f.role === 'test')?.name;
      sel.value = files.includes(keep) ? keep : (test ?? files[0] ?? '');
    }
    return sel.value;
  }

  private readonly drawFaults = latest(async () => {
    const file = this.fillFiles($('fault-file', HTMLSelectElement));
    const legValue = $('fault-leg', HTMLSelectElement).value;
    const leg = (['FL', 'FR', 'HL', 'HR'] as const).find((l) => l === legValue) ?? 'FR';
    if (!file) return;
    const rate = this.ctx.snapshot()?.options.sample_rate ?? 20;
    // 20 s of fault from 40 s on: well after the washout, long enough to see the estimate settle.
    const [start, end] = [Math.round(40 * rate), Math.round(60 * rate)];
    $('fault-summary-lesson').textContent = 'Training the two networks (once per model)…';
    const d = await this.ctx.run('Lesson', () => this.ctx.send({ kind: 'lessonFaults', file, leg, start, end }));
    if (!d) return;
    this.faults.set(d.time, [d.truth, d.plain, d.trained, d.fir], null, null, d.fault);
    const fig = $('lesson-faults');
    fig.dataset.plainNmse = String(d.plainNmse);
    fig.dataset.trainedNmse = String(d.trainedNmse);
    fig.dataset.firNmse = String(d.firNmse);
    fig.dataset.state = 'ready';
    $('fault-summary-lesson').textContent = `${d.target} while ${d.broken.join(' and ')} read 0 N·m (shaded, ${d.fault[0]}–${d.fault[1]} s): NMSE over the fault ${d.plainNmse.toFixed(3)} for the network trained without faults, ${d.trainedNmse.toFixed(3)} for the one trained with them. Without a reservoir, the FIR baseline (ridge on the inputs' last samples) trained with the same faults: ${d.firNmse.toFixed(3)}; without them: ${d.plainFirNmse.toFixed(3)}.`;
  });

  private readonly drawTerrain = latest(async () => {
    const file = this.fillFiles($('terrain-file', HTMLSelectElement));
    if (!file) return;
    const v = await this.ctx.run('Lesson', () => this.ctx.send({ kind: 'view', file }));
    if (!v) return;
    const fig = $('lesson-terrain');
    if (v.terrain) {
      const [raw, filtered, truth, decided] = v.terrain;
      this.terrain.set(v.time, raw ?? new Float64Array(0), filtered ?? new Float64Array(0), truth ?? new Float64Array(0), decided ?? new Float64Array(0), v.terrainRange, v.terrainTrained);
      fig.dataset.state = 'ready';
    } else {
      this.terrain.clear('No terrain readout: the training data need terrain labels of at least two classes.');
      fig.dataset.state = 'none';
    }
    renderConfusion($('lesson-confusion'), this.ctx.snapshot()?.evaluation ?? null);
    fig.dataset.file = file;
  });

  private sweep: Sweep | null = null;

  /** Scores the grid on every core, filling the heat map cell by cell. */
  private async runSweep(): Promise<void> {
    const fig = $('sweep-heatmap');
    const run = $('sweep-run', HTMLButtonElement);
    const cancel = $('sweep-cancel', HTMLButtonElement);
    const data = await this.ctx.run('Sweep', () => this.ctx.send({ kind: 'tuneData', grid: '' }));
    if (!data) return;
    const workers = Math.max(1, navigator.hardwareConcurrency || 2);
    const cells = data.grid.spectral_radius.length * data.grid.leak_rate.length;
    fig.dataset.filled = '0';
    fig.dataset.total = String(cells);
    fig.dataset.state = 'running';
    delete fig.dataset.ms;
    const scores: TrialScore[] = [];
    const progress = $('sweep-progress', HTMLProgressElement);
    progress.max = data.trials;
    progress.value = 0;
    run.disabled = true;
    cancel.disabled = false;
    const t0 = performance.now();
    this.sweep = new Sweep(this.ctx.makeSweepWorker, this.ctx.wasmUrls);
    $('sweep-summary').textContent = `Scoring ${data.trials} trials (${cells} cells × ${data.grid.seeds} reservoir seeds) on ${workers} workers…`;
    // The FIR baseline on the same validation rows, fitted meanwhile by the lab's worker.
    const firNmse = this.ctx.send({ kind: 'sweepBaseline' }).catch(() => null);
    try {
      await this.sweep.run(data, workers, (_i, score) => {
        scores.push(score);
        progress.value = scores.length;
        void this.drawCells(data.grid, scores);
      });
      await this.drawCells(data.grid, scores);
      const ms = performance.now() - t0;
      fig.dataset.ms = String(ms);
      fig.dataset.state = 'done';
      const best = scores.reduce((a, b) => (b.validation_nmse < a.validation_nmse ? b : a));
      const fir = await firNmse;
      if (fir !== null) fig.dataset.firNmse = String(fir);
      const versus = fir === null ? '' : ` Without a reservoir, the FIR baseline scores ${fir.toFixed(4)} on the same rows: ${best.validation_nmse < fir ? `the best cell beats it by ${Math.round(100 * (1 - best.validation_nmse / fir))} %` : 'no cell beats it'}.`;
      $('sweep-summary').textContent = `${data.trials} trials in ${(ms / 1000).toFixed(1)} s on ${workers} workers. Best trial: ρ ${best.spectral_radius}, leak ${best.leak_rate}, seed ${best.seed} (validation NMSE ${best.validation_nmse.toFixed(4)}).${versus} Set those in the lab and train to use it.`;
    } catch (e) {
      fig.dataset.state = 'stopped';
      if (e instanceof SweepCancelled) $('sweep-summary').textContent = `Cancelled after ${scores.length} of ${data.trials} trials.`;
      else this.ctx.showError(`Sweep: ${e instanceof Error ? e.message : String(e)}`);
    } finally {
      run.disabled = false;
      cancel.disabled = true;
      this.sweep = null;
    }
  }

  private readonly drawCells = latest(async (grid: Grid, scores: TrialScore[]) => {
    const c = await this.ctx.run('Sweep', () => this.ctx.send({ kind: 'sweepCells', grid, scores: [...scores] }));
    if (!c) return;
    const t1 = this.ctx.table1.reservoir;
    drawSweep($('sweep-canvas', HTMLCanvasElement), {
      spectralRadius: grid.spectral_radius,
      leakRate: grid.leak_rate,
      cells: c.cells,
      best: c.best,
      range: c.range,
      mark: { spectralRadius: t1.spectral_radius, leakRate: t1.leak_rate },
    });
    // Only ever up: a late reply of fewer scores must not lower the count.
    const fig = $('sweep-heatmap');
    fig.dataset.filled = String(Math.max(Number(fig.dataset.filled ?? 0), c.filled));
  });

  /** The index of the value of `xs` nearest `x` (in log terms for β). */
  private nearest(xs: Float64Array, x: number): number {
    let best = 0;
    xs.forEach((v, i) => {
      if (Math.abs(Math.log(v / x)) < Math.abs(Math.log((xs[best] ?? v) / x))) best = i;
    });
    return best;
  }
}
