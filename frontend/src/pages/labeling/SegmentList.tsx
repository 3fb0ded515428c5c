/** The segments of the shown trajectory: select, edit (range and label), delete; with authors. */
import { useState, type FormEvent } from "react";
import type { Segment } from "./api";
import type { Span } from "./segments";

type Props = {
  segments: Segment[];
  selectedId: number | null;
  /** Steps of the trajectory (the largest `t1`). */
  length: number;
  /** Whether the user may change a segment (labelers: only their own). */
  canChange: (segment: Segment) => boolean;
  onSelect: (id: number) => void;
  onEdit: (id: number, change: Span & { label: number }) => void;
  onDelete: (id: number) => void;
};

export const rangeText = (s: Span) => `[${s.t0}, ${s.t1})`;
export const labelText = (label: number) => (label >= 0.5 ? "optimal" : "sub-optimal");

function EditRow({
  segment,
  length,
  onSave,
  onCancel,
}: {
  segment: Segment;
  length: number;
  onSave: (change: Span & { label: number }) => void;
  onCancel: () => void;
}) {
  const [t0, setT0] = useState(segment.t0);
  const [t1, setT1] = useState(segment.t1);
  const [label, setLabel] = useState(segment.label >= 0.5 ? 1 : 0);
  const invalid = !(Number.isInteger(t0) && Number.isInteger(t1) && 0 <= t0 && t0 < t1 && t1 <= length);
  const submit = (e: FormEvent) => {
    e.preventDefault();
    if (!invalid) onSave({ t0, t1, label });
  };
  return (
    <form className="segment-edit" onSubmit={submit} aria-label={`Edit segment ${rangeText(segment)}`}>
      <label>
        From step
        <input type="number" min={0} max={length - 1} value={Number.isNaN(t0) ? "" : t0} onChange={(e) => setT0(e.target.valueAsNumber)} />
      </label>
      <label>
        To step (exclusive)
        <input type="number" min={1} max={length} value={Number.isNaN(t1) ? "" : t1} onChange={(e) => setT1(e.target.valueAsNumber)} />
      </label>
      <label>
        Label
        <select value={label} onChange={(e) => setLabel(Number(e.target.value))}>
          <option value={1}>optimal</option>
          <option value={0}>sub-optimal</option>
        </select>
      </label>
      {invalid && (
        <span role="alert" className="error">
          need 0 ≤ from &lt; to ≤ {length}
        </span>
      )}
      <button type="submit" className="primary" disabled={invalid}>
        Save
      </button>
      <button type="button" onClick={onCancel}>
        Cancel
      </button>
    </form>
  );
}

export function SegmentList(props: Props) {
  const { segments, selectedId, length, canChange, onSelect, onEdit, onDelete } = props;
  const [editing, setEditing] = useState<number | null>(null);
  if (segments.length === 0) {
    return <p className="muted">No segments on this trajectory yet: brush the chart, then press 1 or 0.</p>;
  }
  return (
    <table className="grid segments" aria-label="Segments">
      <thead>
        <tr>
          <th>Steps</th>
          <th className="num">Length</th>
          <th>Label</th>
          <th>Author</th>
          <th>Actions</th>
        </tr>
      </thead>
      <tbody>
        {segments.map((s) => {
          const name = rangeText(s);
          const mine = canChange(s);
          return (
            <tr key={s.id} aria-selected={s.id === selectedId} className={s.id === selectedId ? "selected" : ""}>
              {editing === s.id ? (
                <td colSpan={5}>
                  <EditRow
                    segment={s}
                    length={length}
                    onCancel={() => setEditing(null)}
                    onSave={(change) => {
                      setEditing(null);
                      onEdit(s.id, change);
                    }}
                  />
                </td>
              ) : (
                <>
                  <td>
                    <button type="button" aria-label={`Select segment ${name}`} onClick={() => onSelect(s.id)}>
                      {name}
                    </button>
                  </td>
                  <td className="num">{s.t1 - s.t0}</td>
                  <td>
                    <span className={`seg-label seg-${s.label >= 0.5 ? "optimal" : "suboptimal"}`}>
                      {labelText(s.label)}
                    </span>
                  </td>
                  <td>{s.author ?? "deleted user"}</td>
                  <td>
                    <button
                      type="button"
                      aria-label={`Edit segment ${name}`}
                      disabled={!mine}
                      title={mine ? undefined : "only its author or a researcher may change it"}
                      onClick={() => setEditing(s.id)}
                    >
                      Edit
                    </button>{" "}
                    <button
                      type="button"
                      className="danger"
                      aria-label={`Delete segment ${name}`}
                      disabled={!mine}
                      onClick={() => onDelete(s.id)}
                    >
                      Delete
                    </button>
                  </td>
                </>
              )}
            </tr>
          );
        })}
      </tbody>
    </table>
  );
}
