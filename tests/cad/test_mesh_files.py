"""The mesh writers and readers on a tetrahedron (no CAD kernel needed)."""

import zipfile

import numpy as np

from castorlab.cad.solid import merge_vertices, read_stl, write_3mf, write_stl

TETRA = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
FACES = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])  # outward


def test_merge_vertices_joins_near_points_and_drops_collapsed_triangles():
    vertices = np.concatenate([TETRA, TETRA[[1]] + 1e-12, TETRA[[2]] + 1e-3])
    triangles = np.array([[0, 2, 1], [0, 4, 3], [0, 3, 2], [1, 2, 3], [1, 4, 0], [4, 1, 2]])
    merged, kept = merge_vertices(vertices, triangles)
    assert len(merged) == 5  # the 1e-12 copy joined, the 1e-3 one did not
    np.testing.assert_array_equal(kept[1], [0, 1, 3])
    assert len(kept) == 4  # [1, 4, 0] and [4, 1, 2] collapsed and were dropped


def test_stl_round_trip(tmp_path):
    write_stl(tmp_path / "t.stl", TETRA * 10, FACES)
    data = (tmp_path / "t.stl").read_bytes()
    assert len(data) == 84 + 50 * 4
    vertices, triangles = read_stl(tmp_path / "t.stl")
    assert len(vertices) == 4 and triangles.shape == (4, 3)
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6 == 1000 / 6
    normals = np.frombuffer(data, dtype="<f4", count=3, offset=84)
    np.testing.assert_allclose(normals, [0, 0, -1])


def test_3mf_package(tmp_path):
    write_3mf(tmp_path / "t.3mf", TETRA, FACES, name="tetra <1>")
    with zipfile.ZipFile(tmp_path / "t.3mf") as archive:
        assert sorted(archive.namelist()) == ["3D/3dmodel.model", "[Content_Types].xml", "_rels/.rels"]
        model = archive.read("3D/3dmodel.model").decode()
    assert model.count("<vertex ") == 4 and model.count("<triangle ") == 4
    assert 'name="tetra &lt;1&gt;"' in model and 'unit="millimeter"' in model
