/**
 * Undo and redo of segment changes, as a pure reducer.
 *
 * A change is what one labeling action did on the service: created a segment,
 * deleted one, or edited one (which the service stores as a new row with a new
 * id). Undoing applies the change's inverse and redoing the change again, both
 * through {@link operationOf}; since every write makes a new row, the reducer
 * is told the id the service gave (`undone`/`redone` with `id`) and renames
 * that segment everywhere in the history, so later undos and redos address the
 * live row.
 */
import type { SegmentData } from "./segments";

export type Change =
  | { kind: "create"; after: SegmentData }
  | { kind: "delete"; before: SegmentData }
  | { kind: "edit"; before: SegmentData; after: SegmentData };

export type History = {
  /** Done changes, oldest first; the last is undone first. */
  past: Change[];
  /** Undone changes, the next to redo last. */
  future: Change[];
};

/** A request to the service that carries out a change. */
export type Operation =
  | { op: "create"; segment: Omit<SegmentData, "id"> }
  | { op: "delete"; id: number }
  | { op: "edit"; id: number; t0: number; t1: number; label: number };

export type HistoryAction =
  /** A change the user just made; `coalesce` merges it into the last edit of that row. */
  | { type: "record"; change: Change; coalesce?: boolean }
  /** The last change was undone; `id`: the new row's id, if the undo wrote one. */
  | { type: "undone"; id?: number }
  /** The next change was redone; `id` as for `undone`. */
  | { type: "redone"; id?: number }
  | { type: "clear" };

export const emptyHistory: History = { past: [], future: [] };

/** The change that takes a change back. */
export function inverse(change: Change): Change {
  switch (change.kind) {
    case "create":
      return { kind: "delete", before: change.after };
    case "delete":
      return { kind: "create", after: change.before };
    case "edit":
      return { kind: "edit", before: change.after, after: change.before };
  }
}

/** The service request that applies `change` (edits and deletes address `before.id`). */
export function operationOf(change: Change): Operation {
  switch (change.kind) {
    case "create": {
      const { id: _id, ...segment } = change.after;
      return { op: "create", segment };
    }
    case "delete":
      return { op: "delete", id: change.before.id };
    case "edit": {
      const { t0, t1, label } = change.after;
      return { op: "edit", id: change.before.id, t0, t1, label };
    }
  }
}

/** What an undo would send now, or null when there is nothing to undo. */
export function undoOperation(history: History): Operation | null {
  const last = history.past.at(-1);
  return last ? operationOf(inverse(last)) : null;
}

/** What a redo would send now, or null when there is nothing to redo. */
export function redoOperation(history: History): Operation | null {
  const next = history.future.at(-1);
  return next ? operationOf(next) : null;
}

function renamed(change: Change, from: number, to: number): Change {
  const fix = (s: SegmentData) => (s.id === from ? { ...s, id: to } : s);
  switch (change.kind) {
    case "create":
      return { kind: "create", after: fix(change.after) };
    case "delete":
      return { kind: "delete", before: fix(change.before) };
    case "edit":
      return { kind: "edit", before: fix(change.before), after: fix(change.after) };
  }
}

function rename(history: History, from: number | undefined, to: number | undefined) {
  if (from === undefined || to === undefined || from === to) return history;
  return {
    past: history.past.map((c) => renamed(c, from, to)),
    future: history.future.map((c) => renamed(c, from, to)),
  };
}

/** The row a change leaves live (none for a delete). */
function resultId(change: Change): number | undefined {
  return change.kind === "delete" ? undefined : change.after.id;
}

export function historyReducer(history: History, action: HistoryAction): History {
  switch (action.type) {
    case "record": {
      const last = history.past.at(-1);
      const { change } = action;
      if (
        action.coalesce &&
        change.kind === "edit" &&
        last?.kind === "edit" &&
        last.after.id === change.before.id
      ) {
        const merged: Change = { kind: "edit", before: last.before, after: change.after };
        return { past: [...history.past.slice(0, -1), merged], future: [] };
      }
      return { past: [...history.past, change], future: [] };
    }
    case "undone": {
      const last = history.past.at(-1);
      if (!last) return history;
      const moved = { past: history.past.slice(0, -1), future: [...history.future, last] };
      return rename(moved, resultId(inverse(last)), action.id);
    }
    case "redone": {
      const next = history.future.at(-1);
      if (!next) return history;
      const moved = { past: [...history.past, next], future: history.future.slice(0, -1) };
      return rename(moved, resultId(next), action.id);
    }
    case "clear":
      return emptyHistory;
  }
}
