/** One run: live charts, valuation histograms, rollouts with 3D replay, config, log. */
import { useMutation, useQuery, useQueryClient } from "@tanstack/react-query";
import { useEffect, useState } from "react";
import { Link, useNavigate, useParams } from "react-router-dom";
import { api, unwrap } from "../../api/client";
import { allows, useAuth } from "../../auth";
import { ConfirmButton } from "../../components/ConfirmButton";
import { StatusBadge } from "../../components/StatusBadge";
import { ApiError } from "../../api/client";
import { NotFound } from "../../components/NotFound";
import { TaskFacts } from "../../components/TaskFacts";
import { formatNumber } from "../../lib/format";
import type { XAxis } from "../../lib/series";
import { actionsFor } from "../runs/RunsTable";
import { ConfigDownload } from "./ConfigDownload";
import { Rollouts } from "./Rollouts";
import { LabelSetName, RunDownloads, RunNotes, RunProgress, RunVersions } from "./RunExtras";
import { PaperResult } from "./PaperResult";
import { RunConfig } from "./RunConfig";
import { RunCharts } from "./RunCharts";
import { ACTIVE, useRun, useRunMetrics } from "./useRunData";
import { Valuation } from "./Valuation";

export function RunPage() {
  const raw = useParams().id ?? "";
  if (!/^\d{1,10}$/.test(raw) || Number(raw) < 1) {
    return <NotFound title="No such run" detail={`"${raw}" is not a run number; runs are numbered 1, 2, 3…`} />;
  }
  return <RunView key={raw} runId={Number(raw)} />;
}

