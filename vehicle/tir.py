"""Reader for TNO / ADAMS tyre property files (``.tir``, MF 5.2 / PAC2002 / MF 6.1).

A ``.tir`` file is a set of ``[SECTION]`` blocks of ``KEY = value $comment`` lines.
:func:`read_tir` keeps the numeric keys the Magic Formula in :mod:`vehicle.tyre` uses
and reports every other key in ``ignored_keys`` (camber terms, aligning moment,
contact model, shape table ...), so nothing is dropped silently.  Combined-slip
coefficients that a file does not carry (PAC2002 files often do not) are taken
from ``params/mf_combined_defaults.yaml`` and listed in ``defaulted_keys``.

Which Magic Formula a file was fitted for is its ``[MODEL]`` key ``PROPERTY_FILE_FORMAT``
(TNO's own files say ``'MF-TYRE'`` and give the version in ``FITTYP``).  dehb evaluates the
MF 5.2 / PAC2002 equations at zero camber (:mod:`vehicle.tyre`), so:

==========================  =================================================================
format                      read as
==========================  =================================================================
PAC2002, MF_05, MF_52       as they are, silently: the MF 5.x family, whose pure- and
(FITTYP 5, 6, 52)           combined-slip equations at zero camber are the ones dehb uses
MF_61, MF_62                with a one-line note on stderr: MF 6.1 / 6.2 add inflation-
(FITTYP 61, 62)             pressure terms (PPX*, PPY*, ... which vanish at the nominal
                            pressure NOMPRES) and a few others (camber, turn slip, the
                            speed-dependent free radius); at zero camber and NOMPRES their
                            Fx and Fy are MF 5.2's with PKY4 (read) in Ky.  The pressure
                            terms are not applied: the forces are those at NOMPRES, whatever
                            the file's INFLPRES (the note says when the two differ)
no PROPERTY_FILE_FORMAT     as PAC2002, with a note: hand-written and trimmed files drop the
(nor FITTYP)                [MODEL] section, and every coefficient is range-checked anyway;
                            refusing them would block files that read correctly
anything else (PAC89,       refused (exit 2, naming the file and PROPERTY_FILE_FORMAT): those
PAC94, PAC_MC, a typo)      use other coefficient sets or equations (PAC94's B1..B13,
                            PAC_MC's motorcycle camber), which read as PAC2002 would give
                            silently wrong forces
==========================  =================================================================

Example
-------
>>> from vehicle.tir import read_tir
>>> from vehicle.parameters import SEDAN_TIR
>>> tyre = read_tir(SEDAN_TIR)
>>> tyre.coeffs["PDX1"], tyre.coeffs["LFZO"]
(1.1739, 0.81)
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from dehb_io import (
    InputError,
    check_keys,
    note,
    read_text,
    read_yaml,
    require_mapping,
    require_number,
    shown,
)

PARAMS_DIR = Path(__file__).resolve().parent / "params"

# Coefficients of the pure- and combined-slip Magic Formula at zero camber, plus the
# relaxation-length terms.  Missing pure-slip keys take the neutral value below
# (0 for shifts and variations, 1 for scaling factors) as the TNO model does.
MF_REQUIRED = ("FNOMIN", "UNLOADED_RADIUS", "PCX1", "PDX1", "PKX1", "PCY1", "PDY1", "PKY1",
               "PKY2")
MF_NEUTRAL_ZERO = (
    "PDX2", "PEX1", "PEX2", "PEX3", "PEX4", "PKX2", "PKX3", "PHX1", "PHX2", "PVX1", "PVX2",
    "PDY2", "PEY1", "PEY2", "PEY3", "PHY1", "PHY2", "PVY1", "PVY2",
    "PTX1", "PTX2", "PTX3", "PTY1", "PTY2",
    "LMUV",  # the one TNO scaling factor whose neutral value is 0: no speed decay of friction
)
# MF 6.1 generalises the 2 in Ky's sin(2 atan(...)) to PKY4; MF 5.2 files omit it.
# LONGVL is the reference speed V0 of the LMUV term (m/s; 16.6 in the shipped Sedan file,
# which is also the default here).
MF_NONZERO_DEFAULTS = {"PKY4": 2.0, "LONGVL": 16.6}
MF_SCALING = ("LFZO", "LCX", "LMUX", "LEX", "LKX", "LHX", "LVX", "LCY", "LMUY", "LEY", "LKY",
              "LHY", "LVY", "LXAL", "LYKA", "LVYKA", "LSGKP", "LSGAL")
MF_COMBINED = ("RBX1", "RBX2", "RCX1", "REX1", "REX2", "RHX1",
               "RBY1", "RBY2", "RBY3", "RCY1", "REY1", "REY2", "RHY1", "RHY2",
               "RVY1", "RVY2", "RVY4", "RVY5", "RVY6")
MF_KEYS = MF_REQUIRED + MF_NEUTRAL_ZERO + MF_SCALING + MF_COMBINED + tuple(MF_NONZERO_DEFAULTS)

#: optional keys kept beside the coefficients: the car's tyre geometry
GEOMETRY_KEYS = ("VERTICAL_STIFFNESS", "WIDTH", "BREFF", "DREFF", "FREFF")

#: PROPERTY_FILE_FORMAT (upper case, without ``_ - . `` and blanks) -> the Magic Formula
#: family dehb reads it as (module docstring): "5" silently, "6" with a note
TIR_FORMATS = {"PAC2002": "5", "MF05": "5", "MF52": "5", "MF61": "6", "MF62": "6"}
#: TNO's FITTYP (with PROPERTY_FILE_FORMAT 'MF-TYRE' or none) -> the same families:
#: 5 and 6 are MF-Tyre 5.0 / 5.2, 52 MF 5.2, 61 and 62 MF 6.1 / 6.2
TIR_FITTYP = {5: "5", 6: "5", 52: "5", 61: "6", 62: "6"}
#: the keys read for the format decision and its note (not model coefficients)
_FORMAT_KEYS = ("PROPERTY_FILE_FORMAT", "FITTYP", "INFLPRES", "NOMPRES")

_LINE = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*?)\s*$")

# The [UNITS] a file may declare: dehb reads SI files only (a file in mm and N would pass
# every number check below with values 1000 times off, or fail them confusingly).
_SI_UNITS = {"LENGTH": {"meter", "metre", "m"}, "FORCE": {"newton", "n"},
             "ANGLE": {"radian", "radians", "rad"}, "MASS": {"kg", "kilogram"},
             "TIME": {"second", "seconds", "s", "sec"}}

# Physical range of each coefficient, (lowest, highest, why).  Real passenger-car files
# for reference: the shipped Sedan PAC2002 (245/40 R18) and Pacejka's 205/60 R15 book tyre
# (MFeval defaults, REFERENCES.md).  Keys not listed are bounded by |x| <= 100 (any value
# beyond is a typo: no real coefficient comes near it).
TIR_RANGES: dict[str, tuple[float, float, str]] = {
    "FNOMIN": (1000.0, 20000.0, "nominal load: passenger-car tyres 3.5-8 kN (Sedan 4850 N, "
               "book 4000 N); a factor of ~3 either way covers a city car to a light truck"),
    "UNLOADED_RADIUS": (0.2, 0.6, "13-inch city-car tyre r0 ~0.27 m to a 22-inch SUV "
                        "~0.40 m, with margin"),
    "FZMIN": (0.0, 20000.0, "lowest load of the fit: >= 0"),
    "FZMAX": (100.0, 100000.0, "highest load of the fit (Sedan 10125 N = 2.1 FNOMIN)"),
    "LFZO": (0.2, 5.0, "scaling factor of the nominal load, 1 by default (Sedan 0.81)"),
    "PCX1": (1.0, 2.0, "shape factor C: 1 < C < 2 gives a curve with a peak that falls to "
             "a sliding value (Pacejka 2012, 4.3.2); Sedan 1.64, book 1.6"),
    "PDX1": (0.1, 3.0, "peak friction mu_x at FNOMIN: road tyres 0.8-1.3, slicks ~1.8; at 0 "
             "the tyre has no grip"),
    "PDX2": (-1.0, 1.0, "load dependence of mu_x per dfz (Sedan -0.164, book -0.1)"),
    "PEX1": (-1.0, 1.0, "curvature E at FNOMIN: E <= 1 or the curve folds back (Pacejka "
             "2012, 4.3.2); Sedan 0.464"),
    "PEX2": (-10.0, 10.0, "load dependence of E (Sedan 0.25)"),
    "PEX3": (-10.0, 10.0, "load dependence of E, quadratic (Sedan 0.068)"),
    "PEX4": (-1.0, 1.0, "asymmetry of E: the factor 1 - PEX4 sgn(kappa) must stay >= 0"),
    "PKX1": (1.0, 100.0, "slip stiffness Kx/Fz at FNOMIN: car tyres 15-30 (Sedan 22.3, "
             "book 16)"),
    "PKX2": (-50.0, 50.0, "load dependence of Kx/Fz (Sedan 0.49)"),
    "PKX3": (-5.0, 5.0, "exponential load dependence of Kx/Fz (Sedan 0.21)"),
    "PHX1": (-0.1, 0.1, "horizontal shift in slip: real files ~1e-3; 0.1 would be a tyre "
             "braking at 10 % slip with the wheel rolling free"),
    "PHX2": (-0.1, 0.1, "load dependence of the horizontal shift"),
    "PVX1": (-0.2, 0.2, "vertical shift Fx/Fz at zero slip: real files ~1e-5"),
    "PVX2": (-0.2, 0.2, "load dependence of the vertical shift"),
    "PCY1": (1.0, 2.0, "lateral shape factor: as PCX1 (Sedan 1.35, book 1.3)"),
    "PDY1": (0.1, 3.0, "peak lateral friction mu_y at FNOMIN: as PDX1 (Sedan 1.05)"),
    "PDY2": (-1.0, 1.0, "load dependence of mu_y (Sedan -0.18)"),
    "PEY1": (-10.0, 1.0, "lateral curvature at FNOMIN: E <= 1 (Sedan -0.0075)"),
    "PEY2": (-10.0, 10.0, "load dependence of the lateral E"),
    "PEY3": (-50.0, 50.0, "asymmetry of the lateral E (Sedan -9.99)"),
    "PKY1": (-100.0, -1.0, "peak cornering stiffness Ky/Fz0: car tyres -10 to -25 (Sedan "
             "-21.9, book -15); TNO sign: negative, so that Fy opposes the slip angle"),
    "PKY2": (0.5, 10.0, "load of the Ky peak in FNOMIN (Sedan 2.0, book 1.7)"),
    "PKY4": (1.0, 3.0, "MF 6.1's curvature of Ky(Fz); 2 in MF 5.2"),
    "PHY1": (-0.1, 0.1, "lateral horizontal shift (Sedan 0.0027)"),
    "PHY2": (-0.1, 0.1, "its load dependence"),
    "PVY1": (-0.2, 0.2, "lateral vertical shift Fy/Fz (Sedan 0.037)"),
    "PVY2": (-0.2, 0.2, "its load dependence"),
    "PTX1": (0.01, 10.0, "longitudinal relaxation length at FNOMIN in r0 (Sedan 2.37)"),
    "PTX2": (-10.0, 10.0, "its load dependence"),
    "PTX3": (-10.0, 10.0, "its exponential load dependence"),
    "PTY1": (0.01, 10.0, "peak lateral relaxation length in r0 (Sedan 2.14)"),
    "PTY2": (0.1, 10.0, "load of that peak in FNOMIN (Sedan 1.98)"),
    "RCX1": (0.1, 2.0, "shape factor of the combined-slip weighting (book 1.0)"),
    "RCY1": (0.1, 2.0, "shape factor of the combined-slip weighting (book 1.06)"),
    # the weighting stiffnesses enter through cos(atan(.)) and cos(C atan(B x)): their
    # sign does not matter (MF 6.1 files carry RBX2 < 0: book -10.77, SUV PAC2002 -8.26)
    "RBX1": (-100.0, 100.0, "combined-slip weighting stiffness (book 12.35, MFeval 8.3)"),
    "RBX2": (-100.0, 100.0, "combined-slip weighting stiffness (book -10.77, MFeval 5.0)"),
    "RBY1": (-100.0, 100.0, "combined-slip weighting stiffness (book 10.6)"),
    "RBY2": (-100.0, 100.0, "combined-slip weighting stiffness (book 7.8)"),
    "RBY3": (-1.0, 1.0, "slip-angle shift of that weighting, rad"),
    "RHX1": (-0.1, 0.1, "horizontal shift of the weighting"),
    "RHY1": (-0.1, 0.1, "horizontal shift of the weighting"),
    "RHY2": (-0.1, 0.1, "its load dependence"),
    "REX1": (-10.0, 10.0, "weighting curvature; the kernels clip the E it makes to 1 "
             "(SUV PAC2002 1.64)"),
    "REY1": (-10.0, 10.0, "weighting curvature; the kernels clip the E it makes to 1"),
    "LMUV": (0.0, 2.0, "friction decay with slip speed, mu / (1 + LMUV Vs / LONGVL): "
             "0 = none, ~0.15-0.3 on dry asphalt"),
    "LONGVL": (1.0, 100.0, "reference speed of the fit, m/s (Sedan 16.6)"),
    "VERTICAL_STIFFNESS": (1e5, 1e6, "car tyres 150-400 kN/m, van tyres to ~600 kN/m "
                           "(Sedan 280835)"),
    "WIDTH": (0.1, 0.5, "section width: 145-335 mm tyres"),
    "BREFF": (0.0, 50.0, "effective rolling radius, Pacejka 2012 A3 (Sedan 8.4)"),
    "DREFF": (0.0, 5.0, "effective rolling radius, Pacejka 2012 A3 (Sedan 0.27)"),
    "FREFF": (0.0, 5.0, "effective rolling radius, Pacejka 2012 A3 (Sedan 0.07)"),
}
# TNO scaling factors: 1 is the file's own tyre; 0 removes the effect (allowed for the
# shifts and curvatures); a factor above 10 is not a scaling of a real tyre.  The ones
# that carry the friction, the stiffness, the shape or a relaxation length must be > 0.
_SCALING_POSITIVE = ("LMUX", "LMUY", "LKX", "LKY", "LCX", "LCY", "LSGKP", "LSGAL", "LXAL",
                     "LYKA")
for _k in MF_SCALING:
    if _k != "LFZO":
        TIR_RANGES.setdefault(_k, (1e-3 if _k in _SCALING_POSITIVE else 0.0, 10.0,
                                   "TNO scaling factor, 1 for the file's own tyre"
                                   + ("; > 0 (at 0 the tyre loses that property)"
                                      if _k in _SCALING_POSITIVE else "")))
_DEFAULT_BOUND = 100.0
#: loads at which the derived friction, stiffness and curvature are checked, in FNOMIN,
#: when the file gives no FZMIN / FZMAX; and the highest peak friction a road tyre has
MU_PEAK_MAX = 3.0
_FZ_RANGE_DEFAULT = (0.05, 2.5)


@dataclass
class TyreParams:
    """A tyre force model and its coefficients (SI units, TNO names for the MF).

    Attributes
    ----------
    model : str
        ``"mf"`` (Magic Formula, :func:`vehicle.tyre.mf_forces`) or ``"dugoff"``.
    coeffs : dict
        Coefficient name -> float.
    source : str
        The file the values came from.
    ignored_keys : list of str
        Keys present in the file that the model does not use.
    defaulted_keys : list of str
        Keys the model uses that the file lacked, with the value actually used.
    fz_range : tuple of float
        Loads [N] the tyre's data are valid for: the file's FZMIN / FZMAX, else
        0.05-2.5 FNOMIN.
    """

    model: str
    coeffs: dict[str, float]
    source: str
    ignored_keys: list[str] = field(default_factory=list)
    defaulted_keys: list[str] = field(default_factory=list)
    fz_range: tuple[float, float] | None = None

    def __post_init__(self):
        if self.fz_range is None and "FNOMIN" in self.coeffs:
            f = self.coeffs["FNOMIN"]
            self.fz_range = (_FZ_RANGE_DEFAULT[0] * f, _FZ_RANGE_DEFAULT[1] * f)


# TNO scaling factors a user may set on top of a tyre set (:func:`with_scaling`), with
# their neutral values; LONGVL is not a scaling factor but the reference speed of LMUV.
SCALING_NEUTRAL = {"LMUV": 0.0, "LSGKP": 1.0, "LSGAL": 1.0, "LONGVL": 16.6}


def with_scaling(tyre: TyreParams, **factors: float) -> TyreParams:
    """A copy of ``tyre`` with TNO scaling factors set (the original is not changed).

    Parameters
    ----------
    tyre : TyreParams
        Magic Formula or Dugoff set.
    **factors : float
        Any of ``LMUV`` (sliding friction falls with slip speed,
        ``mu / (1 + LMUV Vs / LONGVL)``, Pacejka 2012 eq. 4.E7; >= 0, neutral 0),
        ``LSGKP`` / ``LSGAL`` (longitudinal / lateral relaxation length, > 0,
        neutral 1) and ``LONGVL`` (the reference speed V0 of LMUV, m/s, > 0).
        Each *replaces* the set's value; to scale the file's own relaxation
        length multiply by ``tyre.coeffs["LSGKP"]`` yourself.  The same factors
        act in the Magic Formula and the Dugoff model.

    Examples
    --------
    >>> from vehicle.parameters import default_tyre
    >>> t = with_scaling(default_tyre("mf"), LMUV=0.15, LSGKP=0.3)
    >>> t.coeffs["LMUV"], t.coeffs["LSGKP"], default_tyre("mf").coeffs["LMUV"]
    (0.15, 0.3, 0.0)
    """
    coeffs = dict(tyre.coeffs)
    for k, v in factors.items():
        if k not in SCALING_NEUTRAL:
            raise TypeError(f"with_scaling: unknown factor {k!r} (one of "
                            f"{', '.join(SCALING_NEUTRAL)})")
        v = float(v)
        if not math.isfinite(v) or v < 0.0 or (v == 0.0 and k != "LMUV"):
            raise ValueError(f"with_scaling: {k} = {v!r} must be finite and "
                             f"{'>= 0' if k == 'LMUV' else '> 0'}")
        coeffs[k] = v
    return replace(tyre, coeffs=coeffs, ignored_keys=list(tyre.ignored_keys),
                   defaulted_keys=list(tyre.defaulted_keys))


def _value_text(text: str) -> str:
    """The value of a ``KEY = value $comment`` line's right-hand side, without its comment."""
    return text.split("$", 1)[0].strip()


