"""The builtin skills that need no robot: they make trees testable on their own."""
