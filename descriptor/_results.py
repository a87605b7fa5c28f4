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
    z = complex(z)
    re = round(z.real, digits) + 0.0
    im = round(z.imag, digits) + 0.0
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
