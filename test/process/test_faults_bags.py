# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Hostile and damaged bags, and bounded CLI values (issue 18, "Hostile bags" / "Bounded readers").

Every hostile file is built here: a zstd bomb (a chunk declaring its real ~60 KB but holding a 33
KB zstd frame of 1 GB of zeros), a chunk honestly declaring 1 GB, a closed bag with one flipped
byte in a chunk (zstd and uncompressed), a ``metadata.yaml`` of random bytes, FIFOs, a SIGKILLed
recorder's bag. The commands run as processes (``python -m wing_model.cli.main``); each run is
bounded by its subprocess timeout (a hang fails the test), the bomb runs of ``bag info`` /
``--recover`` also by an address-space limit of 768 MiB (a reader that allocated the bomb's 1 GB
would fail).
"""

from __future__ import annotations

import hashlib
import io
import os
import random
import re
import resource
import signal
import subprocess
import sys
import time

from mcap.data_stream import RecordBuilder
from mcap.reader import make_reader
from mcap.records import Chunk
import pytest
from rosbags.highlevel import AnyReader
from support.bags import REPO, start_recorder, TYPES
from wing_model.bag import bag_info, BagWriter, iter_messages
from wing_model.bag.mcapfile import MAX_CHUNK_BYTES
from wing_model.bag.qos import profile_dict
import zstandard

pytestmark = pytest.mark.timeout(240)
N = 240  # messages of the test bag: 2 000 hex characters each, ~50 per chunk, 5 chunks
AS_LIMIT = 768 << 20


def _text(k: int) -> str:
    text = ''.join(
        hashlib.sha256(f'{k}.{i}'.encode()).hexdigest() for i in range(32)
    )  # barely compressible
    return text[:1990] + f'{k:010d}'


def _cdr(text: str) -> bytes:
    raw = text.encode() + b'\0'
    return b'\x00\x01\x00\x00' + len(raw).to_bytes(4, 'little') + raw


def _bag(path, compression='zstd', n=N):
    w = BagWriter(path, chunk_size=100_000, compression=compression)
    w.add_topic('/chatter', 'std_msgs/msg/String', [profile_dict(depth=10)])
    for k in range(n):
        w.write('/chatter', _cdr(_text(k)), 1_000_000_000 + k * 1_000_000)
    w.close()
    return path, path / f'{path.name}_0.mcap'


def _chunk_indexes(mcap):
    with open(mcap, 'rb') as f:
        return sorted(
            make_reader(f).get_summary().chunk_indexes, key=lambda c: c.chunk_start_offset
        )


def _chunk_messages(mcap, index) -> list[int]:
    """Message numbers (k) stored in the chunk ``index`` points at (read with the mcap library)."""
    with open(mcap, 'rb') as f:
        f.seek(index.chunk_start_offset + 9)
        from mcap.data_stream import ReadDataStream
        from mcap.records import Message
        from mcap.stream_reader import breakup_chunk

        chunk = Chunk.read(ReadDataStream(f))
    return [int(r.data[-11:-1]) for r in breakup_chunk(chunk) if isinstance(r, Message)]


def _replace_chunk(mcap, index, chunk: Chunk) -> None:
    """
    Overwrite the chunk record at ``index`` with ``chunk``, padded to the same record length.

    MCAP allows bytes after a record's fields, so every offset in the file stays valid.
    """
    rb = RecordBuilder()
    chunk.write(rb)
    body = rb.end()[9:]
    assert len(body) <= index.chunk_length - 9, 'the replacement must fit in the original record'
    data = bytearray(mcap.read_bytes())
    start = index.chunk_start_offset + 9
    data[start:start + index.chunk_length - 9] = body.ljust(index.chunk_length - 9, b'\0')
    mcap.write_bytes(bytes(data))


def _original(mcap, index) -> Chunk:
    from mcap.data_stream import ReadDataStream

    with open(mcap, 'rb') as f:
        f.seek(index.chunk_start_offset + 9)
        return Chunk.read(ReadDataStream(f))


@pytest.fixture(scope='module')
def zstd_bomb() -> bytes:
    """Return a 33 KB zstd frame declaring and holding 1 GB of zeros."""
    buf = io.BytesIO()
    with zstandard.ZstdCompressor(level=1).stream_writer(buf, size=1 << 30, closefd=False) as w:
        zeros = bytes(1 << 20)
        for _ in range(1024):
            w.write(zeros)
    return buf.getvalue()


@pytest.fixture
def bomb_bag(tmp_path, zstd_bomb):
    """
    Return a closed bag whose chunk 2 holds the 1 GB bomb.

    The chunk still declares its original small size.
    """
    bag, mcap = _bag(tmp_path / 'bomb')
    index = _chunk_indexes(mcap)[1]
    lost = _chunk_messages(mcap, index)
    old = _original(mcap, index)
    _replace_chunk(
        mcap,
        index,
        Chunk(
            compression='zstd',
            data=zstd_bomb,
            message_start_time=old.message_start_time,
            message_end_time=old.message_end_time,
            uncompressed_crc=old.uncompressed_crc,
            uncompressed_size=old.uncompressed_size,
        ),
    )
    return bag, lost


@pytest.fixture(params=['zstd', 'none'])
def flipped_bag(tmp_path, request):
    """Return a closed bag with one byte flipped in the middle of chunk 3's data."""
    bag, mcap = _bag(tmp_path / f'flip_{request.param}', compression=request.param)
    index = _chunk_indexes(mcap)[2]
    lost = _chunk_messages(mcap, index)
    data = bytearray(mcap.read_bytes())
    data[index.chunk_start_offset + index.chunk_length // 2] ^= 0x5A
    mcap.write_bytes(bytes(data))
    return bag, lost


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (AS_LIMIT, AS_LIMIT))


