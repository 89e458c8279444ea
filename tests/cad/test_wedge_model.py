"""The wedge adapter's solid (build123d): closed, valid, the right volume, faces, holes and files.

These build real solids with OpenCascade (a few seconds each), so they are marked slow; build123d
is in the test extra, so they run in CI.
"""

import math
import subprocess
import sys
import zipfile

import numpy as np
import pytest

from castorlab import Castor, wedge
from castorlab.errors import MissingDependencyError, ParameterError

pytest.importorskip("build123d", reason="the CAD checks need build123d (pip install -e '.[test]')")

from castorlab.cad.solid import hole_axes, measure_faces, read_solid, read_stl, wedge_model

pytestmark = pytest.mark.slow

CANT, RAKE = 0.1, 0.05


@pytest.fixture(scope="module")
def engraved():
    return wedge_model(CANT, RAKE, plate="4x M8 on 80x60mm")


@pytest.fixture(scope="module")
def blank():
    """No engraving, different patterns for plate and mount, given sizes: every volume term analytic."""
    return wedge_model(
        -0.08,
        0.12,
        plate="4x M6 on 70x50mm",
        mount="3x M8 on 110mm circle",
        diameter=0.14,
        min_thickness=0.012,
        engrave=False,
    )


def mesh_volume(vertices, triangles):
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)


def analytic_volume(model):
    """The volume from first principles, independent of the code's own bookkeeping (m^3)."""
    w = wedge(model.wedge.cant, model.wedge.rake)
    axis = w.axis
    radius = model.diameter / 2
    center = model.min_thickness + radius * math.tan(w.wedge_angle)
    assert center == pytest.approx(model.center_thickness, rel=1e-15)
    volume = math.pi * radius**2 * center  # a cylinder cut by a plane: mean height times area
    cx, sx, cy, sy = math.cos(w.cant), math.sin(w.cant), math.cos(w.rake), math.sin(w.rake)
    a1, a2 = np.array([cy, sx * sy, -cx * sy]), np.array([0.0, cx, sx])
    for x, y in model.mount.positions():  # vertical holes: area times the height at the axis
        length = center + (axis[0] * x + axis[1] * y) / axis[2]
        volume -= math.pi * (model.mount.clearance / 2) ** 2 * length
        volume -= (
            math.pi
            * ((model.mount.counterbore_diameter / 2) ** 2 - (model.mount.clearance / 2) ** 2)
            * model.mount.counterbore_depth
        )
    for u, v in model.plate.positions():  # holes along w, from the bottom face to z = 0
        point = np.array([0.0, 0.0, -center]) + u * a1 + v * a2
        length = -point[2] / axis[2]
        volume -= math.pi * (model.plate.clearance / 2) ** 2 * length
        volume -= (
            math.pi
            * ((model.plate.counterbore_diameter / 2) ** 2 - (model.plate.clearance / 2) ** 2)
            * model.plate.counterbore_depth
        )
    return volume - model.engraving_area * model.engraving_depth


def tessellation_bound(model, tolerance):
    """Largest volume error of a mesh whose chords stay within `tolerance` of every circle:
    a circular segment of sagitta <= tolerance has area <= 2/3 chord * tolerance, so a cylinder of
    radius r and height h loses at most 4/3 pi r tolerance h (holes gain it)."""
    r_out, height = model.diameter / 2, model.max_thickness
    bound = 4 / 3 * math.pi * r_out * tolerance * height
    for pattern in (model.plate, model.mount):
        for r in (pattern.clearance / 2, pattern.counterbore_diameter / 2):
            bound += pattern.count * 4 / 3 * math.pi * r * tolerance * height
    # the engraving's glyph outlines: perimeter (bounded by 1 m of curves) times tolerance times depth
    return bound + 1.0 * tolerance * model.engraving_depth


def test_solid_is_valid_and_its_exact_volume_is_the_analytic_one(blank, engraved):
    for model in (blank, engraved):
        assert model.solid.is_valid and len(model.solid.solids()) == 1
        assert analytic_volume(model) == pytest.approx(model.analytic_volume, rel=1e-12)
    # OpenCascade's own volume of the exact B-rep (planes and cylinders only)
    assert blank.volume == pytest.approx(analytic_volume(blank), rel=1e-8)
    assert engraved.engraving_area > 1e-4 and engraved.engraving_depth == 0.6e-3


