"""Config files: a :class:`~pcail.config.TrainConfig` as YAML, TOML or JSON.

A file holds the same fields as ``TrainConfig``, with ``ppo`` and ``params``
as nested tables (docs/python-api.md, "Config files")::

    algo: pcail
    env_id: InvertedPendulum-v5
    dataset: demos.npz
    total_timesteps: 200000
    ppo: {n_envs: 4, learning_rate: 0.0005}
    params: {disc_updates: 5}

``pcail train --config run.yaml`` reads it, flags override it field by field,
and the run writes the resolved config (every default filled in) as
``config.json`` and in the file's own format as ``config.<ext>``.
``pcail config show`` prints a method's defaults as a file to start from.
"""

from __future__ import annotations

import json
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pcail.config import PARAMS_USED, ConfigError, TrainConfig

FORMATS = ("yaml", "toml", "json")
_SUFFIX = {".yaml": "yaml", ".yml": "yaml", ".toml": "toml", ".json": "json"}


def file_format(path: str | Path) -> str:
    """``yaml``, ``toml`` or ``json`` from the file's suffix.

    Raises:
        ConfigError: On ``config`` for another suffix.
    """
    fmt = _SUFFIX.get(Path(path).suffix.lower())
    if fmt is None:
        raise ConfigError(
            "config", f"{path}: a config file ends in .yaml, .yml, .toml or .json"
        )
    return fmt


def parse_config_text(text: str, fmt: str, where: str = "config") -> dict[str, Any]:
    """The mapping in ``text``; malformed text is an error naming the file."""
    try:
        if fmt == "yaml":
            import yaml

            data = yaml.safe_load(text)
        elif fmt == "toml":
            data = tomllib.loads(text)
        else:
            data = json.loads(text)
    except Exception as exc:  # yaml.YAMLError, TOMLDecodeError, JSONDecodeError
        raise ConfigError("config", f"{where}: malformed {fmt}: {exc}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError("config", f"{where}: must hold a mapping of config fields")
    return data


def read_config_file(path: str | Path) -> dict[str, Any]:
    """The fields in a YAML, TOML or JSON config file (not yet validated)."""
    path = Path(path)
    fmt = file_format(path)
    if not path.is_file():
        raise ConfigError("config", f"{path}: no such file")
    return parse_config_text(path.read_text(), fmt, str(path))


def merge(base: Mapping[str, Any], changes: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` with ``changes``; ``ppo`` and ``params`` merge field by field."""
    out = dict(base)
    for key, value in changes.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = {**out[key], **value}
        else:
            out[key] = value
    return out


def complete_ppo(data: Mapping[str, Any]) -> dict[str, Any]:
    """``data`` with a partial ``ppo`` mapping filled in from the task's PPO
    defaults (:func:`pcail.tasks.ppo_defaults`), so that a file or a flag
    changes only the fields it names."""
    import dataclasses

    from pcail.tasks import ppo_defaults

    out = dict(data)
    ppo = out.get("ppo")
    if isinstance(ppo, Mapping):
        base = dataclasses.asdict(ppo_defaults(str(out.get("env_id", "")))[0])
        out["ppo"] = {**base, **ppo}
    return out


def _without_none(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: _without_none(v) for k, v in data.items() if v is not None}
    if isinstance(data, tuple):
        return list(data)
    return data


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return json.dumps(str(value))


def dump_config(data: Mapping[str, Any], fmt: str) -> str:
    """``data`` (a config's fields) as YAML, TOML or JSON text; None values
    are left out (they are the fields' defaults, and TOML has no null)."""
    clean = _without_none(dict(data))
    if fmt == "json":
        return json.dumps(clean, indent=2) + "\n"
    if fmt == "yaml":
        import yaml

        return yaml.safe_dump(clean, sort_keys=False)
    if fmt != "toml":
        raise ConfigError("format", f"choose from {', '.join(FORMATS)}")
    lines = [
        f"{k} = {_toml_value(v)}" for k, v in clean.items() if not isinstance(v, dict)
    ]
    for key, table in clean.items():
        if isinstance(table, dict):
            lines += ["", f"[{key}]"]
            lines += [f"{k} = {_toml_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


def starter_config(algo: str, env_id: str, dataset: str) -> dict[str, Any]:
    """A method's defaults as a file's fields: the run fields, the task's PPO
    defaults and only the method parameters ``algo`` reads."""
    config = TrainConfig(algo=algo, env_id=env_id, dataset=dataset)
    data = config.to_dict()
    used = PARAMS_USED[algo]
    data["params"] = {k: v for k, v in data["params"].items() if k in used}
    return data


def write_resolved(config: TrainConfig, run_dir: Path, fmt: str) -> Path | None:
    """The resolved config beside the run in ``fmt`` (``config.json`` is
    written by every run; this adds ``config.yaml`` or ``config.toml``)."""
    if fmt == "json":
        return None
    path = run_dir / f"config.{fmt}"
    path.write_text(dump_config(config.to_dict(), fmt))
    return path
