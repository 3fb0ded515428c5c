import { describe, expect, it } from "vitest";
import cases from "./mixing-cases.json";
import {
  applyDeadzone,
  combineInputs,
  DEADZONE,
  firstGamepadInput,
  gamepadInput,
  keyboardInput,
  mixThrusters,
  type GamepadLike,
} from "./input";

const pad = (axes: number[], connected = true): GamepadLike => ({ connected, axes });

describe("keyboardInput", () => {
  it("maps W/S and the arrows to throttle, A/D and the arrows to steering", () => {
    expect(keyboardInput(new Set())).toEqual({ throttle: 0, steering: 0 });
    expect(keyboardInput(new Set(["KeyW"]))).toEqual({ throttle: 1, steering: 0 });
    expect(keyboardInput(new Set(["ArrowDown"]))).toEqual({ throttle: -1, steering: 0 });
    expect(keyboardInput(new Set(["KeyW", "KeyD"]))).toEqual({ throttle: 1, steering: 1 });
    expect(keyboardInput(new Set(["ArrowLeft"]))).toEqual({ throttle: 0, steering: -1 });
  });

  it("cancels opposite keys and ignores others", () => {
    expect(keyboardInput(new Set(["KeyW", "ArrowDown"]))).toEqual({ throttle: 0, steering: 0 });
    expect(keyboardInput(new Set(["KeyA", "KeyD", "Space"]))).toEqual({
      throttle: 0,
      steering: 0,
    });
    expect(keyboardInput(new Set(["KeyW", "ArrowUp"])).throttle).toBe(1);
  });
});

describe("applyDeadzone", () => {
  it("zeroes small travel and rescales the rest continuously", () => {
    expect(applyDeadzone(0.1)).toBe(0);
    expect(applyDeadzone(-DEADZONE)).toBe(0);
    expect(applyDeadzone(1)).toBe(1);
    expect(applyDeadzone(-1)).toBe(-1);
    expect(applyDeadzone(DEADZONE + 1e-9)).toBeCloseTo(0, 6);
    expect(applyDeadzone(0.575)).toBeCloseTo(0.5, 10);
    expect(applyDeadzone(1.7)).toBe(1);
    expect(applyDeadzone(Number.NaN)).toBe(0);
  });
});

describe("gamepadInput", () => {
  it("reads throttle from the left stick (up is forward)", () => {
    expect(gamepadInput(pad([0, -1, 0, 0]))).toEqual({ throttle: 1, steering: 0 });
    expect(gamepadInput(pad([0, 1, 0, 0]))).toEqual({ throttle: -1, steering: 0 });
  });

  it("steers with the right stick, else the left stick's X", () => {
    expect(gamepadInput(pad([-1, 0, 0.575, 0]))?.steering).toBeCloseTo(0.5, 10);
    expect(gamepadInput(pad([-1, 0, 0.05, 0]))?.steering).toBe(-1);
    expect(gamepadInput(pad([0.3, -0.6]))).toEqual({
      throttle: expect.closeTo(0.5294, 3),
      steering: expect.closeTo(0.1765, 3),
    });
  });

  it("reads a resting, drifting stick as neutral", () => {
    expect(gamepadInput(pad([0.08, -0.12, -0.1, 0.02]))).toEqual({ throttle: 0, steering: 0 });
  });

  it("gives null without a connected pad", () => {
    expect(gamepadInput(null)).toBeNull();
    expect(gamepadInput(pad([0, -1], false))).toBeNull();
    expect(firstGamepadInput([null, pad([0, -1], false)])).toBeNull();
    expect(firstGamepadInput([null, pad([0, -1, 0, 0])])).toEqual({ throttle: 1, steering: 0 });
  });
});

describe("combineInputs", () => {
  it("lets held keys win over the pad, and the pad drive otherwise", () => {
    const stick = { throttle: 0.5, steering: -0.2 };
    expect(combineInputs({ throttle: 1, steering: 0 }, stick)).toEqual({
      input: { throttle: 1, steering: 0 },
      device: "keyboard",
    });
    expect(combineInputs({ throttle: 0, steering: 0 }, stick)).toEqual({
      input: stick,
      device: "gamepad",
    });
    expect(combineInputs({ throttle: 0, steering: 0 }, null).device).toBe("keyboard");
  });
});

describe("mixThrusters", () => {
  it("matches the backend's mixing on the shared cases", () => {
    for (const c of cases) {
      const [left, right] = mixThrusters(c.throttle, c.steering);
      expect(left).toBeCloseTo(c.left, 12);
      expect(right).toBeCloseTo(c.right, 12);
    }
  });
});
