"""Joint graph matching and two-way clustering by one SDP (Krahn, Bernard & Golyanik 2021).

The package follows the method's stages: :mod:`.embedding` (``K``, KPSVD, HOPE),
:mod:`.lift` (the SDP as a conic program for Clarabel/SCS, column generation),
:mod:`.lowrank` (the first-order solver of the matching SDP through its compact dual, with
a certified gap), :mod:`.coupling` (the cuts, the coupling, the cross block),
:mod:`.rounding` (rounding, polish, clusters) and :mod:`.method` (:func:`joint`,
:func:`joint_match`).

Pipeline of Alg. 1 of "Convex Joint Graph Matching and Clustering via Semidefinite
Relaxations" (3DV 2021), for two point sets ``P1`` (``n1``) and ``P2`` (``n2``):

1. ``K``: the Lawler affinity of their Delaunay graphs (edge affinity
   ``exp(-(l1 - l2)² / sigma)``, no node affinity; 2-D through
   :func:`~accord.matching.delaunay_affinity`, 3-D through scipy's Delaunay), padded with
   dummy nodes to ``n = max(n1, n2)``; ``W1``, ``W2``: Euclidean distances (§2.1).
2. KPSVD: ``K ≈ Σ_{c<k} A_c ⊗ B_c`` (:mod:`~accord.matching.kpsvd`, Eq. 8).
3. HOPE embeddings of every ``B_c`` (G1) and ``A_c`` (G2) (:mod:`~accord.matching.hope`).
4. One SDP: the point-registration relaxation of every embedding pair sharing ``X``
   (:mod:`~accord.matching.pmsdp`, Eq. 10), the MAX-CUT relaxation of both graphs
   (:mod:`~accord.matching.maxcut`, Eq. 11) and the coupling (Eqs. 6, 12-14).
5. Rounding: ``X`` by linear assignment and interleaved Procrustes, the clusters by random
   hyperplanes.
6. (Default, not in the paper) every rounding of ``X``, and the relaxed ``X`` itself,
   polished by IPFP and 2-opt exchanges on ``K``, the best kept (``refine``).

The coupling
------------
Eq. 6 asks ``X_ij ≤ (y1_i y2_j + 1) / 2``: a matched pair lies in the same cluster.
``coupling="joint"`` (default) relaxes it exactly as written: the two graphs' Gram
matrices are the diagonal blocks of one ``[[1, yᵀ], [y, G]] ⪰ 0`` over the stacked
``y = [y1; y2]``, ``diag(G) = 1``, and ``X_ij ≤ (1 + G[i, n + j]) / 2`` reads the cross
block. Through ``z = (1 + y) / 2`` and ``L̄ = (11ᵀ + 1yᵀ + y1ᵀ + G) / 4`` this is the paper's
``[[1, zᵀ], [z, L̄]] ⪰ 0`` (Eq. 14) with ``diag(L̄) = z`` (``z_i² = z_i``) and with ``L̄``'s
diagonal blocks being the clustering's own lifts.

``coupling="paper"`` is Eqs. 11-14 literally: separate clustering blocks per graph, a
third block ``[[1, zᵀ], [z, L̄]] ⪰ 0`` with ``diag(L̄) = z`` tied, and ``X_ij ≤ L̄[i, n + j]``
(the cross block). ``L̄ = zzᵀ`` makes ``L̄[i, n + j] = 1`` only when both nodes have
``y = +1``, so Eq. 13 is *not* equivalent to Eq. 6: it allows matches inside the ``+1``
cluster only. ``coupling="none"`` drops the coupling (the paper's "without clustering
constraint" ablation): the matching and the two cuts are then separate SDPs.

Deviations from the published MATLAB code (see ``shared/notes/joint-matching-sdp.md``)
---------------------------------------------------------------------------------------
* The coupling uses the cross block ``(i, n + j)`` as Eq. 13 says, not ``(n + i, n + j)``,
  and ties ``diag(L̄) = z``; without the tie ``L̄`` can grow on its diagonal and the
  coupling never binds.
* Every Kronecker term's embedding reaches the SDP. For a symmetric ``K`` (every undirected
  affinity) the factors are symmetric, so HOPE's left and right embeddings coincide and only
  one of them is registered (registering both counts the same term twice). The published
  code passes ``U1, V1, U2, V2, U3, V3, U4`` for ``k = 7``: four terms, the first three
  twice.
* ``R`` is a full orthogonal matrix as in Eq. 10 (the published code declares it symmetric
  and banded); ``band`` restores the banding as an option.
* Each Maron block is split exactly into small blocks for larger graphs (see
  :mod:`~accord.matching.pmsdp`),
  and the program is assembled in vectorised form and passed to Clarabel/SCS directly
  (cvxpy's per-constraint compilation took longer than the solve); ``solver="mosek"``
  goes through cvxpy.
* ``coupling="joint"`` is solved in parts when that is exact (``decompose``, default):
  the matching SDP and the two cuts alone bound the coupled optimum from above, and a
  cross block ``C = V1 Q V2ᵀ`` (``V`` the cuts' Gram factors, ``‖Q‖₂ ≤ 1``, a small SDP)
  that satisfies ``X_ij ≤ (1 + C_ij) / 2`` at the matching's ``X`` reaches that bound. If
  none exists, the cuts are solved again coupled to that ``X`` with the whole Gram matrix
  free; if that still falls short of the bound by more than ten times the solver
  tolerance, the coupled program is solved whole. On the synthetic instances the coupling
  never lowers the optimum (``bench-results/joint.md``, "Does the coupling bind?"), and the
  28-node joint SDP takes ≈3.5 s instead of ≈9 s: the dense Gram block over both graphs
  (side ``2n + 1``) no longer sits in the matching's interior-point solve. A decomposed
  answer by the cross block reports ``coupling_active = 0`` (the separate programs'
  duals, with zero multipliers on the coupling, are then dual optimal for the coupled
  program); one by the re-solved cuts, that program's active rows.
* The matching term is scaled by ``1 / Σ_c ‖P_c‖_F ‖Q_c‖_F`` and each cut by
  ``1 / Σ_{u<v} W_uv``, so that both lie in ``[0, 1]`` and ``cluster_weight`` (default 1,
  the published weight) means the same on every instance.
* Rounding tries both interleavings (from ``X`` and from ``R``) and, in addition, the plain
  assignment of ``X``, and keeps the one with the best Lawler objective ``vec(X)ᵀ K vec(X)``
  (the problem being solved) rather than the lowest embedding residual. Clusters come from
  random hyperplanes through the Gram matrix (``sign(y)`` is 0 by symmetry), choosing
  the best cut among those that agree most with the rounded matching.
* By default (``refine=True``) each rounded matching, and the relaxed ``X`` itself, is then
  polished by IPFP and then 2-opt exchanges (:func:`~accord.matching.two_opt`) on the
  Lawler objective and the best kept, a local ascent from the SDP's answer on the problem
  the SDP relaxes: at the embedding dimension affordable here (``d = 2``) the embedding problem
  itself prefers wrong matchings (``bench-results/joint-dims.md``), and the polish corrects
  them (CMU House, first 10 pairs: m-acc 1.0 at gaps 0-90, ``bench-results/joint-cmu-k4.md``).
"""

