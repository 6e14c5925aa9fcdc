"""The skill registry: every `Skill` subclass of the `skills` package, indexed by name.

Registration is declarative: a skill class carries its `SkillSpec` as ``spec`` next to the
class. The registry imports every module of the `skills` package (sub-packages included) and
collects the classes that define one; two classes claiming one name is an error.
"""

from __future__ import annotations

import difflib
import importlib
import pkgutil
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import lru_cache

from bookbot_bt import skills
from bookbot_bt.errors import BookbotError
from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.spec import SkillSpec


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


@lru_cache(maxsize=1)
def load_registry() -> Registry:
    """Discover every skill; cached, since the skills package does not change in a run."""
    classes: dict[str, type[Skill]] = {}
    for cls in _walk_skill_classes():
        name = cls.spec.name
        if name in classes and classes[name] is not cls:
            other = classes[name]
            raise RegistryError(
                f"skill name {name!r} is claimed by {other.__module__}.{other.__qualname__} "
                f"and {cls.__module__}.{cls.__qualname__}"
            )
        classes[name] = cls
    return Registry(classes)
