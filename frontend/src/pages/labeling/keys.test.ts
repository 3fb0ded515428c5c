import { describe, expect, it } from "vitest";
import { belongsToControl, commandOf } from "./keys";

describe("commandOf", () => {
  it("maps the label keys", () => {
    expect(commandOf({ key: "1" }, false)).toEqual({ kind: "label", value: 1 });
    expect(commandOf({ key: "O" }, false)).toEqual({ kind: "label", value: 1 });
    expect(commandOf({ key: "0" }, true)).toEqual({ kind: "label", value: 0 });
    expect(commandOf({ key: "s" }, true)).toEqual({ kind: "label", value: 0 });
  });
  it("arrows move or resize a selected segment, else step the frame", () => {
    expect(commandOf({ key: "ArrowRight" }, true)).toEqual({ kind: "move", delta: 1 });
    expect(commandOf({ key: "ArrowLeft", shiftKey: true }, true)).toEqual({
      kind: "resize",
      delta: -1,
    });
    expect(commandOf({ key: "ArrowLeft" }, false)).toEqual({ kind: "step", delta: -1 });
    expect(commandOf({ key: "ArrowLeft", shiftKey: true }, false)).toBeNull();
  });
  it("undo, redo, play, delete, marks", () => {
    expect(commandOf({ key: "z", ctrlKey: true }, false)).toEqual({ kind: "undo" });
    expect(commandOf({ key: "Z", ctrlKey: true, shiftKey: true }, false)).toEqual({
      kind: "redo",
    });
    expect(commandOf({ key: "y", metaKey: true }, false)).toEqual({ kind: "redo" });
    expect(commandOf({ key: " " }, false)).toEqual({ kind: "play" });
    expect(commandOf({ key: "Delete" }, true)).toEqual({ kind: "delete" });
    expect(commandOf({ key: "Delete" }, false)).toBeNull();
    expect(commandOf({ key: "[" }, false)).toEqual({ kind: "markStart" });
    expect(commandOf({ key: "]" }, false)).toEqual({ kind: "markEnd" });
  });
  it("leaves other keys and browser shortcuts alone", () => {
    expect(commandOf({ key: "c", ctrlKey: true }, true)).toBeNull();
    expect(commandOf({ key: "1", altKey: true }, true)).toBeNull();
    expect(commandOf({ key: "q" }, true)).toBeNull();
  });
});

describe("belongsToControl", () => {
  it("text fields keep every key; sliders their arrows; buttons space", () => {
    const text = document.createElement("input");
    const range = document.createElement("input");
    range.type = "range";
    const button = document.createElement("button");
    expect(belongsToControl(text, "1")).toBe(true);
    expect(belongsToControl(range, "ArrowLeft")).toBe(true);
    expect(belongsToControl(range, "1")).toBe(false);
    expect(belongsToControl(button, " ")).toBe(true);
    expect(belongsToControl(button, "1")).toBe(false);
    expect(belongsToControl(document.body, " ")).toBe(false);
  });
});
