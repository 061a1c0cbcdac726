/** DOM helpers shared by the panels: checked element lookup, tables, downloads. */

/**
 * The element `id`, checked to be a `type` (an `HTMLElement` by default): a missing or
 * mistyped element is a bug of the page, reported by name.
 */
export function $<T extends HTMLElement = HTMLElement>(id: string, type?: new () => T): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`missing #${id}`);
  const want = type ?? HTMLElement;
  if (!(el instanceof want)) throw new Error(`#${id} is a ${el.tagName}, not a ${want.name}`);
  return el as T;
}


/** Offers `blob` as a download named `name`. */
export function download(name: string, blob: Blob): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** The form control `id` (a field is an input or a select), checked. */
export function control(id: string): HTMLInputElement | HTMLSelectElement {
  const el = $(id);
  if (el instanceof HTMLInputElement || el instanceof HTMLSelectElement) return el;
  throw new Error(`#${id} is a ${el.tagName}, not a form control`);
}

/** A table cell: its text or element, and what it says beyond that. */
export interface Cell {
  text?: string;
  /** An element to hold instead of text (a select, a button). */
  node?: HTMLElement;
  title?: string;
  testid?: string;
  className?: string;
  colSpan?: number;
  /** A header cell (`th`) for this row or column. */
  scope?: 'row' | 'col';
}

/** A cell as text, or with more to say. */
export type CellLike = string | Cell;

function cell(c: CellLike, header: boolean): HTMLTableCellElement {
  const spec: Cell = typeof c === 'string' ? { text: c } : c;
  const scope = spec.scope ?? (header ? 'col' : undefined);
  const el = document.createElement(scope ? 'th' : 'td');
  if (scope) el.scope = scope;
  if (spec.node) el.append(spec.node);
  else el.textContent = spec.text ?? '';
  if (spec.title) el.title = spec.title;
  if (spec.testid) el.dataset.testid = spec.testid;
  // A cell of several lines keeps each line whole.
  const lines = (spec.text ?? '').includes('\n');
  if (spec.className || lines) el.className = [spec.className, lines ? 'lines' : ''].filter(Boolean).join(' ');
  if (spec.colSpan) el.colSpan = spec.colSpan;
  return el;
}

/**
 * Fills `el` (a table or its body) with a header row of `th` (none when `head` is null)
 * and one row per entry of `rows`: the one way the page builds a table, text set as text.
 */
export function table(el: HTMLElement, head: CellLike[] | null, rows: CellLike[][]): void {
  const tr = (cells: CellLike[], header: boolean) => {
    const r = document.createElement('tr');
    r.append(...cells.map((c) => cell(c, header)));
    return r;
  };
  el.replaceChildren(...(head ? [tr(head, true)] : []), ...rows.map((r) => tr(r, false)));
}
