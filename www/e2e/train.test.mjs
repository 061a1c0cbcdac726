// The Train panel: training, the validated choice, presets, fields and Cancel.
// End-to-end tests of the built page (www/dist served on 127.0.0.1) in Debian's Chromium;
// screenshots go to www/e2e-screenshots/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pageEnv, open, train, legR, shots, andRedraw } from './harness.mjs';
import { LEGS, tmp, allR, errorText, idle, modelReservoir, download } from './helpers.mjs';

const env = pageEnv();

test('trains on the default data and every leg reaches R > 0.9', async () => {
  const t0 = Date.now();
  const { page, errors } = await open(env.browser, env.url);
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
    assert.match(await page.getByTestId(`grf-plot-${l}`).locator('.u-legend').textContent(), /actual.*ESN.*FIR baseline.*gated statics/);
  }
  // The gated statics are off until their legend entry is clicked, then drawn.
  const statics = page.getByTestId('grf-plot-FL').locator('.u-legend .u-series').filter({ hasText: 'gated statics' });
  assert.match(await statics.getAttribute('class'), /u-off/);
  await statics.click();
  assert.doesNotMatch(await statics.getAttribute('class'), /u-off/);
  assert.ok(await page.getByTestId('terrain-plot').locator('canvas').count() > 0);
  // Each leg's NMSE per file has the FIR's for the same leg beside it.
  for (const l of LEGS) assert.match(await page.locator('#leg-metrics tr').filter({ has: page.getByTestId(`metric-r-${l}`) }).textContent(), /0\.\d{4}\nFIR 0\.\d{4}/);
  // Each leg's R, pooled and per file, has the FIR's beside it too.
  for (const l of LEGS) {
    const fir = Number(await page.getByTestId(`metric-fir-r-${l}`).textContent());
    assert.ok(fir > 0 && fir <= 1, `${l}: FIR R = ${fir}`);
    // The physics baseline from the log's joint angles (gated statics): the CLI's R 0.94 on
    // this data, below the ESN's.
    const physics = Number(await page.getByTestId(`metric-physics-r-${l}`).textContent());
    assert.ok(physics > 0.85 && physics < r[l], `${l}: statics R = ${physics}, ESN ${r[l]}`);
    const cells = await page.locator('#leg-metrics tr').filter({ has: page.getByTestId(`metric-r-${l}`) }).locator('td').allTextContents();
    assert.ok(cells.filter((c) => /^-?[01]\.\d{3}\nFIR -?[01]\.\d{3}$/.test(c)).length >= 3, cells.join(' | '));
  }
  // Each leg's errors in newtons, pooled over the test data: RMSE ≤ peak, p95 ≤ peak, and of
  // the size of a few per cent of the robot's ~10 N a leg.
  for (const l of LEGS) {
    const [rmse, p95, peak] = await Promise.all(['rmse', 'p95', 'peak'].map(async (k) => Number(await page.getByTestId(`metric-${k}-${l}`).textContent())));
    assert.ok(rmse > 0.05 && rmse < 5 && rmse <= peak && p95 <= peak, `${l}: RMSE ${rmse} N, p95 ${p95} N, peak ${peak} N`);
    // Stance and swing from the estimate: the CLI's 0.97–0.98 F1 and 19–49 ms on this data.
    const f1 = Number(await page.getByTestId(`metric-contact-f1-${l}`).textContent());
    assert.ok(f1 > 0.9 && f1 <= 1, `${l}: contact F1 ${f1}`);
    const ms = (await page.getByTestId(`metric-contact-ms-${l}`).textContent()).match(/^(\d+) · (\d+) ms$/);
    assert.ok(ms && Number(ms[1]) < 100 && Number(ms[2]) < 100, `${l}: ${ms}`);
  }
  // The "All legs" line too, pooled over every scored row, and the ESN beats the FIR there.
  const overall = await page.locator('#overall').textContent();
  const pooled = overall.match(/NMSE (0\.\d{4}) \(normalised units\) · without a reservoir, NMSE: FIR (0\.\d{4}) \(\d+ samples\), linear 0\.\d{4}, static knee 0\.\d{4}, statics J⁻ᵀτ 0\.\d{4}, gated statics 0\.\d{4}$/);
  assert.ok(pooled, overall);
  assert.ok(Number(pooled[1]) < Number(pooled[2]), overall);
  // Every file's scores have the baselines beside them, the FIR with its window.
  const rows = page.locator('#file-metrics tr');
  assert.equal(await rows.count(), 4);
  for (let i = 1; i < 4; i++) {
    assert.match(await rows.nth(i).textContent(), /FIR 0\.\d{4} \(\d+ samples\)\nlinear 0\.\d{4}\nstatic knee 0\.\d{4}\nstatics J⁻ᵀτ 0\.\d{4}\ngated statics 0\.\d{4}/);
    // echoleg's default method beats the linear filter of equal memory on every file.
    // File, samples, lost to warm-up, out of range, MSE, NMSE, R, baselines, terrain.
    const cells = rows.nth(i).locator('td, th');
    assert.equal(await cells.nth(2).textContent(), '100 (washout)');
    assert.match(await cells.nth(3).textContent(), /^0\.\d %$/);
    const esn = Number(await cells.nth(5).textContent());
    const fir = Number((await cells.nth(7).textContent()).match(/FIR (0\.\d+)/)[1]);
    assert.ok(esn < fir, `row ${i}: ESN NMSE ${esn} vs FIR ${fir}`);
    assert.match(await cells.nth(8).textContent(), /^\d+\.\d %\nFIR \d+\.\d %\nlinear \d+\.\d %$/);
  }
  await page.screenshot({ path: join(shots, 'trained.png') });
  await page.screenshot({ path: join(shots, 'trained-full.png'), fullPage: true });
  assert.deepEqual(errors, []);
  console.log(`# page ready in ${readyMs} ms; R ${JSON.stringify(r)}`);
  await page.close();
});

