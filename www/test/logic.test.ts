import { describe, expect, it } from 'vitest';
import { pickBuild } from '../src/wasm';
import csvFields from '../../tests/fixtures/csv_fields.json';
import { baselineSummary, choiceSummary, decodeShare, encodeShare, presetConfig, type ShareState, terrainBaselineSummary, csvField, describeFaults, downloadName, faultWindows, fmt, gunzip, legTargets, liveFaults, predictionsCsv, presetInputs, type ChannelOf, type FaultToggles } from '../src/logic';
import type { Channel, Choice, Joint, Leg, Spelling } from '../src/messages';

const canonical = ['FL', 'FR', 'HL', 'HR'].flatMap((l) => ['hip1', 'hip2', 'knee'].map((j) => `${l}_${j}_tau`));

/** What the core's classifier (src/data/legs.rs, tested there) answers for these names. */
const table: Record<string, Channel> = {};
for (const n of canonical) {
  const [leg, joint] = n.split('_');
  table[n] = { leg: leg as Leg, joint: joint as Joint };
}
for (const l of ['FL', 'FR', 'HL', 'HR'] as const) table[`${l}_grf`] = { leg: l, joint: null };
const channelOf: ChannelOf = (n) => table[n] ?? { leg: null, joint: null };

describe('presetInputs', () => {
  it('keeps the paper presets in file order', () => {
    expect(presetInputs(canonical, channelOf, 12)).toHaveLength(12);
    const eight = presetInputs(canonical, channelOf, 8);
    expect(eight).toHaveLength(8);
    expect(eight[0]).toBe('FL_hip2_tau');
    expect(presetInputs(canonical, channelOf, 4)).toEqual(['FL_knee_tau', 'FR_knee_tau', 'HL_knee_tau', 'HR_knee_tau']);
  });
  it('falls back to all candidates when no joint is recognised', () => {
    expect(presetInputs(['a', 'b'], channelOf, 4)).toEqual(['a', 'b']);
  });
});

describe('faultWindows', () => {
  const inputs = presetInputs(canonical, channelOf, 8);
  it('takes the chosen joints of a toggled leg', () => {
    const w = faultWindows(inputs, channelOf, { FR: { joints: ['hip2', 'knee'], kind: 'zero' } }, 10, 20);
    expect(w).toEqual([{ channels: [2, 3], start: 10, end: 20, kind: 'zero', seed: 1 }]);
    expect(faultWindows(inputs, channelOf, { FR: { joints: ['knee'], kind: 'zero' } }, 0, 5)[0]?.channels).toEqual([3]);
  });
  it('gives nothing for untoggled legs', () => {
    expect(faultWindows(inputs, channelOf, { HL: { joints: [], kind: 'zero' } }, 0, 5)).toEqual([]);
  });
  it('gives each leg its own kind, live and in words', () => {
    const toggles: FaultToggles = { FL: { joints: ['knee'], kind: 'frozen' }, HR: { joints: ['hip2', 'knee'], kind: 'noisy' } };
    const w = faultWindows(inputs, channelOf, toggles, 0, 5);
    expect(liveFaults(w, 'zero')).toEqual([[1, 'frozen'], [6, 'noisy'], [7, 'noisy']]);
    expect(describeFaults(toggles)).toBe('FL knee reads frozen; HR hip2 + knee read noisy');
    // In the data's own names: a Unitree log's hind right is RR, its joints thigh and calf.
    const unitree = { legs: ['FL', 'FR', 'RL', 'RR'], joints: ['hip', 'thigh', 'calf'] } as Spelling;
    expect(describeFaults(toggles, unitree)).toBe('FL calf reads frozen; RR thigh + calf read noisy');
  });
});

