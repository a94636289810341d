"""The dashboard's state: one ``param.Parameterized`` class, every control a bounded, documented parameter.

Views only read this object; widgets, the URL query string (``pn.state.location.sync``) and the tests
write it. Its parameter docs become the widgets' tooltips. No physics happens here: :meth:`collision`
only packs the values into a :class:`physics.Collision`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from urllib.parse import parse_qsl, urlencode

import param

import physics
from physics import laws
from physics.api import Collision, Material

from .presets import DEFAULT_PRESET, PRESETS
from .tour import STEP_KEYS as TOUR_KEYS

__all__ = ["DashboardState", "LOG_PARAMETERS", "URL_PARAMETERS", "URL_ALIASES", "UNITS", "parse_entry", "format_si",
           "shown", "read_link", "LinkReading", "SHOWN_MAX"]

#: Parameters shown as log-scale sliders with typed entry, in display order.
LOG_PARAMETERS = ("E", "D", "d", "rho", "gamma", "v")

#: Parameters synced with the URL query string (SI values), query name -> parameter name.
URL_PARAMETERS = {n: n for n in ("preset", "damping", "E", "D", "eta0", "eps0", "d", "rho", "nu", "gamma", "target",
                                 "criterion", "v", "gravity", "projector", "tour", "overlay")}
#: Older query names still accepted on load: ``?teaching=true`` is ``?projector=true``.
URL_ALIASES = {"teaching": "projector"}

UNITS = {"E": "Pa", "D": "Pa s", "d": "m", "rho": "kg/m^3", "gamma": "J/m^2", "v": "m/s", "nu": "", "eta0": "", "eps0": ""}

_MCC = PRESETS[DEFAULT_PRESET]

#: Longest piece of user text [characters] a message quotes; longer text is cut and ends in an ellipsis.
SHOWN_MAX = 40


def shown(text, *, quote: bool = True) -> str:
    """User text as a message quotes it: ``'abc'`` (``repr``: control characters escaped), at most
    :data:`SHOWN_MAX` characters of it, a cut one ending in an ellipsis (``'aaaa\u2026'``).

    Plain text: a page shows it escaped (never as HTML).
    """
    s = str(text)
    cut = len(s) > SHOWN_MAX
    s = s[:SHOWN_MAX]
    if not quote:
        return s + ("\u2026" if cut else "")
    r = repr(s)
    return r[:-1] + "\u2026" + r[-1] if cut else r


def format_si(x: float, digits: int = 3) -> str:
    """``6e+09 -> "6e9"``, ``12000 -> "12000"``, ``0.3 -> "0.3"``: short, rounded to ``digits`` figures.

    Non-finite values give an em dash: the dashboard never shows a NaN.
    """
    if x is None or not math.isfinite(x):
        return "\u2014"
    if x == 0:
        return "0"
    r = float(f"{x:.{digits}g}")
    if 1e-3 <= abs(x) < 1e5:
        return f"{r:.12g}"
    mant, exp = f"{r:.{digits - 1}e}".split("e")
    if "." in mant:
        mant = mant.rstrip("0").rstrip(".")
    return f"{mant}e{int(exp)}"


def format_html(x: float, digits: int = 4) -> str:
    """Like :func:`format_si` but ``1.789e-7`` becomes ``1.789×10<sup>−7</sup>`` (for the readout)."""
    s = format_si(x, digits)
    if "e" not in s:
        return s
    mant, exp = s.split("e")
    exp = exp.replace("-", "\u2212")
    return f"{mant}\u00d710<sup>{exp}</sup>"


def parse_entry(state: "DashboardState", name: str, text: str) -> tuple[float | None, str]:
    """Parse a typed value for parameter ``name``; ``(value, "")`` or ``(None, message)``.

    The message follows :mod:`physics._validate`: it names the parameter, the value and the range.
    Nothing is clipped: a refused value leaves the state as it was.
    """
    return _parse_number(state.param[name], name, text)


def _parse_number(p: param.Number, name: str, text) -> tuple[float | None, str]:
    unit = UNITS.get(name, "")
    u = f" {unit}" if unit else ""
    lo, hi = p.bounds
    rng = f"valid range: [{format_si(lo)}, {format_si(hi)}]{u}"
    text = str(text)
    try:
        x = float(text.strip().replace("\u2212", "-"))
    except ValueError:
        return None, f"{name} = {shown(text)} is not a number; {rng}"
    if not math.isfinite(x) or not (lo <= x <= hi):
        return None, f"{name} = {shown(text.strip(), quote=False)}{u} is out of range; {rng}"
    return x, ""


_TRUE, _FALSE = ("true", "1", "yes", "on"), ("false", "0", "no", "off")

#: Choices read from a registry when asked (a law registered after import is offered too).
_REGISTRY_CHOICES = {"damping": laws.names}


def choices(name: str) -> list:
    """The valid values of the choice parameter ``name`` (the damping laws: the registry's, now)."""
    reader = _REGISTRY_CHOICES.get(name)
    return list(reader()) if reader is not None else list(DashboardState.param[name].objects)



def _parse_value(name: str, text: str):
    """``(value, "")`` for one link parameter's text, or ``(None, message)`` naming it, its value and
    what is valid."""
    p = DashboardState.param[name]
    if isinstance(p, param.Boolean):
        t = text.strip().lower()
        if t in _TRUE or t in _FALSE:
            return t in _TRUE, ""
        return None, f"{name} = {shown(text)} is not valid; valid values: true, false"
    if isinstance(p, param.Selector):
        objects = choices(name)
        if text in objects:
            return text, ""
        opts = ", ".join(o if o else "'' (none)" for o in objects)
        return None, f"{name} = {shown(text)} is not valid; valid values: {opts}"
    return _parse_number(p, name, text)


@dataclass(frozen=True)
class LinkReading:
    """What a link's query string asks for, read one parameter at a time (:func:`read_link`).

    Attributes
    ----------
    values : dict
        Parameter name -> value of every accepted parameter (SI units); they apply.
    refused : tuple of str
        One message per refused parameter: its name, the value given (quoted, cut to
        :data:`SHOWN_MAX` characters) and what is valid.
    notes : tuple of str
        Keys given more than once, each said once (the last value counts).
    """

    values: dict
    refused: tuple = ()
    notes: tuple = ()


def read_link(search: str) -> LinkReading:
    """Read a URL query string (``"?E=2e10&target=plane"``) one parameter at a time.

    Every valid parameter is accepted even when others are refused; each refused one (out of range,
    not a number, not an option, not a parameter of the page) gets its own message. A key given
    several times counts with its last value, and a note says so once. The old name ``teaching``
    stands for ``projector`` unless ``projector`` is given too. Nothing here raises for any input.
    """
    pairs = parse_qsl(str(search or "").lstrip("?"), keep_blank_values=True)
    last: dict[str, str] = {}
    count: dict[str, int] = {}
    for key, value in pairs:
        last.pop(key, None)  # dict order: where the counting value was given
        last[key] = value
        count[key] = count.get(key, 0) + 1
    values, refused, notes = {}, [], []
    for key, text in last.items():
        name = URL_PARAMETERS.get(key) or URL_ALIASES.get(key)
        if count[key] > 1:
            notes.append(f"{shown(key, quote=False)} was given {count[key]} times; the last one counts "
                         f"({shown(key, quote=False)} = {shown(text)})")
        if name is None:
            refused.append(f"{shown(key)} is not a link parameter of this page (ignored); valid names: "
                           f"{', '.join(URL_PARAMETERS)}")
            continue
        if key in URL_ALIASES and name in last:
            continue  # the current name wins over the old one
        x, msg = _parse_value(name, text)
        if msg:
            refused.append(msg)
        else:
            values[name] = x
    return LinkReading(values=values, refused=tuple(refused), notes=tuple(notes))


class DashboardState(param.Parameterized):
    """Everything the dashboard shows is a function of these parameters (SI units)."""

    preset = param.Selector(default=DEFAULT_PRESET, objects=list(PRESETS), doc=(
        "Material preset: sets every parameter and becomes the reference (ghost) curve."))
    damping = param.Selector(default=laws.DEFAULT, objects=list(laws.names()), doc=(
        "Damping law (physics.laws): the dissipative force of the contact; each law reads its own parameter."))
    E = param.Number(default=_MCC.E, bounds=(1e6, 1e12), doc="Young's modulus E [Pa] (eq. 2).")
    D = param.Number(default=_MCC.D, bounds=(1e-1, 1e7), doc=(
        "Kuwabara-Kono damping constant D [Pa s] (eq. 5): dissipative force D sqrt(r_eff delta) d(delta)/dt."))
    eta0 = param.Number(default=1.0, bounds=(0.0, 1e30), doc=(
        "LAMMPS's damping coefficient eta_n0 of the velocity, mass_velocity and viscoelastic laws (SI; the "
        "unit depends on the law)."))
    eps0 = param.Number(default=0.5, bounds=(0.0, 1.0), doc=(
        "The restitution coefficient a prescribed-eps law (eq. 6, tsuji, coeff_restitution) is built for [-]."))
    d = param.Number(default=_MCC.d, bounds=(1e-7, 1.0), doc="Sphere diameter d [m].")
    rho = param.Number(default=_MCC.rho, bounds=(10.0, 3e4), doc="Density rho [kg/m^3].")
    nu = param.Number(default=_MCC.nu, bounds=(0.0, 0.49), doc="Poisson's ratio nu [-] (0 <= nu < 0.5).")
    gamma = param.Number(default=0.0, bounds=(0.0, 10.0), doc=(
        "Surface energy gamma [J/m^2] of the cohesive (JKR) contact; 0 switches cohesion off."))
    target = param.Selector(default=_MCC.target, objects=list(physics.TARGETS), doc=(
        "Collision type of Table I: what the sphere hits."))
    criterion = param.Selector(default="force", objects=list(physics.CRITERIA), doc=(
        "End of the collision (Sec. III C): 'force' = total force zero (correct); "
        "'overlap' = overlap zero (the paper's incorrect criterion)."))
    gravity = param.Boolean(default=False, doc="Include gravity during the contact (physics.gravity).")
    v = param.Number(default=_MCC.v, bounds=(1e-6, 1e3), doc=(
        "Impact velocity v [m/s] of the traced collision (Fig. 1) and the readout."))
    overlay = param.Boolean(default=False, doc=(
        "Overlay the other damping laws, each calibrated to the same eps at the traced v and d."))
    projector = param.Boolean(default=False, doc=(
        "Projector mode: large type, thick lines, high-contrast light theme, no toolbars or side notes."))
    tour = param.Selector(default="", objects=("",) + TOUR_KEYS, doc=(
        "Guided-tour step (a figure or table of the paper); '' = no tour. Choosing one sets its parameters."))

    def __init__(self, **params):
        super().__init__(**params)
        # the laws registered now (also one registered after this module was imported)
        self.param.damping.objects = choices("damping")

    def physical(self) -> dict:
        """The parameters the backend needs, as a plain dict."""
        return {k: getattr(self, k) for k in ("E", "nu", "rho", "D", "d", "target")}

    @property
    def law(self) -> laws.DampingLaw:
        """The selected damping law (:data:`physics.laws.LAWS`)."""
        return laws.get(self.damping)

    def law_values(self) -> dict:
        """The selected law's parameters by name (SI), as the state holds them."""
        return {p.name: getattr(self, p.name) for p in self.law.params}

    def law_kw(self) -> dict:
        """``damping`` and the selected law's parameters: the keywords of :func:`physics.collide`."""
        return {"damping": self.damping, **self.law_values()}

    def collision(self) -> Collision:
        """The current collision as a :class:`physics.Collision` (validated by the backend)."""
        extra = {k: v for k, v in self.law_values().items() if k != "D"}
        return Collision(Material(E=self.E, nu=self.nu, rho=self.rho, D=self.D), d=self.d, target=self.target,
                         damping=self.damping, **extra)

    def reference(self) -> Collision:
        """The preset's collision: the ghost curve the current one is compared with."""
        p = PRESETS[self.preset]
        return Collision(Material(E=p.E, nu=p.nu, rho=p.rho, D=p.D), d=p.d, target=p.target)

    def apply_preset(self, name: str) -> None:
        """Select preset ``name`` and set every physical parameter to it.

        Kept explicit (not a watcher on ``preset``) so that a URL carrying both ``preset`` and
        parameter values opens exactly those values, with the preset only as the reference.
        """
        self.preset = name
        self.reset()

    def reset(self) -> None:
        """Set every physical parameter back to the selected preset (gamma 0, gravity off, the default
        damping law: a preset's damping is HKK's D)."""
        self.param.update(**PRESETS[self.preset].parameters(), gamma=0.0, gravity=False, damping=laws.DEFAULT)

    def query(self) -> str:
        """The URL query string reproducing this state (``?E=...&D=...``)."""
        out = {}
        for key, name in URL_PARAMETERS.items():
            val = getattr(self, name)
            out[key] = str(val).lower() if isinstance(val, bool) else repr(val) if isinstance(val, float) else str(val)
        return "?" + urlencode(out)
