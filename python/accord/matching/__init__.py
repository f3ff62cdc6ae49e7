"""Graph matching: the Lawler QAP, its affinity matrices and the classic solvers.

Build an affinity matrix ``K`` (:func:`affinity` for attributed graphs,
:func:`delaunay_affinity` for the CMU House/Hotel setting), then :func:`solve` it with one
of :func:`methods`: SM, SMAC, IPFP(-U/-S), RRWM, GA, PM, SGM (unseeded, i.e. FAQ), FGM-U and
FGM-D (on a factorized ``K``), and the SDP relaxation of Schellewald & Schnörr
(:func:`schellewald`, small graphs).
Polish any matching with :func:`two_opt`. Evaluate with :func:`accuracy` and
:func:`objective_ratio`.

Example
-------
>>> import numpy as np, accord.matching as M
>>> rng = np.random.default_rng(0)
>>> P1 = rng.uniform(0, 500, (20, 2))
>>> perm = rng.permutation(20)            # node a of G2 is node perm[a] of G1
>>> K = M.delaunay_affinity(P1, P1[perm], sigma=2500.0)
>>> r = M.solve(K, 20, 20, method="rrwm")
>>> truth = np.argsort(perm)              # the true match of node i of G1
>>> M.accuracy(r.assignment, truth)
1.0
"""

from __future__ import annotations

from .affinity import Affinity, GraphLike, affinity, delaunay_affinity, delaunay_edges
from .data import load_cmu, load_points
from .joint import JointResult, joint, joint_match, point_affinity
from .metrics import accuracy, cluster_accuracy, fscore, joint_accuracy, objective_ratio
from .schellewald import SdpMatchResult, schellewald
from .solve import (
    MatchResult,
    linear_assignment,
    method_setting_docs,
    method_settings,
    methods,
    sinkhorn,
    solve,
    two_opt,
)

__all__ = [
    "Affinity",
    "GraphLike",
    "JointResult",
    "MatchResult",
    "SdpMatchResult",
    "accuracy",
    "affinity",
    "cluster_accuracy",
    "delaunay_affinity",
    "delaunay_edges",
    "fscore",
    "joint",
    "joint_accuracy",
    "joint_match",
    "linear_assignment",
    "load_cmu",
    "load_points",
    "method_setting_docs",
    "method_settings",
    "methods",
    "objective_ratio",
    "point_affinity",
    "schellewald",
    "sinkhorn",
    "solve",
    "two_opt",
]
