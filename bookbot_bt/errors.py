"""The root of the one exception tree; each package subclasses it with its own context."""

from __future__ import annotations


class BookbotError(Exception):
    """Root of every error this project raises on purpose."""


class ConfigError(BookbotError):
    """A configuration file or value is wrong; the message names the file and key."""

    def __init__(self, message: str, *, source: str = "", key: str = "") -> None:
        self.source = source
        self.key = key
        where = ": ".join(part for part in (source, key) if part)
        super().__init__(f"{where}: {message}" if where else message)
