"""Pure-slip curves of a tyre set at one load and their peaks (what ``dehb tyre`` prints
and plots).  TNO/ISO-W signs: kappa < 0 braking, Fy < 0 for alpha > 0."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dehb_io import InputError, atomic_savefig, atomic_write_text, json_text, one_set
from vehicle.tir import TyreParams, load_tyre
from vehicle.tyre import pure_slip_curves

CONVENTION = "TNO/ISO-W: kappa < 0 braking, Fy < 0 for alpha > 0"


def curve_summary(c: dict) -> dict:
    """Peak forces of the curves and the slips where they occur."""
    k, fx, a, fy = c["kappa"], c["Fx_N"], c["alpha_rad"], c["Fy_N"]
    ib, idr = int(np.argmin(fx)), int(np.argmax(fx))
    iyn, iyp = int(np.argmin(fy)), int(np.argmax(fy))
    return {"peak_braking_Fx_N": float(fx[ib]), "kappa_at_peak_braking": float(k[ib]),
            "peak_driving_Fx_N": float(fx[idr]), "kappa_at_peak_driving": float(k[idr]),
            "Fx_locked_N": float(fx[0]),
            "min_Fy_N": float(fy[iyn]), "alpha_at_min_Fy_rad": float(a[iyn]),
            "max_Fy_N": float(fy[iyp]), "alpha_at_max_Fy_rad": float(a[iyp])}


def tyre_curves(path, fz: float, key: str = "fz") -> tuple[TyreParams, dict, dict]:
    """``(tyre, curves, summary)`` of a tyre at vertical load ``fz`` [N], zero camber, road
    friction 1.  ``path`` is what ``dehb tyre`` takes: a shipped tyre set's name
    (``sedan_pac2002``, ``dugoff_dry_asphalt``) or a ``.tir`` / Dugoff ``.yaml`` path
    (:func:`vehicle.parameters.resolve_tyre`).  A load that is not a finite number inside
    the tyre's range raises :class:`~dehb_io.InputError` at ``key`` (the caller's name for
    the load)."""
    from vehicle.parameters import resolve_tyre, tyre_file

    path = tyre_file(resolve_tyre(str(path))[1])
    try:
        fz = float(fz)
    except (TypeError, ValueError):
        raise InputError(path, key, f"not a number: {fz!r}") from None
    tyre = load_tyre(path)
    lo, hi = tyre.fz_range
    if not lo <= fz <= hi:   # NaN too
        raise InputError(path, key, f"{fz:g} N is outside the tyre's load range "
                         f"{lo:g} .. {hi:g} N (FZMIN .. FZMAX, or 0.05 .. 2.5 FNOMIN where "
                         "the file gives none)")
    c = pure_slip_curves(tyre, fz)
    return tyre, c, curve_summary(c)


def tyre_curves_report(path, fz: float) -> dict:
    """The JSON object of ``dehb tyre --json``: the curves, their peaks, and which file
    keys the model ignored or defaulted."""
    return curves_report(path, fz, *tyre_curves(path, fz))


def curves_report(path, fz: float, tyre: TyreParams, c: dict, summary: dict) -> dict:
    """:func:`tyre_curves_report` from curves already computed."""
    return {"file": str(path), "model": tyre.model, "fz_N": fz, "convention": CONVENTION,
            **{k: v.tolist() for k, v in c.items()}, "summary": summary,
            "ignored_keys": tyre.ignored_keys, "defaulted_keys": tyre.defaulted_keys}


def curves_figure(c: dict, tyre: TyreParams, fz: float):
    """Fx(kappa) and Fy(alpha), a matplotlib Figure (no pyplot)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 4))
    a1, a2 = fig.subplots(1, 2)
    a1.plot(c["kappa"], c["Fx_N"])
    a1.set_xlabel("longitudinal slip kappa [-] (< 0 braking)")
    a1.set_ylabel("Fx [N]")
    a2.plot(np.degrees(c["alpha_rad"]), c["Fy_N"])
    a2.set_xlabel("slip angle [deg]")
    a2.set_ylabel("Fy [N]")
    for ax in (a1, a2):
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"{Path(tyre.source).name}: pure slip at Fz = {fz:g} N")
    fig.tight_layout()
    return fig


@one_set()   # the files of one call land together, or none of them
def write_tyre_curves(out_dir, c: dict, tyre: TyreParams, fz: float) -> list[Path]:
    """``tyre_Fx_kappa_Fy_alpha.png`` and ``tyre_curves.json`` in ``out_dir``."""
    out = Path(out_dir)
    return [atomic_savefig(curves_figure(c, tyre, fz), out / "tyre_Fx_kappa_Fy_alpha.png"),
            atomic_write_text(out / "tyre_curves.json",
                              json_text({k: v.tolist() for k, v in c.items()}))]
