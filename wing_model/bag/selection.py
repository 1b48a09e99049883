# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Which topics a recorder records: the rule shared by the recorder node and its launchers."""

from __future__ import annotations

import re


def topic_selected(
    topic: str,
    topics: set[str] | frozenset[str],
    regex: re.Pattern | None,
    exclude: re.Pattern | None,
) -> bool:
    """Exact list or regex (every topic when both are empty), minus the exclusions."""
    if exclude is not None and exclude.search(topic):
        return False
    if not topics and regex is None:
        return True
    return topic in topics or (regex is not None and bool(regex.search(topic)))
