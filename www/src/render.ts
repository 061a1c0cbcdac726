/**
 * Draws the state: every panel from `app.snap`, after each request that changed it. Each
 * panel's `render…` shows only what the snapshot holds, so a control never shows another
 * value than the model's.
 */
import { renderData } from './panels/data';
import { renderFaults } from './panels/faults';
import { renderLive } from './panels/live';
import { renderResults } from './panels/results';
import { renderTrain } from './panels/train';
import { app } from './state';

let revision = 0;

/** Redraws every panel from the snapshot; `data-revision` on the body counts the redraws. */
export function render(): void {
  const s = app.snap;
  if (!s) return;
  // Tests (and screen readers via #status) can tell when a new state is drawn.
  document.body.dataset.revision = String(++revision);
  renderData(s);
  renderTrain(s);
  renderFaults();
  renderResults(s);
  renderLive(s);
}
