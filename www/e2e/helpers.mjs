// What the end-to-end tests share beyond the harness: a temp folder, the legs, and the
// helpers that read the page or write the logs a test drops on it.
import { readFileSync, mkdtempSync, openSync, writeSync, closeSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { gunzipSync } from 'node:zlib';
import { createRequire } from 'node:module';
import { McapWriter, TempBuffer } from '@mcap/core';
import { CdrWriter } from '@foxglove/cdr';
import { legR, root } from './harness.mjs';

export const LEGS = ['FL', 'FR', 'HL', 'HR'];

export const tmp = mkdtempSync(join(tmpdir(), 'echoleg-e2e-'));


export async function allR(page) {
  const out = {};
  for (const l of LEGS) out[l] = await legR(page, l);
  return out;
}


/** Pixels of the 3D view in the ESN arrows' blue and in the fault colour (lit, so a hue range). */
export function liveColours(page) {
  return page.evaluate(() => {
    const src = document.querySelector('[data-testid=live-3d-canvas]');
    const c = document.createElement('canvas');
    [c.width, c.height] = [src.width, src.height];
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    let esn = 0;
    let fault = 0;
    for (let i = 0; i < d.length; i += 4) {
      const [r, g, b] = [d[i], d[i + 1], d[i + 2]];
      if (r < 40 && g > 80 && g < 140 && b > 140) esn++;
      if (r > 120 && g > 0.3 * r && g < 0.6 * r && b < 0.15 * r) fault++;
    }
    return { esn, fault };
  });
}


/** The lines of a shipped log (`flat`, `uphill`, `downhill`), its header first. */
export function logLines(log) {
  return gunzipSync(readFileSync(join(root, `data/${log}.csv.gz`))).toString('utf8').trim().split('\n');
}

/** The lines of the shipped flat log, its header first. */
export function flatLines() {
  return logLines('flat');
}


/** The first `rows` rows of the default flat log with a foreign robot's column names. */
export function foreignCsv(rows) {
  const lines = flatLines();
  const legName = { FL: 'front_left', FR: 'front_right', HL: 'rear_left', HR: 'rear_right' };
  const jointName = { hip1: 'abad', hip2: 'thigh', knee: 'calf' };
  const header = lines[0].split(',').map((c) => {
    let m = c.match(/^(FL|FR|HL|HR)_(hip1|hip2|knee)_(tau|q)$/);
    if (m) return `${legName[m[1]]}_${jointName[m[2]]}_${m[3] === 'tau' ? 'effort' : 'position'}`;
    m = c.match(/^(FL|FR|HL|HR)_grf$/);
    if (m) return `${legName[m[1]]}_foot_fz`;
    return c === 't' ? 'stamp' : c === 'terrain' ? 'ground' : c;
  });
  return [header.join(';'), ...lines.slice(1, rows + 1).map((l) => l.replaceAll(',', ';'))].join('\r\n') + '\r\n';
}


export const ROS_SEP = '\n' + '='.repeat(80) + '\n';

export const HEADER_MSG = `${ROS_SEP}MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id${ROS_SEP}MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec`;


/**
 * The first `rows` rows of the default flat log (or `log`'s, from row `from`) as a robot
 * records them, written with MCAP's and Foxglove's own TypeScript writers (not echoleg's):
 * one JointState topic of 12 joints at `jointHz` (100) and a WrenchStamped topic a foot at
 * `wrenchHz` (40), linear between the log's 20 Hz samples, header stamps from a robot clock.
 */
export async function robotBag(rows, { log = 'flat', from = 0, jointHz = 100, wrenchHz = 40 } = {}) {
  const lines = logLines(log);
  const head = lines[0].split(',');
  const data = lines.slice(1 + from, 1 + from + rows).map((l) => l.split(','));
  const col = (name) => data.map((r) => Number(r[head.indexOf(name)]));
  const legs = ['FL', 'FR', 'HL', 'HR'];
  const joints = legs.flatMap((l) => ['hip1', 'hip2', 'knee'].map((j) => [l, j]));
  const tau = joints.map(([l, j]) => col(`${l}_${j}_tau`));
  const q = joints.map(([l, j]) => col(`${l}_${j}_q`));
  const grf = legs.map((l) => col(`${l}_grf`));
  const at = (x, s) => {
    const i = Math.min(Math.floor(s), x.length - 2);
    return x[i] + (x[i + 1] - x[i]) * (s - i);
  };
  const t0 = 1_734_000_000_000_000_000n;
  const stamp = (w, ns) => {
    w.int32(Number(ns / 1_000_000_000n));
    w.uint32(Number(ns % 1_000_000_000n));
    w.string('base_link');
  };
  const buffer = new TempBuffer();
  const writer = new McapWriter({ writable: buffer, useChunks: true });
  await writer.start({ profile: 'ros2', library: 'echoleg e2e' });
  const enc = new TextEncoder();
  const js = await writer.registerSchema({ name: 'sensor_msgs/msg/JointState', encoding: 'ros2msg', data: enc.encode(`std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort${HEADER_MSG}`) });
  const ws = await writer.registerSchema({ name: 'geometry_msgs/msg/WrenchStamped', encoding: 'ros2msg', data: enc.encode(`std_msgs/Header header\ngeometry_msgs/Wrench wrench${HEADER_MSG}${ROS_SEP}MSG: geometry_msgs/Wrench\nVector3 force\nVector3 torque${ROS_SEP}MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z`) });
  const jc = await writer.registerChannel({ topic: '/robot/joint_states', schemaId: js, messageEncoding: 'cdr', metadata: new Map() });
  const fc = [];
  for (const l of legs) fc.push(await writer.registerChannel({ topic: `/robot/${l.toLowerCase()}_foot/wrench`, schemaId: ws, messageEncoding: 'cdr', metadata: new Map() }));
  const messages = [];
  const names = joints.map(([l, j]) => `${l.toLowerCase()}_${j}_joint`);
  const jointEvery = jointHz / 20;
  for (let k = 0; k <= (rows - 1) * jointEvery; k++) {
    const ns = t0 + (BigInt(k) * 1_000_000_000n) / BigInt(jointHz);
    const w = new CdrWriter();
    stamp(w, ns);
    w.sequenceLength(names.length);
    for (const n of names) w.string(n);
    w.float64Array(q.map((x) => at(x, k / jointEvery)), true);
    w.float64Array([], true);
    w.float64Array(tau.map((x) => at(x, k / jointEvery)), true);
    messages.push({ channelId: jc, logTime: ns + 300_000n, data: w.data });
  }
  const wrenchEvery = wrenchHz / 20;
  for (let k = 0; k <= (rows - 1) * wrenchEvery; k++) {
    const ns = t0 + (BigInt(k) * 1_000_000_000n) / BigInt(wrenchHz);
    legs.forEach((_, i) => {
      const w = new CdrWriter();
      stamp(w, ns);
      for (const v of [0, 0, at(grf[i], k / wrenchEvery), 0, 0, 0]) w.float64(v);
      messages.push({ channelId: fc[i], logTime: ns + 900_000n, data: w.data });
    });
  }
  messages.sort((a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : 0));
  let sequence = 0;
  for (const m of messages) await writer.addMessage({ ...m, sequence: sequence++, publishTime: m.logTime });
  await writer.end();
  return buffer.get();
}


/** The core's CSV fields of the names tests use (tests/fixtures/csv_fields.json). */
const CSV_FIELDS = new Map(JSON.parse(readFileSync(join(root, '../tests/fixtures/csv_fields.json'), 'utf8')));

/**
 * `s` as a CSV field, as echoleg writes one: read from the core's fixture, not computed
 * by a copy of its rule. A name the fixture lacks is an error (add it to CSV_CASES in
 * tests/suite/shapes.rs).
 */
export function csvField(s) {
  if (!CSV_FIELDS.has(s)) throw new Error(`${JSON.stringify(s)} is not in tests/fixtures/csv_fields.json`);
  return CSV_FIELDS.get(s);
}


/** Writes `rows` rows of `line` under `header` to a file in the temp folder, in 1 MB chunks. */
export function writeRows(name, header, line, rows) {
  const path = join(tmp, name);
  const fd = openSync(path, 'w');
  writeSync(fd, header + '\n');
  const chunk = (line + '\n').repeat(Math.max(1, Math.floor((1 << 20) / (line.length + 1))));
  const per = chunk.length / (line.length + 1);
  let left = rows;
  for (; left >= per; left -= per) writeSync(fd, chunk);
  if (left > 0) writeSync(fd, (line + '\n').repeat(left));
  closeSync(fd);
  return path;
}


export async function errorText(page, re) {
  await page.waitForFunction((src) => new RegExp(src, 's').test(document.querySelector('[data-testid=error-message]')?.textContent ?? ''), re.source, { timeout: 120000 });
  return page.getByTestId('error-message').textContent();
}


/** Waits until nothing is running or queued. */
export async function idle(page) {
  await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 120000 });
}


