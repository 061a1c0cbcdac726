/** Canvas drawings for the teaching panel: eigenvalues of W and a heatmap of states. */
import { fitCanvas } from './canvas';
import { ink } from './palette';

/** Half the width of the eigenvalue plane: the spectral radius slider's range, fixed so that scaling W visibly moves the cloud. */
const PLANE = 1.6;

/**
 * Eigenvalues as points in the complex plane with the unit and spectral-radius circles, on
 * fixed axes (±1.6, ticks every 0.5) that widen only for a radius beyond them.
 */
export function drawEigenvalues(canvas: HTMLCanvasElement, re: Float64Array, im: Float64Array, radius: number): void {
  const fitted = fitCanvas(canvas);
  if (!fitted) return;
  const { ctx, w, h } = fitted;
  const k = ink();
  const extent = Math.max(PLANE, radius * 1.1);
  const pad = 26;
  const scale = (Math.min(w, h) / 2 - pad) / extent;
  const cx = w / 2;
  const cy = h / 2;
  ctx.clearRect(0, 0, w, h);
  ctx.font = '11px system-ui, sans-serif';
  ctx.lineWidth = 1;
  // Grid and ticks every 0.5 (every 1 when the plane had to widen).
  const step = extent > 3 ? Math.ceil(extent / 3) : 0.5;
  ctx.strokeStyle = k.grid;
  ctx.fillStyle = k.text;
  ctx.textAlign = 'center';
  for (let v = -Math.floor(extent / step) * step; v <= extent + 1e-9; v += step) {
    const x = cx + v * scale;
    const y = cy - v * scale;
    ctx.beginPath();
    ctx.moveTo(x, cy - extent * scale);
    ctx.lineTo(x, cy + extent * scale);
    ctx.moveTo(cx - extent * scale, y);
    ctx.lineTo(cx + extent * scale, y);
    ctx.stroke();
    if (Math.abs(v) > 1e-9) {
      ctx.fillText(String(+v.toFixed(2)), x, cy + extent * scale + 13);
      ctx.textAlign = 'right';
      ctx.fillText(String(+v.toFixed(2)), cx - extent * scale - 3, y + 4);
      ctx.textAlign = 'center';
    }
  }
  ctx.strokeStyle = k.axis;
  ctx.beginPath();
  ctx.moveTo(cx - extent * scale, cy);
  ctx.lineTo(cx + extent * scale, cy);
  ctx.moveTo(cx, cy - extent * scale);
  ctx.lineTo(cx, cy + extent * scale);
  ctx.stroke();
  ctx.setLineDash([5, 4]);
  ctx.beginPath();
  ctx.arc(cx, cy, scale, 0, 2 * Math.PI);
  ctx.stroke();
  ctx.setLineDash([]);
  ctx.strokeStyle = '#E69F00';
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.arc(cx, cy, radius * scale, 0, 2 * Math.PI);
  ctx.stroke();
  ctx.fillStyle = '#0072B2';
  for (let i = 0; i < re.length; i++) {
    ctx.beginPath();
    ctx.arc(cx + (re[i] ?? 0) * scale, cy - (im[i] ?? 0) * scale, 2.5, 0, 2 * Math.PI);
    ctx.fill();
  }
  ctx.fillStyle = k.text;
  ctx.font = '12px system-ui, sans-serif';
  ctx.textAlign = 'left';
  ctx.fillText('Re', cx + extent * scale - 16, cy - 6);
  ctx.fillText('Im', cx + 6, cy - extent * scale + 12);
  ctx.fillText(`spectral radius ${radius.toFixed(3)}`, 8, 14);
}

/** What the heatmap shows, for its hover read-out. */
export interface StatesView {
  /** T × N states minus each unit's mean over the window, row-major. */
  deviation: Float64Array;
  /** The colour scale's ends: ±scale. */
  scale: number;
  units: number;
  /** Units top to bottom (a permutation of 0 … N − 1). */
  order: number[];
  /** Seconds of the first sample, and samples per second. */
  from: number;
  rate: number;
}

/** The heatmap's layout in design units: the cells, the time axis below, the colour bar right. */
const HEAT = { left: 44, top: 8, right: 70, bottom: 34 };

