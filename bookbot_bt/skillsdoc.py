"""Text about skills, generated from the registry (for `bookbot skills` and docs/trees.md)."""

from __future__ import annotations

from bookbot_bt.registry import Registry
from bookbot_bt.skills.spec import Param, SkillSpec


def param_line(name: str, param: Param) -> str:
    """``margin_m: float = 0.004 m, in [0, 0.02]: clearance``."""
    default = "required" if param.required else f"= {param.default!r}"
    unit = f" {param.unit}" if param.unit else ""
    bounds = ""
    if param.low is not None or param.high is not None:
        low = "-inf" if param.low is None else f"{param.low:g}"
        high = "inf" if param.high is None else f"{param.high:g}"
        bounds = f", in [{low}, {high}]{unit}"
    choices = f", one of {', '.join(param.choices)}" if param.choices else ""
    text = f"{name}: {param.type_name} {default}{unit if not param.required else ''}"
    return f"{text}{bounds}{choices}" + (f": {param.description}" if param.description else "")


def list_skills(registry: Registry) -> str:
    """Every skill, one block each."""
    blocks = []
    for spec in registry.specs():
        lines = [f"{spec.name}: {spec.description}"]
        lines.extend(f"    {param_line(name, p)}" for name, p in spec.params.items())
        lines.extend(f"    reads  {key}" for key in spec.reads)
        lines.extend(f"    writes {key}" for key in spec.writes)
        blocks.append("\n".join(lines))
    return "\n".join(blocks)


def describe_skill(spec: SkillSpec) -> str:
    """One skill in full."""
    lines = [spec.name, f"    {spec.description}", "", "Parameters:"]
    if spec.params:
        lines.extend(f"    {param_line(name, p)}" for name, p in spec.params.items())
    else:
        lines.append("    none")
    lines.append("Blackboard:")
    if spec.reads or spec.writes:
        lines.extend(f"    reads  {key}: {what}" for key, what in spec.reads.items())
        lines.extend(f"    writes {key}: {what}" for key, what in spec.writes.items())
    else:
        lines.append("    none")
    needs = [
        word
        for word, flag in (("drivers", spec.uses_drivers), ("robot model", spec.uses_robot))
        if flag
    ]
    lines.append(f"Needs: {', '.join(needs) or 'nothing (runs without a robot)'}")
    return "\n".join(lines)


def markdown_reference(registry: Registry) -> str:
    """The skills section of docs/trees.md."""
    lines = []
    for spec in registry.specs():
        lines.append(f"### `{spec.name}`\n")
        lines.append(f"{spec.description}\n")
        if spec.params:
            lines.append("| parameter | type | default | unit | range | description |")
            lines.append("|---|---|---|---|---|---|")
            for name, p in spec.params.items():
                default = "required" if p.required else f"`{p.default!r}`"
                low = "" if p.low is None else f"{p.low:g}"
                high = "" if p.high is None else f"{p.high:g}"
                span = f"{low} .. {high}" if (low or high) else (", ".join(p.choices) or "")
                cells = (f"`{name}`", p.type_name, default, p.unit, span, p.description)
                lines.append("| " + " | ".join(cells) + " |")
            lines.append("")
        for key, what in spec.reads.items():
            lines.append(f"- reads `{key}`: {what}")
        for key, what in spec.writes.items():
            lines.append(f"- writes `{key}`: {what}")
        lines.append("")
    return "\n".join(lines)