/** The exported model's reservoir parameters. */
export async function modelReservoir(page) {
  await page.locator('details:has(summary:has-text("Keep"))').evaluate((d) => (d.open = true));
  return JSON.parse(await download(page, () => page.getByTestId('export-model').click())).config.reservoir;
}


/** axe-core's source, evaluated in the page (the page's CSP refuses injected script tags). */
export const axeSource = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');


/** Serious and critical axe violations inside each panel, as "panel: rule (n nodes)". */
export async function axeViolations(page) {
  await page.evaluate(() => document.querySelectorAll('details').forEach((d) => (d.open = true)));
  if (!(await page.evaluate(() => 'axe' in window))) await page.evaluate(axeSource);
  const panels = ['#controls details:nth-of-type(1)', '#controls details:nth-of-type(2)', '#controls details:nth-of-type(3)', '#controls details:nth-of-type(4)', '#results', 'header', 'footer'];
  const out = [];
  for (const sel of panels) {
    if ((await page.locator(sel).count()) === 0) continue;
    const found = await page.evaluate(async (s) => {
      const r = await window.axe.run(s, { resultTypes: ['violations'] });
      return r.violations.map((v) => ({ id: v.id, impact: v.impact, n: v.nodes.length, where: v.nodes[0]?.target.join(' ') }));
    }, sel);
    for (const v of found) out.push({ panel: sel, ...v });
  }
  return out;
}


/** Opens lesson `l` from the nav and waits until `testid`'s figure is drawn after `action`. */
export async function lessonFigure(page, testid, key, action) {
  const before = await page.getByTestId(testid).getAttribute(key);
  await action();
  await page.waitForFunction(
    ([t, k, b]) => {
      const el = document.querySelector(`[data-testid=${t}]`);
      return el?.getAttribute('data-state') === 'ready' && el.getAttribute(k) !== b;
    },
    [testid, key, before],
    { timeout: 30000 },
  );
  return Number(await page.getByTestId(testid).getAttribute(key));
}


export async function download(page, click) {
  const [d] = await Promise.all([page.waitForEvent('download'), click()]);
  const path = join(tmp, d.suggestedFilename());
  await d.saveAs(path);
  return readFileSync(path, 'utf8');
}
