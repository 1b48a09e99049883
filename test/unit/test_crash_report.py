# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""The suite's failure reports find a crashed node's faulthandler stacks in its node log."""

from __future__ import annotations

from support.crashes import fatal_blocks, logs_named_in


def test_the_block_of_the_crashed_node_is_cut_from_an_interleaved_log(tmp_path):
    log = tmp_path / 'nodes.log'
    log.write_text(
        '[recorder] [INFO] recording\n'
        '[kinematics_generator] Fatal Python error: Segmentation fault\n'
        '[recorder] [INFO] /clock: 0 messages\n'
        '[kinematics_generator] Current thread 0x1 (most recent call first):\n'
        '[kinematics_generator]   File "runner.py", line 172 in _spin_events\n'
        '[kinematics_generator] Extension modules: numpy (total: 1)\n'
        '[launcher] kinematics_generator exited with code -11 (signal SIGSEGV)\n'
    )
    message = f'wing-model mission: error: the graph stopped; node log: {log}\n'
    assert logs_named_in(message) == [log]
    (block,) = fatal_blocks([log, log, tmp_path / 'missing.log'])
    lines = block.splitlines()
    assert lines[0] == f'{log}:' and len(lines) == 5
    assert lines[1].endswith('Segmentation fault') and 'line 172 in _spin_events' in lines[3]
    assert all(line.startswith('[kinematics_generator]') for line in lines[1:])
    assert fatal_blocks([tmp_path / 'missing.log']) == []
