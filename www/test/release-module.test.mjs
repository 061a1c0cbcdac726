// The modules the page ships (pkg/ and pkg/relaxed/ after `npm run wasm`: release builds,
// post-processed by wasm-opt) give the same bits as native code: the determinism probe of
// tests/web.rs, which runs the unoptimised strict test build, against the native fixture.
// The relaxed build fuses the multiply-adds of ridge's XᵀX (V8 fuses on CPUs with FMA);
// its products are exact for reservoir states, so it must still match bit for bit.
// JavaScript rather than TypeScript: src/wasm.ts stays the one TS module that imports pkg/.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { expect, it } from 'vitest';
import { hasRelaxedSimd, RELAXED_PROBE } from '../src/wasm.ts';

const path = (p) => fileURLToPath(new URL(p, import.meta.url));
const want = JSON.parse(readFileSync(path('../../tests/fixtures/determinism.json'), 'utf8'));
const wantBits = Array.from(new BigUint64Array(Float64Array.from(want).buffer), (b) => b.toString(16));

/** The probe of one module, run in a child Node (flags for relaxed SIMD). */
function probe(wasm) {
  const out = execFileSync(process.execPath, ['--experimental-wasm-relaxed-simd', path('./probe.mjs'), path(wasm)], { encoding: 'utf8' });
  return JSON.parse(out);
}

function differing(got) {
  expect(got.length).toBe(wantBits.length);
  return got.flatMap((b, i) => (b === wantBits[i] ? [] : [i]));
}

it('the shipped strict Wasm module reproduces the native fixture bit for bit', () => {
  expect(differing(probe('../../pkg/echoleg_bg.wasm'))).toEqual([]);
});

it('the shipped relaxed-SIMD module reproduces the native fixture bit for bit', () => {
  expect(differing(probe('../../pkg/relaxed/echoleg_bg.wasm'))).toEqual([]);
});

it('both builds share one JavaScript glue (src/wasm.ts loads either with it)', () => {
  expect(readFileSync(path('../../pkg/relaxed/echoleg.js'), 'utf8')).toBe(readFileSync(path('../../pkg/echoleg.js'), 'utf8'));
});

it('the relaxed module needs relaxed SIMD and the strict one does not', () => {
  // Compiled in a child Node with relaxed SIMD switched off: the strict module compiles,
  // the relaxed one is rejected for exactly that reason (so browsers without it get the
  // strict build: src/wasm.ts).
  const compile = (wasm) =>
    execFileSync(process.execPath, ['--no-experimental-wasm-relaxed-simd', '-e', `try { new WebAssembly.Module(require('fs').readFileSync(${JSON.stringify(path(wasm))})); console.log('ok') } catch (e) { console.log(e.message) }`], { encoding: 'utf8' }).trim();
  expect(compile('../../pkg/echoleg_bg.wasm')).toBe('ok');
  expect(compile('../../pkg/relaxed/echoleg_bg.wasm')).toMatch(/relaxed/);
});

it('the page probes the engine with a module valid exactly where relaxed SIMD is', () => {
  const validate = (flag) =>
    execFileSync(process.execPath, [flag, '-e', `console.log(WebAssembly.validate(new Uint8Array(${JSON.stringify(Array.from(RELAXED_PROBE))})))`], { encoding: 'utf8' }).trim();
  expect(validate('--experimental-wasm-relaxed-simd')).toBe('true');
  expect(validate('--no-experimental-wasm-relaxed-simd')).toBe('false');
  expect(hasRelaxedSimd()).toBe(WebAssembly.validate(RELAXED_PROBE));
});

it('the shipped modules export no bench bindings (they are behind the `bench` feature)', () => {
  // The strict module compiles in this Node; the relaxed one has the same glue (above), so
  // the same exports.
  const names = WebAssembly.Module.exports(new WebAssembly.Module(readFileSync(path('../../pkg/echoleg_bg.wasm')))).map((e) => e.name);
  expect(names.some((n) => n.startsWith('workbench_'))).toBe(true);
  expect(names.filter((n) => n.startsWith('bench_') || n === 'ridgeSums')).toEqual([]);
  expect(readFileSync(path('../../pkg/echoleg.d.ts'), 'utf8')).not.toMatch(/class Bench\b/);
});
