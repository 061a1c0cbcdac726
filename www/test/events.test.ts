import { describe, expect, it } from 'vitest';
import { EventBus } from '../src/events';

type Events = { changed: number; other: string };

describe('EventBus', () => {
  it('runs handlers in the order they subscribed, awaiting one that returns a promise before the next', async () => {
    const bus = new EventBus<Events>();
    const seen: string[] = [];
    bus.on('changed', async (n) => {
      await new Promise((r) => setTimeout(r, 5));
      seen.push(`slow ${n}`);
    });
    bus.on('changed', (n) => void seen.push(`fast ${n}`));
    bus.on('other', (s) => void seen.push(`other ${s}`));
    await bus.publish('changed', 1);
    expect(seen).toEqual(['slow 1', 'fast 1']);
  });

  it('runs synchronous handlers before publish first yields, and publishSync runs all on return', () => {
    const bus = new EventBus<Events>();
    const seen: number[] = [];
    bus.on('changed', (n) => void seen.push(n));
    bus.on('changed', (n) => void seen.push(n * 10));
    void bus.publish('changed', 2);
    expect(seen).toEqual([2, 20]);
    bus.publishSync('changed', 3);
    expect(seen).toEqual([2, 20, 3, 30]);
  });

  it('stops the event at a handler that throws and rejects with its error', async () => {
    const bus = new EventBus<Events>();
    const seen: string[] = [];
    bus.on('other', () => {
      throw new Error('broken view');
    });
    bus.on('other', (s) => void seen.push(s));
    await expect(bus.publish('other', 'x')).rejects.toThrow('broken view');
    expect(seen).toEqual([]);
  });

  it('publishes to nobody when an event has no subscriber', async () => {
    const bus = new EventBus<Events>();
    await expect(bus.publish('changed', 1)).resolves.toBeUndefined();
  });
});
