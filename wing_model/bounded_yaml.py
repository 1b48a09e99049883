# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
YAML from users' files with bounds.

Size, UTF-8, nesting depth, aliases, expanded size, duplicate keys.

``yaml.safe_load`` trusts its input: a 33 KB document of nested aliases ("billion laughs") expands
to billions of nodes for whoever walks it, 300 levels of nesting end in a RecursionError, a
5,000-digit integer in a ValueError, non-UTF-8 bytes in a UnicodeDecodeError, and a duplicated key
silently keeps the last value. :func:`load_bounded` reads a file with a safe loader that refuses
each of these with a one-line :class:`~wing_model.errors.ConfigError` naming the file (and the
line, where YAML knows it).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from wing_model.errors import ConfigError
import yaml


@dataclass(frozen=True)
class YamlLimits:
    """
    Bounds of one kind of file.

    The defaults fit mission and parameter files with room to spare.
    """

    max_bytes: int = 1 << 20  #: 1 MiB: the shipped missions are ~2 KB
    max_depth: int = 64  #: nesting of mappings / sequences
    max_aliases: int = 1000  #: ``*alias`` references
    max_nodes: int = 1_000_000  #: nodes of the document with every alias expanded
    max_int_digits: int = (
        30  #: far beyond any physical quantity, far below int()'s 4300-digit limit
    )


class _BoundedLoader(yaml.SafeLoader):
    """
    A safe loader that counts depth and aliases while composing and rejects duplicate keys.

    The pure-Python loader on purpose: libyaml's composer runs in C, where these hooks are not
    called (the files it reads are at most :attr:`YamlLimits.max_bytes`, so speed does not matter).
    """

    limits = YamlLimits()

    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0
        self._aliases = 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > self.limits.max_aliases:
                raise _Refused(
                    f'more than {self.limits.max_aliases} aliases', self.peek_event().start_mark
                )
            return super().compose_node(parent, index)
        self._depth += 1
        if self._depth > self.limits.max_depth:
            raise _Refused(
                f'nested deeper than {self.limits.max_depth} levels', self.peek_event().start_mark
            )
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _value in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                duplicate = key in seen
            except TypeError:  # unhashable key: the base constructor reports it
                break
            if duplicate:
                raise _Refused(f'duplicate key {key!r}', key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node):
        digits = sum(ch.isdigit() for ch in str(node.value))
        if digits > self.limits.max_int_digits:
            raise _Refused(
                f'an integer of {digits} digits (at most {self.limits.max_int_digits})',
                node.start_mark,
            )
        return super().construct_yaml_int(node)


_BoundedLoader.add_constructor('tag:yaml.org,2002:int', _BoundedLoader.construct_yaml_int)


class _Refused(Exception):
    def __init__(self, problem: str, mark=None):
        super().__init__(problem)
        self.problem, self.mark = problem, mark


def _expanded_size(node, limit: int) -> int:
    """
    Nodes of the document with aliases expanded (shared nodes counted at every use).

    Capped at limit + 1.
    """
    memo: dict[int, int] = {}
    stack = [(node, False)]
    while stack:  # iterative post-order: no recursion on deep or wide documents
        current, done = stack.pop()
        key = id(current)
        if key in memo:
            continue
        children = []
        if isinstance(current, yaml.SequenceNode):
            children = current.value
        elif isinstance(current, yaml.MappingNode):
            children = [n for pair in current.value for n in pair]
        if not done:
            stack.append((current, True))
            stack.extend((c, False) for c in children if id(c) not in memo)
            continue
        memo[key] = min(limit + 1, 1 + sum(memo[id(c)] for c in children))
    return memo[id(node)]


def _where(path: Path, mark) -> str:
    return f'{path}: line {mark.line + 1}' if mark is not None else str(path)


def load_bounded(path, *, what: str = 'YAML file', limits: YamlLimits | None = None):
    """
    Return the Python value of the YAML document in ``path``, within ``limits``.

    (None: :class:`YamlLimits`).

    Raises
    ------
        ConfigError: one line naming the file (and line) for a missing or unreadable file, a file
            over the size limit, bytes that are not UTF-8, invalid YAML, nesting, alias or
            expanded-size limits exceeded, duplicate keys, or an integer with too many digits.

    """
    path = Path(path)
    limits = limits or YamlLimits()
    try:
        with path.open('rb') as f:
            data = f.read(limits.max_bytes + 1)
    except FileNotFoundError:
        raise ConfigError(f'{path}: {what} not found') from None
    except IsADirectoryError:
        raise ConfigError(f'{path}: is a directory, not a {what}') from None
    except OSError as exc:
        raise ConfigError(f'{path}: cannot read ({exc.strerror or exc})') from None
    if len(data) > limits.max_bytes:
        raise ConfigError(
            f'{path}: {what} is larger than {limits.max_bytes // 1024} KiB; refusing to read it'
        )
    try:
        text = data.decode('utf-8')
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b'\n') + 1
        raise ConfigError(
            f'{path}: line {line}: not UTF-8 text (byte 0x{data[exc.start]:02x}); '
            f'save the {what} as UTF-8'
        ) from None
    loader_class = type('_Loader', (_BoundedLoader,), {'limits': limits})
    loader = loader_class(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        if _expanded_size(node, limits.max_nodes) > limits.max_nodes:
            raise _Refused(
                f'expands to more than {limits.max_nodes:,} nodes (aliases of aliases?)'
            )
        return loader.construct_document(node)
    except _Refused as exc:
        raise ConfigError(
            f'{_where(path, exc.mark)}: {exc.problem}; refusing the {what}'
        ) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, 'problem_mark', None)
        problem = getattr(exc, 'problem', None) or str(exc).splitlines()[0] or 'parse error'
        raise ConfigError(f'{_where(path, mark)}: not valid YAML: {problem}') from None
    except RecursionError:  # a last line of defence below the depth limit
        raise ConfigError(f'{path}: nested too deeply; refusing the {what}') from None
    finally:
        loader.dispose()
