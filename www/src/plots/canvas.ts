/**
 * Sizes a hand-drawn canvas from its container and the screen's devicePixelRatio, so that
 * it is sharp on a phone or a HiDPI screen and never wider than its column. The width and
 * height attributes in the HTML are the design size: the canvas is at most that wide and
 * keeps that aspect ratio.
 */

/**
 * A 2D context in design units (`w` × `h`, the attributes' size), scaled to the canvas's
 * CSS size and backed by one device pixel per screen pixel: drawings keep their layout at
 * any width, and are sharp.
 */
export interface Fitted {
  ctx: CanvasRenderingContext2D;
  w: number;
  h: number;
  /** CSS pixels per design unit (1 at the design width, less on a phone). */
  scale: number;
}

/** Resizes `canvas` for its container and the current devicePixelRatio; null without 2D. */
export function fitCanvas(canvas: HTMLCanvasElement): Fitted | null {
  // The design size, read once from the attributes before the first resize changes them.
  if (!canvas.dataset.designWidth) {
    canvas.dataset.designWidth = String(canvas.width);
    canvas.dataset.designHeight = String(canvas.height);
  }
  const designW = Number(canvas.dataset.designWidth);
  const designH = Number(canvas.dataset.designHeight);
  const room = canvas.parentElement?.clientWidth ?? designW;
  const w = Math.max(1, Math.min(designW, room > 0 ? room : designW));
  const h = Math.round((w * designH) / designW);
  const dpr = Math.max(1, window.devicePixelRatio || 1);
  const [pw, ph] = [Math.round(w * dpr), Math.round(h * dpr)];
  if (canvas.width !== pw || canvas.height !== ph) {
    canvas.width = pw;
    canvas.height = ph;
  }
  canvas.style.width = `${w}px`;
  canvas.style.height = `${h}px`;
  const ctx = canvas.getContext('2d');
  if (!ctx) return null;
  const k = (dpr * w) / designW;
  ctx.setTransform(k, 0, 0, k, 0, 0);
  return { ctx, w: designW, h: designH, scale: w / designW };
}
