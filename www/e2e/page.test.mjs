// End-to-end tests of the built page (www/dist served on 127.0.0.1, and the single
// file from file://) in Debian's Chromium. Screenshots go to www/e2e-screenshots/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, mkdtempSync, openSync, writeSync, closeSync, truncateSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, join } from 'node:path';
import { execFileSync } from 'node:child_process';
import { unzipSync } from 'fflate';
import { gunzipSync } from 'node:zlib';
import { pathToFileURL } from 'node:url';
import { createRequire } from 'node:module';
import { McapWriter, TempBuffer } from '@mcap/core';
import { CdrWriter } from '@foxglove/cdr';
import { serve, launch, open, train, legR, shots, andRedraw, root } from './harness.mjs';

const LEGS = ['FL', 'FR', 'HL', 'HR'];
let server;
let browser;
const tmp = mkdtempSync(join(tmpdir(), 'echoleg-e2e-'));

before(async () => {
  server = await serve();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.close();
});

async function allR(page) {
  const out = {};
  for (const l of LEGS) out[l] = await legR(page, l);
  return out;
}

test('trains on the default data and every leg reaches R > 0.9', async () => {
  const t0 = Date.now();
  const { page, errors } = await open(browser, server.url);
  const readyMs = Date.now() - t0;
  // Chromium has relaxed SIMD: the served page runs the relaxed build.
  assert.equal(await page.evaluate(() => document.body.dataset.wasm), 'relaxed');
  await train(page);
  const r = await allR(page);
  for (const l of LEGS) assert.ok(r[l] > 0.9, `${l}: R = ${r[l]}`);
  // The terrain accuracy has its baselines beside it, pooled and per file.
  assert.match(await page.getByTestId('confusion-matrix').textContent(), /Accuracy \d+\.\d % over \d+ windows \(without a reservoir: FIR \d+\.\d %, linear \d+\.\d %\)/);
  for (const l of LEGS) {
    assert.ok(await page.getByTestId(`grf-plot-${l}`).locator('canvas').count() > 0);
    // The FIR baseline's estimate is drawn beside the ESN's.
    assert.match(await page.getByTestId(`grf-plot-${l}`).locator('.u-legend').textContent(), /actual.*ESN.*FIR baseline/);
  }
  assert.ok(await page.getByTestId('terrain-plot').locator('canvas').count() > 0);
  // Each leg's NMSE per file has the FIR's for the same leg beside it.
  for (const l of LEGS) assert.match(await page.locator('#leg-metrics tr').filter({ has: page.getByTestId(`metric-r-${l}`) }).textContent(), /0\.\d{4}\nFIR 0\.\d{4}/);
  // Each leg's R, pooled and per file, has the FIR's beside it too.
  for (const l of LEGS) {
    const fir = Number(await page.getByTestId(`metric-fir-r-${l}`).textContent());
    assert.ok(fir > 0 && fir <= 1, `${l}: FIR R = ${fir}`);
    const cells = await page.locator('#leg-metrics tr').filter({ has: page.getByTestId(`metric-r-${l}`) }).locator('td').allTextContents();
    assert.ok(cells.filter((c) => /^-?[01]\.\d{3}\nFIR -?[01]\.\d{3}$/.test(c)).length >= 3, cells.join(' | '));
  }
  // The "All legs" line too, pooled over every scored row, and the ESN beats the FIR there.
  const overall = await page.locator('#overall').textContent();
  const pooled = overall.match(/NMSE (0\.\d{4}) \(normalised units\) · without a reservoir, NMSE: FIR (0\.\d{4}) \(\d+ samples\), linear 0\.\d{4}, static knee 0\.\d{4}$/);
  assert.ok(pooled, overall);
  assert.ok(Number(pooled[1]) < Number(pooled[2]), overall);
  // Every file's scores have the baselines beside them, the FIR with its window.
  const rows = page.locator('#file-metrics tr');
  assert.equal(await rows.count(), 4);
  for (let i = 1; i < 4; i++) {
    assert.match(await rows.nth(i).textContent(), /FIR 0\.\d{4} \(\d+ samples\)\nlinear 0\.\d{4}\nstatic knee 0\.\d{4}/);
    // echoleg's default method beats the linear filter of equal memory on every file.
    const cells = rows.nth(i).locator('td, th');
    const esn = Number(await cells.nth(3).textContent());
    const fir = Number((await cells.nth(5).textContent()).match(/FIR (0\.\d+)/)[1]);
    assert.ok(esn < fir, `row ${i}: ESN NMSE ${esn} vs FIR ${fir}`);
    assert.match(await cells.nth(6).textContent(), /^\d+\.\d %\nFIR \d+\.\d %\nlinear \d+\.\d %$/);
  }
  await page.screenshot({ path: join(shots, 'trained.png') });
  await page.screenshot({ path: join(shots, 'trained-full.png'), fullPage: true });
  assert.deepEqual(errors, []);
  console.log(`# page ready in ${readyMs} ms; R ${JSON.stringify(r)}`);
  await page.close();
});

test('toggling FR takes its sensors away and changes its R; toggling back restores it', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  const before = await legR(page, 'FR');
  // A sensor pinned at its minimum: the strongest false signal, which drives the terrain
  // output far past the class targets.
  await page.getByTestId('fault-kind-FR').selectOption('minimum');
  await andRedraw(page, () => page.getByTestId('fault-FR').click());
  const faulty = await legR(page, 'FR');
  assert.equal(await page.getByTestId('fault-FR').getAttribute('aria-pressed'), 'true');
  assert.ok(faulty < before - 0.05, `FR R ${before} → ${faulty}`);
  assert.match(await page.getByTestId('fault-summary').textContent(), /FR hip2 \+ knee read minimum/);
  // The terrain plot's range follows the output the fault drives past the class targets.
  await page.locator('#view-file').selectOption('uphill.csv');
  await page.waitForTimeout(500);
  const ymax = Number(await page.locator('#terrain-plot').getAttribute('data-ymax'));
  assert.ok(ymax > 1.3, `terrain plot y max ${ymax}`);
  await page.locator('#terrain-plot').screenshot({ path: join(shots, 'terrain-fault.png') });
  await page.locator('#view-file').selectOption('flat.csv');
  await page.waitForTimeout(500);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(shots, 'fault-FR.png') });
  await andRedraw(page, () => page.getByTestId('fault-FR').click());
  assert.equal(await legR(page, 'FR'), before);
  await page.close();
});

test('a sensor that reads zero hurts its own leg, not the healthy ones; every kind is offered', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  const kinds = await page.getByTestId('fault-kind-FR').locator('option').evaluateAll((os) => os.map((o) => o.value));
  assert.deepEqual(kinds, ['zero', 'minimum', 'frozen', 'noisy', 'missing']);
  assert.deepEqual(await page.getByTestId('train-fault-kind').locator('option').evaluateAll((os) => os.map((o) => o.value)), kinds);
  const healthy = await allR(page);
  const faulty = {};
  for (const kind of ['zero', 'minimum']) {
    await page.getByTestId('fault-kind-FR').selectOption(kind);
    await andRedraw(page, () => page.getByTestId('fault-FR').click());
    faulty[kind] = await allR(page);
    assert.match(await page.getByTestId('metric-r-FR').locator('xpath=..').textContent(), new RegExp(`FR ⚠ ${kind}`));
    await andRedraw(page, () => page.getByTestId('fault-FR').click());
  }
  // Reading 0 N·m, the other legs lose little; reading the training minimum, they lose more.
  const drop = (r) => Math.max(...['FL', 'HL', 'HR'].map((l) => healthy[l] - r[l]));
  assert.ok(drop(faulty.zero) < drop(faulty.minimum), `healthy legs' worst R drop: zero ${drop(faulty.zero)}, minimum ${drop(faulty.minimum)}`);
  assert.ok(faulty.zero.FR < healthy.FR, `FR R ${healthy.FR} → ${faulty.zero.FR}`);
  // Estimates below 0 N are counted per leg, not hidden: a pinned sensor drives FR's below 0.
  await page.getByTestId('fault-kind-FR').selectOption('minimum');
  await andRedraw(page, () => page.getByTestId('fault-FR').click());
  const below = await page.getByTestId('metric-below-zero-FR').textContent();
  assert.match(below, /^\d+\.\d % ⚠$/, below);
  await andRedraw(page, () => page.getByTestId('fault-FR').click());
  assert.match(await page.getByTestId('metric-below-zero-FR').textContent(), /^\d+\.\d %/);
  console.log(`# R under an FR fault: healthy ${JSON.stringify(healthy)}, zero ${JSON.stringify(faulty.zero)}, minimum ${JSON.stringify(faulty.minimum)}`);
  await page.close();
});

test('fault training keeps FR usable when its sensors fail; the model file says which kind', async () => {
  const { page } = await open(browser, server.url);
  await page.locator('#train-faults').check();
  await page.getByTestId('train-fault-kind').selectOption('frozen');
  await train(page);
  await page.getByTestId('fault-kind-FR').selectOption('frozen');
  await andRedraw(page, () => page.getByTestId('fault-FR').click());
  const r = await legR(page, 'FR');
  assert.ok(r > 0.8, `fault-trained FR R under a frozen fault = ${r}`);
  // The predictions export names the broken sensors on the rows they were broken.
  await page.locator('summary', { hasText: 'Keep' }).click();
  const csv = await download(page, () => page.locator('#export-csv').click());
  const lines = csv.trim().split('\n');
  assert.equal(lines[0].split(',').at(-1), 'faults');
  assert.equal(lines.at(-1).split(',').at(-1), 'FR hip2 + knee read frozen');
  const model = await download(page, () => page.getByTestId('export-model').click());
  assert.deepEqual(JSON.parse(model).training_faults, { schedule: 'paper', kind: 'frozen', period: 500, length: 100 });
  await page.close();
  // A fresh page's training controls show what the imported model was trained with.
  const fresh = (await open(browser, server.url)).page;
  assert.equal(await fresh.locator('#train-faults').isChecked(), false);
  writeFileSync(join(tmp, 'frozen-model.json'), model);
  await fresh.locator('summary', { hasText: 'Keep' }).click();
  await andRedraw(fresh, () => fresh.getByTestId('import-model').setInputFiles(join(tmp, 'frozen-model.json')));
  await fresh.waitForFunction(() => /Model frozen-model\.json loaded/.test(document.getElementById('status')?.textContent ?? ''));
  assert.equal(await fresh.locator('#train-faults').isChecked(), true);
  assert.equal(await fresh.getByTestId('train-fault-kind').inputValue(), 'frozen');
  await fresh.close();
});

