/**
 * The robot link: the worker connects to a robot's Foxglove WebSocket server (ROS 2's
 * `foxglove_bridge`) at the URL typed here, the core reads each frame as a bag's channel
 * and steps the trained model on it (docs/live.md, `link-socket.ts`), and this panel shows
 * what the worker reports: the estimate against the measured force, the live scores, the
 * latency, and what the link did.
 */
import { LEGS, fmt, legLabel, legTargets } from '../logic';
import { LinkPlots } from '../plots/link-plot';
import type { ChannelInfo, LinkBatch, LinkEvent, LinkNotice, LinkPlan, Snapshot } from '../messages';
import { app, brokenInputs, channelOf, client, on, publish, send } from '../store';
import { $, type CellLike, table } from '../ui';

/** What the panel knows of the link. */
interface LinkState {
  /** A socket is open or opening in the worker. */
  open: boolean;
  url: string;
  plan: LinkPlan | null;
  server: string | null;
  canPublish: boolean;
  recording: boolean;
  /** Why the link is closing, when the page closed it. */
  closing: string | null;
  recordings: number;
  /** The last recording, until it is loaded. */
  recorded: File | null;
}

const link: LinkState = { open: false, url: '', plan: null, server: null, canPublish: false, recording: false, closing: null, recordings: 0, recorded: null };

/** A server that has sent nothing for this long (ms) is said to be quiet. */
const QUIET_MS = 2000;

const plots = new LinkPlots($('link-plots'));

function say(text: string, state: 'idle' | 'connecting' | 'connected' | 'closed'): void {
  const el = $('link-status');
  el.textContent = text;
  el.dataset.state = state;
}

/** What the status adds while the link runs without a model. */
function noModel(): string {
  return link.plan && link.plan.inputs.length === 0 ? ' No model yet: Record the stream, load its bag as a file and train on it, then connect again to estimate.' : '';
}

function connected(): boolean {
  return link.open;
}

/** Connects to the URL in the field, for the current model. */
async function connect(): Promise<void> {
  const url = $('link-url', HTMLInputElement).value.trim();
  let parsed: URL;
  try {
    parsed = new URL(url);
  } catch {
    say(`'${url}' is not a URL: type the robot's server as ws://host:port (foxglove_bridge listens on 8765).`, 'idle');
    return;
  }
  if (parsed.protocol !== 'ws:' && parsed.protocol !== 'wss:') {
    say(`'${url}' is not a WebSocket URL: it must start with ws:// or wss://.`, 'idle');
    return;
  }
  Object.assign(link, { open: true, url: parsed.href, server: null, canPublish: false, closing: null });
  say(`Connecting to ${parsed.href}…`, 'connecting');
  renderControls();
  try {
    link.plan = await send({ kind: 'linkConnect', url: parsed.href, faults: brokenInputs() });
  } catch (e) {
    link.open = false;
    say(`Could not connect to ${parsed.href}: ${e instanceof Error ? e.message : String(e)}`, 'closed');
    renderControls();
    return;
  }
  plots.clear(link.plan.inputs.length > 0 ? 'Waiting for the robot’s first messages…' : 'No model yet: nothing is estimated, but Record keeps the robot’s messages as a bag to train on.');
}

/** The few members of Web Serial (navigator.serial) the link uses. */
interface SerialPortLike {
  open(options: { baudRate: number }): Promise<void>;
  close(): Promise<void>;
  readonly readable: ReadableStream<Uint8Array> | null;
}
interface SerialLike {
  requestPort(): Promise<SerialPortLike>;
}

/** The browser's Web Serial, where it has one. */
function webSerial(): SerialLike | null {
  return (navigator as unknown as { serial?: SerialLike }).serial ?? null;
}

/** The serial port being read, while a serial link runs. */
let serialPort: { port: SerialPortLike; reader: ReadableStreamDefaultReader<Uint8Array> } | null = null;