def _cli(*argv, env=None, timeout=90, limit=False, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, '-m', 'wing_model.cli.main', *map(str, argv)],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
        preexec_fn=_limit_memory if limit else None,
        **kw,
    )


def _warnings(text: str) -> list[str]:
    return [line for line in text.splitlines() if 'warning:' in line]


def _no_traceback(proc) -> None:
    assert 'Traceback' not in proc.stdout + proc.stderr, proc.stdout + proc.stderr


def _one_line_exit_2(proc, *words) -> None:
    _no_traceback(proc)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert proc.stderr.count('\n') == 1, proc.stderr
    for word in words:
        assert word in proc.stderr, (word, proc.stderr)


def _recovered_texts(bag) -> list[int]:
    with AnyReader([bag]) as reader:
        return [
            int(reader.deserialize(raw, c.msgtype).data[-10:]) for c, _t, raw in reader.messages()
        ]


# ---- zstd bomb ----------------------------------------------------------------------------------


def test_zstd_bomb_bag_info_and_recover_refuse_the_chunk_within_bounded_memory(bomb_bag, tmp_path):
    bag, lost = bomb_bag
    info = _cli('bag', 'info', bag, limit=True)
    _no_traceback(info)
    assert info.returncode == 1, info.stdout + info.stderr
    (line, total) = _warnings(info.stdout)
    assert re.search(
        r'chunk 2 of 5 at byte \d+ .*is corrupt \(decompression bomb: '
        r'its zstd frame declares 1073741824 bytes',
        line,
    ), line
    assert f'its {len(lost)} messages are skipped' in line
    assert f'Messages:          {N - len(lost)}' in info.stdout and '1 corrupt chunk(s)' in total
    rec = _cli('bag', 'info', bag, '--recover', tmp_path / 'rec', limit=True)
    _no_traceback(rec)
    assert rec.returncode == 1, rec.stdout + rec.stderr
    dropped = [line for line in rec.stdout.splitlines() if line.startswith('recover: dropped')]
    assert (
        len(dropped) == 1
        and f'{len(lost)} messages (decompression bomb: its zstd frame declares' in dropped[0]
    )
    assert f'recovered {N - len(lost)} messages into' in rec.stdout
    assert _recovered_texts(tmp_path / 'rec') == [k for k in range(N) if k not in lost]


