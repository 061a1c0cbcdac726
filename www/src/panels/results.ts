/** The results: the GRF and terrain plots of the shown file, the scores with their baselines, and the PNG export. */
import { renderConfusion } from '../confusion';
import { LEGS, baselineSummary, fmt, legLabel, legTargets, terrainBaselineSummary, worstOverFiles } from '../logic';
import { GrfPlots, type Span } from '../plots/grf';
import { COLORS } from '../plots/palette';
import { TerrainPlot } from '../plots/terrain';
import type { ContactScores, Evaluation, FileResult, Role, Snapshot } from '../messages';
import { app, channelOf, on, publish, run, send } from '../store';
import { $, type CellLike, download, table } from '../ui';

export const grf = new GrfPlots($('grf-plots'), LEGS);

export const terrainPlot = new TerrainPlot($('terrain-plot'));

/** The GRF plots' time window: its length from the select, its start from the slider. */
export function windowRange(at?: number): [number, number] {
  if (!app.view) return [0, 1];
  const t = app.view.time;
  const t0 = t[app.view.scoredFrom] ?? 0;
  const t1 = t[t.length - 1] ?? 1;
  const len = Number($('grf-window', HTMLSelectElement).value);
  if (!(len > 0) || len >= t1 - t0) return [t0, t1];
  const pos = $('grf-pos', HTMLInputElement);
  if (at !== undefined) pos.value = String(Math.min(1, Math.max(0, (at - t0 - len / 2) / (t1 - t0 - len))));
  const start = t0 + Number(pos.value) * (t1 - t0 - len);
  return [start, start + len];
}

export function spans(): Span[][] {
  if (!app.view) return [];
  const t = app.view.time;
  const end = t[t.length - 1] ?? 0;
  const v = app.view;
  const at = (i: number) => t[Math.min(i, t.length - 1)] ?? 0;
  // Warm-up, then (a training file) the rows learned, then what training never saw.
  const shared: Span[] = [];
  if (v.warmUp > 0) shared.push({ from: 0, to: at(v.warmUp), color: COLORS.warmUp });
  if (v.scoredFrom > v.warmUp) shared.push({ from: at(v.warmUp), to: at(v.scoredFrom), color: COLORS.train });
  for (let k = 0; k + 1 < v.outOfRange.length; k += 2) shared.push({ from: at(v.outOfRange[k] ?? 0), to: at(v.outOfRange[k + 1] ?? 0), color: COLORS.outOfRange });
  return LEGS.map((leg) => {
    const out = [...shared];
    if (app.toggles[leg]) out.push({ from: t[Math.max(app.faultStart, app.view?.scoredFrom ?? 0)] ?? 0, to: end, color: COLORS.fault });
    return out;
  });
}

export async function refreshView(): Promise<void> {
  if (!app.snap?.evaluation) {
    app.view = null;
    grf.clear(app.snap && app.snap.files.length > 0 ? 'Not trained yet: press Train to plot the estimates of this dataset.' : 'No files in this dataset.');
    terrainPlot.clear('No terrain readout yet.');
    return;
  }
  const sel = $('view-file', HTMLSelectElement);
  const names = app.snap.evaluation.files.map((f) => f.name);
  const file = names.includes(sel.value) ? sel.value : (names[0] ?? '');
  const v = await run('Plot', () => send({ kind: 'view', file }));
  if (!v) return;
  app.view = v;
  // Which file the plots and the CSV export show, and its marks, for tests.
  document.body.dataset.viewFile = v.file;
  document.body.dataset.viewWarmUp = String(v.warmUp);
  document.body.dataset.viewOutOfRange = String(v.outOfRange.length / 2);
  const idx = legTargets(v.targetNames, channelOf);
  const order = LEGS.map((l) => idx[l]);
  grf.set(
    v.time,
    order.map((i) => v.actual[i] ?? new Float64Array(v.time.length)),
    order.map((i) => v.predicted[i] ?? new Float64Array(v.time.length)),
    v.fir ? order.map((i) => v.fir?.[i] ?? new Float64Array(v.time.length).fill(NaN)) : null,
    v.statics ? order.map((i) => v.statics?.[i] ?? new Float64Array(v.time.length).fill(NaN)) : null,
    LEGS.map((l, k) => `${legLabel(l, app.snap?.spelling)} — ${v.targetNames[order[k] ?? -1] ?? 'no target'}${app.toggles[l] ? ` (sensors read ${app.toggles[l]?.kind})` : ''}`),
    spans(),
    windowRange(),
  );
  if (v.terrain) {
    const [raw, filt, truth, dec] = v.terrain;
    terrainPlot.set(v.time, raw!, filt!, truth!, dec!, v.terrainRange, v.terrainTrained);
  } else {
    terrainPlot.clear('No terrain readout: the training data need terrain labels (a terrain column, or a terrain per file) of at least two classes.');
  }
  await publish('view', file);
}

