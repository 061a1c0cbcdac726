/**
 * The robot link's scrolling plots: one uPlot a target over the last 10 s, the measured
 * force (where the stream carries it) under the ESN's estimate, the rows with a broken
 * sensor shaded. They draw the columns they are given: no maths here.
 */
import uPlot from 'uplot';
import { COLORS, axisInk } from './palette';
import { marks, type Span } from './marks';

/** The link's plots, one a target. */
export class LinkPlots {
  private plots: uPlot[] = [];
  private spans: Span[] = [];
  /** Whether each plot's leg has its sensors off: only those are shaded. */
  private broken: boolean[] = [];
  private ids: string[] = [];

  /** @param root where the plots go; each gets `data-testid="link-plot-<id>"` */
  constructor(private readonly root: HTMLElement) {}

  /** A plot's width: its grid cell's (two columns, one on a narrow screen). */
  private width(): number {
    const cell = this.root.querySelector<HTMLElement>('.plot');
    return Math.max(240, (cell?.clientWidth ?? this.root.clientWidth) - 4);
  }

  /**
   * Draws the window: `time` (s), each target's estimate and measured force, `titles` and
   * test ids by target, `broken` whether each target's leg has its sensors off now,
   * `faults` the spans (s) where a sensor was broken.
   */
  set(time: Float64Array, estimate: Float64Array[], measured: Float64Array[], titles: string[], ids: string[], broken: boolean[], faults: [number, number][]): void {
    if (ids.join() !== this.ids.join()) this.build(ids, titles);
    this.spans = faults.map(([from, to]) => ({ from, to, color: COLORS.fault }));
    this.broken = broken;
    this.plots.forEach((p, i) => {
      p.setData([time, measured[i] ?? new Float64Array(time.length).fill(NaN), estimate[i] ?? new Float64Array(time.length)]);
      const title = p.root.querySelector('.u-title');
      if (title) title.textContent = titles[i] ?? '';
      (p.root.parentElement ?? p.root).dataset.broken = String(broken[i] ?? false);
    });
  }

  /** Takes the plots away and says why (not connected, no model). */
  clear(message: string): void {
    for (const p of this.plots) p.destroy();
    this.plots = [];
    this.ids = [];
    const note = document.createElement('p');
    note.className = 'empty';
    note.textContent = message;
    this.root.replaceChildren(note);
  }

  private build(ids: string[], titles: string[]): void {
    for (const p of this.plots) p.destroy();
    this.root.replaceChildren();
    this.ids = ids;
    const divs = ids.map((id) => {
      const div = document.createElement('div');
      div.className = 'plot';
      div.dataset.testid = `link-plot-${id}`;
      this.root.append(div);
      return div;
    });
    this.plots = ids.map((id, i) => {
      const div = divs[i]!;
      const value = (_u: uPlot, v: number | null) => (v === null || !Number.isFinite(v) ? '—' : v.toFixed(1));
      const opts: uPlot.Options = {
        title: titles[i] ?? id,
        width: this.width(),
        height: 160,
        scales: { x: { time: false } },
        cursor: { drag: { x: false, y: false } },
        // The series' names only: values under a scrolling cursor-less plot would read "—".
        legend: { show: true, live: false },
        axes: [
          { ...axisInk(), label: 'time (s)', labelSize: 18, size: 36 },
          { ...axisInk(), label: 'GRF (N)', labelSize: 18, size: 48 },
        ],
        series: [
          { label: 't (s)', value: (_u, v) => (v === null ? '—' : v.toFixed(2)) },
          { label: 'measured', stroke: COLORS.actual, width: 3, value },
          { label: 'ESN', stroke: COLORS.predicted, width: 1.5, value },
        ],
        plugins: [marks(() => (this.broken[i] ? this.spans : []), () => null)],
      };
      return new uPlot(opts, [new Float64Array(0), new Float64Array(0), new Float64Array(0)], div);
    });
    new ResizeObserver(() => {
      const w = this.width();
      for (const p of this.plots) if (Math.abs(p.width - w) > 4) p.setSize({ width: w, height: 160 });
    }).observe(this.root);
  }
}
