"""The integrators' DoF order: the symmetric permutation of the track matrices gives
the arrays of scipy's two fancy indexings, entry order within each row included (a
product with the matrix then sums in the same order)."""

import numpy as np
import scipy.sparse as sp

from tracktransition.dynamics.system import symmetric_permutation


def test_the_permuted_matrix_has_scipys_arrays_in_scipys_order():
    rng = np.random.default_rng(7)
    n = 60
    a = sp.random(n, n, density=0.1, random_state=rng, format="csr")
    a = (a + a.T + sp.eye(n)).tocsr()
    # rows stored out of order, as a sum of matrices can leave them
    a.indices, a.data = a.indices.copy(), a.data.copy()
    for r in range(n):
        lo, hi = a.indptr[r], a.indptr[r + 1]
        flip = rng.permutation(hi - lo)
        a.indices[lo:hi], a.data[lo:hi] = a.indices[lo:hi][flip], a.data[lo:hi][flip]
    a.has_sorted_indices = False
    perm = rng.permutation(n)
    iperm = np.empty_like(perm)
    iperm[perm] = np.arange(n)
    want = sp.csr_matrix(a)[perm][:, perm].tocsr()
    got = symmetric_permutation(a, perm, iperm)
    for name in ("indptr", "indices", "data"):
        w, g = getattr(want, name), getattr(got, name)
        assert g.dtype == w.dtype and np.array_equal(g, w)
    np.testing.assert_array_equal(got.toarray(), a.toarray()[np.ix_(perm, perm)])