/** Blue (−1) through white to orange (+1), `v` already divided by the scale: readable with colour-vision deficiencies. */
function colour(v: number): [number, number, number] {
  const a = Math.min(1, Math.abs(v));
  const [r, g, b] = v >= 0 ? [230, 159, 0] : [0, 114, 178];
  return [255 + (r - 255) * a, 255 + (g - 255) * a, 255 + (b - 255) * a];
}

/**
 * States as a heatmap: one row a unit (in `view.order`), one column a sample, coloured by
 * the state's deviation from the unit's mean, with a time axis in seconds and a colour scale.
 */
export function drawStates(canvas: HTMLCanvasElement, view: StatesView): void {
  const fitted = fitCanvas(canvas);
  const { deviation, scale, units, order, from, rate } = view;
  if (!fitted || units === 0) return;
  const { ctx, w, h } = fitted;
  const k = ink();
  const t = Math.floor(deviation.length / units);
  ctx.clearRect(0, 0, w, h);
  if (t === 0) return;
  const img = ctx.createImageData(t, units);
  for (let k = 0; k < t; k++) {
    order.forEach((n, row) => {
      const [r, g, b] = colour((deviation[k * units + n] ?? 0) / scale);
      const o = (row * t + k) * 4;
      img.data[o] = r;
      img.data[o + 1] = g;
      img.data[o + 2] = b;
      img.data[o + 3] = 255;
    });
  }
  const tmp = document.createElement('canvas');
  tmp.width = t;
  tmp.height = units;
  tmp.getContext('2d')?.putImageData(img, 0, 0);
  const pw = w - HEAT.left - HEAT.right;
  const ph = h - HEAT.top - HEAT.bottom;
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(tmp, HEAT.left, HEAT.top, pw, ph);
  ctx.strokeStyle = k.axis;
  ctx.strokeRect(HEAT.left, HEAT.top, pw, ph);
  // Time axis: a tick every second (every 5 s past 20 s).
  ctx.fillStyle = k.text;
  ctx.font = '11px system-ui, sans-serif';
  ctx.textAlign = 'center';
  const span = t / rate;
  const every = span > 20 ? 5 : 1;
  for (let s = Math.ceil(from / every) * every; s <= from + span + 1e-9; s += every) {
    const x = HEAT.left + ((s - from) / span) * pw;
    ctx.beginPath();
    ctx.moveTo(x, HEAT.top + ph);
    ctx.lineTo(x, HEAT.top + ph + 4);
    ctx.stroke();
    ctx.fillText(String(s), x, HEAT.top + ph + 15);
  }
  ctx.fillText('time (s)', HEAT.left + pw / 2, h - 4);
  ctx.save();
  ctx.translate(12, HEAT.top + ph / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText(`${units} units`, 0, 0);
  ctx.restore();
  // Colour bar: −scale … +scale.
  const bx = w - HEAT.right + 14;
  const bw = 12;
  for (let i = 0; i < ph; i++) {
    const [r, g, b] = colour(1 - (2 * i) / ph);
    ctx.fillStyle = `rgb(${r},${g},${b})`;
    ctx.fillRect(bx, HEAT.top + i, bw, 1);
  }
  ctx.strokeRect(bx, HEAT.top, bw, ph);
  ctx.fillStyle = k.text;
  ctx.textAlign = 'left';
  ctx.fillText(`+${scale.toFixed(2)}`, bx + bw + 3, HEAT.top + 8);
  ctx.fillText('0', bx + bw + 3, HEAT.top + ph / 2 + 4);
  ctx.fillText(`−${scale.toFixed(2)}`, bx + bw + 3, HEAT.top + ph);
}

/** The unit, time and deviation under design point (x, y) of the heatmap, or null outside it. */
export function stateAt(canvas: HTMLCanvasElement, view: StatesView, x: number, y: number): { unit: number; seconds: number; value: number } | null {
  const w = Number(canvas.dataset.designWidth ?? canvas.width);
  const h = Number(canvas.dataset.designHeight ?? canvas.height);
  const pw = w - HEAT.left - HEAT.right;
  const ph = h - HEAT.top - HEAT.bottom;
  const t = Math.floor(view.deviation.length / Math.max(1, view.units));
  const k = Math.floor(((x - HEAT.left) / pw) * t);
  const row = Math.floor(((y - HEAT.top) / ph) * view.units);
  if (k < 0 || k >= t || row < 0 || row >= view.units) return null;
  const unit = view.order[row] ?? row;
  return { unit, seconds: view.from + k / view.rate, value: view.deviation[k * view.units + unit] ?? NaN };
}
