"""Code that several skills share: the stepped lifecycle, frames, scans, arm plans.

Nothing here is a skill: the registry collects only classes that define a ``spec``.
"""

from bookbot_bt.skills.support.steps import SkillFailed, StepSkill

__all__ = ["SkillFailed", "StepSkill"]
