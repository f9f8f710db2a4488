"""Final topological classification (Balado et al. 2018, Sec. 3.3, Figs. 9-11).

Each preliminary tread and riser-or-curb is verified against a library of elementary
adjacency graphs kept as data (``core/data/graph_library.json``); unverified ones become
'other'. Then the ground elements not connected to the ground network (the component of
the road) are dropped to 'other'. The library's graphs: docs/method.md section 1.
"""
import dataclasses
import json
import os

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

from ..errors import InputError

__all__ = ["load_library", "verify", "drop_unconnected", "Verification", "GROUND_PRELIM"]


@dataclasses.dataclass
class Verification:
    """What :func:`verify` decided, for the log.

    Attributes
    ----------
    verified : dict str -> int, regions verified per class
    rejected : dict str -> int, regions rejected per preliminary class
    dropped_unconnected : int, ground elements not connected to the ground network
    """

    verified: dict = dataclasses.field(default_factory=dict)
    rejected: dict = dataclasses.field(default_factory=dict)
    dropped_unconnected: int = 0

_LIBRARY = os.path.join(os.path.dirname(os.path.dirname(__file__)), "data", "graph_library.json")
GROUND_PRELIM = ("road", "sidewalk", "curb", "tread", "riser", "ramp")


def load_library(path=None):
    """Read a graph library; see the shipped file for its layout.

    Parameters
    ----------
    path : str, optional
        Default: the shipped ``core/data/graph_library.json``.

    Returns
    -------
    dict
        ``graphs`` (each with ``class``, ``neighbours``, ``from``, ``forbid``, optionally
        ``max_area_m2``), ``fallback`` and ``neighbour_aliases``.

    Raises
    ------
    InputError
        If the file cannot be read or a graph lacks its fields.
    """
    path = path or _LIBRARY
    try:
        with open(path, encoding="utf-8") as fh:
            lib = json.load(fh)
        for g in lib["graphs"]:
            if not isinstance(g["class"], str) or not isinstance(g["neighbours"], list):
                raise ValueError("each graph needs 'class' and a list 'neighbours'")
            g.setdefault("from", [g["class"]])
            g.setdefault("forbid", [])
        lib.setdefault("fallback", {})
        lib.setdefault("neighbour_aliases", {})
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InputError(f"Graph library '{path}' is not valid ({exc}).") from exc
    return lib


def _neighbour_sets(n_regions, pairs):
    """The neighbours of each region.

    Parameters
    ----------
    n_regions : int
    pairs : ndarray (E, 2)

    Returns
    -------
    list of set of int, one per region
    """
    nbrs = [set() for _ in range(n_regions)]
    for a, b in pairs:
        nbrs[a].add(int(b))
        nbrs[b].add(int(a))
    return nbrs


def _matches(graph, available, present, area):
    """True when the neighbour classes cover the graph's and hold none it forbids.

    *available*: class -> count with aliases expanded (a riser-or-curb counts as either);
    *present*: the neighbours' own classes, for 'forbid' (a riser-or-curb is no curb yet).

    Parameters
    ----------
    graph : dict
        One graph of the library.
    available : dict str -> int
    present : set of str
    area : float or None
        The region's area (m^2).

    Returns
    -------
    bool
    """
    need = {}
    for c in graph["neighbours"]:
        need[c] = need.get(c, 0) + 1
    if any(available.get(c, 0) < k for c, k in need.items()):
        return False
    if any(c in present for c in graph["forbid"]):
        return False
    limit = graph.get("max_area_m2")
    return limit is None or (area is not None and area <= limit)


def verify(prelim, pairs, library=None, exclude=(), area_m2=None):
    """Topological verification and ground connectivity (Sec. 3.3.3).

    Parameters
    ----------
    prelim : ndarray (R,) of str, preliminary classes (see geometric.PRELIM)
    pairs : ndarray (E, 2), adjacent regions
    library : dict, optional (load_library())
    exclude : iterable of str
        Classes not to verify regions as (curbs when they were found another way).
    area_m2 : ndarray (R,), optional
        Area of each region, for graphs with a size limit.

    Returns
    -------
    final : ndarray (R,) of str among GROUND_PRELIM + ('other',)
    report : Verification, counts of verified, rejected and dropped elements

    Notes
    -----
    O(R + E) for R regions and E adjacencies (graphs are small and fixed).
    """
    library = library or load_library()
    r = len(prelim)
    nbrs = _neighbour_sets(r, pairs)
    aliases = library["neighbour_aliases"]
    final = prelim.copy()
    report = Verification()
    graphs = [g for g in library["graphs"] if g["class"] not in exclude]
    for rid in range(r):
        mine = [g for g in graphs if prelim[rid] in g["from"]]
        if not mine:
            continue
        available = {}
        for nb in nbrs[rid]:
            for c in aliases.get(prelim[nb], [prelim[nb]]):
                available[c] = available.get(c, 0) + 1
        present = {prelim[nb] for nb in nbrs[rid]}
        area = None if area_m2 is None else float(area_m2[rid])
        match = next((g for g in mine if _matches(g, available, present, area)), None)
        if match is None:
            final[rid] = library["fallback"].get(prelim[rid], "other")
            if final[rid] != prelim[rid]:
                report.rejected[prelim[rid]] = report.rejected.get(prelim[rid], 0) + 1
        else:
            final[rid] = match["class"]
            report.verified[match["class"]] = report.verified.get(match["class"], 0) + 1
    final = drop_unconnected(final, pairs, report)
    return final, report


def drop_unconnected(classes, pairs, report=None):
    """Ground elements outside the road's connected component become 'other' (Sec. 3.3.3).

    Without a road the largest ground component is kept.

    Parameters
    ----------
    classes : ndarray (R,) of str
    pairs : ndarray (E, 2)
        Adjacent regions.
    report : Verification, optional
        Gets ``dropped_unconnected``.

    Returns
    -------
    ndarray (R,) of str, a copy (*classes* itself when no region is ground)
    """
    r = len(classes)
    ground = np.isin(classes, GROUND_PRELIM)
    if not ground.any():
        return classes
    e = pairs[ground[pairs[:, 0]] & ground[pairs[:, 1]]] if len(pairs) else np.zeros((0, 2), int)
    graph = sparse.coo_matrix((np.ones(len(e), dtype=np.int8), (e[:, 0], e[:, 1])), shape=(r, r))
    _, comp = csgraph.connected_components(graph, directed=False)
    roads = np.flatnonzero(classes == "road")
    if len(roads):
        keep_comp = np.unique(comp[roads])
    else:  # no road: keep the largest ground component
        sizes = np.bincount(comp[ground], minlength=comp.max() + 1)
        keep_comp = [int(np.argmax(sizes))]
    drop = ground & ~np.isin(comp, keep_comp)
    out = classes.copy()
    out[drop] = "other"
    if report is not None:
        report.dropped_unconnected = int(drop.sum())
    return out
