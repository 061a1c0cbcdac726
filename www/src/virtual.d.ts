declare module 'virtual:echoleg-assets' {
  /** URL of echoleg_bg.wasm (a data: URL in the single-file build). */
  export const wasmUrl: string;
  /** URLs of the default dataset's gzip-compressed logs. */
  export const dataUrls: { flat: string; uphill: string; downhill: string };
  /** Starts the ESN worker. */
  export const makeWorker: () => Worker;
}
