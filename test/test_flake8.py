# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
ROS's flake8 check, as ROS packages carry it (ament_flake8 with its own configuration).

ruff.toml is set to agree, so `make lint` reports the same findings first.
"""

from pathlib import Path

from ament_flake8.main import main_with_errors
import pytest

ROOT = Path(__file__).resolve().parents[1]
#: The package's Python sources (the venvs, build trees and recordings beside them are not).
SOURCES = ('wing_model', 'test', 'benchmarks', 'launch_scripts', 'validation', 'setup.py')


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    rc, errors = main_with_errors(argv=[str(ROOT / p) for p in SOURCES if (ROOT / p).exists()])
    assert rc == 0, f'found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)
