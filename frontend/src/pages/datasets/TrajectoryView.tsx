/** One trajectory's per-step chart, with the series to show picked by checkboxes. */
import { useQuery } from "@tanstack/react-query";
import { useMemo, useState } from "react";
import { Link } from "react-router-dom";
import { api, unwrap } from "../../api/client";
import { SeriesPicker } from "../../components/SeriesPicker";
import { StepChart } from "../../components/StepChart";
import { defaultSeries, pickSeries, seriesOptions } from "../../components/trajectorySeries";

type Props = { datasetId: number; trajectory: number };

export function TrajectoryView({ datasetId, trajectory }: Props) {
  const arrays = useQuery({
    queryKey: ["trajectory-arrays", datasetId, trajectory],
    queryFn: () =>
      unwrap(
        api.GET("/api/v1/datasets/{dataset_id}/trajectories/{index}", {
          params: { path: { dataset_id: datasetId, index: trajectory }, query: { max_points: 5000 } },
        }),
      ),
  });
  const [picked, setPicked] = useState<string[] | null>(null);
  const shown = picked ?? (arrays.data ? defaultSeries(arrays.data) : []);
  const shownKey = shown.join(",");
  const series = useMemo(
    () => (arrays.data ? pickSeries(arrays.data, shownKey.split(",")) : []),
    [arrays.data, shownKey],
  );
  return (
    <section className="panel" aria-label={`Trajectory ${trajectory}`}>
      <h3>
        Trajectory {trajectory}{" "}
        <Link to={`/labeling?dataset=${datasetId}&trajectory=${trajectory}`}>Label it</Link>
      </h3>
      {arrays.error && (
        <p role="alert" className="error">
          {arrays.error.message}
        </p>
      )}
      {arrays.data && (
        <>
          {arrays.data.stride > 1 && <p className="muted">Every {arrays.data.stride}th step.</p>}
          <StepChart name={`Trajectory ${trajectory} per step`} steps={arrays.data.steps} series={series} />
          <SeriesPicker options={seriesOptions(arrays.data)} picked={shown} onChange={setPicked} />
        </>
      )}
    </section>
  );
}
