/**
 * The page's own logic, kept free of the DOM so vitest can check it: which leg a column
 * belongs to, input presets, fault windows from toggles, CSV of predictions, formatting.
 */
import type { FaultWindow, ViewData } from './protocol';

/** The four legs, in the canonical order. */
export const LEGS = ['FL', 'FR', 'HL', 'HR'] as const;
/** A leg. */
export type Leg = (typeof LEGS)[number];
/** The three joints of a leg. */
export const JOINTS = ['hip1', 'hip2', 'knee'] as const;
/** A joint. */
export type Joint = (typeof JOINTS)[number];

const LEG_PATTERNS: [Leg, RegExp][] = [
  ['FL', /(^|[^a-z])(fl|lf)([^a-z]|$)|front[\s_-]*left|left[\s_-]*front/],
  ['FR', /(^|[^a-z])(fr|rf)([^a-z]|$)|front[\s_-]*right|right[\s_-]*front/],
  ['HL', /(^|[^a-z])(hl|rl|lh|bl)([^a-z]|$)|(hind|rear|back)[\s_-]*left|left[\s_-]*(hind|rear|back)/],
  ['HR', /(^|[^a-z])(hr|rr|rh|br)([^a-z]|$)|(hind|rear|back)[\s_-]*right|right[\s_-]*(hind|rear|back)/],
];

/**
 * The leg a column name refers to (`FL_knee_tau`, `front_right_calf`, `RL.hip`), or null.
 */
export function legOf(name: string): Leg | null {
  const n = name.toLowerCase();
  for (const [leg, re] of LEG_PATTERNS) if (re.test(n)) return leg;
  return null;
}

const JOINT_PATTERNS: [Joint, RegExp][] = [
  ['hip1', /hip1|hip_?ab|abad|abduct|haa|roll/],
  ['hip2', /hip2|thigh|hfe|hip_?pitch|hip_?fe/],
  ['knee', /knee|calf|shank|kfe/],
];

/** The joint a column name refers to, or null. */
export function jointOf(name: string): Joint | null {
  const n = name.toLowerCase();
  for (const [j, re] of JOINT_PATTERNS) if (re.test(n)) return j;
  return null;
}

/**
 * Input columns for the paper's presets: 12 (all three joints), 8 (Hip2 + Knee) or
 * 4 (Knee only), chosen among `candidates` (the suggested input columns), file order kept.
 */
export function presetInputs(candidates: string[], joints: 12 | 8 | 4): string[] {
  const keep: Joint[] = joints === 12 ? ['hip1', 'hip2', 'knee'] : joints === 8 ? ['hip2', 'knee'] : ['knee'];
  const picked = candidates.filter((c) => {
    const j = jointOf(c);
    return j !== null && keep.includes(j);
  });
  return picked.length > 0 ? picked : candidates;
}

/** Which joints of which leg are switched off. */
export type FaultToggles = Partial<Record<Leg, Joint[]>>;

/**
 * Fault windows for the toggled legs: each toggled leg's chosen joints read nothing from
 * sample `start` to `end`. Channels are found by the input names of the trained model.
 */
export function faultWindows(inputNames: string[], toggles: FaultToggles, start: number, end: number): FaultWindow[] {
  const out: FaultWindow[] = [];
  for (const leg of LEGS) {
    const joints = toggles[leg];
    if (!joints || joints.length === 0) continue;
    const channels = inputNames
      .map((n, i) => ({ n, i }))
      .filter(({ n }) => legOf(n) === leg && (jointOf(n) === null || joints.includes(jointOf(n) as Joint)))
      .map(({ i }) => i);
    if (channels.length > 0) out.push({ channels, start, end, mode: { mode: 'dead' } });
  }
  return out;
}

/** Index of each leg's target among `targetNames` (by name), or -1. */
export function legTargets(targetNames: string[]): Record<Leg, number> {
  const out = { FL: -1, FR: -1, HL: -1, HR: -1 } as Record<Leg, number>;
  targetNames.forEach((n, i) => {
    const leg = legOf(n);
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

/**
 * A CSV field: quoted when it holds a separator, a quote or a line break, and, when it
 * starts like a formula (`=`, `+`, `-`, `@`, tab, CR), prefixed with `'` so that a
 * spreadsheet shows a column name from a foreign log as text instead of running it.
 */
export function csvField(s: string): string {
  const safe = /^[=+\-@\t\r]/.test(s) ? `'${s}` : s;
  return /[",\n\r]/.test(safe) ? `"${safe.replace(/"/g, '""')}"` : safe;
}

/** Predictions of a view as CSV text: time, then actual and predicted per target. */
export function predictionsCsv(v: ViewData): string {
  const head = ['t'];
  for (const n of v.targetNames) head.push(n, `${n}_predicted`);
  if (v.terrain) head.push('terrain_raw', 'terrain_filtered', 'terrain_target', 'terrain_decision');
  const lines = [head.map(csvField).join(',')];
  for (let i = 0; i < v.time.length; i++) {
    const row: string[] = [(v.time[i] ?? 0).toFixed(3)];
    v.targetNames.forEach((_, k) => {
      row.push(String(v.actual[k]?.[i] ?? ''), String(v.predicted[k]?.[i] ?? ''));
    });
    if (v.terrain) for (const s of v.terrain) row.push(Number.isFinite(s[i]) ? String(s[i]) : '');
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
