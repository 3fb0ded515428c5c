"""Throttle and steering mixed to the twin thrusters (arcade mixing).

``throttle`` in [-1, 1] (forward positive) and ``steering`` in [-1, 1]
(positive turns to starboard, i.e. clockwise seen from above) give

    left  = throttle + steering
    right = throttle - steering

both divided by ``max(1, |left|, |right|)`` so they stay in [-1, 1] and keep
their ratio. The left thruster pushing harder turns the boat to starboard.
Full steering at zero throttle spins the boat on the spot. The browser's copy
is ``frontend/src/pages/drive/input.ts`` (``mixThrusters``); both are tested on
the same values.
"""

from __future__ import annotations


def mix_thrusters(throttle: float, steering: float) -> tuple[float, float]:
    """Thruster commands ``(left, right)`` for one input (see module docstring)."""
    throttle = min(1.0, max(-1.0, float(throttle)))
    steering = min(1.0, max(-1.0, float(steering)))
    left, right = throttle + steering, throttle - steering
    scale = max(1.0, abs(left), abs(right))
    return left / scale, right / scale