/** Reads a serial port the user picks: its CSV lines go to the core as a log's lines do. */
async function connectSerial(): Promise<void> {
  const serial = webSerial();
  if (!serial) return;
  let port: SerialPortLike;
  try {
    port = await serial.requestPort();
  } catch {
    say('No serial port was chosen.', 'idle');
    return;
  }
  const baud = Number($('link-baud', HTMLSelectElement).value);
  try {
    await port.open({ baudRate: baud });
  } catch (e) {
    say(`Could not open the serial port: ${e instanceof Error ? e.message : String(e)}`, 'closed');
    return;
  }
  const name = `the serial port (${baud} baud)`;
  Object.assign(link, { open: true, url: name, server: name, canPublish: false, closing: null });
  try {
    link.plan = await send({ kind: 'serialStart', name: 'serial port', faults: brokenInputs() });
  } catch (e) {
    link.open = false;
    await port.close().catch(() => undefined);
    say(`Could not start the link: ${e instanceof Error ? e.message : String(e)}`, 'closed');
    renderControls();
    return;
  }
  say(`Connected to ${name}: a CSV header line, then rows named as the model's columns.`, 'connected');
  renderControls();
  plots.clear('Waiting for the first rows…');
  const readable = port.readable;
  let reason = 'the port closed';
  if (readable) {
    const reader = readable.getReader();
    serialPort = { port, reader };
    const decoder = new TextDecoder();
    try {
      for (;;) {
        const { value, done } = await reader.read();
        if (done) break;
        if (value) await send({ kind: 'serialText', text: decoder.decode(value, { stream: true }) });
      }
    } catch (e) {
      reason = `the port failed: ${e instanceof Error ? e.message : String(e)}`;
    } finally {
      reader.releaseLock();
      serialPort = null;
    }
  }
  await port.close().catch(() => undefined);
  await send({ kind: 'serialEnd', reason: link.closing ?? reason }).catch(() => closed(1000, reason));
}

/** What the worker's socket heard. */
function notice(n: LinkNotice): void {
  if (n.type === 'opened') say(`Connected to ${link.url}; waiting for the server to introduce itself…`, 'connecting');
  else if (n.type === 'said') said(n.event);
  else if (n.type === 'update') updated(n.batch);
  else void closed(n.code, n.reason);
}

/** The socket closed (the server went away, or the page closed it): the model and files stay. */
async function closed(code: number, reason: string): Promise<void> {
  const why = link.closing ?? (reason ? `${reason} (code ${code})` : code === 1006 ? 'the connection failed or was lost (code 1006)' : `code ${code}`);
  link.closing = null;
  if (link.recording) await stopRecording();
  await send({ kind: 'linkStop' }).catch(() => undefined);
  link.open = false;
  say(`Closed: ${link.url}, ${why}. Your files and model are as they were; press Connect to try again.`, 'closed');
  link.server = null;
  link.canPublish = false;
  renderControls();
}

/** Closes the socket, saying `why`. */
function disconnect(why: string): void {
  if (!link.open) return;
  link.closing = why;
  if (serialPort) {
    // The read loop ends, then says so to the worker.
    void serialPort.reader.cancel().catch(() => undefined);
    return;
  }
  // A worker rebuilt after a crash has no socket: no notice will come, so it is closed here.
  void send({ kind: 'linkDisconnect' })
    .catch(() => false)
    .then((open) => (open ? undefined : closed(1000, '')));
}

function said(ev: LinkEvent): void {
  if (ev.kind === 'serverInfo') {
    link.server = ev.name;
    link.canPublish = ev.publish;
    say(`Connected to ${ev.name}${ev.publish ? ' (it takes client messages: the estimates can be published back)' : ''}.${noModel()}`, 'connected');
    renderControls();
  } else if (ev.kind === 'channels') renderChannels(ev.channels);
  else if (ev.kind === 'status' && ev.level > 0) say(`${link.server ?? 'The server'} says (${ev.level === 1 ? 'warning' : 'error'}): ${ev.message}`, 'connected');
}

function updated(b: LinkBatch): void {
  if (!link.open) return;
  const server = link.server ?? link.url;
  if (b.refused > 0) say(`Connected to ${server}; ${b.refused} frame${b.refused === 1 ? '' : 's'} refused, the last: ${b.lastError ?? ''}`, 'connected');
  else if (b.quietMs > QUIET_MS && link.server !== null) say(`Connected to ${server}, but it has sent nothing for ${(b.quietMs / 1000).toFixed(0)} s: is the robot publishing?`, 'connected');
  else if (link.server !== null) say(`Connected to ${server}${link.canPublish ? ' (it takes client messages: the estimates can be published back)' : ''}.${noModel()}`, 'connected');
  renderUpdate(b);
  drawWindow(b);
}

function renderChannels(channels: ChannelInfo[]): void {
  const head: CellLike[] = ['Topic', 'Type', 'Read'];
  const rows: CellLike[][] = channels.map((c) => [c.topic, c.schema_name, { text: c.unread === undefined ? 'yes, subscribed' : `no: ${c.unread}`, className: c.unread === undefined ? '' : 'baseline' }]);
  table($('link-channels'), head, rows);
  $('link-channels').dataset.read = String(channels.filter((c) => c.unread === undefined).length);
}

