"""Load check: N concurrent sessions move sliders for a minute against one dashboard server.

``python3 tests/benchmarks/bench_load.py [--clients bokeh|browser] [--sessions 20] [--seconds 60]``
writes ``tests/benchmarks/results/load.md`` (Bokeh client sessions, the default) or
``load-browsers.md`` (headless Chromium pages): the latency of each server recompute (slider release
-> exact curves back in that session) under load, the time each session took to open, and the
server's resident memory sampled every second (bounded under load; after every session has closed,
back near its idle value).

``--tree DIR`` serves another checkout's explorer instead (e.g. ``git archive 5757e5b | tar -x -C
DIR``: before the trace became a table lookup), ``--out`` names the results file.

*Bokeh clients* (``bokeh.client.pull_session``, one thread each) speak the browser's protocol
without rendering: they measure the server. *Browsers* measure the whole path, but 20 Chromium
renderers on this machine's 2 cores mostly measure the renderers. Every request goes to localhost
only; the loops are bounded in count and time and stop by themselves.
"""

from __future__ import annotations

import argparse
import asyncio
import datetime
import math
import os
import platform
import random
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from bench_latency import FIND, pct  # noqa: E402 - the sibling benchmark's slider lookup and percentile
from explorer.memory import RELEASE_AGAIN_S, RELEASE_DELAY_S  # noqa: E402
from explorer.serving import (CHROMIUM, CHROMIUM_ARGS, OPEN_TIMEOUT_S, BokehClient, free_port, served,  # noqa: E402
                              wait_to_open_as_a_browser)

MOVE = """async ([id, x, E]) => { const doc = Bokeh.documents[0]; const m = doc.get_model_by_id(id);
  const base = doc.get_model_by_name('curve_base');
  const t0 = performance.now(); m.setv({value: x, value_throttled: x});
  while (!(Math.abs(base.data.E[0] / E - 1) < 1e-12)) {
    await new Promise(r => setTimeout(r, 2));
    if (performance.now() - t0 > 30000) return -1; }
  return performance.now() - t0; }"""

READY = """() => { const d = window.Bokeh && Bokeh.documents[0]; if (!d) return false;
  const r = d.get_model_by_name('eps_curve'); return !!(r && r.data_source.data.v.length); }"""


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


async def session(browser, url, seconds, seed, out, failures):
    rnd = random.Random(seed)
    await asyncio.sleep(2.0 * seed)  # people arrive one after another; 20 page loads at once swamp 2 cores
    page = await browser.new_page(viewport={"width": 1400, "height": 1000})
    await page.route("**/*", lambda r: r.continue_() if r.request.url.startswith(url[:-1]) else r.abort())
    await page.goto(url, timeout=300_000)
    await page.wait_for_function(READY, timeout=300_000)
    sid = await page.evaluate(FIND)
    x0 = await page.evaluate("(id) => Bokeh.documents[0].get_model_by_id(id).value", sid)
    t_end = time.monotonic() + seconds
    n = 0
    while time.monotonic() < t_end and n < 1000:
        E = last = await page.evaluate("() => Bokeh.documents[0].get_model_by_name('curve_base').data.E[0]")
        while E == last:  # the same value twice would not change the state
            E = float(f"{10 ** (x0 + rnd.uniform(-1.0, 1.0)):.3g}")
        x = math.log10(E)
        ms = await page.evaluate(MOVE, [sid, x, E])
        (out if ms >= 0 else failures).append(ms)
        n += 1
        await asyncio.sleep(rnd.uniform(0.3, 1.0))  # a person moves a slider, looks, moves again
    await page.close()


def bokeh_session(url, seconds, seed, out, failures, opened=None, errors=None):
    """One Bokeh client session: what a browser sends, without rendering (runs in its own thread)."""
    try:
        _bokeh_session(url, seconds, seed, out, failures, opened if opened is not None else [])
    except Exception as exc:  # noqa: BLE001 - counted and reported: one failed session must not hide the rest
        if errors is None:
            raise
        errors.append(f"{type(exc).__name__}: {exc}")


