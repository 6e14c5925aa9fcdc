"""Skills: one py_trees behaviour per module, each with its `SkillSpec` next to the class.

`bookbot_bt.registry` imports every module of this package and indexes the classes that
define ``spec``. Modules import only light libraries at module level (numpy at most);
OpenCV and Pinocchio are imported where they are used, so building a tree stays fast.
"""

from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.spec import REQUIRED, Param, SkillSpec

__all__ = ["REQUIRED", "Param", "Skill", "SkillSpec"]