def _text_value(text: str) -> str:
    """A text value (``'MF_05'``, ``PAC2002``): without its comment and its quotes."""
    return _value_text(text).strip("'\"").strip()


def _parse_value(text: str):
    text = _value_text(text)
    if text.startswith("'") or text.startswith('"'):
        return text.strip("'\"")
    return float(text)


def _check_ranges(coeffs: dict[str, float], src, given: set[str]) -> None:
    for key, v in coeffs.items():
        lo, hi, why = TIR_RANGES.get(key, (-_DEFAULT_BOUND, _DEFAULT_BOUND, "no real "
                                           "coefficient comes near this"))
        if not lo <= v <= hi:
            origin = "" if key in given else " (default value)"
            raise InputError(src, key, f"{shown(v)}{origin} is outside {lo:g} .. {hi:g}: "
                             f"{why}")


def _check_derived(c: dict[str, float], src, fz_range) -> None:
    """The Magic Formula's peak friction, slip stiffness, curvature and relaxation length
    over the tyre's load range: each coefficient in range can still combine into nonsense
    (a friction that turns negative at FZMAX)."""
    fz0 = c["FNOMIN"] * c["LFZO"]
    lo, hi = fz_range
    for fz in (lo, 0.5 * (lo + hi), hi, c["FNOMIN"]):
        dfz = (fz - fz0) / fz0
        at = f"at Fz = {fz:.0f} N"
        for axis, d1, d2, lmu in (("x", "PDX1", "PDX2", "LMUX"), ("y", "PDY1", "PDY2", "LMUY")):
            mu = (c[d1] + c[d2] * dfz) * c[lmu]
            if not 0.05 <= mu <= MU_PEAK_MAX:
                raise InputError(src, d2, f"peak friction mu_{axis} = ({d1} + {d2} dfz) "
                                 f"{lmu} = {mu:.3g} {at}; a road tyre has 0.05 .. "
                                 f"{MU_PEAK_MAX:g}")
        kx = (c["PKX1"] + c["PKX2"] * dfz) * math.exp(c["PKX3"] * dfz) * c["LKX"]
        if kx <= 0:
            raise InputError(src, "PKX2", f"slip stiffness Kx/Fz = {kx:.3g} {at}: must be > 0")
        if c["PTX1"] + c["PTX2"] * dfz <= 0:
            raise InputError(src, "PTX2", f"longitudinal relaxation length <= 0 {at}")
    # Curvature: E <= 1 at the nominal load (both slip signs).  Elsewhere the kernels clip
    # E to 1 (vehicle/tyre.py), which real fits need: the Sedan file reaches 1.03 at FZMAX.
    dfz = (c["FNOMIN"] - fz0) / fz0
    for sgn in (-1.0, 1.0):
        ex = ((c["PEX1"] + c["PEX2"] * dfz + c["PEX3"] * dfz * dfz)
              * (1.0 - c["PEX4"] * sgn) * c["LEX"])
        ey = (c["PEY1"] + c["PEY2"] * dfz) * (1.0 - c["PEY3"] * sgn) * c["LEY"]
        for name, e in (("PEX1", ex), ("PEY1", ey)):
            if e > 1.0 + 1e-9:
                raise InputError(src, name, f"curvature E = {e:.3g} at FNOMIN: the Magic "
                                 "Formula needs E <= 1 (the curve folds back above)")


