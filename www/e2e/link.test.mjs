// The robot link: the page connects to a Foxglove WebSocket server (Foxglove's own
// `FoxgloveServer` on `ws`, as foxglove_bridge serves a ROS 2 robot) that replays a bag of
// the default data in real time, and estimates, publishes and records as the data arrive.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { once } from 'node:events';
import { join } from 'node:path';
import { writeFileSync } from 'node:fs';
import wsProtocol from '@foxglove/ws-protocol';
import { WebSocketServer } from 'ws';
import { McapStreamReader } from '@mcap/core';
import { CdrReader } from '@foxglove/cdr';
import { pageEnv, open, train, shots, andRedraw } from './harness.mjs';
import { LEGS, tmp, robotBag, logLines } from './helpers.mjs';

const { FoxgloveServer } = wsProtocol;
const env = pageEnv();

/**
 * A bridge on 127.0.0.1 (a free port) serving `bag`'s channels, replaying its messages in
 * real time (by log time) from the first subscription; it takes client messages.
 */
async function bridge(bag) {
  const server = new FoxgloveServer({ name: 'echoleg e2e bridge', capabilities: ['clientPublish'], supportedEncodings: ['cdr'] });
  const wss = new WebSocketServer({ host: '127.0.0.1', port: 0, handleProtocols: (protocols) => server.handleProtocols(protocols) });
  wss.on('connection', (conn, req) => server.handleConnection(conn, `${req.socket.remoteAddress}:${req.socket.remotePort}`));
  await once(wss, 'listening');
  const reader = new McapStreamReader();
  reader.append(bag);
  const schemas = new Map();
  const channels = new Map();
  const messages = [];
  for (let rec; (rec = reader.nextRecord()); ) {
    if (rec.type === 'Schema') schemas.set(rec.id, rec);
    // The summary section repeats the schemas and channels: each is served once.
    else if (rec.type === 'Channel' && !channels.has(rec.id)) {
      const schema = schemas.get(rec.schemaId);
      channels.set(rec.id, server.addChannel({ topic: rec.topic, encoding: rec.messageEncoding, schemaName: schema.name, schema: new TextDecoder().decode(schema.data) }));
    } else if (rec.type === 'Message') messages.push(rec);
  }
  messages.sort((a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : 0));
  const out = { url: `ws://127.0.0.1:${wss.address().port}`, advertised: [], received: [], sent: 0, messages: messages.length, started: null, timer: null };
  server.on('advertise', (c) => out.advertised.push(c));
  server.on('message', (e) => out.received.push({ topic: e.channel.topic, data: new Uint8Array(e.data.buffer, e.data.byteOffset, e.data.byteLength).slice() }));
  server.on('subscribe', () => {
    if (out.timer) return;
    const first = messages[0].logTime;
    out.started = performance.now();
    out.timer = setInterval(() => {
      const due = first + BigInt(Math.floor((performance.now() - out.started) * 1e6));
      while (out.sent < messages.length && messages[out.sent].logTime <= due) {
        const m = messages[out.sent++];
        server.sendMessage(channels.get(m.channelId), m.logTime, m.data);
      }
    }, 2);
  });
  /** Seconds of the bag replayed so far. */
  out.elapsed = () => (out.started === null ? 0 : (performance.now() - out.started) / 1000);
  /** Stops the replay: the server stays up and says nothing, as a stalled robot. */
  out.pause = () => clearInterval(out.timer);
  /** Sends `bytes` as a binary frame to every client, whatever the protocol says. */
  out.raw = (bytes) => {
    for (const c of wss.clients) c.send(Buffer.from(bytes));
  };
  /** Kills the server: every connection cut without a close frame, as a crashed bridge. */
  out.kill = () => {
    clearInterval(out.timer);
    for (const c of wss.clients) c.terminate();
    wss.close();
  };
  return out;
}

/** Waits until the bridge has replayed `s` seconds. */
async function until(b, s) {
  while (b.elapsed() < s) await new Promise((r) => setTimeout(r, 100));
}