/** The worst file's share of estimates below 0 N for target `i`, flagged from 10 % (a healthy model has a few per cent, feet in the air estimated just below 0); "—" when the target may be negative. */
export function belowZero(ev: Evaluation | null, i: number): string {
  const worst = worstOverFiles(ev, i, (t) => t.below_zero);
  if (worst === null) return '—';
  return `${(100 * worst).toFixed(1)} %${worst >= 0.1 ? ' ⚠' : ''}`;
}

/** What a file's row in the scores says of its rows: a training file's held-out tail, a validation file. */
/** Touchdown and lift-off timing errors, ms, or "—". */
function contactTiming(c: ContactScores | null | undefined): string {
  if (!c || c.touchdown_ms == null || c.liftoff_ms == null) return '—';
  return `${c.touchdown_ms.toFixed(0)} · ${c.liftoff_ms.toFixed(0)} ms`;
}

/** How many of a file's samples its warm-up took, and how. */
function warmUpText(f: FileResult): string {
  if (f.warm_up_cycle != null) return `0 (primed: its ${f.warm_up_cycle}-sample opening cycle replayed)`;
  return f.warm_up_lost > 0 ? `${f.warm_up_lost} (washout)` : '0';
}

function fileNote(role: Role | undefined, scoredFrom: number): string {
  if (role === 'validation') return ' (validation: chose the model, not in the pooled scores)';
  return role === 'train' && scoredFrom > 0 ? ' (held-out tail)' : '';
}