test('the live robot walks and the ESN follows its GRFs, also with a leg\'s sensors off', async () => {
  const { page, errors } = await open(browser, server.url);
  // The stage says what to do next: train first, then walk.
  assert.match(await page.getByTestId('live-stage').getAttribute('data-hint'), /^Train a model, then press Walk/);
  await train(page);
  assert.match(await page.getByTestId('live-stage').getAttribute('data-hint'), /^Press Walk/);
  await page.locator('#live-terrain').selectOption('5');
  await page.getByTestId('live-button').click();
  const liveT = () => page.evaluate(() => Number(document.body.dataset.liveT ?? 0));
  // 100 samples: the reservoir's washout is over.
  await page.waitForFunction(() => Number(document.body.dataset.liveT ?? 0) >= 5, null, { timeout: 60000 });
  const readings = async () => {
    const rows = await page.getByTestId('live-table').locator('tr').allTextContents();
    return rows.slice(1, 5).map((r) => r.match(/-?\d+\.\d/g).map(Number));
  };
  let err = 0;
  let n = 0;
  for (let k = 0; k < 10; k++) {
    for (const [a, e] of await readings()) {
      err += Math.abs(a - e);
      n += 1;
    }
    await page.waitForTimeout(150);
  }
  const mae = err / n;
  assert.ok(mae < 3, `mean |ESN − physics| over the live frames = ${mae.toFixed(2)} N`);
  // The baselines estimate live from the same torques, beside the ESN.
  const head = await page.getByTestId('live-table').locator('tr').first().textContent();
  assert.match(head, /physics \(N\)ESN \(N\)FIR \(N\)linear \(N\)static knee \(N\)/);
  // Drawn in 3D where the browser has WebGL: the ESN's blue arrows at the feet, no leg in
  // the fault colour until a leg's sensors are off.
  assert.equal(await page.getByTestId('live-stage').getAttribute('data-view'), '3d');
  const before = await liveColours(page);
  assert.ok(before.esn > 150, `${before.esn} pixels of the ESN's arrows`);
  assert.equal(before.fault, 0, 'no leg drawn in the fault colour');
  await andRedraw(page, () => page.getByTestId('fault-FR').click());
  await page.waitForFunction(() => /FR ⚠ sensors read zero/.test(document.querySelector('[data-testid=live-table]')?.textContent ?? ''));
  const t1 = await liveT();
  await page.waitForFunction((t) => Number(document.body.dataset.liveT ?? 0) > t + 1, t1);
  const after = await liveColours(page);
  assert.ok(after.fault > 150, `${after.fault} pixels of FR in the fault colour`);
  assert.match(await page.locator('#live-legend').textContent(), /uphill \+5° \(dashed: level\).*FR: sensors off/);
  await page.locator('#live-stage').scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(shots, 'live.png') });
  await page.getByTestId('live-button').click();
  assert.equal(await page.locator('#live-status').textContent(), 'Stopped.');
  // Stopped, a drag turns the camera (the picture changes), and the side view redraws the
  // last frame.
  const frames = Number(await page.getByTestId('live-3d').getAttribute('data-frames'));
  const still = await page.getByTestId('live-3d-canvas').screenshot();
  const box = await page.getByTestId('live-3d-canvas').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 150, box.y + box.height / 2 - 40, { steps: 8 });
  await page.mouse.up();
  assert.notDeepEqual(await page.getByTestId('live-3d-canvas').screenshot(), still, 'dragging turned the view');
  assert.equal(Number(await page.getByTestId('live-3d').getAttribute('data-frames')), frames, 'no frame drawn while stopped');
  await page.getByTestId('live-view').selectOption('side');
  assert.equal(await page.getByTestId('live-stage').getAttribute('data-view'), 'side');
  assert.equal(await page.getByTestId('live-canvas').isVisible(), true);
  assert.equal(await page.getByTestId('live-3d').isVisible(), false);
  assert.deepEqual(errors, []);
  console.log(`# live: mean |ESN − physics| ${mae.toFixed(2)} N at t = ${t1} s; 3D: ${before.esn} ESN-arrow pixels, ${after.fault} fault-leg pixels`);
  await page.close();
});

