/** Canvas drawings for the teaching panel: eigenvalues of W and a heatmap of states. */
import { fitCanvas } from './canvas';

/** Eigenvalues as points in the complex plane with the unit and spectral-radius circles. */
export function drawEigenvalues(canvas: HTMLCanvasElement, re: Float64Array, im: Float64Array, radius: number): void {
  const fitted = fitCanvas(canvas);
  if (!fitted) return;
  const { ctx, w, h } = fitted;
  const scale = (Math.min(w, h) / 2 - 24) / Math.max(1.1, radius * 1.1);
  const cx = w / 2;
  const cy = h / 2;
  ctx.clearRect(0, 0, w, h);
  ctx.strokeStyle = '#999';
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(12, cy);
  ctx.lineTo(w - 12, cy);
  ctx.moveTo(cx, 12);
  ctx.lineTo(cx, h - 12);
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
  ctx.fillStyle = '#222';
  ctx.font = '12px system-ui, sans-serif';
  ctx.fillText('Re', w - 26, cy - 6);
  ctx.fillText('Im', cx + 6, 22);
  ctx.fillText(`spectral radius ${radius.toFixed(3)}`, 8, h - 8);
}

/** States (T × N, row-major) as a heatmap: one row a unit, one column a sample. */
export function drawStates(canvas: HTMLCanvasElement, states: Float64Array, units: number): void {
  const fitted = fitCanvas(canvas);
  if (!fitted || units === 0) return;
  const { ctx, w, h } = fitted;
  const t = Math.floor(states.length / units);
  ctx.clearRect(0, 0, w, h);
  if (t === 0) return;
  const img = ctx.createImageData(t, units);
  for (let k = 0; k < t; k++) {
    for (let n = 0; n < units; n++) {
      const v = Math.max(-1, Math.min(1, states[k * units + n] ?? 0));
      // Blue (−) through white to orange (+): readable with colour-vision deficiencies.
      const a = Math.abs(v);
      const [r, g, b] = v >= 0 ? [230, 159, 0] : [0, 114, 178];
      const o = (n * t + k) * 4;
      img.data[o] = 255 + (r - 255) * a;
      img.data[o + 1] = 255 + (g - 255) * a;
      img.data[o + 2] = 255 + (b - 255) * a;
      img.data[o + 3] = 255;
    }
  }
  const tmp = document.createElement('canvas');
  tmp.width = t;
  tmp.height = units;
  tmp.getContext('2d')?.putImageData(img, 0, 0);
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(tmp, 0, 0, w, h);
}
