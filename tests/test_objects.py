"""Object models -> surface point clouds."""

import numpy as np
import pytest

from partgrasp_drake.errors import ModelError
from partgrasp_drake.world.objects import ObjectModel, Shape, load_object, mesh_shape
from partgrasp_drake.world.transforms import rotation_from_rpy

CUBE_OBJ = """\
v -0.05 -0.05 -0.05
v 0.05 -0.05 -0.05
v 0.05 0.05 -0.05
v -0.05 0.05 -0.05
v -0.05 -0.05 0.05
v 0.05 -0.05 0.05
v 0.05 0.05 0.05
v -0.05 0.05 0.05
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
"""


def _sdf(tmp_path, geometries, name="thing"):
    body = "\n".join(
        f'<collision name="c{i}"><pose>{pose}</pose><geometry>{g}</geometry></collision>'
        for i, (g, pose) in enumerate(geometries))
    text = f"""<?xml version="1.0"?>
<sdf version="1.9"><model name="{name}"><link name="body">
<inertial><mass>0.1</mass><inertia><ixx>1e-4</ixx><iyy>1e-4</iyy><izz>1e-4</izz>
<ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>
{body}
</link></model></sdf>"""
    path = tmp_path / f"{name}.sdf"
    path.write_text(text)
    return path


def test_cylinder_samples_lie_on_the_surface_and_count_follows_area():
    m = load_object("package://partgrasp_drake/objects/poc/cylinder_medium.sdf")
    p, n = m.sample_surface(0.004, seed=1)
    r, h = 0.035, 0.16
    area = 2 * np.pi * r * h + 2 * np.pi * r * r
    assert abs(len(p) - area / 0.004 ** 2) <= 1
    on_side = np.isclose(np.hypot(p[:, 0], p[:, 1]), r, atol=1e-9)
    on_cap = np.isclose(np.abs(p[:, 2]), h / 2, atol=1e-9)
    assert np.all(on_side | on_cap)
    # Uniform by area: the share of side points matches the side's share of the area.
    assert abs(on_side.mean() - 2 * np.pi * r * h / area) < 0.03
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0)
    assert np.all(np.einsum("ij,ij->i", n[on_cap & ~on_side], p[on_cap & ~on_side]) > 0)


def test_sampling_is_deterministic_by_seed():
    m = load_object("package://partgrasp_drake/objects/poc/box.sdf")
    a, _ = m.sample_surface(0.004, seed=3)
    b, _ = m.sample_surface(0.004, seed=3)
    c, _ = m.sample_surface(0.004, seed=4)
    np.testing.assert_array_equal(a, b)
    assert a.shape == c.shape and not np.allclose(a, c)


def test_surface_inside_another_geometry_is_removed(tmp_path):
    # A box with a sphere poking through its top face: no sample may lie strictly
    # inside the other shape, and the visible parts of both remain.
    path = _sdf(tmp_path, [("<box><size>0.1 0.1 0.1</size></box>", "0 0 0 0 0 0"),
                           ("<sphere><radius>0.04</radius></sphere>", "0 0 0.05 0 0 0")])
    m = load_object(path)
    p, _ = m.sample_surface(0.003, seed=0)
    inside_box = np.all(np.abs(p) < 0.05 - 1e-4, axis=1)
    inside_sphere = np.linalg.norm(p - [0, 0, 0.05], axis=1) < 0.04 - 1e-4
    assert not inside_box.any() and not inside_sphere.any()
    assert (p[:, 2] > 0.05 + 1e-3).sum() > 100           # the sphere's cap above the box
    assert (np.abs(p[:, 2] + 0.05) < 1e-9).sum() > 500  # the box's bottom face
    # The box's top face keeps only its part outside the sphere's disc of radius 4 cm.
    top = np.abs(p[:, 2] - 0.05) < 1e-9
    assert np.all(np.hypot(p[top, 0], p[top, 1]) >= 0.04 - 1e-6)


