/**
 * Compare: curves of any metric of the chosen runs (`?ids=1,2,3&metric=`),
 * one chart per task, grouped by method, by tag, by a config field such as
 * the one a sweep varied (`group=field&field=params.disc_lr`) or not at all,
 * with the mean and a ±1 std band across a group's runs; the final scores as
 * a methods x tasks table; and the fields where the runs' configs differ.
 * Runs are pooled only when they share the settings that change a score
 * (`comparable.ts`): the page says which runs it kept apart and why, a mean
 * stops where its shortest run stops, the diff shows only the fields each
 * method reads, and ids that name no run are reported.
 */
import { useQueries, useQuery } from "@tanstack/react-query";
import { useMemo, useState } from "react";
import { Link, useSearchParams } from "react-router-dom";
import type uPlot from "uplot";
import { api, ApiError, unwrap, type RunPublic } from "../../api/client";
import { Chart, PALETTE } from "../../components/Chart";
import { ScoreTableView } from "./ScoreTableView";
import { StatusBadge } from "../../components/StatusBadge";
import { configDiff } from "../../lib/configDiff";
import { GROUP_LABEL, groupsOf, type GroupBy } from "./groups";
import { formatNumber } from "../../lib/format";
import { alignCurves, byKey, smooth, xValues } from "../../lib/series";
import { groupBy as groupOf, meanBand, scoreTable, type Curve } from "../../lib/stats";
import { mismatchMessage, parseIds, poolRuns, readsField, scoreSettings, splitMessage } from "./comparable";

const DEFAULT_METRIC = "eval/return_mean";

function metricTitle(metric: string): string {
  return metric === DEFAULT_METRIC ? "Evaluation return" : metric;
}

