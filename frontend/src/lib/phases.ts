/**
 * The phases of PCAIL's scheduler (Eq. 11): progress rises (rho > eps, alpha
 * steps down), falls (rho < -eps, alpha steps up) or is steady (dead band).
 */

export type Phase = "rising" | "steady" | "falling";
export type PhaseShift = { step: number; from: Phase; to: Phase };

export function phaseOf(rho: number, eps: number): Phase {
  if (rho > eps) return "rising";
  if (rho < -eps) return "falling";
  return "steady";
}

/** Steps where the phase changes, with the phases before and after. */
export function phaseShifts(steps: number[], rho: number[], eps: number): PhaseShift[] {
  const out: PhaseShift[] = [];
  let prev: Phase | null = null;
  steps.forEach((step, i) => {
    if (!Number.isFinite(rho[i])) return;
    const now = phaseOf(rho[i], eps);
    if (prev !== null && now !== prev) out.push({ step, from: prev, to: now });
    prev = now;
  });
  return out;
}