def test_stl_is_watertight_with_the_analytic_volume(engraved, tmp_path):
    path = tmp_path / "wedge.stl"
    assert engraved.export(path, tolerance=0.01e-3) == "stl"
    vertices, triangles = read_stl(path)
    vertices = vertices * 1e-3
    assert len(triangles) > 1000
    # closed and consistently oriented: every directed edge once, its reverse once
    directed = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    keys = directed[:, 0] * len(vertices) + directed[:, 1]
    reverse = directed[:, 1] * len(vertices) + directed[:, 0]
    assert len(np.unique(keys)) == len(keys), "a directed edge is used twice (non-manifold or flipped)"
    assert np.all(np.isin(reverse, keys)), "an edge is used by only one triangle (a hole in the mesh)"
    undirected = np.sort(directed, axis=1)
    _, counts = np.unique(undirected, axis=0, return_counts=True)
    assert np.all(counts == 2)
    assert np.all(triangles[:, 0] != triangles[:, 1])
    volume = mesh_volume(vertices, triangles)
    assert volume > 0
    assert abs(volume - analytic_volume(engraved)) < tessellation_bound(engraved, 0.01e-3)
    assert abs(volume / analytic_volume(engraved) - 1) < 2e-4


def test_the_triangulation_is_build123ds_tessellation(engraved):
    # the arrays read from OpenCascade are what build123d's tessellate reads point by point (it reuses the mesh)
    from castorlab.cad.mesh import triangulation

    vertices, triangles = triangulation(engraved.solid.wrapped, 0.05, 0.2)
    theirs, their_triangles = engraved.solid.tessellate(0.05, 0.2)
    np.testing.assert_allclose(vertices, np.array([tuple(v) for v in theirs]), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(triangles, np.array(their_triangles).reshape(-1, 3))
    assert len(triangles) > 1000


def test_mesh_volume_converges_to_the_analytic_one(blank):
    errors = []
    for tolerance in (0.1e-3, 0.01e-3):
        vertices, triangles = blank.mesh(tolerance, angular_tolerance=1.0)
        error = abs(mesh_volume(vertices, triangles) - analytic_volume(blank))
        assert error < tessellation_bound(blank, tolerance)
        errors.append(error)
    assert errors[1] < errors[0] / 5


def test_bottom_face_is_normal_to_the_swivel_axis(engraved, blank):
    for model in (engraved, blank):
        measured = measure_faces(model.solid)
        expected = wedge(model.wedge.cant, model.wedge.rake)
        assert np.abs(measured.axis - expected.axis).max() < 1e-9
        assert measured.wedge_angle == pytest.approx(expected.wedge_angle, abs=1e-9)


def test_step_round_trip_gives_the_same_angles(engraved, tmp_path):
    path = tmp_path / "wedge.step"
    assert engraved.export(path) == "step"
    shape = read_solid(path)
    measured = measure_faces(shape)
    for name in ("cant", "rake", "wedge_angle", "thick_side"):
        assert getattr(measured, name) == pytest.approx(getattr(engraved.wedge, name), abs=1e-9), name
    assert np.abs(measured.axis - engraved.wedge.axis).max() < 1e-9
    assert shape.volume == pytest.approx(engraved.solid.volume, rel=1e-9)
    assert "millimetre" in path.read_text(errors="replace").lower() or "MILLI" in path.read_text(errors="replace")


def test_hole_axes_are_where_they_should_be(blank, engraved):
    for model in (blank, engraved):
        axis = model.wedge.axis
        for pattern, direction, points in (
            (model.plate, axis, model.plate_points),
            (model.mount, np.array([0.0, 0.0, 1.0]), model.mount_points),
        ):
            for radius in (pattern.clearance / 2, pattern.counterbore_diameter / 2):
                found_points, found_directions = hole_axes(model.solid, radius)
                mine = np.abs(found_directions - direction).max(axis=1) < 1e-9
                assert mine.sum() == pattern.count, (pattern.text, radius)
                # each expected axis line passes through one found axis point (at z = 0)
                for point in points:
                    at_top = point - (point[2] / direction[2]) * direction
                    distance = np.min(np.abs(found_points[mine] - at_top).max(axis=1))
                    assert distance < 1e-12
        # the plate's pattern, measured in the bottom face, is the one asked for
        in_plane = model.plate_points - np.array([0.0, 0.0, -model.center_thickness])
        assert np.abs(in_plane @ axis).max() < 1e-15
        cx, sx, cy, sy = (
            math.cos(model.wedge.cant),
            math.sin(model.wedge.cant),
            math.cos(model.wedge.rake),
            math.sin(model.wedge.rake),
        )
        a1, a2 = np.array([cy, sx * sy, -cx * sy]), np.array([0.0, cx, sx])
        np.testing.assert_allclose(
            np.stack([in_plane @ a1, in_plane @ a2], axis=1), model.plate.positions(), atol=1e-15
        )
        np.testing.assert_allclose(model.mount_points[:, :2], model.mount.positions(), atol=1e-15)
        np.testing.assert_allclose(model.mount_points[:, 2], 0.0, atol=1e-15)


def test_thickest_point_of_the_solid_is_at_the_thick_side(blank, engraved):
    for model in (blank, engraved):
        vertices, _ = model.mesh(0.05e-3)
        lowest = vertices[np.argmin(vertices[:, 2])]
        off = math.remainder(math.atan2(lowest[1], lowest[0]) - model.wedge.thick_side, 2 * math.pi)
        assert abs(off) < 0.02
        # a rim node `off` away from the thick side is thinner by R tan(theta) (1 - cos(off))
        short = model.diameter / 2 * math.tan(model.wedge.wedge_angle) * (1 - math.cos(off))
        assert -lowest[2] == pytest.approx(model.max_thickness - short, abs=1e-9)
        assert vertices[:, 2].max() == pytest.approx(0.0, abs=1e-12)
        assert np.hypot(vertices[:, 0], vertices[:, 1]).max() == pytest.approx(model.diameter / 2, rel=1e-9)


def test_engraved_arrow_points_forward(engraved):
    """The engraving's floor (a plane 0.6 mm inside the bottom face): the arrow's head, its widest
    part, is at its forward end, forward being b1 seen from above."""
    vertices, triangles = engraved.mesh(0.05e-3)
    axis = engraved.wedge.axis
    corners = vertices[triangles]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    height = corners.mean(axis=1) @ axis + engraved.center_thickness * axis[2]  # above the bottom plane
    floor = (np.abs(normals @ axis + 1) < 1e-6) & (np.abs(height - engraved.engraving_depth) < 1e-9)
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    used = triangles[floor]  # the floor's pieces: the arrow and each glyph
    edges = np.concatenate([used[:, [0, 1]], used[:, [1, 2]]])
    graph = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(len(vertices),) * 2)
    _, piece = connected_components(graph, directed=False)
    forward = np.array([1.0, 0.0, -axis[0] / axis[2]])
    forward /= np.linalg.norm(forward)
    side = np.cross(-axis, forward)  # the sketch's y: the arrow lies above the text
    index = np.unique(used)
    top = index[np.argmax(vertices[index] @ side)]
    arrow = index[piece[index] == piece[top]]
    x, y = vertices[arrow] @ forward, vertices[arrow] @ side
    assert x.max() - x.min() > 0.02  # an arrow several cm long
    head = y[x > x.min() + 0.7 * (x.max() - x.min())]
    tail = y[x < x.min() + 0.2 * (x.max() - x.min())]
    assert np.ptp(head) > 2.5 * np.ptp(tail)
    assert forward[0] > 0.99 and abs(forward[1]) < 1e-15


