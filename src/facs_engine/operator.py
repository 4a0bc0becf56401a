"""The compiled linear part of the deformation: a (3V, K) sparse operator, applied as ``out += A @ c``.

Row ``3j + a`` is coordinate ``a`` of skin vertex ``j``, so the product accumulates straight into a
C-contiguous (V, 3) float32 vertex array. Large operators are split into two row bands of equal
non-zeros and evaluated on two threads (scipy's CSR kernel releases the GIL).
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import scipy.sparse as sp

try:  # scipy's C++ kernel accumulates into a given output with no temporaries
    from scipy.sparse._sparsetools import csr_matvec as _csr_matvec
except ImportError:  # pragma: no cover - a scipy without the private module
    _csr_matvec = None

#: Below this many non-zeros a second thread costs more than it saves.
THREAD_MIN_NNZ = 200_000
_POOL: ThreadPoolExecutor | None = None


def _pool() -> ThreadPoolExecutor:
    global _POOL
    if _POOL is None:
        _POOL = ThreadPoolExecutor(max_workers=1, thread_name_prefix="facs-operator")
    return _POOL


class DisplacementOperator:
    """``(3V, K)`` float32 CSR matrix of skin displacement per unit stretch factor.

    Parameters
    ----------
    matrix : scipy.sparse matrix, shape (3V, K)
    threads : 1 or 2; default 2 when the matrix is large and the machine has two or more cores.
    """

    def __init__(self, matrix: sp.spmatrix, threads: int | None = None):
        A = sp.csr_matrix(matrix, dtype=np.float32)
        A.sum_duplicates()
        A.sort_indices()
        self.matrix = A
        self.shape = A.shape
        if threads is None:
            threads = 2 if A.nnz >= THREAD_MIN_NNZ and (os.cpu_count() or 1) >= 2 else 1
        self.threads = threads if _csr_matvec is not None else 1
        self._bands: list[tuple[int, int, sp.csr_matrix]] = []
        if self.threads == 2:
            # Split at a vertex boundary (a multiple of 3 rows) where half of the non-zeros are done.
            half = int(np.searchsorted(A.indptr, A.nnz // 2))
            half -= half % 3
            self._bands = [(0, half, A[:half].tocsr()), (half, A.shape[0], A[half:].tocsr())]

    @property
    def nnz(self) -> int:
        return self.matrix.nnz

    def accumulate(self, c: np.ndarray, out: np.ndarray) -> None:
        """``out += A @ c`` for (K,) coefficients ``c`` and a C-contiguous (V, 3) float32 ``out``."""
        flat = out.reshape(-1)
        c = np.ascontiguousarray(c, dtype=np.float32)
        if _csr_matvec is None:
            flat += self.matrix @ c
            return
        if not self._bands:
            A = self.matrix
            _csr_matvec(A.shape[0], A.shape[1], A.indptr, A.indices, A.data, c, flat)
            return
        (s0, e0, A0), (s1, e1, A1) = self._bands
        job = _pool().submit(_csr_matvec, A0.shape[0], A0.shape[1], A0.indptr, A0.indices, A0.data, c, flat[s0:e0])
        _csr_matvec(A1.shape[0], A1.shape[1], A1.indptr, A1.indices, A1.data, c, flat[s1:e1])
        job.result()
