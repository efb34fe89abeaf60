"""Normals and winding for a mesh read from a file (app.geometry.mesh_files):
the file's own normals made to agree with the winding, or smooth normals split
at a crease angle, over faces wound consistently (and outward where closed)."""

from __future__ import annotations

import math

import numpy as np

from app.geometry.mesh_data import MeshData


def agree_with_normals(positions: np.ndarray, normals: np.ndarray,
                       triangles: np.ndarray) -> tuple[np.ndarray, int]:
    """Each triangle wound so its face normal points the way the file's vertex
    normals do: they are the file's statement of which side is out."""
    a, b, c = (positions[triangles[:, k]] for k in range(3))
    face = np.cross(b - a, c - a)
    corner_mean = normals[triangles].sum(axis=1)
    backwards = np.einsum("ij,ij->i", face, corner_mean) < 0.0
    if backwards.any():
        triangles = triangles.copy()
        triangles[backwards] = triangles[backwards][:, ::-1]
    return triangles, int(backwards.sum())


def smooth_normals(positions: np.ndarray, triangles: np.ndarray,
                   crease_angle: float) -> tuple[MeshData, int]:
    """Welded, consistently wound, with smooth normals split at the crease angle.

    The corners of one vertex share a normal when their faces are joined
    through edges round that vertex whose dihedral angle is within the crease
    angle; each such group of corners becomes one vertex with the mean of its
    faces' normals weighted by each face's angle at the corner (Thürmer and
    Wüthrich's weights: unlike area weights they do not depend on how a flat
    face is cut into triangles, so a cube's corner normal is its diagonal).
    """
    import trimesh
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    welding = trimesh.Trimesh(positions, triangles, process=False)
    welding.merge_vertices(merge_tex=True, merge_norm=True)
    points = np.asarray(welding.vertices, dtype=np.float64)
    fixed, flipped = consistent_winding(points, np.asarray(welding.faces, dtype=np.int64))
    tm = trimesh.Trimesh(points, fixed, process=False)

    count = len(fixed)
    weighted = _corner_weighted_normals(points, fixed)
    pairs = np.asarray(tm.face_adjacency, dtype=np.int64).reshape(-1, 2)
    edges = np.asarray(tm.face_adjacency_edges, dtype=np.int64).reshape(-1, 2)
    angles = np.asarray(tm.face_adjacency_angles, dtype=np.float64).reshape(-1)
    smooth = angles <= math.radians(crease_angle) + 1e-9
    pairs, edges = pairs[smooth], edges[smooth]
    # Corner id 3 f + k is the corner of face f at its k-th vertex.
    rows, cols = [], []
    for end in (0, 1):
        vertex = edges[:, end]
        left = 3 * pairs[:, 0] + np.argmax(fixed[pairs[:, 0]] == vertex[:, None], axis=1)
        right = 3 * pairs[:, 1] + np.argmax(fixed[pairs[:, 1]] == vertex[:, None], axis=1)
        rows.append(left)
        cols.append(right)
    i, j = np.concatenate(rows), np.concatenate(cols)
    graph = coo_matrix((np.ones(len(i)), (i, j)), shape=(3 * count, 3 * count))
    _, label = connected_components(graph, directed=False)
    # Relabel in order of first appearance, so the output does not depend on scipy's numbering.
    _, first, label = np.unique(label, return_index=True, return_inverse=True)
    corners_vertex = fixed.reshape(-1)
    out_positions = points[corners_vertex[first]]
    summed = np.zeros((len(first), 3))
    np.add.at(summed, label, weighted.reshape(-1, 3))
    length = np.linalg.norm(summed, axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        out_normals = summed / length  # 0/0 where only degenerate faces meet: repair() fixes it
    return MeshData(out_positions, out_normals, label.reshape(count, 3)), flipped


def _corner_weighted_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(T, 3, 3): each triangle's unit normal times its angle at each corner."""
    corners = points[triangles]
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = np.cross(b - a, c - a)
        unit /= np.linalg.norm(unit, axis=1, keepdims=True)
    angles = np.empty((len(triangles), 3))
    for k in range(3):
        e1 = corners[:, (k + 1) % 3] - corners[:, k]
        e2 = corners[:, (k + 2) % 3] - corners[:, k]
        # atan2(|e1 x e2|, e1 . e2): accurate for small and near-straight angles alike.
        angles[:, k] = np.arctan2(np.linalg.norm(np.cross(e1, e2), axis=1),
                                  np.einsum("ij,ij->i", e1, e2))
    weighted = np.nan_to_num(unit[:, None, :] * angles[:, :, None])  # degenerate: 0
    return weighted


def consistent_winding(points: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, int]:
    """Faces wound alike across every shared edge, each closed piece outward,
    and how many were reversed.

    Two faces sharing an edge agree when they run along it in opposite
    directions. Each face gets an orientation s = +1 or -1 such that s_f s_g
    is +1 across an agreeing edge and -1 across a disagreeing one, propagated
    from a root through a breadth-first spanning tree of the face graph
    (scipy's), the product along each tree path taken by pointer jumping in
    numpy: trimesh's own repair walks the graph in networkx, minutes for a
    million faces. A closed piece whose signed volume is then negative is
    inside out, and turned round as a whole.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import (
        breadth_first_order,
        connected_components,
    )

    count = len(faces)
    start = faces.reshape(-1)
    end = np.roll(faces, -1, axis=1).reshape(-1)
    owner = np.repeat(np.arange(count), 3)
    low, high = np.minimum(start, end), np.maximum(start, end)
    order = np.lexsort((high, low))
    low, high, owner, forward = low[order], high[order], owner[order], (start < end)[order]
    # Consecutive half-edges of the same undirected edge: the faces that share it.
    same = (low[1:] == low[:-1]) & (high[1:] == high[:-1])
    left, right = owner[:-1][same], owner[1:][same]
    agree = forward[:-1][same] != forward[1:][same]
    # Two faces sharing more than one edge (a doubled face) are joined once.
    _, once = np.unique(np.minimum(left, right) * count + np.maximum(left, right),
                        return_index=True)
    left, right, agree = left[once], right[once], agree[once]
    # How many faces meet at each edge: exactly two everywhere means closed.
    starts = np.flatnonzero(np.r_[True, ~((low[1:] == low[:-1]) & (high[1:] == high[:-1]))])
    uses = np.diff(np.r_[starts, len(low)])
    open_faces = np.zeros(count, dtype=bool)
    open_faces[owner[starts[uses != 2]]] = True

    pieces, piece = connected_components(
        coo_matrix((np.ones(len(left)), (left, right)), shape=(count, count)), directed=False)
    # One extra root node joined to the first face of each piece: one search covers all.
    root = count
    firsts = np.unique(piece, return_index=True)[1]
    rows = np.r_[left, right, np.full(len(firsts), root)]
    cols = np.r_[right, left, firsts]
    sign = np.r_[np.where(agree, 1, 2), np.where(agree, 1, 2), np.ones(len(firsts), int)]
    graph = coo_matrix((sign, (rows, cols)), shape=(count + 1, count + 1)).tocsr()
    visit, parent = breadth_first_order(graph, root, directed=True, return_predecessors=True)
    visit = visit[1:]  # every face; the root came first
    # Each face's orientation relative to its parent in the tree, then to the
    # root: the product along the path, by pointer jumping (log-depth passes).
    orientation = np.ones(count + 1, dtype=np.int64)
    relation = np.asarray(graph[parent[visit], visit]).reshape(-1)  # 1 agree, 2 disagree
    orientation[visit] = np.where(relation == 1, 1, -1)
    up = np.full(count + 1, root, dtype=np.int64)
    up[visit] = parent[visit]
    while (up != root).any():
        orientation, up = orientation * orientation[up], up[up]
    flip = orientation[:count] < 0
    out = faces.copy()
    out[flip] = out[flip][:, ::-1]
    # Inside-out closed pieces: negative signed volume (the divergence theorem).
    a, b, c = (points[out[:, k]] for k in range(3))
    volume = np.bincount(piece, weights=np.einsum("ij,ij->i", a, np.cross(b, c)),
                         minlength=pieces)
    closed = np.bincount(piece, weights=open_faces, minlength=pieces) == 0
    inside_out = (volume < 0.0) & closed
    turn = inside_out[piece]
    out[turn] = out[turn][:, ::-1]
    return out, int((flip ^ turn).sum())
