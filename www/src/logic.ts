/**
 * The page's own logic, kept free of the DOM so vitest can check it: input presets, fault
 * windows from toggles, each leg's target, CSV of predictions, formatting. Which leg and
 * joint a column is comes from the core's classifier (`channelOf`), never from here.
 */
import type { BaselineKind, BaselineScores, Candidate, Channel, Choice, Evaluation, FaultKindName, FaultWindow, Joint, Leg, Role, Scheme, Scores, Spelling, Terrain, TerrainBaselines, TrainConfig, TrainOptions, ViewData } from './messages';

export type { Joint, Leg };

/**
 * Every value of the core's enum `T` (generated in core.ts), listed once in the page's
 * order: tsc refuses the list when the core gains a value it lacks, or it names one the
 * core does not have.
 */
export function everyValue<T extends string>() {
  return <const A extends readonly T[]>(values: A & ([T] extends [A[number]] ? unknown : { missing: Exclude<T, A[number]> })): readonly T[] => values;
}

/** The four legs, in the canonical order. */
export const LEGS = everyValue<Leg>()(['FL', 'FR', 'HL', 'HR']);
/** The three joints of a leg. */
export const JOINTS = everyValue<Joint>()(['hip1', 'hip2', 'knee']);

/** A leg as the data name it (a Unitree log's hind right is `RR`), from the snapshot's spelling; echoleg's name before any data. */
export function legLabel(leg: Leg, spelling: Spelling | undefined): string {
  return spelling?.legs[LEGS.indexOf(leg)] ?? leg;
}

/** A joint as the data name it (`thigh`, `calf`, `KFE`), from the snapshot's spelling. */
export function jointLabel(joint: Joint, spelling: Spelling | undefined): string {
  return spelling?.joints[JOINTS.indexOf(joint)] ?? joint;
}
/** The core's file roles (`session::Role`) and terrain classes (`Terrain::LABELS`), to read a select's value without a cast. */
export const ROLES = everyValue<Role>()(['train', 'test', 'validation', 'off']);
export const TERRAINS = everyValue<Terrain>()(['downhill', 'flat', 'uphill']);

/** The leg and joint of a column name, as the core classifies it (`Snapshot.channels`). */
export type ChannelOf = (name: string) => Channel;

/**
 * Input columns for the paper's presets: 12 (all three joints), 8 (Hip2 + Knee) or
 * 4 (Knee only), chosen among `candidates` (the suggested input columns), file order kept.
 */
export function presetInputs(candidates: string[], channelOf: ChannelOf, joints: 12 | 8 | 4): string[] {
  const keep: Joint[] = joints === 12 ? ['hip1', 'hip2', 'knee'] : joints === 8 ? ['hip2', 'knee'] : ['knee'];
  const picked = candidates.filter((c) => {
    const j = channelOf(c).joint;
    return j !== null && keep.includes(j);
  });
  return picked.length > 0 ? picked : candidates;
}

/** A leg's broken sensors: which joints, and what they read. */
export interface LegFault {
  joints: Joint[];
  kind: FaultKindName;
}

/** Which legs have broken sensors. */
export type FaultToggles = Partial<Record<Leg, LegFault>>;

/**
 * Fault windows for the toggled legs: each toggled leg's chosen joints read their fault
 * kind from sample `start` to `end`. Channels are found by the input names of the trained
 * model. A noisy leg's seed is its place among the legs, so every leg draws its own noise.
 */
export function faultWindows(inputNames: string[], channelOf: ChannelOf, toggles: FaultToggles, start: number, end: number): FaultWindow[] {
  const out: FaultWindow[] = [];
  LEGS.forEach((leg, seed) => {
    const fault = toggles[leg];
    if (!fault || fault.joints.length === 0) return;
    const channels = inputNames
      .map((n, i) => ({ c: channelOf(n), i }))
      .filter(({ c }) => c.leg === leg && (c.joint === null || fault.joints.includes(c.joint)))
      .map(({ i }) => i);
    if (channels.length > 0) out.push({ channels, start, end, kind: fault.kind, seed });
  });
  return out;
}

/** [model input, what it reads] for the live robot, from the same windows as the plots. */
export function liveFaults(windows: FaultWindow[], fallback: FaultKindName): [number, FaultKindName][] {
  return windows.flatMap((w) => w.channels.map((c): [number, FaultKindName] => [c, w.kind ?? fallback]));
}

