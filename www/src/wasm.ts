/**
 * The only module that imports the wasm-pack output (`../pkg`). It loads the module once
 * and hands out the core's `Session` and `Simulation`; everything else talks to the worker.
 */
import init, { Session, Simulation } from '../../pkg/echoleg.js';

export { Session, Simulation };

let ready: Promise<unknown> | null = null;

/**
 * Instantiates the Wasm module from `url` (a server path or a `data:` URL in the
 * single-file build). Safe to call more than once.
 */
export function initEsn(url: string): Promise<unknown> {
  if (!ready) ready = init({ module_or_path: url });
  return ready;
}
