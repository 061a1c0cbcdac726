// Runs the end-to-end tests one file at a time (they share one Chromium).
import { spawnSync } from 'node:child_process';
const r = spawnSync(process.execPath, ['--test', '--test-concurrency=1', '--test-reporter=spec', 'e2e/page.test.mjs'], { stdio: 'inherit' });
process.exit(r.status ?? 1);
