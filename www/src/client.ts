/**
 * The page's handle on the worker: promise-based requests, progress callbacks, a Cancel
 * that stops the worker and rebuilds its state from what the page keeps, and the same
 * rebuild after the Wasm module traps (out of memory, a panic), so that one hostile file
 * never leaves the session unusable.
 */
import type { Kind, LinkNotice, Replies, Request, RequestOf, Response, Snapshot, WasmUrls } from './messages';

type Pending = {
  resolve: (r: { snapshot: Snapshot; value: unknown }) => void;
  reject: (e: Error) => void;
  progress?: (f: number) => void;
};

/** What the page replays into a fresh worker after a Cancel or a crash. */
export type Replay = () => Request[];

/**
 * An error the core returned: `kind` is its variant (`Error::kind` in src/error.rs:
 * `cell`, `file`, `mapping`, `invalid_param`, `unknown_file`, `model`, …), null for errors
 * of the page or the worker themselves.
 */
export class CoreError extends Error {
  constructor(
    message: string,
    readonly kind: string | null,
  ) {
    super(message);
    this.name = 'CoreError';
  }
}

/** A request that was stopped by Cancel. */
export class Cancelled extends Error {
  constructor() {
    super('cancelled');
    this.name = 'Cancelled';
  }
}

/**
 * A request during which the Wasm module trapped. The worker was replaced and the page's
 * kept state (files, mapping, parameters, model) replayed into the new one before this
 * error is thrown, so the session is as it was before the request.
 */
export class WorkerRestarted extends Error {
  constructor(readonly cause: string) {
    super(
      `the ESN worker failed (${cause}) and was restarted; the files, mapping, parameters and model you had are restored`,
    );
    this.name = 'WorkerRestarted';
  }
}

/** Requests to the ESN worker. */
export class EsnClient {
  private worker: Worker;
  private nextId = 1;
  private pending = new Map<number, Pending>();
  /** Settles once the current worker is started (and, after a rebuild, replayed). */
  private ready: Promise<void> = Promise.resolve();
  /** Set while a rebuild replays: a trap then fails the rebuild instead of starting another. */
  private rebuilding = false;
  /** Where the worker's unasked notices go (the robot link's socket lives in the worker). */
  onNotice: (n: LinkNotice) => void = () => undefined;

  /**
   * @param make starts a worker (the single-file build inlines it)
   * @param wasmUrls where the worker loads the Wasm module from (it picks the build)
   * @param replay the requests that rebuild the page's state in a fresh worker
   */
  constructor(
    private readonly make: () => Worker,
    private readonly wasmUrls: WasmUrls,
    private readonly replay: Replay,
  ) {
    this.worker = this.start();
  }

  private start(): Worker {
    const w = this.make();
    w.onmessage = (e: MessageEvent<Response>) => {
      const m = e.data;
      if (m.kind === 'notice') {
        this.onNotice(m.notice);
        return;
      }
      const p = this.pending.get(m.id);
      if (!p) return;
      if (m.kind === 'progress') {
        p.progress?.(m.fraction);
        return;
      }
      this.pending.delete(m.id);
      if (m.kind === 'ok') p.resolve({ snapshot: m.snapshot, value: m.value });
      else if (m.fatal && !this.rebuilding) this.crashed(p, m.message);
      else p.reject(new CoreError(m.message, m.errorKind));
    };
    w.onerror = (e) => {
      e.preventDefault();
      const first = this.pending.values().next().value;
      if (first) this.crashed(first, e.message || 'the worker stopped');
    };
    return w;
  }

  /** The module trapped: its instance is unusable, so it is replaced and the state replayed. */
  private crashed(p: Pending, cause: string): void {
    const others = [...this.pending.values()].filter((q) => q !== p);
    this.pending.clear();
    const rebuilt = this.rebuild();
    rebuilt.then(
      () => p.reject(new WorkerRestarted(cause)),
      (e: unknown) => p.reject(new Error(`the ESN worker failed (${cause}) and could not be restarted: ${String(e)}`)),
    );
    const fail = (): void => others.forEach((q) => q.reject(new WorkerRestarted(cause)));
    rebuilt.then(fail, fail);
  }

  /** A new worker with the page's state replayed; later requests wait for it. */
  private rebuild(): Promise<Snapshot> {
    this.worker.terminate();
    this.worker = this.start();
    this.rebuilding = true;
    const done = (async () => {
      try {
        let last = (await this.post({ kind: 'init', wasmUrls: this.wasmUrls })).snapshot;
        for (const r of this.replay()) last = (await this.post(r)).snapshot;
        return last;
      } finally {
        this.rebuilding = false;
      }
    })();
    this.ready = done.then(
      () => undefined,
      () => undefined,
    );
    return done;
  }

  private post<K extends Kind>(request: RequestOf<K>, progress?: (f: number) => void, transfer: Transferable[] = []): Promise<{ snapshot: Snapshot; value: unknown }> {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, progress });
      // The worker reads it as an Envelope: a request of kind K is one of `Request`'s members.
      const env: { id: number; request: RequestOf<K> } = { id, request };
      this.worker.postMessage(env, transfer);
    });
  }

  /** Sends a request; resolves with the session snapshot and the request's value (`Replies[K]`). */
  async send<K extends Kind>(request: RequestOf<K>, progress?: (f: number) => void, transfer: Transferable[] = []): Promise<{ snapshot: Snapshot; value: Replies[K] }> {
    await this.ready;
    const { snapshot, value } = await this.post(request, progress, transfer);
    // The one place a reply's type is asserted: the worker answers a request of kind K with
    // a value its `reply(K, …)` checked to be Replies[K] (structured clone keeps the type).
    return { snapshot, value: value as Replies[K] };
  }

  /** Loads the Wasm module in the worker; the value is the build it chose (`'strict'` or `'relaxed'`, see `WasmBuild` in wasm.ts). */
  init(): Promise<{ snapshot: Snapshot; value: Replies['init'] }> {
    return this.send({ kind: 'init', wasmUrls: this.wasmUrls });
  }

  /**
   * Stops whatever the worker is doing (the pending requests fail with {@link Cancelled}),
   * starts a new one and replays the page's state into it. Resolves with the rebuilt snapshot.
   */
  cancel(): Promise<Snapshot> {
    for (const p of this.pending.values()) p.reject(new Cancelled());
    this.pending.clear();
    return this.rebuild();
  }
}