export function renderMetrics(ev: Evaluation | null, targetNames: string[] | null): void {
  const below = "Share of the ESN's estimates below 0 N by more than 5 % of the measured peak, in the worst file (⚠ from 10 %): a foot cannot pull on the ground";
  const pooled = 'Pooled over the scored rows of every file but the validation files, which chose the model';
  const units = "in the target's own units (newtons for a ground reaction force)";
  const head: CellLike[] = [
    'Leg',
    { text: 'R (all test data)', title: pooled },
    { text: 'FIR R', title: `The FIR baseline (ridge on the inputs' last samples, no reservoir) on the same rows. ${pooled}` },
    { text: 'statics R', title: `The physics baseline on the same rows: each leg's vertical force from its Hip2 and Knee torques and angles, F = −J(q)⁻ᵀτ (the log's own joint angles; thigh and shank fitted on the training rows), 0 in swing by its own contact trigger; — where the log has no joint angles. ${pooled}` },
    { text: 'RMSE', title: `Root-mean-square error ${units}. ${pooled}` },
    { text: 'p95 |error|', title: `The error one sample in twenty exceeds, ${units}. ${pooled}` },
    { text: 'peak |error|', title: `The largest error, ${units}. ${pooled}` },
    { text: 'contact F1', title: `Stance and swing from the estimate (a threshold with hysteresis chosen on the training rows) against the measured force's (above 10 % of its training span): the F1 of the per-sample contact. ${pooled}` },
    { text: 'touchdown · lift-off', title: `Mean |estimated − measured| time of each touchdown and each lift-off, ms (matched within half a stride). ${pooled}` },
    ...(ev?.files.map((f) => `R · ${f.name}`) ?? []),
    ...(ev?.files.map((f) => `NMSE · ${f.name}`) ?? []),
    { text: 'below 0 N', title: below },
  ];
  const idx = legTargets(targetNames ?? [], channelOf);
  const legRows = LEGS.map((leg): CellLike[] => {
    const i = idx[leg];
    return [
      { text: legLabel(leg, app.snap?.spelling) + (app.toggles[leg] ? ` ⚠ ${app.toggles[leg]?.kind}` : ''), scope: 'row' },
      { text: fmt(ev ? ev.target_r[i] : null), testid: `metric-r-${leg}` },
      { text: fmt(ev?.baselines.fir?.targets[i]?.pearson_r), testid: `metric-fir-r-${leg}` },
      { text: fmt(ev?.baselines.physics_gated?.targets[i]?.pearson_r), testid: `metric-physics-r-${leg}` },
      { text: fmt(ev?.targets[i]?.rmse, 2), testid: `metric-rmse-${leg}` },
      { text: fmt(ev?.targets[i]?.p95_abs_error, 2), testid: `metric-p95-${leg}` },
      { text: fmt(ev?.targets[i]?.peak_abs_error, 2), testid: `metric-peak-${leg}` },
      { text: fmt(ev?.targets[i]?.contact?.f1), testid: `metric-contact-f1-${leg}` },
      { text: contactTiming(ev?.targets[i]?.contact), testid: `metric-contact-ms-${leg}` },
      // Each file's R and NMSE with the FIR baseline's for the same leg beside them.
      ...(ev?.files.map((f) => {
        const fir = f.scores.baselines.fir?.targets[i];
        return `${fmt(f.scores.targets[i]?.pearson_r)}${fir ? `\nFIR ${fmt(fir.pearson_r)}` : ''}`;
      }) ?? []),
      ...(ev?.files.map((f) => {
        const fir = f.scores.baselines.fir?.targets[i];
        return `${fmt(f.scores.targets[i]?.nmse, 4)}${fir ? `\nFIR ${fmt(fir.nmse, 4)}` : ''}`;
      }) ?? []),
      { text: belowZero(ev, i), testid: `metric-below-zero-${leg}` },
    ];
  });
  table($('leg-metrics'), head, legRows);
  const without = ev ? baselineSummary(ev.baselines).replaceAll('\n', ', ') : '—';
  $('overall').textContent = ev
    ? `All legs: R ${fmt(ev.pearson_r)} · MSE ${fmt(ev.mse, 4)} · NMSE ${fmt(ev.nmse, 4)} (normalised units)${without === '—' ? '' : ` · without a reservoir, NMSE: ${without}`}`
    : 'Not trained yet: press Train.';

  const terrainTip = "The terrain readout's accuracy over the file's test windows, then the same windows decided by models without a reservoir fitted as the readout is (FIR: the inputs' last samples; linear: the inputs now).";
  const baselineTip = "The same rows predicted without a reservoir, by ridge regression on the ESN's training rows (and its training faults): FIR reads each input's last samples (window chosen on the training part), linear the inputs now, static knee each leg's own knee torque; statics J⁻ᵀτ each leg's vertical force from its joints' torques and angles (no learning but its two leg lengths), gated statics the same at 0 where its contact trigger says swing. Lower NMSE is better.";
  const warmUpTip = "What the file's first samples were for: dropped while the reservoir forgot its zero start (the washout), or none lost because its opening gait cycle was replayed into the reservoir first (Warm-up: replay, or auto on a run shorter than four washouts).";
  const fileRows = (ev?.files ?? []).map((f, i): CellLike[] => [
    { text: f.name + fileNote(app.snap?.files.find((x) => x.name === f.name)?.role, f.scored_from), scope: 'row' },
    String(f.scores.samples),
    { text: warmUpText(f), testid: `file-warm-up-${i}` },
    { text: f.scores.out_of_range == null ? '—' : `${(100 * f.scores.out_of_range).toFixed(1)} %`, testid: `file-out-of-range-${i}` },
    fmt(f.scores.mse, 4),
    fmt(f.scores.nmse, 4),
    fmt(f.scores.pearson_r),
    // One line per baseline, each kept whole.
    { text: baselineSummary(f.scores.baselines), className: 'lines' },
    { text: f.terrain_accuracy === null ? '—' : [`${(f.terrain_accuracy * 100).toFixed(1)} %`, terrainBaselineSummary(f.terrain_baselines, '\n')].filter((x) => x !== '').join('\n'), className: 'lines' },
  ]);
  const rangeTip = "Share of the scored samples with an input beyond the training range by more than 10 % of it: what the training data did not cover. Over 1 % on a test file, or an NMSE over 3× what validation promised, is warned about under the scores (distribution shift).";
  table($('file-metrics'), ['File', 'Scored samples', { text: 'Lost to warm-up', title: warmUpTip }, { text: 'Out of range', title: rangeTip }, 'MSE', 'NMSE', 'R', { text: 'vs baselines (NMSE)', title: baselineTip }, { text: 'Terrain accuracy', title: terrainTip }], fileRows);

  // The core's caveats on the scores (an undefined NMSE of a constant target, …), said
  // beside them rather than left as a silent "—".
  const warnings = $('score-warnings');
  const lines = ev?.files.flatMap((f) => f.scores.warnings) ?? [];
  warnings.replaceChildren(...lines.map((w) => Object.assign(document.createElement('li'), { textContent: `⚠ ${w}` })));
  warnings.hidden = lines.length === 0;

  renderConfusion($('confusion-matrix'), ev);
}

