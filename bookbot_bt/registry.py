"""The skill registry: every `Skill` subclass of `bookbot_bt.skills` and of plugins, by name.

Registration is declarative: a skill class carries its `SkillSpec` as ``spec`` next to the
class. The registry imports every module of `bookbot_bt.skills` (sub-packages included) and
collects the classes that define one, then loads each entry point of the group
``bookbot_bt.skills`` that installed distributions declare (docs/skills.md, Skills from other
packages); two classes claiming one name is an error.
"""

from __future__ import annotations

import difflib
import importlib
import pkgutil
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import lru_cache
from importlib import metadata

from bookbot_bt import skills
from bookbot_bt.errors import BookbotError
from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.spec import SkillSpec

#: The entry-point group through which other distributions register skills.
ENTRY_POINT_GROUP = "bookbot_bt.skills"


class RegistryError(BookbotError):
    """The skills package is inconsistent (a duplicate name, a module that fails)."""


@dataclass(frozen=True)
class Registry:
    """Skill name -> skill class, read-only."""

    classes: Mapping[str, type[Skill]]

    def __contains__(self, name: object) -> bool:
        return name in self.classes

    def __iter__(self) -> Iterator[str]:
        return iter(sorted(self.classes))

    def __len__(self) -> int:
        return len(self.classes)

    def spec(self, name: str) -> SkillSpec:
        return self.classes[name].spec

    def skill_class(self, name: str) -> type[Skill]:
        return self.classes[name]

    def specs(self) -> list[SkillSpec]:
        return [self.classes[name].spec for name in sorted(self.classes)]

    def with_skills(self, *classes: type[Skill]) -> Registry:
        """A registry with ``classes`` added (an embedding program's own skills).

        Raises:
            RegistryError: a class without a `SkillSpec`, or one whose name is taken.
        """
        merged = dict(self.classes)
        for cls in classes:
            _check_skill_class(cls, f"{cls.__module__}.{cls.__qualname__}")
            _claim(merged, cls)
        return Registry(merged)

    def closest(self, name: str, extra: tuple[str, ...] = ()) -> list[str]:
        """The registered names (and ``extra``) closest to a misspelt ``name``."""
        return closest_names(name, (*self.classes, *extra))


def closest_names(name: str, candidates: tuple[str, ...] | list[str], n: int = 3) -> list[str]:
    """Up to ``n`` of ``candidates`` that look like ``name``, best first."""
    return difflib.get_close_matches(name, list(candidates), n=n, cutoff=0.5)


def _walk_skill_classes() -> Iterator[type[Skill]]:
    for info in pkgutil.walk_packages(skills.__path__, prefix="bookbot_bt.skills."):
        module = importlib.import_module(info.name)
        for value in vars(module).values():
            if (
                isinstance(value, type)
                and issubclass(value, Skill)
                and value.__module__ == module.__name__
                and "spec" in vars(value)
            ):
                yield value


def _check_skill_class(value: object, where: str) -> None:
    if not (isinstance(value, type) and issubclass(value, Skill)):
        raise RegistryError(
            f"{where}: expected a subclass of bookbot_bt.skills.Skill, got {value!r}"
        )
    if not isinstance(vars(value).get("spec"), SkillSpec):
        raise RegistryError(f"{where}: {value.__qualname__} has no `spec = SkillSpec(...)`")


def _claim(classes: dict[str, type[Skill]], cls: type[Skill]) -> None:
    name = cls.spec.name
    if name in classes and classes[name] is not cls:
        other = classes[name]
        raise RegistryError(
            f"skill name {name!r} is claimed by {other.__module__}.{other.__qualname__} "
            f"and {cls.__module__}.{cls.__qualname__}"
        )
    classes[name] = cls


def plugin_entry_points() -> list[metadata.EntryPoint]:
    """The installed entry points of the group `bookbot_bt.skills`, by name."""
    found = metadata.entry_points(group=ENTRY_POINT_GROUP)
    unique = {(point.name, point.value): point for point in found}
    return [unique[key] for key in sorted(unique)]


def _plugin_skill_classes() -> Iterator[type[Skill]]:
    """Skill classes other distributions register under the entry-point group."""
    for point in plugin_entry_points():
        dist = getattr(point, "dist", None)
        source = f" of distribution {dist.name}" if dist is not None else ""
        where = f"entry point {point.name} = {point.value!r}{source} (group {ENTRY_POINT_GROUP})"
        try:
            value = point.load()
        except Exception as error:  # any import error of a plugin is reported by its name
            raise RegistryError(f"{where}: cannot load: {type(error).__name__}: {error}") from error
        _check_skill_class(value, where)
        if value.spec.name != point.name:
            raise RegistryError(
                f"{where}: the entry point must be named after its skill, {value.spec.name!r}"
            )
        yield value


@lru_cache(maxsize=1)
def load_registry() -> Registry:
    """Every skill: this package's, then those installed packages register; cached.

    Raises:
        RegistryError: two classes claim one name, or a plugin cannot be loaded.
    """
    classes: dict[str, type[Skill]] = {}
    for cls in _walk_skill_classes():
        _claim(classes, cls)
    for cls in _plugin_skill_classes():
        _claim(classes, cls)
    return Registry(classes)