/** "FR hip2 + knee read zero; HL knee reads frozen": the active faults in words, legs and joints as `spelling` names them (a Unitree log: "RR thigh + calf read zero"). */
export function describeFaults(toggles: FaultToggles, spelling?: Spelling): string {
  return LEGS.flatMap((leg) => {
    const f = toggles[leg];
    if (!f || f.joints.length === 0) return [];
    const joints = f.joints.map((j) => jointLabel(j, spelling)).join(' + ');
    return [`${legLabel(leg, spelling)} ${joints} ${f.joints.length > 1 ? 'read' : 'reads'} ${f.kind}`];
  }).join('; ');
}

/** Index of each leg's target among `targetNames` (by name), or -1. */
export function legTargets(targetNames: string[], channelOf: ChannelOf): Record<Leg, number> {
  const out: Record<Leg, number> = { FL: -1, FR: -1, HL: -1, HR: -1 };
  targetNames.forEach((n, i) => {
    const leg = channelOf(n).leg;
    if (leg && out[leg] < 0) out[leg] = i;
  });
  // Unrecognised names: fall back to the order of the targets.
  LEGS.forEach((leg, i) => {
    if (out[leg] < 0 && i < targetNames.length && !Object.values(out).includes(i)) out[leg] = i;
  });
  return out;
}

/** A metric as text: 3 decimals, or "—" when undefined. */
export function fmt(x: number | null | undefined, digits = 3): string {
  return x === null || x === undefined || !Number.isFinite(x) ? '—' : x.toFixed(digits);
}

/** How the page names each baseline. */
export const BASELINE_LABELS: Record<BaselineKind, string> = { fir: 'FIR', linear: 'linear', static_knee: 'static knee', physics: 'statics J⁻ᵀτ', physics_gated: 'gated statics' };
/** The order the page lists baselines in: the one of equal memory first. */
export const BASELINES: readonly BaselineKind[] = ['fir', 'linear', 'static_knee', 'physics', 'physics_gated'];

/** The baselines' NMSE of one file, one line each as the metrics table shows them ("FIR 0.0312 (10 samples)", "linear 0.1204", "static knee 0.2100"), or "—" when none was fitted. */
export function baselineSummary(b: BaselineScores | undefined): string {
  const parts: string[] = [];
  for (const key of BASELINES) {
    const label = BASELINE_LABELS[key];
    const s = b?.[key];
    if (s) parts.push(`${label} ${fmt(s.nmse, 4)}${s.lags > 1 ? ` (${s.lags} samples)` : ''}`);
  }
  return parts.length ? parts.join('\n') : '—';
}

/** The terrain baselines' accuracies as text ("FIR 96.0 %, linear 60.0 %"), joined by `sep`, or "" when none was fitted. */
export function terrainBaselineSummary(b: TerrainBaselines | undefined, sep: string): string {
  const parts: string[] = [];
  for (const key of ['fir', 'linear'] as const) {
    const label = BASELINE_LABELS[key];
    const a = b?.[key];
    if (a !== undefined) parts.push(`${label} ${(a * 100).toFixed(1)} %`);
  }
  return parts.join(sep);
}

/** Which rows validated, in words (the core's `Scheme::describe`). */
const SCHEMES: Record<Scheme, (folds: number) => string> = {
  tails: () => 'the last 20 % of each training log',
  files: () => 'the validation logs',
  leave_one_run_out: (k) => `leave one run out, ${k} folds`,
  leave_one_terrain_out: (k) => `leave one terrain out, ${k} terrains`,
};

/** What the last training chose on its validation rows, in one sentence, with every candidate's NMSE, or "" when the leak rate and direct inputs were as given. */
export function choiceSummary(c: Choice | null | undefined): string {
  const best = c?.candidates[c.chosen];
  if (!c || !best) return '';
  const name = (x: Candidate) => `leak ${x.leak_rate}${x.direct_inputs ? ' + direct inputs' : ''}`;
  const tried = c.candidates.map((x) => `${name(x)} ${fmt(x.nmse, 4)}`).join(', ');
  const fir = c.fir_nmse === null ? '' : ` Without a reservoir (FIR baseline): ${fmt(c.fir_nmse, 4)}.`;
  return `Chosen on ${c.rows} validation rows (${SCHEMES[c.scheme](c.folds)}): ${name(best)} (NMSE ${fmt(best.nmse, 4)}). Tried: ${tried}.${fir}`;
}

/**
 * A CSV field: quoted when it holds a separator, a quote or a line break, and, when it
 * starts like a formula (`=`, `+`, `-`, `@`, tab, CR), prefixed with `'` so that a
 * spreadsheet shows a column name from a foreign log as text instead of running it.
 */
