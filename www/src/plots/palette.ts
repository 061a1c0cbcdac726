/** Okabe–Ito colours: distinguishable with the common colour-vision deficiencies. */
export const COLORS = {
  // Measured values in a wide grey line under the estimate's thin blue one: told apart where
  // they overlap (black under dark blue was not).
  actual: '#8c8c8c',
  predicted: '#0072B2',
  // The FIR baseline, dashed: a third line that must not be mistaken for the ESN's.
  baseline: '#CC79A7',
  // The gated statics (the physics baseline), dotted: a fourth line, off until asked for.
  statics: '#009E73',
  filtered: '#E69F00',
  raw: '#56B4E9',
  decision: '#009E73',
  fault: 'rgba(213, 94, 0, 0.18)',
  train: 'rgba(120, 120, 120, 0.12)',
  // A run's warm-up (neither learned nor scored) and inputs beyond the training range.
  warmUp: 'rgba(86, 180, 233, 0.16)',
  outOfRange: 'rgba(240, 228, 66, 0.45)',
  cursor: '#D55E00',
} as const;

/** The page's ink for hand-drawn and uPlot axes, ticks and labels, from the CSS (light or dark scheme). */
export function ink(): { text: string; axis: string; grid: string } {
  const css = getComputedStyle(document.documentElement);
  const v = (name: string, fallback: string): string => css.getPropertyValue(name).trim() || fallback;
  return { text: v('--plot-ink', '#222'), axis: v('--plot-axis', '#999'), grid: v('--plot-grid', '#e6e6e6') };
}

/** uPlot axis colours in the page's scheme: spread into each axis. */
export function axisInk(): { stroke: string; grid: { stroke: string; width: number }; ticks: { stroke: string; width: number } } {
  const k = ink();
  return { stroke: k.text, grid: { stroke: k.grid, width: 1 }, ticks: { stroke: k.grid, width: 1 } };
}
