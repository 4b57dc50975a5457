# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""docs/python_example.py runs as documented (two seeds) and writes its plot."""

import os
import pathlib
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "docs" / "python_example.py"


def test_example_runs_and_plots(tmp_path):
    out = subprocess.run([sys.executable, str(EXAMPLE), "--seeds", "2", "--out", str(tmp_path)],
                         check=True, capture_output=True, text=True, env=dict(os.environ))
    assert "== race on clutter" in out.stdout
    png = tmp_path / "sweep_noise.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
