/**
 * A uPlot chart: x plus any number of series, optional bands between two
 * series and vertical markers (PCAIL's phase shifts). The figure is
 * `role="img"` named by its title; `data-points` counts the finite points
 * drawn, so tests and screen readers can tell an empty chart from a full one.
 * Tick labels are whole (`lib/axes.ts`); the legend shows each series' name
 * and its value under the cursor; *Log scale* switches the y axes to a log
 * scale (asinh where values are not all positive, so negative returns work).
 * The uPlot instance is the figure's `uplot` property (tests read its axes).
 * Marker labels never overlap (`lib/markerLabels.ts`): close ones stack in
 * rows, one with no room is left off; the figure's `data-marker-labels` lists
 * the drawn ones' boxes (CSS pixels) and `data-markers` counts the lines.
 */
import { useEffect, useRef, useState } from "react";
import uPlot from "uplot";
import { axisOptions } from "../lib/axes";
import { formatNumber } from "../lib/format";
import { placeLabels } from "../lib/markerLabels";

export type Marker = { x: number; label: string; color?: string };

export type ChartProps = {
  title: string;
  data: uPlot.AlignedData;
  series: uPlot.Series[];
  xLabel: string;
  yLabel?: string;
  height?: number;
  bands?: uPlot.Band[];
  markers?: Marker[];
  /** Bars instead of lines (histograms). */
  bars?: boolean;
  /** Extra y axes (series with their own `scale`), after the left one. */
  extraAxes?: uPlot.Axis[];
  /** A line under the chart (counts, means: what the legend does not carry). */
  caption?: string;
  /** Offer the log-scale toggle (off for histograms). */
  logToggle?: boolean;
};

/** True when every finite value of the y series is above zero. */
export function allPositive(data: uPlot.AlignedData): boolean {
  for (let s = 1; s < data.length; s++) {
    const values = data[s] as ArrayLike<number | null | undefined>;
    for (let i = 0; i < values.length; i++) {
      const v = values[i];
      if (v !== null && v !== undefined && Number.isFinite(v) && v <= 0) return false;
    }
  }
  return true;
}

/** The legend's value of a point: a number, or a dash off the data. */
export function legendValue(_u: uPlot, v: number | null): string {
  return v === null || v === undefined ? "—" : formatNumber(v, 3);
}

/** "dark" or "light", following the system setting (charts are redrawn when it changes). */
export function useColorScheme(): "dark" | "light" {
  const query = typeof window !== "undefined" && window.matchMedia ? window.matchMedia("(prefers-color-scheme: dark)") : null;
  const [dark, setDark] = useState(query?.matches ?? false);
  useEffect(() => {
    if (!query) return;
    const change = (e: MediaQueryListEvent) => setDark(e.matches);
    query.addEventListener("change", change);
    return () => query.removeEventListener("change", change);
  }, [query]);
  return dark ? "dark" : "light";
}

export const PALETTE = ["#2f6fed", "#e8590c", "#2b8a3e", "#9c36b5", "#c92a2a", "#0b7285", "#5c940d", "#862e9c"];

export function countPoints(data: uPlot.AlignedData): number {
  let n = 0;
  for (let s = 1; s < data.length; s++) {
    const values = data[s] as ArrayLike<number | null | undefined>;
    for (let i = 0; i < values.length; i++) {
      const v = values[i];
      if (v !== null && v !== undefined && Number.isFinite(v)) n++;
    }
  }
  return n;
}