test('Train before the default data are loaded is queued, not dropped', async () => {
  const page = await env.browser.newPage({ viewport: { width: 1366, height: 768 } });
  await page.goto(env.url);
  await page.getByTestId('train-button').click(); // at once, before data-ready
  await page.waitForFunction(() => /Trained/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 60000 });
  assert.ok((await legR(page, 'FR')) > 0.9);
  await page.close();
});

test('slider retrains while busy are coalesced: the last value wins, and sliders show the model', async () => {
  const { page } = await open(env.browser, env.url);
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
  const { page } = await open(env.browser, env.url);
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
  const { page } = await open(env.browser, env.url);
  assert.equal(await page.getByTestId('choose-leak').isChecked(), true);
  assert.equal(await page.locator('#param-leak_rate').isDisabled(), true);
  assert.equal(await page.locator('#leak-slider').isDisabled(), true);
  await train(page);
  const said = await page.getByTestId('choice-summary').textContent();
  const m = said.match(/Chosen on \d+ validation rows \(the last 20 % of each training log\): leak ([\d.]+)( \+ direct inputs)? \(NMSE (0\.\d+)\)\. Tried: (.*)\. Without a reservoir \(FIR baseline\): (0\.\d{4})\.$/);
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
  const { page } = await open(env.browser, env.url);
  await train(page);
  const pooled = await page.locator('#overall').textContent();
  await andRedraw(page, () => page.locator('#file-list select[aria-label="Role of downhill.csv"]').selectOption('validation'));
  await train(page);
  // downhill.csv's 5 000 rows after the 100-sample washout chose the model.
  assert.match(await page.getByTestId('choice-summary').textContent(), /^Chosen on 4900 validation rows \(the validation logs\): /);
  const row = page.locator('#file-metrics tr').filter({ hasText: 'downhill.csv' });
  assert.match(await row.textContent(), /downhill\.csv \(validation: chose the model, not in the pooled scores\)/);
  assert.notEqual(await page.locator('#overall').textContent(), pooled, 'the pooled scores are of the test data only');
  assert.match(await page.locator('#file-list select[aria-label="Role of downhill.csv"]').getAttribute('title'), /validation: chooses the leak rate/);
  await page.close();
});

test('Reset to Table 1 and the presets train what their fields show, and every field explains itself', async () => {
  const { page } = await open(env.browser, env.url);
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

test('an input low-pass trains, is kept in the model file and the link, and a cutoff it cannot have is refused', async () => {
  const { page, errors } = await open(env.browser, env.url);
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
  const again = (await open(env.browser, shared)).page;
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

test('a ridge readout shows only its own parameter, and its model file holds only that', async () => {
  const { page } = await open(env.browser, env.url);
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

test('Cancel stops a long training and keeps the previous model', async () => {
  const { page } = await open(env.browser, env.url);
  await train(page);
  const before = await allR(page);
  await page.locator('#param-units').fill('900');
  await page.getByTestId('train-button').click();
  await page.locator('#cancel-button').waitFor({ state: 'visible' });
  await page.locator('#cancel-button').click();
  await page.waitForFunction(() => /Request cancelled/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 30000 });
  assert.deepEqual(await allR(page), before);
  // The fields and the link show the model kept, not the cancelled request's 900 units.
  assert.equal(await page.locator('#param-units').inputValue(), '100');
  assert.doesNotMatch(page.url(), /p\.units=/);
  await page.close();
});
