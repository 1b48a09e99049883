# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Which files make a bag, checked before anything is opened (ROS-free).

A bag is a directory with ``metadata.yaml`` (rosbag2 layout), a directory of ``.mcap`` files, or
one ``.mcap`` file. Everything that is not a regular file or a directory is refused (opening a FIFO
would block); ``metadata.yaml`` is read through :func:`wing_model.bounded_yaml.load_bounded` (size,
UTF-8, structure); anything wrong is one :class:`~wing_model.errors.UserError` line naming the
path.
"""

from __future__ import annotations

import os
from pathlib import Path
import stat

from wing_model.bag.mcapfile import MAGIC
from wing_model.bounded_yaml import load_bounded, YamlLimits
from wing_model.errors import ConfigError, UserError

METADATA_LIMITS = YamlLimits(max_bytes=4 << 20)  #: metadata.yaml of a bag: a few KB per topic


def printable(text: str) -> str:
    """
    ``text`` with control characters escaped.

    So a hostile name cannot break a one-line message.
    """
    return ''.join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))


def _mode(st_mode: int) -> str | None:
    for test, name in (
        (stat.S_ISFIFO, 'a FIFO (named pipe)'),
        (stat.S_ISSOCK, 'a socket'),
        (stat.S_ISCHR, 'a character device'),
        (stat.S_ISBLK, 'a block device'),
        (stat.S_ISDIR, 'a directory'),
    ):
        if test(st_mode):
            return name
    return None if stat.S_ISREG(st_mode) else 'not a regular file'


def _stat(path: Path, what: str, missing: str = 'does not exist') -> os.stat_result:
    """``path.stat()``; one-line UserError naming ``what`` when it is missing or unreadable."""
    try:
        return path.stat()
    except FileNotFoundError:
        raise UserError(f'{what} {str(path)!r}: {missing}') from None
    except OSError as exc:
        raise UserError(f'{what} {str(path)!r}: cannot read ({exc.strerror})') from None


def _regular(path: Path, what: str) -> int:
    """Size of ``path``; UserError unless it is a regular file (opening a FIFO would block)."""
    st = _stat(path, what)
    if (mode := _mode(st.st_mode)) is not None:
        raise UserError(f'{what} {str(path)!r}: is {mode}, not a regular file')
    return st.st_size


def _read_metadata(meta_path: Path) -> dict:
    doc = load_bounded(meta_path, what='rosbag2 metadata file', limits=METADATA_LIMITS)
    info = doc.get('rosbag2_bagfile_information') if isinstance(doc, dict) else None
    where = f'bag metadata {str(meta_path)!r}'
    if not isinstance(info, dict):
        raise ConfigError(
            f'{where}: not a rosbag2 metadata file (no rosbag2_bagfile_information mapping)'
        )
    if info.get('storage_identifier') != 'mcap':
        raise ConfigError(
            f'{where}: storage_identifier {printable(repr(info.get("storage_identifier")))}; '
            "only 'mcap' is supported"
        )
    names = info.get('relative_file_paths')
    if (
        not isinstance(names, list)
        or not names
        or not all(isinstance(n, str) and n.strip() for n in names)
    ):
        raise ConfigError(f'{where}: relative_file_paths must be a non-empty list of file names')
    return info


def resolve_bag(path: str | Path) -> tuple[list[Path], dict | None]:
    """
    MCAP files of a bag directory (from ``metadata.yaml``) or a plain file.

    And the metadata mapping.
    """
    path = Path(path)
    st = _stat(path, 'bag', 'does not exist (give a bag directory or an .mcap file)')
    if stat.S_ISREG(st.st_mode):
        return [path], None
    if not stat.S_ISDIR(st.st_mode):
        raise UserError(
            f'bag {str(path)!r}: is {_mode(st.st_mode)}, not a bag directory or an .mcap file'
        )
    meta_path = path / 'metadata.yaml'
    if not (meta_path.exists() or meta_path.is_symlink()):
        files = sorted(path.glob('*.mcap'))
        if not files:
            raise UserError(f'bag {str(path)!r}: directory has no metadata.yaml and no .mcap file')
        for f in files:
            _regular(f, 'bag file')
        return files, None
    _regular(meta_path, 'bag metadata')
    info = _read_metadata(meta_path)
    files = [path / Path(p).name for p in info['relative_file_paths']]
    if missing := [str(f) for f in files if not f.exists()]:
        raise UserError(f'bag {str(path)!r}: files listed in metadata.yaml are missing: {missing}')
    for f in files:
        _regular(f, 'bag file')
    return files, info


def check_magic(path: Path) -> int:
    size = _regular(path, 'bag file')
    with open(path, 'rb') as f:
        head = f.read(len(MAGIC))
    if head != MAGIC:
        what = 'empty file' if size == 0 else 'bad magic bytes'
        raise UserError(f'bag file {str(path)!r}: not an MCAP file ({what})')
    return size
