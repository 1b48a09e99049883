# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Every source file carries the copyright notice and the SPDX licence identifier.

The licence is the LICENSE file's (Apache-2.0, as package.xml and setup.py declare it).
"""

import os
from pathlib import Path
import subprocess
import xml.etree.ElementTree as ET

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTICE = '# Copyright 2026 wing_model developers'
SPDX = 'SPDX-License-Identifier: Apache-2.0'
#: Not sources: virtual environments, colcon's trees, recordings, npm's packages.
SKIP_DIRS = {'.git', 'build', 'install', 'log', 'runs', 'node_modules', '__pycache__'}


def _is_source(rel: str) -> bool:
    return rel.endswith(('.py', '.sh', '.mjs')) or rel in ('.ci/run', 'Makefile')


def _sources() -> list[str]:
    """Return the repository's source files (git's list; a walk where there is no git)."""
    try:
        listed = subprocess.run(['git', 'ls-files'], cwd=ROOT, capture_output=True, text=True,
                                check=True, timeout=30).stdout.split()
    except (OSError, subprocess.SubprocessError):
        listed = []
        for top, dirs, names in os.walk(ROOT):
            dirs[:] = [d for d in dirs if d not in SKIP_DIRS and not d.startswith('.venv')]
            listed += [os.path.relpath(os.path.join(top, n), ROOT) for n in names]
    return sorted(rel for rel in listed if _is_source(rel) and (ROOT / rel).is_file())


@pytest.mark.copyright
@pytest.mark.linter
def test_every_source_file_has_the_notice_and_spdx_identifier():
    files = _sources()
    assert len(files) > 100, files  # the walk found the package
    missing = []
    for rel in files:
        head = (ROOT / rel).read_text(encoding='utf-8').split('\n')[:4]
        comment = '//' if rel.endswith('.mjs') else '#'
        notice = NOTICE.replace('#', comment, 1)
        if notice not in head or f'{comment} {SPDX}' not in head:
            missing.append(rel)
    assert not missing, f'{len(missing)} files without the notice and SPDX line: {missing}'


@pytest.mark.copyright
def test_the_licence_file_is_the_one_the_manifests_declare():
    assert 'Apache License' in (ROOT / 'LICENSE').read_text()
    assert ET.parse(ROOT / 'package.xml').getroot().findtext('license') == 'Apache-2.0'
    assert "license='Apache-2.0'" in (ROOT / 'setup.py').read_text()
