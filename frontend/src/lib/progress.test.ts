import { describe, expect, it } from "vitest";
import { progressText, runProgress, speedText } from "./progress";

const start = "2026-12-17T10:00:00Z";
const now = Date.parse("2026-12-17T10:00:25Z");

describe("run progress", () => {
  it("follows the newest metrics when the stored progress lags", () => {
    const p = runProgress(
      { status: "running", progress_done: 2048, progress_total: 1000448, started_at: start },
      { timesteps: 5120, stepsPerS: 2000 },
      now,
    );
    expect(p.done).toBe(5120);
    expect(p.elapsedS).toBe(25);
    expect(p.etaS).toBeCloseTo((1000448 - 5120) / 2000);
    expect(progressText(p)).toBe("5,120 / 1,000,448 timesteps (0 %)");
    expect(speedText(p, "running")).toBe("2,000 steps/s · 25s elapsed · about 8m 18s left");
  });
  it("falls back to the average speed and has no ETA once finished", () => {
    const running = runProgress({ status: "running", progress_done: 5000, progress_total: 10000, started_at: start }, {}, now);
    expect(running.stepsPerS).toBe(200);
    expect(running.etaS).toBe(25);
    const done = runProgress(
      { status: "succeeded", progress_done: 10000, progress_total: 10000, started_at: start, finished_at: "2026-12-17T10:00:50Z" },
      {},
      now,
    );
    expect(done.etaS).toBeNull();
    expect(done.fraction).toBe(1);
    expect(speedText(done, "succeeded")).toBe("200 steps/s · 50s elapsed");
  });
  it("says a pending run waits", () => {
    const p = runProgress({ status: "pending", progress_done: 0, progress_total: 0 }, {}, now);
    expect(progressText(p)).toBe("not started");
    expect(speedText(p, "pending")).toBe("waiting for a worker");
  });
});
