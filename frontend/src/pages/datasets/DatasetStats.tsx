/** A dataset's figures: lengths and returns overall and per source, and label coverage. */
import { useQueries, useQuery } from "@tanstack/react-query";
import { api, unwrap, type Schemas } from "../../api/client";

type Props = { dataset: Schemas["DatasetPublic"] };

const fixed = (x: number | null | undefined, digits = 1) =>
  x === null || x === undefined ? "–" : x.toFixed(digits);
const pct = (x: number) => `${(100 * x).toFixed(1)}%`;

export function DatasetStats({ dataset }: Props) {
  const summary = useQuery({
    queryKey: ["dataset-summary", dataset.id],
    queryFn: () =>
      unwrap(
        api.GET("/api/v1/datasets/{dataset_id}/summary", {
          params: { path: { dataset_id: dataset.id } },
        }),
      ),
  });
  const sets = useQuery({
    queryKey: ["label-sets", dataset.id],
    queryFn: () =>
      unwrap(api.GET("/api/v1/labels/sets", { params: { query: { dataset_id: dataset.id } } })),
  });
  const coverages = useQueries({
    queries: (sets.data ?? []).map((s) => ({
      queryKey: ["label-coverage", s.id],
      queryFn: () =>
        unwrap(
          api.GET("/api/v1/labels/sets/{label_set_id}/coverage", {
            params: { path: { label_set_id: s.id } },
          }),
        ),
    })),
  });
  const s = summary.data;
  return (
    <div className="dataset-stats">
      {summary.error && (
        <p role="alert" className="error">
          {summary.error.message}
        </p>
      )}
      {s && (
        <dl className="stats" aria-label="Statistics">
          <dt>Trajectories</dt>
          <dd>{s.trajectories}</dd>
          <dt>Transitions</dt>
          <dd>{s.transitions}</dd>
          <dt>Length min / mean / max</dt>
          <dd>
            {s.length_min} / {fixed(s.length_mean)} / {s.length_max}
          </dd>
          <dt>Return mean ± std</dt>
          <dd>
            {s.return_mean === null ? "– (no rewards)" : `${fixed(s.return_mean)} ± ${fixed(s.return_std)}`}
          </dd>
          <dt>Return min / max</dt>
          <dd>
            {fixed(s.return_min)} / {fixed(s.return_max)}
          </dd>
          {s.confidence_mean !== null && (
            <>
              <dt>Ground-truth confidence mean</dt>
              <dd>{fixed(s.confidence_mean, 3)}</dd>
            </>
          )}
        </dl>
      )}
      {s && s.sources.length > 0 && (
        <table className="grid" aria-label="Return per source">
          <thead>
            <tr>
              <th>Source</th>
              <th className="num">Trajectories</th>
              <th className="num">Transitions</th>
              <th className="num">Mean return</th>
            </tr>
          </thead>
          <tbody>
            {s.sources.map((g) => (
              <tr key={g.name}>
                <td>{g.name}</td>
                <td className="num">{g.trajectories}</td>
                <td className="num">{g.transitions}</td>
                <td className="num">{fixed(g.mean_return)}</td>
              </tr>
            ))}
          </tbody>
        </table>
      )}
      <h3>Label coverage</h3>
      {sets.data && sets.data.length === 0 && <p className="muted">No label sets yet.</p>}
      {sets.data && sets.data.length > 0 && (
        <table className="grid" aria-label="Label coverage">
          <thead>
            <tr>
              <th>Label set</th>
              <th className="num">Labeled steps</th>
              <th className="num">Labeled</th>
              <th className="num">Target</th>
              <th className="num">Optimal / sub-optimal</th>
            </tr>
          </thead>
          <tbody>
            {sets.data.map((set, i) => {
              const c = coverages[i]?.data;
              return (
                <tr key={set.id}>
                  <td>
                    {set.name} v{set.version}
                    {set.frozen ? " (frozen)" : ""}
                  </td>
                  <td className="num">{c ? `${c.labeled} / ${c.total}` : "…"}</td>
                  <td className="num">{c ? pct(c.fraction) : "…"}</td>
                  <td className="num">{pct(set.target_fraction)}</td>
                  <td className="num">{c ? `${c.optimal} / ${c.suboptimal}` : "…"}</td>
                </tr>
              );
            })}
          </tbody>
        </table>
      )}
    </div>
  );
}
