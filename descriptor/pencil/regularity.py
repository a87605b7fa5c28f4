"""Regularity of a square pencil ``sE - A`` at a threshold, and the errors that the system
layer raises for a singular pencil (shared kernels).

:func:`is_regular_pencil` is the fast test used when a system is built from matrices and by
:func:`descriptor.feedback` and :func:`descriptor.inv`: one SVD at a real point
(:func:`regularity_certificate`), the orthogonal staircase of
:func:`descriptor.pencil.is_regular` only when it concludes nothing.
:func:`singular_pencil_error` is the :class:`~descriptor.exceptions.SingularPencilError` of
a system that cannot be built; :func:`check_regular` and :func:`needs_regular_error` are
those of the analysis functions (which name the function that needs a regular system and
the normal rank at the threshold).

These functions take matrices; they are shared with the system layer (listed in
``__all__``) but are not part of the public API of :mod:`descriptor.pencil`.
"""

import numpy as np
import scipy.linalg as sla

from ..exceptions import SingularPencilError, SlycotError
from ..tolerance import rank_tolerance
from ._scaling import check_scaling, time_scale
from .structure import is_regular, normal_rank

__all__ = [
    "CERTIFICATE_POINT",
    "regularity_certificate",
    "is_regular_pencil",
    "singular_pencil_error",
    "check_regular",
    "needs_regular_error",
]


def check_regular(A, E, tol, what):
    """Raise SingularPencilError unless ``sE - A`` is regular at the threshold ``tol``
    (the certificate of :func:`is_regular_pencil` first, the staircase when it is silent)."""
    n = A.shape[0]
    if n == 0 or is_regular_pencil(A, E, atol=tol, rtol=0.0):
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


#: Point ``s0 = CERTIFICATE_POINT * ||A||_1 / ||E||_1`` of the regularity certificate.
CERTIFICATE_POINT = 0.6180339887498949


def regularity_certificate(A, E, tol):
    """True when one matrix ``s0 E - A`` proves ``sE - A`` regular at the threshold ``tol``.

    ``det(s0 E - A) != 0`` proves regularity.  With a margin it proves it for every
    pencil within the threshold: if ``(A + dA, E + dE)`` were singular, then
    ``sigma_min(s0 E - A) <= ||dA||_2 + |s0| ||dE||_2``; the staircase of the pencil layer
    declares a pencil singular only for perturbations of norm at most ``n * tol`` (each of
    at most ``n`` rank decisions drops singular values ``<= tol``).  So
    ``sigma_min(s0 E - A) > n * tol * (1 + |s0|)`` settles regularity at ``tol`` with one
    SVD of an ``n x n`` matrix, a fraction of the cost of the staircase; otherwise (``s0``
    close to an eigenvalue, or a pencil close to a singular one) nothing is concluded.
    """
    n = A.shape[0]
    normA, normE = np.linalg.norm(A, 1), np.linalg.norm(E, 1)
    s0 = CERTIFICATE_POINT * (normA / normE if normE > 0 and normA > 0 else 1.0)
    try:
        smin = sla.svdvals(s0 * E - A, check_finite=False)[-1]
    except np.linalg.LinAlgError:  # pragma: no cover - gesdd convergence failure
        return False
    return bool(smin > n * tol * (1.0 + abs(s0)))


def is_regular_pencil(A, E, *, atol=None, rtol=None):
    """Regularity of the square pencil ``sE - A`` at the tolerance (internal fast path).

    The certificate :func:`regularity_certificate` first; the orthogonal staircase of
    :func:`descriptor.pencil.is_regular` only when it concludes nothing, so the answer is
    the staircase's whenever the pencil is not clearly regular.  Empty pencils are regular.
    With the default tolerance the decision is made on the time-normalized pencil
    ``(c A, E)`` (:func:`~descriptor.pencil._scaling.time_normalization`), as every
    default-tolerance decision of the pencil layer.
    """
    if A.shape[0] == 0:
        return True
    c = time_scale(A, E, atol, rtol)
    if c != 1.0:
        A = c * A
    tol = rank_tolerance(A, E, atol=atol, rtol=rtol)
    if regularity_certificate(A, E, tol):
        return True
    return bool(is_regular(A, E, atol=tol, rtol=0.0))  # same threshold; no scaling warning


def regular_after_balancing(A, E):
    """True when the square pencil ``sE - A`` is regular at the default tolerance once its
    rows and columns are balanced (:func:`~descriptor.pencil.balance.balance_pencil`, a
    diagonal equivalence: the exact structure is the same), although the balancing changed
    it.  For the message of :func:`singular_pencil_error`: badly scaled units of the states
    or of the equations may be what made the pencil singular at the threshold."""
    from .balance import balance_pencil

    if A.shape[0] == 0:
        return True
    (Ab, Eb), _, _ = balance_pencil(A, E)
    if np.array_equal(Ab, A) and np.array_equal(Eb, E):
        return False
    return is_regular_pencil(Ab, Eb)


def singular_pencil_error(A, E, what, atol=None, rtol=None):
    """A SingularPencilError for the square pencil ``sE - A``, with its normal rank (decided
    as :func:`is_regular_pencil` decides)."""
    c = time_scale(A, E, atol, rtol)
    if c != 1.0:
        A = c * A
    tol = rank_tolerance(A, E, atol=atol, rtol=rtol)
    check_scaling(A, E, tol, atol=atol, rtol=rtol, what=what)
    nrank = int(normal_rank(A, E, atol=tol, rtol=0.0))
    n = A.shape[0]
    rank_text = f" (normal rank {nrank} < {n})"
    hint = ""
    try:
        balanced_regular = atol is None and rtol is None and regular_after_balancing(A, E)
    except SlycotError:  # the hint is optional: never hide the error behind another one
        balanced_regular = False
    if balanced_regular:
        hint = (
            "; it is regular once its rows and columns are balanced: if its small entries "
            "are data and not rounding errors, the units of the states or equations are the "
            "problem, and the system can be built from descriptor.balance_pencil(A, E, B, C)"
        )
    return SingularPencilError(
        f"{what}: the pencil sE - A is singular{rank_text}, det(sE - A) vanishes "
        f"identically and the transfer matrix does not exist{hint}",
        normal_rank=nrank,
        size=n,
    )
