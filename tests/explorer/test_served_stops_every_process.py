"""``explorer.serving.served`` stops every server process it started, forked ones included."""

from __future__ import annotations

import os
import sys
import time

from explorer.serving import served


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def test_num_procs_two_leaves_no_server_behind():
    # `--num-procs 2` forks two servers under the started process; all share its process group
    def command(port):
        return [sys.executable, "-m", "explorer.cli", "serve", "--port", str(port), "--num-procs", "2"]

    with served(command=command, with_process=True) as (url, proc):
        pgid = os.getpgid(proc.pid)
        assert pgid == proc.pid  # a group of its own: the test's own processes are not in it
        children = [p for p in os.listdir("/proc") if p.isdigit() and _pgid(int(p)) == pgid and int(p) != proc.pid]
        assert len(children) >= 2, children  # the forked servers
    t0 = time.monotonic()
    while _group_alive(pgid) and time.monotonic() - t0 < 15:
        time.sleep(0.1)
    assert not _group_alive(pgid), [p for p in os.listdir("/proc") if p.isdigit() and _pgid(int(p)) == pgid]


def _pgid(pid: int) -> int:
    try:
        return os.getpgid(pid)
    except ProcessLookupError:
        return -1
