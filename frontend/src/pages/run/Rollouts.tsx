/** Recorded evaluation episodes (newest first, in pages), the 3D replay of one, and the live view. */
import { useState } from "react";
import type { Schemas } from "../../api/client";
import { ReplayFrame } from "../../components/ReplayFrame";
import { formatNumber } from "../../lib/format";

type Rollout = Schemas["RolloutPublic"];

/** Episodes a page of the table shows. */
export const ROLLOUTS_PER_PAGE = 20;

export function Rollouts({ runId, rollouts, shown, onShow, live }: {
  runId: number;
  rollouts: Rollout[];
  /** The rollout in the viewer, "live" for the newest as it comes, null for none. */
  shown: number | "live" | null;
  onShow: (shown: number | "live" | null) => void;
  live: boolean;
}) {
  const newest = rollouts[rollouts.length - 1];
  const [page, setPage] = useState(0);
  const pages = Math.max(1, Math.ceil(rollouts.length / ROLLOUTS_PER_PAGE));
  const at = Math.min(page, pages - 1);
  const rows = [...rollouts].reverse().slice(at * ROLLOUTS_PER_PAGE, (at + 1) * ROLLOUTS_PER_PAGE);
  return (
    <div>
      <div className="toolbar">
        {live && (
          <button type="button" onClick={() => onShow("live")} aria-pressed={shown === "live"}>
            Live view (newest episode)
          </button>
        )}
        {shown !== null && (
          <button type="button" onClick={() => onShow(null)}>
            Close the replay
          </button>
        )}
        <span className="muted" aria-live="polite">
          {newest ? `Newest episode: iteration ${String((newest.info as { iteration?: number }).iteration ?? newest.step)}, return ${formatNumber(newest.ret)}` : "No episode recorded yet."}
        </span>
      </div>
      {shown !== null && (
        <ReplayFrame
          key={String(shown)}
          title={shown === "live" ? `Live replay of run ${runId}` : `Replay of rollout ${shown}`}
          source={shown === "live" ? { run: runId, live: true } : { run: runId, rollout: shown }}
        />
      )}
      <table className="grid" aria-label="Rollouts">
        <thead>
          <tr>
            <th className="num">Iteration</th>
            <th className="num">Episode</th>
            <th className="num">Return</th>
            <th className="num">Length</th>
            <th>Replay</th>
          </tr>
        </thead>
        <tbody>
          {rows.map((r) => (
            <tr key={r.id} data-rollout-id={r.id}>
              <td className="num">{String((r.info as { iteration?: number }).iteration ?? r.step)}</td>
              <td className="num">{r.episode}</td>
              <td className="num">{formatNumber(r.ret)}</td>
              <td className="num">{r.length ?? "—"}</td>
              <td>
                <button type="button" onClick={() => onShow(r.id)} aria-label={`Replay rollout ${r.id}`}>
                  Replay
                </button>
              </td>
            </tr>
          ))}
        </tbody>
      </table>
      {pages > 1 && (
        <nav className="pager" aria-label="Rollout pages">
          <button type="button" disabled={at === 0} onClick={() => setPage(at - 1)}>
            Newer episodes
          </button>
          <span>
            Page {at + 1} of {pages} · {rollouts.length} episodes
          </span>
          <button type="button" disabled={at + 1 >= pages} onClick={() => setPage(at + 1)}>
            Older episodes
          </button>
        </nav>
      )}
    </div>
  );
}
