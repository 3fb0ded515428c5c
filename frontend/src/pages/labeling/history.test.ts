import { describe, expect, it } from "vitest";
import {
  emptyHistory,
  historyReducer,
  inverse,
  redoOperation,
  undoOperation,
  type Change,
  type History,
} from "./history";
import type { SegmentData } from "./segments";

const seg = (id: number, t0: number, t1: number, label = 1): SegmentData => ({
  id,
  trajectory: 2,
  t0,
  t1,
  label,
});

const record = (h: History, change: Change, coalesce = false) =>
  historyReducer(h, { type: "record", change, coalesce });

describe("history", () => {
  it("undoes a create by deleting it and redoes it under the new id", () => {
    let h = record(emptyHistory, { kind: "create", after: seg(5, 0, 10) });
    expect(undoOperation(h)).toEqual({ op: "delete", id: 5 });
    h = historyReducer(h, { type: "undone" });
    expect(undoOperation(h)).toBeNull();
    expect(redoOperation(h)).toEqual({
      op: "create",
      segment: { trajectory: 2, t0: 0, t1: 10, label: 1 },
    });
    h = historyReducer(h, { type: "redone", id: 9 });
    expect(h.future).toEqual([]);
    expect(undoOperation(h)).toEqual({ op: "delete", id: 9 });
  });

  it("undoes an edit by editing the live row back, renaming rows as the service does", () => {
    let h = record(emptyHistory, {
      kind: "edit",
      before: seg(5, 0, 10, 1),
      after: seg(6, 0, 12, 0),
    });
    expect(undoOperation(h)).toEqual({ op: "edit", id: 6, t0: 0, t1: 10, label: 1 });
    h = historyReducer(h, { type: "undone", id: 7 });
    expect(redoOperation(h)).toEqual({ op: "edit", id: 7, t0: 0, t1: 12, label: 0 });
    h = historyReducer(h, { type: "redone", id: 8 });
    expect(undoOperation(h)).toEqual({ op: "edit", id: 8, t0: 0, t1: 10, label: 1 });
  });

  it("undoes a delete by creating the segment again; older entries follow the new id", () => {
    let h = record(emptyHistory, { kind: "create", after: seg(5, 0, 10) });
    h = record(h, { kind: "delete", before: seg(5, 0, 10) });
    expect(undoOperation(h)?.op).toBe("create");
    h = historyReducer(h, { type: "undone", id: 11 });
    expect(undoOperation(h)).toEqual({ op: "delete", id: 11 });
    expect(redoOperation(h)).toEqual({ op: "delete", id: 11 });
  });

  it("a new change drops the redo branch", () => {
    let h = record(emptyHistory, { kind: "create", after: seg(1, 0, 10) });
    h = record(h, { kind: "create", after: seg(2, 20, 30) });
    h = historyReducer(h, { type: "undone" });
    expect(h.future).toHaveLength(1);
    h = record(h, { kind: "create", after: seg(3, 40, 50) });
    expect(h.future).toEqual([]);
    expect(h.past.map((c) => (c.kind === "create" ? c.after.id : -1))).toEqual([1, 3]);
  });

  it("coalesces consecutive edits of one row when asked, not otherwise", () => {
    let h = record(emptyHistory, { kind: "edit", before: seg(1, 0, 10), after: seg(2, 1, 11) });
    h = record(h, { kind: "edit", before: seg(2, 1, 11), after: seg(3, 2, 12) }, true);
    expect(h.past).toHaveLength(1);
    expect(undoOperation(h)).toEqual({ op: "edit", id: 3, t0: 0, t1: 10, label: 1 });
    h = record(h, { kind: "edit", before: seg(3, 2, 12), after: seg(4, 3, 13) });
    expect(h.past).toHaveLength(2);
    h = record(h, { kind: "edit", before: seg(9, 0, 5), after: seg(10, 0, 6) }, true);
    expect(h.past).toHaveLength(3);
  });

  it("ignores undo and redo with nothing to take back, and clears", () => {
    expect(historyReducer(emptyHistory, { type: "undone" })).toBe(emptyHistory);
    expect(historyReducer(emptyHistory, { type: "redone", id: 3 })).toBe(emptyHistory);
    const h = record(emptyHistory, { kind: "create", after: seg(1, 0, 10) });
    expect(historyReducer(h, { type: "clear" })).toEqual(emptyHistory);
  });

  it("inverse swaps create and delete, and the sides of an edit", () => {
    const edit: Change = { kind: "edit", before: seg(1, 0, 5), after: seg(2, 0, 6) };
    expect(inverse(inverse(edit))).toEqual(edit);
    expect(inverse({ kind: "create", after: seg(1, 0, 5) }).kind).toBe("delete");
  });
});
