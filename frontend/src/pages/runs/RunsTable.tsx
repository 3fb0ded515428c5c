/**
 * The runs table: sortable headers, row selection and per-run actions. It
 * fits its box (runs.css): long names and tags are cut (whole on hover), and
 * the lower-priority columns (Duration, then Seed and Tags) go first as the
 * window narrows, so Status, Score, Progress and Actions stay in view at 800 px.
 */
import { Link } from "react-router-dom";
import type { RunSummary } from "../../api/client";
import { ConfirmButton } from "../../components/ConfirmButton";
import { StatusBadge } from "../../components/StatusBadge";
import { formatDuration, formatNumber, runSeconds } from "../../lib/format";
import { formatCount, runProgress } from "../../lib/progress";
import "./runs.css";

export type SortKey = "id" | "name" | "status" | "algo" | "env_id" | "score" | "started_at" | "progress";
export type Sort = { key: SortKey; order: "asc" | "desc" };
export type RunAction = "cancel" | "retry" | "clone" | "delete";

const ACTIVE = new Set(["pending", "running"]);
/** Where a retry can change the outcome; a failed run failed on its config or data (clone it). */
const RETRYABLE = new Set(["errored", "cancelled", "lost"]);

/** Which actions a run offers in its state. */
export function actionsFor(run: Pick<RunSummary, "status">): RunAction[] {
  const out: RunAction[] = [];
  if (ACTIVE.has(run.status)) out.push("cancel");
  if (RETRYABLE.has(run.status)) out.push("retry");
  out.push("clone");
  if (!ACTIVE.has(run.status)) out.push("delete");
  return out;
}

/** `col` names a column that a narrow window hides (runs.css). */
const COLUMNS: { key: SortKey | null; label: string; num?: boolean; col?: string }[] = [
  { key: "id", label: "ID", num: true },
  { key: "name", label: "Name" },
  { key: "status", label: "Status" },
  { key: "algo", label: "Algorithm" },
  { key: "env_id", label: "Environment" },
  { key: null, label: "Seed", num: true, col: "col-seed" },
  { key: null, label: "Tags", col: "col-tags" },
  { key: "score", label: "Score", num: true },
  { key: "progress", label: "Progress" },
  { key: "started_at", label: "Duration", num: true, col: "col-duration" },
];

type Props = {
  runs: RunSummary[];
  selected: Set<number>;
  onToggle: (id: number) => void;
  sort: Sort;
  onSort: (sort: Sort) => void;
  /** Researchers and admins manage runs; labelers only look. */
  canManage: boolean;
  onAction: (action: RunAction, run: RunSummary) => void;
  busy?: number | null;
};

export function RunsTable({ runs, selected, onToggle, sort, onSort, canManage, onAction, busy }: Props) {
  return (
    <table className="grid runs-table" aria-label="Runs">
      <thead>
        <tr>
          <th>
            <span className="sr-only">Select</span>
          </th>
          {COLUMNS.map((c) => (
            <th
              key={c.label}
              className={[c.num ? "num" : "", c.col ?? ""].join(" ").trim() || undefined}
              aria-sort={c.key && sort.key === c.key ? (sort.order === "asc" ? "ascending" : "descending") : undefined}
            >
              {c.key ? (
                <button
                  type="button"
                  aria-label={`Sort by ${c.label.toLowerCase()}`}
                  onClick={() =>
                    onSort({
                      key: c.key!,
                      order: sort.key === c.key && sort.order === "desc" ? "asc" : "desc",
                    })
                  }
                >
                  {c.label}
                  {sort.key === c.key ? (sort.order === "asc" ? " ▲" : " ▼") : ""}
                </button>
              ) : (
                c.label
              )}
            </th>
          ))}
          {canManage && <th>Actions</th>}
        </tr>
      </thead>
      <tbody>
        {runs.map((run) => {
          const seed = run.seed;
          const p = runProgress(run);
          return (
            <tr key={run.id} data-run-id={run.id} data-status={run.status}>
              <td>
                <input
                  type="checkbox"
                  aria-label={`Select run ${run.id}`}
                  checked={selected.has(run.id)}
                  onChange={() => onToggle(run.id)}
                />
              </td>
              <td className="num">
                <Link to={`/runs/${run.id}`} aria-label={`Open run ${run.id}`}>
                  {run.id}
                </Link>
              </td>
              <td className="clip" title={run.name || undefined}>
                {run.name || <span className="muted">—</span>}
              </td>
              <td>
                <StatusBadge status={run.status} />
              </td>
              <td>{run.algo}</td>
              <td className="clip" title={run.env_id}>
                {run.env_id}
              </td>
              <td className="num col-seed">{seed ?? "—"}</td>
              <td className="clip col-tags" title={run.tags.join(", ") || undefined}>
                {run.tags.map((t) => (
                  <span key={t} className="tag">
                    {t}
                  </span>
                ))}
              </td>
              <td className="num">{formatNumber(run.score)}</td>
              <td className="col-progress">
                <progress aria-label={`Progress of run ${run.id}`} max={p.total || 1} value={p.total ? p.done : 0} />{" "}
                <span className="muted" title={`${formatCount(p.done)} of ${formatCount(p.total)} timesteps`}>
                  {Math.floor(100 * p.fraction)}%
                  {run.status === "running" && p.stepsPerS ? ` · ${formatCount(p.stepsPerS)}/s` : ""}
                  {run.status === "running" && p.etaS !== null ? ` · ${formatDuration(p.etaS)} left` : ""}
                </span>
              </td>
              <td className="num col-duration">{formatDuration(runSeconds(run))}</td>
              {canManage && (
                <td className="actions">
                  {actionsFor(run).map((action) =>
                    action === "delete" || action === "cancel" ? (
                      <ConfirmButton
                        key={action}
                        label={action === "delete" ? "Delete" : "Cancel"}
                        ariaLabel={`${action === "delete" ? "Delete" : "Cancel"} run ${run.id}`}
                        confirmLabel={`Confirm ${action} run ${run.id}`}
                        disabled={busy === run.id}
                        onConfirm={() => onAction(action, run)}
                      />
                    ) : (
                      <button
                        key={action}
                        type="button"
                        disabled={busy === run.id}
                        aria-label={`${action[0].toUpperCase()}${action.slice(1)} run ${run.id}`}
                        onClick={() => onAction(action, run)}
                      >
                        {action[0].toUpperCase() + action.slice(1)}
                      </button>
                    ),
                  )}
                </td>
              )}
            </tr>
          );
        })}
      </tbody>
    </table>
  );
}
