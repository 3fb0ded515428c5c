/**
 * The Datasets page: the registered datasets, the chosen one's statistics
 * (overall and per source, label coverage of each label set), an upload form
 * (researchers), and its trajectories with per-step charts. The chosen dataset
 * and trajectory live in the URL (`/datasets?dataset=1&trajectory=3`).
 */
import { useMutation, useQuery, useQueryClient } from "@tanstack/react-query";
import { useState } from "react";
import { Link, useSearchParams } from "react-router-dom";
import { api, unwrap } from "../../api/client";
import { allows, useAuth } from "../../auth";
import { DatasetStats } from "./DatasetStats";
import { TrajectoryView } from "./TrajectoryView";
import { UploadForm } from "./UploadForm";
import "./datasets.css";

const fixed = (x: number | null | undefined, digits = 1) =>
  x === null || x === undefined ? "–" : x.toFixed(digits);

export function DatasetsPage() {
  const { role } = useAuth();
  const [params, setParams] = useSearchParams();
  const datasetId = params.get("dataset") ? Number(params.get("dataset")) : null;
  const trajectory = params.get("trajectory") ? Number(params.get("trajectory")) : null;
  const choose = (dataset: number | null, traj: number | null = null) => {
    const next = new URLSearchParams();
    if (dataset !== null) next.set("dataset", String(dataset));
    if (traj !== null) next.set("trajectory", String(traj));
    setParams(next, { replace: true });
  };
  const datasets = useQuery({
    queryKey: ["datasets"],
    queryFn: () => unwrap(api.GET("/api/v1/datasets", { params: { query: { limit: 500 } } })),
  });
  const trajectories = useQuery({
    queryKey: ["trajectories", datasetId],
    queryFn: () =>
      unwrap(
        api.GET("/api/v1/datasets/{dataset_id}/trajectories", {
          params: { path: { dataset_id: datasetId as number }, query: { limit: 500 } },
        }),
      ),
    enabled: datasetId !== null,
  });
  const chosen = datasets.data?.data.find((d) => d.id === datasetId);
  const queryClient = useQueryClient();
  const [confirming, setConfirming] = useState(false);
  const [message, setMessage] = useState<{ text: string; bad?: boolean } | null>(null);
  const remove = useMutation({
    mutationFn: async (what: { dataset: number; name: string; trajectory?: number }) => {
      if (what.trajectory === undefined) {
        await unwrap(api.DELETE("/api/v1/datasets/{dataset_id}", { params: { path: { dataset_id: what.dataset } } }));
        return `Deleted dataset "${what.name}".`;
      }
      await unwrap(
        api.DELETE("/api/v1/datasets/{dataset_id}/trajectories/{index}", {
          params: { path: { dataset_id: what.dataset, index: what.trajectory } },
        }),
      );
      return `Deleted trajectory ${what.trajectory} of "${what.name}".`;
    },
    onSuccess: (text, what) => {
      setMessage({ text });
      setConfirming(false);
      if (what.trajectory === undefined) choose(null);
      else choose(what.dataset);
      void queryClient.invalidateQueries({ queryKey: ["datasets"] });
      void queryClient.invalidateQueries({ queryKey: ["trajectories", what.dataset] });
      void queryClient.invalidateQueries({ queryKey: ["dataset-summary", what.dataset] });
    },
    onError: (err) => {
      setMessage({ text: (err as Error).message, bad: true });
      setConfirming(false);
    },
  });
  const lastIndex = trajectories.data ? Math.max(-1, ...trajectories.data.data.map((t) => t.index)) : -1;

  return (
    <div className="datasets-page">
      <h1>Datasets</h1>
      {datasets.error && (
        <p role="alert" className="error">
          {datasets.error.message}
        </p>
      )}
      {message && (
        <p role={message.bad ? "alert" : "status"} className={message.bad ? "error" : "ok"}>
          {message.text}
        </p>
      )}
      <div className="table-scroll">
      <table className="grid" aria-label="Datasets">
        <thead>
          <tr>
            <th>Name</th>
            <th>Task</th>
            <th>Source</th>
            <th className="num">Trajectories</th>
            <th className="num">Transitions</th>
            <th className="num">Mean return</th>
            <th>Added</th>
          </tr>
        </thead>
        <tbody>
          {datasets.data?.data.map((d) => (
            <tr key={d.id} className={d.id === datasetId ? "selected" : ""}>
              <td>
                <button type="button" className="link" onClick={() => choose(d.id)} aria-pressed={d.id === datasetId}>
                  {d.name}
                </button>
              </td>
              <td>{d.env_id}</td>
              <td>{d.source}</td>
              <td className="num">{d.n_trajectories}</td>
              <td className="num">{d.n_transitions}</td>
              <td className="num">{fixed(d.stats.return_mean as number | undefined)}</td>
              <td>{new Date(d.created_at).toLocaleString()}</td>
            </tr>
          ))}
        </tbody>
      </table>
      </div>
      {datasets.data && datasets.data.count === 0 && <p className="muted">No datasets yet.</p>}
      {allows(role, "researcher") && <UploadForm onUploaded={(id) => choose(id)} />}

      {chosen && (
        <section aria-label={`Dataset ${chosen.name}`}>
          <h2>
            {chosen.name} <span className="muted">({chosen.env_id})</span>{" "}
            <Link to={`/labeling?dataset=${chosen.id}`}>Label this dataset</Link>
          </h2>
          {allows(role, "researcher") && (
            <p>
              {confirming ? (
                <button type="button" className="danger" disabled={remove.isPending} onClick={() => remove.mutate({ dataset: chosen.id, name: chosen.name })}>
                  Confirm: delete dataset {chosen.name}
                </button>
              ) : (
                <button type="button" className="danger" onClick={() => setConfirming(true)}>
                  Delete this dataset
                </button>
              )}{" "}
              <span className="muted">Its owner (or an admin) may, when no run uses it.</span>
            </p>
          )}
          <DatasetStats dataset={chosen} />
          <h2>Trajectories</h2>
          <table className="grid trajectories" aria-label="Trajectories">
            <thead>
              <tr>
                <th>Trajectory</th>
                <th className="num">Steps</th>
                <th className="num">Return</th>
                <th>Source</th>
                {chosen.source === "drive" && <th>Mistake?</th>}
              </tr>
            </thead>
            <tbody>
              {trajectories.data?.data.map((t) => (
                <tr key={t.index} className={t.index === trajectory ? "selected" : ""}>
                  <td>
                    <button
                      type="button"
                      className="link"
                      aria-pressed={t.index === trajectory}
                      onClick={() => choose(chosen.id, t.index)}
                    >
                      Trajectory {t.index}
                    </button>
                  </td>
                  <td className="num">{t.length}</td>
                  <td className="num">{fixed(t.ret)}</td>
                  <td>{String(t.meta.demonstrator ?? t.meta.operator ?? "–")}</td>
                  {chosen.source === "drive" && (
                    <td>
                      {t.index === lastIndex && (
                        <button
                          type="button"
                          className="danger"
                          disabled={remove.isPending}
                          onClick={() => remove.mutate({ dataset: chosen.id, name: chosen.name, trajectory: t.index })}
                        >
                          Delete trajectory {t.index}
                        </button>
                      )}
                    </td>
                  )}
                </tr>
              ))}
            </tbody>
          </table>
          {trajectories.data && trajectories.data.count > trajectories.data.data.length && (
            <p className="muted">
              The first {trajectories.data.data.length} of {trajectories.data.count} trajectories.
            </p>
          )}
          {trajectory !== null && <TrajectoryView datasetId={chosen.id} trajectory={trajectory} />}
        </section>
      )}
    </div>
  );
}
