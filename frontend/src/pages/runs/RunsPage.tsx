/** Runs: filters, sorting and paging on the server, live refresh, actions, compare. */
import { keepPreviousData, useMutation, useQuery, useQueryClient } from "@tanstack/react-query";
import { useState } from "react";
import { Link, useNavigate, useSearchParams } from "react-router-dom";
import { api, unwrap, type RunSummary } from "../../api/client";
import { allows, useAuth } from "../../auth";
import { RunsTable, type RunAction, type Sort, type SortKey } from "./RunsTable";

const STATUSES = ["pending", "running", "succeeded", "failed", "errored", "cancelled", "lost"] as const;
type Status = (typeof STATUSES)[number];
const PAGE_SIZES = [25, 50, 100, 500];

/** `ablation, hopper` → every run with a tag containing each part. */
export function splitTags(text: string): string[] | undefined {
  const parts = text.split(",").map((t) => t.trim()).filter(Boolean);
  return parts.length ? parts : undefined;
}

export function RunsPage() {
  const { role } = useAuth();
  const canManage = allows(role, "researcher");
  const navigate = useNavigate();
  const queryClient = useQueryClient();
  const [params, setParams] = useSearchParams();
  const [selected, setSelected] = useState<Set<number>>(new Set());
  const [message, setMessage] = useState<string | null>(null);

  const filters = {
    status: params.get("status") ?? "",
    algo: params.get("algo") ?? "",
    env_id: params.get("env_id") ?? "",
    tag: params.get("tag") ?? "",
    q: params.get("q") ?? "",
    sweep_id: Number(params.get("sweep_id")) || null,
  };
  const sort: Sort = {
    key: (params.get("sort") as SortKey) || "id",
    order: params.get("order") === "asc" ? "asc" : "desc",
  };
  const size = Number(params.get("size")) || 50;
  const page = Math.max(0, Number(params.get("page")) || 0);

  function update(changes: Record<string, string>, keepPage = false) {
    const next = new URLSearchParams(params);
    for (const [k, v] of Object.entries(changes)) {
      if (v) next.set(k, v);
      else next.delete(k);
    }
    if (!keepPage) next.delete("page");
    setParams(next, { replace: true });
  }

  const query = {
    status: filters.status ? [filters.status as Status] : undefined,
    algo: filters.algo || undefined,
    env_id: filters.env_id || undefined,
    tag: splitTags(filters.tag),
    q: filters.q || undefined,
    sweep_id: filters.sweep_id ?? undefined,
    sort: sort.key,
    order: sort.order,
    offset: page * size,
    limit: size,
  };
  const runs = useQuery({
    queryKey: ["runs", query],
    queryFn: () => unwrap(api.GET("/api/v1/runs", { params: { query } })),
    placeholderData: keepPreviousData,
    refetchInterval: (q) =>
      q.state.data?.data.some((r) => r.status === "pending" || r.status === "running") ? 2000 : 10000,
  });
  const algorithms = useQuery({
    queryKey: ["algorithms"],
    queryFn: () => unwrap(api.GET("/api/v1/algorithms")),
    staleTime: Infinity,
  });
  const envs = useQuery({
    queryKey: ["envs"],
    queryFn: () => unwrap(api.GET("/api/v1/envs")),
    staleTime: Infinity,
  });

  const act = useMutation({
    mutationFn: async ({ action, run }: { action: RunAction; run: RunSummary }) => {
      const path = { params: { path: { run_id: run.id } } };
      if (action === "cancel") await unwrap(api.POST("/api/v1/runs/{run_id}/cancel", path));
      if (action === "retry") await unwrap(api.POST("/api/v1/runs/{run_id}/retry", path));
      if (action === "delete") await unwrap(api.DELETE("/api/v1/runs/{run_id}", path));
      return `${action === "delete" ? "Deleted" : action === "cancel" ? "Cancelled" : "Retried"} run ${run.id}`;
    },
    onSuccess: (text) => setMessage(text),
    onError: (err) => setMessage((err as Error).message),
    onSettled: () => queryClient.invalidateQueries({ queryKey: ["runs"] }),
  });

  function onAction(action: RunAction, run: RunSummary) {
    if (action === "clone") navigate(`/launch?from=${run.id}`);
    else act.mutate({ action, run });
  }

  function toggle(id: number) {
    setSelected((old) => {
      const next = new Set(old);
      if (next.has(id)) next.delete(id);
      else next.add(id);
      return next;
    });
  }

  const count = runs.data?.count ?? 0;
  const pages = Math.max(1, Math.ceil(count / size));
  return (
    <section aria-labelledby="runs-title">
      <div className="toolbar">
        <h1 id="runs-title" style={{ flex: 1 }}>
          Runs
        </h1>
        {canManage && (
          <Link to="/launch" className="button">
            Launch a run
          </Link>
        )}
        <button
          type="button"
          className="primary"
          disabled={selected.size < 1}
          onClick={() => navigate(`/compare?ids=${[...selected].sort((a, b) => a - b).join(",")}`)}
        >
          Compare selected ({selected.size})
        </button>
      </div>
      <div className="toolbar" role="search">
        <div className="filter">
          <label htmlFor="filter-status">Status</label>
          <select id="filter-status" value={filters.status} onChange={(e) => update({ status: e.target.value })}>
            <option value="">any</option>
            {STATUSES.map((s) => (
              <option key={s}>{s}</option>
            ))}
          </select>
        </div>
        <div className="filter">
          <label htmlFor="filter-algo">Algorithm</label>
          <select id="filter-algo" value={filters.algo} onChange={(e) => update({ algo: e.target.value })}>
            <option value="">any</option>
            {algorithms.data?.map((a) => (
              <option key={a.name}>{a.name}</option>
            ))}
          </select>
        </div>
        <div className="filter">
          <label htmlFor="filter-env">Environment</label>
          <select id="filter-env" value={filters.env_id} onChange={(e) => update({ env_id: e.target.value })}>
            <option value="">any</option>
            {envs.data?.map((e) => (
              <option key={e.env_id}>{e.env_id}</option>
            ))}
          </select>
        </div>
        <div className="filter">
          <label htmlFor="filter-tag">Tags contain</label>
          <input
            id="filter-tag"
            value={filters.tag}
            onChange={(e) => update({ tag: e.target.value })}
            size={14}
            placeholder="abl, hopper"
            title="Parts of tags, separated by commas: a run matches when it has a tag containing each part."
          />
        </div>
        <div className="filter">
          <label htmlFor="filter-q">Name contains</label>
          <input id="filter-q" type="search" value={filters.q} onChange={(e) => update({ q: e.target.value })} size={14} />
        </div>
        <div className="filter">
          <label htmlFor="filter-size">Rows per page</label>
          <select id="filter-size" value={size} onChange={(e) => update({ size: e.target.value })}>
            {PAGE_SIZES.map((n) => (
              <option key={n}>{n}</option>
            ))}
          </select>
        </div>
      </div>
      {filters.sweep_id && (
        <p className="muted">
          Runs of sweep {filters.sweep_id}.{" "}
          <button type="button" onClick={() => update({ sweep_id: "" })}>
            Show all runs
          </button>
        </p>
      )}
      {message && (
        <p role="status" className="muted">
          {message}
        </p>
      )}
      {runs.error && (
        <p role="alert" className="error">
          {(runs.error as Error).message}
        </p>
      )}
      {runs.data && count > 0 && (
        <div className="table-scroll">
        <RunsTable
          runs={runs.data.data}
          selected={selected}
          onToggle={toggle}
          sort={sort}
          onSort={(s) => update({ sort: s.key, order: s.order })}
          canManage={canManage}
          onAction={onAction}
          busy={act.isPending ? act.variables?.run.id : null}
        />
        </div>
      )}
      {runs.data && count === 0 && (
        <EmptyRuns filtered={Object.values(filters).some(Boolean)} canLaunch={canManage} onClear={() => setParams(new URLSearchParams(), { replace: true })} />
      )}
      <nav className="pager" aria-label="Pages">
        <button type="button" disabled={page === 0} onClick={() => update({ page: String(page - 1) }, true)}>
          Previous page
        </button>
        <span>
          Page {page + 1} of {pages} · {count} runs
        </span>
        <button
          type="button"
          disabled={page + 1 >= pages}
          onClick={() => update({ page: String(page + 1) }, true)}
        >
          Next page
        </button>
      </nav>
    </section>
  );
}

export function EmptyRuns({ filtered, canLaunch, onClear }: { filtered: boolean; canLaunch: boolean; onClear: () => void }) {
  if (filtered) {
    return (
      <p className="muted">
        No run matches these filters.{" "}
        <button type="button" onClick={onClear}>
          Clear the filters
        </button>
      </p>
    );
  }
  return (
    <div className="panel empty-state">
      <h2>No runs yet</h2>
      {canLaunch ? (
        <p>
          Train a first policy: <Link to="/launch">launch a run</Link>. The quick preset trains PCAIL on the bundled
          Pendulum demonstrations in a few minutes, with evaluations to chart.
        </p>
      ) : (
        <p>Runs appear here once a researcher launches one. Meanwhile you can label demonstrations on the Labeling page.</p>
      )}
    </div>
  );
}
