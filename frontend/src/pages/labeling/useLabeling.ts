/**
 * The labeling session of one trajectory: its segments, the brushed range, the
 * selected segment, and every change made through the service with undo/redo.
 *
 * Changes run one at a time (a queue), each reading the state the previous one
 * left, so fast key repeats never address a row an earlier edit replaced. One
 * hook lives per trajectory: the page remounts it (a `key`) on another one.
 */
import { useQueryClient } from "@tanstack/react-query";
import { useCallback, useRef, useState } from "react";
import { applyToCache, keys, perform, type Segment } from "./api";
import {
  emptyHistory,
  historyReducer,
  inverse,
  operationOf,
  type Change,
  type History,
  type HistoryAction,
} from "./history";
import {
  firstOverlap,
  freeGap,
  moveSpan,
  resizeSpan,
  type SegmentData,
  type Span,
} from "./segments";

const data = (s: Segment): SegmentData => ({
  id: s.id,
  trajectory: s.trajectory,
  t0: s.t0,
  t1: s.t1,
  label: s.label,
});

export type Labeling = {
  segments: Segment[];
  selected: Segment | null;
  pending: Span | null;
  history: History;
  error: string | null;
  select: (id: number | null) => void;
  setPending: (span: Span | null) => void;
  label: (value: 0 | 1) => void;
  edit: (id: number, span: Span & { label: number }) => void;
  nudge: (how: "move" | "resize", delta: number) => void;
  remove: (id: number) => void;
  undo: () => void;
  redo: () => void;
};

/**
 * @param all the label set's live segments (the `useQuery` data, so changes re-render).
 */
export function useLabeling(
  setId: number,
  all: Segment[],
  trajectory: number,
  length: number,
): Labeling {
  const client = useQueryClient();
  const [selectedId, setSelectedId] = useState<number | null>(null);
  const [pending, setPending] = useState<Span | null>(null);
  const [history, setHistory] = useState<History>(emptyHistory);
  const [error, setError] = useState<string | null>(null);
  const historyRef = useRef(history);
  const selectedRef = useRef(selectedId);
  const pendingRef = useRef(pending);
  const queue = useRef<Promise<void>>(Promise.resolve());
  selectedRef.current = selectedId;
  pendingRef.current = pending;

  const segments = all.filter((s) => s.trajectory === trajectory);
  const selected = segments.find((s) => s.id === selectedId) ?? null;

  /** Select a row now: queued changes read the ref before React re-renders. */
  const choose = useCallback((id: number | null) => {
    selectedRef.current = id;
    setSelectedId(id);
  }, []);

  const dispatch = useCallback((action: HistoryAction) => {
    historyRef.current = historyReducer(historyRef.current, action);
    setHistory(historyRef.current);
  }, []);

  const live = useCallback(
    () =>
      (client.getQueryData<Segment[]>(keys.segments(setId)) ?? []).filter(
        (s) => s.trajectory === trajectory,
      ),
    [client, setId, trajectory],
  );

  /** Run `job` after every queued change; its error becomes the page's message. */
  const enqueue = useCallback((job: () => Promise<void>) => {
    queue.current = queue.current.then(async () => {
      try {
        await job();
        setError(null);
      } catch (exc) {
        setError((exc as Error).message);
      }
    });
  }, []);

  /** Apply `change` on the service; returns the row it left live. */
  const apply = useCallback(
    async (change: Change): Promise<Segment | null> => {
      const row = await perform(setId, operationOf(change));
      const removed = change.kind === "create" ? undefined : change.before.id;
      applyToCache(client, setId, removed, row);
      if (removed !== undefined && selectedRef.current === removed) choose(row?.id ?? null);
      return row;
    },
    [client, setId, choose],
  );

  const label = useCallback(
    (value: 0 | 1) =>
      enqueue(async () => {
        const current = live();
        const chosen = current.find((s) => s.id === selectedRef.current);
        const pending = pendingRef.current;
        if (pending) {
          const other = firstOverlap(pending, current.map(data));
          if (other) {
            throw new Error(`[${pending.t0}, ${pending.t1}) overlaps segment [${other.t0}, ${other.t1})`);
          }
          const draft = { id: -1, trajectory, t0: pending.t0, t1: pending.t1, label: value };
          const row = await apply({ kind: "create", after: draft });
          if (row) {
            dispatch({ type: "record", change: { kind: "create", after: data(row) } });
            choose(row.id);
          }
          pendingRef.current = null;
          setPending(null);
        } else if (chosen && chosen.label !== value) {
          const row = await apply({
            kind: "edit",
            before: data(chosen),
            after: { ...data(chosen), label: value },
          });
          if (row) dispatch({ type: "record", change: { kind: "edit", before: data(chosen), after: data(row) } });
        }
      }),
    [enqueue, live, trajectory, apply, dispatch, choose],
  );

  const editTo = useCallback(
    async (before: Segment, span: Span & { label: number }, coalesce: boolean) => {
      if (span.t0 === before.t0 && span.t1 === before.t1 && span.label === before.label) return;
      const after = { ...data(before), ...span };
      const row = await apply({ kind: "edit", before: data(before), after });
      if (row) {
        dispatch({ type: "record", change: { kind: "edit", before: data(before), after: data(row) }, coalesce });
      }
    },
    [apply, dispatch],
  );

  const edit = useCallback(
    (id: number, span: Span & { label: number }) =>
      enqueue(async () => {
        const before = live().find((s) => s.id === id);
        if (before) await editTo(before, span, false);
      }),
    [enqueue, live, editTo],
  );

  const nudge = useCallback(
    (how: "move" | "resize", delta: number) =>
      enqueue(async () => {
        const current = live();
        const before = current.find((s) => s.id === selectedRef.current);
        if (!before) return;
        const gap = freeGap(before, current.map(data), length, before.id);
        const span = how === "move" ? moveSpan(before, delta, gap) : resizeSpan(before, delta, gap);
        await editTo(before, { ...span, label: before.label }, true);
      }),
    [enqueue, live, length, editTo],
  );

  const remove = useCallback(
    (id: number) =>
      enqueue(async () => {
        const before = live().find((s) => s.id === id);
        if (!before) return;
        await apply({ kind: "delete", before: data(before) });
        dispatch({ type: "record", change: { kind: "delete", before: data(before) } });
      }),
    [enqueue, live, apply, dispatch],
  );

  const undo = useCallback(
    () =>
      enqueue(async () => {
        const last = historyRef.current.past.at(-1);
        if (!last) return;
        const row = await apply(inverse(last));
        dispatch({ type: "undone", id: row?.id });
      }),
    [enqueue, apply, dispatch],
  );

  const redo = useCallback(
    () =>
      enqueue(async () => {
        const next = historyRef.current.future.at(-1);
        if (!next) return;
        const row = await apply(next);
        dispatch({ type: "redone", id: row?.id });
      }),
    [enqueue, apply, dispatch],
  );

  return {
    segments,
    selected,
    pending,
    history,
    error,
    select: choose,
    setPending: (span) => {
      pendingRef.current = span;
      setPending(span);
    },
    label,
    edit,
    nudge,
    remove,
    undo,
    redo,
  };
}