def test_zstd_bomb_play_and_view_skip_the_chunk_with_one_line(bomb_bag, tmp_path, ros_env):
    bag, lost = bomb_bag
    play = _cli('bag', 'play', bag, '--rate', '100', env=ros_env)
    _no_traceback(play)
    assert play.returncode == 1, play.stdout + play.stderr
    assert len(_warnings(play.stderr)) == 1 and 'chunk 2 of 5' in play.stderr
    assert f'/chatter: {N - len(lost)} messages published' in play.stdout
    out = tmp_path / 'v' / 'bomb.rrd'
    out.parent.mkdir()
    view = _cli('view', bag, '--out', out, env=ros_env)
    _no_traceback(view)
    assert view.returncode == 1, view.stdout + view.stderr
    assert len(_warnings(view.stderr)) == 1 and 'chunk 2 of 5' in view.stderr
    # the recording and its browser file, no partial file left
    assert sorted(p.name for p in out.parent.iterdir()) == ['bomb.overview.rrd', 'bomb.rrd']


def test_chunk_declaring_more_than_the_ceiling_is_refused_unread(tmp_path):
    bag, mcap = _bag(tmp_path / 'huge')
    index = _chunk_indexes(mcap)[0]
    old = _original(mcap, index)
    _replace_chunk(
        mcap,
        index,
        Chunk(
            compression=old.compression,
            data=old.data,
            message_start_time=0,
            message_end_time=0,
            uncompressed_crc=0,
            uncompressed_size=1 << 30,
        ),
    )
    info = bag_info(bag)
    assert info.damaged_chunks == 1
    assert (
        f'declares 1073741824 bytes uncompressed, over the {MAX_CHUNK_BYTES >> 20} MiB limit'
        in info.problems[0]
    )
    assert len(list(iter_messages(bag))) == info.message_count < N


# ---- one corrupt chunk in a cleanly closed bag --------------------------------------------------


def test_corrupt_chunk_is_named_by_info_and_skipped_by_recover(flipped_bag, tmp_path):
    bag, lost = flipped_bag
    info = _cli('bag', 'info', bag)
    _no_traceback(info)
    assert info.returncode == 1, info.stdout + info.stderr
    warnings = _warnings(info.stdout)
    assert len(warnings) == 2 and re.search(
        r'chunk 3 of 5 at byte \d+ \(log time [\d.]+-[\d.]+ s\) is corrupt', warnings[0]
    )
    assert ('CRC mismatch' in warnings[0]) or ('zstd data corrupt' in warnings[0])
    assert f'Messages:          {N - len(lost)}' in info.stdout
    quick = _cli('bag', 'info', bag, '--quick')  # trusts the summary: no chunk read
    assert (
        quick.returncode == 0
        and f'Messages:          {N}' in quick.stdout
        and not _warnings(quick.stdout)
    )
    rec = _cli('bag', 'info', bag, '--recover', tmp_path / 'rec')
    _no_traceback(rec)
    assert rec.returncode == 1
    dropped = [line for line in rec.stdout.splitlines() if line.startswith('recover: dropped')]
    assert len(dropped) == 1 and re.search(
        rf'chunk 3 of 5 at byte \d+ .*: {len(lost)} messages \(', dropped[0]
    )
    assert f'recovered {N - len(lost)} messages into' in rec.stdout
    assert _recovered_texts(tmp_path / 'rec') == [k for k in range(N) if k not in lost]


