/**
 * The terrain readout's confusion matrix as a table, for the lab and the terrain lesson:
 * counts as the core gives them, and the accuracy the caption states.
 */
import { terrainBaselineSummary } from './logic';
import type { Evaluation } from './protocol';

/** Fills `cm` (a table) with the evaluation's terrain confusion, or says there is none. */
export function renderConfusion(cm: HTMLElement, ev: Evaluation | null): void {
  cm.replaceChildren();
  const conf = ev?.terrain;
  if (!conf) {
    const tr = document.createElement('tr');
    const cell = document.createElement('td');
    cell.textContent = 'No terrain readout yet.';
    tr.append(cell);
    cm.append(tr);
    return;
  }
  const total = conf.counts.flat().reduce((a, b) => a + b, 0);
  const right = conf.counts.reduce((a, row, i) => a + (row[i] ?? 0), 0);
  const cap = document.createElement('caption');
  const vs = terrainBaselineSummary(ev.terrain_baselines, ', ');
  cap.textContent = `Accuracy ${total ? ((100 * right) / total).toFixed(1) : '—'} % over ${total} windows${vs ? ` (without a reservoir: ${vs})` : ''}; rows: true, columns: decided`;
  cm.append(cap);
  const hr = document.createElement('tr');
  for (const c of ['true \\ decided', ...conf.labels]) {
    const th = document.createElement('th');
    th.textContent = c;
    th.scope = 'col';
    hr.append(th);
  }
  cm.append(hr);
  conf.counts.forEach((row, i) => {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.textContent = conf.labels[i] ?? '';
    tr.append(th);
    row.forEach((n, j) => {
      const cell = document.createElement('td');
      cell.textContent = String(n);
      if (i === j) cell.className = 'diag';
      tr.append(cell);
    });
    cm.append(tr);
  });
}