function markerPlugin(markers: { current: Marker[] }, figure: { current: HTMLElement | null }): uPlot.Plugin {
  return {
    hooks: {
      draw: [
        (u: uPlot) => {
          const ctx = u.ctx;
          const { top, height, left, width } = u.bbox;
          const dpr = devicePixelRatio;
          ctx.save();
          ctx.setLineDash([4, 4]);
          ctx.lineWidth = 1;
          ctx.font = `${10 * dpr}px sans-serif`;
          const shown = markers.current
            .map((m) => ({ m, x: Math.round(u.valToPos(m.x, "x", true)) }))
            .filter(({ x }) => x >= left && x <= left + width);
          for (const { m, x } of shown) {
            ctx.strokeStyle = m.color ?? "#888";
            ctx.beginPath();
            ctx.moveTo(x, top);
            ctx.lineTo(x, top + height);
            ctx.stroke();
          }
          const boxes = placeLabels(
            shown.map((s) => s.x),
            shown.map((s) => ctx.measureText(s.m.label).width),
            { right: left + width, pad: 3 * dpr, gap: 4 * dpr },
          );
          for (const box of boxes) {
            const { m } = shown[box.index];
            ctx.fillStyle = m.color ?? "#888";
            ctx.fillText(m.label, box.left, top + 11 * dpr * (box.row + 1));
          }
          ctx.restore();
          if (figure.current) {
            figure.current.dataset.markers = String(shown.length);
            figure.current.dataset.markerLabels = JSON.stringify(
              boxes.map((b) => ({ label: shown[b.index].m.label, left: b.left / dpr, row: b.row, width: b.width / dpr })),
            );
          }
        },
      ],
    },
  };
}

export function Chart({ title, data, series, xLabel, yLabel, height = 220, bands, markers, bars, extraAxes, caption, logToggle = !bars }: ChartProps) {
  const holder = useRef<HTMLDivElement>(null);
  const figure = useRef<HTMLElement>(null);
  const [log, setLog] = useState(false);
  const scheme = useColorScheme();
  const positive = allPositive(data);
  const plot = useRef<uPlot | null>(null);
  const markerRef = useRef<Marker[]>(markers ?? []);
  markerRef.current = markers ?? [];
  const shape = JSON.stringify([series.map((s) => [s.label, s.stroke, s.fill, s.scale]), bands, bars, xLabel, yLabel, height, extraAxes, log, positive, scheme]);

  useEffect(() => {
    const el = holder.current;
    if (!el) return;
    const barPaths = bars && uPlot.paths.bars ? uPlot.paths.bars({ size: [0.9, 60] }) : undefined;
    const yScales = new Set(["y", ...(extraAxes ?? []).map((a) => a.scale ?? "y")]);
    const logScale: uPlot.Scale = positive ? { distr: 3, log: 10 } : { distr: 4, log: 10, asinh: 1 };
    const scales: uPlot.Scales = { x: { time: false } };
    if (log) for (const key of yScales) scales[key] = { ...logScale };
    const opts: uPlot.Options = {
      width: Math.max(el.clientWidth, 200),
      height,
      series: [
        { label: xLabel, value: legendValue },
        ...series.map((s) => ({ value: legendValue, ...(barPaths ? { ...s, paths: barPaths, points: { show: false } } : s) })),
      ],
      axes: [
        axisOptions({ label: xLabel }, false),
        axisOptions({ label: yLabel }, true, log),
        ...(extraAxes ?? []).map((a) => axisOptions(a, true, log)),
      ],
      scales,
      bands,
      legend: { live: true },
      plugins: [markerPlugin(markerRef, figure)],
    };
    const u = new uPlot(opts, data, el);
    plot.current = u;
    if (figure.current) (figure.current as HTMLElement & { uplot?: uPlot }).uplot = u;
    // Band edges (series marked `legend: false`) stay out of the legend.
    const rows = u.root.querySelectorAll<HTMLElement>(".u-legend .u-series");
    series.forEach((s, i) => {
      if ((s as { legend?: boolean }).legend === false && rows[i + 1]) rows[i + 1].style.display = "none";
    });
    const resize = new ResizeObserver(() => u.setSize({ width: Math.max(el.clientWidth, 200), height }));
    resize.observe(el);
    return () => {
      resize.disconnect();
      u.destroy();
      plot.current = null;
    };
    // The plot is rebuilt only when its shape changes; data changes go through setData.
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [shape]);

  useEffect(() => {
    plot.current?.setData(data);
  }, [data]);

  return (
    <div className="chart">
      <div className="chart-head">
        <h3>{title}</h3>
        {logToggle && (
          <label className="chart-option">
            <input type="checkbox" checked={log} onChange={(e) => setLog(e.target.checked)} aria-label={`${title}: log scale`} /> log scale
          </label>
        )}
      </div>
      <figure ref={figure} aria-label={title} role="img" data-points={countPoints(data)} data-log={log ? (positive ? "log" : "asinh") : undefined}>
        <div ref={holder} />
      </figure>
      {caption && <p className="muted chart-caption">{caption}</p>}
    </div>
  );
}
