"""Checked access to a device's parameters in ``robot.yaml``, naming the key on error.

A driver reads its section through `Params`, which raises `ConfigError` with the config
file and the full key (``devices.arm.joints.j1.id``) when a value is missing, of the wrong
type or out of range, and when the section holds a key the driver does not know.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

from bookbot_bt.errors import ConfigError

_MISSING: Any = object()


class Params:
    """A mapping of parameters at ``prefix`` in the config file ``source``."""

    def __init__(self, data: Mapping[str, Any], *, prefix: str, source: str = "") -> None:
        self.data = data
        self.prefix = prefix
        self.source = source

    def key(self, name: str) -> str:
        """The full dotted key of ``name`` (for error messages)."""
        return f"{self.prefix}.{name}" if self.prefix else name

    def error(self, name: str, message: str) -> ConfigError:
        """A `ConfigError` for the parameter ``name``."""
        return ConfigError(message, source=self.source, key=self.key(name))

    def __contains__(self, name: str) -> bool:
        return name in self.data

    def _get(self, name: str, default: Any) -> Any:
        if name in self.data and self.data[name] is not None:
            return self.data[name]
        if default is _MISSING:
            raise self.error(name, "missing")
        return default

    def number(
        self,
        name: str,
        default: float = _MISSING,
        *,
        min_value: float | None = None,
        max_value: float | None = None,
        positive: bool = False,
    ) -> float:
        """A finite real number, optionally bounded."""
        value = self._get(name, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(name, f"expected a number, got {value!r}")
        number = float(value)
        if not math.isfinite(number):
            raise self.error(name, f"expected a finite number, got {value!r}")
        if positive and number <= 0:
            raise self.error(name, f"must be > 0, got {value!r}")
        if min_value is not None and number < min_value:
            raise self.error(name, f"must be >= {min_value}, got {value!r}")
        if max_value is not None and number > max_value:
            raise self.error(name, f"must be <= {max_value}, got {value!r}")
        return number

    def integer(
        self,
        name: str,
        default: int = _MISSING,
        *,
        min_value: int | None = None,
        max_value: int | None = None,
    ) -> int:
        """An integer, optionally bounded."""
        value = self._get(name, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(name, f"expected an integer, got {value!r}")
        if min_value is not None and value < min_value:
            raise self.error(name, f"must be >= {min_value}, got {value!r}")
        if max_value is not None and value > max_value:
            raise self.error(name, f"must be <= {max_value}, got {value!r}")
        return value

    def direction(self, name: str, default: int = 1) -> int:
        """A rotation direction: +1 or -1."""
        value = self.integer(name, default)
        if value not in (1, -1):
            raise self.error(name, f"must be 1 or -1, got {value!r}")
        return value

    def boolean(self, name: str, default: bool = _MISSING) -> bool:
        """A true/false flag."""
        value = self._get(name, default)
        if not isinstance(value, bool):
            raise self.error(name, f"expected true or false, got {value!r}")
        return value

    def string(self, name: str, default: str = _MISSING, *, choices: Iterable[str] = ()) -> str:
        """A string, optionally one of ``choices``."""
        value = self._get(name, default)
        if not isinstance(value, str):
            raise self.error(name, f"expected a string, got {value!r}")
        allowed = tuple(choices)
        if allowed and value not in allowed:
            raise self.error(name, f"expected one of {', '.join(allowed)}, got {value!r}")
        return value

    def optional_number(self, name: str) -> float | None:
        """A number, or None when absent or null."""
        if self.data.get(name) is None:
            return None
        return self.number(name)

    def section(self, name: str, *, required: bool = True) -> Params:
        """The nested mapping ``name`` as its own `Params`."""
        value = self.data.get(name)
        if value is None and not required:
            return Params({}, prefix=self.key(name), source=self.source)
        if not isinstance(value, Mapping):
            raise self.error(name, "missing or not a mapping")
        return Params(value, prefix=self.key(name), source=self.source)

    def names(self) -> tuple[str, ...]:
        """The keys of this section, in file order."""
        return tuple(str(name) for name in self.data)

    def reject_unknown(self, allowed: Iterable[str]) -> None:
        """Raise `ConfigError` naming the first key not in ``allowed``."""
        known = set(allowed)
        for name in self.data:
            if name not in known:
                raise self.error(
                    str(name), f"unknown key (expected one of {', '.join(sorted(known))})"
                )
