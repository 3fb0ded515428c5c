/** Beside a run launched from a paper-core cell: the cell's stored result. */
import type { RunPublic } from "../../api/client";
import { formatNumber } from "../../lib/format";
import { cellOf, storedText, usePaperCells } from "../../lib/paperCells";

export function PaperResult({ run }: { run: RunPublic }) {
  const key = cellOf(run.tags);
  const cells = usePaperCells(key !== null);
  if (key === null) return null;
  const cell = cells.data?.find((c) => c.cell === key);
  return (
    <section className="panel" aria-labelledby="paper-result-title" data-testid="paper-result">
      <h2 id="paper-result-title">Beside the paper-core result</h2>
      {!cell ? (
        <p className="muted">{cells.isLoading ? "Loading the stored result…" : `No paper-core cell ${key} here.`}</p>
      ) : (
        <table className="grid" aria-label="Paper-core result">
          <thead>
            <tr>
              <th>Cell</th>
              <th className="num">Timesteps</th>
              <th className="num">Score</th>
              <th>Seeds</th>
            </tr>
          </thead>
          <tbody>
            <tr>
              <td>paper-core {cell.cell}</td>
              <td className="num">{cell.total_timesteps.toLocaleString("en-US")}</td>
              <td className="num">{storedText(cell)}</td>
              <td>
                {cell.results.map((r) => `s${r.seed}: ${formatNumber(r.score)}`).join(", ") || "—"}
                {cell.earlier_results.length > 0 && (
                  <div className="muted" data-testid="paper-earlier">
                    made under earlier settings, not counted:{" "}
                    {cell.earlier_results.map((r) => `s${r.seed}: ${formatNumber(r.score)}`).join(", ")}
                  </div>
                )}
              </td>
            </tr>
            <tr>
              <td>this run ({run.status})</td>
              <td className="num">{run.progress_total.toLocaleString("en-US")}</td>
              <td className="num">{formatNumber(run.score)}</td>
              <td>s{String((run.config as { seed?: number }).seed ?? 0)}</td>
            </tr>
          </tbody>
        </table>
      )}
    </section>
  );
}
