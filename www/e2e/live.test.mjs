// The live robot in the page: 3D and the side view.
// End-to-end tests of the built page (www/dist served on 127.0.0.1) in Debian's Chromium;
// screenshots go to www/e2e-screenshots/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { pageEnv, launch, open, train, shots, andRedraw } from './harness.mjs';
import { liveColours } from './helpers.mjs';

const env = pageEnv();

test('the live robot walks and the ESN follows its GRFs, also with a leg\'s sensors off', async () => {
  const { page, errors } = await open(env.browser, env.url);
  // The stage says what to do next: train first, then walk.
  assert.match(await page.getByTestId('live-stage').getAttribute('data-hint'), /^Train a model, then press Walk/);
  await train(page);
  assert.match(await page.getByTestId('live-stage').getAttribute('data-hint'), /^Press Walk/);
  await page.locator('#live-terrain').selectOption('5');
  await page.getByTestId('live-button').click();
  const liveT = () => page.evaluate(() => Number(document.body.dataset.liveT ?? 0));
  // Flagged while the reservoir is inside its washout …
  await page.waitForFunction(() => Number(document.body.dataset.liveT ?? 0) > 0, null, { timeout: 60000 });
  if ((await page.evaluate(() => Number(document.body.dataset.liveT))) < 4.5) {
    assert.equal(await page.getByTestId('live-flags').getAttribute('data-warmup'), 'true');
    assert.match(await page.getByTestId('live-flags').textContent(), /Warming up/);
  }
  // … 100 samples: the washout is over, and the flag with it.
  await page.waitForFunction(() => Number(document.body.dataset.liveT ?? 0) >= 5.5, null, { timeout: 60000 });
  assert.equal(await page.getByTestId('live-flags').getAttribute('data-warmup'), 'false');
  // Each leg's contact from the model's trigger beside the simulated force's.
  for (const leg of ['FL', 'FR', 'HL', 'HR'])
    assert.match(await page.getByTestId(`live-contact-${leg}`).textContent(), /^(stance|swing) \/ (stance|swing)$/);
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
  assert.match(head, /simulated \(N\)ESN \(N\)FIR \(N\)linear \(N\)static knee \(N\)/);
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

test('without WebGL the live robot walks in the side view, and the 3D option says why', async () => {
  const flat = await launch(['--disable-3d-apis']);
  try {
    const { page, errors } = await open(flat, env.url);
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
