"""The fixed-rate loop of one drive websocket.

Messages from the browser (JSON text):

- ``{"type": "input", "throttle": t, "steering": s, "seq": n, "device": d}``:
  the operator's input now; ``t``, ``s`` in [-1, 1] (steering positive to
  starboard), ``seq`` an optional counter echoed back so the page can tell
  when its input reached the boat, ``device`` optionally ``"keyboard"`` or
  ``"gamepad"``. The latest one is applied at every step.
- ``{"type": "start"}``: begin the next episode (none may be running).
- ``{"type": "stop"}``: end the running episode now (stored as truncated).

Messages to the browser:

- ``{"type": "episode", "episode": k, "layout", "bounds", "success_radius",
  "hull_radius", "control_period", "max_steps", "time_scale", "state"}`` when
  episode ``k`` (0-based within the session) starts;
- ``{"type": "state", ...}`` after every step: the episode's
  :meth:`~pcail_service.drive.episode.DrivenEpisode.state` plus ``input_seq`` (the
  ``seq`` of the input applied) and ``stamp`` (server wall clock in ms when the
  state was sent);
- ``{"type": "end", "episode", "outcome", "end_reason", "metrics",
  "trajectory"}`` once the episode is stored (``trajectory``: its index in
  the dataset);
- ``{"type": "error", "status", "field", "detail"}`` for a message that was
  refused (nothing else changes).

The loop steps every ``control_period / time_scale`` seconds of wall clock
(a late step does not make the next ones come in a burst). An episode ends on
success, collision or timeout, or is truncated by a ``stop``, a closed
connection (``end_reason`` "disconnect") or the server shutting down
("shutdown": uvicorn closes websockets with code 1012); every ended episode is
handed to ``persist``, also when the task is cancelled.
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
import json
import logging
import math
import time
from collections.abc import Callable
from typing import Any

from starlette.websockets import WebSocket, WebSocketDisconnect

from pcail_service.drive.episode import DrivenEpisode, RecordedEpisode

log = logging.getLogger(__name__)
SHUTDOWN_CODE = 1012
"""Close code of a server restart (what uvicorn sends on shutdown)."""
DEVICES = ("keyboard", "gamepad")


@dataclasses.dataclass(frozen=True)
class SessionSpec:
    """What a drive session records, and where."""

    session_id: int
    user_id: int
    operator: str
    dataset_id: int
    layout_seed: int | None
    time_scale: float


@dataclasses.dataclass(frozen=True)
class Ended:
    """An ended episode as handed to ``persist``."""

    spec: SessionSpec
    index: int
    record: RecordedEpisode
    end_reason: str
    devices: tuple[str, ...]


Persist = Callable[[Ended], int | None]
"""Stores an ended episode (blocking); returns its trajectory index, if any."""


class MessageError(ValueError):
    """A browser message that was refused, and the field at fault."""

    def __init__(self, field: str, detail: str, status: int = 422) -> None:
        super().__init__(f"{field}: {detail}")
        self.field = field
        self.status = status


@dataclasses.dataclass(frozen=True)
class Input:
    """One input message."""

    throttle: float = 0.0
    steering: float = 0.0
    seq: int = 0
    device: str | None = None


def parse_message(text: str | None) -> Input | str:
    """An :class:`Input`, or ``"start"`` / ``"stop"``.

    Raises:
        MessageError: naming the field that is missing or wrong.
    """
    if text is None:
        raise MessageError("message", "must be JSON text, not binary")
    try:
        data = json.loads(text)
    except ValueError as exc:
        raise MessageError("message", f"not JSON ({exc})") from exc
    if not isinstance(data, dict):
        raise MessageError("message", "must be a JSON object")
    kind = data.get("type")
    if kind in ("start", "stop"):
        return str(kind)
    if kind != "input":
        raise MessageError("type", f"must be input, start or stop, got {kind!r}")
    seq = data.get("seq", 0)
    if isinstance(seq, bool) or not isinstance(seq, int) or seq < 0:
        raise MessageError("seq", f"must be an integer >= 0, got {seq!r}")
    device = data.get("device")
    if device is not None and device not in DEVICES:
        raise MessageError("device", f"must be keyboard or gamepad, got {device!r}")
    return Input(_unit(data, "throttle"), _unit(data, "steering"), seq, device)


def _unit(data: dict[str, Any], field: str) -> float:
    value = data.get(field)
    if (
        isinstance(value, bool)
        or not isinstance(value, int | float)
        or not math.isfinite(value)
        or not -1.0 <= value <= 1.0
    ):
        raise MessageError(field, f"must be a number in [-1, 1], got {value!r}")
    return float(value)


class DriveConnection:
    """Episodes driven over one accepted websocket (see module docstring)."""

    def __init__(self, websocket: WebSocket, spec: SessionSpec, persist: Persist):
        self.websocket = websocket
        self.spec = spec
        self.persist = persist
        self.input = Input()
        self.devices: set[str] = set()
        self.episode: DrivenEpisode | None = None
        self.index = 0
        self.closed = False
        self.close_code: int | None = None
        self.start_requested = False
        self.stop_requested = False
        self._wake = asyncio.Event()
        self._send_lock = asyncio.Lock()

    async def run(self) -> None:
        """Serve episodes until the connection closes."""
        receiver = asyncio.create_task(self._receive())
        try:
            while await self._next_start():
                await self._drive()
        except asyncio.CancelledError:
            self._store_unfinished("shutdown")
            raise
        finally:
            receiver.cancel()

    async def _next_start(self) -> bool:
        while not (self.closed or self.start_requested):
            self._wake.clear()
            await self._wake.wait()
        self.start_requested = False
        return not self.closed

    async def _drive(self) -> None:
        episode = DrivenEpisode(self.spec.layout_seed)
        self.episode, self.stop_requested = episode, False
        self.devices = set() if self.input.device is None else {self.input.device}
        await self._send(
            {
                "type": "episode",
                "episode": self.index,
                **episode.scene(),
                "time_scale": self.spec.time_scale,
                "state": self._state(episode),
            }
        )
        period = episode.control_period / self.spec.time_scale
        loop = asyncio.get_running_loop()
        next_at = loop.time()
        while episode.outcome is None:
            next_at = max(next_at + period, loop.time())
            await self._sleep_until(next_at - loop.time())
            if self.closed or self.stop_requested:
                episode.truncate()
                break
            episode.step(self.input.throttle, self.input.steering)
            await self._send({"type": "state", **self._state(episode)})
        await self._finish(episode, self._end_reason())

    async def _sleep_until(self, delay: float) -> None:
        self._wake.clear()
        if self.closed or self.stop_requested or delay <= 0:
            return
        with contextlib.suppress(TimeoutError):
            await asyncio.wait_for(self._wake.wait(), delay)

    def _end_reason(self) -> str:
        if not self.closed:
            return "stop" if self.stop_requested else "done"
        return "shutdown" if self.close_code == SHUTDOWN_CODE else "disconnect"

    def _state(self, episode: DrivenEpisode) -> dict[str, Any]:
        return {
            **episode.state(),
            "input_seq": self.input.seq,
            "stamp": time.time() * 1000.0,
        }

    def _ended(self, episode: DrivenEpisode, reason: str) -> Ended:
        return Ended(
            self.spec, self.index, episode.record(), reason, tuple(sorted(self.devices))
        )

    async def _finish(self, episode: DrivenEpisode, reason: str) -> None:
        ended = self._ended(episode, reason)
        self.episode = None  # handed over: the thread stores it, even if cancelled
        self.index += 1
        try:
            trajectory = await asyncio.to_thread(self.persist, ended)
        except Exception as exc:  # the operator must hear of it; the loop goes on
            log.exception(
                "drive session %s: episode %s not stored",
                ended.spec.session_id,
                ended.index,
            )
            await self._send(
                {
                    "type": "error",
                    "status": 500,
                    "field": "episode",
                    "detail": f"episode {ended.index} could not be stored: {exc}",
                }
            )
            return
        await self._send(
            {
                "type": "end",
                "episode": ended.index,
                "outcome": ended.record.outcome.value,
                "end_reason": reason,
                "metrics": ended.record.summary,
                "trajectory": trajectory,
            }
        )

    def _store_unfinished(self, reason: str) -> None:
        """Store a running episode as truncated, blocking (the task is cancelled)."""
        episode, self.episode = self.episode, None
        if episode is not None:
            episode.truncate()
            self.persist(self._ended(episode, reason))

    async def _receive(self) -> None:
        try:
            while not self.closed:
                message = await self.websocket.receive()
                if message["type"] == "websocket.disconnect":
                    self._mark_closed(message.get("code"))
                    return
                await self._handle(message.get("text"))
        except WebSocketDisconnect as exc:
            self._mark_closed(exc.code)

    async def _handle(self, text: str | None) -> None:
        try:
            parsed = parse_message(text)
            if parsed == "start" and self.episode is not None:
                raise MessageError("type", "an episode is already running", 409)
            if parsed == "stop" and self.episode is None:
                raise MessageError("type", "no episode is running", 409)
        except MessageError as exc:
            await self._send(
                {
                    "type": "error",
                    "status": exc.status,
                    "field": exc.field,
                    "detail": str(exc),
                }
            )
            return
        if isinstance(parsed, Input):
            self.input = parsed
            if parsed.device is not None:
                self.devices.add(parsed.device)
            return
        if parsed == "start":
            self.start_requested = True
        else:
            self.stop_requested = True
        self._wake.set()

    def _mark_closed(self, code: int | None) -> None:
        if not self.closed:
            self.closed, self.close_code = True, code
        self._wake.set()

    async def _send(self, message: dict[str, Any]) -> None:
        if self.closed:
            return
        try:
            async with self._send_lock:
                await self.websocket.send_text(json.dumps(message))
        except (WebSocketDisconnect, RuntimeError, OSError):
            self._mark_closed(None)
