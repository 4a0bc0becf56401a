"""``facs-engine view --listen``: the window follows datagrams (Xvfb + llvmpipe)."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import sys
import time

import pytest


def free_port() -> int:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


@pytest.mark.gl
@pytest.mark.slow
def test_view_follows_live_datagrams(tmp_path):
    if shutil.which("xvfb-run") is None:
        pytest.fail("xvfb-run is not installed (scripts/bootstrap.sh installs xvfb)")
    pytest.importorskip("glfw")
    shots = {}
    for name, send in (("neutral", False), ("live", True)):
        port = free_port()
        png = tmp_path / f"{name}.png"
        cmd = ["xvfb-run", "-a", sys.executable, "-m", "facs_engine", "view", "--listen", f"udp://127.0.0.1:{port}",
               "--frames", "120", "--no-panel", "--screenshot", str(png)]  # fmt: skip
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        if send:
            out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            end = time.monotonic() + 60
            while proc.poll() is None and time.monotonic() < end:
                out.sendto(json.dumps({"AU12": 5, "AU26": 4, "Speed": 20}).encode(), ("127.0.0.1", port))
                time.sleep(1 / 30)
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err.decode()
        shots[name] = png.read_bytes()
    # Rendering is deterministic: the same pose writes the same PNG, so a difference is the live pose.
    assert shots["neutral"] != shots["live"]
