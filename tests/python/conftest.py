# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""pytest set-up of the Python API tests (label `python`): ctest runs them with Debian's
/usr/bin/python3, PYTHONPATH=<build>/python and VPFSIM=<the vpfsim binary>."""

import os
import pathlib
import shutil

import pytest


@pytest.fixture(scope="session")
def vpfsim() -> str:
    exe = os.environ.get("VPFSIM") or shutil.which("vpfsim")
    if not exe or not pathlib.Path(exe).is_file():
        pytest.fail("set VPFSIM to the vpfsim binary (ctest does)")
    return exe