def _bokeh_session(url, seconds, seed, out, failures, opened):
    import panel  # noqa: F401 - registers Panel's Bokeh models, which the pulled document holds
    from bokeh.client import pull_session
    from bokeh.document.events import MessageSentEvent
    from bokeh.events import DocumentReady
    wait_to_open_as_a_browser()  # not Tornado's 20 s (explorer.serving.OPEN_TIMEOUT_S); the time to open is reported
    rnd = random.Random(seed)
    time.sleep(0.5 * seed)  # people arrive one after another
    t_open = time.perf_counter()
    session = pull_session(url=url)
    opened.append(time.perf_counter() - t_open)
    doc = session.document
    # A browser sends DocumentReady once it has rendered; Panel holds back model updates until then.
    doc.callbacks.trigger_on_change(MessageSentEvent(doc, "bokeh_event", DocumentReady()))
    conn = session._connection  # its loop processes the server's messages (public API: only "until closed")
    slider = next(m for m in doc.models if type(m).__name__ == "Slider" and str(m.title).startswith("E ["))
    base = doc.get_model_by_name("curve_base")

    chain = {"waiting": False}  # a message-reading coroutine left waiting by a timeout stop

    def run_until(pred, timeout):
        """Process the server's messages until ``pred()`` or ``timeout`` seconds (ClientConnection's
        own loop; its ``_loop_until`` has no timeout, and a second reader must not be started)."""
        fired = []

        def on_timeout():
            fired.append(1)
            conn._loop.stop()

        conn._until_predicate = pred
        stop = conn._loop.call_later(timeout, on_timeout)
        if not chain["waiting"]:
            conn._loop.add_callback(conn._next)
        conn._loop.start()
        conn._loop.remove_timeout(stop)
        chain["waiting"] = bool(fired)
        return pred()

    run_until(lambda: False, 1.0)  # let the server take DocumentReady in (a browser renders meanwhile)
    arrived = []  # when the server's curves were applied here (the loop may notice later)
    base.on_change("data", lambda _a, _o, new: arrived.append((time.perf_counter(), new["E"][0])))

    t_end = time.monotonic() + seconds
    n = 0
    while time.monotonic() < t_end and n < 1000:
        E = base.data["E"][0]
        while E == base.data["E"][0]:  # the same value twice would not change the state
            E = float(f"{10 ** (math.log10(6e9) + rnd.uniform(-1.0, 1.0)):.3g}")
        t0 = time.perf_counter()
        # what Bokeh's slider sends on release (value_throttled is read-only for Python code)
        slider.set_from_json("value_throttled", math.log10(E))
        ok = run_until(lambda: abs(base.data["E"][0] / E - 1) < 1e-12, 30.0)
        t1 = next((t for t, e in arrived if abs(e / E - 1) < 1e-12), time.perf_counter())
        arrived.clear()
        (out if ok else failures).append((t1 - t0) * 1e3)
        n += 1
        run_until(lambda: False, rnd.uniform(0.3, 1.0))  # looks at the plot, keeps receiving
    session.close()


def run_bokeh(url, proc, sessions, seconds, after_s=0.0):
    """The load; the server's RSS is sampled every second from the first session until ``after_s``
    seconds after the last has closed."""
    import threading

    lat, failures, mem, opened, errors = [], [], [], [], []
    done = threading.Event()

    def sample():
        while not done.is_set():
            mem.append((time.monotonic(), server_rss(proc)[0]))
            done.wait(1.0)

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    t0 = time.monotonic()
    threads = [threading.Thread(target=bokeh_session, args=(url, seconds, i, lat, failures, opened, errors),
                                daemon=True) for i in range(sessions)]
    for t in threads:
        t.start()
    t_end = time.monotonic() + 0.5 * sessions + OPEN_TIMEOUT_S + seconds + 120
    for t in threads:
        t.join(max(0.0, t_end - time.monotonic()))
    wall = time.monotonic() - t0
    closed = time.monotonic()
    time.sleep(after_s)
    done.set()
    sampler.join()
    return lat, failures, mem, wall, opened, errors, closed


async def run(url, proc, sessions, seconds):
    from playwright.async_api import async_playwright

    lat, failures, mem = [], [], []
    async with async_playwright() as p:
        browser = await p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)

        async def sample():
            while True:
                mem.append((time.monotonic(), rss_mb(proc.pid)))
                await asyncio.sleep(1.0)

        sampler = asyncio.create_task(sample())
        t0 = time.monotonic()
        await asyncio.gather(*(session(browser, url, seconds, i, lat, failures) for i in range(sessions)))
        wall = time.monotonic() - t0
        sampler.cancel()
        await browser.close()
    return lat, failures, mem, wall


def server_cpu(proc) -> float:
    """CPU time [s] the server processes of ``explorer serve`` have used (user + system; not the pool
    workers): what the load costs the server, whatever the clients on the same cores manage to send."""
    tick = os.sysconf("SC_CLK_TCK")
    total = 0.0
    for pid in _tree(proc.pid):
        try:
            if b"multiprocessing" in Path(f"/proc/{pid}/cmdline").read_bytes():
                continue
            fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        except (FileNotFoundError, ProcessLookupError):
            continue
        total += (int(fields[11]) + int(fields[12])) / tick  # utime, stime
    return total


def _tree(pid: int) -> list[int]:
    """``pid`` and its descendants."""
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        try:
            for t in Path(f"/proc/{p}/task").iterdir():
                todo += [int(c) for c in (t / "children").read_text().split()]
        except (FileNotFoundError, ProcessLookupError):
            continue
    return out


