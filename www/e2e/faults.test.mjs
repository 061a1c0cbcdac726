// Broken sensors: the fault toggles, their kinds, fault training, the keyboard.
// End-to-end tests of the built page (www/dist served on 127.0.0.1) in Debian's Chromium;
// screenshots go to www/e2e-screenshots/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pageEnv, open, train, legR, shots, andRedraw } from './harness.mjs';
import { tmp, allR, download } from './helpers.mjs';

const env = pageEnv();

test('toggling FR takes its sensors away and changes its R; toggling back restores it', async () => {
  const { page } = await open(env.browser, env.url);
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
  const { page } = await open(env.browser, env.url);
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
  const { page } = await open(env.browser, env.url);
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
  const fresh = (await open(env.browser, env.url)).page;
  assert.equal(await fresh.locator('#train-faults').isChecked(), false);
  writeFileSync(join(tmp, 'frozen-model.json'), model);
  await fresh.locator('summary', { hasText: 'Keep' }).click();
  await andRedraw(fresh, () => fresh.getByTestId('import-model').setInputFiles(join(tmp, 'frozen-model.json')));
  await fresh.waitForFunction(() => /Model frozen-model\.json loaded/.test(document.getElementById('status')?.textContent ?? ''));
  assert.equal(await fresh.locator('#train-faults').isChecked(), true);
  assert.equal(await fresh.getByTestId('train-fault-kind').inputValue(), 'frozen');
  await fresh.close();
});

test('Train and a fault toggle work from the keyboard alone', async () => {
  const { page } = await open(env.browser, env.url);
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
  // The timer is cleared once the chooser opens: left running, it kept the file's process
  // alive for 30 s after its last test.
  let timer;
  const opened = await Promise.race([chooser, new Promise((resolve) => (timer = setTimeout(() => resolve(null), 30000)))]);
  clearTimeout(timer);
  assert.ok(opened, 'Enter on Import model opened no file chooser');
  await page.close();
});
