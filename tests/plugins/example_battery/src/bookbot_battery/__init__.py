"""An example package that registers a bookbot skill through an entry point."""