function renderUpdate(r: LinkBatch): void {
  const u = r.update;
  const plan = link.plan;
  if (!plan) return;
  const idx = legTargets(plan.targets, channelOf);
  const rows: CellLike[][] = [];
  for (const leg of LEGS) {
    const k = idx[leg];
    if (k < 0) continue;
    const s = u.scores[k];
    const broken = app.toggles[leg];
    rows.push([
      { text: `${legLabel(leg, app.snap?.spelling)}${broken ? ` ⚠ sensors read ${broken.kind}` : ''}`, scope: 'row' },
      { text: fmt(s?.r, 3), testid: `link-r-${leg}` },
      { text: fmt(s?.rmse, 1), testid: `link-rmse-${leg}` },
      { text: String(s?.samples ?? 0) },
      { text: fmt(u.last?.[1 + k], 1) },
      { text: fmt(u.last ? u.last[u.last.length - plan.targets.length + k] : null, 1) },
    ]);
  }
  table($('link-scores'), ['Leg', { text: 'R', title: `Pearson's r of the ESN's estimate and the measured force over the last ${plan.window_seconds} s` }, { text: 'RMSE (N)', title: `Over the last ${plan.window_seconds} s` }, { text: 'rows', title: 'Rows with a measured force in the window' }, 'ESN now (N)', 'measured now (N)'], rows);
  const lat = $('link-latency');
  const c = u.counts;
  const counts = `${c.rows} rows estimated, ${c.late_rows} late (an input held), ${c.dropped} samples dropped, ${c.errors} frames refused, ${c.published} messages published.`;
  if (u.latency) {
    lat.dataset.p50Ms = u.latency.p50_ms.toFixed(2);
    lat.dataset.p99Ms = u.latency.p99_ms.toFixed(2);
    lat.textContent = `Latency from a message's arrival to its estimate: p50 ${u.latency.p50_ms.toFixed(1)} ms, p99 ${u.latency.p99_ms.toFixed(1)} ms, max ${u.latency.max_ms.toFixed(1)} ms (last ${u.latency.rows} rows). ${counts}`;
  } else lat.textContent = counts;
  lat.dataset.rows = String(c.rows);
  if (u.recorded !== null) $('link-record').textContent = `■ Stop recording (${u.recorded} rows)`;
}

function drawWindow(r: LinkBatch): void {
  const plan = link.plan;
  const w = r.window;
  if (!plan || w.length === 0) return;
  // Columns: time, the outputs (targets, then the terrain's if trained), the measured targets, the fault flag.
  const outputs = w.length - 2 - plan.targets.length;
  const idx = legTargets(plan.targets, channelOf);
  const order = LEGS.filter((l) => idx[l] >= 0);
  const ks = order.length > 0 ? order.map((l) => idx[l]) : plan.targets.map((_, k) => k);
  const ids = order.length > 0 ? order : plan.targets.map((_, k) => `target-${k}`);
  const titles = ks.map((k, i) => {
    const leg = order[i];
    const name = leg ? legLabel(leg, app.snap?.spelling) : (plan.targets[k] ?? '');
    return `${name}${leg && app.toggles[leg] ? ' — sensors off' : ''}`;
  });
  const none = new Float64Array(0);
  plots.set(
    w[0] ?? none,
    ks.map((k) => w[1 + k] ?? none),
    ks.map((k) => w[1 + outputs + k] ?? none),
    titles,
    ids,
    ks.map((_, i) => Boolean(order[i] && app.toggles[order[i]!])),
    r.faultSpans,
  );
}

async function startRecording(): Promise<void> {
  try {
    await send({ kind: 'linkRecord' });
  } catch (e) {
    say(`Could not record: ${e instanceof Error ? e.message : String(e)}`, 'connected');
    return;
  }
  link.recording = true;
  $('link-record').textContent = '■ Stop recording';
}

