// `make bench-wasm`: the benchmark of `echoleg bench` compiled to Wasm and run in headless
// Chromium, beside baselines run by this same script: a plain-JavaScript harvest in the
// same page, the strict build, the native binary and, where it is installed, ReservoirPy
// (scripts/bench-reservoirpy.py). The last line is the JSON of the Wasm run.
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { extname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { launch } from '../e2e/harness.mjs';

const repo = fileURLToPath(new URL('../..', import.meta.url));
const units = Number(process.env.UNITS ?? 100);
const steps = Number(process.env.STEPS ?? 25000);
// Extra query of the bench page, e.g. BENCH_QUERY='runs=15&stat=min&js=0' (scripts/bench-ab.sh).
const query = process.env.BENCH_QUERY ? `&${process.env.BENCH_QUERY}` : '';
const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css' };
const server = createServer(async (req, res) => {
  const path = normalize(join(repo, decodeURIComponent(new URL(req.url, 'http://x').pathname)));
  if (!path.startsWith(repo)) return res.writeHead(403).end();
  try {
    const body = await readFile(path);
    res.writeHead(200, { 'content-type': types[extname(path)] ?? 'application/octet-stream' }).end(body);
  } catch {
    res.writeHead(404).end();
  }
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const port = server.address().port;
const browser = await launch();
/** One page load of the bench with `extra` query. */
async function load(extra) {
  const page = await browser.newPage();
  await page.goto(`http://127.0.0.1:${port}/www/bench/bench.html?units=${units}&steps=${steps}${query}${extra}`);
  await page.waitForFunction(() => window.benchResult, null, { timeout: 600000 });
  const res = await page.evaluate(() => window.benchResult);
  await page.close();
  return res;
}
execFileSync('cargo', ['build', '--release', '--quiet', '--bin', 'echoleg'], { cwd: repo, stdio: 'inherit' });
// The table form: its last line is the JSON, and it also gives the two-thread ridge fit.
const nativeRun = () => {
  const out = execFileSync(join(repo, 'target/release/echoleg'), ['bench', '--units', String(units), '--steps', String(steps)], { encoding: 'utf8' }).trim().split('\n');
  const two = out.map((l) => l.match(/^ridge\s+([\d.]+) ms\s+on two threads/)).find(Boolean);
  return { ...JSON.parse(out.pop()), ridge_two_ms: two ? Number(two[1]) : NaN };
};
// The peer, ReservoirPy, timed by this script on this machine when it is installed
// (`pip install reservoirpy==0.4.2`); otherwise FACTS.md's figures from another machine.
let peerFrom = 'ReservoirPy 0.4.2 per FACTS.md, another machine (not installed here)';
const peerRun = () => {
  try {
    const out = execFileSync('python3', [join(repo, 'scripts/bench-reservoirpy.py'), '--units', String(units), '--steps', String(steps)], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] });
    const p = JSON.parse(out.trim().split('\n').pop());
    peerFrom = `ReservoirPy ${p.reservoirpy}, measured now`;
    return p;
  } catch {
    return units === 100 && steps === 25000 ? { harvest_ms: 320, ridge_ms: 15, rls_ms: 1100 } : null;
  }
};
// ReservoirPy's ridge again on one core (OpenBLAS uses both by default): the like-for-like
// peer of the one-worker fit, as the default one is of the two-worker fit.
const peerOneCoreRun = () => {
  try {
    const env = { ...process.env, OPENBLAS_NUM_THREADS: '1', OMP_NUM_THREADS: '1' };
    const out = execFileSync('python3', [join(repo, 'scripts/bench-reservoirpy.py'), '--units', String(units), '--steps', String(steps), '--only', 'ridge'], { encoding: 'utf8', env, stdio: ['ignore', 'pipe', 'ignore'] });
    return JSON.parse(out.trim().split('\n').pop());
  } catch {
    return null;
  }
};
// ROUNDS > 1 interleaves every contender round by round (the host's speed drifts by up
// to 2× from minute to minute) and keeps each kernel's fastest round.
const rounds = Math.max(1, Number(process.env.ROUNDS ?? 1));
/** Each timing's minimum over two results (a NaN, an untimed kernel, counts as absent). */
const min = (x, y) => (Number.isFinite(x) ? (Number.isFinite(y) ? Math.min(x, y) : x) : y);
const best = (a, b) => (a && b ? Object.fromEntries(Object.entries(a).map(([k, v]) => [k, typeof v === 'number' ? min(v, b[k]) : v])) : a ?? b);
let wasm = null, strict = null, native = null, peer = null, peerOne = null;
for (let i = 0; i < rounds; i++) {
  // The build the page would load (relaxed SIMD where the browser has it), then the
  // strict one as its baseline (skipped when the first already was strict).
  const w = await load(i === 0 ? '' : '&js=0');
  wasm = best(wasm, w);
  if (w.module !== 'strict') strict = best(strict, await load('&module=strict&js=0'));
  native = best(native, nativeRun());
  peer = best(peer, peerRun());
  peerOne = best(peerOne, peerOneCoreRun());
}
// The page's sweep (lesson 5): the built page (www/dist) on the default data, the lab model
// trained, then the default 75-trial grid on every worker; its baseline is the same search
// natively (`echoleg tune`, rayon over the same cores).
async function sweepPage() {
  const page = await browser.newPage();
  await page.goto(`http://127.0.0.1:${port}/www/dist/index.html#lesson=sweep`);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 60000 });
  await page.locator('#lesson-sweep-panel [data-lesson-train]').click();
  await page.waitForFunction(() => /Trained/.test(document.getElementById('status')?.textContent ?? ''), null, { timeout: 120000 });
  await page.getByTestId('sweep-run').click();
  await page.waitForFunction(() => document.querySelector('[data-testid=sweep-heatmap]')?.dataset.state === 'done', null, { timeout: 300000 });
  const ms = Number(await page.getByTestId('sweep-heatmap').getAttribute('data-ms'));
  const workers = await page.evaluate(() => navigator.hardwareConcurrency);
  await page.close();
  return { ms, workers };
}
const sweep = await sweepPage();
const nativeTune = JSON.parse(
  execFileSync(join(repo, 'target/release/echoleg'), ['tune', '--train', join(repo, 'www/data/flat.csv.gz'), '--inputs', '*_hip2_tau,*_knee_tau', '--targets', '*_grf', '--json'], { encoding: 'utf8' }),
).elapsed_ms;
await browser.close();
server.close();
const r = (a, b) => (a / b).toFixed(2);
console.log(`units ${units}, steps ${steps}, wasm build: ${wasm.module}${rounds > 1 ? `, best of ${rounds} interleaved rounds` : ''}`);
const js = Number.isFinite(wasm.js_harvest_ms) ? `plain JS ${wasm.js_harvest_ms.toFixed(1)} ms (JS/wasm ${r(wasm.js_harvest_ms, wasm.harvest_ms)}×)` : 'plain JS skipped (js=0)';
console.log(`harvest: wasm ${wasm.harvest_ms.toFixed(1)} ms, ${js}, native ${native.harvest_ms.toFixed(1)} ms (wasm/native ${r(wasm.harvest_ms, native.harvest_ms)}×)`);
console.log(`ridge:   wasm ${wasm.ridge_ms.toFixed(1)} ms, native ${native.ridge_ms.toFixed(1)} ms (wasm/native ${r(wasm.ridge_ms, native.ridge_ms)}×)`);
console.log(`ridge on two workers: wasm ${wasm.ridge_two_ms.toFixed(1)} ms (one/two ${r(wasm.ridge_ms, wasm.ridge_two_ms)}×, same bits: ${wasm.ridge_two_same_bits}), native on two threads ${native.ridge_two_ms?.toFixed(1) ?? '–'} ms`);
if (!wasm.ridge_two_same_bits) throw new Error('the two-worker ridge fit differs from the one-worker fit');
console.log(`rls:     wasm ${wasm.rls_ms.toFixed(1)} ms, native ${native.rls_ms.toFixed(1)} ms (wasm/native ${r(wasm.rls_ms, native.rls_ms)}×)`);
if (strict) {
  console.log(`strict build (no relaxed SIMD), same browser: harvest ${strict.harvest_ms.toFixed(1)} ms, ridge ${strict.ridge_ms.toFixed(1)} ms (strict/relaxed ${r(strict.ridge_ms, wasm.ridge_ms)}×), rls ${strict.rls_ms.toFixed(1)} ms`);
  // The builds differ only in ridge's XᵀX (RLS and the harvest are the same code in both),
  // so ridge decides which one the page should load, over enough interleaved rounds.
  const ratio = strict.ridge_ms / wasm.ridge_ms;
  const verdict =
    rounds < 3
      ? 'too few rounds to decide on a drifting host (ROUNDS=6 for a verdict)'
      : ratio >= 1.05
        ? 'relaxed is faster here: the page loads the right build'
        : ratio <= 0.95
          ? '⚠ strict is faster here: the page loads the slower build'
          : 'a tie within 5 %';
  console.log(`build choice: the page loads ${wasm.module}; ridge strict/relaxed ${ratio.toFixed(2)}× over ${rounds} round(s): ${verdict}`);
}
if (peer) {
  console.log(`vs ${peerFrom}: harvest ${peer.harvest_ms.toFixed(1)} ms, ridge ${peer.ridge_ms.toFixed(1)} ms, rls ${peer.rls_ms.toFixed(1)} ms; peer/wasm: harvest ${r(peer.harvest_ms, wasm.harvest_ms)}×, ridge ${r(peer.ridge_ms, wasm.ridge_ms)}×, rls ${r(peer.rls_ms, wasm.rls_ms)}×`);
}
if (peer && peerOne) {
  console.log(`ridge, core for core: ReservoirPy on one core ${peerOne.ridge_ms.toFixed(1)} ms / wasm on one worker = ${r(peerOne.ridge_ms, wasm.ridge_ms)}×; ReservoirPy on two ${peer.ridge_ms.toFixed(1)} ms / wasm on two workers = ${r(peer.ridge_ms, wasm.ridge_two_ms)}×`);
}
console.log(`beta:    wasm ${wasm.beta_ms.toFixed(3)} ms per β, 50 β ${wasm.beta50_ms.toFixed(1)} ms, after one decomposition of ${wasm.beta_path_ms.toFixed(1)} ms (fresh ridge fit / one β ${r(wasm.ridge_ms, wasm.beta_ms)}×); native ${native.beta_ms.toFixed(3)} ms per β (wasm/native ${r(wasm.beta_ms, native.beta_ms)}×)`);
console.log(`sweep:   the page's 75-trial grid on the default data ${sweep.ms.toFixed(0)} ms on ${sweep.workers} workers; native echoleg tune ${nativeTune.toFixed(0)} ms (page/native ${r(sweep.ms, nativeTune)}×)`);
console.log(JSON.stringify({ units, steps, harvest_ms: wasm.harvest_ms, ridge_ms: wasm.ridge_ms, rls_ms: wasm.rls_ms, beta_ms: wasm.beta_ms, beta50_ms: wasm.beta50_ms, sweep75_ms: sweep.ms }));
