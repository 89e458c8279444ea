"""Meshes of the wedge: the solid's triangulation read from OpenCascade, and STL and 3MF files.

:func:`triangulation` meshes a solid with an absolute tolerance and reads each face's nodes and
triangles from OpenCascade into NumPy arrays (one call per node and per triangle, no Python objects
per point; build123d's ``tessellate`` makes a ``Vector`` of each); :func:`merge_vertices` joins the
faces' copies of a shared point. The files are written and read with NumPy alone.
"""

from __future__ import annotations

import numpy as np

from ..constants import MESH_TOLERANCE_RANGE
from ..errors import ParameterError
from ..validation import check_scalar

__all__ = [
    "mesh_tolerance",
    "triangulation",
    "read_triangulation",
    "merge_vertices",
    "write_stl",
    "write_3mf",
    "read_stl",
]


def mesh_tolerance(tolerance) -> float:
    """``tolerance`` if it lies in :data:`~castorlab.constants.MESH_TOLERANCE_RANGE`, else a ParameterError.

    Parameters
    ----------
    tolerance : float, m
        Largest distance of an exported mesh from the exact surface.

    Returns
    -------
    float, m
        ``tolerance``.
    """
    tolerance = check_scalar("tolerance", tolerance, "positive", kind="length")
    finest, coarsest = MESH_TOLERANCE_RANGE
    if not finest <= tolerance <= coarsest:
        raise ParameterError(
            f"tolerance = {tolerance!r} m is not allowed; a mesh tolerance is from {finest} m to {coarsest} m"
        )
    return tolerance


def triangulation(shape, tolerance: float, angular_tolerance: float):
    """Mesh an OpenCascade shape and read its triangles: ``(vertices, triangles)`` in the shape's units.

    Parameters
    ----------
    shape : OCP.TopoDS.TopoDS_Shape
        The shape (build123d's ``Solid.wrapped``); its old triangulation is removed first.
    tolerance : float
        Largest distance between the mesh and the exact surface, in the shape's units (absolute,
        not relative to each edge's size as build123d's own exporters make it).
    angular_tolerance : float, rad
        Largest angle between neighboring facets on curved surfaces.

    Returns
    -------
    tuple of ndarray
        Vertices (n, 3), the faces' nodes one after the other (a point on an edge shared by two
        faces is there twice), and triangles (m, 3) of vertex indices, oriented outward.
    """
    from OCP.BRepMesh import BRepMesh_IncrementalMesh
    from OCP.BRepTools import BRepTools

    BRepTools.Clean_s(shape)
    BRepMesh_IncrementalMesh(shape, tolerance, False, angular_tolerance, True)
    return read_triangulation(shape)


def read_triangulation(shape):
    """The triangles of an OpenCascade shape's present mesh, read face by face into arrays.

    Parameters
    ----------
    shape : OCP.TopoDS.TopoDS_Shape
        A meshed shape (:func:`triangulation` meshes one); a face without a mesh is left out.

    Returns
    -------
    tuple of ndarray
        Vertices (n, 3) in the shape's units, the faces' nodes one after the other, and triangles
        (m, 3) of vertex indices, oriented outward (a reversed face's triangles turned over).
    """
    from OCP.BRep import BRep_Tool
    from OCP.TopAbs import TopAbs_FACE, TopAbs_REVERSED
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopLoc import TopLoc_Location
    from OCP.TopoDS import TopoDS

    nodes, triangles, count = [], [], 0
    faces = TopExp_Explorer(shape, TopAbs_FACE)
    while faces.More():
        face = TopoDS.Face(faces.Current())
        faces.Next()
        location = TopLoc_Location()
        mesh = BRep_Tool.Triangulation_s(face, location)
        if mesh is None:
            continue
        points = np.array([mesh.Node(i).Coord() for i in range(1, mesh.NbNodes() + 1)], dtype=float)
        corners = np.array([t.Get() for t in mesh.Triangles()], dtype=np.int64).reshape(-1, 3) - 1
        if not location.IsIdentity():
            move = location.Transformation()
            matrix = np.array([[move.Value(row, column) for column in range(1, 5)] for row in range(1, 4)])
            points = points @ matrix[:, :3].T + matrix[:, 3]
        if face.Orientation() == TopAbs_REVERSED:
            corners = corners[:, [0, 2, 1]]
        nodes.append(points.reshape(-1, 3))
        triangles.append(corners + count)
        count += len(points)
    if not nodes:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    return np.concatenate(nodes), np.concatenate(triangles)