def read_tir(path) -> TyreParams:
    """Read a ``.tir`` file into a Magic Formula :class:`TyreParams`.

    Parameters
    ----------
    path : path-like
        The ``.tir`` file.

    Returns
    -------
    TyreParams
        ``model == "mf"``; ``ignored_keys`` lists every key not used by
        :mod:`vehicle.tyre`, ``defaulted_keys`` every used key the file lacked.

    Raises
    ------
    InputError
        Missing, unreadable or oversized file; a line that is not ``KEY = value``
        (reported by number, never quoted: the file may be a symlink to anything); a
        key given twice in a section (keys are case-insensitive: ``PDX1`` and ``pdx1``
        are the same key) or a used key in two sections; [UNITS] other than SI; a
        non-numeric value of a used key; a missing required key; a coefficient outside
        :data:`TIR_RANGES`, or a peak friction, slip stiffness, curvature or relaxation
        length that leaves its physical range anywhere in the tyre's load range.
    """
    p = Path(path)
    text = read_text(p)
    raw: dict[str, str] = {}
    where: dict[tuple[str, str], int] = {}       # (section, KEY) -> line
    used_in: dict[str, tuple[str, int]] = {}     # KEY -> (section, line), used keys only
    meta: dict[str, tuple[str, str]] = {}        # format keys -> (value text, key as spelt)
    section, in_table = "", False
    for n, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if not s or s[0] in "$!":
            continue
        if s.startswith("["):
            section = s.split("]", 1)[0].lstrip("[").strip().upper()
            in_table = section == "SHAPE"
            continue
        if in_table or s.startswith("{"):
            continue  # the [SHAPE] table carries numbers without keys
        m = _LINE.match(s)
        if m is None:
            raise InputError(p, f"line {n}", "expected KEY = value (is this a .tir file?)")
        key = m.group(1).upper()
        if (section, key) in where:
            raise InputError(p, m.group(1), f"duplicate key in [{shown(section, False)}] "
                             f"(line {where[section, key]} and line {n}; .tir keys are "
                             "case-insensitive); give each key once")
        where[section, key] = n
        if key in _FORMAT_KEYS:
            meta.setdefault(key, (m.group(2), m.group(1)))
        if key in MF_KEYS or key in ("FZMIN", "FZMAX") or key in GEOMETRY_KEYS:
            if key in used_in:
                raise InputError(p, m.group(1), f"given in two sections ([{used_in[key][0]}] "
                                 f"line {used_in[key][1]} and [{section}] line {n})")
            used_in[key] = (section, n)
            raw[key] = m.group(2)
        elif section == "UNITS" and key in _SI_UNITS:
            unit = _text_value(m.group(2)).lower()
            if unit not in _SI_UNITS[key]:
                raise InputError(p, f"UNITS.{key}", f"{shown(unit)} is not supported: dehb "
                                 f"reads SI .tir files ({sorted(_SI_UNITS[key])[0]})")
            raw.setdefault(key, "")
        else:
            raw.setdefault(key, "")
    if not raw:
        raise InputError(p, None, "no KEY = value lines: not a .tir file")
    format_note = _format_note(meta, p)

    coeffs: dict[str, float] = {}
    for key in (*MF_KEYS, "FZMIN", "FZMAX"):
        if key not in raw or key not in used_in:
            continue
        try:
            v = _parse_value(raw[key])
        except ValueError:
            raise InputError(p, key, f"not a number: {shown(_value_text(raw[key]))}"
                             ) from None
        if not isinstance(v, float) or not math.isfinite(v):
            raise InputError(p, key, f"expected a finite number, got {shown(v)}")
        coeffs[key] = v
    for key in MF_REQUIRED:
        if key not in coeffs:
            raise InputError(p, key, "missing required key")
    given = set(coeffs)

    defaulted: list[str] = []
    combined = load_combined_defaults()
    for key in MF_NEUTRAL_ZERO + MF_SCALING + MF_COMBINED + tuple(MF_NONZERO_DEFAULTS):
        if key in coeffs:
            continue
        if key in combined:
            coeffs[key] = combined[key]
        elif key in MF_NONZERO_DEFAULTS:
            coeffs[key] = MF_NONZERO_DEFAULTS[key]
        else:
            coeffs[key] = 1.0 if key in MF_SCALING else 0.0
        defaulted.append(f"{key}={coeffs[key]:g}")
    # geometry the car takes unless its vehicle file overrides it (chassis.tyre_geometry)
    for key in GEOMETRY_KEYS:
        if key in raw and key in used_in:
            try:
                coeffs[key] = float(_parse_value(raw[key]))
            except ValueError:
                raise InputError(p, key, f"not a number: {shown(_value_text(raw[key]))}"
                                 ) from None
    _check_ranges(coeffs, p, given | set(GEOMETRY_KEYS))
    fnom = coeffs["FNOMIN"]
    fz_lo = coeffs.pop("FZMIN", _FZ_RANGE_DEFAULT[0] * fnom)
    fz_hi = coeffs.pop("FZMAX", _FZ_RANGE_DEFAULT[1] * fnom)
    if not fz_lo < fnom < fz_hi:
        raise InputError(p, "FZMAX" if fz_hi <= fnom else "FZMIN",
                         f"the load range FZMIN .. FZMAX = {fz_lo:g} .. {fz_hi:g} N must "
                         f"contain FNOMIN = {fnom:g} N")
    if fz_hi > 10 * fnom:
        raise InputError(p, "FZMAX", f"{fz_hi:g} N is more than 10 FNOMIN: no fit holds there")
    _check_derived(coeffs, p, (fz_lo, fz_hi))
    ignored = sorted(k for k in raw if k not in MF_KEYS and k not in ("FZMIN", "FZMAX")
                     and k not in GEOMETRY_KEYS)
    if format_note is not None:          # only for a file that is used: errors come first
        note(p, *format_note)
    return TyreParams("mf", coeffs, str(p), ignored, defaulted, (fz_lo, fz_hi))


