"""Sub-commands of ``hrbr-nav``; each module defines ``register(subparsers)``."""

from __future__ import annotations

__all__: list[str] = []
