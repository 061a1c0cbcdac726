import { defineConfig, type Plugin } from 'vite';
import { viteSingleFile } from 'vite-plugin-singlefile';
import { fileURLToPath } from 'node:url';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));

/**
 * `virtual:echoleg-assets`: the Wasm module, the default dataset and the worker, as
 * server URLs in the normal build and inlined (`data:` / blob) in the single-file build,
 * so that one HTML file runs from file://.
 */
function assets(single: boolean): Plugin {
  const id = 'virtual:echoleg-assets';
  const q = single ? '?url&inline' : '?url';
  const w = single ? '?worker&inline' : '?worker';
  return {
    name: 'echoleg-assets',
    resolveId: (s) => (s === id ? '\0' + id : null),
    load(s) {
      if (s !== '\0' + id) return null;
      const data = ['flat', 'uphill', 'downhill'];
      return [
        `import wasm from ${JSON.stringify(here('../pkg/echoleg_bg.wasm') + q)};`,
        // The relaxed-SIMD build only in the served page: inlining it too would add 3 MB
        // of base64 to the single file for a ridge fit 3 ms faster.
        single ? 'const relaxed = null;' : `import relaxed from ${JSON.stringify(here('../pkg/relaxed/echoleg_bg.wasm') + q)};`,
        ...data.map((d) => `import ${d} from ${JSON.stringify(here(`./data/${d}.csv.gz`) + q)};`),
        `import EsnWorker from ${JSON.stringify(here('./src/worker.ts') + w)};`,
        `import SweepWorker from ${JSON.stringify(here('./src/sweep-worker.ts') + w)};`,
        `export const wasmUrls = { strict: wasm, relaxed };`,
        `export const dataUrls = { ${data.join(', ')} };`,
        `export const makeWorker = () => new EsnWorker();`,
        `export const makeSweepWorker = () => new SweepWorker();`,
      ].join('\n');
    },
  };
}

/**
 * A strict Content-Security-Policy. The single file needs inline script and style (that
 * is what it is made of) and a blob: worker; the served build needs neither. Both may open
 * WebSockets (ws:, wss:): the robot link connects to the server the user types, and to
 * nothing else (docs/live.md, security).
 */
function csp(single: boolean): Plugin {
  const policy = single
    ? "default-src 'none'; script-src 'unsafe-inline' 'wasm-unsafe-eval'; worker-src blob:; connect-src data: ws: wss:; img-src data: blob:; style-src 'unsafe-inline'; base-uri 'none'; form-action 'none'"
    : "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self'; connect-src 'self' data: ws: wss:; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'; base-uri 'none'; form-action 'none'; object-src 'none'";
  return {
    name: 'echoleg-csp',
    transformIndexHtml: (html) =>
      html.replace('<!--CSP-->', `<meta http-equiv="Content-Security-Policy" content="${policy}">`),
  };
}

export default defineConfig(({ mode }) => {
  const single = mode === 'single';
  return {
    base: './',
    plugins: [assets(single), csp(single), ...(single ? [viteSingleFile()] : [])],
    // Classic (iife) workers: Chromium refuses module workers from blob: URLs on file:// pages.
    worker: { format: 'iife' },
    server: { fs: { allow: [here('..')] } },
    build: {
      outDir: single ? 'dist-single' : 'dist',
      emptyOutDir: true,
      target: 'es2022',
      chunkSizeWarningLimit: 8000,
      assetsInlineLimit: single ? Number.MAX_SAFE_INTEGER : 4096,
    },
    test: { include: ['test/**/*.test.ts', 'test/**/*.test.mjs'] },
  };
});
