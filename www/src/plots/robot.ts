/**
 * Side view of the live simulated robot: ground, trunk, legs, and at each foot two arrows
 * normal to the ground: the simulated GRF (grey, as in the plots) and the ESN's estimate (blue). Drawing
 * only: the frame comes from the worker.
 */
import { fitCanvas } from './canvas';
import type { LiveFrame } from '../messages';
import { COLORS, ink } from './palette';

/** Legs in the order of the pose (FL, FR, HL, HR). */
const POSE_LEGS = ['FL', 'FR', 'HL', 'HR'] as const;
/** Metres across the canvas. */
const VIEW_WIDTH = 0.8;
/** Arrow length per newton (px). */
const PX_PER_N = 5;

/**
 * Draws `f` on `canvas`. `legIndex[leg]` is the leg's target among `f.targetNames` (−1: none);
 * legs in `dead` have their sensors switched off and are drawn in the fault colour.
 */
export function drawRobot(canvas: HTMLCanvasElement, f: LiveFrame, legIndex: Record<string, number>, dead: ReadonlySet<string>): void {
  const fitted = fitCanvas(canvas);
  if (!fitted) return;
  const { ctx, w, h } = fitted;
  ctx.clearRect(0, 0, w, h);
  const k0 = ink();
  const s = w / VIEW_WIDTH;
  const cx = f.pose[0] ?? 0;
  const th = (f.slope * Math.PI) / 180;
  const [c, sn] = [Math.cos(th), Math.sin(th)];
  // World (x along the ground, y up from it) → canvas, turned by the slope about the trunk.
  const at = (x: number, y: number): [number, number] => {
    const X = (x - cx) * c - y * sn;
    const Y = (x - cx) * sn + y * c;
    return [w / 2 + X * s, h - 70 - Y * s];
  };
  const line = (pts: [number, number][], color: string, width: number, dash: number[] = []): void => {
    ctx.beginPath();
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.setLineDash(dash);
    pts.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(x, y) : ctx.lineTo(x, y)));
    ctx.stroke();
    ctx.setLineDash([]);
  };
  // Ground with ticks every 5 cm, so the walk is visible.
  line([at(cx - 1, 0), at(cx + 1, 0)], k0.text, 2);
  for (let x = Math.floor((cx - 1) / 0.05) * 0.05; x < cx + 1; x += 0.05) line([at(x, 0), at(x - 0.015, -0.015)], k0.axis, 1);
  // Legs on the far (right) side first, dashed.
  const order = [1, 3, 0, 2];
  for (const l of order) {
    const leg = POSE_LEGS[l] ?? 'FL';
    const p = (k: number): [number, number] => at(f.pose[3 + 6 * l + 2 * k] ?? 0, f.pose[4 + 6 * l + 2 * k] ?? 0);
    const far = l % 2 === 1;
    const color = dead.has(leg) ? COLORS.cursor : far ? k0.axis : k0.text;
    line([p(0), p(1), p(2)], color, far ? 3 : 4, far ? [6, 4] : []);
  }
  // Trunk: 30 × 5 cm, pitched.
  const [tx, ty, pitch] = [f.pose[0] ?? 0, f.pose[1] ?? 0, f.pose[2] ?? 0];
  const corner = (dx: number, dy: number): [number, number] =>
    at(tx + dx * Math.cos(pitch) - dy * Math.sin(pitch), ty + dx * Math.sin(pitch) + dy * Math.cos(pitch));
  const body = [corner(-0.15, -0.025), corner(0.15, -0.025), corner(0.15, 0.025), corner(-0.15, 0.025), corner(-0.15, -0.025)];
  ctx.fillStyle = '#dde5ee';
  ctx.beginPath();
  body.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(x, y) : ctx.lineTo(x, y)));
  ctx.fill();
  line(body, k0.text, 2);
  // GRF arrows at the feet, normal to the ground.
  const arrow = (x0: number, y0: number, n: number, color: string): void => {
    if (!Number.isFinite(n) || n <= 0) return;
    const [ux, uy] = [-sn, -c]; // canvas direction of the ground normal
    const len = n * PX_PER_N;
    const [x1, y1] = [x0 + ux * len, y0 + uy * len];
    line([[x0, y0], [x1, y1]], color, 3);
    line([[x1 - uy * 4 - ux * 6, y1 + ux * 4 - uy * 6], [x1, y1], [x1 + uy * 4 - ux * 6, y1 - ux * 4 - uy * 6]], color, 3);
  };
  POSE_LEGS.forEach((leg, l) => {
    const k = legIndex[leg] ?? -1;
    if (k < 0) return;
    const [fx, fy] = at(f.pose[3 + 6 * l + 4] ?? 0, f.pose[3 + 6 * l + 5] ?? 0);
    const off = l % 2 === 1 ? 5 : -5;
    arrow(fx + off - 3, fy, f.actual[k] ?? NaN, COLORS.actual);
    arrow(fx + off + 3, fy, f.estimate[k] ?? NaN, COLORS.predicted);
  });
  ctx.fillStyle = k0.text;
  ctx.font = '13px sans-serif';
  const terrain = terrainText(f.slope);
  ctx.fillText(`t = ${f.t.toFixed(1)} s · ${terrain} · arrows: GRF normal to the ground, 1 N = ${PX_PER_N} px`, 8, 18);
  ctx.fillStyle = COLORS.actual;
  ctx.fillText('■ simulated', 8, h - 12);
  ctx.fillStyle = COLORS.predicted;
  ctx.fillText('■ ESN estimate', 90, h - 12);
  ctx.fillStyle = k0.axis;
  ctx.fillText('solid: left legs · dashed: right legs', 210, h - 12);
}

/** The terrain of a slope in words. */
export function terrainText(slope: number): string {
  return slope === 0 ? 'flat' : slope > 0 ? `uphill +${slope}°` : `downhill ${slope}°`;
}

/** What the canvas shows before the robot walks: a ground line and a hint. */
export function drawRobotPlaceholder(canvas: HTMLCanvasElement, text: string): void {
  const fitted = fitCanvas(canvas);
  if (!fitted) return;
  const { ctx, w, h, scale } = fitted;
  ctx.clearRect(0, 0, w, h);
  const k0 = ink();
  ctx.strokeStyle = k0.text;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(0, h - 70);
  ctx.lineTo(w, h - 70);
  ctx.stroke();
  ctx.fillStyle = k0.text;
  // At least 14 CSS px on a narrow screen, wrapped to the canvas.
  const size = Math.max(15, 14 / scale);
  ctx.font = `${size}px sans-serif`;
  ctx.textAlign = 'center';
  const lines: string[] = [];
  for (const word of text.split(' ')) {
    const last = lines[lines.length - 1];
    if (last !== undefined && ctx.measureText(`${last} ${word}`).width < w - 40) lines[lines.length - 1] = `${last} ${word}`;
    else lines.push(word);
  }
  lines.forEach((l, i) => ctx.fillText(l, w / 2, h / 2 - 20 - ((lines.length - 1) / 2 - i) * size * 1.25));
  ctx.textAlign = 'start';
}