describe('legTargets', () => {
  it('maps legs to targets by name, then by order', () => {
    expect(legTargets(['FR_grf', 'FL_grf', 'HL_grf', 'HR_grf'], channelOf)).toEqual({ FL: 1, FR: 0, HL: 2, HR: 3 });
    expect(legTargets(['f1', 'f2', 'f3', 'f4'], channelOf)).toEqual({ FL: 0, FR: 1, HL: 2, HR: 3 });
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
      fir: null,
      firLags: 0,
      statics: null,
      terrain: null,
      terrainRange: [-0.3, 1.3],
      scoredFrom: 0,
      warmUp: 0,
      outOfRange: new Uint32Array(0),
      terrainTrained: null,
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
  it("writes each field as the core's csv_field does (tests/fixtures/csv_fields.json)", () => {
    expect(csvFields.length).toBeGreaterThan(10);
    for (const [name = '', field] of csvFields) expect(csvField(name), JSON.stringify(name)).toBe(field);
  });
  it('names a download so that any file system takes it, keeping its extension', () => {
    expect(downloadName('echoleg-predictions', 'go1_flat.csv · run 1', 'csv')).toBe('echoleg-predictions-go1_flat-run1.csv');
    expect(downloadName('echoleg-predictions', 'uphill.csv', 'csv')).toBe('echoleg-predictions-uphill.csv');
    expect(downloadName('echoleg-predictions', 'walk.mcap', 'csv')).toBe('echoleg-predictions-walk.csv');
    expect(downloadName('echoleg-predictions', '../../etc/passwd', 'csv')).toBe('echoleg-predictions-etc_passwd.csv');
    expect(downloadName('echoleg-predictions', 'a<b>:"|?*\\c\u0000.csv', 'csv')).toBe('echoleg-predictions-a_b_c.csv');
    expect(downloadName('echoleg-predictions', '漢字', 'csv')).toBe('echoleg-predictions.csv');
    const long = downloadName('echoleg-predictions', 'x'.repeat(500), 'csv');
    expect(long).toMatch(/^echoleg-predictions-x{80}\.csv$/);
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

describe('baselineSummary', () => {
  const score = (nmse: number, lags: number) => ({ lags, nmse, mse: 0, pearson_r: 0, targets: [] });
  it('lists the fitted baselines with the FIR window, or a dash', () => {
    expect(baselineSummary({ fir: score(0.03125, 10), linear: score(0.12, 1) })).toBe('FIR 0.0313 (10 samples)\nlinear 0.1200');
    expect(baselineSummary({ static_knee: score(0.2, 1) })).toBe('static knee 0.2000');
    expect(baselineSummary({})).toBe('—');
    expect(baselineSummary(undefined)).toBe('—');
  });
});

describe('choiceSummary', () => {
  it('names the kept candidate and every one tried, or nothing when none was chosen', () => {
    const c: Choice = {
      candidates: [
        { leak_rate: 0.3, direct_inputs: false, nmse: 0.05 },
        { leak_rate: 0.6, direct_inputs: true, nmse: 0.04 },
      ],
      chosen: 1,
      rows: 2380,
      fir_nmse: 0.045,
      scheme: 'tails',
      folds: 1,
    };
    expect(choiceSummary({ ...c, scheme: 'leave_one_run_out', folds: 10 })).toMatch(/^Chosen on 2380 validation rows \(leave one run out, 10 folds\): /);
    expect(choiceSummary(c)).toBe('Chosen on 2380 validation rows (the last 20 % of each training log): leak 0.6 + direct inputs (NMSE 0.0400). Tried: leak 0.3 0.0500, leak 0.6 + direct inputs 0.0400. Without a reservoir (FIR baseline): 0.0450.');
    expect(choiceSummary({ ...c, fir_nmse: null })).toMatch(/0\.0400\.$/);
    expect(choiceSummary(null)).toBe('');
    expect(choiceSummary({ ...c, chosen: 5 })).toBe('');
  });
});

describe('terrainBaselineSummary', () => {
  it('lists the fitted terrain baselines as percentages, or nothing', () => {
    expect(terrainBaselineSummary({ fir: 0.96, linear: 0.6 }, ', ')).toBe('FIR 96.0 %, linear 60.0 %');
    expect(terrainBaselineSummary({ linear: 1 }, '\n')).toBe('linear 100.0 %');
    expect(terrainBaselineSummary({}, ', ')).toBe('');
    expect(terrainBaselineSummary(undefined, ', ')).toBe('');
  });
});

describe('encodeShare and decodeShare', () => {
  const keys = ['units', 'leak_rate', 'spectral_radius', 'ridge'];
  it('round-trip every part of the state', () => {
    const s: ShareState = {
      lesson: 'esp',
      fields: { leak_rate: '0.6', spectral_radius: '1.25' },
      method: 'as_given',
      directInputs: true,
      trainFaults: false,
      trainFaultKind: 'frozen',
      inputFilter: '5:1.5',
      inputs: ['FL_hip2_tau', 'FL_knee_tau'],
      faults: { FR: { joints: ['hip2', 'knee'], kind: 'zero' }, HL: { joints: ['knee'], kind: 'noisy' } },
      lessonParams: { esp_sr: '2', beta: '-3' },
    };
    const hash = encodeShare(s);
    expect(hash).toContain('lesson=esp');
    expect(decodeShare(`#${hash}`, keys)).toEqual(s);
  });
  it('drop what they do not know and keep the rest', () => {
    const d = decodeShare('#p.units=50&p.evil=1&method=chaos&f.FR=elbow:zero&f.HL=knee:sideways&f.HR=knee:frozen&tfk=lava', keys);
    expect(d.fields).toEqual({ units: '50' });
    expect(d.method).toBeNull();
    expect(d.trainFaultKind).toBeNull();
    expect(d.faults).toEqual({ HR: { joints: ['knee'], kind: 'frozen' } });
    expect(decodeShare('', keys)).toEqual({ lesson: null, fields: {}, method: null, directInputs: null, trainFaults: null, trainFaultKind: null, inputFilter: null, inputs: null, faults: {}, lessonParams: {} });
    expect(decodeShare('#lp=off', keys).inputFilter).toBe('off');
    expect(decodeShare('#lp=5:<script>', keys).inputFilter).toBeNull();
    expect(decodeShare('#l.esp_sr=2&l.Bad-Key=1', keys).lessonParams).toEqual({ esp_sr: '2' });
  });
});

describe('presetConfig', () => {
  const table1 = {
    config: { reservoir: { units: 100, leak_rate: 0.3, spectral_radius: 0.95 }, readout: { kind: 'rls' }, scaling: 'min_max' },
    options: { method: 'validated', train_with_faults: false },
  } as unknown as Parameters<typeof presetConfig>[1];
  it('builds on Table 1, as given, and leaves Table 1 alone', () => {
    expect(presetConfig('paper', table1).options.method).toBe('as_given');
    expect(presetConfig('unstable', table1).config.reservoir.spectral_radius).toBe(2.5);
    const m = presetConfig('memoryless', table1).config.reservoir;
    expect([m.leak_rate, m.spectral_radius]).toEqual([1, 0.1]);
    expect(presetConfig('faults', table1).options.train_with_faults).toBe(true);
    expect(table1.config.reservoir.spectral_radius).toBe(0.95);
  });
});