from .coupling import _cross_block as _cross_block
from .embedding import _delaunay3 as _delaunay3
from .embedding import _distances as _distances
from .embedding import _embed as _embed
from .embedding import _embeddings as _embeddings
from .embedding import _pad as _pad
from .embedding import _points as _points
from .embedding import _prepare as _prepare
from .embedding import point_affinity
from .lift import _build_lifted as _build_lifted
from .lift import _build_matching as _build_matching
from .lift import _column_generation as _column_generation
from .lift import _doubly_stochastic as _doubly_stochastic
from .lift import _initial_support as _initial_support
from .lift import _Matching as _Matching
from .lift import _paper_coupling as _paper_coupling
from .lift import _solve as _solve
from .method import joint, joint_match
from .result import JointResult
from .result import _assignment as _assignment
from .rounding import _interleave as _interleave
from .rounding import _pick_clusters as _pick_clusters
from .rounding import _polish as _polish
from .rounding import _round_matching as _round_matching
from .rounding import ipfp_refine
from .settings import COUPLINGS, RELAXATIONS
from .settings import _check as _check
from .settings import _Settings as _Settings
from .settings import _settings as _settings

__all__ = [
    "COUPLINGS",
    "RELAXATIONS",
    "JointResult",
    "ipfp_refine",
    "joint",
    "joint_match",
    "point_affinity",
]
