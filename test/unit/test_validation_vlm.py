# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
validation/vlm_crosscheck.py: the vortex-lattice smoke run and the missing-extra error.

The smoke run needs the optional extra ``validation`` (PteraSoftware) and skips without it, as
in CI; the missing-extra test always runs, with an import of PteraSoftware made to fail.
"""

from __future__ import annotations

import importlib
import os
import subprocess
import sys

import pytest
from support.scripts import load_script, ROOT

SCRIPT = ROOT / 'validation' / 'vlm_crosscheck.py'
MESSAGE = (
    'vlm_crosscheck: PteraSoftware is not installed; install the validation extra: '
    "pip install -e '.[validation]'"
)


def _script():
    return load_script('validation/vlm_crosscheck.py', 'vlm_crosscheck')


def test_without_the_extra_the_script_prints_one_line_and_exits_2(tmp_path):
    # a pterasoftware package that fails to import shadows any installed one
    fake = tmp_path / 'pterasoftware'
    fake.mkdir()
    (fake / '__init__.py').write_text("raise ImportError('simulated: not installed')\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), str(ROOT)]))
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), '--json'],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=120,
    )
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.splitlines() == [MESSAGE]
    assert 'Traceback' not in proc.stderr
    assert proc.stdout == ''
    assert not list(tmp_path.glob('*.png'))


def test_main_returns_2_when_the_import_fails(monkeypatch, capsys):
    module = _script()
    real = importlib.import_module

    def fail(name, *args, **kwargs):
        if name == 'pterasoftware':
            raise ModuleNotFoundError("No module named 'pterasoftware'")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(module.importlib, 'import_module', fail)
    assert module.main(['--designs', 'guillemot']) == 2
    out, err = capsys.readouterr()
    assert out == ''
    assert err == MESSAGE + '\n'
    assert module.EXTRA_MESSAGE == MESSAGE


def test_vlm_smoke_run_gives_thrust_of_the_unsteady_models_order():
    pytest.importorskip(
        'pterasoftware',
        reason="PteraSoftware is not installed (optional extra: pip install -e '.[validation]')",
    )
    module = _script()
    if not module.unsteady_available():
        pytest.skip("cycle_performance has no hydro_model='unsteady' yet")
    from wing_model.config import guillemot_defaults

    defaults = guillemot_defaults()
    design = next(d for d in module._designs(defaults) if d['name'] == 'guillemot')
    run = module.vlm(design, chordwise=2, spanwise=6, cycles=2)
    unsteady = module.blade_element(design, 'unsteady', module._model_options(defaults))
    for key in ('thrust', 'hydro_power', 'efficiency'):
        assert run[key] > 0.0 and run[key] < float('inf'), (key, run[key])
    # guillemot gait: this coarse lattice gives about 5.6 N, the default 8 x 12 lattice 4.8 N
    # and the unsteady blade elements 3.1 N (docs/validation.md); "right order" is within 3 x
    assert 1 / 3 < run['thrust'] / unsteady['thrust'] < 3, (run['thrust'], unsteady['thrust'])
    assert 1 / 3 < run['hydro_power'] / unsteady['hydro_power'] < 3
    # the two power estimates of the VLM agree to the panel size
    check = run['settings']['power_check_collocation']
    assert abs(check / run['hydro_power'] - 1.0) < 0.1, (check, run['hydro_power'])
    assert len(run['thrust_history']) == run['settings']['steps_per_cycle']
