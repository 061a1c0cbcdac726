/** The notes beside lesson texts that quote the default data's figures: shown while another dataset (or other files) is what the lessons draw. */
import type { Snapshot } from '../messages';
import { app, on } from '../store';
import { $ } from '../ui';

/** Whether `s` holds the default data as loaded at start: the same dataset, the same files. */
export function isDefaultData(s: Snapshot): boolean {
  const d = app.defaultData;
  if (!d || s.dataset !== d.id) return false;
  const names = s.files.map((f) => f.name);
  return names.length === d.files.length && names.every((n, i) => n === d.files[i]);
}

function render(s: Snapshot): void {
  const other = !isDefaultData(s);
  const name = s.datasets.find((d) => d.id === s.dataset)?.name ?? 'this dataset';
  for (const id of ['sweep-lesson-note', 'faults-lesson-note']) {
    const note = $(id);
    note.hidden = !other;
    note.textContent = other ? `These figures are the default data's (flat, uphill and downhill.csv, the default model); the plots and cells here are of ${name}, whose figures differ.` : '';
  }
}

/** Connects the notes to the snapshot. */
export function wireLessonNotes(): void {
  on('redraw', render);
}
