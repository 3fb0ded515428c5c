/** The run's live charts: returns, the alpha schedule with phase shifts, losses. */
import { useMemo } from "react";
import type uPlot from "uplot";
import { Chart, PALETTE, type Marker } from "../../components/Chart";
import { phaseShifts } from "../../lib/phases";
import { alignCurves, byKey, smooth, xValues, type Series, type XAxis } from "../../lib/series";

const X_LABEL: Record<XAxis, string> = { timesteps: "timesteps", wall: "wall time (s)", iteration: "iteration" };
const PHASE_COLOR = { rising: "#2b8a3e", falling: "#c92a2a", steady: "#868e96" };
const PHASE_CAPTION =
  "Dashed lines: phase shifts, coloured by the phase entered (green rising, grey steady, red falling); labels too close to fit are left off.";

type Props = { series: Series[]; axis: XAxis; smoothing: number; eps: number };

type Spec = { title: string; keys: { key: string; label: string; scale?: string }[]; extraAxes?: uPlot.Axis[] };

const SPECS: Spec[] = [
  {
    title: "Evaluation and training return",
    keys: [
      { key: "eval/return_mean", label: "eval return" },
      { key: "rollout/return_mean", label: "training return" },
    ],
  },
  {
    title: "How evaluation episodes end (USV: a long timeout share is a survival bias)",
    keys: [
      { key: "eval/success_rate", label: "success" },
      { key: "eval/collision_rate", label: "collision" },
      { key: "eval/timeout_rate", label: "timeout" },
    ],
  },
  {
    title: "Evaluation episode length",
    keys: [{ key: "eval/length_mean", label: "mean length (steps)" }],
  },
  {
    title: "Episode ends: D on the absorbing state, terminations per iteration",
    keys: [
      { key: "disc/absorbing", label: "D(absorbing), policy" },
      { key: "disc/absorbing_demo", label: "D(absorbing), demonstrations" },
      { key: "rollout/terminations", label: "terminations", scale: "ends" },
    ],
    extraAxes: [{ scale: "ends", side: 1, label: "terminations", grid: { show: false } }],
  },
  { title: "Alpha schedule", keys: [{ key: "schedule/alpha", label: "alpha" }] },
  {
    title: "Progress rate rho and smoothed return Rbar",
    keys: [
      { key: "schedule/rho", label: "rho" },
      { key: "schedule/rbar", label: "Rbar", scale: "rbar" },
    ],
    extraAxes: [{ scale: "rbar", side: 1, label: "Rbar", grid: { show: false } }],
  },
  {
    title: "Promise head R² on held-out anchors (under 0.05: predicts nothing)",
    keys: [{ key: "assess/promise_r2", label: "R²" }],
  },
  {
    title: "Demonstration targets by label group (near 0: expert-like)",
    keys: [
      { key: "assess/target_mean", label: "all" },
      { key: "assess/target_mean_optimal", label: "labeled optimal" },
      { key: "assess/target_mean_suboptimal", label: "labeled sub-optimal" },
      { key: "assess/target_mean_unlabeled", label: "unlabeled" },
    ],
  },
  {
    title: "Confidence by label group",
    keys: [
      { key: "assess/conf_mean", label: "all" },
      { key: "assess/conf_mean_optimal", label: "labeled optimal" },
      { key: "assess/conf_mean_suboptimal", label: "labeled sub-optimal" },
      { key: "assess/conf_mean_unlabeled", label: "unlabeled" },
    ],
  },
  {
    title: "Discriminator",
    keys: [
      { key: "disc/loss", label: "loss" },
      { key: "disc/accuracy", label: "accuracy" },
      { key: "disc/policy_median", label: "median D on policy samples" },
    ],
  },
  {
    title: "Median D: policy beside the labeled demonstrations",
    keys: [
      { key: "disc/policy_median", label: "policy samples" },
      { key: "disc/labeled_optimal_median", label: "labeled optimal" },
      { key: "disc/labeled_suboptimal_median", label: "labeled sub-optimal" },
    ],
  },
  {
    title: "Demonstration weights (WGAIL)",
    keys: [
      { key: "assess/weight_ess", label: "effective share" },
      { key: "assess/weight_max", label: "largest weight", scale: "wmax" },
    ],
    extraAxes: [{ scale: "wmax", side: 1, label: "largest", grid: { show: false } }],
  },
  {
    title: "Generator trust region and exploration",
    keys: [
      { key: "gen/approx_kl", label: "approx KL" },
      { key: "gen/std", label: "policy std", scale: "std" },
    ],
    extraAxes: [{ scale: "std", side: 1, label: "std", grid: { show: false } }],
  },
  {
    title: "Assessor losses",
    keys: [
      { key: "assess/conf_loss", label: "confidence" },
      { key: "assess/cons_loss", label: "consistency" },
      { key: "assess/promise_loss", label: "promise" },
    ],
  },
];

export function RunCharts({ series, axis, smoothing, eps }: Props) {
  const keyed = useMemo(() => byKey(series), [series]);
  const clocks = { timesteps: keyed["time/timesteps"], wall: keyed["time/wall_s"] };
  const markers: Marker[] = useMemo(() => {
    const rho = keyed["schedule/rho"];
    if (!rho) return [];
    const xs = xValues(rho.steps, axis, clocks);
    const at = new Map(rho.steps.map((s, i) => [s, xs[i]]));
    return phaseShifts(rho.steps, rho.values, eps).map((shift) => ({
      x: at.get(shift.step)!,
      label: shift.to,
      color: PHASE_COLOR[shift.to],
    }));
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [keyed, axis, eps]);

  return (
    <div className="charts">
      {SPECS.map((spec) => {
        const present = spec.keys.filter((k) => keyed[k.key]);
        if (present.length === 0) return null;
        const curves = present.map((k) => {
          const s = keyed[k.key];
          return { x: xValues(s.steps, axis, clocks), y: smooth(s.values, smoothing) };
        });
        const data = alignCurves(curves) as uPlot.AlignedData;
        const isAlpha = spec.title.startsWith("Alpha") || spec.title.startsWith("Progress");
        return (
          <Chart
            key={spec.title}
            title={spec.title}
            data={data}
            xLabel={X_LABEL[axis]}
            series={present.map((k, i) => ({
              label: k.label,
              stroke: PALETTE[i],
              spanGaps: true,
              ...(k.scale ? { scale: k.scale } : {}),
              points: { show: data[0].length < 60 },
            }))}
            extraAxes={spec.extraAxes}
            markers={isAlpha ? markers : undefined}
            caption={isAlpha && markers.length > 0 ? PHASE_CAPTION : undefined}
          />
        );
      })}
    </div>
  );
}
