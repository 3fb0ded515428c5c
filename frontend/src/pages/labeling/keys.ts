/**
 * The labeling page's keyboard shortcuts, as a pure map from a key press to a command.
 *
 * | keys | command |
 * |---|---|
 * | `1` or `o` / `0` or `s` | label the brushed range (or the selected segment) optimal / sub-optimal |
 * | `←` `→` | move the selected segment one step (no segment selected: step the frame) |
 * | `Shift+←` `Shift+→` | shrink / grow the selected segment's end by one step |
 * | `[` `]` | start / end the brushed range at the current frame |
 * | `Space` | play / pause |
 * | `Ctrl+Z` / `Ctrl+Shift+Z` or `Ctrl+Y` | undo / redo (`⌘` on a Mac) |
 * | `Delete` `Backspace` | delete the selected segment |
 * | `Escape` | drop the brushed range and the selection |
 */

export type Command =
  | { kind: "label"; value: 0 | 1 }
  | { kind: "move"; delta: number }
  | { kind: "resize"; delta: number }
  | { kind: "step"; delta: number }
  | { kind: "markStart" }
  | { kind: "markEnd" }
  | { kind: "play" }
  | { kind: "undo" }
  | { kind: "redo" }
  | { kind: "delete" }
  | { kind: "escape" };

export type KeyPress = {
  key: string;
  shiftKey?: boolean;
  ctrlKey?: boolean;
  metaKey?: boolean;
  altKey?: boolean;
};

/**
 * The command of a key press, or null when the page leaves it alone.
 *
 * @param hasSelection whether a segment is selected (arrows then move it).
 */
export function commandOf(press: KeyPress, hasSelection: boolean): Command | null {
  const mod = press.ctrlKey || press.metaKey;
  const key = press.key.length === 1 ? press.key.toLowerCase() : press.key;
  if (mod && !press.altKey) {
    if (key === "z") return { kind: press.shiftKey ? "redo" : "undo" };
    if (key === "y") return { kind: "redo" };
    return null;
  }
  if (mod || press.altKey) return null;
  switch (key) {
    case "1":
    case "o":
      return { kind: "label", value: 1 };
    case "0":
    case "s":
      return { kind: "label", value: 0 };
    case "ArrowLeft":
    case "ArrowRight": {
      const delta = key === "ArrowLeft" ? -1 : 1;
      if (!hasSelection) return press.shiftKey ? null : { kind: "step", delta };
      return { kind: press.shiftKey ? "resize" : "move", delta };
    }
    case "[":
      return { kind: "markStart" };
    case "]":
      return { kind: "markEnd" };
    case " ":
      return { kind: "play" };
    case "Delete":
    case "Backspace":
      return hasSelection ? { kind: "delete" } : null;
    case "Escape":
      return { kind: "escape" };
    default:
      return null;
  }
}

/** Whether a key press on `target` belongs to that control rather than to the page. */
export function belongsToControl(target: EventTarget | null, key: string): boolean {
  if (!(target instanceof HTMLElement)) return false;
  if (target.isContentEditable) return true;
  const tag = target.tagName;
  if (tag === "TEXTAREA" || tag === "SELECT") return true;
  if (tag === "INPUT") {
    const type = (target as HTMLInputElement).type;
    return type !== "range" || key.startsWith("Arrow") || key === "Home" || key === "End";
  }
  return tag === "BUTTON" && (key === " " || key === "Enter");
}
