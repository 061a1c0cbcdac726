/**
 * Runs a hyperparameter sweep on every core: one sweep worker per core, each given the
 * training parts once, then trial after trial until the grid is done. Cancel terminates
 * the workers: nothing else (the lab's worker, its model) is touched.
 */
import type { SweepIn, SweepOut, TrialScore, TuneDataValue, WasmUrls } from './messages';

/** A sweep stopped by Cancel. */
export class SweepCancelled extends Error {
  constructor() {
    super('sweep cancelled');
    this.name = 'SweepCancelled';
  }
}

/** A sweep worker's failure, with its message. */
export class SweepFailed extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'SweepFailed';
  }
}

/** One sweep over the grid of `data`. */
export class Sweep {
  private workers: Worker[] = [];
  private stop: ((e: Error) => void) | null = null;

  constructor(
    private readonly make: () => Worker,
    private readonly wasmUrls: WasmUrls,
  ) {}

  /**
   * Scores every trial of `data` on `workers` workers; `onScore` gets each as it comes (in
   * any order). Resolves with all scores in grid order.
   */
  run(data: TuneDataValue, workers: number, onScore: (index: number, score: TrialScore) => void): Promise<TrialScore[]> {
    this.cancel();
    const scores: (TrialScore | null)[] = Array.from({ length: data.trials }, () => null);
    let next = 0;
    let done = 0;
    return new Promise((resolve, reject) => {
      const fail = (e: Error): void => {
        this.terminate();
        reject(e);
      };
      this.stop = fail;
      const send = (w: Worker, m: SweepIn): void => w.postMessage(m);
      const feed = (w: Worker): void => {
        if (next < data.trials) send(w, { kind: 'trial', index: next++ });
      };
      const n = Math.max(1, Math.min(workers, data.trials));
      for (let k = 0; k < n; k++) {
        const w = this.make();
        this.workers.push(w);
        w.onmessage = (e: MessageEvent<SweepOut>) => {
          const m = e.data;
          if (m.kind === 'error') return fail(new SweepFailed(m.message));
          if (m.kind === 'ready') return feed(w);
          scores[m.index] = m.score;
          done++;
          onScore(m.index, m.score);
          if (done === data.trials) {
            this.terminate();
            resolve(scores.filter((s): s is TrialScore => s !== null));
          } else feed(w);
        };
        w.onerror = (e) => {
          e.preventDefault();
          fail(new SweepFailed(e.message || 'a sweep worker stopped'));
        };
        send(w, { kind: 'start', wasmUrls: this.wasmUrls, data: data.data });
      }
    });
  }

  /** Stops a running sweep: its promise rejects with {@link SweepCancelled}. */
  cancel(): void {
    const stop = this.stop;
    this.terminate();
    stop?.(new SweepCancelled());
  }

  private terminate(): void {
    for (const w of this.workers) w.terminate();
    this.workers = [];
    this.stop = null;
  }
}
