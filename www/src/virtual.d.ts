declare module 'virtual:echoleg-assets' {
  /** URLs of the two builds of echoleg_bg.wasm (`relaxed` is null in the single-file build, whose strict one is a data: URL). */
  export const wasmUrls: import('./messages').WasmUrls;
  /** URLs of the default dataset's gzip-compressed logs. */
  export const dataUrls: { flat: string; uphill: string; downhill: string };
  /** Starts the ESN worker. */
  export const makeWorker: () => Worker;
  /** Starts a sweep worker (one per core during a hyperparameter sweep). */
  export const makeSweepWorker: () => Worker;
}
