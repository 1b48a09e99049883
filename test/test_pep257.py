# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""ROS's docstring check (ament_pep257, its 'ament' convention), as ROS packages carry it."""

from pathlib import Path

from ament_pep257.main import main
import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ('wing_model', 'test', 'benchmarks', 'launch_scripts', 'validation', 'setup.py')


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    rc = main(argv=[str(ROOT / p) for p in SOURCES if (ROOT / p).exists()])
    assert rc == 0, 'found code style errors / warnings (listed above)'
