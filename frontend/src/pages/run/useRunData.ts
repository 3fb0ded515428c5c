/**
 * A run and its metric series, kept live: the whole series once, then the
 * server's event stream (`/runs/{id}/events`) appends new points and status
 * changes until the run ends.
 */
import { useQuery, useQueryClient } from "@tanstack/react-query";
import { useEffect, useRef, useState } from "react";
import { api, unwrap, type RunPublic } from "../../api/client";
import { mergeSeries, type Series } from "../../lib/series";

export const ACTIVE = new Set(["pending", "running"]);

export function useRun(runId: number) {
  return useQuery({
    queryKey: ["run", runId],
    retry: (count, error) => (error as { status?: number }).status !== 404 && count < 1,
    queryFn: () => unwrap(api.GET("/api/v1/runs/{run_id}", { params: { path: { run_id: runId } } })),
    refetchInterval: (q) => (q.state.data && ACTIVE.has(q.state.data.status) ? 5000 : false),
  });
}

export function useRunMetrics(runId: number, run: RunPublic | undefined) {
  // Metrics are read once the run is known to exist (no request for a missing run).
  const known = run !== undefined;
  const queryClient = useQueryClient();
  const [series, setSeries] = useState<Series[] | null>(null);
  const [lastStep, setLastStep] = useState<number | null>(null);
  const active = run ? ACTIVE.has(run.status) : false;

  const [loads, setLoads] = useState(0);
  useEffect(() => {
    if (!known) return;
    let live = true;
    unwrap(
      api.GET("/api/v1/runs/{run_id}/metrics", {
        params: { path: { run_id: runId }, query: { points: 5000 } },
      }),
    ).then(
      (body) => {
        if (!live) return;
        setSeries(body.series);
        setLastStep(body.last_step ?? -1);
      },
      () => {
        // The run itself says why (not found, signed out); the charts stay empty.
        if (live) setSeries([]);
      },
    );
    return () => {
      live = false;
    };
  }, [runId, loads, known]);
  useEffect(() => setSeries(null), [runId]);
  // However the end is noticed (stream or poll), read the whole series once more.
  const wasActive = useRef(active);
  useEffect(() => {
    if (wasActive.current && !active) setLoads((n) => n + 1);
    wasActive.current = active;
  }, [active]);

  const ready = series !== null;
  useEffect(() => {
    if (!ready || !active) return;
    const query = new URLSearchParams(); // the session cookie signs the stream
    if (lastStep !== null) query.set("since", String(lastStep));
    const stream = new EventSource(`/api/v1/runs/${runId}/events?${query}`);
    stream.addEventListener("metrics", (event) => {
      const batch = JSON.parse((event as MessageEvent).data) as { series: Series[] };
      setSeries((known) => mergeSeries(known ?? [], batch.series));
    });
    stream.addEventListener("status", (event) => {
      const next = JSON.parse((event as MessageEvent).data) as RunPublic;
      queryClient.setQueryData(["run", runId], next);
      if (!ACTIVE.has(next.status)) stream.close();
    });
    return () => stream.close();
    // The stream starts once per run becoming active; lastStep is its starting point.
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [runId, ready, active, queryClient]);

  return series;
}
