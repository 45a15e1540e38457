"""The shipped path-tracking laws, one module each, registered by name (``control/registry``).

Each module defines its law's class (a :class:`~hrbr_fuzzy_nav.control.base.PathTracker`) and
``LAW``, its :class:`~hrbr_fuzzy_nav.control.base.LawDefinition`: the parameter schema with
every default written once, the builder and, for the tuning path, a batched form. Adding a law
is adding one such module and one entry point (``docs/architecture.md``).
"""

from __future__ import annotations
