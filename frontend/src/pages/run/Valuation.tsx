/**
 * Histograms of PCAIL's confidence and promise at a chosen iteration, over
 * the demonstrations (the recording carries the assessor's scores of up to
 * 4096 evenly spaced demonstration samples, `demo_confidence`/`demo_promise`)
 * or, for recordings without them, over the evaluation episode's own steps.
 */
import { useQuery } from "@tanstack/react-query";
import type uPlot from "uplot";
import { api, unwrap, type Schemas } from "../../api/client";
import { Chart, PALETTE } from "../../components/Chart";
import { histogram, mean } from "../../lib/stats";
import { valuation } from "./valuation";

type Rollout = Schemas["RolloutPublic"];
const BINS = 20;

export function Valuation({ runId, rollouts, chosen, onChoose }: {
  runId: number;
  rollouts: Rollout[];
  chosen: number | null;
  onChoose: (id: number) => void;
}) {
  // By default the newest evaluation's first episode: the one that carries the demonstrations' scores.
  const rollout =
    rollouts.find((r) => r.id === chosen) ?? [...rollouts].reverse().find((r) => r.episode === 0) ?? rollouts[rollouts.length - 1];
  const recording = useQuery({
    queryKey: ["recording", runId, rollout?.id],
    enabled: rollout !== undefined,
    staleTime: Infinity,
    queryFn: () =>
      unwrap(
        api.GET("/api/v1/runs/{run_id}/rollouts/{rollout_id}/recording", {
          params: { path: { run_id: runId, rollout_id: rollout!.id } },
        }),
      ) as Promise<Record<string, unknown>>,
  });
  if (!rollout) return <p className="muted">No evaluation episode recorded yet.</p>;
  const scores = ["confidence", "promise"].map((key) => valuation(recording.data, key));
  return (
    <div>
      <label>
        Iteration{" "}
        <select value={rollout.id} onChange={(e) => onChoose(Number(e.target.value))}>
          {rollouts.map((r) => (
            <option key={r.id} value={r.id}>
              {String((r.info as { iteration?: number }).iteration ?? r.step)} (episode {r.episode}
              {r.episode === 0 ? ", with the demonstrations" : ""})
            </option>
          ))}
        </select>
      </label>
      {recording.error && <p role="alert" className="error">{(recording.error as Error).message}</p>}
      <div className="charts">
        {scores.map(({ key, values, over }, i) => {
          if (recording.data && values.length === 0) {
            return (
              <p key={key} className="muted">
                This method records no {key}.
              </p>
            );
          }
          const h = histogram(values, BINS, 0, 1);
          const centers = h.edges.slice(0, -1).map((e, j) => (e + h.edges[j + 1]) / 2);
          return (
            <Chart
              key={key}
              title={`Histogram of ${key}`}
              data={[centers, h.counts] as uPlot.AlignedData}
              series={[{ label: over, stroke: PALETTE[i], fill: `${PALETTE[i]}88` }]}
              caption={`${key} of ${values.length} ${over}, mean ${values.length ? mean(values).toFixed(3) : "—"}`}
              xLabel={key}
              yLabel={over}
              bars
              height={180}
            />
          );
        })}
      </div>
    </div>
  );
}
