// The second worker of the bench's two-worker ridge fit: its own instance of the same
// Wasm build sums the rows the page posts (half 1 of the states) and posts the flat sums
// back; the page adds them to its own half's (`Bench.ridgeFinish`). The sums are counted
// from zero over a fixed half, so the result has the bits of a fit in one worker.
import init, { ridgeSums } from '../../pkg-bench/echoleg.js';

let ready = null;
onmessage = async ({ data }) => {
  try {
    if (data.wasm) {
      ready = init({ module_or_path: data.wasm });
      await ready;
      postMessage({ ready: true });
      return;
    }
    await ready;
    const { states, targets } = data;
    const sums = ridgeSums(states, targets, data.units, data.firstRow);
    // The arrays go back to the page for its next fit.
    postMessage({ sums, states, targets }, [sums.buffer, states.buffer, targets.buffer]);
  } catch (e) {
    postMessage({ error: String(e) });
  }
};
