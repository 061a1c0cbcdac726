/**
 * The page's handle on the worker: promise-based requests, progress callbacks, and a
 * Cancel that stops the worker and rebuilds its state from what the page keeps.
 */
import type { Envelope, Request, Response, Snapshot, WasmUrls } from './protocol';

type Pending = {
  resolve: (r: { snapshot: Snapshot; value: unknown }) => void;
  reject: (e: Error) => void;
  progress?: (f: number) => void;
};

/** What the page replays into a fresh worker after a Cancel. */
export type Replay = () => Request[];

/** Requests to the ESN worker. */
export class EsnClient {
  private worker: Worker;
  private nextId = 1;
  private pending = new Map<number, Pending>();

  /**
   * @param make starts a worker (the single-file build inlines it)
   * @param wasmUrls where the worker loads the Wasm module from (it picks the build)
   */
  constructor(
    private readonly make: () => Worker,
    private readonly wasmUrls: WasmUrls,
  ) {
    this.worker = this.start();
  }

  private start(): Worker {
    const w = this.make();
    w.onmessage = (e: MessageEvent<Response>) => {
      const m = e.data;
      const p = this.pending.get(m.id);
      if (!p) return;
      if (m.kind === 'progress') {
        p.progress?.(m.fraction);
        return;
      }
      this.pending.delete(m.id);
      if (m.kind === 'ok') p.resolve({ snapshot: m.snapshot, value: m.value });
      else p.reject(new Error(m.message));
    };
    w.onerror = (e) => {
      for (const p of this.pending.values()) p.reject(new Error(`worker failed: ${e.message}`));
      this.pending.clear();
    };
    return w;
  }

  /** Sends a request; resolves with the session snapshot and the request's value. */
  send(request: Request, progress?: (f: number) => void, transfer: Transferable[] = []): Promise<{ snapshot: Snapshot; value: unknown }> {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, progress });
      const env: Envelope = { id, request };
      this.worker.postMessage(env, transfer);
    });
  }

  /** Loads the Wasm module in the worker; the value is the build it chose (`'strict'` or `'relaxed'`, see `WasmBuild` in wasm.ts). */
  init(): Promise<{ snapshot: Snapshot; value: unknown }> {
    return this.send({ kind: 'init', wasmUrls: this.wasmUrls });
  }

  /**
   * Stops whatever the worker is doing (the pending requests fail with "cancelled"), starts
   * a new one and replays `replay()` into it. Resolves with the rebuilt snapshot.
   */
  async cancel(replay: Replay): Promise<Snapshot> {
    this.worker.terminate();
    for (const p of this.pending.values()) p.reject(new Error('cancelled'));
    this.pending.clear();
    this.worker = this.start();
    let last = (await this.init()).snapshot;
    for (const r of replay()) last = (await this.send(r)).snapshot;
    return last;
  }
}