export function ComparePage() {
  const [params, setParams] = useSearchParams();
  const { ids, bad: badIds } = parseIds(params.get("ids") ?? "");
  const [smoothing, setSmoothing] = useState(0);
  const [showRuns, setShowRuns] = useState(false);
  const [idsText, setIdsText] = useState(ids.join(", "));
  const metric = params.get("metric") || DEFAULT_METRIC;
  const groupBy: GroupBy = (["algo", "tag", "field", "run"] as const).find((g) => g === params.get("group")) ?? "algo";
  const groupField = params.get("field") ?? "";
  const [allFields, setAllFields] = useState(false);
  const KEYS = [metric, "time/timesteps"];
  function setParam(name: string, value: string) {
    const next = new URLSearchParams(params);
    next.set(name, value);
    setParams(next, { replace: true });
  }
  const keyLists = useQueries({
    queries: ids.map((id) => ({
      queryKey: ["metric-keys", id],
      staleTime: 30_000,
      queryFn: () => unwrap(api.GET("/api/v1/runs/{run_id}/metrics/keys", { params: { path: { run_id: id } } })),
    })),
  });
  const allKeys = [...new Set(keyLists.flatMap((k) => k.data ?? []))].filter((k) => !k.startsWith("time/")).sort();

  const runs = useQuery({
    queryKey: ["runs", "compare", ids],
    enabled: ids.length > 0,
    // The run list's summaries carry no config (the diff needs it): each full record.
    queryFn: async () => {
      const got = await Promise.allSettled(
        ids.map((id) => unwrap(api.GET("/api/v1/runs/{run_id}", { params: { path: { run_id: id } } }))),
      );
      const data = got.flatMap((r) => (r.status === "fulfilled" ? [r.value] : []));
      const missing = got.flatMap((r, i) =>
        r.status === "rejected" ? [{ id: ids[i], why: r.reason instanceof ApiError && r.reason.status === 404 ? "no such run" : String((r.reason as Error).message) }] : [],
      );
      return { data: data.sort((a, b) => a.id - b.id), missing };
    },
  });
  const algorithms = useQuery({ queryKey: ["algorithms"], queryFn: () => unwrap(api.GET("/api/v1/algorithms")), staleTime: Infinity });
  const methods = algorithms.data ?? [];
  const datasets = useQuery({
    queryKey: ["datasets", "all"],
    queryFn: () => unwrap(api.GET("/api/v1/datasets", { params: { query: { limit: 500 } } })),
  });
  const datasetNames = new Map((datasets.data?.data ?? []).map((d) => [d.id, d.name]));
  const settingsOf = (r: RunPublic) => scoreSettings(r, methods.find((m) => m.name === r.algo), datasetNames);
  const metrics = useQueries({
    queries: ids.map((id) => ({
      queryKey: ["metrics", id, KEYS],
      queryFn: () =>
        unwrap(
          api.GET("/api/v1/runs/{run_id}/metrics", {
            params: { path: { run_id: id }, query: { keys: KEYS, points: 2000 } },
          }),
        ),
    })),
  });

  const curves = useMemo(() => {
    const out = new Map<number, Curve>();
    metrics.forEach((m, i) => {
      if (!m.data) return;
      const keyed = byKey(m.data.series);
      const ret = keyed[metric];
      if (!ret) return;
      out.set(ids[i], { x: xValues(ret.steps, "timesteps", { timesteps: keyed["time/timesteps"] }), y: ret.values });
    });
    return out;
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [metrics.map((m) => m.dataUpdatedAt).join(","), metric]);

  const list: RunPublic[] = runs.data?.data ?? [];
  const byEnv = groupOf(list, (r) => r.env_id);
  const chartPools = new Map([...byEnv].map(([env, runs]) => [env, poolRuns(runs, (r) => groupsOf(r, groupBy, groupField), settingsOf)]));
  const groupNames = [...new Set([...chartPools.values()].flatMap((p) => p.pools.map((pool) => pool.name)))];
  const color = (group: string) => PALETTE[groupNames.indexOf(group) % PALETTE.length];
  // Table I rows are methods, pooled the same way per task.
  const tablePools = [...byEnv.values()].flatMap((runs) => poolRuns(runs, (r) => [r.algo], settingsOf).pools);
  const tableRuns = tablePools.flatMap((p) => p.runs.map((r) => ({ algo: p.name, env_id: r.env_id, score: r.score })));
  const notices = [
    ...[...chartPools].flatMap(([env, { pools, splits }]) => [
      ...splits.map((s) => `On ${env}, ${splitMessage(s)}`),
      ...(groupBy === "run" ? [] : [mismatchMessage(env, pools)].filter((m): m is string => m !== null)),
    ]),
  ];
  const missing = [
    ...badIds.map((b) => `"${b}" is not a run id`),
    ...(runs.data?.missing ?? []).map((m) => `run ${m.id}: ${m.why}`),
  ];
  const diff = configDiff(list.map((r) => r.config), { all: allFields, reads: list.map((r) => readsField(methods, r.algo)) });

  return (
    <section aria-labelledby="compare-title">
      <h1 id="compare-title">Compare runs</h1>
      <form
        className="toolbar"
        onSubmit={(e) => {
          e.preventDefault();
          setParams({ ids: idsText.trim().split(/[\s,]+/).join(",") });
        }}
      >
        <label>
          Run ids
          <input value={idsText} onChange={(e) => setIdsText(e.target.value)} size={24} />
        </label>
        <button type="submit">Show</button>
        <label>
          Smoothing {smoothing.toFixed(2)}
          <input type="range" min={0} max={0.99} step={0.01} value={smoothing} onChange={(e) => setSmoothing(Number(e.target.value))} />
        </label>
        <label>
          Metric
          <select value={metric} onChange={(e) => setParam("metric", e.target.value)}>
            {[...new Set([DEFAULT_METRIC, ...allKeys])].map((k) => (
              <option key={k}>{k}</option>
            ))}
          </select>
        </label>
        <label>
          Group by
          <select value={groupBy} onChange={(e) => setParam("group", e.target.value)}>
            {(Object.keys(GROUP_LABEL) as GroupBy[]).map((g) => (
              <option key={g} value={g}>
                {GROUP_LABEL[g]}
              </option>
            ))}
          </select>
        </label>
        {groupBy === "field" && (
          <label>
            Field
            <input
              list="swept-fields"
              value={groupField}
              placeholder="params.disc_lr"
              onChange={(e) => setParam("field", e.target.value)}
            />
            <datalist id="swept-fields">
              {diff.map((row) => (
                <option key={row.key} value={row.key} />
              ))}
            </datalist>
          </label>
        )}
        <label className="check">
          <input type="checkbox" checked={showRuns} onChange={(e) => setShowRuns(e.target.checked)} /> Show each run
        </label>
      </form>
      {ids.length === 0 && <p className="muted">Select runs in the <Link to="/runs">runs table</Link> and press Compare.</p>}
      {runs.error && <p role="alert" className="error">{(runs.error as Error).message}</p>}
      {missing.length > 0 && (
        <p role="alert" className="warning" data-testid="bad-ids">
          Not compared: {missing.join("; ")}.
        </p>
      )}
      {notices.length > 0 && (
        <ul className="notices" aria-label="Runs kept apart">
          {notices.map((n) => (
            <li key={n} className="warning">
              {n}
            </li>
          ))}
        </ul>
      )}

      <div className="charts">
        {[...chartPools].map(([env, { pools }]) => {
          const lines: { x: number[]; y: number[] }[] = [];
          const series: uPlot.Series[] = [];
          const bands: uPlot.Band[] = [];
          const cut: string[] = [];
          for (const { name: algo, runs: members } of pools) {
            const withCurves = members.filter((r) => curves.has(r.id));
            const own = withCurves.map((r) => curves.get(r.id)!).map((c) => ({ x: c.x, y: smooth(c.y, smoothing) }));
            if (own.length === 0) continue;
            const band = meanBand(own, 100, { common: true });
            const ends = own.map((c) => c.x[c.x.length - 1]);
            if (Math.min(...ends) < Math.max(...ends)) {
              const shortest = withCurves[ends.indexOf(Math.min(...ends))];
              cut.push(`${algo}'s mean stops at ${Math.min(...ends).toLocaleString("en")} timesteps, where run ${shortest.id} stops`);
            }
            const base = series.length + 1;
            lines.push({ x: band.x, y: band.mean }, { x: band.x, y: band.hi }, { x: band.x, y: band.lo });
            series.push(
              { label: `${algo} mean (${own.length} run${own.length > 1 ? "s" : ""})`, stroke: color(algo), width: 2, spanGaps: true },
              { label: `${algo} +1 std`, stroke: `${color(algo)}44`, spanGaps: true, points: { show: false }, legend: false } as uPlot.Series,
              { label: `${algo} -1 std`, stroke: `${color(algo)}44`, spanGaps: true, points: { show: false }, legend: false } as uPlot.Series,
            );
            bands.push({ series: [base + 1, base + 2], fill: `${color(algo)}22` });
            if (showRuns && groupBy !== "run") {
              members.forEach((r) => {
                const c = curves.get(r.id);
                if (!c) return;
                lines.push({ x: c.x, y: smooth(c.y, smoothing) });
                series.push({ label: `run ${r.id}`, stroke: `${color(algo)}99`, width: 1, dash: [3, 3], spanGaps: true });
              });
            }
          }
          if (lines.length === 0) return <p key={env} className="muted">No {metric} points yet on {env}.</p>;
          return (
            <Chart
              key={env}
              title={`${metricTitle(metric)} on ${env}`}
              data={alignCurves(lines) as uPlot.AlignedData}
              series={series}
              bands={bands}
              xLabel="timesteps"
              yLabel={metric === DEFAULT_METRIC ? "return" : metric}
              height={280}
              caption={cut.length ? `${cut.join("; ")} (each mean averages all its runs).` : undefined}
            />
          );
        })}
      </div>

      {list.length > 0 && (
        <>
          <h2>Final scores (mean ± std over runs)</h2>
          <ScoreTableView table={scoreTable(tableRuns)} />
          <h2>Runs</h2>
          <table className="grid" aria-label="Compared runs">
            <thead>
              <tr>
                <th className="num">ID</th><th>Status</th><th>Algorithm</th><th>Environment</th><th>Dataset</th><th className="num">Budget</th><th>Labels</th><th className="num">Seed</th><th className="num">Score</th>
              </tr>
            </thead>
            <tbody>
              {list.map((r) => {
                const settings = settingsOf(r);
                return (
                <tr key={r.id}>
                  <td className="num"><Link to={`/runs/${r.id}`}>{r.id}</Link></td>
                  <td><StatusBadge status={r.status} /></td>
                  <td>{r.algo}</td>
                  <td>{r.env_id}</td>
                  <td className="clip" title={settings.dataset}>{settings.dataset}</td>
                  <td className="num">{settings.budget}</td>
                  <td>{settings.labels}</td>
                  <td className="num">{String((r.config as { seed?: number }).seed ?? "—")}</td>
                  <td className="num">{formatNumber(r.score)}</td>
                </tr>
                );
              })}
            </tbody>
          </table>
          <h2 id="diff-title">Config differences</h2>
          <label className="check">
            <input type="checkbox" checked={allFields} onChange={(e) => setAllFields(e.target.checked)} /> Show every field
          </label>
          {diff.length === 0 ? (
            <p className="muted">The compared runs have the same config{list.length < 2 ? " (only one run)" : ""}.</p>
          ) : (
            <div className="table-scroll">
              <table className="grid diff" aria-labelledby="diff-title">
                <thead>
                  <tr>
                    <th>Field</th>
                    {list.map((r) => (
                      <th key={r.id}>run {r.id}</th>
                    ))}
                  </tr>
                </thead>
                <tbody>
                  {diff.map((row) => (
                    <tr key={row.key}>
                      <th scope="row">{row.key}</th>
                      {row.values.map((v, i) => (
                        <td key={list[i].id} className={v === null || !row.read[i] ? "muted" : undefined}>
                          {row.read[i] ? (v ?? "—") : `not read by ${list[i].algo}`}
                        </td>
                      ))}
                    </tr>
                  ))}
                </tbody>
              </table>
            </div>
          )}
        </>
      )}
    </section>
  );
}
