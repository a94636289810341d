"""The public API shows its parameters: explicit keyword-only arguments (no ``**kwargs``), so
``help()`` and a notebook's signature tooltip list every one with its default."""

import inspect

import pytest

import physics
from physics import cohesion, fitting, gravity

ENTRY_POINTS = [
    physics.collide, physics.restitution, physics.collision_time, physics.max_deformation, physics.trace,
    gravity.drop, gravity.cutoff_velocity, gravity.restitution_with_gravity, gravity.settle,
    cohesion.cohesive_collide, cohesion.cohesive_trace, cohesion.capture_gamma, cohesion.capture_diameter,
    cohesion.fig6, fitting.fit_damping, fitting.fit_csv,
]


@pytest.mark.parametrize("fn", ENTRY_POINTS, ids=lambda f: f"{f.__module__}.{f.__name__}")
def test_every_parameter_is_explicit_and_keyword_only(fn):
    params = list(inspect.signature(fn).parameters.values())
    kinds = {p.kind for p in params}
    assert inspect.Parameter.VAR_KEYWORD not in kinds and inspect.Parameter.VAR_POSITIONAL not in kinds
    keywords = [p for p in params if p.kind is not inspect.Parameter.POSITIONAL_OR_KEYWORD]  # the data come first
    material = [p for p in params[1:] if p.name in ("E", "nu", "rho", "d", "D")]
    assert material and all(p.kind is inspect.Parameter.KEYWORD_ONLY for p in material)
    options = [p for p in keywords if p.name not in ("E", "nu", "rho", "d", "D", "gamma")]
    assert all(p.default is not inspect.Parameter.empty for p in options), fn.__name__


@pytest.mark.parametrize("fn", [physics.restitution, physics.collision_time, physics.max_deformation])
def test_the_shortcuts_take_exactly_what_collide_takes(fn):
    sig, ref = inspect.signature(fn), inspect.signature(physics.collide)
    assert list(sig.parameters.items()) == list(ref.parameters.items())
    assert inspect.signature(fn).parameters["criterion"].default == "force"
    assert "criterion" in __import__("pydoc").render_doc(fn)
    kw = dict(target="free-sphere", E=6e9, nu=0.3, rho=1560.0, d=1e-4, D=12000.0, criterion="overlap")
    res = physics.collide([0.5, 2.0], **kw)
    want = {"restitution": res.eps, "collision_time": res.tau, "max_deformation": res.delta_max}[fn.__name__]
    assert (fn([0.5, 2.0], **kw) == want).all()


def test_fit_csv_names_its_parameters():
    names = set(inspect.signature(fitting.fit_csv).parameters)
    assert set(inspect.signature(fitting.fit_damping).parameters) - {"v", "eps", "sigma"} <= names and "g" in names
