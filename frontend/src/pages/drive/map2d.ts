/**
 * The 2D map of the lake on a canvas: north up, the whole lake in view, the
 * same colours as the 3D scene; the travelled path and the boat on top.
 */
import type { Layout } from "./protocol";

const css = (r: number, g: number, b: number, a = 1) => `rgba(${r}, ${g}, ${b}, ${a})`;

/** Lake metres to canvas pixels for a `size` x `size` canvas (y flipped). */
export function mapTransform(halfSize: number, size: number) {
  const margin = 8;
  const scale = (size - 2 * margin) / (2 * halfSize);
  return {
    scale,
    x: (x: number) => margin + (x + halfSize) * scale,
    y: (y: number) => margin + (halfSize - y) * scale,
  };
}

export function drawMap(
  ctx: CanvasRenderingContext2D,
  size: number,
  layout: Layout,
  successRadius: number,
  trail: readonly [number, number][],
  pose: [number, number, number],
): void {
  const t = mapTransform(layout.half_size, size);
  ctx.clearRect(0, 0, size, size);
  ctx.fillStyle = css(205, 190, 140);
  ctx.fillRect(0, 0, size, size);
  ctx.fillStyle = css(64, 120, 170);
  const side = 2 * layout.half_size * t.scale;
  ctx.fillRect(t.x(-layout.half_size), t.y(layout.half_size), side, side);
  ctx.fillStyle = css(118, 108, 98);
  for (const [x, y, r] of layout.obstacles) {
    ctx.beginPath();
    ctx.arc(t.x(x), t.y(y), r * t.scale, 0, 2 * Math.PI);
    ctx.fill();
  }
  const [tx, ty] = layout.target;
  ctx.fillStyle = css(40, 180, 80, 0.5);
  ctx.beginPath();
  ctx.arc(t.x(tx), t.y(ty), Math.max(successRadius * t.scale, 3), 0, 2 * Math.PI);
  ctx.fill();
  ctx.fillStyle = css(250, 210, 60);
  ctx.beginPath();
  ctx.arc(t.x(layout.start[0]), t.y(layout.start[1]), 3, 0, 2 * Math.PI);
  ctx.fill();
  if (trail.length > 1) {
    ctx.strokeStyle = css(255, 140, 0);
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(t.x(trail[0][0]), t.y(trail[0][1]));
    for (const [x, y] of trail.slice(1)) ctx.lineTo(t.x(x), t.y(y));
    ctx.stroke();
  }
  const [x, y, heading] = pose;
  ctx.save();
  ctx.translate(t.x(x), t.y(y));
  ctx.rotate(-heading);
  ctx.fillStyle = css(255, 255, 255);
  ctx.strokeStyle = css(20, 20, 20);
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(8, 0);
  ctx.lineTo(-6, -5);
  ctx.lineTo(-6, 5);
  ctx.closePath();
  ctx.fill();
  ctx.stroke();
  ctx.restore();
}