function RunView({ runId }: { runId: number }) {
  const { role, user } = useAuth();
  const navigate = useNavigate();
  const queryClient = useQueryClient();
  const run = useRun(runId);
  const series = useRunMetrics(runId, run.data);
  const active = run.data ? ACTIVE.has(run.data.status) : false;
  const [axis, setAxis] = useState<XAxis>("timesteps");
  const [smoothing, setSmoothing] = useState(0);
  const [shown, setShown] = useState<number | "live" | null>(null);
  const [chosen, setChosen] = useState<number | null>(null);

  const rollouts = useQuery({
    queryKey: ["rollouts", runId],
    queryFn: () => unwrap(api.GET("/api/v1/runs/{run_id}/rollouts", { params: { path: { run_id: runId } } })),
    refetchInterval: active ? 2000 : false,
  });
  const log = useQuery({
    queryKey: ["log", runId],
    queryFn: () => unwrap(api.GET("/api/v1/runs/{run_id}/log", { params: { path: { run_id: runId } } })),
    refetchInterval: active ? 3000 : false,
  });
  // Rollouts and the log stop polling when the run ends: read them once more then.
  const status = run.data?.status;
  useEffect(() => {
    if (status && !ACTIVE.has(status)) {
      queryClient.invalidateQueries({ queryKey: ["rollouts", runId] });
      queryClient.invalidateQueries({ queryKey: ["log", runId] });
    }
  }, [status, runId, queryClient]);
  const act = useMutation({
    mutationFn: async (action: "cancel" | "retry" | "delete") => {
      const path = { params: { path: { run_id: runId } } };
      if (action === "cancel") await unwrap(api.POST("/api/v1/runs/{run_id}/cancel", path));
      if (action === "retry") await unwrap(api.POST("/api/v1/runs/{run_id}/retry", path));
      if (action === "delete") {
        await unwrap(api.DELETE("/api/v1/runs/{run_id}", path));
        navigate("/runs");
      }
    },
    onSettled: () => queryClient.invalidateQueries({ queryKey: ["run", runId] }),
  });

  if (run.error instanceof ApiError && run.error.status === 404) {
    return <NotFound title={`Run ${runId} does not exist`} detail="It may have been deleted, or the link has a wrong number." />;
  }
  if (run.error) return <p role="alert" className="error">{(run.error as Error).message}</p>;
  if (!run.data) return <p aria-busy="true">Loading run {runId}…</p>;
  const r = run.data;
  const config = r.config as { params?: { eps?: number }; seed?: number };
  const eps = config.params?.eps ?? 0.005;
  const canManage = allows(role, "researcher");
  const canEditNotes = role === "admin" || (canManage && user?.id === r.created_by_id);

  return (
    <article aria-labelledby="run-title">
      <div className="toolbar">
        <h1 id="run-title" className="clip" style={{ flex: 1 }} title={r.name || undefined}>
          Run {r.id}
          {r.name ? `: ${r.name}` : ""}
        </h1>
        {canManage &&
          actionsFor(r).map((action) =>
            action === "clone" ? (
              <button key={action} type="button" onClick={() => navigate(`/launch?from=${r.id}`)}>
                Clone
              </button>
            ) : action === "delete" || action === "cancel" ? (
              <ConfirmButton
                key={action}
                label={action === "delete" ? "Delete" : "Cancel"}
                confirmLabel={`Confirm ${action} run ${r.id}`}
                disabled={act.isPending}
                onConfirm={() => act.mutate(action)}
              />
            ) : (
              <button key={action} type="button" disabled={act.isPending} onClick={() => act.mutate(action)}>
                {action[0].toUpperCase() + action.slice(1)}
              </button>
            ),
          )}
      </div>
      {act.error && <p role="alert" className="error">{(act.error as Error).message}</p>}
      <dl className="summary panel">
        <div><dt>Status</dt><dd aria-label="Run status"><StatusBadge status={r.status} /></dd></div>
        <div><dt>Algorithm</dt><dd>{r.algo}</dd></div>
        <div className="wide"><dt>Environment</dt><dd>{r.env_id} <TaskFacts envId={r.env_id} /></dd></div>
        <div><dt>Seed</dt><dd>{config.seed ?? "—"}</dd></div>
        <div><dt>Score</dt><dd>{formatNumber(r.score)}</dd></div>
        <div className="wide">
          <dt>Progress</dt>
          <dd><RunProgress run={r} series={series} /></dd>
        </div>
        <div><dt>Labels</dt><dd aria-label="Label set"><LabelSetName run={r} /></dd></div>
        <div><dt>Attempt</dt><dd>{r.attempt}</dd></div>
        <div><dt>Tags</dt><dd>{r.tags.join(", ") || "—"}</dd></div>
        {r.parent_id && <div><dt>Cloned from</dt><dd><Link to={`/runs/${r.parent_id}`}>run {r.parent_id}</Link></dd></div>}
      </dl>
      <PaperResult run={r} />
      {r.error && (
        <section className="panel" aria-labelledby="error-title">
          <h2 id="error-title" className="error">Error</h2>
          <p className="error">{r.error}</p>
          {r.traceback && <pre className="log" aria-label="Traceback">{r.traceback}</pre>}
        </section>
      )}

      <section aria-labelledby="charts-title">
        <div className="toolbar">
          <h2 id="charts-title" style={{ flex: 1 }}>Training</h2>
          <label>
            Smoothing {smoothing.toFixed(2)}
            <input type="range" min={0} max={0.99} step={0.01} value={smoothing} onChange={(e) => setSmoothing(Number(e.target.value))} />
          </label>
          <label>
            X axis
            <select value={axis} onChange={(e) => setAxis(e.target.value as XAxis)}>
              <option value="timesteps">timesteps</option>
              <option value="wall">wall time</option>
              <option value="iteration">iteration</option>
            </select>
          </label>
        </div>
        {series === null ? (
          <p aria-busy="true">Loading metrics…</p>
        ) : series.length === 0 ? (
          <p className="muted">No metrics yet{active ? "; they appear as the run trains." : "."}</p>
        ) : (
          <RunCharts series={series} axis={axis} smoothing={smoothing} eps={eps} />
        )}
      </section>

      <section aria-labelledby="valuation-title">
        <h2 id="valuation-title">Confidence and promise</h2>
        <Valuation runId={runId} rollouts={rollouts.data ?? []} chosen={chosen} onChoose={setChosen} />
      </section>

      <section aria-labelledby="rollouts-title">
        <h2 id="rollouts-title">Rollouts</h2>
        <Rollouts runId={runId} rollouts={rollouts.data ?? []} shown={shown} onShow={setShown} live={active || (rollouts.data?.length ?? 0) > 0} />
      </section>

      <section aria-labelledby="notes-title">
        <h2 id="notes-title">Notes</h2>
        <RunNotes run={r} canEdit={canEditNotes} />
      </section>

      <section aria-labelledby="downloads-title">
        <h2 id="downloads-title">Downloads</h2>
        <RunDownloads run={r} />
      </section>

      <section aria-labelledby="config-title">
        <h2 id="config-title">Config</h2>
        <ConfigDownload run={r} />
        <RunConfig run={r} />
      </section>

      <section aria-labelledby="versions-title">
        <h2 id="versions-title">Code versions</h2>
        <RunVersions run={r} />
      </section>

      <section aria-labelledby="log-title">
        <h2 id="log-title">Log</h2>
        {log.data?.truncated && <p className="muted">The last {log.data.text.length} of {log.data.size} bytes.</p>}
        <pre className="log" aria-label="Run log">{log.data?.text || "No log yet."}</pre>
      </section>
    </article>
  );
}