def server_rss(proc) -> tuple[float, float]:
    """(server processes, pool workers) resident memory [MB]: the process tree of ``explorer serve``;
    the forkserver and the workers it forks are told apart by their command line."""
    server = workers = 0.0
    for pid in _tree(proc.pid):
        try:
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes()
            mb = rss_mb(pid)
        except (FileNotFoundError, ProcessLookupError):
            continue
        if b"multiprocessing" in cmd:
            workers += mb
        else:
            server += mb
    return server, workers


#: Bokeh destroys a session whose page has gone 15 s after it went, checking every 17 s; the server's
#: release of the freed memory follows the last destroyed session (explorer.memory: one release
#: RELEASE_DELAY_S later, a second RELEASE_AGAIN_S after it): wait for all of it, with a margin.
SESSION_CLEANUP_S = 15.0 + 17.0 + RELEASE_DELAY_S + RELEASE_AGAIN_S + 10.0


#: Serves the ``explorer`` of the checkout given as the first argument (this one or another).
SERVE_TREE = "import sys; sys.path.insert(0, sys.argv.pop(1)); from explorer.cli import main; sys.exit(main())"


def run_procs(procs: int, sessions: int, seconds: float, tree: Path = ROOT) -> dict:
    """One server with ``--num-procs procs``: warm-up, idle memory, the load, memory after all close."""
    port = free_port()
    argv = [sys.executable, "-c", SERVE_TREE, str(tree), "serve", "--port", str(port)]
    if procs != 1:  # older checkouts have no --num-procs (one process)
        argv += ["--num-procs", str(procs)]
    with served(port, timeout=300, with_process=True, command=lambda _p: argv) as (url, proc):
        for _ in range(2 * procs):  # warm-up: every server process builds a page once (imports, caches)
            BokehClient(url).close()
        time.sleep(SESSION_CLEANUP_S)
        idle = server_rss(proc)
        cpu0 = server_cpu(proc)
        lat, failures, mem, wall, opened, errors, closed = run_bokeh(url, proc, sessions, seconds,
                                                                      after_s=SESSION_CLEANUP_S)
        cpu = server_cpu(proc) - cpu0
        after = server_rss(proc)
    return dict(procs=procs, tree=tree, lat=lat, failures=failures, mem=mem, wall=wall, idle=idle, after=after,
                opened=opened, errors=errors, closed=closed, cpu=cpu)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sessions", type=int, default=40)
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--clients", choices=("bokeh", "browser"), default="bokeh")
    ap.add_argument("--num-procs", default="1,2", help="server processes to compare, e.g. 1,2 (Bokeh clients)")
    ap.add_argument("--tree", action="append", type=Path, default=[],
                    help="serve this checkout's explorer (repeatable: one column each; default this one)")
    ap.add_argument("--out", default="load.md", help="results file in tests/benchmarks/results (Bokeh clients)")
    a = ap.parse_args()
    if a.clients == "bokeh":
        return main_bokeh(a)
    with served(with_process=True) as (url, proc):
        idle = rss_mb(proc.pid)
        lat, failures, mem, wall = asyncio.run(run(url, proc, a.sessions, a.seconds))
    who = "headless Chromium pages"
    where = "The browsers run on the same 2 cores as the server."
    rss = [m for _, m in mem]
    half = rss[len(rss) // 2:]
    lines = [
        "# Dashboard under load",
        "",
        f"Measured {datetime.datetime.now().isoformat(timespec='minutes')} on {platform.machine()}, "
        f"{os.cpu_count()} cores (load average {os.getloadavg()[0]:.2f} at the end), by "
        f"`python3 tests/benchmarks/bench_load.py --clients {a.clients} --sessions {a.sessions} "
        f"--seconds {a.seconds:g}`: {a.sessions} {who} on one server, each releasing the E slider at a "
        "random value every 0.3-1 s; latency from the release to the exact curves arriving in that "
        f"session. {where}",
        "",
        "| measure | value |",
        "|---|---|",
        f"| slider releases served | {len(lat)} in {wall:.0f} s ({len(failures)} timed out) |",
        f"| recompute latency p50 / p95 / max | {statistics.median(lat):.0f} / {pct(lat, 0.95):.0f} / "
        f"{max(lat):.0f} ms |",
        f"| server RSS: idle / peak / last | {idle:.0f} / {max(rss):.0f} / {rss[-1]:.0f} MB |",
        f"| server RSS drift over the second half | {half[-1] - half[0]:+.0f} MB |",
    ]
    text = "\n".join(lines) + "\n"
    out = ROOT / "tests" / "benchmarks" / "results" / ("load.md" if a.clients == "bokeh" else "load-browsers.md")
    out.write_text(text)
    print(text)
    return 1 if failures else 0



def _tree_name(tree: Path) -> str:
    if tree.resolve() == ROOT:
        return "this tree"
    return f"`{tree}`"


def main_bokeh(a) -> int:
    trees = a.tree or [ROOT]
    runs = [run_procs(int(n), a.sessions, a.seconds, tree) for tree in trees for n in a.num_procs.split(",")]
    trees_arg = "".join(f" --tree {t}" for t in a.tree)
    out_arg = f" --out {a.out}" if a.out != "load.md" else ""
    lines = [
        "# Dashboard under load: Bokeh client sessions, one server process against several",
        "",
        f"Measured {datetime.datetime.now().isoformat(timespec='minutes')} on {platform.machine()}, "
        f"{os.cpu_count()} cores, by `python3 tests/benchmarks/bench_load.py --sessions {a.sessions} "
        f"--seconds {a.seconds:g} --num-procs {a.num_procs}{trees_arg}{out_arg}`: {a.sessions} Bokeh client sessions (`bokeh.client`, "
        "one thread each, no rendering, in one process on the same 2 cores) against `explorer serve "
        "--num-procs N`, each releasing the E slider at a random value every 0.3-1 s for the given time; "
        "latency from the release to the exact curves arriving in that session. Memory: the server "
        "processes (and, apart, the integration workers), idle after a warm-up, and after every session "
        f"has closed and Bokeh has destroyed them ({SESSION_CLEANUP_S:g} s later). **The machine was shared "
        f"with other jobs during the run** (load average {os.getloadavg()[0]:.1f} at the end on 2 cores): "
        "absolute numbers are noisy, compare the columns, measured one after the other in one run.",
        "",
        "| measure | " + " | ".join((f"{_tree_name(r['tree'])}, " if len(trees) > 1 else "")
                                    + f"--num-procs {r['procs']}" for r in runs) + " |",
        "|---|" + "---|" * len(runs),
    ]

    def row(name, fn):
        lines.append(f"| {name} | " + " | ".join(fn(r) for r in runs) + " |")

    row("slider releases served", lambda r: f"{len(r['lat'])} in {r['wall']:.0f} s ({len(r['failures'])} timed out)")
    row("releases per second", lambda r: f"{len(r['lat']) / r['wall']:.1f}")
    row("sessions opened (failed)", lambda r: f"{len(r['opened'])} ({len(r['errors'])})")
    row("time to open a session p50 / max [s]", lambda r: f"{statistics.median(r['opened']):.1f} / "
        f"{max(r['opened']):.1f}" if r["opened"] else "-")
    row("latency p50 / p95 / max [ms]", lambda r: f"{statistics.median(r['lat']):.0f} / {pct(r['lat'], 0.95):.0f} / "
        f"{max(r['lat']):.0f}" if r["lat"] else "-")
    row("server CPU: the sessions' opening, releases and closing [s]", lambda r: f"{r['cpu']:.0f}")
    row("server CPU per release, all of it counted [ms]",
        lambda r: f"{1e3 * r['cpu'] / len(r['lat']):.0f}" if r["lat"] else "-")
    row("server RSS idle (after warm-up) [MB]", lambda r: f"{r['idle'][0]:.0f}")
    row("server RSS peak under load [MB]", lambda r: f"{max(m for _, m in r['mem']):.0f}")
    row("server RSS after all sessions closed [MB]", lambda r: f"{r['after'][0]:.0f} "
        f"({100 * (r['after'][0] / r['idle'][0] - 1):+.0f} % of idle)")
    row("pool workers RSS idle / after [MB]", lambda r: f"{r['idle'][1]:.0f} / {r['after'][1]:.0f}")
    lines += ["", "Server RSS over time [MB] (every 10 s from the first session; after the bar, the last session "
              f"has closed and the server is left alone for {SESSION_CLEANUP_S:g} s):", ""]
    for r in runs:
        pts = r["mem"][::10]
        load = [f"{m:.0f}" for t, m in pts if t < r["closed"]]
        rest = [f"{m:.0f}" for t, m in pts if t >= r["closed"]]
        lines.append(f"- {_tree_name(r['tree'])}, `--num-procs {r['procs']}`: " + ", ".join(load) + " | "
                     + ", ".join(rest))
    for r in runs:
        for e in sorted(set(r["errors"])):
            lines.append(f"- failed to open ({_tree_name(r['tree'])}, `--num-procs {r['procs']}`, "
                         f"{r['errors'].count(e)}x): {e}")
    text = "\n".join(lines) + "\n"
    out = ROOT / "tests" / "benchmarks" / "results" / a.out
    out.write_text(text)
    print(text)
    return 1 if any(r["failures"] or r["errors"] for r in runs) else 0


if __name__ == "__main__":
    sys.exit(main())