def test_3mf_is_a_valid_closed_mesh(engraved, tmp_path):
    lib3mf = pytest.importorskip("lib3mf")  # the 3MF library build123d's Mesher uses

    path = tmp_path / "wedge.3mf"
    assert engraved.export(path) == "3mf"
    with zipfile.ZipFile(path) as archive:
        assert {"[Content_Types].xml", "_rels/.rels"} <= set(archive.namelist())
        assert 'unit="millimeter"' in archive.read("3D/3dmodel.model").decode()
    model = lib3mf.get_wrapper().CreateModel()
    model.QueryReader("3mf").ReadFromFile(str(path))
    objects = model.GetMeshObjects()
    assert objects.Count() == 1
    objects.MoveNext()
    mesh = objects.GetCurrentMeshObject()
    assert mesh.IsValid() and mesh.IsManifoldAndOriented()
    vertices = np.array([v.Coordinates[0:3] for v in mesh.GetVertices()], dtype=float) * 1e-3
    triangles = np.array([t.Indices[0:3] for t in mesh.GetTriangleIndices()], dtype=np.int64)
    assert len(triangles) > 1000
    assert mesh_volume(vertices, triangles) == pytest.approx(analytic_volume(engraved), rel=2e-4)


def test_flat_spacer_and_summary():
    flat = wedge_model(0.0, 0.0, plate="4x M6 on 70mm circle", engrave=False)
    assert flat.min_thickness == flat.max_thickness
    assert np.abs(measure_faces(flat.solid).axis - [0, 0, 1]).max() < 1e-12
    rows = {(label, unit): value for label, value, unit in flat.summary_rows()}
    assert rows[("wedge: diameter", "m")] == flat.diameter
    assert rows[("wedge: wedge angle", "rad")] == 0.0


