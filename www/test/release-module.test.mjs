// The module the page ships (pkg/ after `npm run wasm`: the release build, post-processed
// by wasm-opt) gives the same bits as native code: the determinism probe of
// tests/web.rs, which runs the unoptimised test build, against the native fixture.
// JavaScript rather than TypeScript: src/wasm.ts stays the one TS module that imports pkg/.
import { readFileSync } from 'node:fs';
import { expect, it } from 'vitest';
import { determinismProbe, initSync } from '../../pkg/echoleg.js';

it('the shipped Wasm module reproduces the native fixture bit for bit', () => {
  initSync({ module: readFileSync(new URL('../../pkg/echoleg_bg.wasm', import.meta.url)) });
  const want = JSON.parse(readFileSync(new URL('../../tests/fixtures/determinism.json', import.meta.url), 'utf8'));
  const got = determinismProbe(7n, 2000);
  expect(got.length).toBe(want.length);
  const differing = [];
  for (let i = 0; i < want.length; i++) if (!Object.is(got[i], want[i])) differing.push(i);
  expect(differing).toEqual([]);
});