test('a model trained on a bag of the robot estimates its live stream, publishes back, records, and survives the bridge dying', async () => {
  const { page, errors } = await open(env.browser, env.url);
  // Train on a bag of the robot (200 s flat, JointState 100 Hz, WrenchStamped 40 Hz) …
  const file = join(tmp, 'robot_walk.mcap');
  writeFileSync(file, await robotBag(4000));
  await andRedraw(page, () => page.getByTestId('file-input').setInputFiles(file));
  await page.waitForFunction(() => /starts dataset 'robot_walk'/.test(document.getElementById('status')?.textContent ?? ''));
  await page.getByRole('button', { name: '8 (Hip2 + Knee)' }).click();
  await page.waitForFunction(() => /Mapping applied/.test(document.getElementById('status')?.textContent ?? ''));
  await train(page);
  const files = await page.locator('#file-list tr > :first-child').allTextContents();
  // … then stream 26 s of the flat log it never saw at the robot's own rates: JointState at
  // 500 Hz, four WrenchStamped at 100 Hz, header stamps.
  const b = await bridge(await robotBag(520, { from: 6000, jointHz: 500, wrenchHz: 100 }));
  await page.getByTestId('link-url').fill(b.url);
  await page.getByTestId('link-connect').click();
  await page.waitForFunction(() => /Connected to echoleg e2e bridge/.test(document.querySelector('[data-testid=link-status]')?.textContent ?? ''), null, { timeout: 10000 }).catch(async (e) => {
    throw new Error(`${e.message}; status: ${await page.getByTestId('link-status').textContent()}; errors ${errors}`);
  });
  // The bag's five topics are read (and subscribed), named as the bag reader names them.
  await page.waitForFunction(() => document.querySelector('[data-testid=link-channels]')?.dataset.read === '5', null, { timeout: 10000 }).catch(async (e) => {
    throw new Error(`${e.message}; channels: ${await page.getByTestId('link-channels').textContent()}; status ${await page.getByTestId('link-status').textContent()}`);
  });
  assert.match(await page.getByTestId('link-channels').textContent(), /\/robot\/joint_states.*sensor_msgs\/msg\/JointState.*yes, subscribed/);
  // Publishing is offered (the bridge has clientPublish) and off until switched on.
  assert.equal(await page.getByTestId('link-publish').isChecked(), false);
  await page.getByTestId('link-publish').check();
  await page.waitForFunction(() => Number(document.querySelector('[data-testid=link-latency]')?.dataset.rows ?? 0) > 0, null, { timeout: 10000 });
  // Record 6 s of what arrives.
  await until(b, 3);
  await page.getByTestId('link-record').click();
  await until(b, 9);
  await page.getByTestId('link-record').click();
  await page.waitForFunction(() => !document.querySelector('[data-testid=link-download]')?.hidden);
  assert.equal(await page.getByTestId('link-download').getAttribute('download'), 'robot-link-1.csv');
  // The messages themselves as a bag (6 s of 900 messages a second).
  assert.equal(await page.getByTestId('link-download-mcap').getAttribute('download'), 'robot-link-1.mcap');
  assert.ok(Number(await page.getByTestId('link-download-mcap').getAttribute('data-bytes')) > 200_000);
  // After 20 s the last 10 s are scored: the estimate follows the measured force.
  await until(b, 21);
  const r = {};
  const rmse = {};
  for (const leg of LEGS) {
    r[leg] = Number(await page.getByTestId(`link-r-${leg}`).textContent());
    rmse[leg] = Number(await page.getByTestId(`link-rmse-${leg}`).textContent());
  }
  const latency = page.getByTestId('link-latency');
  const p50 = Number(await latency.getAttribute('data-p50-ms'));
  const p99 = Number(await latency.getAttribute('data-p99-ms'));
  console.log(`link: R ${JSON.stringify(r)}, RMSE (N) ${JSON.stringify(rmse)}, latency p50 ${p50} ms, p99 ${p99} ms; ${await latency.textContent()}`);
  for (const leg of LEGS) assert.ok(r[leg] >= 0.9, `${leg}: live R ${r[leg]} over the last 10 s`);
  assert.ok(p99 <= 20, `p99 latency ${p99} ms`);
  assert.match(await latency.textContent(), /0 late .* 0 samples dropped, 0 frames refused/);
  // Each estimate came back to the bridge as a WrenchStamped on /echoleg/<leg>/grf.
  assert.deepEqual(b.advertised.map((c) => c.topic).sort(), LEGS.map((l) => `/echoleg/${l}/grf`).sort());
  assert.ok(b.advertised.every((c) => c.encoding === 'cdr' && c.schemaName === 'geometry_msgs/msg/WrenchStamped'));
  const fr = b.received.filter((m) => m.topic === '/echoleg/FR/grf');
  assert.ok(fr.length > 300, `${fr.length} FR estimates published`);
  const msg = new CdrReader(fr[fr.length - 1].data);
  const sec = msg.int32();
  msg.uint32();
  assert.equal(msg.string(), 'FR_foot');
  const force = [msg.float64(), msg.float64(), msg.float64()];
  assert.ok(sec > 1_734_000_000, `stamped on the robot's clock (${sec} s)`);
  assert.deepEqual(force.slice(0, 2), [0, 0]);
  assert.ok(force[2] > -20 && force[2] < 300, `force.z ${force[2]} N`);
  await page.screenshot({ path: join(shots, 'link.png'), fullPage: true });
  // FR's sensors off mid-stream: the plot says so and shades the rows since.
  await page.getByTestId('fault-FR').click();
  await page.waitForFunction(() => document.querySelector('[data-testid=link-plot-FR]')?.dataset.broken === 'true', null, { timeout: 5000 }).catch(async (e) => {
    throw new Error(`${e.message}; status ${await page.getByTestId('link-status').textContent()}; plots ${await page.getByTestId('link-plots').innerHTML()}`.slice(0, 2000));
  });
  assert.match(await page.getByTestId('link-plot-FR').textContent(), /sensors off/);
  assert.match(await page.getByTestId('link-scores').textContent(), /FR ⚠ sensors read zero/);
  await page.getByTestId('link-plots').screenshot({ path: join(shots, 'link-fault.png') });
  // The robot stalls: the status says how long it has been quiet.
  b.pause();
  await page.waitForFunction(() => /has sent nothing for [2-9] s/.test(document.querySelector('[data-testid=link-status]')?.textContent ?? ''), null, { timeout: 8000 });
  // Hostile frames: an unknown opcode and a truncated message are refused by name, and the
  // link goes on.
  b.raw([0x09, 1, 2, 3]);
  b.raw([0x01, 1, 0]);
  await page.waitForFunction(() => /2 frames refused, the last: .*shorter than its 13-byte header/.test(document.querySelector('[data-testid=link-status]')?.textContent ?? ''), null, { timeout: 5000 });
  assert.equal(await page.getByTestId('link-status').getAttribute('data-state'), 'connected');
  // The bridge dies: the status says closed, the files and the model stay.
  b.kill();
  await page.waitForFunction(() => document.querySelector('[data-testid=link-status]')?.dataset.state === 'closed', null, { timeout: 10000 });
  assert.match(await page.getByTestId('link-status').textContent(), /^Closed: ws:\/\/127\.0\.0\.1:\d+\/, .*Your files and model are as they were/);
  assert.deepEqual(await page.locator('#file-list tr > :first-child').allTextContents(), files);
  assert.equal(await page.getByTestId('link-connect').textContent(), 'Connect');
  assert.equal(await page.getByTestId('link-connect').isEnabled(), true);
  assert.ok(Number(await page.getByTestId('metric-r-FL').textContent()) > 0.9, 'the model still scores its test rows');
  // What was recorded loads as a log of the model's columns.
  await andRedraw(page, () => page.getByTestId('link-add').click());
  await page.waitForFunction(() => /robot-link-1\.csv/.test(document.getElementById('file-list')?.textContent ?? ''));
  const rows = Number(await page.locator('#file-list tr > :nth-child(2)').first().textContent());
  assert.ok(rows >= 100 && rows <= 130, `${rows} rows recorded in 6 s at 20 Hz`);
  assert.deepEqual(errors, []);
  await page.close();
});

