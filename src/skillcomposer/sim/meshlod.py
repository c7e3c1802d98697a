"""A cheaper copy of a model's visual meshes for drawing: vertex clustering, made at run time from the shipped meshes.

Why: on llvmpipe the Panda's visual meshes (about 135k triangles, menagerie's geom group 2) are most of a
frame's CPU; lighting is per vertex, so it scales with them too. Clustering vertices on a grid of a few
millimetres keeps the silhouette and shading at 640x480 (benchmarks/render_fps.py prints the pixel difference)
with about half the triangles.

How: the copy has the same sizes as the original (same bodies, geoms, arrays), so it can draw the original's
MjData; only each visual mesh's face list is rewritten in place and its face count lowered. A face keeps its
original corner normals and texture coordinates, which is what keeps the shading smooth. Collision meshes and
the physics model are never touched: the copy is for a renderer's GL context only.
"""

from __future__ import annotations

import copy
import hashlib
import threading
from typing import Any

import numpy as np

from .detail import settings

VISUAL_GROUP = 2  # menagerie's convention: group 2 holds the detailed visual meshes
# MuJoCo draws a plane as a grid of quads size[2] apart (for per-vertex lighting): the 6 m floor at 5 cm is 29k
# triangles, about 1 ms a frame on llvmpipe. At 10 cm no pixel moves by more than 8 levels of 255 (measured).
PLANE_GRID_M = settings().plane_grid_m


def visual_mesh_ids(model: Any, group: int = VISUAL_GROUP) -> list[int]:
    """Meshes used by geoms of `group` (the ones drawn at full detail and not used for contacts)."""
    import mujoco

    geoms = np.flatnonzero((model.geom_group == group) & (model.geom_type == mujoco.mjtGeom.mjGEOM_MESH))
    return sorted({int(model.geom_dataid[g]) for g in geoms if model.geom_dataid[g] >= 0})


def cluster_faces(vertices: np.ndarray, faces: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray]:
    """(kept, new_faces): the indices of the faces to keep, and their corners moved to one vertex per grid cell.

    Each vertex is replaced by the first vertex of its cell (an existing vertex, so no vertex array changes);
    faces that collapse to a line or a point, and duplicates of a face already kept, are dropped.
    """
    if not cell > 0:
        raise ValueError(f"cell size must be positive, got {cell}")
    keys = np.floor(vertices / cell).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    moved = first[inverse.ravel()][faces]
    proper = (moved[:, 0] != moved[:, 1]) & (moved[:, 1] != moved[:, 2]) & (moved[:, 0] != moved[:, 2])
    _, unique = np.unique(np.sort(moved, axis=1), axis=0, return_index=True)
    keep = np.zeros(len(faces), dtype=bool)
    keep[unique] = True
    kept = np.flatnonzero(keep & proper)
    return kept, moved[kept]


def draw_model(model: Any, cell: float | None = None, lock: Any = None) -> Any:
    """The copy a renderer draws: planes' lighting grids at least PLANE_GRID_M apart, and, when `cell` is given,
    the visual meshes clustered on a `cell`-metre grid. `lock` (the world's) is held for the copy only, not for
    the clustering, so physics is not held up."""
    import mujoco

    if lock is None:
        out = copy.copy(model)
    else:
        with lock:
            out = copy.copy(model)
    if cell is not None:
        _reduce_in_place(out, cell)
    planes = np.flatnonzero(out.geom_type == mujoco.mjtGeom.mjGEOM_PLANE)
    out.geom_size[planes, 2] = np.maximum(out.geom_size[planes, 2], PLANE_GRID_M)
    return out


def reduced_model(model: Any, cell: float, group: int = VISUAL_GROUP) -> Any:
    """A copy of `model` whose visual meshes are clustered on a `cell`-metre grid (see module doc)."""
    out = copy.copy(model)
    _reduce_in_place(out, cell, group)
    return out


# Clustered faces by mesh content and cell: a camera stepping between details (ui/streamer.py) and every tab's
# world (the same Panda meshes) would otherwise cluster the same meshes again, about 0.25 s of CPU each time.
_CLUSTERED: dict[tuple[bytes, float], tuple[np.ndarray, np.ndarray]] = {}
_CLUSTERED_LOCK = threading.Lock()


def _clustered(vertices: np.ndarray, faces: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray]:
    digest = hashlib.blake2b(np.ascontiguousarray(vertices).tobytes(), digest_size=16)
    digest.update(np.ascontiguousarray(faces).tobytes())
    key = (digest.digest(), float(cell))
    with _CLUSTERED_LOCK:
        hit = _CLUSTERED.get(key)
    if hit is None:
        hit = cluster_faces(vertices, faces, cell)
        with _CLUSTERED_LOCK:
            _CLUSTERED[key] = hit
    return hit


def _reduce_in_place(m: Any, cell: float, group: int = VISUAL_GROUP) -> None:
    set_cell(m, m, cell, group)


def set_cell(m: Any, source: Any, cell: float | None, group: int = VISUAL_GROUP) -> list[int]:
    """Rewrite `m`'s visual meshes from `source`'s (a model of the same sizes whose meshes are as shipped, or `m`
    itself before any rewrite): clustered on `cell`, or as shipped for None. Returns the meshes rewritten, for a
    GL context to upload again (sim/render.py switches detail in place that way)."""
    ids = visual_mesh_ids(source, group)
    for mid in ids:
        va, nv = int(source.mesh_vertadr[mid]), int(source.mesh_vertnum[mid])
        fa, nf = int(source.mesh_faceadr[mid]), int(source.mesh_facenum[mid])
        if cell is None:
            kept, faces = np.arange(nf), source.mesh_face[fa:fa + nf]
        else:
            kept, faces = _clustered(source.mesh_vert[va:va + nv], source.mesh_face[fa:fa + nf], cell)
        k = len(kept)
        # Fancy indexing copies, so each right-hand side is read in full before its slice is overwritten.
        m.mesh_face[fa:fa + k] = faces
        m.mesh_facenormal[fa:fa + k] = source.mesh_facenormal[fa:fa + nf][kept]
        if source.mesh_texcoordadr[mid] >= 0:
            m.mesh_facetexcoord[fa:fa + k] = source.mesh_facetexcoord[fa:fa + nf][kept]
        m.mesh_facenum[mid] = k
    return ids


def face_count(model: Any, group: int = VISUAL_GROUP) -> int:
    return int(sum(int(model.mesh_facenum[m]) for m in visual_mesh_ids(model, group)))