export function exportPng(): void {
  const terrain = terrainPlot.canvas();
  const canvases = [...grf.canvases(), ...(terrain ? [terrain] : [])];
  if (canvases.length === 0) return;
  const w = Math.max(...canvases.map((c) => c.width));
  const h = canvases.reduce((a, c) => a + c.height, 0);
  const out = document.createElement('canvas');
  out.width = w;
  out.height = h;
  const ctx = out.getContext('2d');
  if (!ctx) return;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, w, h);
  let y = 0;
  for (const c of canvases) {
    ctx.drawImage(c, 0, y);
    y += c.height;
  }
  out.toBlob((b) => b && download('echoleg-plots.png', b));
}

let playTimer: number | null = null;

/** Plays the shown file's test part through the GRF plots (its cursor walks, the window follows), or stops it. */
export function togglePlay(): void {
  const b = $('play-button');
  if (playTimer !== null) {
    clearInterval(playTimer);
    playTimer = null;
    app.playhead = null;
    b.textContent = '▶ Play';
    grf.cursor(null);
    return;
  }
  if (!app.view) return;
  app.playhead = app.view.scoredFrom;
  b.textContent = '■ Stop';
  const fs = app.snap?.options.sample_rate ?? 20;
  playTimer = window.setInterval(() => {
    if (!app.view || app.playhead === null) return;
    const speed = Number($('play-speed', HTMLSelectElement).value);
    app.playhead += Math.max(1, Math.round((speed * fs) / 20));
    if (app.playhead >= app.view.time.length) app.playhead = app.view.scoredFrom;
    const now = app.view.time[app.playhead] ?? 0;
    grf.range(windowRange(now));
    grf.cursor(now, spans());
  }, 50);
}

/** Connects the panel's controls; the plots follow every change of the model. */
export function wireResults(): void {
  $('view-file', HTMLSelectElement).onchange = () => void refreshView();
  $('grf-window').onchange = () => grf.range(windowRange());
  $('grf-pos').oninput = () => grf.range(windowRange());
  $('play-button').onclick = togglePlay;
  $('export-png').onclick = exportPng;
  on('model', refreshView);
  on('redraw', renderResults);
}

/** The results: the scores, and the files the plots can show. */
export function renderResults(s: Snapshot): void {
  renderMetrics(s.evaluation, s.targetNames);
  const sel = $('view-file', HTMLSelectElement);
  const cur = sel.value;
  sel.replaceChildren();
  for (const f of s.evaluation?.files ?? []) sel.append(new Option(f.name, f.name));
  if (cur && [...sel.options].some((o) => o.value === cur)) sel.value = cur;
}
