"""Number and figure formatting shared by the report's section modules."""

import math

import numpy as np

__all__ = ["g", "c", "img"]


def g(v, digits=3):
    """A number for the report: ``digits`` significant digits, exponent form outside
    [1e-3, 1e4), ``n/a`` for None, lists bracketed."""
    if v is None:
        return "n/a"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(g(x, digits) for x in v) + "]"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    v = float(v)
    if not math.isfinite(v):
        return str(v)
    if v == 0:
        return "0"
    if abs(v) >= 1e4 or abs(v) < 1e-3:
        return f"{v:.{digits}e}"
    return f"{v:.{digits}g}"


def c(z):
    """A complex pole ``[re, im]`` for the report (real when ``|im|`` is negligible)."""
    re_, im_ = z
    if abs(im_) < 1e-9 * max(1.0, abs(re_)):
        return f"{re_:.4g}"
    return f"{re_:.4g}{'+' if im_ >= 0 else '-'}{abs(im_):.4g}j"


def img(name, figs, alt):
    """The markdown image of figure ``name`` if it was written, else a note."""
    if any(p.name == name for p in figs):
        return f"![{alt}]({name})"
    return f"*(figure {name} not produced)*"
