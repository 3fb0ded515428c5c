/**
 * The heads-up display: speed, distance and bearing to the target, the
 * nearest obstacle, the boat's position, the step, and the outcome banner.
 * Every value is an `<output>` named for screen readers, with its raw number
 * in `data-value`.
 */
import type { ReactNode } from "react";
import { OUTCOME_TEXT, type DriveState, type EpisodeEnd } from "./protocol";

function Value({
  label,
  value,
  children,
}: {
  label: string;
  value: number | string;
  children: ReactNode;
}) {
  return (
    <div className="drive-hud-item">
      <span>{label}</span>
      <output aria-label={label} data-value={value}>
        {children}
      </output>
    </div>
  );
}

/** "25° stbd" / "40° port" / "ahead" for a bearing clockwise from the bow. */
export function bearingText(bearing: number): string {
  const size = Math.round(Math.abs(bearing));
  if (size === 0) return "ahead";
  return `${size}° ${bearing > 0 ? "stbd" : "port"}`;
}

export function Hud({
  state,
  maxSteps,
  end,
}: {
  state: DriveState | null;
  maxSteps: number;
  end: EpisodeEnd | null;
}) {
  if (!state) return null;
  const [x, y, heading] = state.pose;
  const outcome = end?.outcome ?? state.outcome;
  return (
    <section aria-label="Heads-up display" className="drive-hud">
      <Value label="Speed" value={state.speed}>
        {state.speed.toFixed(2)} m/s
      </Value>
      <Value label="Distance to target" value={state.distance}>
        {state.distance.toFixed(1)} m
      </Value>
      <Value label="Bearing to target" value={state.bearing}>
        {bearingText(state.bearing)}
      </Value>
      <Value label="Nearest obstacle" value={state.clearance}>
        {state.clearance.toFixed(1)} m
      </Value>
      <Value label="Position" value={`${x},${y},${heading}`}>
        {x.toFixed(0)}, {y.toFixed(0)}
      </Value>
      <Value label="Step" value={state.step}>
        {state.step} / {maxSteps}
      </Value>
      {outcome && (
        <p role="status" aria-label="Outcome" className={`drive-outcome drive-outcome-${outcome}`}>
          {OUTCOME_TEXT[outcome]}
          {end && end.metrics.path_efficiency !== null &&
            ` · path efficiency ${end.metrics.path_efficiency.toFixed(2)}`}
          {end && ` · stored as trajectory ${end.trajectory ?? "(none: no steps)"}`}
        </p>
      )}
    </section>
  );
}
