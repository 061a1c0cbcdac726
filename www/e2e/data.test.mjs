// The Data panel: logs and bags in, hostile files refused, datasets side by side.
// End-to-end tests of the built page (www/dist served on 127.0.0.1) in Debian's Chromium;
// screenshots go to www/e2e-screenshots/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, openSync, writeSync, closeSync, truncateSync } from 'node:fs';
import { join } from 'node:path';
import { pageEnv, open, train, shots, andRedraw, root } from './harness.mjs';
import { LEGS, tmp, allR, flatLines, foreignCsv, robotBag, writeRows, errorText, idle, download } from './helpers.mjs';

const env = pageEnv();

test('a CSV with foreign column names is mapped from its header and trains', async () => {
  const { page } = await open(env.browser, env.url);
  // On the default data the lessons' quoted figures are the page's own: no note.
  assert.equal(await page.locator('#faults-lesson-note').getAttribute('hidden'), '');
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
  // The lessons' texts quote the default data's figures, and now say so.
  for (const id of ['faults-lesson-note', 'sweep-lesson-note']) {
    assert.equal(await page.locator(`#${id}`).getAttribute('hidden'), null, id);
    assert.match(await page.locator(`#${id}`).textContent(), /These figures are the default data's/);
  }
  // The page speaks the log's names: its legs and joints in the toggles, tables and faults.
  assert.equal(await page.getByTestId('fault-HR').textContent(), 'rear right sensors');
  assert.equal((await page.locator('#fault-HR-hip2-name').textContent()).trim(), 'thigh');
  assert.equal((await page.locator('#fault-HR-hip1-name').textContent()).trim(), 'abad');
  const legRow = await page.locator('#leg-metrics tr').filter({ has: page.getByTestId('metric-r-HL') }).locator('th').textContent();
  assert.equal(legRow, 'rear left');
  await page.getByTestId('fault-HR').click();
  await page.waitForFunction(() => /Broken: rear right thigh \+ calf read zero\./.test(document.getElementById('fault-summary')?.textContent ?? ''));
  await page.getByTestId('fault-HR').click();
  await page.waitForFunction(() => /No sensor is broken/.test(document.getElementById('fault-summary')?.textContent ?? ''));
  // The simulated robot has none of these columns: Walk is off and says why.
  assert.equal(await page.getByTestId('live-button').isDisabled(), true);
  assert.match(await page.locator('#live-status').textContent(), /Walk is off: this model reads 'front_left_thigh_effort'/);
  await page.screenshot({ path: join(shots, 'foreign.png'), fullPage: true });
  await page.close();
});

test('a ROS 2 bag of foreign topics and rates imports, maps from its header and trains; a cut one is refused', async () => {
  const { page, errors } = await open(env.browser, env.url);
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
  const { page, errors } = await open(env.browser, env.url);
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

test('a log at 100 Hz is resampled to the 20 Hz the model runs at, and the page says so', async () => {
  const { page, errors } = await open(env.browser, env.url);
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
  const { page } = await open(env.browser, env.url);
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
  const { page } = await open(env.browser, env.url);
  await train(page);
  const lines = flatLines();
  const file = join(tmp, 'two_walks.csv');
  // The time restarts at the second walk.
  writeFileSync(file, [lines[0], ...lines.slice(3001, 4201), ...lines.slice(1, 1201)].join('\n') + '\n');
  await page.getByTestId('file-input').setInputFiles(file);
  // The reader's note reads as a sentence after "The reader".
  await page.waitForFunction(() => /The reader took run 1 of 2 in two_walks\.csv/.test(document.getElementById('status')?.textContent ?? ''));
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

test('ten 5 s force-plate trials train and score, each primed by its opening cycle, and the table says what warm-up cost', async () => {
  const { page, errors } = await open(env.browser, env.url);
  // A walkway's trials: ten runs of 100 samples at 20 Hz, one file with a run column.
  const lines = flatLines();
  const file = join(tmp, 'trials.csv');
  writeFileSync(file, [`run,${lines[0]}`, ...lines.slice(1, 1001).map((l, i) => `${Math.floor(i / 100)},${l}`)].join('\n') + '\n');
  await andRedraw(page, () => page.getByTestId('file-input').setInputFiles(file));
  await page.waitForFunction(() => /run 1 of 10 in trials\.csv/.test(document.getElementById('status')?.textContent ?? ''));
  await train(page);
  assert.match(await page.locator('#status').textContent(), /Trained/);
  const rows = page.locator('#file-metrics tr');
  assert.equal(await rows.count(), 11, 'a header and each trial');
  for (let i = 0; i < 10; i++) {
    // Each trial's held-out tail is scored whole; its warm-up replayed its opening gait
    // cycle: one 1 s stride, or two where the torques repeat better over two.
    assert.equal(await rows.nth(i + 1).locator('td').first().textContent(), '20');
    assert.match(await page.getByTestId(`file-warm-up-${i}`).textContent(), /^0 \(primed: its (19|20|21|39|40|41|42)-sample opening cycle replayed\)$/);
  }
  const r = await allR(page);
  for (const l of LEGS) assert.ok(r[l] > 0.8, `${l}: R = ${r[l]}`);
  // Table 1's washout, asked for, eats every trial: refused with advice that names the
  // replay, and the model trained before stays.
  const before = await page.locator('#leg-metrics').textContent();
  await page.locator('#param-warm_up').selectOption('washout');
  await page.getByTestId('train-button').click();
  assert.match(await errorText(page, /washout/), /Warm-up field/);
  await idle(page);
  assert.equal(await page.locator('#leg-metrics').textContent(), before);
  await page.getByRole('button', { name: 'Dismiss this message' }).click();
  await page.locator('#param-warm_up').selectOption('replay');
  await page.getByTestId('train-button').click();
  await page.waitForFunction(() => /Trained/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
  assert.match(await page.getByTestId('file-warm-up-0').textContent(), /^0 \(primed/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a test log past the training range is flagged "distribution shift" beside the scores, and the shipped slopes are not', async () => {
  const { page, errors } = await open(env.browser, env.url);
  // A heavier robot's walk: every knee torque 1.5 times the flat walk's.
  const [head, ...rows] = flatLines();
  const knees = head.split(',').flatMap((c, i) => (c.endsWith('_knee_tau') ? [i] : []));
  const heavy = rows.slice(4000, 6000).map((l) => l.split(',').map((v, i) => (knees.includes(i) ? String(1.5 * Number(v)) : v)).join(','));
  const file = join(tmp, 'heavy.csv');
  writeFileSync(file, [head, ...heavy].join('\n') + '\n');
  await andRedraw(page, () => page.getByTestId('file-input').setInputFiles(file));
  await train(page);
  const warnings = await page.locator('#score-warnings').textContent();
  assert.match(warnings, /⚠ distribution shift: heavy\.csv: NMSE \d\.\d{4} against \d\.\d{4} on validation \(\d+\.\d×(, over 3×)?\); \d+\.\d % of its samples have an input beyond the training range/);
  assert.doesNotMatch(warnings, /uphill|downhill/);
  const names = await page.locator('#file-metrics th[scope=row]').allTextContents();
  const i = names.indexOf('heavy.csv');
  assert.ok(Number((await page.getByTestId(`file-out-of-range-${i}`).textContent()).replace(' %', '')) > 1);
  // Its plots mark where: the warm-up, and each stretch beyond the training range.
  await page.locator('#view-file').selectOption('heavy.csv');
  await page.waitForFunction(() => document.body.dataset.viewFile === 'heavy.csv');
  assert.equal(await page.evaluate(() => document.body.dataset.viewWarmUp), '100');
  assert.ok(Number(await page.evaluate(() => document.body.dataset.viewOutOfRange)) > 0);
  await page.locator('#grf-plots').scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(shots, 'out-of-range.png') });
  await page.locator('#view-file').selectOption('uphill.csv');
  await page.waitForFunction(() => document.body.dataset.viewFile === 'uphill.csv');
  assert.equal(await page.evaluate(() => document.body.dataset.viewOutOfRange), '0');
  assert.deepEqual(errors, []);
  await page.close();
});

test('two robots side by side: a log of other columns starts its own dataset, and neither disables the other', async () => {
  const { page, errors } = await open(env.browser, env.url);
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
  const { page } = await open(env.browser, env.url);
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
  const { page, errors } = await open(env.browser, env.url);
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
  const { page, errors } = await open(env.browser, env.url);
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
  const { page } = await open(env.browser, env.url);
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

test('hostile files are refused fast and small, and the page stays trainable with its data and model', async () => {
  const { page } = await open(env.browser, env.url);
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

test('Remove takes the file\'s plots and scores away', async () => {
  const { page } = await open(env.browser, env.url);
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