def test_corrupt_chunk_play_and_view_skip_it_with_one_line(flipped_bag, tmp_path, ros_env):
    bag, lost = flipped_bag
    play = _cli('bag', 'play', bag, '--rate', '100', env=ros_env)
    _no_traceback(play)
    assert play.returncode == 1
    assert len(_warnings(play.stderr)) == 1 and 'chunk 3 of 5' in play.stderr, play.stderr
    assert f'/chatter: {N - len(lost)} messages published' in play.stdout
    out = tmp_path / 'flip.rrd'
    view = _cli('view', bag, '--out', out, env=ros_env)
    _no_traceback(view)
    assert view.returncode == 1 and out.is_file()
    assert len(_warnings(view.stderr)) == 1 and 'chunk 3 of 5' in view.stderr


def test_readers_skip_the_corrupt_chunk_in_process(flipped_bag):
    bag, lost = flipped_bag
    problems = []
    got = [int(m[4][-11:-1]) for m in iter_messages(bag, on_problem=problems.append)]
    assert got == [k for k in range(N) if k not in lost]
    assert len(problems) == 1 and 'chunk 3 of 5' in problems[0]
    assert [int(m[4][-11:-1]) for m in iter_messages(bag, log_time_order=False)] == got


# ---- invalid input: one line, exit 2, nothing written -------------------------------------------


def _random_metadata(tmp_path):
    bag, _ = _bag(tmp_path / 'randmeta', n=20)
    (bag / 'metadata.yaml').write_bytes(random.Random(18).randbytes(4096))
    return bag


def _fifo(tmp_path):
    os.mkfifo(tmp_path / 'pipe.mcap')
    return tmp_path / 'pipe.mcap'


def _fifo_in_dir(tmp_path):
    (tmp_path / 'd').mkdir()
    os.mkfifo(tmp_path / 'd' / 'd_0.mcap')
    return tmp_path / 'd'


def _fifo_metadata(tmp_path):
    bag, _ = _bag(tmp_path / 'fm', n=5)
    (bag / 'metadata.yaml').unlink()
    os.mkfifo(bag / 'metadata.yaml')
    return bag


INVALID = {
    'random metadata.yaml': (_random_metadata, ['metadata.yaml', 'not UTF-8']),
    'FIFO': (_fifo, ['pipe.mcap', 'is a FIFO']),
    'FIFO in a bag directory': (_fifo_in_dir, ['d_0.mcap', 'is a FIFO']),
    'FIFO metadata.yaml': (_fifo_metadata, ['metadata.yaml', 'is a FIFO']),
    'not MCAP': (
        lambda p: (p / 'g.mcap').write_bytes(b'garbage' * 100) and p / 'g.mcap',
        ['g.mcap', 'not an MCAP'],
    ),
}


@pytest.mark.parametrize('case', INVALID)
def test_invalid_input_is_one_line_exit_2_and_nothing_is_written(tmp_path, case):
    make, words = INVALID[case]
    bag = make(tmp_path)
    out = tmp_path / 'out'
    out.mkdir()
    for argv in (
        ['bag', 'info', bag],
        ['bag', 'info', bag, '--recover', out / 'rec'],
        ['view', bag, '--out', out / 'v.rrd'],
        ['bag', 'play', bag],
    ):
        proc = _cli(*argv, timeout=60)
        _one_line_exit_2(proc, *words)
        assert list(out.iterdir()) == [], (argv, list(out.iterdir()))


def test_view_removes_its_partial_rrd_when_the_conversion_fails(tmp_path, monkeypatch):
    """
    A failure inside the conversion leaves neither the .rrd nor its temporary file.

    The failure here is an interruption.
    """
    from wing_model.cli.main import main
    from wing_model.viz import convert

    bag, _ = _bag(tmp_path / 'ok', n=5)
    out = tmp_path / 'out'
    out.mkdir()

    def interrupted(*_a, **_k):
        raise KeyboardInterrupt

    monkeypatch.setattr(convert, 'convert_bag', interrupted)
    assert main(['view', str(bag), '--out', str(out / 'v.rrd')]) == 130
    assert list(out.iterdir()) == []


