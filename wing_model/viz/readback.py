# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Read an ``.rrd`` back into numpy (tests, benchmarks, comparisons) with ``rerun.chunk``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
from rerun.chunk import RrdReader
from wing_model.viz.logger import TIMELINE


def read_component(path: str | Path, entity: str, component: str) -> tuple[np.ndarray, list]:
    """
    All temporal rows of ``entity``'s ``component`` (e.g. 'Scalars:scalars'), sorted by sim time.

    Returns
    -------
        (times, values): sim_time in int ns, shape (n,); per row the component's list as numpy
        array.

    """
    want = '/' + entity.strip('/')
    times: list[int] = []
    values: list = []
    for chunk in RrdReader(path).stream():
        if chunk.entity_path != want or chunk.is_static or TIMELINE not in chunk.timeline_names:
            continue
        batch = chunk.to_record_batch()
        if component not in batch.schema.names:
            continue
        t = batch.column(TIMELINE).cast(pa.int64()).to_numpy(zero_copy_only=False)
        col = batch.column(component).to_pylist()
        for ti, v in zip(t, col, strict=True):
            if v is not None:
                times.append(int(ti))
                values.append(np.asarray(v, dtype=float))
    order = np.argsort(np.asarray(times, dtype=np.int64), kind='stable')
    return np.asarray(times, dtype=np.int64)[order], [values[i] for i in order]


def read_scalars(path: str | Path, entity: str) -> tuple[np.ndarray, np.ndarray]:
    """Scalars rows of ``entity``: times int ns (n,), values (n, k)."""
    t, v = read_component(path, entity, 'Scalars:scalars')
    return t, (np.stack(v) if v else np.zeros((0, 0)))


def entity_paths(path: str | Path) -> set[str]:
    """Every entity path holding data in the recording (without the leading '/')."""
    return {
        c.entity_path.lstrip('/')
        for c in RrdReader(path).stream()
        if not c.entity_path.startswith('/__')
    }


def data_signature(path: str | Path) -> dict[tuple[str, str], list[tuple[int, tuple]]]:
    """
    Per (entity, component).

    Sorted (sim_time ns, values) of all sim-time rows plus static rows (time −1).

    Row ids and the wall-clock ``log_time`` are left out, so two recordings of the same messages
    (live and offline) give equal signatures.
    """
    sig: dict[tuple[str, str], list[tuple[int, tuple]]] = {}
    for chunk in RrdReader(path).stream():
        if chunk.entity_path.startswith('/__'):
            continue
        batch = chunk.to_record_batch()
        has_t = TIMELINE in batch.schema.names
        t = (
            batch.column(TIMELINE).cast(pa.int64()).to_numpy(zero_copy_only=False)
            if has_t
            else None
        )
        for field in batch.schema:
            if field.metadata is None or field.metadata.get(b'rerun:kind') != b'data':
                continue
            rows = batch.column(field.name).to_pylist()
            out = sig.setdefault((chunk.entity_path, field.name), [])
            for i, v in enumerate(rows):
                if v is not None:
                    out.append((int(t[i]) if t is not None else -1, repr(v)))
    return {k: sorted(v) for k, v in sig.items()}


def recording_ids(path: str | Path) -> list[str]:
    """Return the recording ids of the recording stores in the file."""
    return [entry.recording_id for entry in RrdReader(path).recordings()]


def view_origins(path: str | Path) -> list[str]:
    """Return the origins of the views of the file's blueprint, sorted."""
    reader = RrdReader(path)
    origins = []
    for store in reader.blueprints():
        for chunk in reader.stream(store=store):
            batch = chunk.to_record_batch()
            if 'ViewBlueprint:space_origin' in batch.schema.names:
                for row in batch.column('ViewBlueprint:space_origin').to_pylist():
                    origins.extend(row or [])
    return sorted(origins)
