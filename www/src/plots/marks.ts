/**
 * Marks drawn on a uPlot chart: shaded x-ranges (training rows, faults) under the lines and
 * a vertical cursor over them. Positions are the caller's; nothing is computed here.
 */
import uPlot from 'uplot';
import { COLORS } from './palette';

/** A shaded span in seconds. */
export interface Span {
  from: number;
  to: number;
  color: string;
}

/** A plugin drawing `spans()` under the series and a cursor line at `cursor()` (null: none). */
export function marks(spans: () => Span[], cursor: () => number | null): uPlot.Plugin {
  return {
    hooks: {
      drawClear: (u: uPlot) => {
        const { ctx } = u;
        const { left, top, width, height } = u.bbox;
        for (const s of spans()) {
          // Clipped to the plotting area so a span never covers the axes.
          const a = Math.max(left, Math.min(left + width, u.valToPos(s.from, 'x', true)));
          const b = Math.max(left, Math.min(left + width, u.valToPos(s.to, 'x', true)));
          if (b <= a) continue;
          ctx.fillStyle = s.color;
          ctx.fillRect(a, top, b - a, height);
        }
      },
      draw: (u: uPlot) => {
        const c = cursor();
        if (c === null) return;
        const x = u.valToPos(c, 'x', true);
        u.ctx.strokeStyle = COLORS.cursor;
        u.ctx.lineWidth = 2;
        u.ctx.beginPath();
        u.ctx.moveTo(x, u.bbox.top);
        u.ctx.lineTo(x, u.bbox.top + u.bbox.height);
        u.ctx.stroke();
      },
    },
  };
}

