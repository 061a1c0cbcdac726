// Times the Wasm kernels (harvest, ridge, RLS) in the browser, and a plain-JavaScript
// harvest with the same weights as the baseline of the same page. Results go to
// window.benchResult for bench/run.mjs.
import init, { Bench } from '../../pkg-bench/echoleg.js';

const params = new URLSearchParams(location.search);
const units = Number(params.get('units') ?? 100);
const steps = Number(params.get('steps') ?? 25000);
const runs = Number(params.get('runs') ?? 5);
// `stat=min` for A/B comparisons on a noisy host (the fastest run is the least disturbed).
const stat = params.get('stat') === 'min' ? (xs) => Math.min(...xs) : median;
const withJs = params.get('js') !== '0';

function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)];
}
function time(f) {
  const out = [];
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    f();
    out.push(performance.now() - t0);
  }
  return stat(out);
}

/** The same leaky-tanh update in plain JavaScript (dense W, Float64Array). */
function jsHarvest(w, win, u, n, m, t, leak) {
  const x = new Float64Array(n);
  const pre = new Float64Array(n);
  const states = new Float64Array(n * t);
  for (let k = 0; k < t; k++) {
    for (let i = 0; i < n; i++) {
      let s = 0;
      const o = i * n;
      for (let j = 0; j < n; j++) s += w[o + j] * x[j];
      const oi = i * m;
      for (let j = 0; j < m; j++) s += win[oi + j] * u[k * m + j];
      pre[i] = s;
    }
    for (let i = 0; i < n; i++) x[i] = leak * Math.tanh(pre[i]) + (1 - leak) * x[i];
    states.set(x, k * n);
  }
  return states;
}

// The relaxed-SIMD build (pkg-bench/relaxed, fused multiply-adds in ridge's XᵀX) where the
// engine has relaxed SIMD and the build exists, unless `module=strict`. The probe is
// RELAXED_PROBE of src/wasm.ts (this page is plain JS, served without a bundler).
const RELAXED_PROBE = new Uint8Array([
  0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x01, 0x60, 0x03, 0x7b, 0x7b, 0x7b,
  0x01, 0x7b, 0x03, 0x02, 0x01, 0x00, 0x0a, 0x0d, 0x01, 0x0b, 0x00, 0x20, 0x00, 0x20, 0x01, 0x20,
  0x02, 0xfd, 0x87, 0x02, 0x0b,
]);
const relaxedUrl = new URL('../../pkg-bench/relaxed/echoleg_bg.wasm', import.meta.url);
let module = 'strict';
if (params.get('module') !== 'strict' && WebAssembly.validate(RELAXED_PROBE) && (await fetch(relaxedUrl, { method: 'HEAD' })).ok) {
  module = 'relaxed';
  await init({ module_or_path: relaxedUrl });
} else {
  await init();
}
const b = new Bench(units, steps);
// The Wasm kernels are timed inside Wasm (`Bench.timed`, web-sys's performance clock).
const harvest_ms = stat([...b.timed('harvest', runs)]);
const ridge_ms = stat([...b.timed('ridge', runs)]);

// Ridge on two workers (this page and half-worker.js, the same build): half 1 of the
// states is copied out of Wasm memory and posted (timed, as a real caller would pay it),
// both halves are summed at once, then added and solved here. The arrays travel to the
// worker and back (transferred, not copied) and are reused by the next fit.
const helper = new Worker(new URL('./half-worker.js', import.meta.url), { type: 'module' });
const reply = () =>
  new Promise((resolve, reject) => {
    helper.onmessage = ({ data }) => (data.error ? reject(new Error(data.error)) : resolve(data));
  });
let answer = reply();
helper.postMessage({ wasm: (module === 'relaxed' ? relaxedUrl : new URL('../../pkg-bench/echoleg_bg.wasm', import.meta.url)).href });
await answer;
let states = b.halfStates(1);
let targets = b.halfTargets(1);
async function ridgeTwoWorkers() {
  b.copyHalf(1, states, targets);
  answer = reply();
  helper.postMessage({ states, targets, units, firstRow: b.halfFirstRow(1) }, [states.buffer, targets.buffer]);
  b.ridgeHalf(0);
  const back = await answer;
  ({ states, targets } = back);
  return b.ridgeFinish(back.sums);
}
const ts = [];
let two;
for (let i = 0; i < runs; i++) {
  const t0 = performance.now();
  two = await ridgeTwoWorkers();
  ts.push(performance.now() - t0);
}
const ridge_two_ms = stat(ts);
const one = b.ridgeValues();
const ridge_two_same_bits = one.length === two.length && one.every((v, i) => Object.is(v, two[i]));
helper.terminate();

const rls_ms = stat([...b.timed('rls', runs)]);
// The β lesson: one decomposition of the kept XᵀX, then each β a rescale (vs ridge_ms, a
// fresh fit from the rows); 50 β values are one curve of the lesson.
const beta_path_ms = time(() => b.betaPath());
// One β takes less than the page's timer resolution (0.1 ms without cross-origin
// isolation): time twenty and divide, or the minimum over runs reads 0.
const beta_ms = time(() => {
  for (let i = 0; i < 20; i++) b.betaPoint(1e-3);
}) / 20;
const beta50_ms = time(() => {
  for (let i = 0; i < 50; i++) b.betaPoint(10 ** (-8 + (12 * i) / 49));
});
const w = b.w();
const win = b.w_in();
const u = b.inputs();
const m = win.length / units;
const js_harvest_ms = withJs ? time(() => jsHarvest(w, win, u, units, m, steps, 0.3)) : NaN;
window.benchResult = { units, steps, module, harvest_ms, ridge_ms, ridge_two_ms, ridge_two_same_bits, rls_ms, js_harvest_ms, beta_path_ms, beta_ms, beta50_ms };
document.getElementById('out').textContent = JSON.stringify(window.benchResult);
