/** The terrain readout over time: raw and filtered output, the truth and the window decisions. */
import uPlot from 'uplot';
import { COLORS, axisInk } from './palette';
import { marks, type Span } from './marks';

/** One uPlot chart of the four terrain series. */
export class TerrainPlot {
  private plot: uPlot | null = null;

  constructor(private readonly root: HTMLElement) {}

  /** The y-range of the data last set (computed by the worker). */
  private yRange: [number, number] = [-0.3, 1.3];

  /** The shaded spans of the data last set: the rows the terrain readout trains on. */
  private spans: Span[] = [];

  /**
   * Draws the series (each a column as long as `time`) over the y-range `range`; `trained`
   * shades the time span the readout learned on (null: none), so it is not read as a test.
   */
  set(time: Float64Array, raw: Float64Array, filtered: Float64Array, truth: Float64Array, decision: Float64Array, range: [number, number], trained: [number, number] | null): void {
    this.yRange = range;
    this.spans = trained ? [{ from: trained[0], to: trained[1], color: COLORS.train }] : [];
    this.root.dataset.trainedTo = trained ? String(trained[1]) : '0';
    this.root.dataset.ymax = String(range[1]);
    const data: uPlot.AlignedData = [time, raw, filtered, truth, decision];
    if (!this.plot) {
      this.root.replaceChildren(); // the message of clear(), if any
      const fmt = (_u: uPlot, v: number | null) => (v === null || !Number.isFinite(v) ? '—' : v.toFixed(2));
      this.plot = new uPlot(
        {
          width: Math.max(320, this.root.clientWidth - 8),
          height: 220,
          // The worker's range: a fixed −0.3 … 1.3 clipped the output a fault drives further.
          scales: { x: { time: false }, y: { range: () => this.yRange } },
          plugins: [marks(() => this.spans, () => null)],
          axes: [
            { ...axisInk(), label: 'time (s)', labelSize: 18, size: 36 },
            {
              ...axisInk(),
              label: 'terrain output',
              labelSize: 18,
              size: 70,
              // The three class targets, and whole numbers beyond them when the output goes there.
              splits: () => {
                const [lo, hi] = this.yRange;
                const out = [0, 0.5, 1];
                for (let k = Math.ceil(lo); k <= Math.floor(hi); k++) if (k < 0 || k > 1) out.push(k);
                return out.sort((a, b) => a - b);
              },
              values: (_u, vals) => vals.map((v) => (v === 0 ? 'down 0' : v === 0.5 ? 'flat .5' : v === 1 ? 'up 1' : String(v))),
            },
          ],
          series: [
            { label: 't (s)', value: fmt },
            { label: 'raw', stroke: COLORS.raw, width: 1, value: fmt },
            { label: 'filtered', stroke: COLORS.filtered, width: 2, value: fmt },
            { label: 'true', stroke: COLORS.actual, width: 2, value: fmt },
            { label: 'window decision', stroke: COLORS.decision, width: 2, dash: [6, 4], value: fmt },
          ],
        },
        data,
        this.root,
      );
      new ResizeObserver(() => this.plot?.setSize({ width: Math.max(320, this.root.clientWidth - 8), height: 220 })).observe(this.root);
    } else {
      this.plot.setData(data);
      this.plot.redraw(false, false);
    }
  }

  /** Removes the chart (no terrain readout). */
  clear(message: string): void {
    this.plot?.destroy();
    this.plot = null;
    const p = document.createElement('p');
    p.className = 'help';
    p.textContent = message;
    this.root.replaceChildren(p);
  }

  /** The canvas, for PNG export. */
  canvas(): HTMLCanvasElement | null {
    return this.plot?.ctx.canvas ?? null;
  }
}
