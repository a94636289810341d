"""Material presets, each with the source of its numbers.

The paper's MCC (microcrystalline cellulose) is the only material whose Kuwabara-Kono damping
constant ``D`` comes from a published fit (Antypov, Elliott & Hancock, PRE 84, 021303 (2011), Secs. II
and IV A). For the other materials ``E``, ``nu`` and ``rho`` are handbook values; their ``D`` is
**illustrative**: no measured value is cited, it is chosen only to put the interesting part of the
eps(v) curve at everyday impact speeds. The dashboard prints this next to the preset.

Each preset's traced velocity ``v`` is chosen so that the first collision a user sees visibly
bounces (``0.3 <= eps <= 0.8`` or above). The paper's 100 um MCC spheres are so strongly damped that
at 1 m/s they keep only eps = 0.016 of their speed; they rebound visibly only below about 10 um/s:
:data:`MCC_DEFAULT_V` = 2 um/s gives eps = 0.40 (``physics.restitution``; checked by the tests).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

__all__ = ["Preset", "PRESETS", "DEFAULT_PRESET", "MCC_DEFAULT_V"]

_CALLISTER = (
    "W. D. Callister & D. G. Rethwisch, Materials Science and Engineering: An Introduction, "
    "Appendix B (Tables B.1-B.3: density, modulus of elasticity, Poisson's ratio)"
)


@dataclass(frozen=True)
class Preset:
    """A complete parameter set of the dashboard (SI units).

    Attributes
    ----------
    label : str
        Name shown in the preset selector.
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson's ratio [-].
    rho : float
        Density [kg/m^3].
    D : float
        Kuwabara-Kono damping constant [Pa s] (eq. 5).
    d : float
        Sphere diameter [m].
    target : str
        Table I collision type (a key of :data:`physics.TARGETS`).
    v : float
        Impact velocity of the traced collision [m/s].
    source : str
        Where ``E``, ``nu`` and ``rho`` come from.
    D_source : str
        Where ``D`` comes from, or ``"illustrative D"``.
    """

    label: str
    E: float
    nu: float
    rho: float
    D: float
    d: float
    target: str
    v: float
    source: str
    D_source: str

    def parameters(self) -> dict:
        """The physical parameters as a dict (the keys of :class:`explorer.state.DashboardState`)."""
        out = asdict(self)
        for key in ("label", "source", "D_source"):
            out.pop(key)
        return out


#: Traced velocity [m/s] of the MCC preset: eps = 0.40 for two free 100 um MCC spheres (a visible bounce).
MCC_DEFAULT_V = 2e-6

_PAPER = "Antypov, Elliott & Hancock, PRE 84, 021303 (2011), Secs. II and IV A"

#: Presets by key. ``mcc`` is the paper's material and the dashboard's default.
PRESETS: dict[str, Preset] = {
    "mcc": Preset("MCC (paper)", E=6e9, nu=0.3, rho=1560.0, D=12000.0, d=1e-4, target="free-sphere",
                  v=MCC_DEFAULT_V, source=_PAPER, D_source="same paper (fitted to MCC data)"),
    "glass": Preset("Soda-lime glass", E=69e9, nu=0.23, rho=2500.0, D=3000.0, d=1e-3, target="plane",
                    v=1.0, source=_CALLISTER, D_source="illustrative D (no measured value cited)"),
    "steel": Preset("Plain carbon steel (1020)", E=207e9, nu=0.30, rho=7850.0, D=3000.0, d=1e-3,
                    target="plane", v=1.0, source=_CALLISTER,
                    D_source="illustrative D (no measured value cited)"),
    "polystyrene": Preset("Polystyrene", E=2.8e9, nu=0.33, rho=1050.0, D=3000.0, d=1e-3,
                          target="plane", v=1.0,
                          source=_CALLISTER + "; E = 2.8 GPa is the middle of the listed 2.28-3.28 GPa",
                          D_source="illustrative D (no measured value cited)"),
}

DEFAULT_PRESET = "mcc"