def _format_note(meta: dict[str, tuple[str, str]], src) -> tuple[str, str] | None:
    """The Magic Formula family of a ``.tir`` from its PROPERTY_FILE_FORMAT (or FITTYP):
    None for the MF 5.x family dehb reads as it is, ``(key, note)`` for one read with a
    simplification (module docstring); an unknown format raises :class:`InputError`."""
    fmt = _text_value(meta["PROPERTY_FILE_FORMAT"][0]) if "PROPERTY_FILE_FORMAT" in meta else None
    norm = re.sub(r"[\s_.\-]", "", fmt or "").upper()
    key = "PROPERTY_FILE_FORMAT"
    if fmt is None or norm == "MFTYRE":
        if "FITTYP" in meta:
            key = meta["FITTYP"][1]
            text = _text_value(meta["FITTYP"][0])
            try:
                fittyp = float(text)
            except ValueError:
                fittyp = None
            # inf and nan have no int(): not a version either
            family = TIR_FITTYP.get(int(fittyp)) if fittyp is not None and \
                math.isfinite(fittyp) and fittyp == int(fittyp) else None
            if family is None:
                raise InputError(src, key, f"{shown(text)} is not a Magic Formula version "
                                 "dehb reads (5, 6, 52: MF 5.x; 61, 62: MF 6.x)")
            what = str(int(fittyp))
        elif fmt is None:
            return key, ("missing: read as PAC2002 (MF 5.2), the equations dehb has; "
                         "give PROPERTY_FILE_FORMAT = 'PAC2002' in [MODEL] to say so")
        else:
            return key, (f"{shown(fmt)} without FITTYP: read as PAC2002 (MF 5.2), the "
                         "equations dehb has")
    else:
        family = TIR_FORMATS.get(norm)
        if family is None:
            raise InputError(src, meta["PROPERTY_FILE_FORMAT"][1],
                             f"{shown(fmt)} is not a Magic Formula dehb reads: PAC2002, "
                             "MF_05 or MF_52 (the MF 5.2 family, read as they are), MF_61 or "
                             "MF_62 (read at zero camber and the nominal pressure); another "
                             "format's coefficients would give wrong forces")
        what = fmt
    if family == "5":
        return None
    message = (f"{shown(what, quote=False)} (MF 6.x) read with the MF 5.2 / PAC2002 "
               "equations, which it reduces to at zero camber and the nominal pressure: "
               "the inflation-pressure terms and the other 6.x-only terms are not modelled")
    pressures = {}
    for k in ("INFLPRES", "NOMPRES"):
        try:
            pressures[k] = float(_text_value(meta[k][0]))
        except (KeyError, ValueError):
            pass
    if len(pressures) == 2 and pressures["NOMPRES"] > 0 and not math.isclose(
            pressures["INFLPRES"], pressures["NOMPRES"], rel_tol=0.01):
        message += (f"; the file's INFLPRES {pressures['INFLPRES']:g} Pa is not its NOMPRES "
                    f"{pressures['NOMPRES']:g} Pa: the forces are those at NOMPRES")
    return key, message


