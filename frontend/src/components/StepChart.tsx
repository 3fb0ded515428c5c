/**
 * A per-step line chart (uPlot) of one trajectory, with a frame cursor, shaded
 * segments and a brush.
 *
 * Clicking the plot calls `onSeek(step)`; dragging across it calls
 * `onBrush(from, to)` in step units (fractional: `brushToSpan` rounds them).
 * `cursor` draws a vertical line at the shown frame; `bands` shade labeled
 * ranges `[t0, t1)` (green optimal, orange sub-optimal, outlined when selected)
 * and `pending` a brushed range not yet labeled.
 */
import { useEffect, useRef } from "react";
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import "./StepChart.css";
import { axisOptions } from "../lib/axes";
import { legendValue } from "./Chart";

export type ChartSeries = { label: string; values: (number | null)[] };
export type ChartBand = { t0: number; t1: number; label: number; selected?: boolean };

type Props = {
  /** Step of every point (x values). */
  steps: number[];
  series: ChartSeries[];
  /** Accessible name of the chart. */
  name: string;
  cursor?: number;
  bands?: ChartBand[];
  pending?: { t0: number; t1: number } | null;
  onSeek?: (step: number) => void;
  onBrush?: (from: number, to: number) => void;
  height?: number;
};

const COLORS = ["#2f6fed", "#c4321c", "#1d8a4a", "#9a4dd6", "#d98a00", "#00838f", "#555"];
const DRAG_PX = 4;

type Overlay = Pick<Props, "cursor" | "bands" | "pending">;

function drawOverlay(u: uPlot, overlay: Overlay): void {
  const { ctx } = u;
  const { top, height } = u.bbox;
  const x = (v: number) => u.valToPos(v, "x", true);
  ctx.save();
  for (const band of overlay.bands ?? []) {
    const left = x(band.t0 - 0.5);
    const width = x(band.t1 - 0.5) - left;
    ctx.fillStyle = band.label >= 0.5 ? "rgba(29,138,74,0.22)" : "rgba(217,120,0,0.25)";
    ctx.fillRect(left, top, width, height);
    if (band.selected) {
      ctx.strokeStyle = "#1d2330";
      ctx.lineWidth = 2 * devicePixelRatio;
      ctx.strokeRect(left, top, width, height);
    }
  }
  if (overlay.pending) {
    const left = x(overlay.pending.t0 - 0.5);
    ctx.fillStyle = "rgba(47,111,237,0.18)";
    ctx.fillRect(left, top, x(overlay.pending.t1 - 0.5) - left, height);
  }
  if (overlay.cursor !== undefined) {
    ctx.strokeStyle = "#1d2330";
    ctx.lineWidth = devicePixelRatio;
    ctx.beginPath();
    ctx.moveTo(x(overlay.cursor), top);
    ctx.lineTo(x(overlay.cursor), top + height);
    ctx.stroke();
  }
  ctx.restore();
}

export function StepChart(props: Props) {
  const { steps, series, name, height = 220 } = props;
  const root = useRef<HTMLDivElement>(null);
  const chart = useRef<uPlot | null>(null);
  const overlay = useRef<Overlay>({});
  const handlers = useRef({ onSeek: props.onSeek, onBrush: props.onBrush });
  overlay.current = { cursor: props.cursor, bands: props.bands, pending: props.pending };
  handlers.current = { onSeek: props.onSeek, onBrush: props.onBrush };
  const labels = series.map((s) => s.label).join("\u0000");

  useEffect(() => {
    const el = root.current;
    if (!el) return;
    const opts: uPlot.Options = {
      width: Math.max(el.clientWidth, 300),
      height,
      scales: { x: { time: false } },
      legend: { live: true },
      cursor: { drag: { x: true, y: false, setScale: false } },
      axes: [axisOptions({}, false), axisOptions({}, true)],
      series: [
        { label: "step", value: legendValue },
        ...series.map((s, i) => ({
          value: legendValue,
          label: s.label,
          stroke: COLORS[i % COLORS.length],
          width: 1.5,
          spanGaps: true,
        })),
      ],
      hooks: { draw: [(u: uPlot) => drawOverlay(u, overlay.current)] },
    };
    const u = new uPlot(opts, [steps, ...series.map((s) => s.values)] as uPlot.AlignedData, el);
    chart.current = u;
    (el as HTMLElement & { uplot?: uPlot }).uplot = u; // tests read its axes
    let downX: number | null = null;
    const down = (e: MouseEvent) => {
      downX = e.offsetX;
    };
    const up = (e: MouseEvent) => {
      if (downX === null) return;
      const from = u.posToVal(downX, "x");
      const to = u.posToVal(e.offsetX, "x");
      if (Math.abs(e.offsetX - downX) < DRAG_PX) handlers.current.onSeek?.(Math.round(to));
      else handlers.current.onBrush?.(from, to);
      downX = null;
      u.setSelect({ left: 0, top: 0, width: 0, height: 0 }, false);
    };
    u.over.addEventListener("mousedown", down);
    u.over.addEventListener("mouseup", up);
    const resize =
      typeof ResizeObserver === "undefined"
        ? null
        : new ResizeObserver(() => u.setSize({ width: Math.max(el.clientWidth, 300), height }));
    resize?.observe(el);
    return () => {
      resize?.disconnect();
      u.destroy();
      chart.current = null;
    };
    // Rebuilt only when the series change; new data goes through setData below.
  }, [labels, height]);

  useEffect(() => {
    chart.current?.setData([steps, ...series.map((s) => s.values)] as uPlot.AlignedData);
  }, [steps, series]);

  useEffect(() => {
    chart.current?.redraw(false);
  }, [props.cursor, props.bands, props.pending]);

  return <div ref={root} className="step-chart" role="figure" aria-label={name} />;
}
