import { describe, expect, it } from 'vitest';
import { faultSpans } from '../src/link-socket';

const cols = (time: number[], flag: number[]): Float64Array[] => [Float64Array.from(time), Float64Array.from(time.map(() => 0)), Float64Array.from(flag)];

describe('faultSpans', () => {
  it('gives each stretch of flagged rows, from its first row to the first row after it', () => {
    expect(faultSpans(cols([0, 0.05, 0.1, 0.15, 0.2, 0.25], [0, 1, 1, 0, 1, 0]))).toEqual([
      [0.05, 0.15],
      [0.2, 0.25],
    ]);
  });

  it('ends a stretch still running one step past the last row', () => {
    const [[from, to]] = faultSpans(cols([1, 1.05, 1.1], [0, 1, 1])) as [[number, number]];
    expect(from).toBe(1.05);
    expect(to).toBeCloseTo(1.15, 12);
  });

  it('gives none for an empty window or one without a broken sensor', () => {
    expect(faultSpans([])).toEqual([]);
    expect(faultSpans(cols([], []))).toEqual([]);
    expect(faultSpans(cols([0, 0.05], [0, 0]))).toEqual([]);
  });
});
