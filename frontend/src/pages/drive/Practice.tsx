/**
 * An operator's practice: the running success and safety rates and each
 * success's path efficiency, episode after episode (uPlot), and the episodes
 * as a table.
 */
import { useEffect, useRef } from "react";
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import type { Schemas } from "../../api/client";
import { legendValue } from "../../components/Chart";
import { axisOptions } from "../../lib/axes";
import { totalsText } from "./practiceText";

type Summary = Schemas["PracticeSummary"];
type Episode = Schemas["PracticeEpisode"];

/** Rates over the finished episodes so far (truncated ones carry the last value). */
export function practiceCurves(episodes: Episode[]) {
  let finished = 0;
  let successes = 0;
  let safe = 0;
  const success: (number | null)[] = [];
  const safety: (number | null)[] = [];
  for (const e of episodes) {
    if (e.outcome !== "truncated") {
      finished += 1;
      successes += e.success ? 1 : 0;
      safe += e.safe ? 1 : 0;
    }
    success.push(finished ? successes / finished : null);
    safety.push(finished ? safe / finished : null);
  }
  return {
    x: episodes.map((_, i) => i + 1),
    success,
    safety,
    efficiency: episodes.map((e) => e.path_efficiency ?? null),
  };
}

const percent = (v: number | null | undefined) =>
  v === null || v === undefined ? "–" : `${Math.round(100 * v)} %`;

function Curve({ episodes }: { episodes: Episode[] }) {
  const box = useRef<HTMLDivElement>(null);
  useEffect(() => {
    if (!box.current || episodes.length === 0) return;
    const c = practiceCurves(episodes);
    const plot = new uPlot(
      {
        width: Math.max(320, box.current.clientWidth || 560),
        height: 220,
        scales: { x: { time: false }, rate: { range: [0, 1] }, eff: { auto: true } },
        axes: [
          axisOptions({ label: "episode", incrs: [1, 2, 5, 10, 20, 50, 100, 200, 500] }, false),
          axisOptions({ scale: "rate", label: "rate" }, true),
          axisOptions({ scale: "eff", side: 1, label: "path efficiency", grid: { show: false } }, true),
        ],
        series: [
          { label: "episode", value: legendValue },
          { label: "success rate", scale: "rate", stroke: "#1d8a4a", width: 2, value: legendValue },
          { label: "safety rate", scale: "rate", stroke: "#2f6fed", width: 2, value: legendValue },
          {
            value: legendValue,
            label: "path efficiency",
            scale: "eff",
            stroke: "#d98a00",
            width: 0,
            points: { show: true, size: 7, fill: "#d98a00" },
          },
        ],
      },
      [c.x, c.success, c.safety, c.efficiency],
      box.current,
    );
    return () => plot.destroy();
  }, [episodes]);
  return <div ref={box} role="img" aria-label="Practice curve" className="drive-practice-chart" />;
}

export function Practice({ summary }: { summary: Summary | undefined }) {
  if (!summary) return null;
  const { episodes } = summary;
  return (
    <section aria-label="Practice summary">
      <h2>Practice</h2>
      <p aria-label="Practice totals">
        {totalsText(episodes.length, summary.finished)} · success {percent(summary.success_rate)} · path
        efficiency{" "}
        {summary.path_efficiency === null ? "–" : summary.path_efficiency.toFixed(2)} · safety{" "}
        {percent(summary.safety_rate)}
      </p>
      {episodes.length > 0 && <Curve episodes={episodes} />}
      {episodes.length > 0 && (
        <div className="table-scroll">
        <table className="grid practice" aria-label="Practice episodes">
          <thead>
            <tr>
              <th className="num">#</th>
              <th className="num">Session</th>
              <th>Outcome</th>
              <th className="num">Path efficiency</th>
              <th>Safe</th>
              <th className="num">Steps</th>
            </tr>
          </thead>
          <tbody>
            {episodes.map((e, i) => (
              <tr key={`${e.session_id}-${e.episode}`}>
                <td className="num">{i + 1}</td>
                <td className="num">{e.session_id}</td>
                <td>{e.outcome === "truncated" ? "stopped early (not counted)" : e.outcome}</td>
                <td className="num">{e.path_efficiency === null || e.path_efficiency === undefined ? "–" : e.path_efficiency.toFixed(2)}</td>
                <td>{e.outcome === "truncated" ? "–" : e.safe ? "yes" : "no"}</td>
                <td className="num">{e.steps}</td>
              </tr>
            ))}
          </tbody>
        </table>
        </div>
      )}
    </section>
  );
}
