/** The run page's progress line, label set, downloads, code versions and note. */
import { useMutation, useQuery, useQueryClient } from "@tanstack/react-query";
import { useEffect, useState } from "react";
import { Link } from "react-router-dom";
import { api, unwrap, type RunPublic } from "../../api/client";
import { byKey, type Series } from "../../lib/series";
import { progressText, runProgress, speedText } from "../../lib/progress";
import { saveRunFile } from "./download";
import { ACTIVE } from "./useRunData";
import { versionRows } from "./versions";

function last(s: Series | undefined): number | null {
  return s && s.values.length ? s.values[s.values.length - 1] : null;
}

/** Re-render every second while `on` (elapsed time and ETA move on their own). */
function useClock(on: boolean): number {
  const [now, setNow] = useState(Date.now());
  useEffect(() => {
    if (!on) return;
    const timer = setInterval(() => setNow(Date.now()), 1000);
    return () => clearInterval(timer);
  }, [on]);
  return now;
}

export function RunProgress({ run, series }: { run: RunPublic; series: Series[] | null }) {
  const keyed = byKey(series ?? []);
  const now = useClock(run.status === "running");
  const p = runProgress(run, { timesteps: last(keyed["time/timesteps"]), stepsPerS: last(keyed["perf/steps_per_s"]) }, now);
  return (
    <div className="progress-cell">
      <progress aria-label="Progress" max={p.total || 1} value={p.total ? p.done : 0} />{" "}
      <span data-testid="progress-text">{progressText(p)}</span>
      <div className="muted" data-testid="progress-speed">{speedText(p, run.status)}</div>
    </div>
  );
}

export function LabelSetName({ run }: { run: RunPublic }) {
  const id = run.label_set_id;
  const set = useQuery({
    queryKey: ["label-set", id],
    enabled: id !== null,
    staleTime: 60_000,
    queryFn: () => unwrap(api.GET("/api/v1/labels/sets/{label_set_id}", { params: { path: { label_set_id: id! } } })),
  });
  const algorithms = useQuery({ queryKey: ["algorithms"], queryFn: () => unwrap(api.GET("/api/v1/algorithms")), staleTime: Infinity });
  const reads = algorithms.data?.find((a) => a.name === run.algo)?.reads_labels;
  const fraction = (run.config as { label_fraction?: number }).label_fraction;
  if (id === null && reads === false) return <>no labels ({run.algo} reads none)</>;
  if (id === null) {
    return <>simulated, {fraction !== undefined ? `${Math.round(100 * fraction)} %` : "the default fraction"} of the steps</>;
  }
  if (!set.data) return <>label set {id}</>;
  return (
    <Link to={`/labeling?dataset=${set.data.dataset_id}&set=${id}`}>
      {set.data.name} v{set.data.version}
    </Link>
  );
}

const FILES = [
  { name: "policy", label: "Final policy (.zip)" },
  { name: "checkpoint", label: "Latest checkpoint (.zip)" },
  { name: "config", label: "Config (.json)" },
  { name: "metrics.csv", label: "Metrics (.csv)" },
  { name: "versions", label: "Versions (.json)" },
] as const;

export function RunDownloads({ run }: { run: RunPublic }) {
  const [problem, setProblem] = useState<string | null>(null);
  async function download(name: (typeof FILES)[number]["name"]) {
    setProblem(null);
    setProblem(await saveRunFile(run.id, name));
  }
  return (
    <div>
      <div className="toolbar">
        {FILES.map((f) => (
          <button key={f.name} type="button" onClick={() => download(f.name)}>
            {f.label}
          </button>
        ))}
      </div>
      {problem && <p role="alert" className="error">{problem}</p>}
    </div>
  );
}

/** The code the run was made with: the worker stores `versions.json` when the run ends. */
export function RunVersions({ run }: { run: RunPublic }) {
  const ended = !ACTIVE.has(run.status);
  const versions = useQuery({
    queryKey: ["run-versions", run.id, run.status],
    enabled: ended,
    staleTime: 60_000,
    retry: false,
    queryFn: async () => {
      const answer = await api.GET("/api/v1/runs/{run_id}/files/{name}", {
        params: { path: { run_id: run.id, name: "versions" } },
        parseAs: "json",
      });
      return answer.response.ok ? versionRows(answer.data) : [];
    },
  });
  const rows = versions.data ?? [];
  if (!rows.length) {
    return (
      <p className="muted" data-testid="run-versions">
        {ended ? "Not recorded for this run." : "Recorded when the run ends."}
      </p>
    );
  }
  return (
    <dl className="summary" data-testid="run-versions">
      {rows.map(([label, value]) => (
        <div key={label}>
          <dt>{label}</dt> <dd>{value}</dd>
        </div>
      ))}
    </dl>
  );
}

export function RunNotes({ run, canEdit }: { run: RunPublic; canEdit: boolean }) {
  const queryClient = useQueryClient();
  const [text, setText] = useState(run.notes ?? "");
  const [saved, setSaved] = useState(false);
  useEffect(() => setText(run.notes ?? ""), [run.notes]);
  const save = useMutation({
    mutationFn: () => unwrap(api.PUT("/api/v1/runs/{run_id}/notes", { params: { path: { run_id: run.id } }, body: { notes: text } })),
    onSuccess: (next) => {
      queryClient.setQueryData(["run", run.id], next);
      setSaved(true);
    },
  });
  if (!canEdit) {
    return run.notes ? <p className="notes">{run.notes}</p> : <p className="muted">No note.</p>;
  }
  return (
    <form
      className="notes-form"
      onSubmit={(e) => {
        e.preventDefault();
        setSaved(false);
        save.mutate();
      }}
    >
      <textarea
        aria-label="Run notes"
        rows={3}
        value={text}
        maxLength={20000}
        placeholder="What this run tests, what you saw…"
        onChange={(e) => {
          setText(e.target.value);
          setSaved(false);
        }}
      />
      <div className="toolbar">
        <button type="submit" disabled={save.isPending || text === (run.notes ?? "")}>
          Save note
        </button>
        {saved && <span role="status" className="muted">Note saved.</span>}
        {save.error && <span role="alert" className="error">{(save.error as Error).message}</span>}
      </div>
    </form>
  );
}
