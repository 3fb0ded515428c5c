/** Progress toward the label set's target fraction, per labeler, and the suggested trajectory. */
import type { Coverage, Suggestion } from "./api";

type Props = {
  coverage: Coverage | undefined;
  suggestion: Suggestion | undefined;
  current: number;
  onPick: (trajectory: number) => void;
};

const pct = (x: number) => `${(100 * x).toFixed(1)}%`;

export function Progress({ coverage, suggestion, current, onPick }: Props) {
  return (
    <section className="panel progress-panel" aria-label="Progress">
      {coverage ? (
        <>
          <label className="coverage">
            Labeled {pct(coverage.fraction)} of {pct(coverage.target_fraction)} target
            <progress
              max={Math.max(coverage.target_fraction, 1e-9)}
              value={Math.min(coverage.fraction, coverage.target_fraction)}
              aria-label="Progress toward the target labeled fraction"
            />
          </label>
          <p aria-label="Coverage">
            {coverage.labeled} of {coverage.total} steps labeled ({coverage.optimal} optimal,{" "}
            {coverage.suboptimal} sub-optimal){coverage.reached ? " · target reached" : ""}
          </p>
          {coverage.labelers.length > 0 && (
            <ul aria-label="Labelers" className="labelers">
              {coverage.labelers.map((l) => (
                <li key={l.author ?? "?"}>
                  {l.author ?? "deleted user"}: {l.labeled} {l.labeled === 1 ? "step" : "steps"} in {l.segments} {l.segments === 1 ? "segment" : "segments"}
                </li>
              ))}
            </ul>
          )}
        </>
      ) : (
        <p aria-busy="true">Coverage…</p>
      )}
      {suggestion && (
        <div className="suggestion">
          {suggestion.trajectory === null ? (
            <p>Every trajectory is labeled.</p>
          ) : (
            <p>
              Suggested next: <strong>trajectory {suggestion.trajectory}</strong> (uncertainty{" "}
              {suggestion.ranking[0]?.uncertainty.toFixed(2)} bits){" "}
              <button
                type="button"
                disabled={suggestion.trajectory === current}
                onClick={() => suggestion.trajectory !== null && onPick(suggestion.trajectory)}
              >
                Label suggested trajectory
              </button>
            </p>
          )}
        </div>
      )}
    </section>
  );
}