def test_mesh_and_convex_from_obj(tmp_path):
    (tmp_path / "cube.obj").write_text(CUBE_OBJ)
    for tag in ("mesh", "drake:convex"):
        geom = ("<mesh><uri>cube.obj</uri><drake:declare_convex/></mesh>" if "convex" in tag
                else "<mesh><uri>cube.obj</uri></mesh>")
        path = _sdf(tmp_path, [(geom, "0 0 0 0 0 0")], name=f"cube_{tag.split(':')[-1]}")
        m = load_object(path)
        assert m.shapes[0].kind == ("convex" if "convex" in tag else "mesh")
        p, _ = m.sample_surface(0.004, seed=0)
        assert abs(len(p) - 0.06 / 0.004 ** 2) <= 2
        assert np.allclose(np.max(np.abs(p), axis=1), 0.05, atol=1e-9)
        assert m.shapes[0].contains(np.array([[0, 0, 0], [0.2, 0, 0]])).tolist() == [True, False]


def test_lowest_point_matches_samples_for_rotated_composites(tmp_path):
    path = _sdf(tmp_path, [("<cylinder><radius>0.03</radius><length>0.12</length></cylinder>",
                            "0 0 0 0 0 0"),
                           ("<capsule><radius>0.01</radius><length>0.08</length></capsule>",
                            "0.05 0 0.02 0 1.2 0"),
                           ("<ellipsoid><radii>0.02 0.03 0.015</radii></ellipsoid>",
                            "-0.03 0.02 -0.06 0.3 0 0")])
    m = load_object(path)
    p, _ = m.sample_surface(0.001, seed=0)
    for rpy in [(0, 0, 0), (np.pi / 2, 0, 0), (0.4, -0.7, 1.1)]:
        R = rotation_from_rpy(rpy)
        exact = m.lowest_point_z(R)
        sampled = (p @ R.T)[:, 2].min()
        assert exact <= sampled + 1e-9 and sampled - exact < 2e-3


def test_bad_models_give_clear_errors(tmp_path):
    with pytest.raises(ModelError, match="not found"):
        load_object(tmp_path / "missing.sdf")
    (tmp_path / "x.stl").write_text("solid")
    with pytest.raises(ModelError, match="SDFormat"):
        load_object(tmp_path / "x.stl")
    bad = tmp_path / "bad.sdf"
    bad.write_text("<sdf version='1.9'><model name='m'><link name='l'><nonsense/>")
    with pytest.raises(ModelError, match="bad.sdf"):
        load_object(bad)
    empty = tmp_path / "empty.sdf"
    empty.write_text("<?xml version='1.0'?><sdf version='1.9'><model name='e'>"
                     "<link name='l'/></model></sdf>")
    with pytest.raises(ModelError, match="no collision geometry"):
        load_object(empty)


def test_winding_number_containment_of_a_mesh(tmp_path):
    (tmp_path / "cube.obj").write_text(CUBE_OBJ)
    s = mesh_shape(tmp_path / "cube.obj", (1, 1, 1), np.eye(4), convex=False)
    q = np.array([[0, 0, 0], [0.049, 0.049, -0.049], [0.06, 0, 0], [0, 0, -0.2]])
    assert s.contains(q).tolist() == [True, True, False, False]


def test_ellipsoid_sampling_is_uniform_by_area():
    a, b = 0.06, 0.02  # prolate spheroid: x semi-axis a, y = z semi-axis b
    s = Shape("ellipsoid", {"a": a, "b": b, "c": b}, np.eye(4))
    p, _ = s.sample(40000, np.random.default_rng(0))
    np.testing.assert_allclose(np.sum((p / [a, b, b]) ** 2, axis=1), 1.0, atol=1e-9)

    # Exact share of the area in the slab |x| < a/3, from dA = 2 pi y sqrt(1 + y'^2) dx.
    x = np.linspace(-a, a, 200001)[1:-1]
    y = b * np.sqrt(1 - (x / a) ** 2)
    dA = 2 * np.pi * y * np.sqrt(1 + (b ** 2 * x / (a ** 2 * y)) ** 2)
    share = dA[np.abs(x) < a / 3].sum() / dA.sum()
    assert abs(np.mean(np.abs(p[:, 0]) < a / 3) - share) < 0.01
    assert abs(ObjectModel("e", [s]).area() - dA.sum() * (x[1] - x[0])) / s.area() < 0.011
