# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""The repository's scripts outside the package (benchmarks/, validation/), imported by path."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[2]


def load_script(relative: str, name: str) -> ModuleType:
    """Import the script at ``relative`` (to the repository root) as module ``name``."""
    spec = importlib.util.spec_from_file_location(name, ROOT / relative)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
