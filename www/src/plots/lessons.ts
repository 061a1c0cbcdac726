/**
 * The lessons' charts: uPlot lines on linear or log axes, with an optional vertical marker,
 * and bars for readout weights. They draw the columns they are given: no maths here.
 */
import uPlot from 'uplot';
import { COLORS, axisInk } from './palette';
import { marks } from './marks';

/** One line of a {@link LinePlot}. */
export interface Line {
  label: string;
  stroke: string;
  width?: number;
  dash?: number[];
}

/** How a {@link LinePlot} looks. */
export interface LineOptions {
  xLabel: string;
  yLabel: string;
  logX?: boolean;
  logY?: boolean;
  /** A fixed y-range (log axes: the decades shown), or the data's. */
  yRange?: [number, number];
  height?: number;
  lines: Line[];
}

const fmt = (_u: uPlot, v: number | null): string => (v === null || !Number.isFinite(v) ? '—' : Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-2 && v !== 0) ? v.toExponential(2) : v.toFixed(3));

/** A line chart whose columns are replaced by {@link LinePlot.set}. */
export class LinePlot {
  private plot: uPlot | null = null;
  private markerAt: number | null = null;

  constructor(
    private readonly root: HTMLElement,
    private readonly options: LineOptions,
  ) {}

  private width(): number {
    return Math.max(300, this.root.clientWidth - 8);
  }

  private observer: ResizeObserver | null = null;
  /** An x-range to shade (a fault window), or null. */
  private shaded: [number, number] | null = null;

  /**
   * Draws `ys` (each as long as `x`) and a vertical marker at x = `marker` when given.
   * `labels` renames the lines (the chart is rebuilt when they change).
   */
  set(x: Float64Array, ys: Float64Array[], marker: number | null = null, labels: string[] | null = null, shade: [number, number] | null = null): void {
    this.markerAt = marker;
    this.shaded = shade;
    const data: uPlot.AlignedData = [x, ...ys];
    if (labels && labels.some((l, i) => l !== this.options.lines[i]?.label)) {
      this.options.lines.forEach((l, i) => (l.label = labels[i] ?? l.label));
      this.plot?.destroy();
      this.plot = null;
    }
    if (this.plot) {
      this.plot.setData(data);
      return;
    }
    const o = this.options;
    const height = o.height ?? 240;
    this.plot = new uPlot(
      {
        width: this.width(),
        height,
        scales: {
          x: { time: false, ...(o.logX ? { distr: 3, log: 10 } : {}) },
          y: { ...(o.logY ? { distr: 3, log: 10 } : {}), ...(o.yRange ? { range: (): [number, number] => o.yRange ?? [0, 1] } : {}) },
        },
        axes: [
          { ...axisInk(), label: o.xLabel, labelSize: 18, size: 40, ...(o.logX ? { space: 44, values: (_u: uPlot, v: number[]) => v.map((t) => (t === null ? '' : t.toExponential(0))) } : {}) },
          // Log axes: a tick every other decade at most, so that eight decades stay readable.
          { ...axisInk(), label: o.yLabel, labelSize: 18, size: 64, ...(o.logY ? { space: 24, values: (_u: uPlot, v: number[]) => v.map((t) => (t === null ? '' : t.toExponential(0))) } : {}) },
        ],
        series: [{ label: o.xLabel, value: fmt }, ...o.lines.map((l) => ({ label: l.label, stroke: l.stroke, width: l.width ?? 2, dash: l.dash, value: fmt, points: { show: false } }))],
        plugins: [
          marks(
            () => (this.shaded ? [{ from: this.shaded[0], to: this.shaded[1], color: COLORS.fault }] : []),
            () => this.markerAt,
          ),
        ],
      },
      data,
      this.root,
    );
    this.observer ??= new ResizeObserver(() => this.plot?.setSize({ width: this.width(), height }));
    this.observer.observe(this.root);
  }
}

/** Bars over a feature index, one chart: the weights of one readout output. */
export class BarPlot {
  private plot: uPlot | null = null;

  constructor(
    private readonly root: HTMLElement,
    private readonly title: string,
    private readonly yLabel: string,
  ) {}

  private width(): number {
    return Math.max(160, this.root.clientWidth - 8);
  }

  /** Draws one bar per value of `y` at x = `x`, over the y-range `range`. */
  set(x: Float64Array, y: Float64Array, range: [number, number]): void {
    const data: uPlot.AlignedData = [x, y];
    this.range = range;
    if (this.plot) {
      this.plot.setData(data);
      return;
    }
    const bars = uPlot.paths.bars?.({ size: [0.8, 8] });
    this.plot = new uPlot(
      {
        title: this.title,
        width: this.width(),
        height: 170,
        scales: { x: { time: false }, y: { range: () => this.range } },
        axes: [
          { ...axisInk(), label: 'feature (unit)', labelSize: 16, size: 34 },
          { ...axisInk(), label: this.yLabel, labelSize: 16, size: 56, splits: () => [this.range[0], this.range[0] / 2, 0, this.range[1] / 2, this.range[1]], values: (_u, v) => v.map((t) => t.toPrecision(2)) },
        ],
        legend: { show: false },
        series: [{}, { label: this.title, stroke: COLORS.predicted, fill: COLORS.predicted, width: 0, paths: bars, points: { show: false } }],
      },
      data,
      this.root,
    );
    new ResizeObserver(() => this.plot?.setSize({ width: this.width(), height: 170 })).observe(this.root);
  }

  private range: [number, number] = [-1, 1];
}
