/**
 * The only module that imports the wasm-pack output (`../pkg`). It loads the module once
 * and hands out the core's `Workbench`, `Simulation` and `Sweeper`; everything else talks to the
 * workers.
 */
import init, { Workbench, Simulation, Sweeper } from '../../pkg/echoleg.js';
import type { WasmUrls } from './messages';

export { Workbench, Simulation, Sweeper };

/** Which build was instantiated. */
export type WasmBuild = 'strict' | 'relaxed';

/**
 * `(module (func (param v128 v128 v128) (result v128) local.get 0 local.get 1
 * local.get 2 f64x2.relaxed_madd))`: valid exactly where relaxed SIMD is.
 */
export const RELAXED_PROBE = new Uint8Array([
  0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x01, 0x60, 0x03, 0x7b, 0x7b, 0x7b,
  0x01, 0x7b, 0x03, 0x02, 0x01, 0x00, 0x0a, 0x0d, 0x01, 0x0b, 0x00, 0x20, 0x00, 0x20, 0x01, 0x20,
  0x02, 0xfd, 0x87, 0x02, 0x0b,
]);

/** Whether this engine validates relaxed SIMD (`f64x2.relaxed_madd`). */
export function hasRelaxedSimd(): boolean {
  try {
    return WebAssembly.validate(RELAXED_PROBE);
  } catch {
    return false;
  }
}

/** The build to load here: relaxed where the engine has it and the build ships it. */
export function pickBuild(urls: WasmUrls, relaxed: boolean = hasRelaxedSimd()): { build: WasmBuild; url: string } {
  return urls.relaxed && relaxed ? { build: 'relaxed', url: urls.relaxed } : { build: 'strict', url: urls.strict };
}

let ready: Promise<WasmBuild> | null = null;
let memory: WebAssembly.Memory | null = null;

/** Bytes of the module's linear memory: what the files, models and states it holds take, at its high-water mark (Wasm memory never shrinks). 0 before it loads. */
export function wasmBytes(): number {
  return memory?.buffer.byteLength ?? 0;
}

/**
 * Instantiates the Wasm module (server paths, or a `data:` URL in the single-file build)
 * and resolves with the build it chose. Safe to call more than once.
 */
export function initEsn(urls: WasmUrls): Promise<WasmBuild> {
  if (!ready) {
    const { build, url } = pickBuild(urls);
    ready = init({ module_or_path: url }).then((exports) => {
      memory = exports.memory;
      return build;
    });
  }
  return ready;
}
