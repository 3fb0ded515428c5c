"""Reading a ``.viser`` scene recording back: its messages and node poses.

The file (viser's ``StateSerializer`` format) is the decompressed size as a
little-endian uint64, then zstd data holding a uint64 msgpack length, the
msgpack payload ``{"durationSeconds", "messages": [[time, message], ...],
"viserVersion", "binaryBufferLengths"}`` and binary buffers. Only the msgpack
part is read here.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import msgspec
import numpy as np
import zstandard

from pcail.replay.poses import Pose


@dataclasses.dataclass(frozen=True)
class SceneRecording:
    """The decoded messages of a ``.viser`` file."""

    duration: float
    viser_version: str
    messages: list[tuple[float, dict[str, Any]]]

    def node_names(self) -> set[str]:
        """Names of every scene node the recording creates."""
        return {m["name"] for _, m in self.messages if "props" in m and "name" in m}

    def poses_at(self, time: float) -> dict[str, Pose]:
        """Pose of every node that has one, after the messages up to ``time``."""
        positions: dict[str, np.ndarray] = {}
        wxyzs: dict[str, np.ndarray] = {}
        for stamp, message in self.messages:
            if stamp > time:
                break
            if message["type"] == "SetPositionMessage":
                positions[message["name"]] = np.asarray(message["position"])
            elif message["type"] == "SetOrientationMessage":
                wxyzs[message["name"]] = np.asarray(message["wxyz"])
        names = positions.keys() | wxyzs.keys()
        return {
            n: (positions.get(n, np.zeros(3)), wxyzs.get(n, np.array([1.0, 0, 0, 0])))
            for n in names
        }


def read_replay(data: bytes) -> SceneRecording:
    """Decode a ``.viser`` file's messages (see module docstring)."""
    size = int.from_bytes(data[:8], "little")
    inner = zstandard.ZstdDecompressor().decompress(data[8:], max_output_size=size)
    length = int.from_bytes(inner[:8], "little")
    payload = msgspec.msgpack.decode(inner[8 : 8 + length])
    return SceneRecording(
        duration=float(payload["durationSeconds"]),
        viser_version=str(payload["viserVersion"]),
        messages=[(float(t), m) for t, m in payload["messages"]],
    )
