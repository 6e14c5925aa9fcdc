"""What a node can do, known before it runs: succeed, fail, stay RUNNING across ticks.

A small abstract interpretation over the checked `NodeSpec` tree. Skills say what they can
do in their `SkillSpec` (``instant``, ``outcomes``); composites and decorators combine their
children's. The linter uses it (reactive hazards, branches that can never run, timeouts
shorter than their child) and so does `guard`, whose condition must be instant.
"""

from __future__ import annotations

from dataclasses import dataclass

from bookbot_bt.loader.spec import FOREVER, GUARD, ON_HALTED, NodeSpec
from bookbot_bt.registry import Registry


@dataclass(frozen=True)
class Outcomes:
    """What a node can end a tick with.

    Attributes:
        success, failure: it can return SUCCESS / FAILURE.
        running: it can return RUNNING and be ticked again (takes more than one tick).
        min_s: the least clock time it needs before it can succeed (0 when unknown).
    """

    success: bool
    failure: bool
    running: bool
    min_s: float = 0.0


def outcomes(spec: NodeSpec, registry: Registry) -> Outcomes:
    """The outcomes of ``spec`` (unknown skills count as able to do anything)."""
    kids = [outcomes(child, registry) for child in spec.children]
    kind, settings = spec.kind, spec.settings
    if kind == "sequence":
        return _sequence(kids)
    if kind in ("selector", "fallback"):
        return _selector(kids)
    if kind == "parallel":
        return _parallel(kids, one=settings.get("policy") == "one")
    if kind == GUARD:
        return _sequence(kids)
    if kind == ON_HALTED:
        return kids[0]
    if kind in ("retry", "until_success"):
        attempts = int(settings["attempts"]) if _known(settings, "attempts") else 2
        if kind == "until_success":
            attempts = FOREVER
        child = kids[0]
        return Outcomes(
            child.success,
            child.failure and attempts != FOREVER,
            child.running or (child.failure and attempts != 1),
            child.min_s,
        )
    if kind == "repeat":
        times = int(settings["times"]) if _known(settings, "times") else 2
        child = kids[0]
        return Outcomes(
            child.success and times != FOREVER,
            child.failure,
            child.running or (child.success and times != 1),
            child.min_s * max(times, 1),
        )
    if kind == "until_failure":
        child = kids[0]
        return Outcomes(child.failure, False, child.running or child.success, 0.0)
    if kind == "invert":
        child = kids[0]
        return Outcomes(child.failure, child.success, child.running, 0.0)
    if kind == "force_success":
        child = kids[0]
        return Outcomes(child.success or child.failure, False, child.running, 0.0)
    if kind == "force_failure":
        child = kids[0]
        return Outcomes(False, child.success or child.failure, child.running, 0.0)
    if kind == "timeout":
        child = kids[0]
        return Outcomes(child.success, child.failure or child.running, child.running, child.min_s)
    return _skill(spec, registry)


def _known(settings: dict[str, object], key: str) -> bool:
    return isinstance(settings.get(key), int)


def _skill(spec: NodeSpec, registry: Registry) -> Outcomes:
    if spec.kind not in registry:
        return Outcomes(True, True, True)
    skill = registry.spec(spec.kind)
    min_s = 0.0
    seconds = spec.settings.get("seconds")
    if spec.kind == "wait":
        min_s = float(seconds) if isinstance(seconds, (int, float)) else 1.0
    running = not skill.instant and not (spec.kind == "wait" and min_s == 0.0)
    return Outcomes("success" in skill.outcomes, "failure" in skill.outcomes, running, min_s)


def _sequence(kids: list[Outcomes]) -> Outcomes:
    success, failure, running, min_s = True, False, False, 0.0
    for kid in kids:  # a child is reached only when all before it can succeed
        failure = failure or kid.failure
        running = running or kid.running
        min_s += kid.min_s
        if not kid.success:
            success = False
            break
    return Outcomes(success, failure, running, min_s)


def _selector(kids: list[Outcomes]) -> Outcomes:
    success, failure, running = False, True, False
    times = []
    for kid in kids:  # a child is reached only when all before it can fail
        success = success or kid.success
        running = running or kid.running
        if kid.success:
            times.append(kid.min_s)
        if not kid.failure:
            failure = False
            break
    return Outcomes(success, failure, running, min(times, default=0.0))


def _parallel(kids: list[Outcomes], *, one: bool) -> Outcomes:
    if one:
        times = [kid.min_s for kid in kids if kid.success]
        return Outcomes(
            any(kid.success for kid in kids),
            any(kid.failure for kid in kids),
            any(kid.running for kid in kids),
            min(times, default=0.0),
        )
    return Outcomes(
        all(kid.success for kid in kids),
        any(kid.failure for kid in kids),
        any(kid.running for kid in kids),
        max((kid.min_s for kid in kids), default=0.0),
    )
