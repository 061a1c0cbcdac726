/**
 * The Train panel's form as data: each field, the model value it shows, and the text it
 * shows for a configuration. The panel builds its controls from it and the shared link
 * compares against it, so both read the same list.
 */
import type { ReadoutParams, TrainConfig, TrainOptions } from './messages';
import { app } from './store';

/** A field of the Train panel; `help` is its tooltip: what it is and what raising it does. */
export type Field = { key: string; label: string; part: 'reservoir' | 'readout' | 'options' | 'top'; kind: 'number' | 'select'; options?: string[]; step?: string; min?: string; max?: string; help: string };

/** Every field of the form, in its order. */
export const FIELDS: Field[] = [
  { key: 'units', label: 'Units N', part: 'reservoir', kind: 'number', step: '1', min: '1', help: 'Units N: neurons in the reservoir (Table 1: 100). More units, more features for the readout: a better fit, slower training, and overfitting past some size.' },
  { key: 'leak_rate', label: 'Leak rate', part: 'reservoir', kind: 'number', step: '0.05', min: '0.01', max: '1', help: "Leak rate a in eq. 1 (Table 1: 0.3): the share of each step's new tanh state; 1 − a of the old state is kept. Lower = slower, smoother memory; 1 = no leak." },
  { key: 'spectral_radius', label: 'Spectral radius', part: 'reservoir', kind: 'number', step: '0.05', min: '0.01', max: '10', help: 'Spectral radius ρ: W is scaled so its largest |eigenvalue| is ρ (Table 1: 0.95). Higher = longer echoes of past inputs; too high and the state stops depending on the inputs alone (lesson 2).' },
  { key: 'input_scaling', label: 'Input scaling', part: 'reservoir', kind: 'number', step: '0.1', min: '0.01', help: 'Input scaling: W_in is uniform in ± this. Higher drives the tanh units harder (more nonlinear, less memory); lower keeps them near linear.' },
  { key: 'input_connectivity', label: 'Input connectivity', part: 'reservoir', kind: 'number', step: '0.05', min: '0', max: '1', help: "Input connectivity: the share of W_in's entries that are non-zero (Table 1: 20 %)." },
  { key: 'recurrent_connectivity', label: 'Recurrent connectivity', part: 'reservoir', kind: 'number', step: '0.05', min: '0', max: '1', help: "Recurrent connectivity: the share of W's entries that are non-zero (Table 1: 50 %)." },
  { key: 'sparsity_convention', label: 'Density reads as', part: 'reservoir', kind: 'select', options: ['connectivity', 'sparsity'], help: "Whether the two densities above are read as connectivity (the share of non-zero weights, ReservoirPy's convention) or as sparsity (the share of zeros)." },
  { key: 'bias_range', label: 'Bias range (noise bias)', part: 'reservoir', kind: 'number', step: '0.001', min: '0', help: "Bias range: each unit's fixed bias b is uniform in ± this (Table 1's noise bias: 0.001). Larger biases shift the units' operating points." },
  { key: 'state_noise', label: 'State noise', part: 'reservoir', kind: 'number', step: '0.001', min: '0', help: "State noise: uniform noise of this size added to each unit's input every step (a regulariser; 0 by default)." },
  { key: 'washout', label: 'Washout', part: 'reservoir', kind: 'number', step: '1', min: '0', help: 'Washout: samples at the start of each file the readout neither learns nor is scored on, while the state forgets its zero start (Table 1: 100 = 5 s).' },
  { key: 'warm_up', label: 'Warm-up', part: 'top', kind: 'select', options: ['auto', 'washout', 'replay'], help: "Warm-up: how each run starts. washout drops its first Washout samples (Table 1); replay plays the run's opening gait cycle into the reservoir for Washout steps, then learns and scores every sample (a 5 s force-plate trial has no 5 s to spare); auto drops the washout of a run at least four washouts long and replays a shorter one. On the robot and in the live view the reservoir starts from zero either way." },
  { key: 'seed', label: 'Seed', part: 'reservoir', kind: 'number', step: '1', min: '0', help: 'Seed of every random draw (W_in, W, bias, noise): the same seed gives the same model, natively and in the browser.' },
  { key: 'kind', label: 'Readout', part: 'readout', kind: 'select', options: ['rls', 'ridge'], help: "Readout rule: RLS (recursive least squares, the paper's, one pass a sample) or ridge (one solve of the accumulated XᵀX)." },
  { key: 'ridge', label: 'Ridge β', part: 'readout', kind: 'number', step: 'any', min: '0', help: 'Ridge β: the penalty on the squared size of the readout weights. Higher = smaller weights, smoother estimates, more bias (lesson 4).' },
  { key: 'forgetting', label: 'RLS forgetting λ', part: 'readout', kind: 'number', step: '0.001', min: '0.9', max: '1', help: "RLS forgetting factor λ: 1 remembers every sample equally (the paper's); below 1, old samples count less — it tracks change but is noisier." },
  { key: 'delta', label: 'RLS δ (P₀ = δI)', part: 'readout', kind: 'number', step: 'any', min: '0', help: 'RLS δ: the initial inverse-correlation matrix P₀ = δI. Large δ trusts the first samples fully; small δ starts cautious.' },
  { key: 'scaling', label: 'Normalisation', part: 'top', kind: 'select', options: ['min_max', 'z_score'], help: 'How inputs and targets are normalised on the training rows: min–max to 0 … 1, or z-score (mean 0, s.d. 1).' },
  { key: 'split', label: 'Train split', part: 'options', kind: 'number', step: '0.05', min: '0.05', max: '0.95', help: "Train split: the share of each training file's rows the readout learns; the rest is held out and scored." },
];

/** The readout fields each rule has; the other rule's fields are disabled. */
export const RULE_FIELDS: Record<ReadoutParams['kind'], string[]> = { rls: ['forgetting', 'delta'], ridge: ['ridge'] };

/** A readout's parameters with the other rule's fields at the core's defaults, for the form. */
export function readoutView(r: ReadoutParams): Record<string, unknown> {
  const [rls, ridge] = app.readoutDefaults ?? [{}, {}];
  return { ...rls, ...ridge, ...r };
}

/** Each field's text for a configuration, as the form shows it. */
export function fieldTexts(config: TrainConfig, options: TrainOptions): Record<string, string> {
  const src: Record<Field['part'], Record<string, unknown>> = {
    reservoir: { ...config.reservoir },
    readout: readoutView(config.readout),
    options: { ...options },
    top: { ...config },
  };
  return Object.fromEntries(FIELDS.map((f) => [f.key, String(src[f.part]?.[f.key] ?? '')]));
}

