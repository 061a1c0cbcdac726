/**
 * A sweep worker: one of several that score the trials of a hyperparameter grid at once.
 * It receives the training parts from the ESN worker (through the page; no log is parsed
 * again), then scores whichever trial it is sent.
 */
import { initEsn, Sweeper } from './wasm';
import type { SweepIn, SweepOut, TrialScore } from './messages';

let sweeper: Sweeper | null = null;

function post(m: SweepOut): void {
  (self as unknown as Worker).postMessage(m);
}

self.onmessage = async (e: MessageEvent<SweepIn>) => {
  const m = e.data;
  try {
    if (m.kind === 'start') {
      await initEsn(m.wasmUrls);
      sweeper?.free();
      sweeper = new Sweeper(m.data);
      post({ kind: 'ready', trials: sweeper.trialCount() });
    } else {
      if (!sweeper) throw new Error('the sweep worker has no data yet');
      const score: TrialScore = sweeper.score(m.index);
      post({ kind: 'score', index: m.index, score });
    }
  } catch (err) {
    post({ kind: 'error', message: err instanceof Error ? err.message : String(err) });
  }
};
