"""The ``wing-model`` command line."""
