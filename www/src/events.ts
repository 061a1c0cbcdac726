/**
 * A typed event bus: the store's one way for a change to reach every view of it. `E` maps
 * each event's name to what it carries. Kept free of the DOM so vitest can check it.
 */

/** A subscriber to event `K` of `E`; one that returns a promise is awaited. */
export type Handler<E, K extends keyof E> = (payload: E[K]) => void | Promise<void>;

export class EventBus<E> {
  private readonly handlers = new Map<keyof E, Handler<E, keyof E>[]>();

  /** Subscribes `f` to event `k`; handlers run in the order they subscribed. */
  on<K extends keyof E>(k: K, f: Handler<E, K>): void {
    const list = this.handlers.get(k) ?? [];
    list.push(f as Handler<E, keyof E>);
    this.handlers.set(k, list);
  }

  /**
   * Publishes event `k`: each subscriber runs in turn, and one that returns a promise is
   * awaited before the next runs, so a view that asks the worker has its answer before the
   * views drawn from it. A handler that throws stops the event and rejects the promise.
   */
  async publish<K extends keyof E>(k: K, payload: E[K]): Promise<void> {
    for (const f of this.handlers.get(k) ?? []) {
      const r = f(payload);
      if (r instanceof Promise) await r;
    }
  }

  /** Publishes event `k` to subscribers that do not wait: each has run on return (a promise one returns is not awaited). */
  publishSync<K extends keyof E>(k: K, payload: E[K]): void {
    for (const f of this.handlers.get(k) ?? []) void f(payload);
  }
}
