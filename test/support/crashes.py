# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The faulthandler stacks of nodes that crashed, for a failed test's report.

A node that dies by a signal leaves its stacks ("Fatal Python error: Segmentation fault" ...
"Extension modules: ...") in the node log, which a test's assertion message shows at most the
tail of. :func:`fatal_blocks` finds them in the logs under a test's ``tmp_path`` and in the logs a
``wing-model`` error line points at (``node log: PATH``).
"""

from __future__ import annotations

from pathlib import Path
import re

#: Lines kept per crash (a stack of every thread: the main one comes first).
MAX_LINES = 60
_NODE_LOG = re.compile(r'node log: (\S+)')


def logs_named_in(text: str) -> list[Path]:
    return [Path(m.group(1).rstrip('.;,')) for m in _NODE_LOG.finditer(text)]


def fatal_blocks(paths: list[Path]) -> list[str]:
    """Return each ``Fatal Python error`` block of ``paths``, up to its ``Extension modules``."""
    blocks = []
    for path in dict.fromkeys(paths):
        try:
            lines = path.read_text(encoding='utf-8', errors='replace').splitlines()
        except OSError:
            continue
        for i, line in enumerate(lines):
            if 'Fatal Python error' not in line:
                continue
            tag = line.split(']', 1)[0] + ']' if line.startswith('[') else ''
            block = [f'{path}:']
            window = i + 4 * MAX_LINES  # the crashed node's lines among the others'
            for later in lines[i:window]:
                if tag and not later.startswith(tag):
                    continue  # another node's line, interleaved
                block.append(later)
                if 'Extension modules' in later or len(block) > MAX_LINES:
                    break
            blocks.append('\n'.join(block))
    return blocks
