/**
 * The robot link's socket, in the ESN worker: each frame is handed to the core the moment
 * it arrives (no hop through the page's thread, which draws), each estimate it completes
 * is published back at once where asked, and the page hears ten times a second what the
 * link did. What a frame means is decided in the core (`Session::link_*`).
 */
import type { Workbench } from './wasm';
import type { FaultKindName, LinkEvent, LinkNotice, LinkPlan, LinkUpdate } from './messages';

/** How often the page is told (ms). */
const NOTICE_MS = 100;

/** The stretches (s) of a link window whose last column flags a broken sensor. */
export function faultSpans(window: Float64Array[]): [number, number][] {
  const time = window[0];
  const flag = window[window.length - 1];
  const out: [number, number][] = [];
  if (!time || !flag || window.length < 2 || time.length === 0) return out;
  const step = time.length > 1 ? time[1]! - time[0]! : 0;
  let from: number | null = null;
  flag.forEach((f, i) => {
    if (f > 0 && from === null) from = time[i]!;
    if (f === 0 && from !== null) {
      out.push([from, time[i]!]);
      from = null;
    }
  });
  if (from !== null) out.push([from, time[time.length - 1]! + step]);
  return out;
}

/**
 * Tells the page the link's window, scores and counts; `refused` frames refused by the
 * page's side of the link (counted into the core's), `lastFrame` when the last came (ms).
 */
function report(session: Workbench, refused: number, lastError: string | null, lastFrame: number, notify: (n: LinkNotice) => void, addRefused: boolean): void {
  let update: LinkUpdate;
  let window: Float64Array[];
  try {
    update = session.linkUpdate() as LinkUpdate;
    window = session.linkWindow() as Float64Array[];
  } catch {
    return; // the link was stopped under the feed
  }
  if (addRefused) update.counts.errors += refused;
  notify({ type: 'update', batch: { update, window, faultSpans: faultSpans(window), refused, lastError, quietMs: performance.now() - lastFrame } });
}

/**
 * A serial link's feed: the page reads the port (Web Serial needs its user gesture) and
 * hands each piece of text here, where the core reads its lines as a CSV log's.
 */
export class SerialFeed {
  private refused = 0;
  private lastError: string | null = null;
  private lastFrame = performance.now();
  private readonly timer: ReturnType<typeof setInterval>;

  constructor(
    private readonly session: Workbench,
    private faults: [number, FaultKindName][],
    private readonly notify: (n: LinkNotice) => void,
  ) {
    this.timer = setInterval(() => report(this.session, this.refused, this.lastError, this.lastFrame, this.notify, false), NOTICE_MS);
  }

  /** A piece of the stream, in arrival order. */
  text(chunk: string): void {
    const arrived = performance.now();
    this.lastFrame = arrived;
    try {
      const u = this.session.linkSerial(chunk, this.faults) as LinkUpdate;
      this.refused += u.errors.length;
      this.lastError = u.errors[u.errors.length - 1] ?? this.lastError;
      if (u.rows > 0) this.session.linkLatencies(new Float64Array(u.rows).fill(performance.now() - arrived));
    } catch (e) {
      this.refused++;
      this.lastError = e instanceof Error ? e.message : String(e);
    }
  }

  setFaults(faults: [number, FaultKindName][]): void {
    this.faults = faults;
  }

  /** Ends the feed: a last report, then `closed` with `reason` (none: silently, when replaced). */
  close(reason: string | null): void {
    clearInterval(this.timer);
    if (reason === null) return;
    report(this.session, this.refused, this.lastError, this.lastFrame, this.notify, false);
    this.notify({ type: 'closed', code: 1000, reason });
  }
}

/** One connection to a robot's server for the session's current model. */
export class LinkSocket {
  private readonly ws: WebSocket;
  private faults: [number, FaultKindName][];
  private refused = 0;
  private lastError: string | null = null;
  private lastFrame = performance.now();
  private readonly timer: ReturnType<typeof setInterval>;
  /** Values in a row the core returns: time, the outputs, the measured targets. */
  private readonly width: number;

  constructor(
    private readonly session: Workbench,
    url: string,
    plan: LinkPlan,
    faults: [number, FaultKindName][],
    private readonly notify: (n: LinkNotice) => void,
  ) {
    this.faults = faults;
    this.width = 1 + plan.topics.length + plan.targets.length;
    this.ws = new WebSocket(url, [plan.subprotocol]);
    this.ws.binaryType = 'arraybuffer';
    this.ws.onopen = () => notify({ type: 'opened' });
    this.ws.onmessage = (e: MessageEvent<string | ArrayBuffer>) => this.frame(e.data);
    this.ws.onclose = (e: CloseEvent) => {
      clearInterval(this.timer);
      this.report();
      notify({ type: 'closed', code: e.code, reason: e.reason });
    };
    this.timer = setInterval(() => this.report(), NOTICE_MS);
  }

  private frame(data: string | ArrayBuffer): void {
    const arrived = performance.now();
    this.lastFrame = arrived;
    try {
      if (typeof data === 'string') {
        const event = this.session.linkText(data) as LinkEvent;
        // New channels: subscribe to those echoleg reads.
        const answer = event.kind === 'channels' ? this.session.linkSubscribe() : undefined;
        if (answer) this.ws.send(answer);
        this.notify({ type: 'said', event });
        return;
      }
      const rows = this.session.linkBinary(new Uint8Array(data), this.faults);
      const completed = Math.floor(rows.length / this.width);
      for (const f of this.session.linkOutbox() as Uint8Array[]) this.ws.send(f);
      if (completed > 0) {
        const ms = performance.now() - arrived;
        this.session.linkLatencies(new Float64Array(completed).fill(ms));
      }
    } catch (e) {
      this.refused++;
      this.lastError = e instanceof Error ? e.message : String(e);
    }
  }

  /** Tells the page the window, the scores and the counts. */
  private report(): void {
    report(this.session, this.refused, this.lastError, this.lastFrame, this.notify, true);
  }

  /** The broken sensors applied from the next frame. */
  setFaults(faults: [number, FaultKindName][]): void {
    this.faults = faults;
  }

  /** Sends a text frame to the server (an advertise, an unadvertise). */
  send(frame: string): void {
    if (this.ws.readyState === WebSocket.OPEN) this.ws.send(frame);
  }

  /** Closes the socket (its `closed` notice follows). */
  close(): void {
    this.ws.close(1000, 'echoleg closed the link');
  }
}
