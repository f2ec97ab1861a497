"""Offscreen pictures of meshes and assets (VTK, EGL when there is no display).

One call makes one PNG::

    from SARWorkbench.ops.render import render_png, slab_boxes
    render_png(asset, "sofa.png")                          # an io Asset, its own textures
    render_png(asset, "sofa-260.png", mesh=resized)        # the same asset, resized geometry
    render_png(mesh, "box.png", texture="checker.png")     # a core Mesh with UVs and an image
    render_png(mesh, "slabs.png", boxes=slab_boxes(an, "x"))   # slabs as translucent yellow boxes

The camera is fixed (front, right, above: an isometric-ish view), so pictures of one model at
different sizes compare side by side; pass the same ``bounds`` to give them the same scale too.
:func:`compose_png` puts several pictures in a row with captions.

VTK is imported when a picture is made, never at import time of this module.
"""

import io as _io
import os
import sys
import threading
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..io import atomic_write

#: Direction from the model's centre to the eye, in a Z-up frame (x right, y away, z up):
#: in front of the model (-y), to its right (+x) and above it, so the front, one side and the
#: top all show.
VIEW_DIRECTION = np.array([0.75, -1.45, 0.85])

#: Translucent yellow of the slab boxes (the paper's Figure 5) and its opacity.
BOX_COLOR = (1.0, 0.84, 0.0)
BOX_OPACITY = 0.28
BOX_OUTLINE = (0.85, 0.6, 0.0)

#: Render this many times larger, then shrink: anti-aliasing that works on every EGL driver.
SUPERSAMPLE = 2

#: Surface colour where a part has neither texture nor material colour.
DEFAULT_COLOR = (0.78, 0.78, 0.76)


def render_png(source, path=None, *, mesh=None, texture=None, boxes=None, size=(800, 600),
               up="auto", bounds=None, background=(1.0, 1.0, 1.0), color=None, edges=False,
               zoom=1.0, marks=None):
    """Render a mesh or an asset with its textures to a PNG.

    Parameters
    ----------
    source : core Mesh, io Asset, trimesh.Trimesh or trimesh.Scene
        What to draw. An Asset draws each part with its own material (texture image or colour).
    path : str or Path, optional
        Where to write the PNG. Without it nothing is written.
    mesh : core Mesh, optional
        For an Asset source: geometry (and UVs) to draw instead of ``source.mesh``, same vertex
        count and order (a resize of it).
    texture : str, Path, PIL.Image or (h, w, 3|4) uint8 array, optional
        Image for a core Mesh with UVs (repeats outside [0, 1]); for an Asset it replaces every
        part's own texture where the part has UVs.
    boxes : sequence of (2, 3) or (8, 3) float, optional
        Boxes drawn translucent yellow: (lo, hi) corners of an axis-aligned box, or 8 corners in
        the order of :func:`slab_boxes` (for a box in a rotated frame).
    size : (int, int)
        Width and height of the picture in pixels.
    up : "auto", "z" or "y"
        The model's up axis. "auto" takes "y" for glTF and for OBJ-like assets whose y extent is
        the largest share of height cues (see :func:`guess_up`), "z" otherwise.
    bounds : (2, 3) float, optional
        Box the camera frames (default: the drawn geometry and boxes). Give two pictures the
        same bounds to draw them at the same scale.
    background : (3,) float
        RGB in 0..1.
    color : (3,) float, optional
        Override the surface colour of untextured parts.
    edges : bool
        Draw triangle edges too (thin dark lines), for wireframe-style figures.
    zoom : float
        Above 1 moves the camera closer.
    marks : sequence of Mark, optional
        Boxes of their own colour and opacity, each with an optional label written beside its
        centre (functional surfaces, dimensions: :mod:`SARWorkbench.ops.function_picture`).

    Returns
    -------
    bytes
        The PNG file's content.
    """
    from PIL import Image

    parts = _parts(source, mesh, texture)
    if not parts:
        raise ValueError("nothing to render: the source has no triangles")
    boxes = [Mark(_box_corners(b), BOX_COLOR, BOX_OPACITY) for b in (boxes or [])]
    boxes += [m._replace(corners=_box_corners(m.corners)) for m in (marks or [])]
    if up == "auto":
        up = guess_up(source)
    if up not in ("y", "z"):
        raise ValueError(f"up must be 'auto', 'y' or 'z', got {up!r}")
    width, height = int(size[0]), int(size[1])
    if width < 8 or height < 8:
        raise ValueError(f"size must be at least 8 x 8 pixels, got {size!r}")
    if bounds is None:
        points = np.vstack([p[0] for p in parts] + [m.corners for m in boxes])
        bounds = np.array([points.min(axis=0), points.max(axis=0)])
    bounds = np.asarray(bounds, dtype=np.float64).reshape(2, 3)
    pixels, places = _render(parts, boxes, (width * SUPERSAMPLE, height * SUPERSAMPLE), up, bounds,
                             background, color, edges, zoom)
    image = Image.fromarray(pixels).resize((width, height), Image.LANCZOS)
    _write_labels(image, [(m, xy / SUPERSAMPLE) for m, xy in zip(boxes, places) if m.label])
    return _png(image, path)


