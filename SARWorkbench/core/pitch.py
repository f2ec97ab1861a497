"""Patterns kept at their pitch: elements added or removed so a row fills its span as before.

A resize with ``patterns="pitch"`` first makes the regular map (:mod:`.patterns`: elements whole,
gaps equal), then lays each resized pattern of separate parts out again. With the element's
length e (after the map), the base gap g and pitch p = e + g, the row's region R after the map
(from its first element's start to its last element's end, widened by one gap at an end where
the base row had one gap of free space before the next protected range: a post, an end of the
axis), the count is the one whose equal gaps come nearest g:

    margins at both ends:   m = round((|R| - g) / p),   g' = (|R| - m e) / (m + 1)
    no margins:             m = round((|R| + g) / p),   g' = (|R| - m e) / (m - 1)

and element j is a copy of the first element (its triangles, UVs), moved along the axis to
start at r_0 + g' + j (e + g') (with margins) or r_0 + j (e + g'). Only patterns of separate
parts are laid out again (a protected range inside a solid has no triangles of its own to
copy); they stay regular.
"""

import numpy as np

from .mesh import Mesh


def pitch_counts(region, element, gap, margins):
    """The count and gap of a row laid out at its pitch in a region (see the module docstring).

    Parameters
    ----------
    region : float
        |R| (mesh unit).
    element, gap : float
        Element length after the map and the base gap.
    margins : bool
        The row has a gap of free space at both ends.

    Returns
    -------
    count : int
    new_gap : float
    """
    pitch = element + gap
    if margins:
        count = max(1, int(round((region - gap) / pitch)))
        return count, (region - count * element) / (count + 1)
    count = max(2, int(round((region + gap) / pitch)))
    return count, (region - count * element) / (count - 1)


def row_layout(pattern, axis_map):
    """Where a row's elements go laid out at its pitch (see the module docstring).

    Parameters
    ----------
    pattern : Pattern
        A row of the analysis.
    axis_map : AxisMap
        Its axis' map.

    Returns
    -------
    count : int
    new_gap : float
    offsets : (count,) float or None
        Each copy's shift along the axis from the first element's place after the map (mesh
        unit); None when the count stays or no gap is left.
    """
    el = pattern.elements
    gap = float(np.mean(pattern.gaps))
    left = gap if pattern.margins[0] else 0.0
    right = gap if pattern.margins[1] else 0.0
    r0, r1 = axis_map(el[0, 0] - left), axis_map(el[-1, 1] + right)
    element = axis_map(el[0, 1]) - axis_map(el[0, 0])
    number, new_gap = pitch_counts(r1 - r0, element, gap, all(pattern.margins))
    if number == pattern.count or new_gap <= 0:
        return number, new_gap, None
    start = r0 + (new_gap if all(pattern.margins) else 0.0)
    return number, new_gap, start + np.arange(number) * (element + new_gap) - axis_map(el[0, 0])


def pitch_layout(analysis, resized, maps):
    """The resized mesh with its patterns of parts laid out at their pitch.

    Parameters
    ----------
    analysis : Analysis
        The regular analysis the mesh was resized with.
    resized : Mesh
        ``resize(analysis.mesh, analysis, ...)``'s result.
    maps : tuple of 3 AxisMap, or None
        The sizes' maps (None for a resize by named dimensions: kept regular).

    Returns
    -------
    mesh : Mesh
        New vertices and faces where a pattern gained or lost elements, else ``resized``.
    vertex_source : (n',) int64
        The analysed mesh's vertex each new vertex copies.
    face_source : (m',) int64
        The analysed mesh's triangle each new triangle copies (its material, its part).
    """
    vertices = np.asarray(resized.vertices)
    faces = np.asarray(resized.faces)
    vertex_source = np.arange(len(vertices))
    face_source = np.arange(len(faces))
    if maps is None:
        return resized, vertex_source, face_source
    todo = [(i, p) for i, m in enumerate(maps) if m.delta for p in analysis.axes[i].patterns
            if p.source == "parts" and p.regular]
    if not todo:
        return resized, vertex_source, face_source
    parts = analysis.context().parts
    dropped_faces = np.zeros(len(faces), bool)
    new_vertices, new_uvs, new_faces, new_vsource, new_fsource = [], [], [], [], []
    count = len(vertices)
    taken = set()
    uvs = None if resized.uvs is None else np.asarray(resized.uvs)
    for i, pattern in todo:
        if taken & set(pattern.parts.tolist()):
            continue  # a part in rows along two axes is laid out along the first only
        number, _, offset = row_layout(pattern, maps[i])
        if offset is None:
            continue
        taken |= set(pattern.parts.tolist())
        first = int(pattern.parts[0])
        in_pattern = np.isin(parts.face_part, pattern.parts)
        dropped_faces |= in_pattern
        own_faces = np.flatnonzero(parts.face_part == first)
        own_vertices = np.unique(faces[own_faces])
        local = np.searchsorted(own_vertices, faces[own_faces])
        direction = np.eye(3)[i] if analysis.frame is None else analysis.frame[i]
        # (m copies, v vertices, 3): the first element moved along the axis, one copy per place
        copies = vertices[own_vertices][None, :, :] + offset[:, None, None] * direction[None, None, :]
        new_vertices.append(copies.reshape(-1, 3))
        if uvs is not None:
            new_uvs.append(np.tile(uvs[own_vertices], (number, 1)))
        new_faces.append((local[None, :, :] + count + len(own_vertices) * np.arange(number)[:, None, None])
                         .reshape(-1, 3))
        new_vsource.append(np.tile(own_vertices, number))
        new_fsource.append(np.tile(own_faces, number))
        count += number * len(own_vertices)
    if not new_faces:
        return resized, vertex_source, face_source
    kept = np.flatnonzero(~dropped_faces)
    all_vertices = np.vstack([vertices] + new_vertices)
    all_faces = np.vstack([faces[kept]] + new_faces)
    all_uvs = None if uvs is None else np.vstack([uvs] + new_uvs)
    vertex_source = np.r_[vertex_source, np.concatenate(new_vsource)]
    face_source = np.r_[kept, np.concatenate(new_fsource)]
    # the dropped elements' vertices go: a mesh holds only what its triangles use
    used = np.zeros(len(all_vertices), bool)
    used[all_faces.ravel()] = True
    was_used = np.zeros(len(vertices), bool)
    was_used[faces.ravel()] = True
    used[:len(vertices)] |= ~was_used  # vertices no triangle used before stay as they were
    renumber = np.cumsum(used) - 1
    out = Mesh(all_vertices[used], renumber[all_faces], None if all_uvs is None else all_uvs[used])
    return out, vertex_source[used], face_source
