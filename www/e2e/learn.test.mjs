// The lessons and the sweep.
// End-to-end tests of the built page (www/dist served on 127.0.0.1) in Debian's Chromium;
// screenshots go to www/e2e-screenshots/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { pageEnv, open, train, shots } from './harness.mjs';
import { axeSource, lessonFigure } from './helpers.mjs';

const env = pageEnv();

test('the sweep fills its heat map on every core, and Cancel stops it', async () => {
  const { page, errors } = await open(env.browser, `${env.url}#lesson=sweep`);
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

test('the lessons open from a link and their figures show what their text says', async () => {
  for (const viewport of [{ width: 1440, height: 900 }, { width: 390, height: 844 }]) {
    const page = await env.browser.newPage({ viewport });
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    // A shared link opens the lesson; before any training it offers to train the lab's model.
    await page.goto(`${env.url}#lesson=esp`);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
    assert.ok(await page.locator('#lesson-esp-panel').isVisible());
    assert.ok(await page.locator('#lab').isHidden());
    assert.ok(await page.locator('#lesson-esp-panel .needs-model').isVisible());
    // The lesson opens at the network its text speaks of, Table 1's, whatever leak rate the
    // lab's validated model chose: the copies meet.
    const met = await lessonFigure(page, 'lesson-esp', 'data-last', () => page.locator('#lesson-esp-panel [data-lesson-train]').click());
    assert.deepEqual([await page.getByTestId('esp-sr').inputValue(), await page.getByTestId('esp-leak').inputValue()], ['0.95', '0.3']);
    assert.ok(met < 1e-4, `Table 1: still ${met} apart`);
    assert.equal(await page.locator('#esp-verdict').getAttribute('data-met'), 'true');
    // ρ = 2: they stay apart; leak 1 at ρ = 1.5: apart again.
    const apart = await lessonFigure(page, 'lesson-esp', 'data-last', () => page.getByTestId('esp-sr').fill('2'));
    assert.ok(apart > 1, `ρ 2: ${apart} apart`);
    assert.equal(await page.locator('#esp-verdict').getAttribute('data-met'), 'false');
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
