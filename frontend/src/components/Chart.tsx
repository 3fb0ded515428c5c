/**
 * A uPlot chart: x plus any number of series, optional bands between two
 * series and vertical markers (PCAIL's phase shifts). The figure is
 * `role="img"` named by its title; `data-points` counts the finite points
 * drawn, so tests and screen readers can tell an empty chart from a full one.
 */
import { useEffect, useRef } from "react";
import uPlot from "uplot";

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
};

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

function markerPlugin(markers: { current: Marker[] }): uPlot.Plugin {
  return {
    hooks: {
      draw: [
        (u: uPlot) => {
          const ctx = u.ctx;
          const { top, height } = u.bbox;
          ctx.save();
          ctx.setLineDash([4, 4]);
          ctx.lineWidth = 1;
          ctx.font = `${10 * devicePixelRatio}px sans-serif`;
          for (const m of markers.current) {
            const x = Math.round(u.valToPos(m.x, "x", true));
            if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) continue;
            ctx.strokeStyle = m.color ?? "#888";
            ctx.fillStyle = m.color ?? "#888";
            ctx.beginPath();
            ctx.moveTo(x, top);
            ctx.lineTo(x, top + height);
            ctx.stroke();
            ctx.fillText(m.label, x + 3, top + 10 * devicePixelRatio);
          }
          ctx.restore();
        },
      ],
    },
  };
}

export function Chart({ title, data, series, xLabel, yLabel, height = 220, bands, markers, bars, extraAxes }: ChartProps) {
  const holder = useRef<HTMLDivElement>(null);
  const plot = useRef<uPlot | null>(null);
  const markerRef = useRef<Marker[]>(markers ?? []);
  markerRef.current = markers ?? [];
  const shape = JSON.stringify([series.map((s) => [s.label, s.stroke, s.fill, s.scale]), bands, bars, xLabel, yLabel, height, extraAxes]);

  useEffect(() => {
    const el = holder.current;
    if (!el) return;
    const barPaths = bars && uPlot.paths.bars ? uPlot.paths.bars({ size: [0.9, 60] }) : undefined;
    const opts: uPlot.Options = {
      width: Math.max(el.clientWidth, 200),
      height,
      series: [{ label: xLabel }, ...series.map((s) => (barPaths ? { ...s, paths: barPaths, points: { show: false } } : s))],
      axes: [{ label: xLabel }, { label: yLabel }, ...(extraAxes ?? [])],
      scales: { x: { time: false } },
      bands,
      legend: { live: true },
      plugins: [markerPlugin(markerRef)],
    };
    const u = new uPlot(opts, data, el);
    plot.current = u;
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
    <figure className="chart" aria-label={title} role="img" data-points={countPoints(data)}>
      <h3>{title}</h3>
      <div ref={holder} />
    </figure>
  );
}
