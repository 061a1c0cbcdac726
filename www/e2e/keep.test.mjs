// The Keep panel: model files out and in, Export C, safe names.
// End-to-end tests of the built page (www/dist served on 127.0.0.1) in Debian's Chromium;
// screenshots go to www/e2e-screenshots/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, mkdtempSync } from 'node:fs';
import { basename, join } from 'node:path';
import { execFileSync } from 'node:child_process';
import { unzipSync } from 'fflate';
import { gunzipSync } from 'node:zlib';
import { pageEnv, open, train, andRedraw, root } from './harness.mjs';
import { tmp, allR, csvField, download } from './helpers.mjs';

const env = pageEnv();

test('column names that are C code stay names in the C a shared model exports, and downloads get safe names', async () => {
  const { page, errors } = await open(env.browser, env.url);
  // The default log with an attacker's column names: the trigraph ??/ ends a literal an
  // escaper that leaves '?' alone writes, and the rest would compile as a constructor.
  const attack = 'FL_knee_tau??/"}; __attribute__((constructor)) static void pwn(void) { puts("pwned"); } //';
  const renames = { FL_knee_tau: attack, FR_knee_tau: 'FR_knee_tau */ #define echoleg_step x', FL_grf: '=FL_grf+HYPERLINK("x")' };
  const lines = gunzipSync(readFileSync(join(root, 'data/flat.csv.gz'))).toString().trim().split('\n').slice(0, 1501);
  const header = lines[0].split(',').map((n) => (n in renames ? csvField(renames[n]) : n)).join(',');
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
  // The object defines echoleg's seven names (the step, the loop step, their resets, the
  // names) and nothing else.
  const defined = execFileSync('nm', ['-P', '--defined-only', '-g', join(dir, 'echoleg_model.o')]).toString().trim().split('\n').map((l) => l.split(' ')[0]).sort();
  assert.deepEqual(defined, ['echoleg_input_names', 'echoleg_loop_reset', 'echoleg_loop_step', 'echoleg_model_name', 'echoleg_output_names', 'echoleg_reset', 'echoleg_step']);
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

test('Export C downloads C99 that the system compiler builds and that predicts what the page does', async () => {
  const { page } = await open(env.browser, env.url);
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
  // The outputs: the GRFs, the terrain raw and filtered, each leg's contact, the flags.
  assert.deepEqual(cHead, ['t', 'FL_grf', 'FR_grf', 'HL_grf', 'HR_grf', 'terrain', 'terrain_filtered', 'FL_grf_contact', 'FR_grf_contact', 'HL_grf_contact', 'HR_grf_contact', 'flags']);
  // The first 100 samples are the warm-up, the rest not (flags bit 1).
  const flags = cRows.map((r) => Number(r[cHead.indexOf('flags')]));
  assert.ok(flags.slice(0, 100).every((f) => (f & 1) === 1) && flags.slice(100).every((f) => (f & 1) === 0));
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
  const { page } = await open(env.browser, env.url);
  await page.locator('#param-units').fill('80');
  await train(page);
  await page.locator('summary', { hasText: 'Keep' }).click();
  const predicted = await download(page, () => page.locator('#export-csv').click());
  const model = await download(page, () => page.getByTestId('export-model').click());
  const r = await allR(page);
  await page.close();
  assert.match(model, /echoleg-model/);

  const fresh = (await open(env.browser, env.url)).page;
  await fresh.locator('summary', { hasText: 'Keep' }).click();
  writeFileSync(join(tmp, 'model.json'), model);
  await andRedraw(fresh, () => fresh.getByTestId('import-model').setInputFiles(join(tmp, 'model.json')));
  await fresh.waitForFunction(() => /Model model\.json loaded/.test(document.getElementById('status')?.textContent ?? ''));
  assert.deepEqual(await allR(fresh), r);
  // The fields and the link follow the imported model.
  assert.equal(await fresh.locator('#param-units').inputValue(), '80');
  assert.match(fresh.url(), /p\.units=80/);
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