export function csvField(s: string): string {
  const safe = /^[=+\-@\t\r]/.test(s) ? `'${s}` : s;
  return /[",\n\r]/.test(safe) ? `"${safe.replace(/"/g, '""')}"` : safe;
}

/**
 * The name of a downloaded file made from a loaded file's name: `prefix-<stem>.<ext>`,
 * where the stem is `source` without its extension and with a run suffix (`· run 2`) as
 * `-run2`, reduced to letters, digits, `.`, `_` and `-` (every other run of characters is
 * one `_`), at most 80 of them. Whatever a log is called, the name is one a file system
 * takes, and it keeps its extension.
 */
export function downloadName(prefix: string, source: string, ext: string): string {
  const stem = source
    .replace(/\.(csv|tsv|txt|mcap|json)(\.gz)?(?=$| ·)/gi, '')
    .replace(/\s*·\s*run\s*(\d+)/g, '-run$1')
    .replace(/[^A-Za-z0-9._-]+/g, '_')
    .replace(/^[._-]+|[._-]+$/g, '')
    .slice(0, 80)
    .replace(/[._-]+$/, '');
  return `${prefix}${stem ? `-${stem}` : ''}.${ext}`;
}

/** Predictions of a view as CSV text: time, then actual and predicted per target. */
export function predictionsCsv(v: ViewData, faults: { from: number; text: string } | null = null): string {
  const head = ['t'];
  for (const n of v.targetNames) head.push(n, `${n}_predicted`);
  if (v.terrain) head.push('terrain_raw', 'terrain_filtered', 'terrain_target', 'terrain_decision');
  // Which sensors were broken on each row, so that an export says what it shows.
  if (faults) head.push('faults');
  const lines = [head.map(csvField).join(',')];
  for (let i = 0; i < v.time.length; i++) {
    const row: string[] = [(v.time[i] ?? 0).toFixed(3)];
    v.targetNames.forEach((_, k) => {
      row.push(String(v.actual[k]?.[i] ?? ''), String(v.predicted[k]?.[i] ?? ''));
    });
    if (v.terrain) for (const s of v.terrain) row.push(Number.isFinite(s[i]) ? String(s[i]) : '');
    if (faults) row.push(i >= faults.from ? csvField(faults.text) : '');
    lines.push(row.join(','));
  }
  return lines.join('\n') + '\n';
}

/**
 * Bytes of a gzip-compressed file, decompressed with the browser's own stream. Bytes
 * without the gzip magic number are returned as they are: some servers send `.gz` files
 * with `Content-Encoding: gzip`, and the browser has already decompressed them.
 */
export async function gunzip(data: ArrayBuffer): Promise<ArrayBuffer> {
  const head = new Uint8Array(data, 0, Math.min(2, data.byteLength));
  if (head[0] !== 0x1f || head[1] !== 0x8b) return data;
  const stream = new Blob([data]).stream().pipeThrough(new DecompressionStream('gzip'));
  return new Response(stream).arrayBuffer();
}

/** The Train panel's presets, in the order of their buttons. */
export const CONFIG_PRESET_NAMES = ['paper', 'memoryless', 'unstable', 'faults'] as const;
/** A preset's name. */
export type ConfigPreset = (typeof CONFIG_PRESET_NAMES)[number];
/** What each preset is and what it teaches (the buttons' tooltips). */
export const CONFIG_PRESETS: Record<ConfigPreset, string> = {
  paper: "The paper's network exactly: Table 1's hyperparameters, the leak rate and direct inputs as given.",
  memoryless: 'Too little memory: leak 1 and ρ 0.1, so each state is little more than a squashed copy of the current torques.',
  unstable: 'Unstable reservoir: ρ 2.5 at leak 0.3, past where the echo state property holds on this data (lesson 2).',
  faults: "Fault-trained: Table 1 trained with the paper's fault schedule (a leg's Hip2 + Knee read zero for 100 of every 500 samples, legs in turn).",
};

/** The configuration of preset `name`, built on the core's defaults (Table 1). */
export function presetConfig(name: ConfigPreset, table1: { config: TrainConfig; options: TrainOptions }): { config: TrainConfig; options: TrainOptions } {
  const config: TrainConfig = structuredClone(table1.config);
  const options: TrainOptions = { ...table1.options, method: 'as_given', train_with_faults: false };
  if (name === 'memoryless') Object.assign(config.reservoir, { leak_rate: 1, spectral_radius: 0.1 });
  if (name === 'unstable') config.reservoir.spectral_radius = 2.5;
  if (name === 'faults') options.train_with_faults = true;
  return { config, options };
}

/**
 * What a shared link carries (the URL's hash): the open lesson, the Train panel's fields
 * and boxes where they differ from Table 1, the model's inputs and the broken sensors.
 */
export interface ShareState {
  /** The open lesson, or null for the lab. */
  lesson: string | null;
  /** Field key (`units`, `leak_rate`, …) → its text as typed. */
  fields: Record<string, string>;
  /** The Train panel's boxes and the training faults' kind, where set. */
  method: 'validated' | 'as_given' | null;
  directInputs: boolean | null;
  trainFaults: boolean | null;
  trainFaultKind: FaultKindName | null;
  /** The input low-pass as `order:cutoff_hz`, or `off`. */
  inputFilter: string | null;
  /** The model's input columns, or null for the page's default (8: Hip2 + Knee). */
  inputs: string[] | null;
  /** The broken sensors. */
  faults: FaultToggles;
  /** The open lesson's controls moved away from the model's values (`esp_sr` → `2`, …). */
  lessonParams: Record<string, string>;
}

const FAULT_KINDS: readonly FaultKindName[] = ['zero', 'minimum', 'frozen', 'noisy', 'missing'];
const JOINT_NAMES: readonly Joint[] = ['hip1', 'hip2', 'knee'];
const LEG_NAMES: readonly Leg[] = ['FL', 'FR', 'HL', 'HR'];

/** The hash (without `#`) of a share state: `lesson=…&p.units=…&f.FR=hip2+knee:zero…`. */
export function encodeShare(s: ShareState): string {
  const q = new URLSearchParams();
  if (s.lesson) q.set('lesson', s.lesson);
  for (const [k, v] of Object.entries(s.fields)) q.set(`p.${k}`, v);
  if (s.method) q.set('method', s.method);
  if (s.directInputs !== null) q.set('direct', s.directInputs ? '1' : '0');
  if (s.trainFaults !== null) q.set('tf', s.trainFaults ? '1' : '0');
  if (s.trainFaultKind) q.set('tfk', s.trainFaultKind);
  if (s.inputFilter) q.set('lp', s.inputFilter);
  if (s.inputs) q.set('inputs', s.inputs.join(','));
  for (const leg of LEG_NAMES) {
    const f = s.faults[leg];
    if (f) q.set(`f.${leg}`, `${f.joints.join('+')}:${f.kind}`);
  }
  for (const [k, v] of Object.entries(s.lessonParams)) q.set(`l.${k}`, v);
  return q.toString();
}

/** Reads a hash (with or without `#`) back; what it does not name stays null or empty, and unknown values are dropped. */
export function decodeShare(hash: string, fieldKeys: readonly string[]): ShareState {
  const q = new URLSearchParams(hash.replace(/^#/, ''));
  const flag = (k: string): boolean | null => (q.get(k) === '1' ? true : q.get(k) === '0' ? false : null);
  const fields: Record<string, string> = {};
  for (const k of fieldKeys) {
    const v = q.get(`p.${k}`);
    if (v !== null) fields[k] = v;
  }
  const method = q.get('method');
  const faults: FaultToggles = {};
  for (const leg of LEG_NAMES) {
    const v = q.get(`f.${leg}`);
    if (v === null) continue;
    const [joints = '', kind = ''] = v.split(':');
    const js = JOINT_NAMES.filter((j) => joints.split('+').includes(j));
    const k = FAULT_KINDS.find((x) => x === kind);
    if (js.length > 0 && k) faults[leg] = { joints: js, kind: k };
  }
  const inputs = q.get('inputs');
  const lp = q.get('lp');
  const lessonParams: Record<string, string> = {};
  for (const [k, v] of q) if (k.startsWith('l.') && /^[a-z_]+$/.test(k.slice(2))) lessonParams[k.slice(2)] = v;
  return {
    lesson: q.get('lesson'),
    fields,
    method: method === 'validated' || method === 'as_given' ? method : null,
    directInputs: flag('direct'),
    trainFaults: flag('tf'),
    trainFaultKind: FAULT_KINDS.find((x) => x === q.get('tfk')) ?? null,
    inputFilter: lp === 'off' || (lp !== null && /^\d{1,2}:\d+(\.\d+)?$/.test(lp)) ? lp : null,
    inputs: inputs ? inputs.split(',').filter((x) => x !== '') : null,
    faults,
    lessonParams,
  };
}

/** The largest of `pick(target i's scores)` over the files that have it, or null. */
export function worstOverFiles(ev: Evaluation | null, i: number, pick: (t: Scores) => number | null): number | null {
  const values = (ev?.files ?? []).map((f) => f.scores.targets[i]).flatMap((t) => (t ? [pick(t)] : [])).filter((v): v is number => v !== null);
  return values.length > 0 ? Math.max(...values) : null;
}