/** Ends the recording: its rows as a CSV log to download, or to load as a file (Load as a file). */
async function stopRecording(): Promise<void> {
  link.recording = false;
  $('link-record').textContent = '● Record';
  // A Foxglove link's messages as a bag (a serial link has lines, not messages), and the
  // model's columns as CSV where there is a model.
  const mcap = link.url.startsWith('ws') ? await send({ kind: 'linkRecordingMcap' }).catch(() => null) : null;
  const csv = link.plan && link.plan.inputs.length > 0 ? await send({ kind: 'linkRecording' }).catch(() => null) : null;
  if (csv === null && mcap === null) {
    say('The recording could not be kept.', 'connected');
    return;
  }
  const n = ++link.recordings;
  const show = (id: string, file: File | null, what: string): void => {
    const a = $(id, HTMLAnchorElement);
    if (a.href) URL.revokeObjectURL(a.href);
    a.hidden = file === null;
    if (!file) return;
    a.href = URL.createObjectURL(file);
    a.download = file.name;
    a.textContent = `Download ${file.name} (${what}, ${(file.size / 1024).toFixed(0)} KB)`;
    a.dataset.bytes = String(file.size);
  };
  const csvFile = csv === null ? null : new File([csv], `robot-link-${n}.csv`, { type: 'text/csv' });
  const bagFile = mcap === null ? null : new File([mcap], `robot-link-${n}.mcap`, { type: 'application/octet-stream' });
  show('link-download', csvFile, "the model's columns");
  show('link-download-mcap', bagFile, 'the messages');
  // The CSV where there is one (it trains on the model's columns); else the bag, whose
  // columns are all of the robot's: the first model's training data.
  link.recorded = csvFile ?? bagFile;
  const add = $('link-add', HTMLButtonElement);
  add.hidden = false;
  add.textContent = `Load ${link.recorded?.name ?? ''} as a file`;
}

async function togglePublish(on: boolean): Promise<void> {
  try {
    await send({ kind: 'linkPublish', on });
  } catch (e) {
    $('link-publish', HTMLInputElement).checked = false;
    say(`Cannot publish: ${e instanceof Error ? e.message : String(e)}`, 'connected');
  }
}

function renderControls(): void {
  const trained = app.snap?.inputNames != null;
  const b = $('link-connect', HTMLButtonElement);
  b.textContent = connected() ? 'Disconnect' : 'Connect';
  b.disabled = false;
  b.title = !trained && !connected() ? 'No model yet: the link reads and records the robot, to train the first model on; train (or import) one to estimate' : '';
  const pub = $('link-publish', HTMLInputElement);
  pub.disabled = !connected() || !link.canPublish || noModel() !== '';
  if (!connected()) pub.checked = false;
  pub.title = connected() && !link.canPublish ? 'The server does not take client messages (no clientPublish capability)' : '';
  $('link-record', HTMLButtonElement).disabled = !connected();
  $('link-serial-row').hidden = webSerial() === null;
  const serial = $('link-serial', HTMLButtonElement);
  serial.disabled = connected() || !trained;
  serial.title = !trained ? 'Train a model (or import one) first: the link estimates with it' : 'A microcontroller that prints CSV lines (a header line, then rows, named as the model\'s columns) over USB serial';
  if (!connected()) $('link-record').textContent = '● Record';
}

/** Connects the panel's controls. */
export function wireLink(): void {
  client.onNotice = notice;
  // The broken sensors apply to the link from its next frame.
  on('model', (cause) => {
    if (cause === 'faults' && link.open) void send({ kind: 'linkFaults', faults: brokenInputs() }).catch(() => undefined);
  });
  $('link-connect').onclick = () => (connected() ? disconnect('closed by you') : void connect());
  $('link-serial').onclick = () => void connectSerial();
  $('link-publish', HTMLInputElement).onchange = (e) => {
    if (e.target instanceof HTMLInputElement) void togglePublish(e.target.checked);
  };
  $('link-record').onclick = () => void (link.recording ? stopRecording() : startRecording());
  // Its columns are the model's, not the robot's whole stream: it starts a dataset of its
  // own, which ends a running link (the link runs the model it started with).
  $('link-add').onclick = () => {
    const f = link.recorded;
    if (!f) return;
    link.recorded = null;
    $('link-add').hidden = true;
    void publish('addFiles', [f]);
  };
  // The link runs the model it started with: a new one (or a rebuilt worker) ends it.
  on('leaving', () => disconnect('the model changed (a new model, dataset or worker): connect again to estimate with it'));
  on('redraw', (s: Snapshot) => {
    renderControls();
    if (!connected() && link.plan === null) plots.clear(s.inputNames ? 'Connect to a robot to see its estimate here.' : 'Connect to a robot: with a model its estimate is drawn here; without one, record it to train the first model on.');
  });
}
