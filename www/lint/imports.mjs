// The page's import rules, checked by `make lint` (`npm --prefix www run lint:imports`):
// no import cycle anywhere in www/src, and state flows one way — a panel imports the store
// and the helpers, never another panel; only the entry (index.ts) imports panels.
import madge from 'madge';
import { fileURLToPath } from 'node:url';

const src = fileURLToPath(new URL('../src', import.meta.url));
const graph = await madge(src, {
  fileExtensions: ['ts'],
  tsConfig: fileURLToPath(new URL('../tsconfig.json', import.meta.url)),
  // Bundler-provided modules (vite's virtual assets, three's addons) are not ours.
  excludeRegExp: [/^virtual:/, /^three\//],
});

const problems = [];
for (const cycle of graph.circular()) problems.push(`import cycle: ${[...cycle, cycle[0]].join(' → ')}`);
for (const [file, deps] of Object.entries(graph.obj())) {
  for (const dep of deps) {
    if (!dep.startsWith('panels/')) continue;
    if (file === 'index.ts') continue;
    problems.push(`${file} imports ${dep}: only index.ts wires panels; others publish through store.ts`);
  }
}
if (problems.length > 0) {
  for (const p of problems) console.error(p);
  process.exit(1);
}
console.log(`www/src: ${Object.keys(graph.obj()).length} modules, no import cycle, no panel imports a panel`);
