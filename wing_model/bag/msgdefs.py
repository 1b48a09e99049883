# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Full ``ros2msg`` message definitions as rosbag2 stores them in MCAP schemas.

rosbag2 (``rosbag2_cpp/message_definitions``) stores the top-level ``.msg`` text first, then every
nested dependency once, each preceded by a line of 80 ``=`` and a line ``MSG: pkg/msg/Type``. The
``.msg`` files are taken from the ament index (``<prefix>/share/<pkg>/msg/<Type>.msg``), so this
module needs no ROS import.
"""

from __future__ import annotations

from functools import cache
import os
from pathlib import Path
import re

from wing_model.errors import UserError

DELIMITER = '=' * 80
PRIMITIVES = frozenset(
    'bool byte char float32 float64 int8 uint8 int16 uint16 '
    'int32 uint32 int64 uint64 string wstring'.split()
)
_TYPE_RE = re.compile(r'^[A-Za-z][A-Za-z0-9_]*/msg/[A-Za-z][A-Za-z0-9_]*$')
STAMP_FIRST_FIELDS = frozenset({'std_msgs/msg/Header', 'builtin_interfaces/msg/Time'})


def split_type(type_name: str) -> tuple[str, str]:
    """``'pkg/msg/Type'`` -> ``('pkg', 'Type')``; raise UserError for anything else."""
    if not _TYPE_RE.match(type_name or ''):
        raise UserError(f"message type {type_name!r}: expected 'package/msg/Type'")
    pkg, _, name = type_name.split('/')
    return pkg, name


def _prefixes() -> list[Path]:
    return [Path(p) for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]


@cache
def msg_file(type_name: str) -> Path:
    """
    Path of the installed ``.msg`` file of ``type_name`` ('pkg/msg/Type').

    UserError if absent.
    """
    pkg, name = split_type(type_name)
    for prefix in _prefixes():
        candidate = prefix / 'share' / pkg / 'msg' / f'{name}.msg'
        if candidate.is_file():
            return candidate
    raise UserError(
        f'message type {type_name!r}: no {pkg}/msg/{name}.msg under AMENT_PREFIX_PATH '
        f'({os.environ.get("AMENT_PREFIX_PATH", "")!r}); install the package that defines it'
    )


def _field_types(text: str, package: str) -> list[str]:
    """Non-primitive field types of one ``.msg`` text, in order, as 'pkg/msg/Type'."""
    types = []
    for raw in text.splitlines():
        line = raw.split('#', 1)[0].strip()
        if not line:
            continue
        token = line.split()[0]
        # constants ("int32 X=1") are always primitive, so the primitive test skips them
        base = re.sub(r'\[.*\]$', '', token)  # arrays: T[], T[3], T[<=3]
        base = base.split('<=')[0]  # bounded strings: string<=10
        if base in PRIMITIVES:
            continue
        if base == 'Header':
            full = 'std_msgs/msg/Header'
        elif '/' in base:
            parts = base.split('/')
            full = f'{parts[0]}/msg/{parts[-1]}'
        else:
            full = f'{package}/msg/{base}'
        types.append(full)
    return types


@cache
def full_definition(type_name: str) -> str:
    """
    rosbag2's complete ``ros2msg`` text for ``type_name``.

    (top level + every dependency once).
    """
    seen: set[str] = set()
    parts: list[str] = []

    def visit(name: str, top: bool) -> None:
        text = msg_file(name).read_text(encoding='utf-8')
        if top:
            parts.append(text)
        else:
            parts.append(f'\n{DELIMITER}\nMSG: {name}\n{text}')
        for dep in _field_types(text, split_type(name)[0]):
            if dep not in seen:
                seen.add(dep)
                visit(dep, False)

    seen.add(type_name)
    visit(type_name, True)
    return ''.join(parts)


@cache
def starts_with_stamp(type_name: str) -> bool:
    """
    Return True if the first field of the type is a std_msgs/Header or builtin_interfaces/Time.

    For such types the CDR payload starts (after the 4-byte encapsulation) with int32 sec,
    uint32 nanosec, which lets the recorder check stamps without deserializing.
    """
    text = msg_file(type_name).read_text(encoding='utf-8')
    for raw in text.splitlines():
        line = raw.split('#', 1)[0].strip()
        if line:
            deps = _field_types(line, split_type(type_name)[0])
            return bool(deps) and deps[0] in STAMP_FIRST_FIELDS
    return False