class Mark(NamedTuple):
    """A box drawn in a colour of its own, with an optional label.

    corners : (2, 3) or (8, 3) float
        As ``boxes`` takes them, in the mesh's coordinates.
    color : (3,) float
        RGB in 0..1 (the outline is drawn darker).
    opacity : float
    label : str or None
        Written in the picture, in the box's colour, just right of ``label_at``.
    label_at : (3,) float or None
        Where the label goes, in the mesh's coordinates; None: the box's centre.
    """

    corners: object
    color: tuple
    opacity: float
    label: str = None
    label_at: object = None


#: Label text height in pixels of the final picture, and the halo around it that keeps it
#: readable on the model.
LABEL_PIXELS = 13
LABEL_HALO = 2


def _write_labels(image, placed):
    """Write each mark's label at its (x, y) pixel (from the picture's top left), left-aligned
    just right of it, in the mark's colour darkened, on a white halo."""
    if not placed:
        return
    from PIL import ImageDraw, ImageFont

    font = ImageFont.load_default(size=LABEL_PIXELS)
    draw = ImageDraw.Draw(image)
    for mark, (x, y) in placed:
        ink = tuple(int(255 * 0.6 * c) for c in mark.color)
        draw.text((x + 6, y - LABEL_PIXELS / 2), mark.label, fill=ink, font=font, stroke_width=LABEL_HALO,
                  stroke_fill=(255, 255, 255))


def slab_boxes(analysis, axis, active_only=True, pad=0.01):
    """Boxes of an axis' slabs, for ``render_png(..., boxes=...)``.

    Parameters
    ----------
    analysis : core Analysis
    axis : "x", "y", "z" or 0, 1, 2
    active_only : bool
        Only the slabs that stretch.
    pad : float
        The boxes stand out of the part by this share of its size on the other two axes, so
        their faces do not fight with the part's own.

    Returns
    -------
    list of (8, 3) float
        Corners in the mesh's coordinates (the analysis frame turned back when it has one).
    """
    part = analysis.axis(axis)
    i = "xyz".index(part.name)
    lo = np.array([a.lo for a in analysis.axes], dtype=np.float64)
    hi = np.array([a.hi for a in analysis.axes], dtype=np.float64)
    margin = pad * (hi - lo).max()
    out = []
    for slab in part.slabs:
        if active_only and not slab.active:
            continue
        b_lo, b_hi = lo - margin, hi + margin
        b_lo[i], b_hi[i] = slab.lo, slab.hi
        corners = _box_corners(np.array([b_lo, b_hi]))
        if analysis.frame is not None:
            corners = corners @ analysis.frame  # frame rows are its axes in mesh coordinates
        out.append(corners)
    return out


