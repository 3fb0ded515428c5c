/** The boat's pose between two steps, for smooth frames at any step rate. */

export type Pose = [number, number, number];

/** Shortest signed turn from angle `a` to `b` (radians, in (-pi, pi]). */
export function angleDelta(a: number, b: number): number {
  const d = (b - a) % (2 * Math.PI);
  if (d > Math.PI) return d - 2 * Math.PI;
  if (d <= -Math.PI) return d + 2 * Math.PI;
  return d;
}

/** `from` moved `fraction` (clipped to [0, 1]) of the way to `to`. */
export function interpolatePose(from: Pose | null, to: Pose, fraction: number): Pose {
  if (!from) return to;
  const f = Math.max(0, Math.min(1, fraction));
  return [
    from[0] + f * (to[0] - from[0]),
    from[1] + f * (to[1] - from[1]),
    from[2] + f * angleDelta(from[2], to[2]),
  ];
}
