"""fuzzy subpackage of hrbr_fuzzy_nav."""

from __future__ import annotations

__all__: list[str] = []