/** Pixels of the 3D view in the ESN arrows' blue and in the fault colour (lit, so a hue range). */
function liveColours(page) {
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

test('without WebGL the live robot walks in the side view, and the 3D option says why', async () => {
  const flat = await launch(['--disable-3d-apis']);
  try {
    const { page, errors } = await open(flat, server.url);
    const option = page.getByTestId('live-view').locator('option[value="3d"]');
    assert.equal(await option.isDisabled(), true);
    assert.match(await option.textContent(), /unavailable: this browser has no WebGL 2/);
    assert.equal(await page.getByTestId('live-view').inputValue(), 'side');
    await train(page);
    await page.getByTestId('live-button').click();
    await page.waitForFunction(() => Number(document.body.dataset.liveT ?? 0) >= 1, null, { timeout: 60000 });
    assert.equal(await page.getByTestId('live-stage').getAttribute('data-view'), 'side');
    assert.equal(await page.getByTestId('live-canvas').isVisible(), true);
    await page.getByTestId('live-button').click();
    assert.deepEqual(errors, []);
  } finally {
    await flat.close();
  }
});

/** The lines of the shipped flat log, its header first. */
function flatLines() {
  return gunzipSync(readFileSync(join(root, 'data/flat.csv.gz'))).toString('utf8').trim().split('\n');
}

/** The first `rows` rows of the default flat log with a foreign robot's column names. */
function foreignCsv(rows) {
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

test('a CSV with foreign column names is mapped from its header and trains', async () => {
  const { page } = await open(browser, server.url);
  const file = join(tmp, 'my_robot.csv');
  writeFileSync(file, foreignCsv(4000));
  await page.getByTestId('file-input').setInputFiles(file);
  await page.waitForFunction(() => /own column names/.test(document.getElementById('status')?.textContent ?? ''));
  const inputs = await page.locator('#map-inputs').inputValue();
  assert.match(inputs, /front_left_thigh_effort/);
  assert.doesNotMatch(inputs, /position/);
  assert.match(await page.locator('#map-targets').inputValue(), /front_right_foot_fz/);
  await page.getByRole('button', { name: '8 (Hip2 + Knee)' }).click();
  await page.waitForFunction(() => /Mapping applied/.test(document.getElementById('status')?.textContent ?? ''));
  assert.doesNotMatch(await page.locator('#map-inputs').inputValue(), /abad/);
  await train(page);
  const r = await allR(page);
  for (const l of LEGS) assert.ok(r[l] > 0.9, `${l}: R = ${r[l]}`);
  assert.match(await page.locator('#file-metrics').textContent(), /my_robot\.csv/);
  // The simulated robot has none of these columns: Walk is off and says why.
  assert.equal(await page.getByTestId('live-button').isDisabled(), true);
  assert.match(await page.locator('#live-status').textContent(), /Walk is off: this model reads 'front_left_thigh_effort'/);
  await page.screenshot({ path: join(shots, 'foreign.png'), fullPage: true });
  await page.close();
});

const ROS_SEP = '\n' + '='.repeat(80) + '\n';
const HEADER_MSG = `${ROS_SEP}MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id${ROS_SEP}MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec`;

/**
 * The first `rows` rows of the default flat log as a robot records them, written with
 * MCAP's and Foxglove's own TypeScript writers (not echoleg's): one JointState topic of 12
 * joints at 100 Hz and a WrenchStamped topic a foot at 40 Hz, linear between the log's
 * 20 Hz samples, header stamps from a robot clock.
 */
async function robotBag(rows) {
  const lines = flatLines();
  const head = lines[0].split(',');
  const data = lines.slice(1, rows + 1).map((l) => l.split(','));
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
  for (let k = 0; k <= (rows - 1) * 5; k++) {
    const ns = t0 + BigInt(k) * 10_000_000n;
    const w = new CdrWriter();
    stamp(w, ns);
    w.sequenceLength(names.length);
    for (const n of names) w.string(n);
    w.float64Array(q.map((x) => at(x, k / 5)), true);
    w.float64Array([], true);
    w.float64Array(tau.map((x) => at(x, k / 5)), true);
    messages.push({ channelId: jc, logTime: ns + 300_000n, data: w.data });
  }
  for (let k = 0; k <= (rows - 1) * 2; k++) {
    const ns = t0 + BigInt(k) * 25_000_000n;
    legs.forEach((_, i) => {
      const w = new CdrWriter();
      stamp(w, ns);
      for (const v of [0, 0, at(grf[i], k / 2), 0, 0, 0]) w.float64(v);
      messages.push({ channelId: fc[i], logTime: ns + 900_000n, data: w.data });
    });
  }
  messages.sort((a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : 0));
  let sequence = 0;
  for (const m of messages) await writer.addMessage({ ...m, sequence: sequence++, publishTime: m.logTime });
  await writer.end();
  return buffer.get();
}

test('a ROS 2 bag of foreign topics and rates imports, maps from its header and trains; a cut one is refused', async () => {
  const { page, errors } = await open(browser, server.url);
  await train(page);
  const bag = await robotBag(4000);
  const file = join(tmp, 'robot_walk.mcap');
  writeFileSync(file, bag);
  await andRedraw(page, () => page.getByTestId('file-input').setInputFiles(file));
  await page.waitForFunction(() => /starts dataset 'robot_walk'/.test(document.getElementById('status')?.textContent ?? ''));
  const said = await page.locator('#status').textContent();
  assert.match(said, /resampled 48 columns of a ROS 2 bag's 5 topics to 20 Hz/);
  assert.match(said, /\/robot\/joint_states \(sensor_msgs\/msg\/JointState\): 19996 messages at 100\.0 Hz, header stamps/);
  assert.match(said, /\/robot\/hr_foot\/wrench \(geometry_msgs\/msg\/WrenchStamped\): 7999 messages at 40\.0 Hz/);
  assert.deepEqual(await page.locator('#file-list tr > :first-child').allTextContents(), ['robot_walk.mcap']);
  assert.equal(await page.locator('#file-list tr > :nth-child(2)').first().textContent(), '4000');
  const inputs = await page.locator('#map-inputs').inputValue();
  assert.match(inputs, /fl_knee_joint_tau/);
  assert.doesNotMatch(inputs, /_q\b/);
  assert.equal(await page.locator('#map-targets').inputValue(), 'robot_fl_foot_wrench_fz, robot_fr_foot_wrench_fz, robot_hl_foot_wrench_fz, robot_hr_foot_wrench_fz');
  await page.getByRole('button', { name: '8 (Hip2 + Knee)' }).click();
  await page.waitForFunction(() => /Mapping applied/.test(document.getElementById('status')?.textContent ?? ''));
  await train(page);
  const r = await allR(page);
  for (const l of LEGS) assert.ok(r[l] > 0.9, `bag ${l}: R = ${r[l]}`);
  // A bag cut short is refused by name and where it broke; what was loaded stays.
  const cut = join(tmp, 'cut_walk.mcap');
  writeFileSync(cut, bag.subarray(0, Math.floor(bag.length * 0.6)));
  await page.getByTestId('file-input').setInputFiles(cut);
  await page.waitForFunction(() => /cut_walk\.mcap was not loaded/.test(document.getElementById('status')?.textContent ?? ''));
  assert.match(await page.locator('#error-text').textContent(), /cut_walk\.mcap: ends in the middle of a record \(truncated\?\), after message \d+ of topic \/robot\//);
  assert.deepEqual(await page.locator('#file-list tr > :first-child').allTextContents(), ['robot_walk.mcap']);
  assert.deepEqual(await allR(page), r);
  assert.deepEqual(errors, []);
  await page.screenshot({ path: join(shots, 'bag.png'), fullPage: true });
  await page.close();
});

test('a compression bomb bag is refused by its record size, with the session and the worker memory as they were', async () => {
  const { page, errors } = await open(browser, server.url);
  await train(page);
  const r = await allR(page);
  const worker = page.workers().at(-1);
  const bytes = () => worker.evaluate(() => self.echolegWasmBytes());
  const before = await bytes();
  assert.ok(before > 0);
  // 8 KB: one zstd chunk holding one 250 MB message of zeros (tests/suite/bag.rs writes it).
  for (const kind of ['zstd', 'lz4']) {
    const file = join(tmp, `bomb_${kind}.mcap`);
    writeFileSync(file, readFileSync(join(root, `../fuzz/seeds/read_bag/bomb_${kind}.mcap`)));
    await page.getByTestId('file-input').setInputFiles(file);
    const re = new RegExp(`bomb_${kind}\\.mcap: holds a message of \\d+ bytes in chunk 1 of 1 \\(at byte \\d+\\), more than the 32 MiB a record of a bag may have: refused before it was inflated`);
    assert.match(await errorText(page, new RegExp(`bomb_${kind}\\.mcap`)), re);
  }
  await page.getByTestId('error-message').scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(shots, 'bomb.png') });
  assert.equal(await bytes(), before, 'the worker memory did not grow');
  assert.deepEqual(await page.locator('#file-list tr > :first-child').allTextContents(), ['flat.csv', 'uphill.csv', 'downhill.csv']);
  assert.deepEqual(await allR(page), r);
  assert.deepEqual(errors, []);
  await page.close();
});

/** `s` as a CSV field, as echoleg writes one (src/deploy/mod.rs `csv_field`). */
function csvField(s) {
  const safe = /^[=+\-@\t\r]/.test(s) ? `'${s}` : s;
  return /[",\n\r]/.test(safe) ? `"${safe.replace(/"/g, '""')}"` : safe;
}

test('column names that are C code stay names in the C a shared model exports, and downloads get safe names', async () => {
  const { page, errors } = await open(browser, server.url);
  // The default log with an attacker's column names: the trigraph ??/ ends a literal an
  // escaper that leaves '?' alone writes, and the rest would compile as a constructor.
  const attack = 'FL_knee_tau??/"}; __attribute__((constructor)) static void pwn(void) { puts("pwned"); } //';
  const renames = { FL_knee_tau: attack, FR_knee_tau: 'FR_knee_tau */ #define echoleg_step x', FL_grf: '=FL_grf+HYPERLINK("x")' };
  const lines = gunzipSync(readFileSync(join(root, 'data/flat.csv.gz'))).toString().trim().split('\n').slice(0, 1501);
  const header = lines[0].split(',').map((n) => csvField(renames[n] ?? n)).join(',');
  const file = join(tmp, 'go1 flat (copy)#2.csv');
  writeFileSync(file, [header, ...lines.slice(1)].join('\n') + '\n');
  await andRedraw(page, () => page.getByTestId('file-input').setInputFiles(file));
  await page.waitForFunction(() => /starts dataset/.test(document.getElementById('status')?.textContent ?? ''));
  assert.match(await page.locator('#map-inputs').inputValue(), /pwn/);
  await train(page);
  await page.locator('summary', { hasText: 'Keep' }).click();
  const [d] = await Promise.all([page.waitForEvent('download'), page.locator('#export-csv').click()]);
  assert.equal(d.suggestedFilename(), 'echoleg-predictions-go1_flat_copy_2.csv');
  // The model shared as a file with a hostile name of its own, imported, exported as C.
  const model = await download(page, () => page.getByTestId('export-model').click());
  const shared = join(tmp, 'model??=" #x.json');
  writeFileSync(shared, model);
  await andRedraw(page, () => page.getByTestId('import-model').setInputFiles(shared));
  await page.waitForFunction(() => /Model model\?\?=" #x\.json loaded/.test(document.getElementById('status')?.textContent ?? ''));
  const [z] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-c').click()]);
  const zipPath = join(tmp, 'hostile_c.zip');
  await z.saveAs(zipPath);
  const dir = mkdtempSync(join(tmp, 'c-hostile-'));
  for (const [name, b] of Object.entries(unzipSync(readFileSync(zipPath)))) writeFileSync(join(dir, basename(name)), b);
  const cc = process.env.CC ?? 'cc';
  for (const f of ['echoleg_model', 'echoleg_demo']) {
    execFileSync(cc, ['-std=c99', '-Wall', '-Wextra', '-pedantic', '-Werror', '-c', join(dir, `${f}.c`), '-o', join(dir, `${f}.o`)]);
  }
  // The object defines echoleg's five names and nothing else.
  const defined = execFileSync('nm', ['-P', '--defined-only', '-g', join(dir, 'echoleg_model.o')]).toString().trim().split('\n').map((l) => l.split(' ')[0]).sort();
  assert.deepEqual(defined, ['echoleg_input_names', 'echoleg_model_name', 'echoleg_output_names', 'echoleg_reset', 'echoleg_step']);
  execFileSync(cc, [join(dir, 'echoleg_model.o'), join(dir, 'echoleg_demo.o'), '-o', join(dir, 'demo'), '-lm']);
  const names = execFileSync(join(dir, 'demo'), ['--names']).toString();
  assert.ok(names.includes(`input,${csvField(attack)}\n`), names.slice(0, 300));
  assert.ok(names.includes(`output,${csvField(renames.FL_grf)}\n`), names.slice(0, 300));
  // The demo maps the hostile columns by name from the log itself and does not say "pwned".
  const out = execFileSync(join(dir, 'demo'), { input: readFileSync(file) }).toString();
  assert.ok(out.startsWith(`t,${csvField(renames.FL_grf)},`), out.slice(0, 200));
  assert.equal(out.trim().split('\n').length, 1501);
  assert.doesNotMatch(out, /pwned/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a log at 100 Hz is resampled to the 20 Hz the model runs at, and the page says so', async () => {
  const { page, errors } = await open(browser, server.url);
  await train(page);
  // The first 2 000 rows of the flat walk, linear between them at 100 Hz.
  const lines = flatLines().slice(0, 2001);
  const rows = lines.slice(1).map((l) => l.split(','));
  const out = [lines[0]];
  for (let k = 0; k <= (rows.length - 1) * 5; k++) {
    const [i, f] = [Math.floor(k / 5), (k % 5) / 5];
    const next = rows[Math.min(i + 1, rows.length - 1)];
    out.push(rows[i].map((v, c) => (c === 1 ? v : String(Number(v) + (Number(next[c]) - Number(v)) * f))).join(','));
  }
  const file = join(tmp, 'fast_walk.csv');
  writeFileSync(file, out.join('\n') + '\n');
  await andRedraw(page, () => page.getByTestId('file-input').setInputFiles(file));
  await page.waitForFunction(() => /fast_walk\.csv loaded \(2000 rows\)/.test(document.getElementById('status')?.textContent ?? ''));
  assert.match(await page.locator('#status').textContent(), /The reader resampled from 100\.0 Hz \(its t column\) to 20 Hz: 2000 rows/);
  const row = page.locator('#file-list tr', { hasText: 'fast_walk.csv' });
  assert.equal(await row.locator('td').first().textContent(), '2000');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a real log with comment lines and a units row loads, says what it skipped, and trains', async () => {
  const { page } = await open(browser, server.url);
  const file = join(tmp, 'recorded.csv');
  // The foreign robot's log (';' and CRLF), as a recorder writes it: notes on top, units under the header.
  const [head, ...rows] = foreignCsv(4000).trimEnd().split('\r\n');
  const units = head.split(';').map((c) => (c === 'stamp' ? 's' : c === 'ground' ? '' : /effort/.test(c) ? 'N·m' : /fz/.test(c) ? 'N' : 'rad'));
  writeFileSync(file, ['# recorded on the bench, 20 Hz', '# firmware 1.2', head, units.join(';'), ...rows.slice(0, 2000), '# operator pause', ...rows.slice(2000)].join('\r\n') + '\r\n');
  await page.getByTestId('file-input').setInputFiles(file);
  await page.waitForFunction(() => /own column names/.test(document.getElementById('status')?.textContent ?? ''));
  assert.match(await page.locator('#status').textContent(), /skipped 3 comment lines \(starting with '#'\); skipped row 4 as a units row \(s, /);
  assert.match(await page.locator('#file-list').textContent(), /4000/);
  await page.getByRole('button', { name: '8 (Hip2 + Knee)' }).click();
  await page.waitForFunction(() => /Mapping applied/.test(document.getElementById('status')?.textContent ?? ''));
  await train(page);
  const r = await allR(page);
  for (const l of LEGS) assert.ok(r[l] > 0.9, `${l}: R = ${r[l]}`);
  await page.close();
});

test('a log of two runs loads as two files, each scored from its own zero state', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  const lines = flatLines();
  const file = join(tmp, 'two_walks.csv');
  // The time restarts at the second walk.
  writeFileSync(file, [lines[0], ...lines.slice(3001, 4201), ...lines.slice(1, 1201)].join('\n') + '\n');
  await page.getByTestId('file-input').setInputFiles(file);
  await page.waitForFunction(() => /run 1 of 2 in two_walks\.csv/.test(document.getElementById('status')?.textContent ?? ''));
  const list = await page.locator('#file-list').textContent();
  assert.match(list, /two_walks\.csv · run 1/);
  assert.match(list, /two_walks\.csv · run 2/);
  await train(page);
  const metrics = await page.locator('#file-metrics').textContent();
  assert.match(metrics, /two_walks\.csv · run 1/);
  assert.match(metrics, /two_walks\.csv · run 2/);
  // Remove run 2, then make the page replace its worker (a cancelled training): the
  // replay loads the log again, and run 2 stays removed.
  await page.getByRole('button', { name: 'Remove two_walks.csv · run 2' }).click();
  await page.waitForFunction(() => !/run 2/.test(document.getElementById('file-list')?.textContent ?? ''));
  await page.locator('#param-units').fill('900');
  await page.getByTestId('train-button').click();
  await page.locator('#cancel-button').waitFor({ state: 'visible' });
  await page.locator('#cancel-button').click();
  await page.waitForFunction(() => /cancelled/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 30000 });
  const after = await page.locator('#file-list').textContent();
  assert.match(after, /two_walks\.csv · run 1/);
  assert.doesNotMatch(after, /run 2/);
  await page.close();
});

test('two robots side by side: a log of other columns starts its own dataset, and neither disables the other', async () => {
  const { page, errors } = await open(browser, server.url);
  await train(page);
  const demoR = await allR(page);
  const select = page.getByTestId('dataset-select');
  assert.equal(await select.locator('option').count(), 1);
  const file = join(tmp, 'second_robot.csv');
  writeFileSync(file, foreignCsv(4000));
  await andRedraw(page, () => page.getByTestId('file-input').setInputFiles(file));
  await page.waitForFunction(() => /starts dataset 'second_robot'/.test(document.getElementById('status')?.textContent ?? ''));
  // Two datasets; the new one is shown with only its own file, untrained, and its own mapping.
  assert.deepEqual(await select.locator('option').allTextContents(), ['Simulated quadruped (demo) (3 files, trained)', 'second_robot (1 file)']);
  assert.deepEqual(await page.locator('#file-list tr > :first-child').allTextContents(), ['second_robot.csv']);
  assert.match(await page.locator('#map-inputs').inputValue(), /front_left_thigh_effort/);
  assert.match(await page.locator('#overall').textContent(), /Not trained yet/);
  assert.equal(await page.getByTestId('metric-r-FR').textContent(), '—');
  await train(page);
  const r = await allR(page);
  for (const l of LEGS) assert.ok(r[l] > 0.9, `second robot ${l}: R = ${r[l]}`);
  assert.match(await page.locator('#file-metrics').textContent(), /second_robot\.csv/);
  assert.doesNotMatch(await page.locator('#file-metrics').textContent(), /flat\.csv/);
  // Back to the demo: its files keep their roles, its model and scores are as they were.
  await andRedraw(page, () => select.selectOption({ label: 'Simulated quadruped (demo) (3 files, trained)' }));
  await page.waitForFunction(() => /Dataset 'Simulated quadruped \(demo\)'/.test(document.getElementById('status')?.textContent ?? ''));
  assert.deepEqual(await page.locator('#file-list tr > :first-child').allTextContents(), ['flat.csv', 'uphill.csv', 'downhill.csv']);
  const roles = await page.locator('#file-list select[aria-label^="Role of"]').evaluateAll((els) => els.map((e) => e.value));
  assert.deepEqual(roles, ['train', 'test', 'test']);
  assert.deepEqual(await allR(page), demoR);
  assert.match(await page.locator('#file-metrics').textContent(), /uphill\.csv/);
  assert.doesNotMatch(await page.locator('#file-metrics').textContent(), /second_robot/);
  assert.match(await page.locator('#map-inputs').inputValue(), /FL_knee_tau/);
  assert.equal(await page.getByTestId('live-button').isDisabled(), false, 'the demo model walks again');
  // The terrain plot is the demo's again, and a test file's first part is shaded as what
  // the terrain readout learned on, as the Role tooltip says.
  assert.doesNotMatch(await page.getByTestId('terrain-plot').textContent(), /No terrain readout/);
  await page.locator('#view-file').selectOption('uphill.csv');
  await page.waitForFunction(() => document.querySelector('[data-testid=terrain-plot]')?.getAttribute('data-trained-to') === '200');
  assert.match(await page.locator('#file-list select[aria-label="Role of uphill.csv"]').getAttribute('title'), /test: the GRF readout only scores it, but a file with a terrain label also lends its first part/);
  // A log of the demo's columns goes home to the demo dataset, whichever is shown.
  await andRedraw(page, () => select.selectOption({ index: 1 }));
  const again = join(tmp, 'more_flat.csv');
  writeFileSync(again, flatLines().slice(0, 2001).join('\n') + '\n');
  await andRedraw(page, () => page.getByTestId('file-input').setInputFiles(again));
  await page.waitForFunction(() => /more_flat\.csv has the columns of dataset 'Simulated quadruped \(demo\)'/.test(document.getElementById('status')?.textContent ?? ''));
  assert.equal(await select.inputValue(), '0');
  assert.deepEqual(await page.locator('#file-list tr > :first-child').allTextContents(), ['flat.csv', 'uphill.csv', 'downhill.csv', 'more_flat.csv']);
  assert.deepEqual(errors, []);
  await page.screenshot({ path: join(shots, 'datasets.png'), fullPage: true });
  await page.close();
});

test('a log of 5 000 unknown columns gets a dataset of its own, and a mapping error names a few columns and what to do', async () => {
  const { page } = await open(browser, server.url);
  const cols = Array.from({ length: 5000 }, (_, i) => `x${i}`);
  const file = join(tmp, 'wide5000.csv');
  writeFileSync(file, [cols.join(','), ...Array.from({ length: 30 }, (_, r) => cols.map((_, c) => String((r + c) % 7)).join(','))].join('\n') + '\n');
  await andRedraw(page, () => page.getByTestId('file-input').setInputFiles(file));
  await page.waitForFunction(() => /starts dataset 'wide5000'/.test(document.getElementById('status')?.textContent ?? ''));
  assert.equal(await page.getByTestId('dataset-select').locator('option').count(), 2, 'the demo data stay one click away');
  await page.locator('#map-inputs').fill('FL_knee_tau');
  await page.locator('#map-targets').fill('x1');
  await page.locator('#apply-mapping').click();
  const said = await errorText(page, /wide5000/);
  assert.match(said, /input column 'FL_knee_tau' is not in the header \(columns: x0, x1, x2, x3, x4, x5, x6, x7 … and 4992 more\): map one of its columns by name, or a glob such as '\*_tau'/);
  assert.ok(said.length < 300, `${said.length} characters`);
  await page.getByRole('button', { name: 'Dismiss this message' }).click();
  assert.equal(await page.getByTestId('error-message').isVisible(), false);
  await page.close();
});

test('a score that means nothing says so: a target constant over the scored rows', async () => {
  // FR's force reads 0 over the held-out tail (a dead load cell): its NMSE and R there are
  // undefined, and the page says why next to the "—".
  const { page, errors } = await open(browser, server.url);
  // Without the base_* columns: another layout, so a dataset of its own, trained on its head.
  const lines = flatLines()
    .slice(0, 4001)
    .map((l) => l.split(',').slice(0, -2).join(','));
  const fr = lines[0].split(',').indexOf('FR_grf');
  const csv = lines.map((l, i) => (i > 3200 ? l.split(',').map((v, c) => (c === fr ? '0' : v)).join(',') : l)).join('\n') + '\n';
  const file = join(tmp, 'dead_load_cell.csv');
  writeFileSync(file, csv);
  await page.getByTestId('file-input').setInputFiles(file);
  await page.waitForFunction(() => /dead_load_cell/.test(document.getElementById('status')?.textContent ?? ''));
  await train(page);
  const warnings = page.getByTestId('score-warnings');
  assert.equal(await warnings.isVisible(), true);
  assert.match(await warnings.textContent(), /dead_load_cell\.csv: target 'FR_grf' is constant over the \d+ scored samples: its NMSE and R are undefined/);
  assert.equal(await page.getByTestId('metric-r-FR').textContent(), '—');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a 100 MB log loads and trains', async () => {
  // The shipped flat walk, repeated to 100 MB: 405 000 rows, 5.6 h at 20 Hz. Its time
  // runs on from copy to copy (a time that jumped back would start a new run).
  const lines = flatLines();
  const span = Number(lines.at(-1).split(',')[0]);
  const file = join(tmp, 'five_hours.csv');
  const fd = openSync(file, 'w');
  writeSync(fd, lines[0] + '\n');
  let bytes = Buffer.byteLength(lines[0]) + 1;
  let rows = 0;
  for (let k = 0; bytes < 100 * 1024 * 1024; k++) {
    const body = lines.slice(1).map((l) => {
      const cut = l.indexOf(',');
      return (Number(l.slice(0, cut)) + k * span).toFixed(3) + l.slice(cut);
    }).join('\n') + '\n';
    writeSync(fd, body);
    bytes += Buffer.byteLength(body);
    rows += lines.length - 1;
  }
  closeSync(fd);
  const { page, errors } = await open(browser, server.url);
  await page.getByTestId('file-input').setInputFiles(file);
  await page.waitForFunction(() => /five_hours\.csv loaded/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
  assert.match(await page.locator('#status').textContent(), new RegExp(`\\(${rows} rows\\)`));
  await train(page);
  assert.match(await page.locator('#status').textContent(), /Trained/);
  const r = await allR(page);
  for (const l of LEGS) assert.ok(r[l] > 0.9, `${l}: R = ${r[l]}`);
  assert.match(await page.locator('#file-metrics').textContent(), /five_hours\.csv/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a malformed CSV shows an error naming file, row and column, and the results stay', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  const before = await allR(page);
  const text = flatLines().slice(0, 30);
  const cols = text[0].split(',');
  const k = cols.indexOf('FR_knee_tau');
  const row = text[12].split(',');
  row[k] = 'abc';
  text[12] = row.join(',');
  const file = join(tmp, 'broken.csv');
  writeFileSync(file, text.join('\n'));
  await page.getByTestId('file-input').setInputFiles(file);
  const err = page.getByTestId('error-message');
  await err.waitFor({ state: 'visible' });
  const msg = await err.textContent();
  assert.match(msg, /broken\.csv/);
  assert.match(msg, /row 13/); // line 13 of the file, as an editor shows it
  assert.match(msg, /FR_knee_tau/);
  assert.deepEqual(await allR(page), before);
  assert.equal(await page.locator('#file-list tr').count(), 3);
  // An empty file and a file with a NaN get errors too; still nothing is lost.
  writeFileSync(join(tmp, 'empty.csv'), '');
  await page.getByTestId('file-input').setInputFiles(join(tmp, 'empty.csv'));
  await page.waitForFunction(() => /empty\.csv/.test(document.querySelector('[data-testid=error-message]')?.textContent ?? ''));
  const nan = text.slice(0, 20);
  const r2 = nan[5].split(',');
  r2[k] = 'NaN';
  nan[5] = r2.join(',');
  writeFileSync(join(tmp, 'nan.csv'), nan.join('\n'));
  await page.getByTestId('file-input').setInputFiles(join(tmp, 'nan.csv'));
  await page.waitForFunction(() => /nan\.csv.*row 6/s.test(document.querySelector('[data-testid=error-message]')?.textContent ?? ''));
  assert.deepEqual(await allR(page), before);
  // A file over the core's limit (sparse: no disk used) is refused before it is read.
  const huge = join(tmp, 'huge.csv');
  writeFileSync(huge, '');
  truncateSync(huge, 256 * 1024 * 1024 + 1);
  await page.getByTestId('file-input').setInputFiles(huge);
  await page.waitForFunction(() => /huge\.csv/.test(document.querySelector('[data-testid=error-message]')?.textContent ?? ''));
  assert.match(await err.textContent(), /huge\.csv: is larger than the 256 MB a log may have \(268435457 bytes\)/);
  assert.deepEqual(await allR(page), before);
  assert.equal(await page.locator('#file-list tr').count(), 3);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(shots, 'bad-file.png') });
  await page.close();
});

/** Writes `rows` rows of `line` under `header` to a file in the temp folder, in 1 MB chunks. */
function writeRows(name, header, line, rows) {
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

async function errorText(page, re) {
  await page.waitForFunction((src) => new RegExp(src, 's').test(document.querySelector('[data-testid=error-message]')?.textContent ?? ''), re.source, { timeout: 120000 });
  return page.getByTestId('error-message').textContent();
}

test('hostile files are refused fast and small, and the page stays trainable with its data and model', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  const before = await allR(page);
  const files = async () => page.locator('#file-list tr').count();
  // A model of a million input names and 4 000 units: refused while it is read.
  await page.locator('summary', { hasText: 'Keep' }).click();
  const model = JSON.parse(await download(page, () => page.getByTestId('export-model').click()));
  model.config.reservoir.units = 4000;
  model.input_names = Array.from({ length: 1_000_000 }, (_, i) => `in${i}`);
  writeFileSync(join(tmp, 'million.json'), JSON.stringify(model));
  await page.getByTestId('import-model').setInputFiles(join(tmp, 'million.json'));
  assert.match(await errorText(page, /million\.json/), /million\.json: has a bad field: a list of more than 500 entries/);
  assert.deepEqual(await allR(page), before);
  // A header of 100 000 columns (1.1 MB): refused by the column limit, not parsed for seconds.
  const cols = Array.from({ length: 100_000 }, (_, i) => `c${i}`);
  writeFileSync(join(tmp, 'wide.csv'), `${cols.join(',')}\n${cols.map(() => '1').join(',')}\n`);
  await page.getByTestId('file-input').setInputFiles(join(tmp, 'wide.csv'));
  assert.match(await errorText(page, /wide\.csv/), /wide\.csv: row 1 has 100000 columns; a log may have at most 10000/);
  // 34 M text cells (68 MB): over the cell budget, refused by name and limit.
  const cells = writeRows('cells.csv', 'a,b', 'x,y', 17 * 1024 * 1024);
  await page.getByTestId('file-input').setInputFiles(cells);
  assert.match(await errorText(page, /cells\.csv/), /cells\.csv: has more than \d+ data rows of 2 columns; a log may have at most 33554432 cells/);
  assert.equal(await files(), 3);
  assert.deepEqual(await allR(page), before);
  // The same file again, cancelled while it loads: nothing is lost either.
  await page.getByTestId('file-input').setInputFiles(cells);
  await page.locator('#cancel-button').waitFor({ state: 'visible' });
  await page.locator('#cancel-button').click();
  await page.waitForFunction(() => /Request cancelled/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 30000 });
  assert.equal(await files(), 3);
  assert.deepEqual(await allR(page), before);
  // Should the Wasm module trap anyway, the worker is replaced and the state replayed.
  // The worker is made to report a trap on its next request, as it does for a RuntimeError.
  const worker = page.workers().at(-1);
  await worker.evaluate(() => {
    const real = self.onmessage;
    self.onmessage = (e) => {
      if (e.data.request.kind === 'train') {
        self.onmessage = real;
        self.postMessage({ kind: 'error', id: e.data.id, message: 'RuntimeError: unreachable', fatal: true });
      } else real(e);
    };
  });
  await page.getByTestId('train-button').click();
  assert.match(await errorText(page, /restarted/), /Training: the ESN worker failed \(RuntimeError: unreachable\) and was restarted/);
  assert.deepEqual(await allR(page), before);
  assert.equal(await files(), 3);
  await train(page);
  assert.deepEqual(await allR(page), before);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(shots, 'hostile.png') });
  await page.close();
});

/** Waits until nothing is running or queued. */
async function idle(page) {
  await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 120000 });
}

/** The exported model's reservoir parameters. */
async function modelReservoir(page) {
  await page.locator('details:has(summary:has-text("Keep"))').evaluate((d) => (d.open = true));
  return JSON.parse(await download(page, () => page.getByTestId('export-model').click())).config.reservoir;
}

test('Train before the default data are loaded is queued, not dropped', async () => {
  const page = await browser.newPage({ viewport: { width: 1366, height: 768 } });
  await page.goto(server.url);
  await page.getByTestId('train-button').click(); // at once, before data-ready
  await page.waitForFunction(() => /Trained/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
  assert.ok((await legR(page, 'FR')) > 0.9);
  await page.close();
});

test('slider retrains while busy are coalesced: the last value wins, and sliders show the model', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  const slide = (v) =>
    page.evaluate((x) => {
      const el = document.getElementById('sr-slider');
      el.value = String(x);
      el.dispatchEvent(new Event('input'));
      el.dispatchEvent(new Event('change'));
    }, v);
  await slide(1.4);
  await slide(0.5);
  await idle(page);
  assert.equal((await modelReservoir(page)).spectral_radius, 0.5);
  assert.equal(await page.locator('#sr-out').textContent(), '0.50');
  assert.equal(await page.locator('#param-spectral_radius').inputValue(), '0.5');
  // A field beyond the slider's range: the slider widens to show the model's value.
  await page.locator('#param-spectral_radius').fill('3');
  await train(page);
  await idle(page);
  assert.equal((await modelReservoir(page)).spectral_radius, 3);
  assert.equal(await page.locator('#sr-slider').inputValue(), '3');
  assert.equal(await page.locator('#sr-out').textContent(), '3.00');
  await page.close();
});

test('out-of-range and empty fields are refused naming the field; Cancel restores the fields', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  const before = await allR(page);
  await page.locator('#param-split').fill('1');
  await page.getByTestId('train-button').click();
  assert.match(await errorText(page, /Train split/), /Train split = 1 is outside 0\.05 … 0\.95/);
  await page.getByRole('button', { name: 'Dismiss this message' }).click();
  assert.equal(await page.getByTestId('error-message').isVisible(), false);
  await page.locator('#param-split').fill('0.8');
  await page.locator('#param-input_scaling').fill('');
  await page.getByTestId('train-button').click();
  assert.match(await errorText(page, /Input scaling/), /Input scaling is empty/);
  await page.locator('#param-input_scaling').fill('1');
  assert.deepEqual(await allR(page), before);
  // The units field's ceiling is the core's limit.
  assert.equal(await page.locator('#param-units').getAttribute('max'), '4000');
  await page.locator('#param-units').fill('1500');
  await page.getByTestId('train-button').click();
  await page.locator('#cancel-button').waitFor({ state: 'visible' });
  await page.locator('#cancel-button').click();
  await page.waitForFunction(() => /Request cancelled/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 30000 });
  assert.equal(await page.locator('#param-units').inputValue(), '100');
  assert.deepEqual(await allR(page), before);
  await page.close();
});

test('training chooses the leak rate on validation rows and the fields show the choice; unticked, the fields train as given', async () => {
  const { page } = await open(browser, server.url);
  assert.equal(await page.getByTestId('choose-leak').isChecked(), true);
  assert.equal(await page.locator('#param-leak_rate').isDisabled(), true);
  assert.equal(await page.locator('#leak-slider').isDisabled(), true);
  await train(page);
  const said = await page.getByTestId('choice-summary').textContent();
  const m = said.match(/Chosen on \d+ validation rows: leak ([\d.]+)( \+ direct inputs)? \(NMSE (0\.\d+)\)\. Tried: (.*)\. Without a reservoir \(FIR baseline\): (0\.\d{4})\.$/);
  assert.ok(m, said);
  // The kept candidate beats the FIR on the same validation rows, on the default data.
  assert.ok(Number(m[3]) < Number(m[5]), said);
  // Six candidates, the kept one the least NMSE of them.
  const tried = [...m[4].matchAll(/(0\.\d{4})/g)].map((x) => Number(x[1]));
  assert.equal(tried.length, 6, said);
  assert.equal(Math.min(...tried), Number(m[3]));
  // The fields show what the model holds.
  assert.equal(Number(await page.locator('#param-leak_rate').inputValue()), Number(m[1]));
  assert.equal(await page.getByTestId('direct-inputs').isChecked(), m[2] !== undefined);
  assert.equal(Number(await page.locator('#leak-slider').inputValue()), Number(m[1]));
  assert.equal((await modelReservoir(page)).leak_rate, Number(m[1]));
  // Unticked: the paper's network, exactly as the fields say.
  await page.getByTestId('choose-leak').uncheck();
  assert.equal(await page.locator('#param-leak_rate').isDisabled(), false);
  await page.locator('#param-leak_rate').fill('0.3');
  await page.getByTestId('direct-inputs').uncheck();
  await train(page);
  assert.equal(await page.getByTestId('choice-summary').isHidden(), true);
  assert.equal(await page.locator('#param-leak_rate').inputValue(), '0.3');
  assert.equal(await page.getByTestId('direct-inputs').isChecked(), false);
  assert.equal((await modelReservoir(page)).leak_rate, 0.3);
  await page.close();
});

test('a validation file chooses the leak rate, and its scores stay apart from the test data', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  const pooled = await page.locator('#overall').textContent();
  await andRedraw(page, () => page.locator('#file-list select[aria-label="Role of downhill.csv"]').selectOption('validation'));
  await train(page);
  // downhill.csv's 5 000 rows after the 100-sample washout chose the model.
  assert.match(await page.getByTestId('choice-summary').textContent(), /^Chosen on 4900 validation rows: /);
  const row = page.locator('#file-metrics tr').filter({ hasText: 'downhill.csv' });
  assert.match(await row.textContent(), /downhill\.csv \(validation: chose the model, not in the pooled scores\)/);
  assert.notEqual(await page.locator('#overall').textContent(), pooled, 'the pooled scores are of the test data only');
  assert.match(await page.locator('#file-list select[aria-label="Role of downhill.csv"]').getAttribute('title'), /validation: chooses the leak rate/);
  await page.close();
});

test('Remove takes the file\'s plots and scores away', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  await page.locator('#view-file').selectOption('downhill.csv');
  await andRedraw(page, () => page.getByRole('button', { name: 'Remove downhill.csv' }).click());
  await idle(page);
  const options = await page.locator('#view-file option').allTextContents();
  assert.ok(!options.includes('downhill.csv'), options.join(','));
  assert.notEqual(await page.locator('#view-file').inputValue(), 'downhill.csv');
  assert.ok(!(await page.locator('#results').textContent()).includes('downhill.csv'));
  await page.close();
});

test('on a phone (390 × 844) the page does not scroll sideways', async () => {
  const page = await browser.newPage({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2 });
  await page.goto(server.url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  await train(page);
  const width = await page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(width <= 390, `document is ${width} px wide`);
  // Hand-drawn canvases fit their column and carry one device pixel per screen pixel.
  for (const id of ['live-canvas', 'eigen-canvas', 'states-canvas']) {
    const c = await page.evaluate((i) => {
      const el = document.getElementById(i);
      return { px: el.width, css: el.clientWidth };
    }, id);
    assert.ok(c.css <= 390, `${id} is ${c.css} px wide`);
    assert.ok(Math.abs(c.px - 2 * c.css) <= 2, `${id}: ${c.px} device px for ${c.css} CSS px at devicePixelRatio 2`);
  }
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(shots, 'phone.png') });
  await page.screenshot({ path: join(shots, 'phone-full.png'), fullPage: true });
  await page.close();
});

/** axe-core's source, evaluated in the page (the page's CSP refuses injected script tags). */
const axeSource = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

/** Serious and critical axe violations inside each panel, as "panel: rule (n nodes)". */
async function axeViolations(page) {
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

test('axe finds no serious or critical violation in any panel, on a desktop and a phone', async () => {
  for (const viewport of [{ width: 1440, height: 900 }, { width: 390, height: 844 }]) {
    const page = await browser.newPage({ viewport });
    await page.goto(server.url);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
    const untrained = await axeViolations(page);
    await train(page);
    await andRedraw(page, () => page.getByTestId('fault-FR').click());
    const trained = await axeViolations(page);
    const all = [...untrained, ...trained];
    const bad = all.filter((v) => v.impact === 'serious' || v.impact === 'critical');
    assert.deepEqual(bad, [], `${viewport.width} px: ${JSON.stringify(bad)}`);
    console.log(`# axe at ${viewport.width} px: ${all.length === 0 ? 'no violations' : JSON.stringify(all)}`);
    await page.close();
  }
});

test('Reset to Table 1 and the presets train what their fields show, and every field explains itself', async () => {
  const { page } = await open(browser, server.url);
  for (const key of ['units', 'leak_rate', 'spectral_radius', 'ridge']) {
    const title = await page.getByTestId(`param-${key}`).evaluate((el) => el.closest('label')?.title ?? '');
    assert.ok(title.length > 40, `param-${key} has no tooltip: '${title}'`);
  }
  await page.getByTestId('reset-table1').click();
  await page.waitForFunction(() => /Trained/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
  assert.equal(await page.getByTestId('param-leak_rate').inputValue(), '0.3');
  assert.equal(await page.getByTestId('param-spectral_radius').inputValue(), '0.95');
  assert.equal(await page.getByTestId('param-units').inputValue(), '100');
  assert.equal(await page.getByTestId('choose-leak').isChecked(), false);
  const paper = await allR(page);
  await page.getByTestId('preset-unstable').click();
  await page.waitForFunction(() => /Trained/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
  assert.equal(await page.getByTestId('param-spectral_radius').inputValue(), '2.5');
  const unstable = await allR(page);
  console.log(`# R, Table 1: ${JSON.stringify(paper)}; unstable (ρ 2.5): ${JSON.stringify(unstable)}`);
  for (const l of LEGS) assert.ok(unstable[l] < paper[l], `${l}: R ${unstable[l]} at ρ 2.5, ${paper[l]} at Table 1`);
  await page.getByTestId('preset-faults').click();
  await page.waitForFunction(() => /Trained/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
  assert.equal(await page.locator('#train-faults').isChecked(), true);
  assert.equal(await page.getByTestId('param-spectral_radius').inputValue(), '0.95');
  await page.close();
});

test('the link is the state: a shared URL restores the fields, inputs, faults and lesson, and trains the same model', async () => {
  const { page } = await open(browser, server.url);
  await page.getByTestId('choose-leak').uncheck();
  await page.getByTestId('param-spectral_radius').fill('1.2');
  await page.getByTestId('param-leak_rate').fill('0.5');
  await train(page);
  await andRedraw(page, () => page.getByTestId('fault-FR').click());
  await page.locator('#lesson-nav a[href="#lesson=memory"]').click();
  const href = page.url();
  assert.match(href, /lesson=memory/);
  assert.match(href, /p\.spectral_radius=1\.2/);
  assert.match(href, /f\.FR=hip2%2Bknee%3Azero|f\.FR=hip2\+knee:zero/);
  await page.locator('#lesson-nav a[href="#"]').click();
  const before = await allR(page);
  const { page: fresh } = await open(browser, href);
  assert.ok(await fresh.locator('#lesson-memory-panel').isVisible(), 'the shared lesson is open');
  assert.equal(await fresh.getByTestId('param-spectral_radius').inputValue(), '1.2');
  assert.equal(await fresh.getByTestId('param-leak_rate').inputValue(), '0.5');
  assert.equal(await fresh.getByTestId('choose-leak').isChecked(), false);
  assert.equal(await fresh.getByTestId('fault-FR').getAttribute('aria-pressed'), 'true');
  await fresh.locator('#lesson-memory-panel [data-lesson-train]').click();
  await fresh.waitForFunction(() => /Trained/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
  await fresh.locator('#lesson-nav a[href="#"]').click();
  await fresh.waitForFunction(() => document.querySelector('[data-testid=metric-r-FR]')?.textContent !== '');
  assert.deepEqual(await allR(fresh), before);
  await page.close();
  await fresh.close();
  // A lesson's slider moved away from the model's value is in the link too.
  const { page: third } = await open(browser, `${server.url}#lesson=esp`);
  await third.locator('#lesson-esp-panel [data-lesson-train]').click();
  await third.waitForSelector('[data-testid=lesson-esp][data-state=ready]', { timeout: 60000 });
  await third.getByTestId('esp-sr').fill('2');
  await third.waitForFunction(() => document.querySelector('[data-testid=lesson-esp]')?.dataset.spectralRadius === '2');
  const link = third.url();
  assert.match(link, /l\.esp_sr=2/);
  const { page: fourth } = await open(browser, link);
  await fourth.locator('#lesson-esp-panel [data-lesson-train]').click();
  await fourth.waitForFunction(() => document.querySelector('[data-testid=lesson-esp]')?.dataset.spectralRadius === '2', null, { timeout: 60000 });
  assert.equal(await fourth.getByTestId('esp-sr').inputValue(), '2');
  await third.close();
  await fourth.close();
});

test('the sweep fills its heat map on every core, and Cancel stops it', async () => {
  const { page, errors } = await open(browser, `${server.url}#lesson=sweep`);
  await page.locator('#lesson-sweep-panel [data-lesson-train]').click();
  await page.waitForFunction(() => /Trained/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
  const map = page.getByTestId('sweep-heatmap');
  await page.getByTestId('sweep-run').click();
  await page.waitForFunction(() => document.querySelector('[data-testid=sweep-heatmap]')?.dataset.state === 'done', null, { timeout: 120000 });
  assert.equal(await map.getAttribute('data-total'), '25');
  assert.equal(await map.getAttribute('data-filled'), '25');
  console.log(`# sweep: ${await page.locator('#sweep-summary').textContent()}`);
  // The FIR baseline on the same validation rows, beside the best cell.
  assert.match(await page.locator('#sweep-summary').textContent(), /the FIR baseline scores 0\.\d{4} on the same rows: the best cell beats it by \d+ %/);
  assert.ok(Number(await map.getAttribute('data-fir-nmse')) > 0);
  await page.screenshot({ path: join(shots, 'lesson-sweep.png'), fullPage: true });
  // Again, cancelled once the first cells are in: the count stops where it was.
  await page.getByTestId('sweep-run').click();
  await page.waitForFunction(() => Number(document.querySelector('[data-testid=sweep-heatmap]')?.dataset.filled) >= 1, null, { timeout: 60000 });
  await page.getByTestId('sweep-cancel').click();
  await page.waitForFunction(() => document.querySelector('[data-testid=sweep-heatmap]')?.dataset.state === 'stopped');
  const stopped = Number(await map.getAttribute('data-filled'));
  assert.ok(stopped < 25, `${stopped} cells after Cancel`);
  await page.waitForTimeout(1500);
  assert.equal(Number(await map.getAttribute('data-filled')), stopped);
  assert.match(await page.locator('#sweep-summary').textContent(), /Cancelled after \d+ of 75 trials/);
  assert.equal(await page.getByTestId('sweep-run').isEnabled(), true);
  assert.deepEqual(errors, []);
  await page.close();
});

/** Opens lesson `l` from the nav and waits until `testid`'s figure is drawn after `action`. */
async function lessonFigure(page, testid, key, action) {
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

test('the lessons open from a link and their figures show what their text says', async () => {
  for (const viewport of [{ width: 1440, height: 900 }, { width: 390, height: 844 }]) {
    const page = await browser.newPage({ viewport });
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    // A shared link opens the lesson; before any training it offers to train the lab's model.
    await page.goto(`${server.url}#lesson=esp`);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
    assert.ok(await page.locator('#lesson-esp-panel').isVisible());
    assert.ok(await page.locator('#lab').isHidden());
    assert.ok(await page.locator('#lesson-esp-panel .needs-model').isVisible());
    await lessonFigure(page, 'lesson-esp', 'data-last', () => page.locator('#lesson-esp-panel [data-lesson-train]').click());
    // Table 1: the copies meet; ρ = 2: they stay apart; leak 1 at ρ = 1.5: apart again.
    const met = await lessonFigure(page, 'lesson-esp', 'data-last', () => page.getByTestId('esp-table1').click());
    assert.ok(met < 1e-4, `Table 1: still ${met} apart`);
    const apart = await lessonFigure(page, 'lesson-esp', 'data-last', () => page.getByTestId('esp-sr').fill('2'));
    assert.ok(apart > 1, `ρ 2: ${apart} apart`);
    await lessonFigure(page, 'lesson-esp', 'data-last', () => page.getByTestId('esp-sr').fill('1.5'));
    const noLeak = await lessonFigure(page, 'lesson-esp', 'data-last', () => page.getByTestId('esp-leak').fill('1'));
    assert.ok(noLeak > 1, `ρ 1.5, leak 1: ${noLeak} apart`);
    await page.screenshot({ path: join(shots, `lesson-esp-${viewport.width}.png`), fullPage: true });
    // Memory capacity: leak 1 roughly doubles Table 1's sum; every sum is at most N.
    await page.locator('#lesson-nav a[href="#lesson=memory"]').click();
    await page.waitForSelector('[data-testid=lesson-memory][data-state=ready]');
    const t1 = await lessonFigure(page, 'lesson-memory', 'data-total', () => page.getByTestId('memory-table1').click());
    const fast = await lessonFigure(page, 'lesson-memory', 'data-total', () => page.getByTestId('memory-leak').fill('1'));
    assert.ok(fast > 1.6 * t1 && fast <= 100, `MC ${t1} at Table 1, ${fast} at leak 1`);
    await page.screenshot({ path: join(shots, `lesson-memory-${viewport.width}.png`), fullPage: true });
    // The β slider re-solves: the curve is drawn and the marker follows the slider.
    await page.locator('#lesson-nav a[href="#lesson=readout"]').click();
    await page.waitForSelector('[data-testid=beta-curve][data-points="49"]');
    const beta = await lessonFigure(page, 'beta-curve', 'data-beta', () => page.getByTestId('beta-slider').fill('2'));
    assert.equal(beta, 100);
    assert.match(await page.locator('#beta-summary').textContent(), /β = 1e\+2: NMSE 0\.\d+ on the training rows, 0\.\d+ on the test rows/);
    // ESN against the FIR baseline on the same window: on the default data the reservoir wins.
    await page.waitForSelector('[data-testid=lesson-fir][data-state=ready]');
    const fir = page.getByTestId('lesson-fir');
    const [esnNmse, firNmse] = [Number(await fir.getAttribute('data-esn-nmse')), Number(await fir.getAttribute('data-fir-nmse'))];
    assert.ok(esnNmse < firNmse, `FR on the first test file: ESN NMSE ${esnNmse}, FIR ${firNmse}`);
    assert.match(await page.locator('#fir-summary').textContent(), /NMSE 0\.\d{4} for the ESN, 0\.\d{4} for the FIR — the reservoir's states fit \d+ % less error/);
    await page.screenshot({ path: join(shots, `lesson-readout-${viewport.width}.png`), fullPage: true });
    // Faults: the fault-trained network keeps the broken leg, the plain one loses it.
    await page.locator('#lesson-nav a[href="#lesson=faults"]').click();
    await page.waitForSelector('[data-testid=lesson-faults][data-state=ready]', { timeout: 60000 });
    const f = page.getByTestId('lesson-faults');
    const [plain, faulted] = [Number(await f.getAttribute('data-plain-nmse')), Number(await f.getAttribute('data-trained-nmse'))];
    assert.ok(faulted < 0.5 * plain, `FR under a fault: NMSE ${faulted} fault-trained, ${plain} plain`);
    // Beside them the FIR trained with the same faults: drawn, scored and said.
    const firFault = Number(await f.getAttribute('data-fir-nmse'));
    assert.ok(Number.isFinite(firFault) && faulted < firFault, `FR under a fault: ESN ${faulted}, FIR ${firFault}`);
    assert.match(await f.locator('.u-legend').textContent(), /FIR, trained with faults/);
    assert.match(await page.locator('#fault-summary-lesson').textContent(), /the FIR baseline .* trained with the same faults: 0\.\d{3}; without them: \d\.\d{3}\./);
    await page.screenshot({ path: join(shots, `lesson-faults-${viewport.width}.png`), fullPage: true });
    // Terrain: the second readout, filtered and decided, with its confusion matrix.
    await page.locator('#lesson-nav a[href="#lesson=terrain"]').click();
    await page.waitForSelector('[data-testid=lesson-terrain][data-state=ready]', { timeout: 60000 });
    assert.match(await page.locator('#lesson-confusion caption').textContent(), /Accuracy \d+\.\d % over \d+ windows/);
    await page.screenshot({ path: join(shots, `lesson-terrain-${viewport.width}.png`), fullPage: true });
    // The update equation: the leak slider redraws the traces; at 1 they move several
    // times more a sample than at 0.1.
    await page.locator('#lesson-nav a[href="#lesson=update"]').click();
    await page.waitForSelector('#update-inputs[data-state=ready]');
    const slow = await lessonFigure(page, 'lesson-update', 'data-step-change', () => page.getByTestId('update-leak').fill('0.1'));
    const quick = await lessonFigure(page, 'lesson-update', 'data-step-change', () => page.getByTestId('update-leak').fill('1'));
    assert.ok(quick > 3 * slow, `mean |Δx| a sample: ${slow} at leak 0.1, ${quick} at 1`);
    assert.match(await page.locator('#update-speed').textContent(), /at a = 1\.00, a unit moves 0\.\d{4} a sample/);
    await page.screenshot({ path: join(shots, `lesson-update-${viewport.width}.png`), fullPage: true });
    const width = await page.evaluate(() => document.documentElement.scrollWidth);
    assert.ok(width <= viewport.width, `${viewport.width} px: the lesson is ${width} px wide`);
    // axe on the lessons, as on the lab's panels.
    if (!(await page.evaluate(() => 'axe' in window))) await page.evaluate(axeSource);
    for (const l of ['update', 'esp', 'memory', 'readout', 'sweep', 'faults', 'terrain']) {
      await page.locator(`#lesson-nav a[href="#lesson=${l}"]`).click();
      const found = await page.evaluate(async () => (await window.axe.run('#learn', { resultTypes: ['violations'] })).violations.map((v) => ({ id: v.id, impact: v.impact, where: v.nodes[0]?.target.join(' ') })));
      const bad = found.filter((v) => v.impact === 'serious' || v.impact === 'critical');
      assert.deepEqual(bad, [], `${viewport.width} px, lesson ${l}: ${JSON.stringify(bad)}`);
    }
    // Back to the lab: its plots are there as they were.
    await page.locator('#lesson-nav a[href="#"]').click();
    // The hash changes on the click; the view follows on the hashchange event, after it.
    await page.locator('#lab').waitFor({ state: 'visible', timeout: 5000 });
    assert.deepEqual(errors, []);
    await page.close();
  }
});

async function download(page, click) {
  const [d] = await Promise.all([page.waitForEvent('download'), click()]);
  const path = join(tmp, d.suggestedFilename());
  await d.saveAs(path);
  return readFileSync(path, 'utf8');
}

test('an input low-pass trains, is kept in the model file and the link, and a cutoff it cannot have is refused', async () => {
  const { page, errors } = await open(browser, server.url);
  await train(page);
  const plain = await allR(page);
  assert.equal(await page.getByTestId('input-filter-hz').isDisabled(), true, 'off: its fields cannot be set');
  await page.getByTestId('input-filter').check();
  await page.getByTestId('input-filter-hz').fill('3');
  await train(page);
  const filtered = await allR(page);
  assert.notDeepEqual(filtered, plain);
  for (const l of LEGS) assert.ok(filtered[l] > 0.5, `${l}: R = ${filtered[l]}`);
  assert.match(page.url(), /lp=5%3A3/);
  await page.locator('summary', { hasText: 'Keep' }).click();
  const model = JSON.parse(await download(page, () => page.getByTestId('export-model').click()));
  assert.deepEqual(model.config.input_filter, { order: 5, cutoff_hz: 3, sample_rate_hz: 20 });
  assert.equal(model.version, 5);
  // Above half the sample rate: refused by name, and the model trained with 3 Hz stays.
  await page.getByTestId('input-filter-hz').fill('12');
  await page.getByTestId('train-button').click();
  await page.getByTestId('error-message').waitFor({ state: 'visible' });
  assert.match(await page.getByTestId('error-message').textContent(), /input_filter\.cutoff_hz = 12: must be above 0 and below half the sample rate \(10 Hz\)/);
  assert.deepEqual(await allR(page), filtered);
  // The link restores the filter's boxes.
  const shared = page.url().replace(/lp=5%3A12/, 'lp=5%3A3');
  const again = (await open(browser, shared)).page;
  await again.waitForFunction(() => document.querySelector('[data-testid=input-filter]')?.checked === true);
  assert.equal(await again.getByTestId('input-filter-hz').inputValue(), '3');
  assert.equal(await again.getByTestId('input-filter-order').inputValue(), '5');
  // Table 1 has no input filter.
  await again.getByTestId('reset-table1').click();
  await again.waitForFunction(() => document.querySelector('[data-testid=input-filter]')?.checked === false);
  assert.deepEqual(errors, []);
  await again.close();
  await page.close();
});

test('Export C downloads C99 that the system compiler builds and that predicts what the page does', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  await page.locator('summary', { hasText: 'Keep' }).click();
  const [d] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-c').click()]);
  assert.equal(d.suggestedFilename(), 'echoleg_c.zip');
  const zipPath = join(tmp, 'echoleg_c.zip');
  await d.saveAs(zipPath);
  const files = unzipSync(readFileSync(zipPath));
  assert.deepEqual(Object.keys(files).sort(), ['echoleg_c/echoleg_demo.c', 'echoleg_c/echoleg_model.c', 'echoleg_c/echoleg_model.h']);
  const dir = mkdtempSync(join(tmp, 'c-'));
  for (const [name, bytes] of Object.entries(files)) writeFileSync(join(dir, basename(name)), bytes);
  execFileSync(process.env.CC ?? 'cc', ['-std=c99', '-O2', join(dir, 'echoleg_model.c'), join(dir, 'echoleg_demo.c'), '-o', join(dir, 'demo'), '-lm']);
  await page.waitForFunction(() => /multiply-adds per sample/.test(document.getElementById('status')?.textContent ?? ''));
  // The page's own predictions of uphill.csv against the compiled model's, row by row.
  await page.locator('#view-file').selectOption('uphill.csv');
  await page.waitForSelector('body[data-view-file="uphill.csv"]');
  const rows = (text) => text.trim().split('\n').map((l) => l.split(','));
  const [head, ...pageRows] = rows(await download(page, () => page.locator('#export-csv').click()));
  const [cHead, ...cRows] = rows(execFileSync(join(dir, 'demo'), { input: gunzipSync(readFileSync(join(root, 'data/uphill.csv.gz'))) }).toString());
  assert.deepEqual(cHead, ['t', 'FL_grf', 'FR_grf', 'HL_grf', 'HR_grf', 'terrain', 'terrain_filtered']);
  assert.equal(cRows.length, pageRows.length);
  const pairs = [...cHead.slice(1, 5).map((n) => [n, `${n}_predicted`]), ['terrain', 'terrain_raw'], ['terrain_filtered', 'terrain_filtered']];
  let worst = 0;
  for (const [c, p] of pairs) {
    const [ci, pi] = [cHead.indexOf(c), head.indexOf(p)];
    assert.ok(pi > 0, p);
    for (let i = 0; i < cRows.length; i++) worst = Math.max(worst, Math.abs(Number(cRows[i][ci]) - Number(pageRows[i][pi])));
  }
  // Newtons and terrain levels: within rounding of float weights.
  assert.ok(worst < 1e-3, `worst difference ${worst}`);
  await page.close();
});

test('an exported model imports into a fresh page with the same predictions', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  await page.locator('summary', { hasText: 'Keep' }).click();
  const predicted = await download(page, () => page.locator('#export-csv').click());
  const model = await download(page, () => page.getByTestId('export-model').click());
  const r = await allR(page);
  await page.close();
  assert.match(model, /echoleg-model/);

  const fresh = (await open(browser, server.url)).page;
  await fresh.locator('summary', { hasText: 'Keep' }).click();
  writeFileSync(join(tmp, 'model.json'), model);
  await andRedraw(fresh, () => fresh.getByTestId('import-model').setInputFiles(join(tmp, 'model.json')));
  await fresh.waitForFunction(() => /Model model\.json loaded/.test(document.getElementById('status')?.textContent ?? ''));
  assert.deepEqual(await allR(fresh), r);
  const again = await download(fresh, () => fresh.locator('#export-csv').click());
  assert.equal(again, predicted);
  // A corrupted model file is refused with its name, and the loaded model stays.
  writeFileSync(join(tmp, 'bad-model.json'), model.slice(0, model.length / 2));
  await fresh.getByTestId('import-model').setInputFiles(join(tmp, 'bad-model.json'));
  await fresh.getByTestId('error-message').waitFor({ state: 'visible' });
  assert.match(await fresh.getByTestId('error-message').textContent(), /bad-model\.json/);
  assert.deepEqual(await allR(fresh), r);
  await fresh.close();
});

test('a ridge readout shows only its own parameter, and its model file holds only that', async () => {
  const { page } = await open(browser, server.url);
  const enabled = async () => {
    const out = {};
    for (const k of ['ridge', 'forgetting', 'delta']) out[k] = await page.locator(`#param-${k}`).isEnabled();
    return out;
  };
  assert.deepEqual(await enabled(), { ridge: false, forgetting: true, delta: true });
  await page.locator('#param-kind').selectOption('ridge');
  assert.deepEqual(await enabled(), { ridge: true, forgetting: false, delta: false });
  // The β field shows the core's default until the user types another.
  assert.equal(Number(await page.locator('#param-ridge').inputValue()), 1e-6);
  await page.locator('#param-ridge').fill('0.001');
  await train(page);
  for (const l of LEGS) assert.ok((await legR(page, l)) > 0.9, `${l} with ridge`);
  await page.locator('summary', { hasText: 'Keep' }).click();
  const model = JSON.parse(await download(page, () => page.getByTestId('export-model').click()));
  // Direct inputs are as training chose them, and the checkbox shows it.
  const direct = await page.getByTestId('direct-inputs').isChecked();
  assert.deepEqual(model.config.readout, { kind: 'ridge', ridge: 0.001, bias: true, direct_inputs: direct });
  // Fields set back to RLS, then the ridge model imported: the fields show the model.
  await page.locator('#param-kind').selectOption('rls');
  writeFileSync(join(tmp, 'ridge-model.json'), JSON.stringify(model));
  await andRedraw(page, () => page.getByTestId('import-model').setInputFiles(join(tmp, 'ridge-model.json')));
  assert.equal(await page.locator('#param-kind').inputValue(), 'ridge');
  assert.equal(await page.locator('#param-ridge').inputValue(), '0.001');
  assert.equal(await page.locator('#param-forgetting').isEnabled(), false);
  await page.close();
});

test('Train and a fault toggle work from the keyboard alone', async () => {
  const { page } = await open(browser, server.url);
  // Subscribed first: Playwright turns on file-chooser interception asynchronously, so a
  // listener added beside the key press can miss a chooser that opens fast (seen in CI).
  const chooser = new Promise((resolve) => page.once('filechooser', resolve));
  const focusBy = async (testid) => {
    for (let i = 0; i < 80; i++) {
      await page.keyboard.press('Tab');
      if (await page.evaluate((t) => document.activeElement?.getAttribute('data-testid') === t, testid)) return;
    }
    assert.fail(`could not reach ${testid} with Tab`);
  };
  await focusBy('train-button');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /Trained/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
  const before = await legR(page, 'FR');
  assert.ok(before > 0.9);
  await focusBy('fault-FR');
  await andRedraw(page, () => page.keyboard.press('Space'));
  assert.equal(await page.getByTestId('fault-FR').getAttribute('aria-pressed'), 'true');
  assert.notEqual(await legR(page, 'FR'), before);
  // Import model is reachable by Tab too (its input is hidden but focusable), once Keep is open.
  await page.locator('details:has(summary:has-text("Keep"))').evaluate((d) => (d.open = true));
  await focusBy('import-model');
  await page.keyboard.press('Enter');
  const opened = await Promise.race([chooser, new Promise((resolve) => setTimeout(() => resolve(null), 30000))]);
  assert.ok(opened, 'Enter on Import model opened no file chooser');
  await page.close();
});

test('Cancel stops a long training and keeps the previous model', async () => {
  const { page } = await open(browser, server.url);
  await train(page);
  const before = await allR(page);
  await page.locator('#param-units').fill('900');
  await page.getByTestId('train-button').click();
  await page.locator('#cancel-button').waitFor({ state: 'visible' });
  await page.locator('#cancel-button').click();
  await page.waitForFunction(() => /cancelled/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 30000 });
  assert.deepEqual(await allR(page), before);
  await page.close();
});

test('the single-file build runs from file://', async () => {
  const url = pathToFileURL(join(root, 'dist-single/index.html')).href;
  const { page, errors } = await open(browser, url);
  // The single file carries the strict build only.
  assert.equal(await page.evaluate(() => document.body.dataset.wasm), 'strict');
  await page.getByTestId('choose-leak').uncheck();
  await page.getByTestId('param-spectral_radius').fill('1.2');
  await train(page);
  const r = await allR(page);
  for (const l of LEGS) assert.ok(r[l] > 0.9, `${l}: R = ${r[l]}`);
  await page.screenshot({ path: join(shots, 'single-file.png') });
  // The three.js view is inlined too: the robot walks in 3D from file://.
  await page.getByTestId('live-button').click();
  await page.waitForFunction(() => Number(document.body.dataset.liveT ?? 0) >= 1, null, { timeout: 60000 });
  assert.equal(await page.getByTestId('live-stage').getAttribute('data-view'), '3d');
  await page.getByTestId('live-button').click();
  // The link works here as in the served page: a fresh page from it trains the same model.
  const link = page.url();
  assert.match(link, /^file:.*#.*p\.spectral_radius=1\.2/);
  const { page: fresh } = await open(browser, link);
  assert.equal(await fresh.getByTestId('param-spectral_radius').inputValue(), '1.2');
  await train(fresh);
  assert.deepEqual(await allR(fresh), r);
  assert.deepEqual(errors, []);
  await page.close();
  await fresh.close();
});
