"""Property tests: a package so the test modules can share ``strategies`` (importlib mode)."""