def peak_friction(tyre: TyreParams, fz):
    """The tyre's peak longitudinal friction coefficient at load ``fz`` [N] on a road of
    friction 1: ``(PDX1 + PDX2 dfz) LMUX`` for the Magic Formula (Pacejka 2012, 4.3.2; the
    peak of ``D sin(C atan(...))`` with ``C > 1`` is ``D``), ``mu`` for Dugoff.  Works on
    numbers and numpy arrays."""
    c = tyre.coeffs
    if tyre.model == "dugoff":
        return c["mu"] + 0.0 * fz
    fz0 = c["FNOMIN"] * c["LFZO"]
    return (c["PDX1"] + c["PDX2"] * (fz - fz0) / fz0) * c["LMUX"]


def load_combined_defaults() -> dict[str, float]:
    """Combined-slip coefficients used when a ``.tir`` file lacks them (with sources)."""
    src = PARAMS_DIR / "mf_combined_defaults.yaml"
    data = require_mapping(read_yaml(src), src)
    out = {}
    for k, v in data.items():
        if k not in MF_COMBINED:
            raise InputError(src, k, "not a combined-slip coefficient")
        out[k] = require_number(v, src, k)
    return out


DUGOFF_KEYS = ("model", "FNOMIN", "UNLOADED_RADIUS", "mu", "cx_per_fz", "calpha_per_fz_per_rad",
               "sigma_kappa_m", "sigma_alpha_m", "source", *GEOMETRY_KEYS)


