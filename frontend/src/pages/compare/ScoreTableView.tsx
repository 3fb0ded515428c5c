/**
 * Final scores as the paper's Table I: methods as rows, tasks as columns,
 * mean ± std and the number of runs (one run: its score, no ±).
 */
import { formatNumber } from "../../lib/format";
import type { ScoreTable } from "../../lib/stats";

export function ScoreTableView({ table }: { table: ScoreTable }) {
  return (
    <table className="grid" aria-label="Final scores">
      <thead>
        <tr>
          <th scope="col">Method</th>
          {table.envs.map((e) => (
            <th key={e} scope="col" className="num">
              {e}
            </th>
          ))}
        </tr>
      </thead>
      <tbody>
        {table.algos.map((a) => {
          const best = (env: string) =>
            Math.max(...table.algos.map((other) => table.cells[other]?.[env]?.mean ?? -Infinity));
          return (
            <tr key={a}>
              <th scope="row">{a}</th>
              {table.envs.map((e) => {
                const cell = table.cells[a]?.[e];
                if (!cell) return <td key={e} className="num muted">—</td>;
                const spread = cell.n > 1 ? ` ± ${formatNumber(cell.std, 1)}` : "";
                const text = `${formatNumber(cell.mean, 1)}${spread}`;
                return (
                  <td key={e} className="num" title={`${cell.n} run(s)`}>
                    {cell.mean === best(e) && table.algos.length > 1 ? <strong>{text}</strong> : text}
                    <span className="muted"> ({cell.n})</span>
                  </td>
                );
              })}
            </tr>
          );
        })}
      </tbody>
    </table>
  );
}
