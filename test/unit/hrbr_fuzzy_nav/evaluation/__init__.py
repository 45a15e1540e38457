"""Bag-layer tests: a package so the test modules can share ``bag_builders`` (importlib mode)."""
