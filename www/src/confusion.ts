/**
 * The terrain readout's confusion matrix as a table, for the lab and the terrain lesson:
 * counts as the core gives them, and the accuracy the caption states.
 */
import { terrainBaselineSummary } from './logic';
import type { Evaluation } from './messages';
import { table } from './ui';

/** Fills `cm` (a table) with the evaluation's terrain confusion, or says there is none. */
export function renderConfusion(cm: HTMLElement, ev: Evaluation | null): void {
  const conf = ev?.terrain;
  if (!conf) {
    table(cm, null, [['No terrain readout yet.']]);
    return;
  }
  const total = conf.counts.flat().reduce((a, b) => a + b, 0);
  const right = conf.counts.reduce((a, row, i) => a + (row[i] ?? 0), 0);
  table(
    cm,
    ['true \\ decided', ...conf.labels],
    conf.counts.map((row, i) => [{ text: conf.labels[i] ?? '', scope: 'row' }, ...row.map((n, j) => ({ text: String(n), className: i === j ? 'diag' : '' }))]),
  );
  const cap = document.createElement('caption');
  const vs = terrainBaselineSummary(ev.terrain_baselines, ', ');
  cap.textContent = `Accuracy ${total ? ((100 * right) / total).toFixed(1) : '—'} % over ${total} windows${vs ? ` (without a reservoir: ${vs})` : ''}; rows: true, columns: decided`;
  cm.prepend(cap);
}
