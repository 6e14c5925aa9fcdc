"""Sub-commands of `bookbot`; each module defines ``register(subparsers)``."""
