# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
package.xml against setup.py.

Every runtime requirement is a rosdep key in package.xml or named in the README as pip-only; the
licence package.xml declares has its text in LICENSE.
"""

from __future__ import annotations

import ast
import re
import xml.etree.ElementTree as ET

from wing_model.paths import share_dir

ROOT = share_dir()
#: PyPI name -> rosdep key (rosdistro's python.yaml)
ROSDEP = {
    'numpy': 'python3-numpy',
    'scipy': 'python3-scipy',
    'PyYAML': 'python3-yaml',
    'matplotlib': 'python3-matplotlib',
    'tqdm': 'python3-tqdm',
    'zstandard': 'python3-zstandard',
}


def _install_requires() -> list[str]:
    tree = ast.parse((ROOT / 'setup.py').read_text())
    call = next(
        n
        for n in ast.walk(tree)
        if isinstance(n, ast.Call) and getattr(n.func, 'id', '') == 'setup'
    )
    value = next(k.value for k in call.keywords if k.arg == 'install_requires')
    return [re.split(r'[<>=!~ ]', ast.literal_eval(e))[0] for e in value.elts]


def test_every_runtime_requirement_is_declared_or_named_pip_only():
    manifest = ET.parse(ROOT / 'package.xml').getroot()
    exec_depends = {e.text for e in manifest.iter('exec_depend')}
    readme = (ROOT / 'README.md').read_text()
    sentence = re.search(r'\*\*(.+?) come from pip\s+only\*\*', readme, re.S)
    assert sentence, 'README names no pip-only dependencies'
    pip_only = set(re.findall(r'`([^`]+)`', sentence.group(1)))
    requirements = _install_requires()
    assert requirements, 'setup.py lists no install_requires'
    for name in requirements:
        assert ROSDEP.get(name) in exec_depends or name in pip_only, name
    assert {'launch', 'launch_ros', 'rclpy'} <= exec_depends


def test_the_declared_licence_has_its_text():
    manifest = ET.parse(ROOT / 'package.xml').getroot()
    assert manifest.findtext('license') == 'Apache-2.0'
    text = (ROOT / 'LICENSE').read_text()
    assert 'Apache License' in text and 'Version 2.0, January 2004' in text
    assert 'TERMS AND CONDITIONS FOR USE, REPRODUCTION, AND DISTRIBUTION' in text
