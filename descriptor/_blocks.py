"""Block-matrix helpers shared by :mod:`descriptor.interconnect` and :mod:`descriptor.convert`
(private).

Nothing here is public API.
"""

import numpy as np

__all__ = ["blkdiag"]


def blkdiag(*mats):
    """The block-diagonal float matrix of the 2-D arrays ``mats``.

    A ``(k, 0)`` or ``(0, k)`` block keeps its rows or columns, so the blocks of the
    state-space data of systems without states line up.
    """
    rows = sum(M.shape[0] for M in mats)
    cols = sum(M.shape[1] for M in mats)
    out = np.zeros((rows, cols))
    r = c = 0
    for M in mats:
        out[r : r + M.shape[0], c : c + M.shape[1]] = M
        r += M.shape[0]
        c += M.shape[1]
    return out
