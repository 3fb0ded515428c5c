/**
 * The Labeling page: pick a dataset, a label set and a trajectory (or the
 * suggested one), then label it in the workbench. The choice lives in the URL
 * (`/labeling?dataset=1&set=2&trajectory=3`), so the Datasets page links here.
 */
import { useMutation, useQuery, useQueryClient } from "@tanstack/react-query";
import { useState, type FormEvent } from "react";
import { useSearchParams } from "react-router-dom";
import { api, unwrap } from "../../api/client";
import {
  createSet,
  fetchCoverage,
  fetchSegments,
  fetchSets,
  fetchSuggestion,
  keys,
  newVersion,
  type LabelSet,
} from "./api";
import { Progress } from "./Progress";
import { Workbench } from "./Workbench";
import "./labeling.css";

const num = (value: string | null) => (value === null || value === "" ? null : Number(value));

function NewSetForm({ datasetId, onMade }: { datasetId: number; onMade: (s: LabelSet) => void }) {
  const client = useQueryClient();
  const [name, setName] = useState("labels");
  const [target, setTarget] = useState(0.2);
  const make = useMutation({
    mutationFn: () => createSet(datasetId, name, target),
    onSuccess: (made) => {
      void client.invalidateQueries({ queryKey: keys.sets(datasetId) });
      onMade(made);
    },
  });
  const submit = (e: FormEvent) => {
    e.preventDefault();
    make.mutate();
  };
  return (
    <form className="toolbar" onSubmit={submit} aria-label="New label set">
      <label>
        Label set name
        <input value={name} onChange={(e) => setName(e.target.value)} required maxLength={200} />
      </label>
      <label>
        Target labeled fraction
        <input
          type="number"
          min={0}
          max={1}
          step={0.01}
          value={target}
          onChange={(e) => setTarget(e.target.valueAsNumber)}
        />
      </label>
      <button type="submit" className="primary" disabled={make.isPending}>
        Create label set
      </button>
      {make.error && (
        <span role="alert" className="error">
          {make.error.message}
        </span>
      )}
    </form>
  );
}

export function LabelingPage() {
  const client = useQueryClient();
  const [params, setParams] = useSearchParams();
  const datasetId = num(params.get("dataset"));
  const setIdParam = num(params.get("set"));
  const trajectory = num(params.get("trajectory")) ?? 0;
  const choose = (changes: Record<string, number | null>) => {
    const next = new URLSearchParams(params);
    for (const [key, value] of Object.entries(changes)) {
      if (value === null) next.delete(key);
      else next.set(key, String(value));
    }
    setParams(next, { replace: true });
  };

  const datasets = useQuery({
    queryKey: ["datasets"],
    queryFn: () => unwrap(api.GET("/api/v1/datasets", { params: { query: { limit: 500 } } })),
  });
  const sets = useQuery({
    queryKey: keys.sets(datasetId ?? -1),
    queryFn: () => fetchSets(datasetId as number),
    enabled: datasetId !== null,
  });
  const labelSet =
    sets.data?.find((s) => s.id === setIdParam) ??
    (setIdParam === null ? sets.data?.filter((s) => !s.frozen).at(-1) ?? sets.data?.at(-1) : undefined);
  const setId = labelSet?.id ?? null;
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
  const segments = useQuery({
    queryKey: keys.segments(setId ?? -1),
    queryFn: () => fetchSegments(setId as number),
    enabled: setId !== null,
  });
  const coverage = useQuery({
    queryKey: keys.coverage(setId ?? -1),
    queryFn: () => fetchCoverage(setId as number),
    enabled: setId !== null,
  });
  const suggestion = useQuery({
    queryKey: keys.suggestion(setId ?? -1),
    queryFn: () => fetchSuggestion(setId as number),
    enabled: setId !== null,
  });
  const version = useMutation({
    mutationFn: (id: number) => newVersion(id),
    onSuccess: (made) => {
      void client.invalidateQueries({ queryKey: keys.sets(made.dataset_id) });
      choose({ set: made.id });
    },
  });

  const current = useQuery({
    queryKey: ["trajectory", datasetId, trajectory],
    queryFn: () =>
      unwrap(
        api.GET("/api/v1/datasets/{dataset_id}/trajectories", {
          params: { path: { dataset_id: datasetId as number }, query: { offset: trajectory, limit: 1 } },
        }),
      ),
    enabled: datasetId !== null,
  });
  const traj = current.data?.data[0];
  const many = (trajectories.data?.count ?? 0) > (trajectories.data?.data.length ?? 0);
  const labeledIn = (k: number) =>
    (segments.data ?? []).filter((s) => s.trajectory === k).reduce((n, s) => n + s.t1 - s.t0, 0);

  return (
    <div className="labeling-page">
      <h1>Labeling</h1>
      <div className="toolbar">
        <label>
          Dataset
          <select
            value={datasetId ?? ""}
            onChange={(e) => choose({ dataset: num(e.target.value), set: null, trajectory: 0 })}
          >
            <option value="">choose a dataset</option>
            {datasets.data?.data.map((d) => (
              <option key={d.id} value={d.id}>
                {d.name} ({d.env_id}, {d.n_trajectories} trajectories)
              </option>
            ))}
          </select>
        </label>
        {sets.data && sets.data.length > 0 && (
          <label>
            Label set
            <select value={setId ?? ""} onChange={(e) => choose({ set: num(e.target.value) })}>
              {sets.data.map((s) => (
                <option key={s.id} value={s.id}>
                  {s.name} v{s.version}
                  {s.frozen ? " (frozen)" : ""}
                </option>
              ))}
            </select>
          </label>
        )}
        {trajectories.data && !many && (
          <label>
            Trajectory
            <select value={trajectory} onChange={(e) => choose({ trajectory: Number(e.target.value) })}>
              {trajectories.data.data.map((t) => (
                <option key={t.index} value={t.index}>
                  {t.index} · {t.length} steps · {labeledIn(t.index)} labeled
                </option>
              ))}
            </select>
          </label>
        )}
        {trajectories.data && many && (
          <label>
            Trajectory (of {trajectories.data.count})
            <input
              type="number"
              min={0}
              max={trajectories.data.count - 1}
              value={trajectory}
              onChange={(e) => Number.isInteger(e.target.valueAsNumber) && choose({ trajectory: e.target.valueAsNumber })}
            />
          </label>
        )}
      </div>
      {datasets.error && (
        <p role="alert" className="error">
          {datasets.error.message}
        </p>
      )}
      {datasetId !== null && sets.data && sets.data.length === 0 && (
        <NewSetForm datasetId={datasetId} onMade={(s) => choose({ set: s.id })} />
      )}
      {labelSet?.frozen && (
        <p className="panel">
          This version is frozen (a run used it).{" "}
          <button type="button" onClick={() => version.mutate(labelSet.id)} disabled={version.isPending}>
            Make an editable version
          </button>
        </p>
      )}
      {setId !== null && (
        <Progress
          coverage={coverage.data}
          suggestion={suggestion.data}
          current={trajectory}
          onPick={(k) => choose({ trajectory: k })}
        />
      )}
      {setId !== null && datasetId !== null && traj && segments.data && (
        <Workbench
          key={`${setId}-${trajectory}`}
          datasetId={datasetId}
          setId={setId}
          editable={!labelSet?.frozen}
          trajectory={trajectory}
          length={traj.length}
          segments={segments.data}
        />
      )}
    </div>
  );
}
