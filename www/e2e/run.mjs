// Runs the end-to-end tests, one file at a time (each file starts its own preview server and
// Chromium) and one test at a time within a file: they share the machine's two cores.
import { readdirSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
const files = readdirSync('e2e').filter((f) => f.endsWith('.test.mjs')).sort().map((f) => `e2e/${f}`);
const r = spawnSync(process.execPath, ['--test', '--test-concurrency=1', '--test-reporter=spec', ...files], { stdio: 'inherit' });
process.exit(r.status ?? 1);
