/** The sweep's heat map: one cell per (spectral radius, leak rate), coloured by its score. */
import { fitCanvas } from './canvas';
import { ink } from './palette';

/** Viridis at five stops: light (low, good) to dark (high), readable with colour-vision deficiencies. */
const STOPS: [number, number, number][] = [
  [253, 231, 37],
  [94, 201, 98],
  [33, 145, 140],
  [59, 82, 139],
  [68, 1, 84],
];

function colour(f: number): string {
  const x = Math.max(0, Math.min(1, f)) * (STOPS.length - 1);
  const i = Math.min(STOPS.length - 2, Math.floor(x));
  const t = x - i;
  const [a, b] = [STOPS[i] ?? STOPS[0]!, STOPS[i + 1] ?? STOPS[0]!];
  return `rgb(${a.map((v, k) => Math.round(v + ((b[k] ?? v) - v) * t)).join(',')})`;
}

/** What the heat map draws. */
export interface SweepView {
  /** Rows, bottom to top. */
  spectralRadius: number[];
  /** Columns, left to right. */
  leakRate: number[];
  /** Row-major from the lowest ρ: spectral radius slowest (NaN: not scored yet). */
  cells: Float64Array;
  /** The least cell, or −1. */
  best: number;
  /** The colour scale's ends. */
  range: [number, number];
  /** A point to ring (Table 1), in the axes' units. */
  mark: { spectralRadius: number; leakRate: number } | null;
}

const PAD = { left: 64, top: 10, right: 16, bottom: 46 };

/** The position of `v` among `axis` values as a fractional cell index (0 = first centre). */
function along(axis: number[], v: number): number {
  for (let i = 0; i + 1 < axis.length; i++) {
    const [a, b] = [axis[i] ?? 0, axis[i + 1] ?? 0];
    if ((v - a) * (v - b) <= 0) return i + (b === a ? 0 : (v - a) / (b - a));
  }
  return v < (axis[0] ?? 0) ? 0 : axis.length - 1;
}

/** Draws the cells, their values, the axes, the best cell's outline and the ring. */
export function drawSweep(canvas: HTMLCanvasElement, v: SweepView): void {
  const fitted = fitCanvas(canvas);
  if (!fitted) return;
  const { ctx, w, h } = fitted;
  const k = ink();
  const cols = v.leakRate.length;
  const rows = v.spectralRadius.length;
  ctx.clearRect(0, 0, w, h);
  if (cols === 0 || rows === 0) return;
  const cw = (w - PAD.left - PAD.right) / cols;
  const ch = (h - PAD.top - PAD.bottom) / rows;
  const [lo, hi] = v.range;
  ctx.font = '12px system-ui, sans-serif';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  for (let r = 0; r < rows; r++) {
    for (let c = 0; c < cols; c++) {
      const x = PAD.left + c * cw;
      const y = PAD.top + (rows - 1 - r) * ch;
      const value = v.cells[r * cols + c] ?? NaN;
      const f = hi > lo ? (value - lo) / (hi - lo) : 0;
      ctx.fillStyle = Number.isFinite(value) ? colour(f) : k.grid;
      ctx.fillRect(x + 1, y + 1, cw - 2, ch - 2);
      ctx.fillStyle = !Number.isFinite(value) ? k.text : f > 0.45 ? '#fff' : '#111';
      ctx.fillText(Number.isFinite(value) ? value.toFixed(4) : '…', x + cw / 2, y + ch / 2);
    }
  }
  if (v.best >= 0) {
    const r = Math.floor(v.best / cols);
    const c = v.best % cols;
    ctx.strokeStyle = '#D55E00';
    ctx.lineWidth = 3;
    ctx.strokeRect(PAD.left + c * cw + 2, PAD.top + (rows - 1 - r) * ch + 2, cw - 4, ch - 4);
  }
  if (v.mark) {
    const x = PAD.left + (along(v.leakRate, v.mark.leakRate) + 0.5) * cw;
    const y = PAD.top + (rows - 0.5 - along(v.spectralRadius, v.mark.spectralRadius)) * ch;
    ctx.strokeStyle = k.text;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(x, y, Math.min(cw / 2.1, ch / 2.2), 0, 2 * Math.PI);
    ctx.stroke();
  }
  ctx.fillStyle = k.text;
  v.leakRate.forEach((l, c) => ctx.fillText(String(l), PAD.left + (c + 0.5) * cw, h - PAD.bottom + 12));
  ctx.fillText('leak rate', PAD.left + (w - PAD.left - PAD.right) / 2, h - 10);
  ctx.textAlign = 'right';
  v.spectralRadius.forEach((s, r) => ctx.fillText(String(s), PAD.left - 6, PAD.top + (rows - 0.5 - r) * ch));
  ctx.save();
  ctx.translate(14, PAD.top + (h - PAD.top - PAD.bottom) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = 'center';
  ctx.fillText('spectral radius ρ', 0, 0);
  ctx.restore();
}
