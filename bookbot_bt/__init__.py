"""bookbot_bt: the behaviour-tree task executive of a library robot that fetches books."""

from bookbot_bt.errors import BookbotError

__all__ = ["BookbotError", "__version__"]

__version__ = "0.1.0"
