import { describe, expect, it } from 'vitest';
import { pickBuild } from '../src/wasm';
import { csvField, faultWindows, fmt, gunzip, jointOf, legOf, legTargets, predictionsCsv, presetInputs } from '../src/logic';

const canonical = ['FL', 'FR', 'HL', 'HR'].flatMap((l) => ['hip1', 'hip2', 'knee'].map((j) => `${l}_${j}_tau`));

describe('legOf / jointOf', () => {
  it('reads canonical and foreign names', () => {
    expect(legOf('FL_knee_tau')).toBe('FL');
    expect(legOf('front_right_calf_effort')).toBe('FR');
    expect(legOf('RL.thigh.torque')).toBe('HL');
    expect(legOf('rear-right hip')).toBe('HR');
    expect(legOf('base_x')).toBeNull();
    expect(jointOf('FR_calf_tau')).toBe('knee');
    expect(jointOf('FR_thigh_tau')).toBe('hip2');
    expect(jointOf('FR_hip1_tau')).toBe('hip1');
  });
});

describe('presetInputs', () => {
  it('keeps the paper presets in file order', () => {
    expect(presetInputs(canonical, 12)).toHaveLength(12);
    const eight = presetInputs(canonical, 8);
    expect(eight).toHaveLength(8);
    expect(eight[0]).toBe('FL_hip2_tau');
    expect(presetInputs(canonical, 4)).toEqual(['FL_knee_tau', 'FR_knee_tau', 'HL_knee_tau', 'HR_knee_tau']);
  });
  it('falls back to all candidates when no joint is recognised', () => {
    expect(presetInputs(['a', 'b'], 4)).toEqual(['a', 'b']);
  });
});

describe('faultWindows', () => {
  const inputs = presetInputs(canonical, 8);
  it('takes the chosen joints of a toggled leg', () => {
    const w = faultWindows(inputs, { FR: ['hip2', 'knee'] }, 10, 20);
    expect(w).toEqual([{ channels: [2, 3], start: 10, end: 20, mode: { mode: 'dead' } }]);
    expect(faultWindows(inputs, { FR: ['knee'] }, 0, 5)[0]?.channels).toEqual([3]);
  });
  it('gives nothing for untoggled legs', () => {
    expect(faultWindows(inputs, { HL: [] }, 0, 5)).toEqual([]);
  });
});

describe('legTargets', () => {
  it('maps legs to targets by name, then by order', () => {
    expect(legTargets(['FR_grf', 'FL_grf', 'HL_grf', 'HR_grf'])).toEqual({ FL: 1, FR: 0, HL: 2, HR: 3 });
    expect(legTargets(['f1', 'f2', 'f3', 'f4'])).toEqual({ FL: 0, FR: 1, HL: 2, HR: 3 });
  });
});

describe('predictionsCsv and fmt', () => {
  it('writes a header and a row per sample, quoting names', () => {
    const csv = predictionsCsv({
      file: 'x.csv',
      time: Float64Array.from([0, 0.05]),
      targetNames: ['a,b'],
      predicted: [Float64Array.from([1, 2])],
      actual: [Float64Array.from([3, 4])],
      terrain: null,
      scoredFrom: 0,
    });
    expect(csv).toBe('t,"a,b","a,b_predicted"\n0.000,3,1\n0.050,4,2\n');
  });
  it('neutralises names that a spreadsheet would run as formulas', () => {
    expect(csvField('=HYPERLINK("http://x","y")')).toBe(`"'=HYPERLINK(""http://x"",""y"")"`);
    expect(csvField('+1')).toBe("'+1");
    expect(csvField('-2+3')).toBe("'-2+3");
    expect(csvField('@SUM(A1)')).toBe("'@SUM(A1)");
    expect(csvField('FL_grf')).toBe('FL_grf');
  });
  it('formats metrics', () => {
    expect(fmt(0.98765)).toBe('0.988');
    expect(fmt(Number.NaN)).toBe('—');
    expect(fmt(null)).toBe('—');
  });
});

describe('gunzip', () => {
  it('round-trips with CompressionStream', async () => {
    const text = 't,a\n0,1\n';
    const gz = await new Response(new Blob([text]).stream().pipeThrough(new CompressionStream('gzip'))).arrayBuffer();
    expect(new TextDecoder().decode(await gunzip(gz))).toBe(text);
  });
  it('passes through bytes that a server already decompressed', async () => {
    const plain = new TextEncoder().encode('t,a\n').buffer as ArrayBuffer;
    expect(new TextDecoder().decode(await gunzip(plain))).toBe('t,a\n');
  });
});

describe('pickBuild', () => {
  const urls = { strict: 's.wasm', relaxed: 'r.wasm' };
  it('loads the relaxed-SIMD build only where the engine has relaxed SIMD and it ships', () => {
    expect(pickBuild(urls, true)).toEqual({ build: 'relaxed', url: 'r.wasm' });
    expect(pickBuild(urls, false)).toEqual({ build: 'strict', url: 's.wasm' });
    expect(pickBuild({ strict: 's.wasm', relaxed: null }, true)).toEqual({ build: 'strict', url: 's.wasm' });
  });
});
