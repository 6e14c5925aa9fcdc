"""Benchmark suites: the worlds and targets of `bookbot bench fetch_book`, as data files.

A suite is a YAML file, ``bookbot_bt/bench/suites/NAME.yaml`` for the shipped ones (easy,
paper, hard) or any path ending in ``.yaml``; a new one needs no code:

```yaml
suite: paper                   # its name in the report
description: what it models    # free text
sim: {waver_mm: 5.0}           # the robot config's sim section (docs/simulation.md, Settings)
targets:
  shelves: [B1]                # shelf ids of the map, or "all"
  boards: [1]                  # board indices, or "all" (every board of those shelves)
  end_margin_m: 0.12           # targets at least this far inside the board's ends (0: any)
  position_error_m: 0.15       # the catalogue's position is off by up to this (uniform)
  thickness_error_mm: 2.0      # the catalogue's thickness is off by up to this (uniform)
faults:
  share: 0.25                  # extra trials with an injected fault, per clean trial
  kinds: [stack, neighbour, drop]
time:
  frame_cost_s: 1.0            # charged per camera frame (capture and perception)
  plan_cost_s: 0.2             # charged per arm trajectory (planning)
timeout_s: 600                 # clock limit of one trial
```

Every key but ``suite`` is optional. A wrong key or value is a `ConfigError` naming the
file and the key (``paper.yaml: targets.position_error_m: ...``); the ``sim`` section is
checked by `bookbot_bt.drivers.sim.SimSettings` the same way.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from bookbot_bt.errors import ConfigError

SUITES_DIR = Path(__file__).resolve().parent / "suites"
FAULT_KINDS = ("stack", "neighbour", "drop")
TOP_KEYS = ("suite", "description", "sim", "targets", "faults", "time", "timeout_s")
TARGET_KEYS = ("shelves", "boards", "end_margin_m", "position_error_m", "thickness_error_mm")


@dataclass(frozen=True)
class Targets:
    """How targets are drawn and how wrong the catalogue is about them."""

    shelves: tuple[str, ...] | None = ("B1",)  # None: every shelf of the map
    boards: tuple[int, ...] | None = (1,)  # None: every board
    end_margin_m: float = 0.12
    position_error_m: float = 0.15
    thickness_error_m: float = 0.002


@dataclass(frozen=True)
class Faults:
    """Injected faults: ``share`` extra trials per clean trial, cycling through ``kinds``."""

    share: float = 0.25
    kinds: tuple[str, ...] = FAULT_KINDS


@dataclass(frozen=True)
class TimeCharge:
    """What the simulated clock does not see, charged to the pick time."""

    frame_cost_s: float = 1.0
    plan_cost_s: float = 0.2


@dataclass(frozen=True)
class Suite:
    """A checked suite."""

    name: str
    description: str = ""
    sim: Mapping[str, Any] = field(default_factory=dict)
    targets: Targets = Targets()
    faults: Faults = Faults()
    time: TimeCharge = TimeCharge()
    timeout_s: float = 600.0
    source: str = "<memory>"

    @property
    def world(self) -> str:
        """The kind of world the suite asks for (``sim.world``; geometric by default)."""
        return str(self.sim.get("world", "geometric"))


def suite_names() -> list[str]:
    """The shipped suites."""
    return sorted(path.stem for path in SUITES_DIR.glob("*.yaml"))


def load_suite(name_or_path: str) -> Suite:
    """A shipped suite by name, or a suite file by path (ending in .yaml)."""
    if name_or_path.endswith((".yaml", ".yml")):
        path = Path(name_or_path)
    else:
        path = SUITES_DIR / f"{name_or_path}.yaml"
        if not path.is_file():
            raise ConfigError(
                f"no such suite (shipped: {', '.join(suite_names())}; or give a .yaml path)",
                source=name_or_path,
            )
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as error:
        raise ConfigError(f"cannot read: {error.strerror}", source=str(path)) from error
    except yaml.YAMLError as error:
        raise ConfigError(f"not valid YAML: {error}", source=str(path)) from error
    return parse_suite(data, source=str(path))


def parse_suite(data: Any, *, source: str = "<memory>") -> Suite:
    """Check a suite given as parsed YAML."""
    from bookbot_bt.drivers.sim.settings import SimSettings

    def fail(key: str, message: str) -> ConfigError:
        return ConfigError(message, source=source, key=key)

    if not isinstance(data, Mapping):
        raise fail("", "a suite must be a mapping")
    _only(data, TOP_KEYS, "", fail)
    name = data.get("suite")
    if not isinstance(name, str) or not name:
        raise fail("suite", "missing or not a name")
    sim = data.get("sim", {}) or {}
    if not isinstance(sim, Mapping):
        raise fail("sim", "expected a mapping")
    SimSettings.from_mapping(sim, source=source)  # names the key: sim.waver_mm
    return Suite(
        name=name,
        description=str(data.get("description", "") or ""),
        sim=dict(sim),
        targets=_targets(_section(data, "targets", fail), fail),
        faults=_faults(_section(data, "faults", fail), fail),
        time=TimeCharge(
            frame_cost_s=_number(_section(data, "time", fail), "time", "frame_cost_s", 1.0, fail),
            plan_cost_s=_number(_section(data, "time", fail), "time", "plan_cost_s", 0.2, fail),
        ),
        timeout_s=_number(data, "", "timeout_s", 600.0, fail, low=1.0, high=36000.0),
        source=source,
    )


def _section(data: Mapping[str, Any], key: str, fail: Any) -> Mapping[str, Any]:
    value = data.get(key, {}) or {}
    if not isinstance(value, Mapping):
        raise fail(key, "expected a mapping")
    return value


def _only(data: Mapping[str, Any], keys: tuple[str, ...], prefix: str, fail: Any) -> None:
    for key in data:
        if key not in keys:
            where = f"{prefix}.{key}" if prefix else str(key)
            raise fail(where, f"unknown key (expected one of {', '.join(keys)})")


def _number(
    data: Mapping[str, Any],
    prefix: str,
    key: str,
    default: float,
    fail: Any,
    *,
    low: float = 0.0,
    high: float = 1000.0,
) -> float:
    where = f"{prefix}.{key}" if prefix else key
    raw = data.get(key, default)
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise fail(where, f"expected a number, got {raw!r}")
    if not low <= float(raw) <= high:
        raise fail(where, f"must be within {low:g} to {high:g}, got {raw!r}")
    return float(raw)


def _targets(data: Mapping[str, Any], fail: Any) -> Targets:
    _only(data, TARGET_KEYS, "targets", fail)
    shelves = data.get("shelves", ["B1"])
    if shelves == "all":
        shelf_ids: tuple[str, ...] | None = None
    elif isinstance(shelves, list) and shelves and all(isinstance(s, str) for s in shelves):
        shelf_ids = tuple(shelves)
    else:
        raise fail("targets.shelves", f"expected 'all' or a list of shelf ids, got {shelves!r}")
    boards = data.get("boards", [1])
    if boards == "all":
        board_ids: tuple[int, ...] | None = None
    elif (
        isinstance(boards, list)
        and boards
        and all(isinstance(b, int) and not isinstance(b, bool) and b >= 0 for b in boards)
    ):
        board_ids = tuple(boards)
    else:
        raise fail("targets.boards", f"expected 'all' or a list of board indices, got {boards!r}")
    return Targets(
        shelves=shelf_ids,
        boards=board_ids,
        end_margin_m=_number(data, "targets", "end_margin_m", 0.12, fail, high=0.5),
        position_error_m=_number(data, "targets", "position_error_m", 0.15, fail, high=1.0),
        thickness_error_m=_number(data, "targets", "thickness_error_mm", 2.0, fail, high=20.0)
        / 1000.0,
    )


def _faults(data: Mapping[str, Any], fail: Any) -> Faults:
    _only(data, ("share", "kinds"), "faults", fail)
    kinds = data.get("kinds", list(FAULT_KINDS))
    if not isinstance(kinds, list) or not all(k in FAULT_KINDS for k in kinds):
        raise fail("faults.kinds", f"expected a list of {', '.join(FAULT_KINDS)}, got {kinds!r}")
    share = _number(data, "faults", "share", 0.25, fail, high=10.0)
    if share > 0 and not kinds:
        raise fail("faults.kinds", "a share of faulty trials needs at least one kind")
    return Faults(share=share, kinds=tuple(kinds))