def compose_png(images, path=None, labels=None, columns=None, background=(255, 255, 255), gap=12,
                font_px=22):
    """Put pictures in a grid (one row by default), each with a caption under it.

    Parameters
    ----------
    images : sequence of bytes (PNG), str, Path or PIL.Image
    path : str or Path, optional
    labels : sequence of str, optional
    columns : int, optional
        Pictures per row (all in one row when not given).

    Returns
    -------
    bytes
        The PNG.
    """
    from PIL import Image, ImageDraw, ImageFont

    pictures = [_as_image(im).convert("RGB") for im in images]
    labels = list(labels or [""] * len(pictures))
    columns = len(pictures) if not columns else max(1, min(int(columns), len(pictures)))
    rows = -(-len(pictures) // columns)
    try:
        font = ImageFont.truetype("DejaVuSans.ttf", font_px)
    except OSError:
        font = ImageFont.load_default()
    caption = font_px + gap if any(labels) else 0
    cell_w = max(p.width for p in pictures)
    cell_h = max(p.height for p in pictures) + caption
    sheet = Image.new("RGB", (columns * cell_w + (columns + 1) * gap, rows * cell_h + (rows + 1) * gap),
                      background)
    draw = ImageDraw.Draw(sheet)
    for k, (picture, label) in enumerate(zip(pictures, labels)):
        x = gap + (k % columns) * (cell_w + gap)
        y = gap + (k // columns) * (cell_h + gap)
        sheet.paste(picture, (x + (cell_w - picture.width) // 2, y))
        if label:
            text_width = draw.textlength(label, font=font)
            draw.text((x + (cell_w - text_width) / 2, y + picture.height + gap // 2), label,
                      fill=(30, 30, 30), font=font)
    return _png(sheet, path)


def _png(image, path):
    """PNG bytes of a PIL image, also written (atomically) to path when one is given."""
    buffer = _io.BytesIO()
    # zlib's default level: optimize (level 9 and a search of filters) took 3.7x the time for
    # files 4% smaller (a 320 x 240 thumbnail: 53 ms against 14 ms)
    image.save(buffer, format="PNG")
    data = buffer.getvalue()
    if path is not None:
        atomic_write(path, data)
    return data


def guess_up(source):
    """The up axis to assume: "y" for assets read from glTF (Y-up by the format) and OBJ (Y-up
    by the habit of asset stores and Sweet Home 3D), "z" otherwise (FreeCAD, STEP, core meshes).
    A guess: pass ``up`` to :func:`render_png` when you know."""
    path = getattr(source, "path", None)
    if path is not None and Path(path).suffix.lower() in (".glb", ".gltf", ".obj"):
        return "y"
    return "z"


def _as_image(item):
    from PIL import Image

    if isinstance(item, Image.Image):
        return item
    if isinstance(item, (bytes, bytearray)):
        return Image.open(_io.BytesIO(item))
    if isinstance(item, np.ndarray):
        return Image.fromarray(np.asarray(item, dtype=np.uint8))
    return Image.open(str(item))


def _box_corners(box):
    """(8, 3) corners of a (2, 3) lo/hi box, or an (8, 3) array as it is."""
    box = np.asarray(box, dtype=np.float64)
    if box.shape == (8, 3):
        return box
    if box.shape != (2, 3):
        raise ValueError(f"a box is (2, 3) lo/hi corners or (8, 3) corners, got shape {box.shape}")
    lo, hi = box
    # bit k of the corner index picks hi on axis k
    index = np.arange(8)
    pick = np.stack([(index >> k) & 1 for k in range(3)], axis=1).astype(bool)
    return np.where(pick, hi, lo)


def _parts(source, mesh, texture):
    """Drawable pieces: (vertices, faces, uvs or None, image or None, rgb or None)."""
    # a trimesh object exists only where trimesh was imported: drawing a core Mesh (a catalogue's
    # thumbnails) does not pay for importing it (and scipy)
    trimesh = sys.modules.get("trimesh")
    is_trimesh = trimesh is not None and isinstance(source, trimesh.Trimesh)
    override = None if texture is None else _as_image(texture)
    if hasattr(source, "vertices") and hasattr(source, "faces") and not is_trimesh:
        # a core Mesh
        return [(np.asarray(source.vertices), np.asarray(source.faces),
                 None if source.uvs is None else np.asarray(source.uvs), override, None)]
    if is_trimesh:
        return [_trimesh_part(source, np.asarray(source.vertices), override)]
    if trimesh is not None and isinstance(source, trimesh.Scene):
        out = []
        for node in source.graph.nodes_geometry:
            transform, key = source.graph[node]
            geometry = source.geometry[key]
            if isinstance(geometry, trimesh.Trimesh) and len(geometry.faces):
                v = np.asarray(geometry.vertices) @ transform[:3, :3].T + transform[:3, 3]
                out.append(_trimesh_part(geometry, v, override))
        return out
    if hasattr(source, "parts") and hasattr(source, "mesh"):
        # an io Asset
        drawn = source.mesh if mesh is None else mesh
        if drawn.num_vertices != source.mesh.num_vertices:
            raise ValueError("mesh must be a resize of the asset's mesh (same vertex count)")
        if source.scene is None or not source.parts:
            return [(np.asarray(drawn.vertices), np.asarray(drawn.faces),
                     None if drawn.uvs is None else np.asarray(drawn.uvs), override, None)]
        out = []
        for part in source.parts:
            geometry = source.scene.geometry[part.geometry]
            faces = np.asarray(drawn.faces[part.faces]) - part.vertices.start
            uvs = np.asarray(drawn.uvs[part.vertices]) if part.has_uv and drawn.uvs is not None else None
            image, rgb = _material(geometry)
            if override is not None and uvs is not None:
                image = override
            out.append((np.asarray(drawn.vertices[part.vertices]), faces, uvs, image, rgb))
        return out
    raise TypeError(f"cannot render a {type(source).__name__}: give a Mesh, an Asset, a trimesh "
                    "Trimesh or Scene")


def _trimesh_part(geometry, vertices, override):
    uv = getattr(geometry.visual, "uv", None)
    uv = np.asarray(uv) if uv is not None and len(uv) == len(vertices) else None
    image, rgb = _material(geometry)
    if override is not None and uv is not None:
        image = override
    return (vertices, np.asarray(geometry.faces), uv, image, rgb)


def _material(geometry):
    """(texture image or None, rgb colour or None) of a trimesh geometry."""
    visual = geometry.visual
    material = getattr(visual, "material", None)
    if material is None:
        try:
            colors = np.asarray(visual.face_colors)
            return None, tuple(colors[:, :3].mean(axis=0) / 255.0)
        except Exception:  # visuals without colours
            return None, None
    image = getattr(material, "image", None)
    if image is None:
        image = getattr(material, "baseColorTexture", None)
    rgb = None
    main = getattr(material, "main_color", None)
    if main is not None:
        rgb = tuple(np.asarray(main[:3], dtype=np.float64) / 255.0)
    return image, rgb


_WINDOWS = threading.local()


def _render_window(width, height):
    """One offscreen window per size and thread, kept: making one costs more than a render.

    Per thread, because an OpenGL context belongs to the thread that made it (a Dask worker
    runs tasks on several threads of one process)."""
    windows = _WINDOWS.__dict__.setdefault("by_size", {})
    if (width, height) not in windows:
        windows[(width, height)] = _new_render_window(width, height)
    return windows[(width, height)]


def _new_render_window(width, height):
    # EGL first: no X server here, and the X window class only prints a warning before failing
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    from vtkmodules.vtkCommonCore import vtkLogger, vtkOutputWindow

    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_ERROR)
    vtkOutputWindow.GetInstance().SetDisplayModeToNever()
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL classes)
    from vtkmodules.vtkRenderingCore import vtkRenderWindow

    window = None
    try:
        from vtkmodules.vtkRenderingOpenGL2 import vtkEGLRenderWindow
        window = vtkEGLRenderWindow()
    except ImportError:
        window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    # no multisampling: the picture is drawn SUPERSAMPLE times larger and shrunk, which smooths
    # the edges as well; Mesa's software rasteriser took 2.4x the processor time with both
    window.SetMultiSamples(0)
    window.SetSize(width, height)
    return window


def _render(parts, boxes, size, up, bounds, background, color, edges, zoom):
    # the window first: it registers the OpenGL classes, and mappers or textures made before
    # that are abstract ones that draw nothing
    window = _render_window(*size)
    import vtkmodules.vtkInteractionStyle  # noqa: F401
    import vtkmodules.vtkRenderingFreeType  # noqa: F401
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray, vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkFiltersCore import vtkPolyDataNormals
    from vtkmodules.vtkRenderingCore import (
        vtkActor,
        vtkLight,
        vtkPolyDataMapper,
        vtkRenderer,
        vtkTexture,
        vtkWindowToImageFilter,
    )

    # the camera works in a Z-up frame; a Y-up model is turned (x, y, z) -> (x, -z, y) for it
    turn = np.eye(3) if up == "z" else np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])

    renderer = vtkRenderer()
    renderer.SetBackground(*background)
    textures = {}

    def polydata(vertices, faces, uvs=None):
        data = vtkPolyData()
        points = vtkPoints()
        points.SetData(numpy_to_vtk(np.ascontiguousarray(vertices @ turn.T, dtype=np.float64), deep=True))
        data.SetPoints(points)
        faces = np.asarray(faces, dtype=np.int64)
        cells = vtkCellArray()
        offsets = np.arange(0, 3 * len(faces) + 1, 3, dtype=np.int64)
        cells.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True),
                      numpy_to_vtkIdTypeArray(np.ascontiguousarray(faces.ravel()), deep=True))
        data.SetPolys(cells)
        if uvs is not None:
            tcoords = numpy_to_vtk(np.ascontiguousarray(uvs, dtype=np.float64), deep=True)
            tcoords.SetName("uv")
            data.GetPointData().SetTCoords(tcoords)
        return data

    for vertices, faces, uvs, image, rgb in parts:
        if not len(faces):
            continue
        normals = vtkPolyDataNormals()
        normals.SetInputData(polydata(vertices, faces, uvs if image is not None else None))
        normals.SetFeatureAngle(35.0)
        normals.SplittingOn()
        normals.ConsistencyOff()
        normals.AutoOrientNormalsOff()
        mapper = vtkPolyDataMapper()
        mapper.SetInputConnection(normals.GetOutputPort())
        actor = vtkActor()
        actor.SetMapper(mapper)
        prop = actor.GetProperty()
        prop.SetAmbient(0.25)
        prop.SetDiffuse(0.8)
        prop.SetSpecular(0.08)
        prop.BackfaceCullingOff()
        if image is not None and uvs is not None:
            key = id(image)
            if key not in textures:
                textures[key] = _vtk_texture(image, vtkTexture, numpy_to_vtk)
            actor.SetTexture(textures[key])
            prop.SetColor(1.0, 1.0, 1.0)
        else:
            prop.SetColor(*(color or rgb or DEFAULT_COLOR))
        if edges:
            prop.EdgeVisibilityOn()
            prop.SetEdgeColor(0.15, 0.15, 0.15)
            prop.SetLineWidth(1.0)
        renderer.AddActor(actor)

    box_faces = np.array([[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
                          [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]])
    box_edges = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7),
                 (0, 4), (1, 5), (2, 6), (3, 7)]
    for mark in boxes:
        corners = mark.corners
        mapper = vtkPolyDataMapper()
        mapper.SetInputData(polydata(corners, box_faces))
        actor = vtkActor()
        actor.SetMapper(mapper)
        actor.GetProperty().SetColor(*mark.color)
        actor.GetProperty().SetOpacity(mark.opacity)
        actor.GetProperty().SetAmbient(0.6)
        renderer.AddActor(actor)
        outline = vtkPolyData()
        points = vtkPoints()
        points.SetData(numpy_to_vtk(np.ascontiguousarray(corners @ turn.T), deep=True))
        outline.SetPoints(points)
        lines = vtkCellArray()
        for a, b in box_edges:
            lines.InsertNextCell(2)
            lines.InsertCellPoint(a)
            lines.InsertCellPoint(b)
        outline.SetLines(lines)
        mapper = vtkPolyDataMapper()
        mapper.SetInputData(outline)
        actor = vtkActor()
        actor.SetMapper(mapper)
        # the outline a shade darker than the box (the slabs' yellow: an amber line)
        actor.GetProperty().SetColor(*(BOX_OUTLINE if tuple(mark.color) == BOX_COLOR
                                       else tuple(0.7 * c for c in mark.color)))
        actor.GetProperty().SetLineWidth(2.0 * SUPERSAMPLE)
        renderer.AddActor(actor)

    # camera: fixed direction; distance so that the framed box's corners fill the picture
    box = _box_corners(bounds) @ turn.T
    centre = 0.5 * (box.min(axis=0) + box.max(axis=0))
    direction = VIEW_DIRECTION / np.linalg.norm(VIEW_DIRECTION)
    right = np.cross(direction, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    view_up = np.cross(right, direction)
    view_angle = 30.0  # vertical, degrees
    tan_v = np.tan(np.radians(view_angle / 2))
    tan_h = tan_v * size[0] / size[1]
    offset = box - centre
    across, upward, toward = offset @ right, offset @ view_up, offset @ direction
    # a corner at depth t toward the eye needs distance >= t + |x| / tan
    need = np.maximum(np.abs(across) / tan_h, np.abs(upward) / tan_v) + toward
    distance = max(float(need.max()), 1e-9) * 1.08 / max(zoom, 1e-6)
    camera = renderer.GetActiveCamera()
    camera.SetFocalPoint(*centre)
    camera.SetPosition(*(centre + direction * distance))
    camera.SetViewUp(*view_up)
    camera.SetViewAngle(view_angle)
    renderer.ResetCameraClippingRange()

    renderer.RemoveAllLights()
    for position, intensity in (((0.6, -1.0, 1.3), 0.75), ((-1.0, -0.4, 0.6), 0.35),
                                ((0.3, 1.0, 0.5), 0.2)):
        light = vtkLight()
        light.SetLightTypeToSceneLight()
        light.SetPosition(*(centre + np.asarray(position) * distance))
        light.SetFocalPoint(*centre)
        light.SetIntensity(intensity)
        renderer.AddLight(light)

    window.SetAlphaBitPlanes(1)
    window.GetRenderers().RemoveAllItems()
    window.AddRenderer(renderer)
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    image = grab.GetOutput()
    width, height, _ = image.GetDimensions()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(height, width, -1)[::-1]
    pixels = np.array(pixels[:, :, :3])  # a copy: the window's buffer is reused by the next render
    # where each box's centre lands in the picture (pixels from the top left), for its label
    places = []
    for mark in boxes:
        at = mark.corners.mean(axis=0) if mark.label_at is None else np.asarray(mark.label_at, dtype=np.float64)
        renderer.SetWorldPoint(*(at @ turn.T), 1.0)
        renderer.WorldToDisplay()
        x, y, _ = renderer.GetDisplayPoint()
        places.append(np.array([x, size[1] - y]))
    window.RemoveRenderer(renderer)
    return pixels, places


def _vtk_texture(image, vtkTexture, numpy_to_vtk):
    from vtkmodules.vtkCommonDataModel import vtkImageData

    picture = _as_image(image).convert("RGB")
    pixels = np.asarray(picture, dtype=np.uint8)[::-1]  # VTK images start at the bottom row
    height, width = pixels.shape[:2]
    data = vtkImageData()
    data.SetDimensions(width, height, 1)
    scalars = numpy_to_vtk(np.ascontiguousarray(pixels.reshape(-1, 3)), deep=True)
    scalars.SetName("rgb")
    data.GetPointData().SetScalars(scalars)
    texture = vtkTexture()
    texture.SetInputData(data)
    texture.InterpolateOn()
    texture.MipmapOn()
    texture.RepeatOn()
    texture.EdgeClampOff()
    return texture
