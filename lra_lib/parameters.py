"""Physical parameters of the LRA, phone case and fingertip model (Table 1).

Every value is in SI units. The defaults are the draft study's Table 1 and
Appendix, with its slips corrected (see the book's errata page):

* ``f_n`` is 150 Hz (the table's "150 rad/sec" is a slip, erratum 1);
* ``b_skin`` is (0.75 + 2.38)/2 = 1.565 N s/m, the Appendix's and Listing 1's
  value, not the table's rounded 1.6 N s/m (erratum 2).

Derived quantities (K1, B1, K2, B3, M3) are properties computed from the
stored fields, never stored twice.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

__all__ = ["LRAParameters", "DRAFT_B_SKIN"]

#: Mean of the per-contact skin damping range 0.75-2.38 N s/m of
#: Lindsay, Adams & Hannaford (WHC 2013), as the draft's Appendix uses. [N s/m]
DRAFT_B_SKIN = (0.75 + 2.38) / 2


@dataclass(frozen=True)
class LRAParameters:
    """Table 1 of the draft study: LRA, case and skin, in SI units.

    Parameters
    ----------
    f_n : float
        Natural frequency of the LRA's moving mass on its spring, with the case
        held fixed; defines K1 = (2 pi f_n)^2 M1. [Hz]
    zeta : float
        Damping ratio of the LRA alone; defines B1 = 2 zeta sqrt(K1 M1). [-]
    m1 : float
        Moving mass of the LRA. [kg]
    m2 : float
        Mass of the case and every other rigid part of the phone. [kg]
    n_contact : int
        Number of fingertip contacts, each one skin patch in parallel. [-]
    k_skin : float
        Stiffness of one skin contact. [N/m]
    b_skin : float
        Damping of one skin contact (to ground). [N s/m]
    m_skin : float
        Moving mass of one skin contact; the draft's 0.01 M1 with its
        M1 = 5 g. It does not follow ``m1`` when ``m1`` changes. [kg]
    r_e : float
        Coil resistance; 8 ohm, the default of a vendor's LRA model (Qualcomm
        AudioReach haptics header); common LRAs measure 11-24 ohm. [ohm]
    l_e : float
        Coil inductance; 0.04 mH, the same model's default. [H]
    bl : float
        Force constant: force per current, and back-EMF per relative
        velocity; 1 N/A, the same model's default. [N/A]
    stroke_limit : float
        Largest travel of the moving mass in its housing, |x1 - x2|; results
        that need more are flagged. 0.5 mm is an assumption (no source gives
        one), to be set for a real LRA. [m]

    The coil's values matter only for the electrical side
    (:mod:`lra_lib.electrical`); the mechanical model uses none of them.

    Raises
    ------
    ValueError
        If a mass, a stiffness or ``f_n`` is not positive, a damping or
        ``zeta`` is negative, ``n_contact`` is not an integer >= 1, or any value
        is NaN or infinite. The message names the parameter and its value.

    Examples
    --------
    >>> p = LRAParameters()
    >>> round(p.k1, 1)
    4441.3
    >>> p.replace(n_contact=2).k2
    600.0
    """

    f_n: float = 150.0
    zeta: float = 0.01
    m1: float = 0.005
    m2: float = 0.225
    n_contact: int = 4
    k_skin: float = 300.0
    b_skin: float = DRAFT_B_SKIN
    m_skin: float = 0.01 * 0.005
    r_e: float = 8.0
    l_e: float = 4.0e-5
    bl: float = 1.0
    stroke_limit: float = 5.0e-4

    _POSITIVE = {"f_n": "Hz", "m1": "kg", "m2": "kg", "k_skin": "N/m", "m_skin": "kg",
                 "r_e": "ohm", "l_e": "H", "bl": "N/A", "stroke_limit": "m"}
    _NON_NEGATIVE = {"zeta": "", "b_skin": "N s/m"}

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(
                    f"{field.name} must be a real number, got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"{field.name} must be finite, got {value!r}")
        for name, unit in self._POSITIVE.items():
            value = getattr(self, name)
            if value <= 0:
                raise ValueError(f"{name} must be > 0 {unit}, got {value!r}")
        for name, unit in self._NON_NEGATIVE.items():
            value = getattr(self, name)
            if value < 0:
                suffix = f" {unit}" if unit else ""
                raise ValueError(f"{name} must be >= 0{suffix}, got {value!r}")
        if self.n_contact < 1 or self.n_contact != int(self.n_contact):
            raise ValueError(
                f"n_contact must be an integer >= 1, got {self.n_contact!r}")
        object.__setattr__(self, "n_contact", int(self.n_contact))

    # ----------------------------------------------------------------- derived
    @property
    def omega_n(self) -> float:
        """LRA natural angular frequency 2 pi f_n. [rad/s]"""
        return 2 * math.pi * self.f_n

    @property
    def k1(self) -> float:
        """LRA spring constant K1 = omega_n^2 M1. [N/m]"""
        return self.omega_n**2 * self.m1

    @property
    def b1(self) -> float:
        """LRA damping coefficient B1 = 2 zeta sqrt(K1 M1). [N s/m]"""
        return 2 * self.zeta * math.sqrt(self.k1 * self.m1)

    @property
    def k2(self) -> float:
        """Skin spring constant of all contacts, K2 = n_contact K_skin. [N/m]"""
        return self.n_contact * self.k_skin

    @property
    def b3(self) -> float:
        """Skin damping of all contacts, B3 = n_contact B_sk. [N s/m]"""
        return self.n_contact * self.b_skin

    @property
    def m3(self) -> float:
        """Skin mass of all contacts, M3 = n_contact M_sk. [kg]"""
        return self.n_contact * self.m_skin

    # ----------------------------------------------------------------- helpers
    def replace(self, **changes) -> "LRAParameters":
        """Return a copy with some fields changed (validated again).

        Raises
        ------
        ValueError
            If a name is not a field, or a new value is invalid.
        """
        unknown = sorted(set(changes) - {f.name for f in dataclasses.fields(self)})
        if unknown:
            raise ValueError(
                f"unknown parameter {unknown[0]!r}; known: {', '.join(self.field_names())}")
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_overrides(cls, items) -> "LRAParameters":
        """The draft's parameters with ``NAME=VALUE`` strings applied (SI units).

        Raises
        ------
        ValueError
            For a malformed item, an unknown name, or an invalid value.

        Examples
        --------
        >>> LRAParameters.from_overrides(["n_contact=2", "m2=0.18"]).k2
        600.0
        """
        changes = {}
        for item in items or ():
            name, sep, text = str(item).partition("=")
            name = name.strip()
            if not sep or not name:
                raise ValueError(f"expected NAME=VALUE, got {item!r}")
            if name not in cls.field_names():
                raise ValueError(f"unknown parameter {name!r}; known: "
                                 f"{', '.join(cls.field_names())}")
            try:
                value = float(text)
            except ValueError:
                raise ValueError(f"{name}: {text!r} is not a number") from None
            if name == "n_contact":
                if not value.is_integer():
                    raise ValueError(f"n_contact must be an integer >= 1, got {text!r}")
                value = int(value)
            changes[name] = value
        return cls(**changes)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """Names of the stored fields, in declaration order."""
        return tuple(f.name for f in dataclasses.fields(cls))

    def differences(self, other: "LRAParameters | None" = None) -> dict[str, tuple]:
        """Fields whose values differ from ``other`` (default: the draft's).

        Returns
        -------
        dict
            ``{name: (value_here, value_there)}`` for every differing field.
        """
        other = LRAParameters() if other is None else other
        return {name: (getattr(self, name), getattr(other, name))
                for name in self.field_names()
                if getattr(self, name) != getattr(other, name)}

    def as_dict(self, derived: bool = False) -> dict[str, float]:
        """The fields as a dict; with ``derived=True`` also K1, B1, K2, B3, M3."""
        out = dataclasses.asdict(self)
        if derived:
            out.update(omega_n=self.omega_n, k1=self.k1, b1=self.b1,
                       k2=self.k2, b3=self.b3, m3=self.m3)
        return out
