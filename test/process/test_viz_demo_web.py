"""A whole demo mission's recording opens in the browser (issue 15): ~15 M full-rate rows, plots drawn.

Writes a recording of the guillemot demo's size and shape (3732 s of simulated time, 360 Hz samples)
through RunLogger (benchmarks/bench_demo_view.py, :func:`wing_model.viz.synthetic.log_mission_shaped`),
serves it with ``rerun --serve-web`` on 127.0.0.1 and screenshots it in headless Chromium until the
joint-angle plots (starboard green and port red lines) are drawn. The time to the first drawn plot is a
benchmark figure (docs/visualisation.md), not asserted here; the wait is generous.

Needs Debian's chromium (/usr/bin/chromium) and `npm ci` in test/web (playwright-core, which never
downloads a browser); skips with the reason when either is missing.
"""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
WEB_DIR = ROOT / "test" / "web"
ARTIFACTS = ROOT / "test-artifacts"
CHROMIUM = Path("/usr/bin/chromium")
MISSION_S = 3732.0  # the guillemot demo mission's simulated length


def _bench():
    spec = importlib.util.spec_from_file_location("bench_demo_view", ROOT / "benchmarks" / "bench_demo_view.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.skipif(not CHROMIUM.is_file(), reason="Debian chromium not installed (apt-get install chromium)")
@pytest.mark.skipif(not (WEB_DIR / "node_modules" / "playwright-core").is_dir() or shutil.which("node") is None,
                    reason="playwright-core not installed: run `npm ci` in test/web (needs node)")
@pytest.mark.xfail(reason="issue 15 open: the web viewer did not draw a 401 MB demo-shaped recording in 540 s "
                   "(docs/visualisation.md)", strict=False)
def test_whole_mission_recording_is_drawn_in_the_browser(tmp_path):
    bench = _bench()
    rrd = tmp_path / "demo.rrd"
    written = bench.write_recording(rrd, MISSION_S)
    assert written["full_rate_rows"] > 14_000_000  # the demo's shape: one row per 360 Hz sample and series
    assert written["rrd_mb"] > 200
    ARTIFACTS.mkdir(exist_ok=True)
    shot = ARTIFACTS / "demo_web_view.png"
    result = bench.time_to_plot(rrd, shot, timeout=600.0)
    assert result["first_plot_s"] is not None, f"plots not drawn (see {shot}): {result['pixels']} " \
        f"{result['browser_stderr']}"
    assert min(result["pixels"].values()) > bench.MIN_PIXELS
    print(f"first drawn plot after {result['first_plot_s']:.1f} s, {written['rrd_mb']:.0f} MB")