# ---- the SIGKILLed recorder ---------------------------------------------------------------------


def test_sigkilled_recorder_bag_is_recovered_for_rosbags_with_everything_flushed(
    tmp_path, ros_env
):
    """
    Test that ``--recover`` makes the killed recorder's bag readable for rosbags.

    rosbags cannot read the killed recorder's bag (no metadata.yaml, no footer); ``bag info`` says
    so in its one warning line and ``--recover`` writes a bag rosbags reads, holding every message
    that was on disk before the kill (what a SIGKILL may lose is only what came after the last
    flush).
    """
    out = tmp_path / 'killed'
    rec = start_recorder(out, ros_env)
    pub = subprocess.Popen(
        [sys.executable, str(REPO / 'test' / 'support' / 'bags.py'), 'publish', '3000', '100'],
        env=ros_env,
        cwd=REPO,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    mcap = out / 'killed_0.mcap'
    try:
        deadline = time.monotonic() + 60
        flushed = 0
        while time.monotonic() < deadline and flushed < 200:  # poll until 200 messages are on disk
            if mcap.exists() and mcap.stat().st_size > 8:
                flushed = bag_info(mcap).message_count
            time.sleep(0.05)
        assert flushed >= 200, 'the recorder never flushed 200 messages'
        rec.send_signal(signal.SIGKILL)
        rec.wait(timeout=10)
    finally:
        pub.kill()
        pub.wait(timeout=10)
        if rec.poll() is None:
            rec.kill()
            rec.wait(timeout=10)
    for path in (out, mcap):
        # rosbags' own errors (no metadata / bad end magic)
        with pytest.raises(Exception):  # noqa: B017
            with AnyReader([path]) as reader:
                list(reader.messages())
    info = _cli('bag', 'info', out)
    _no_traceback(info)
    assert info.returncode == 0
    (warning,) = _warnings(info.stdout)
    assert (
        'killed_0.mcap is truncated' in warning
        and '--recover OUT' in warning
        and 'rosbags' in warning
    )
    on_disk = int(re.search(r'Messages:\s+(\d+)', info.stdout).group(1))
    assert on_disk >= flushed
    cli = _cli('bag', 'info', out, '--recover', tmp_path / 'rec')
    assert (
        cli.returncode == 0
        and 'recover: dropped killed_0.mcap: everything after byte' in cli.stdout
    )
    stamps: dict[str, list[int]] = {t: [] for t in TYPES}
    with AnyReader([tmp_path / 'rec']) as reader:
        for conn, _t, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            stamps[conn.topic].append(
                (msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec) // 10_000_000
            )
    assert sum(map(len, stamps.values())) == on_disk
    assert all(ks == list(range(len(ks))) for ks in stamps.values())  # in order, no holes


# ---- minor: closed pipe, bounded CLI values -----------------------------------------------------


def test_closed_stdout_pipe_is_quiet(tmp_path):
    bag, _ = _bag(tmp_path / 'p', n=5)
    read_end, write_end = os.pipe()
    os.close(read_end)  # `bag info ... | head` after head has gone: every write fails with EPIPE
    try:
        proc = subprocess.run(
            [sys.executable, '-m', 'wing_model.cli.main', 'bag', 'info', str(bag)],
            cwd=REPO,
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
            timeout=60,
            check=False,
        )
    finally:
        os.close(write_end)
    assert proc.returncode == 141 and proc.stderr == '', proc.stderr


BAD_VALUES = [
    (
        ['bag', 'play', '{bag}', '--clock', '1e9'],
        '--clock',
        '0 (off) or a number from 0.1 to 1000 Hz',
    ),
    (['bag', 'play', '{bag}', '--clock', 'nan'], '--clock', '1000 Hz'),
    (['bag', 'play', '{bag}', '--clock', '-1'], '--clock', '1000 Hz'),
    (['bag', 'play', '{bag}', '--rate', '0'], '--rate', 'from 0.01 to 1000'),
    (['bag', 'play', '{bag}', '--rate', 'inf'], '--rate', 'from 0.01 to 1000'),
    (['bag', 'play', '{bag}', '--rate', 'fast'], '--rate', 'not a number'),
    (
        ['bag', 'play', '{bag}', '--wait-for-subscribers', 'nan'],
        '--wait-for-subscribers',
        'from 0 to 3600 s',
    ),
    (
        ['bag', 'play', '{bag}', '--wait-for-subscribers', 'inf'],
        '--wait-for-subscribers',
        'from 0 to 3600 s',
    ),
    (
        ['bag', 'play', '{bag}', '--wait-for-subscribers', '-1'],
        '--wait-for-subscribers',
        'from 0 to 3600 s',
    ),
    (['bag', 'play', '{bag}', '--start-offset', 'inf'], '--start-offset', 'from 0'),
    (['bag', 'play', '{bag}', '--start-offset', '-2'], '--start-offset', 'from 0'),
    (
        ['bag', 'play', '{bag}', '--start-offset', '100'],
        '--start-offset',
        'the bag is only 0.004 s long',
    ),
    (['bag', 'record', '{tmp}/r', '--duration', 'nan'], '--duration', 'from 0.001 to 604800 s'),
    (['bag', 'record', '{tmp}/r', '--duration', '0'], '--duration', 'from 0.001 to 604800 s'),
    (
        ['bag', 'record', '{tmp}/r', '--flush-interval', '1e6'],
        '--flush-interval',
        'from 0.01 to 60 s',
    ),
    (['view', '{bag}', '--mesh-rate', 'inf'], '--mesh-rate', 'from 0.1 to 1000 Hz'),
    (['view', '{bag}', '--force-scale', '0'], '--force-scale', 'from 0.0001 to 10 m/N'),
    (['view', '{bag}', '--web-port', '70000'], '--web-port', 'a port number from 1 to 65535'),
]


@pytest.mark.parametrize(
    ('argv', 'flag', 'allowed'),
    BAD_VALUES,
    ids=[' '.join(a[3:] if a[0] == 'bag' else a[2:]) for a, _f, _r in BAD_VALUES],
)
def test_out_of_range_values_are_one_line_exit_2(tmp_path, capsys, argv, flag, allowed):
    from wing_model.cli.main import main

    bag, _ = _bag(tmp_path / 'b', n=5)
    assert main([a.format(bag=bag, tmp=tmp_path) for a in argv]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and flag in err and allowed in err, err
    assert not (tmp_path / 'r').exists() and not list(tmp_path.glob('*.rrd'))


def test_extreme_accepted_play_values_finish(tmp_path, ros_env):
    """
    The largest clock rate and speed finish; so does --loop over a bag of corrupt chunks.

    Every chunk of the bag played with --loop is corrupt.
    """
    bag, mcap = _bag(tmp_path / 'fast', n=60)
    play = _cli(
        'bag',
        'play',
        bag,
        '--clock',
        '1000',
        '--rate',
        '1000',
        '--wait-for-subscribers',
        '0.1',
        env=ros_env,
        timeout=60,
    )
    assert play.returncode == 0, play.stderr
    assert '/chatter: 60 messages published' in play.stdout
    data = bytearray(mcap.read_bytes())
    for index in _chunk_indexes(mcap):
        data[index.chunk_start_offset + index.chunk_length // 2] ^= 0xFF
    mcap.write_bytes(bytes(data))
    loop = _cli('bag', 'play', bag, '--loop', env=ros_env, timeout=60)
    _no_traceback(loop)
    assert loop.returncode == 1 and len(_warnings(loop.stderr)) == 2  # 2 chunks of 60 messages