@pytest.mark.parametrize(
    "options, message",
    [
        (dict(diameter=0.08), "diameter = 0.08 m is too small for the bolt patterns; it must be >= 0.1"),
        (dict(min_thickness=0.005), "min_thickness = 0.005 m is too thin for the"),
        (dict(mount_rotation=0.0), "overlap; turn the mount's pattern"),
        (dict(plate="4x M6 on 30mm circle", mount="4x M6 on 80mm circle"), "no room for the engraving"),
        (dict(mount="4x M8 on 80x60furlong"), "mount = '4x M8 on 80x60furlong': unknown or wrong unit 'furlong'"),
    ],
)
def test_layout_errors_are_clear(options, message):
    arguments = dict(plate="4x M8 on 80x60mm") | options
    with pytest.raises(ParameterError, match=message.replace("(", r"\(").replace(")", r"\)")):
        wedge_model(CANT, RAKE, **arguments)


def test_bad_suffix_and_arrays(engraved, tmp_path):
    with pytest.raises(ParameterError, match=r"unknown format '.obj'; allowed suffixes: .step, .stp, .stl, .3mf"):
        engraved.export(tmp_path / "w.obj")
    with pytest.raises(ParameterError, match="single values"):
        wedge_model(np.array([0.1, 0.2]), plate="4x M8 on 80x60mm")


def test_missing_build123d_names_the_extra():
    code = (
        "import sys\nsys.modules['build123d'] = None\n"
        "from castorlab.cad.solid import wedge_model\nfrom castorlab.cli import main\n"
        "try:\n    wedge_model(0.1, plate='4x M8 on 80x60mm')\n"
        "except ImportError as error:\n    print(type(error).__name__, error)\n"
        "sys.exit(main(['wedge', '--plate', '4x M8 on 80x60mm', '-o', 'x.stl']))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stdout.startswith("MissingDependencyError the wedge's solid model needs build123d")
    assert 'pip install "castorlab[cad]"' in result.stdout
    assert result.stderr.strip().splitlines()[-1].startswith("castorlab wedge: error: the wedge's solid model needs")
    assert issubclass(MissingDependencyError, ImportError)


def test_cli_design_file_to_step_stl_and_3mf(run, tmp_path):
    Castor.preset("reference-treadmill").replace(cant=0.1, rake=0.03).to_toml(tmp_path / "design.toml")
    result = run("wedge", "--design", "design.toml", "--plate", "4x M8 on 80x60mm", "-o", "wedge.step", check=0)
    lines = result.stdout.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("wrote wedge.step: wedge 5.98 deg, thick side -73.3 deg")
    measured = measure_faces(read_solid(tmp_path / "wedge.step"))
    assert (measured.cant, measured.rake) == (pytest.approx(0.1, abs=1e-9), pytest.approx(0.03, abs=1e-9))
    run("wedge", "--cant", "4deg", "--plate", "4x M6 on 70mm circle", "--no-engrave", "-o", "w.stl", check=0)
    assert read_stl(tmp_path / "w.stl")[1].shape[0] > 100
    run(
        "wedge",
        "--preset",
        "reference-treadmill",
        "--rake",
        "2deg",
        "--plate",
        "4x M6 on 70mm circle",
        "--mount",
        "4x M6 on 110mm circle",
        "--diameter",
        "130mm",
        "--no-engrave",
        "-o",
        "w.3mf",
        check=0,
    )
    assert zipfile.is_zipfile(tmp_path / "w.3mf")
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".castorlab-")) == []


@pytest.mark.parametrize(
    "args, message",
    [
        (["--plate", "4x M8 on 80x60"], "castorlab wedge: error: --plate = '4x M8 on 80x60': write the unit"),
        (["--plate", "four M8"], "allowed forms: '4x M8 on 80x60mm'"),
        (["--plate", "4x M8 on 80x60mm", "-o", "w.obj"], "unknown format '.obj'"),
        (["--plate", "4x M8 on 80x60mm", "--cant", "2rad"], "--cant 2rad is not allowed"),
        (["--plate", "4x M8 on 80x60mm", "--diameter", "50mm"], "diameter = 0.05 m is too small"),
        ([], "the following arguments are required: --plate"),
    ],
)
def test_cli_bad_input_is_one_line_and_exit_2(run, args, message):
    result = run("wedge", *args, check=2)
    lines = [line for line in result.stderr.strip().splitlines() if not line.startswith("Fontconfig")]
    assert len(lines) == 1 and message in lines[0]
