"""The master tables at the midpoint of every knot interval, against direct integration.

The strictest check of the tables: about 2000 integrations (several CPU-minutes, most of them in
the overlap criterion's attractive creep near ``beta = 1e3``), spread over every core with
:func:`physics.data.run_pool`. Its own step in ``.ci/run`` (``python3 -m pytest tests/exhaustive``);
the main suite checks every 7th (force) and 23rd (overlap) midpoint plus random groups
(``tests/physics/test_master.py``).
"""

import math

import numpy as np
import pytest

from physics import data, master
from physics.integrate import solve_reduced


def _error(job):
    """Largest relative error of eps, 1 - eps, tau*, x_max* of the table at ``beta`` (one job)."""
    beta, criterion = job
    r = solve_reduced(beta, criterion=criterion)
    got = [float(a[0]) for a in master.lookup(np.array([beta]), criterion)]
    ref = (r.eps, r.one_minus_eps, r.tau, r.x_max)
    return max(abs(g / x - 1.0) for g, x in zip(got, ref))


@pytest.mark.slow
@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_every_knot_midpoint(criterion):
    u = master._grid(criterion)
    mids = np.exp(0.5 * (u[1:] + u[:-1]))
    # expensive groups first, so the pool stays balanced
    jobs = sorted(((float(b), criterion) for b in mids), key=lambda j: -j[0] if criterion == "overlap" else 0)
    errors = data.run_pool(_error, jobs, label=f"{criterion} midpoints")
    worst = max(errors)
    assert len(errors) == mids.size and math.isfinite(worst)
    assert worst < 1e-9, (worst, jobs[int(np.argmax(errors))])
