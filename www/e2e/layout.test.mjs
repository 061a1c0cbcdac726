// The page as a whole: a phone, accessibility, the link, the single file.
// End-to-end tests of the built page (www/dist served on 127.0.0.1) in Debian's Chromium;
// screenshots go to www/e2e-screenshots/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { pageEnv, open, train, shots, andRedraw, root } from './harness.mjs';
import { LEGS, allR, axeViolations } from './helpers.mjs';

const env = pageEnv();

test('on a phone (390 × 844) the page does not scroll sideways', async () => {
  const page = await env.browser.newPage({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2 });
  await page.goto(env.url);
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

test('axe finds no serious or critical violation in any panel, on a desktop and a phone', async () => {
  for (const viewport of [{ width: 1440, height: 900 }, { width: 390, height: 844 }]) {
    const page = await env.browser.newPage({ viewport });
    await page.goto(env.url);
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

test('the link is the state: a shared URL restores the fields, inputs, faults and lesson, and trains the same model', async () => {
  const { page } = await open(env.browser, env.url);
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
  const { page: fresh } = await open(env.browser, href);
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
  const { page: third } = await open(env.browser, `${env.url}#lesson=esp`);
  await third.locator('#lesson-esp-panel [data-lesson-train]').click();
  await third.waitForSelector('[data-testid=lesson-esp][data-state=ready]', { timeout: 60000 });
  await third.getByTestId('esp-sr').fill('2');
  await third.waitForFunction(() => document.querySelector('[data-testid=lesson-esp]')?.dataset.spectralRadius === '2');
  const link = third.url();
  assert.match(link, /l\.esp_sr=2/);
  const { page: fourth } = await open(env.browser, link);
  await fourth.locator('#lesson-esp-panel [data-lesson-train]').click();
  await fourth.waitForFunction(() => document.querySelector('[data-testid=lesson-esp]')?.dataset.spectralRadius === '2', null, { timeout: 60000 });
  assert.equal(await fourth.getByTestId('esp-sr').inputValue(), '2');
  await third.close();
  await fourth.close();
});

test('the single-file build runs from file://', async () => {
  const url = pathToFileURL(join(root, 'dist-single/index.html')).href;
  const { page, errors } = await open(env.browser, url);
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
  const { page: fresh } = await open(env.browser, link);
  assert.equal(await fresh.getByTestId('param-spectral_radius').inputValue(), '1.2');
  await train(fresh);
  assert.deepEqual(await allR(fresh), r);
  assert.deepEqual(errors, []);
  await page.close();
  await fresh.close();
});

