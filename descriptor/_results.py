"""Helpers of the result objects (shared by the whole package).

Read-only arrays for the fields of frozen dataclasses, and the text (``repr``, ``str``) and
JSON forms of complex vectors used by the reports of :mod:`descriptor.analysis` and the
designs of :mod:`descriptor.design`.
"""

import numpy as np

__all__ = ["frozen", "format_complex", "format_values", "complex_list", "yes_no"]


def frozen(values, dtype=complex):
    a = np.array(values, dtype=dtype).ravel()
    a.setflags(write=False)
    return a


def format_complex(z, digits=6):
    """``z`` with ``digits`` significant digits relative to its own modulus.

    A part smaller than ``10**-digits * |z|`` is below the printed precision and is
    omitted (``1 + 1e-17j`` prints as ``1``), but a small number keeps its digits
    (``-1e-9 + 2e-9j`` prints as ``-1e-09+2e-09j``, not ``0``): the format does not depend
    on the units.
    """
    z = complex(z)
    mag = abs(z)
    if not np.isfinite(mag):
        re, im = z.real, z.imag
    else:
        cut = 10.0 ** (-digits) * mag
        re = z.real if abs(z.real) >= cut else 0.0
        im = z.imag if abs(z.imag) >= cut else 0.0
    re, im = re + 0.0, im + 0.0
    if im == 0:
        return f"{re:.{digits}g}"
    sign = "+" if im > 0 else "-"
    return f"{re:.{digits}g}{sign}{abs(im):.{digits}g}j"


def format_values(w, limit=10):
    w = np.asarray(w, dtype=complex)
    if w.size == 0:
        return "[]"
    items = [format_complex(z) for z in w[:limit]]
    if w.size > limit:
        items.append(f"... ({w.size} in all)")
    return "[" + ", ".join(items) + "]"


def complex_list(w):
    """JSON form of a complex vector: a list of ``{"re": x, "im": y}``."""
    return [{"re": float(z.real), "im": float(z.imag)} for z in np.asarray(w, dtype=complex)]


def yes_no(flag):
    return "yes" if flag else "no"