def merge_vertices(vertices, triangles, tolerance: float = 1e-9):
    """Merge vertices closer than ``tolerance`` and drop the triangles that collapse.

    Parameters
    ----------
    vertices : ndarray (n, 3)
        Vertex coordinates (m).
    triangles : ndarray (m, 3)
        Vertex indices.
    tolerance : float, m, optional
        Points closer than this are one (default 1e-9 m, far below any mesh tolerance).

    Returns
    -------
    tuple of ndarray
        The merged vertices (m) and the re-indexed triangles (vertex indices, no unit).
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    pairs = cKDTree(vertices).query_pairs(tolerance, output_type="ndarray")
    n = len(vertices)
    graph = (
        coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
        if len(pairs)
        else coo_matrix((n, n))
    )
    _, label = connected_components(graph, directed=False)
    first = np.full(label.max() + 1, -1)
    first[label[::-1]] = np.arange(n)[::-1]  # the first vertex of each group represents it
    merged = vertices[first]
    triangles = label[triangles]
    keep = (
        (triangles[:, 0] != triangles[:, 1])
        & (triangles[:, 1] != triangles[:, 2])
        & (triangles[:, 2] != triangles[:, 0])
    )
    return merged, triangles[keep]


def write_stl(path, vertices, triangles) -> None:
    """Write a triangle mesh as a binary STL file.

    Parameters
    ----------
    path : str or os.PathLike
        Output file.
    vertices : ndarray (n, 3)
        Vertex coordinates (the file has no units; castorlab writes mm).
    triangles : ndarray (m, 3)
        Vertex indices, counter-clockwise seen from outside.
    """
    corners = np.asarray(vertices, dtype=float)[np.asarray(triangles)]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
    data = np.zeros(len(corners), dtype=record)
    data["normal"], data["corners"] = normals, corners
    with open(path, "wb") as stream:
        stream.write(b"castorlab wedge adapter, binary STL, mm".ljust(80, b" "))
        stream.write(np.uint32(len(data)).tobytes())
        stream.write(data.tobytes())


def write_3mf(path, vertices, triangles, *, name: str = "part") -> None:
    """Write a triangle mesh as a 3MF file (core specification, millimeters).

    Parameters
    ----------
    path : str or os.PathLike
        Output file.
    vertices : ndarray (n, 3), mm
        Vertex coordinates; vertices closer than 1e-6 mm are merged.
    triangles : ndarray (m, 3)
        Vertex indices, counter-clockwise seen from outside.
    name : str, optional
        The object's name in the file.
    """
    import zipfile
    from xml.sax.saxutils import quoteattr

    unique, triangles = merge_vertices(np.asarray(vertices, dtype=float), np.asarray(triangles), 1e-6)
    vertex_xml = "".join(f'<vertex x="{x:.12g}" y="{y:.12g}" z="{z:.12g}"/>' for x, y, z in unique)
    triangle_xml = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in triangles)
    model = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<model unit="millimeter" xml:lang="en-US" '
        'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">'
        f'<metadata name="Application">castorlab</metadata><resources>'
        f'<object id="1" type="model" name={quoteattr(name)}><mesh><vertices>{vertex_xml}</vertices>'
        f"<triangles>{triangle_xml}</triangles></mesh></object></resources>"
        '<build><item objectid="1"/></build></model>'
    )
    types = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
        '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
        '<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>'
        "</Types>"
    )
    rels = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
        '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
        'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>'
    )
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("[Content_Types].xml", types)
        archive.writestr("_rels/.rels", rels)
        archive.writestr("3D/3dmodel.model", model)


def read_stl(path):
    """Read a binary or ASCII STL file with NumPy: ``(vertices, triangles)`` with shared vertices merged.

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Returns
    -------
    tuple of ndarray
        Unique vertices (n, 3) in the file's units and triangles (m, 3) of indices.
    """
    with open(path, "rb") as file:
        data = file.read()
    count = int(np.frombuffer(data, dtype="<u4", count=1, offset=80)[0]) if len(data) >= 84 else -1
    if len(data) == 84 + 50 * count:
        record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
        corners = np.frombuffer(data, dtype=record, count=count, offset=84)["corners"].astype(float)
    else:
        numbers = [line.split()[1:] for line in data.decode("ascii").splitlines() if line.strip().startswith("vertex")]
        corners = np.array(numbers, dtype=float).reshape(-1, 3, 3)
    vertices, inverse = np.unique(corners.reshape(-1, 3), axis=0, return_inverse=True)
    return vertices, inverse.reshape(-1, 3)