# Dugoff set: (lowest, highest, why) per key, units in the key or SI
DUGOFF_RANGES: dict[str, tuple[float, float, str]] = {
    "FNOMIN": TIR_RANGES["FNOMIN"],
    "UNLOADED_RADIUS": TIR_RANGES["UNLOADED_RADIUS"],
    "mu": (0.05, MU_PEAK_MAX, "the tyre's peak friction on the reference road (dry asphalt "
           "~1.0; the road's own friction is the scenario's mu)"),
    "cx_per_fz": (1.0, 100.0, "longitudinal slip stiffness per load, as PKX1 (15-30)"),
    "calpha_per_fz_per_rad": (1.0, 100.0, "cornering stiffness per load, as |Ky|/Fz (10-25)"),
    "sigma_kappa_m": (0.01, 2.0, "longitudinal relaxation length: car tyres 0.04-1 m"),
    "sigma_alpha_m": (0.01, 2.0, "lateral relaxation length: car tyres 0.2-1 m"),
}


def read_dugoff(path) -> TyreParams:
    """Read a Dugoff tyre set (YAML; keys in :data:`DUGOFF_KEYS`, ``model: dugoff``; each
    value inside :data:`DUGOFF_RANGES`)."""
    p = Path(path)
    data = require_mapping(read_yaml(p), p)
    check_keys(data, DUGOFF_KEYS, p, required=DUGOFF_KEYS[:DUGOFF_KEYS.index("source")])
    if data["model"] != "dugoff":
        raise InputError(p, "model", f"expected 'dugoff', got {shown(data['model'])}")
    coeffs = {}
    for k in DUGOFF_KEYS[1:]:
        if k == "source" or k not in data:
            continue
        lo, hi, why = DUGOFF_RANGES.get(k) or TIR_RANGES[k]
        v = require_number(data[k], p, k)
        if not lo <= v <= hi:
            raise InputError(p, k, f"{shown(v)} is outside {lo:g} .. {hi:g}: {why}")
        coeffs[k] = v
    if not isinstance(data.get("source", ""), str):
        raise InputError(p, "source", "expected a string")
    return TyreParams("dugoff", coeffs, str(p))


def load_tyre(path) -> TyreParams:
    """Read a tyre set by file suffix: ``.tir`` (Magic Formula) or ``.yaml`` (Dugoff)."""
    suffix = Path(path).suffix.lower()
    if suffix == ".tir":
        return read_tir(path)
    if suffix in (".yaml", ".yml"):
        return read_dugoff(path)
    raise InputError(path, None, "a tyre file must be .tir (Magic Formula) or .yaml (Dugoff)")
