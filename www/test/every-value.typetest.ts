import { everyValue } from '../src/logic';
type R = 'a' | 'b' | 'c';
export const ok = everyValue<R>()(['a', 'b', 'c']);
// @ts-expect-error a value missing
export const missing = everyValue<R>()(['a', 'b']);
// @ts-expect-error a value the enum lacks
export const extra = everyValue<R>()(['a', 'b', 'c', 'd']);
