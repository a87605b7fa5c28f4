"""Regularity verdicts of a square pencil ``sE - A`` at a given threshold, with the errors
that the system layer raises for a singular pencil (shared kernels).

:func:`check_regular` and :func:`needs_regular_error` make the
:class:`~descriptor.exceptions.SingularPencilError` of the analysis functions (which name
the function that needs a regular system and the normal rank at the threshold).
"""

from ..exceptions import SingularPencilError
from .structure import is_regular, normal_rank

__all__ = ["check_regular", "needs_regular_error"]


def check_regular(A, E, tol, what):
    """Raise SingularPencilError unless ``sE - A`` is regular at the threshold ``tol``."""
    n = A.shape[0]
    if n == 0 or is_regular(A, E, atol=tol, rtol=0.0):
        return
    nrank = int(normal_rank(A, E, atol=tol, rtol=0.0))
    raise SingularPencilError(
        f"{what} needs a regular system: the pencil sE - A is singular at the rank "
        f"tolerance {tol:.3g} (normal rank {nrank} < {n}), so det(sE - A) vanishes "
        "identically",
        normal_rank=nrank,
        size=n,
    )


def needs_regular_error(exc, tol, what):
    n = exc.size
    return SingularPencilError(
        f"{what} needs a regular system: the pencil sE - A is singular at the rank "
        f"tolerance {tol:.3g} (normal rank {exc.normal_rank} < {n}), so det(sE - A) "
        "vanishes identically",
        normal_rank=exc.normal_rank,
        size=n,
    )
