// Prints the determinism probe (seed 7, 2000 steps) of the Wasm module at argv[2] as JSON,
// each value as the hex of its bits. Run by release-module.test.mjs in a child Node with
// --experimental-wasm-relaxed-simd for the relaxed build (Node 20's V8 lacks it otherwise).
import { readFileSync } from 'node:fs';
import { determinismProbe, initSync } from '../../pkg/echoleg.js';

initSync({ module: readFileSync(process.argv[2]) });
const bits = new BigUint64Array(determinismProbe(7n, 2000).buffer);
console.log(JSON.stringify(Array.from(bits, (b) => b.toString(16))));
