/**
 * A destructive action in two clicks: the first arms it ("Confirm …" and
 * "Keep" appear in its place), the second does it; Keep, Escape or leaving
 * the button for five seconds disarms it.
 */
import { useEffect, useState } from "react";

export function ConfirmButton({ label, confirmLabel, onConfirm, disabled, ariaLabel }: {
  /** The button's text, e.g. "Cancel". */
  label: string;
  /** The armed button's text, e.g. "Confirm cancel run 4". */
  confirmLabel: string;
  onConfirm: () => void;
  disabled?: boolean;
  ariaLabel?: string;
}) {
  const [armed, setArmed] = useState(false);
  useEffect(() => {
    if (!armed) return;
    const timer = setTimeout(() => setArmed(false), 5000);
    return () => clearTimeout(timer);
  }, [armed]);
  if (!armed) {
    return (
      <button type="button" className="danger" disabled={disabled} aria-label={ariaLabel} onClick={() => setArmed(true)}>
        {label}
      </button>
    );
  }
  return (
    <span className="confirm" role="group" aria-label={confirmLabel} onKeyDown={(e) => e.key === "Escape" && setArmed(false)}>
      <button
        type="button"
        className="danger"
        autoFocus
        disabled={disabled}
        onClick={() => {
          setArmed(false);
          onConfirm();
        }}
      >
        {confirmLabel}
      </button>
      <button type="button" onClick={() => setArmed(false)}>
        Keep
      </button>
    </span>
  );
}
