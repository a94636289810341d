"""The websocket tuning of :mod:`explorer.transport` is process-wide, so only a serving process
applies it: importing the package or building the dashboard (in a notebook) leaves Panel, Bokeh and
Tornado as they were. Each check runs in a fresh interpreter, so this test process stays untouched."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

PROBE = """
import json
from bokeh.server.views.ws import WSHandler
from panel.reactive import Syncable
def probe():
    import panel as pn
    from explorer import transport
    w = pn.widgets.FloatSlider(start=0, end=1)
    from bokeh.settings import settings
    return {"debounce": Syncable._debounce, "widget": w._debounce, "open_patched": hasattr(WSHandler.open, "_hkk_nodelay"),
            "configured": transport.configured(), "validates": settings.perform_document_validation()}
"""


def _python(code: str) -> dict:
    p = subprocess.run([sys.executable, "-c", PROBE + code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_create_app_leaves_panel_and_bokeh_defaults_alone():
    out = _python("""
original = WSHandler.open
import explorer, explorer.views, explorer.store
from explorer.app import create_app
create_app()
r = probe(); r["same_open"] = WSHandler.open is original
print(json.dumps(r))
""")
    assert out == {"debounce": 50, "widget": 50, "open_patched": False, "configured": False, "same_open": True,
                   "validates": True}


def test_explorer_serve_applies_the_tuning():
    out = _python("""
import panel as pn
class _Loop:
    def start(self):  # the command up to the point where it would block serving
        pass
class _Server:
    io_loop = _Loop()
    def start(self):
        pass
pn.serve = lambda *a, **k: _Server()
from explorer import cli
assert cli.main(["serve", "--port", "0"]) == 0
print(json.dumps(probe()))
""")
    assert out == {"debounce": 0, "widget": 0, "open_patched": True, "configured": True, "validates": False}


def test_the_served_app_module_applies_the_tuning():
    out = _python(f"""
import runpy
runpy.run_path({str(ROOT / "explorer" / "app.py")!r}, run_name="bokeh_app_probe")  # as `panel serve` runs it
print(json.dumps(probe()))
""")
    assert out["configured"] and out["debounce"] == 0 and out["open_patched"] and not out["validates"]


def test_configure_sets_nodelay_before_bokeh_opens_the_socket():
    out = _python("""
from explorer import transport
transport.configure(); transport.configure()  # idempotent: wrapped once
calls = []
class Fake:
    def set_nodelay(self, v):
        calls.append(v)
try:
    WSHandler.open(Fake())  # the fake is no handler: Bokeh's open() fails after ...
except Exception:
    pass
r = probe(); r["calls"] = calls; r["wrapped_once"] = not hasattr(WSHandler.open.__wrapped__, "_hkk_nodelay")
print(json.dumps(r))
""")
    assert out["calls"] == [True] and out["wrapped_once"] and out["debounce"] == 0  # ... TCP_NODELAY was set first


def test_private_attributes_are_where_the_tuning_expects_them():
    from explorer import transport

    transport.check()  # this Panel/Bokeh/Tornado: nothing moved


@pytest.mark.parametrize("gone", ["debounce", pytest.param("write_lock", marks=pytest.mark.exhaustive)])
def test_a_moved_private_attribute_fails_loudly(gone):
    code = {
        "debounce": "del Syncable._debounce",
        "write_lock": "import inspect; inspect.getsource = lambda obj: ''",
    }[gone]
    p = subprocess.run([sys.executable, "-c", PROBE + code + "\nfrom explorer import transport\ntransport.configure()"],
                       cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert p.returncode == 1 and "RuntimeError: the websocket tuning relies on private attributes" in p.stderr
    assert ("Syncable._debounce" if gone == "debounce" else "write_lock") in p.stderr


def test_patch_messages_are_bokehs_own_with_references_looked_up():
    """The tuned ``PATCH-DOC`` message is the one Bokeh builds: a model the browser has is sent as a
    reference, a new one whole, arrays as the same buffers; and the same models stop being new."""
    out = _python("""
import numpy as np
from bokeh.document import Document
from bokeh.models import ColumnDataSource, Line, Plot, Range1d
from bokeh.protocol.messages import patch_doc
from explorer import transport
transport.configure()
original = patch_doc.create.__wrapped__
doc = Document()
src = ColumnDataSource(data={"x": [1.0, 2.0]})
plot = Plot(x_range=Range1d(0, 1), y_range=Range1d(0, 1))
plot.add_glyph(src, Line(x="x", y="x"))
doc.add_root(plot)
doc.models.flush_synced()
events = []
doc.on_change(lambda e: events.append(e))
plot.x_range = Range1d(2, 3)  # new: sent whole
src.data = {"x": np.arange(5.0)}  # a buffer
plot.y_range.start = 0.5  # known: by reference
plot.add_glyph(src, Line(x="x", y="x"))  # a new renderer of a known source, beside a known renderer
def normal(msg):
    text = msg.content_json
    for i, b in enumerate(msg.buffers):
        text = text.replace(b.id, f"buffer{i}")
    return text, [b.to_bytes().hex() for b in msg.buffers]
new = set(doc.models._new_models)
a = original(events)
left_a = set(doc.models._new_models)
doc.models._new_models = set(new)
b = patch_doc.create(events)
same_left = set(doc.models._new_models) == left_a
ta, tb = normal(a), normal(b)
print(json.dumps({"same": ta == tb, "same_left": same_left, "n_new": len(new), "size": len(ta[0]),
                  "whole": ta[0].count('"type":"object"')}))
""")
    assert out["same"] and out["same_left"]
    assert out["n_new"] >= 1 and out["whole"] >= 1  # the new range went whole, in both


@pytest.mark.parametrize("query", ["", "?gravity=true&gamma=0.01&d=0.001&overlay=true&damping=velocity"])
def test_the_pages_a_server_builds_pass_bokehs_integrity_check(query):
    """A serving process skips Bokeh's integrity check of each session's document (:func:`configure`),
    so it is run here on the pages the dashboard builds: the default, and one with every optional view
    on. No error; the only warnings are the empty columns that hold a view until it is shown."""
    from bokeh.core.validation.check import check_integrity
    from bokeh.document import Document

    from explorer.app import close_page, create_app
    from explorer.state import DashboardState, read_link

    reading = read_link(query)
    assert not reading.refused
    root = create_app(DashboardState(**reading.values))
    try:
        doc = Document()
        doc.add_root(root.get_root(doc))
        refs = set()
        for r in doc.roots:
            refs |= r.references()
        issues = check_integrity(refs)
        assert issues.error == []
        assert {w.name for w in issues.warning} <= {"EMPTY_LAYOUT"}, issues.warning
    finally:
        close_page(root)
