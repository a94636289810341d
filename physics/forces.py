"""Normal contact force laws in SI units (Sec. III A): pure kernels on NumPy arrays.

Each law is a separate function; the elastic and dissipative parts compose by summation. All forces
are repulsive when positive; ``delta`` [m] is the overlap, ``ddelta`` [m/s] its rate (positive while
the bodies approach). Outside contact (``delta <= 0``) every force is zero.
"""

from __future__ import annotations

import numpy as np

__all__ = ["hertz", "kuwabara_kono", "prescribed_damping", "prescribed_damping_coefficient", "hkk"]


def _pos(delta):
    return np.maximum(np.asarray(delta, dtype=float), 0.0)


def hertz(delta, E_eff, r_eff):
    """Hertz's elastic force (eq. 2).

    .. math:: F_\\mathrm{el} = \\tfrac43 E_\\mathrm{eff}\\sqrt{r_\\mathrm{eff}}\\,\\delta^{3/2}

    Parameters
    ----------
    delta : array_like
        Overlap [m].
    E_eff : float
        Effective modulus [Pa].
    r_eff : float
        Effective radius [m].

    Returns
    -------
    ndarray
        Force [N].
    """
    x = _pos(delta)
    return 4.0 / 3.0 * E_eff * np.sqrt(r_eff) * x * np.sqrt(x)


def kuwabara_kono(delta, ddelta, D, r_eff):
    """Kuwabara-Kono viscoelastic damping force (eq. 5).

    .. math:: F_\\mathrm{dis} = D\\sqrt{r_\\mathrm{eff}}\\sqrt{\\delta}\\,\\dot\\delta

    Parameters
    ----------
    delta, ddelta : array_like
        Overlap [m] and its rate [m/s].
    D : float
        Damping constant [Pa s] (a viscosity: kg m^-1 s^-1).
    r_eff : float
        Effective radius [m].
    """
    x = _pos(delta)
    return D * np.sqrt(r_eff) * np.sqrt(x) * np.asarray(ddelta, dtype=float)


def hkk(delta, ddelta, E_eff, r_eff, D):
    """Total HKK force: :func:`hertz` + :func:`kuwabara_kono` (eq. 7 times ``m_eff``) [N]."""
    return hertz(delta, E_eff, r_eff) + kuwabara_kono(delta, ddelta, D, r_eff)


def prescribed_damping_coefficient(eps0):
    """The prefactor ``-2 ln(eps0) / sqrt(ln^2(eps0) + pi^2)`` of eq. 6 [-].

    It is 0 for ``eps0 = 1`` and tends to 2 as ``eps0 -> 0`` (critical damping of the linearised
    spring).
    """
    e = np.asarray(eps0, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        L = np.log(e)
        out = -2.0 * L / np.sqrt(L * L + np.pi**2)
    return np.where(e == 0.0, 2.0, out)


def prescribed_damping(delta, ddelta, eps0, E_eff, r_eff, m_eff):
    """Dissipative force with a prescribed restitution coefficient (eq. 6, after Tsuji et al.).

    .. math::

        F_\\mathrm{dis} = \\frac{-2\\ln\\varepsilon_0}{\\sqrt{\\ln^2\\varepsilon_0+\\pi^2}}
        \\sqrt{\\tfrac53}\\,\\sqrt{E_\\mathrm{eff}\\,m_\\mathrm{eff}\\sqrt{r_\\mathrm{eff}\\,\\delta}}
        \\;\\dot\\delta

    The transcription prints ``sqrt(r_eff) delta`` under the root; the text says the force grows as
    ``delta^(1/4)``, so the root holds ``sqrt(r_eff delta)``. Dimensions: ``sqrt(Pa kg m) = kg/s``,
    times m/s gives N.

    Parameters
    ----------
    eps0 : float
        The restitution coefficient the law is built for, ``0 <= eps0 <= 1``.
    m_eff : float
        Effective mass [kg].
    """
    x = _pos(delta)
    pref = prescribed_damping_coefficient(eps0) * np.sqrt(5.0 / 3.0)
    return pref * np.sqrt(E_eff * m_eff * np.sqrt(r_eff * x)) * np.asarray(ddelta, dtype=float)