test("a microcontroller's CSV lines over Web Serial are estimated as a log's rows", async () => {
  const page = await env.browser.newPage({ viewport: { width: 1366, height: 768 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  // A fake port (Playwright's init script): the shipped uphill log's header and first 25 s,
  // 256 bytes every 10 ms, lines cut anywhere, then the port closes.
  const text = logLines('uphill').slice(0, 501).join('\n') + '\n';
  await page.addInitScript((text) => {
    const bytes = new TextEncoder().encode(text);
    const port = {
      open: async () => undefined,
      close: async () => undefined,
      readable: null,
    };
    Object.defineProperty(navigator, 'serial', {
      configurable: true,
      value: {
        requestPort: async () => {
          let at = 0;
          port.readable = new ReadableStream({
            start(c) {
              const id = setInterval(() => {
                c.enqueue(bytes.slice(at, at + 256));
                at += 256;
                if (at >= bytes.length) {
                  clearInterval(id);
                  c.close();
                }
              }, 10);
            },
          });
          return port;
        },
      },
    });
  }, text);
  await page.goto(env.url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  await train(page);
  assert.equal(await page.locator('#link-serial-row').isHidden(), false, 'offered where navigator.serial is');
  await page.getByTestId('link-serial').click();
  await page.waitForFunction(() => /^Closed: the serial port \(115200 baud\), the port closed/.test(document.querySelector('[data-testid=link-status]')?.textContent ?? ''), null, { timeout: 30000 });
  const rows = Number(await page.getByTestId('link-latency').getAttribute('data-rows'));
  assert.ok(rows >= 499, `${rows} rows of 500`);
  for (const leg of LEGS) {
    const r = Number(await page.getByTestId(`link-r-${leg}`).textContent());
    assert.ok(r >= 0.9, `${leg}: R ${r} over the last 10 s of the serial stream`);
  }
  assert.match(await page.getByTestId('link-latency').textContent(), /0 frames refused/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('before any model the link records the robot as a bag that loads to train the first one', async () => {
  const { page, errors } = await open(env.browser, env.url);
  // The page has the default data but no model yet: Connect still works, to record.
  assert.equal(await page.getByTestId('link-connect').isEnabled(), true);
  const b = await bridge(await robotBag(200, { from: 9000, jointHz: 500, wrenchHz: 100 }));
  await page.getByTestId('link-url').fill(b.url);
  await page.getByTestId('link-connect').click();
  await page.waitForFunction(() => /No model yet: Record the stream/.test(document.querySelector('[data-testid=link-status]')?.textContent ?? ''), null, { timeout: 10000 });
  assert.equal(await page.getByTestId('link-publish').isDisabled(), true, 'nothing to publish without a model');
  await until(b, 0.5);
  await page.getByTestId('link-record').click();
  await until(b, 6);
  await page.getByTestId('link-record').click();
  await page.waitForFunction(() => !document.querySelector('[data-testid=link-download-mcap]')?.hidden);
  assert.equal(await page.getByTestId('link-download').isHidden(), true, 'no CSV of a model’s columns');
  assert.equal(await page.getByTestId('link-download-mcap').getAttribute('download'), 'robot-link-1.mcap');
  b.kill();
  await page.waitForFunction(() => document.querySelector('[data-testid=link-status]')?.dataset.state === 'closed', null, { timeout: 10000 });
  // The bag loads as the robot's own: a dataset of its columns, mapped from its header.
  await andRedraw(page, () => page.getByTestId('link-add').click());
  await page.waitForFunction(() => /robot-link-1\.mcap/.test(document.getElementById('file-list')?.textContent ?? ''), null, { timeout: 20000 });
  assert.match(await page.locator('#map-targets').inputValue(), /robot_fl_foot_wrench_fz/);
  assert.deepEqual(errors, []);
  await page.close();
});
