/**
 * One campaign item in the labeling workbench's chart: the trajectory's
 * per-step series with the item's steps `[t0, t1)` marked, and the answer
 * buttons (a labeler's answer, or a reviewer's decision).
 */
import { useQuery } from "@tanstack/react-query";
import { useMemo, useState } from "react";
import { api, unwrap } from "../../api/client";
import { SeriesPicker } from "../../components/SeriesPicker";
import { StepChart } from "../../components/StepChart";
import { defaultSeries, pickSeries, seriesOptions } from "../../components/trajectorySeries";
import type { Item } from "./api";

const word = (label: number | null | undefined) =>
  label === null || label === undefined ? "not yet" : label >= 0.5 ? "optimal" : "sub-optimal";

type Props = {
  datasetId: number;
  item: Item;
  /** What the buttons say they do ("Answer", "Resolve"). */
  verb: string;
  busy: boolean;
  onChoose: (label: 0 | 1) => void;
};

export function ItemView({ datasetId, item, verb, busy, onChoose }: Props) {
  const arrays = useQuery({
    queryKey: ["trajectory-arrays", datasetId, item.trajectory],
    queryFn: () =>
      unwrap(
        api.GET("/api/v1/datasets/{dataset_id}/trajectories/{index}", {
          params: { path: { dataset_id: datasetId, index: item.trajectory }, query: { max_points: 5000 } },
        }),
      ),
  });
  const [picked, setPicked] = useState<string[] | null>(null);
  const options = useMemo(() => (arrays.data ? seriesOptions(arrays.data) : []), [arrays.data]);
  const shown = picked ?? (arrays.data ? defaultSeries(arrays.data) : []);
  const series = useMemo(() => (arrays.data ? pickSeries(arrays.data, shown) : []), [arrays.data, shown]);
  return (
    <section className="panel campaign-item" aria-label={`Item ${item.id}`}>
      <p>
        Trajectory <strong>{item.trajectory}</strong>, steps {item.t0} to {item.t1 - 1} ({item.t1 - item.t0} steps)
        {item.your_label !== null && item.your_label !== undefined && <> · your answer: {word(item.your_label)}</>}
      </p>
      {arrays.error && <p role="alert" className="error">{(arrays.error as Error).message}</p>}
      {arrays.data && (
        <>
          <StepChart
            name={`Trajectory ${item.trajectory} per step, item steps marked`}
            steps={arrays.data.steps}
            series={series}
            pending={{ t0: item.t0, t1: item.t1 }}
          />
          <SeriesPicker options={options} picked={shown} onChange={setPicked} name="Chart series" />
        </>
      )}
      <div className="toolbar">
        <button type="button" className="primary" disabled={busy} onClick={() => onChoose(1)}>
          {verb}: optimal (1)
        </button>
        <button type="button" disabled={busy} onClick={() => onChoose(0)}>
          {verb}: sub-optimal (0)
        </button>
      </div>
      {item.others && (
        <ul aria-label="Other answers" className="answers">
          {item.others.length === 0 && <li>No other labeler has this item.</li>}
          {item.others.map((a) => (
            <li key={a.labeler}>
              {a.labeler}: {word(a.label)}
            </li>
          ))}
          {item.consensus !== null && item.consensus !== undefined && <li>Consensus: {word(item.consensus)}</li>}
        </ul>
      )}
    </section>
  );
}
