"""Fig. 1's time axis ends at the first E24 step past the end of contact, the same in Python and the browser."""

import json
import math
import shutil
import subprocess

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from explorer import trace_axis

t_ends = st.floats(min_value=1e-6, max_value=1e6, allow_nan=False, allow_infinity=False)


def _mantissa(x: float) -> float:
    return x / 10 ** math.floor(math.log10(x)) * 10


@settings(max_examples=300, deadline=None)
@given(t_ends)
def test_the_axis_ends_at_the_smallest_step_past_the_padded_end_of_contact(t_end):
    x1, need = trace_axis.end(t_end), t_end * trace_axis.PAD
    assert x1 >= need
    S = (*trace_axis.STEPS, 100)
    widest = max(b / a for a, b in zip(S, S[1:]))  # 15/13: the E24 steps are 8-15 % apart
    assert x1 <= widest * need * (1 + 1e-12)
    m = round(_mantissa(x1))
    assert m in trace_axis.STEPS and _mantissa(x1) == pytest.approx(m, rel=1e-12)
    i = trace_axis.STEPS.index(m)
    below = x1 * (trace_axis.STEPS[i - 1] / m if i else 0.91)  # the step before it
    assert below < need * (1 + 1e-12)


@settings(max_examples=200, deadline=None)
@given(t_ends, t_ends)
def test_the_axis_end_never_shrinks_as_the_contact_lasts_longer(a, b):
    lo, hi = sorted((a, b))
    assert trace_axis.end(lo) <= trace_axis.end(hi)


def test_the_axis_stays_while_the_elastic_end_of_contact_moves_within_a_step():
    from physics import trace_table as TT

    # the force criterion's end of contact over the first two decades of beta from the elastic limit:
    # 3.218 -> 3.2117; the drag of a weakly damped collision keeps one axis
    ends = {trace_axis.end(TT.lookup(b).tau) for b in np.geomspace(1e-6, 1e-2, 40)}
    assert ends == {3.3}


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_a_bad_end_of_contact_is_refused_by_name(bad):
    with pytest.raises(ValueError, match=r"t_end = .* valid range"):
        trace_axis.end(bad)


@pytest.mark.skipif(shutil.which("node") is None, reason="node (to run the page's JavaScript) not installed")
def test_the_browser_rule_gives_the_same_float_on_and_around_every_step():
    rng = np.random.default_rng(5)
    xs = list(10 ** rng.uniform(-5, 5, 400))
    for e in range(-4, 5):  # a step's own t_end (its end exactly PAD t_end) and its neighbours
        for m in trace_axis.STEPS:
            x = trace_axis._rung(m, e) / trace_axis.PAD
            xs += [x, float(np.nextafter(x, 0)), float(np.nextafter(x, np.inf))]
    js = trace_axis.JS + (f"const xs = {json.dumps(xs)};\n"
                          "process.stdout.write(JSON.stringify(xs.map(hkk_trace_axis_end)));\n")
    res = subprocess.run(["node"], input=js, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr[-2000:]
    got = json.loads(res.stdout)
    want = [trace_axis.end(x) for x in xs]
    assert got == want  # bit for bit: a release lands on the axis the drag showed
