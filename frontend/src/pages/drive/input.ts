/**
 * The operator's controls as numbers: keyboard and gamepad to throttle and
 * steering, and the twin-thruster mixing (a copy of pcail_service/drive/mixing.py).
 *
 * Throttle in [-1, 1] is forward positive; steering in [-1, 1] is positive to
 * starboard (a clockwise turn). Pure functions of the key set and of a
 * gamepad snapshot, so they are tested with synthetic states.
 */

export type DriveInput = { throttle: number; steering: number };

export const NEUTRAL: DriveInput = { throttle: 0, steering: 0 };

/** Keys (`KeyboardEvent.code`) and what they push. */
export const KEYS = {
  forward: ["KeyW", "ArrowUp"],
  astern: ["KeyS", "ArrowDown"],
  port: ["KeyA", "ArrowLeft"],
  starboard: ["KeyD", "ArrowRight"],
} as const;

export const DRIVE_KEYS: ReadonlySet<string> = new Set(Object.values(KEYS).flat());

const pressed = (keys: ReadonlySet<string>, codes: readonly string[]) =>
  codes.some((code) => keys.has(code)) ? 1 : 0;

/** W/S or up/down: throttle; A/D or left/right: steering (opposite keys cancel). */
export function keyboardInput(keys: ReadonlySet<string>): DriveInput {
  return {
    throttle: pressed(keys, KEYS.forward) - pressed(keys, KEYS.astern),
    steering: pressed(keys, KEYS.starboard) - pressed(keys, KEYS.port),
  };
}

/** What the input mapping reads of a `Gamepad` (a real one, or a test's). */
export type GamepadLike = {
  readonly connected: boolean;
  readonly axes: readonly number[];
};

/** Stick travel below this is read as zero. */
export const DEADZONE = 0.15;

/**
 * A stick axis with its dead zone removed: 0 inside, then rescaled so the
 * edge of the zone is 0 and full travel stays 1 (no jump out of the zone).
 */
export function applyDeadzone(value: number, deadzone: number = DEADZONE): number {
  if (!Number.isFinite(value)) return 0;
  const clipped = Math.max(-1, Math.min(1, value));
  const size = Math.abs(clipped);
  if (size <= deadzone) return 0;
  return (Math.sign(clipped) * (size - deadzone)) / (1 - deadzone);
}

/**
 * Standard mapping: left stick Y (axis 1, up is negative) is throttle; the
 * right stick X (axis 2) steers, or the left stick X (axis 0) when the right
 * one is centred. A disconnected pad gives null.
 */
export function gamepadInput(
  pad: GamepadLike | null | undefined,
  deadzone: number = DEADZONE,
): DriveInput | null {
  if (!pad || !pad.connected) return null;
  const axis = (i: number) => applyDeadzone(pad.axes[i] ?? 0, deadzone);
  const right = axis(2);
  return { throttle: -axis(1) || 0, steering: right !== 0 ? right : axis(0) };
}

/** The first connected pad's input, or null (from `navigator.getGamepads()`). */
export function firstGamepadInput(
  pads: readonly (GamepadLike | null)[],
  deadzone: number = DEADZONE,
): DriveInput | null {
  for (const pad of pads) {
    const input = gamepadInput(pad, deadzone);
    if (input) return input;
  }
  return null;
}

/** Keys win while any drive key is held; otherwise the gamepad, else neutral. */
export function combineInputs(
  keyboard: DriveInput,
  gamepad: DriveInput | null,
): { input: DriveInput; device: "keyboard" | "gamepad" } {
  const keyed = keyboard.throttle !== 0 || keyboard.steering !== 0;
  if (keyed || !gamepad) return { input: keyboard, device: "keyboard" };
  return { input: gamepad, device: "gamepad" };
}

export function sameInput(a: DriveInput, b: DriveInput): boolean {
  return a.throttle === b.throttle && a.steering === b.steering;
}

/**
 * Arcade mixing to the thrusters: left = throttle + steering, right =
 * throttle - steering, both divided by max(1, |left|, |right|).
 */
export function mixThrusters(throttle: number, steering: number): [number, number] {
  const t = Math.max(-1, Math.min(1, throttle));
  const s = Math.max(-1, Math.min(1, steering));
  const left = t + s;
  const right = t - s;
  const scale = Math.max(1, Math.abs(left), Math.abs(right));
  return [left / scale, right / scale];
}
