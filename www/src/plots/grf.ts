/**
 * Four uPlot charts, one a leg, predicted against actual GRF on a shared, zoomable time
 * axis. They draw the columns they are given: no maths here.
 */
import uPlot from 'uplot';
import { COLORS, axisInk } from './palette';
import { marks as shade, type Span } from './marks';

export type { Span };

/** The group of four GRF plots. */
export class GrfPlots {
  private plots: uPlot[] = [];
  private spans: Span[][] = [];
  private cursorAt: number | null = null;

  /** @param root where the plots go; each gets `data-testid="grf-plot-<leg>"` */
  constructor(
    private readonly root: HTMLElement,
    private readonly legs: readonly string[],
  ) {}

  private width(): number {
    return Math.max(320, this.root.clientWidth - 8);
  }

  /**
   * Draws (or redraws) the plots over the time range `range` (s). `spans[i]` shades plot i.
   * `baseline` is the FIR baseline's estimate per plot, or null (its line is then hidden;
   * a click on its legend entry hides or shows it); `statics` the gated physics baseline's,
   * or null, its line hidden until its legend entry is clicked.
   */
  set(time: Float64Array, actual: Float64Array[], predicted: Float64Array[], baseline: Float64Array[] | null, statics: Float64Array[] | null, titles: string[], spans: Span[][], range: [number, number]): void {
    this.spans = spans;
    if (this.plots.length !== this.legs.length) this.build(titles);
    const none = new Float64Array(time.length).fill(NaN);
    this.plots.forEach((p, i) => {
      p.setData([time, actual[i] ?? new Float64Array(time.length), predicted[i] ?? new Float64Array(time.length), baseline?.[i] ?? none, statics?.[i] ?? none], false);
      // Without a FIR the line goes; with one it comes back (the legend click toggles it too).
      if (baseline === null && p.series[3]?.show) p.setSeries(3, { show: false });
      if (statics === null && p.series[4]?.show) p.setSeries(4, { show: false });
      const title = p.root.querySelector('.u-title');
      if (title) title.textContent = titles[i] ?? '';
    });
    this.range(range);
  }

  /** Shows the time range `[from, to]` (s) on all four plots. */
  range([min, max]: [number, number]): void {
    for (const p of this.plots) p.setScale('x', { min, max });
  }

  /** Moves the playback cursor (seconds), or hides it. */
  cursor(t: number | null, spans?: Span[][]): void {
    this.cursorAt = t;
    if (spans) this.spans = spans;
    for (const p of this.plots) p.redraw(false, false);
  }

  /** Takes the plots away and says why, e.g. a dataset without a model. */
  clear(message: string): void {
    for (const p of this.plots) p.destroy();
    this.plots = [];
    const note = document.createElement('p');
    note.className = 'empty';
    note.textContent = message;
    this.root.replaceChildren(note);
  }

  /** The plots' canvases, for PNG export. */
  canvases(): HTMLCanvasElement[] {
    return this.plots.map((p) => p.ctx.canvas);
  }

  private build(titles: string[]): void {
    this.root.replaceChildren();
    const sync = uPlot.sync('grf');
    this.plots = this.legs.map((leg, i) => {
      const div = document.createElement('div');
      div.className = 'plot';
      div.dataset.testid = `grf-plot-${leg}`;
      this.root.append(div);
      const opts: uPlot.Options = {
        title: titles[i] ?? leg,
        width: this.width(),
        height: 170,
        scales: { x: { time: false } },
        cursor: { sync: { key: sync.key, setSeries: true }, drag: { x: true, y: false } },
        legend: { show: true },
        axes: [
          { ...axisInk(), label: 'time (s)', labelSize: 18, size: 36 },
          { ...axisInk(), label: 'GRF (N)', labelSize: 18, size: 48 },
        ],
        series: [
          { label: 't (s)', value: (_u, v) => (v === null ? '—' : v.toFixed(2)) },
          { label: 'actual', stroke: COLORS.actual, width: 3, value: (_u, v) => (v === null ? '—' : v.toFixed(2)) },
          { label: 'ESN', stroke: COLORS.predicted, width: 1.5, value: (_u, v) => (v === null ? '—' : v.toFixed(2)) },
          { label: 'FIR baseline', stroke: COLORS.baseline, width: 1.5, dash: [6, 4], value: (_u, v) => (v === null || !Number.isFinite(v) ? '—' : v.toFixed(2)) },
          { label: 'gated statics', stroke: COLORS.statics, width: 1.5, dash: [2, 3], show: false, value: (_u, v) => (v === null || !Number.isFinite(v) ? '—' : v.toFixed(2)) },
        ],
        plugins: [shade(() => this.spans[i] ?? [], () => this.cursorAt)],
        hooks: {
          setScale: [
            (u: uPlot, key: string) => {
              if (key !== 'x') return;
              // Zoom one, zoom all: the four legs share the time axis.
              const { min, max } = u.scales.x ?? {};
              for (const o of this.plots) {
                if (o !== u && (o.scales.x?.min !== min || o.scales.x?.max !== max) && min != null && max != null) o.setScale('x', { min, max });
              }
            },
          ],
        },
      };
      const p = new uPlot(opts, [new Float64Array(0), new Float64Array(0), new Float64Array(0), new Float64Array(0)], div);
      sync.sub(p);
      return p;
    });
    new ResizeObserver(() => {
      const w = this.width();
      for (const p of this.plots) if (Math.abs(p.width - w) > 4) p.setSize({ width: w, height: 170 });
    }).observe(this.root);
  }
}
