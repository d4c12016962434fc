"""meshcolors.usd (docs/usd.md): UsdGeomMesh <-> Cage, mesh colors stored in USD, errors.

Properties over every bundled cage where they are cheap (the round trip), hand-authored
stages for what the shapes do not have (crease chains, left-handed meshes, time samples).
"""

import os
import re
from pathlib import Path

import numpy as np
import pytest
from pxr import Sdf, Usd, UsdGeom, Vt

import meshcolors
from conftest import run_cli
from meshcolors import usd

ROOT = Path(__file__).resolve().parents[2]
SHAPES = ROOT / "data" / "opensubdiv-shapes"
EDITS = {"vertexedit", "edgeedit", "faceedit"}
# A few shapes are non-manifold or inconsistently oriented on purpose.
LENIENT = dict(allow_non_manifold=True, allow_inconsistent_orientation=True)


def bits(a):
    """The bit patterns of an array, so that equality is bit for bit (NaN, -0 included)."""
    a = np.ascontiguousarray(a)
    return a.view({1: np.uint8, 2: np.uint16, 4: np.uint32}[a.dtype.itemsize])


def canonical_tags(tags):
    """Tags as the rules they make (subdiv/scheme.cpp rules_from_tags): one entry per crease
    edge and corner vertex (sharpness as float32), holes as a set, the defaults explicit."""
    rules = {"interpolateboundary": 2, "facevaryinginterpolateboundary": 2,
             "creasemethod": "normal", "smoothtriangles": "catmark"}
    creases, corners, holes = {}, {}, set()
    for t in tags:
        name, ints, floats = t["name"], t["ints"], t["floats"]
        if name in ("interpolateboundary", "facevaryinginterpolateboundary"):
            rules[name] = ints[0]
        elif name in ("creasemethod", "smoothtriangles"):
            rules[name] = t["strings"][0]
        elif name == "crease":
            for k in range(0, len(ints), 2):
                s = floats[0] if len(floats) == 1 else floats[k // 2]
                creases[(min(ints[k:k + 2]), max(ints[k:k + 2]))] = np.float32(s)
        elif name == "corner":
            for k, v in enumerate(ints):
                corners[v] = np.float32(floats[0] if len(floats) == 1 else floats[k])
        elif name == "hole":
            holes |= set(ints)
        else:
            raise AssertionError(f"unexpected tag {name}")
    return rules, creases, corners, holes


def assert_same_cage(a, b):
    assert np.array_equal(bits(a.positions), bits(b.positions))
    assert np.array_equal(a.face_sizes, b.face_sizes)
    assert np.array_equal(a.face_vertices, b.face_vertices)
    assert a.has_uvs == b.has_uvs
    if a.has_uvs:
        assert np.array_equal(bits(a.uvs), bits(b.uvs))
        assert np.array_equal(a.uv_indices, b.uv_indices)
    assert canonical_tags(a.tags) == canonical_tags(b.tags)


def shape_paths():
    return sorted(SHAPES.glob("*.obj"))


def scheme_of(path):
    return path.name.split("_")[0]


# --- cages ---------------------------------------------------------------------------------


def test_every_bundled_cage_round_trips_bit_for_bit(tmp_path):
    """write_mesh -> read_mesh gives the cage back: positions, faces and UVs bit for bit,
    the same subdivision rules; the scheme survives; and a second trip changes nothing."""
    tried = 0
    for path in shape_paths():
        try:
            cage = meshcolors.Cage.load(path, warn=lambda text: None, **LENIENT)
        except ValueError:  # not a cage the library takes (a degenerate face on purpose)
            continue
        if EDITS & {t["name"] for t in cage.tags}:
            with pytest.raises(ValueError, match="has no UsdGeomMesh counterpart"):
                usd.write_mesh(cage, tmp_path / "edits.usda", scheme=scheme_of(path))
            continue
        out = tmp_path / (path.stem + (".usdc" if tried % 4 == 3 else ".usda"))
        assert usd.write_mesh(cage, out, scheme=scheme_of(path)) == [str(out)]
        back = usd.read_mesh(out, **LENIENT)
        assert_same_cage(cage, back)
        assert back.name == f"{out}:/{path.stem}"
        assert usd.mesh_scheme(out) == scheme_of(path)
        again = tmp_path / "again.usda"
        usd.write_mesh(back, again, scheme=scheme_of(path))
        assert usd.read_mesh(again, **LENIENT).tags == back.tags
        tried += 1
    assert tried > 100


def author(path, *, left_handed=False):
    """A stage authored with pxr: two quads and two triangles, a crease chain of two edges
    (one sharpness per crease), a single-edge crease, two corners, a hole, edgeOnly boundary,
    faceVaryingLinearInterpolation "all", indexed faceVarying st with a seam."""
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.Xform.Define(stage, "/World")
    mesh = UsdGeom.Mesh.Define(stage, "/World/patch")
    points = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0],
                       [0.5, 2, 0], [1.5, 2, 0.25]], dtype=np.float32)
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    mesh.CreateFaceVertexCountsAttr([4, 4, 3, 3])
    mesh.CreateFaceVertexIndicesAttr([0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 6, 4, 5, 7])
    if left_handed:
        mesh.CreateOrientationAttr(UsdGeom.Tokens.leftHanded)
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.catmullClark)
    mesh.CreateInterpolateBoundaryAttr(UsdGeom.Tokens.edgeOnly)
    mesh.CreateFaceVaryingLinearInterpolationAttr(UsdGeom.Tokens.all)
    mesh.CreateCreaseIndicesAttr([0, 1, 2, 3, 4])
    mesh.CreateCreaseLengthsAttr([3, 2])
    mesh.CreateCreaseSharpnessesAttr([2.5, 10.0])
    mesh.CreateCornerIndicesAttr([0, 6])
    mesh.CreateCornerSharpnessesAttr([3.0, 1.5])
    mesh.CreateHoleIndicesAttr([3])
    st = UsdGeom.PrimvarsAPI(mesh).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray,
                                                 UsdGeom.Tokens.faceVarying)
    uv = np.array([[0, 0], [0.5, 0], [1, 0], [0, 0.5], [0.5, 0.5], [1, 0.5], [0.25, 1],
                   [0.75, 1], [0.9, 0.9]], dtype=np.float32)
    st.Set(Vt.Vec2fArray.FromNumpy(uv))
    st.SetIndices(Vt.IntArray([0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 6, 4, 5, 8]))  # a seam at 7
    stage.Save()
    return points, uv


def test_a_stage_authored_with_pxr_loads_as_the_expected_cage(tmp_path):
    points, uv = author(tmp_path / "patch.usda")
    cage = usd.read_mesh(tmp_path / "patch.usda")
    assert (cage.num_vertices, cage.num_faces) == (8, 4)
    assert np.array_equal(cage.positions, points)
    assert cage.face_sizes.tolist() == [4, 4, 3, 3]
    assert cage.face_vertices.tolist() == [0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 6, 4, 5, 7]
    assert np.array_equal(cage.uvs, uv)
    assert cage.uv_indices.tolist() == [0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 6, 4, 5, 8]
    rules, creases, corners, holes = canonical_tags(cage.tags)
    assert rules == {"interpolateboundary": 2, "facevaryinginterpolateboundary": 5,
                     "creasemethod": "normal", "smoothtriangles": "catmark"}
    # The chain 0-1-2 is two edges of sharpness 2.5; 3-4 is one of 10 (infinitely sharp).
    assert creases == {(0, 1): 2.5, (1, 2): 2.5, (3, 4): 10.0}
    assert corners == {0: 3.0, 6: 1.5}
    assert holes == {3}
    assert usd.mesh_scheme(tmp_path / "patch.usda") == "catmark"
    # The tags are what the library's subdivision reads: a limit surface builds from them.
    assert meshcolors.MeshColors.new(cage, resolution=2, scheme="catmark").num_colors > 0


def test_left_handed_faces_are_reversed_keeping_corner_0(tmp_path):
    author(tmp_path / "left.usda", left_handed=True)
    cage = usd.read_mesh(tmp_path / "left.usda")
    assert cage.face_vertices.tolist() == [0, 3, 4, 1, 1, 4, 5, 2, 3, 6, 4, 4, 7, 5]
    assert cage.uv_indices.tolist() == [0, 3, 4, 1, 1, 4, 5, 2, 3, 6, 4, 4, 8, 5]


def triangle_stage(path, interpolation, indexed):
    stage = Usd.Stage.CreateNew(str(path))
    mesh = UsdGeom.Mesh.Define(stage, "/tri")
    mesh.CreatePointsAttr([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)])
    mesh.CreateFaceVertexCountsAttr([3, 3])
    mesh.CreateFaceVertexIndicesAttr([0, 1, 2, 2, 1, 3])
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.loop)
    st = UsdGeom.PrimvarsAPI(mesh).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray,
                                                 interpolation)
    return stage, mesh, st


def test_st_as_vertex_or_unindexed_face_varying(tmp_path):
    stage, mesh, st = triangle_stage(tmp_path / "v.usda", UsdGeom.Tokens.vertex, False)
    st.Set([(0, 0), (1, 0), (0, 1), (1, 1)])
    stage.Save()
    cage = usd.read_mesh(tmp_path / "v.usda")
    assert np.array_equal(cage.uvs[cage.uv_indices], cage.positions[cage.face_vertices, :2])
    assert usd.mesh_scheme(tmp_path / "v.usda") == "loop"
    stage, mesh, st = triangle_stage(tmp_path / "fv.usda", UsdGeom.Tokens.faceVarying, False)
    st.Set([(0, 0), (1, 0), (0, 1), (0, 1), (1, 0), (1, 1)])
    stage.Save()
    cage = usd.read_mesh(tmp_path / "fv.usda")
    assert cage.uv_indices.tolist() == list(range(6))
    stage, mesh, st = triangle_stage(tmp_path / "u.usda", UsdGeom.Tokens.uniform, False)
    st.Set([(0, 0), (1, 0)])
    stage.Save()
    with pytest.raises(ValueError, match="primvars:st has interpolation 'uniform'"):
        usd.read_mesh(tmp_path / "u.usda")


def test_time_codes_pick_the_points(tmp_path):
    stage, mesh, _ = triangle_stage(tmp_path / "t.usda", UsdGeom.Tokens.vertex, False)
    mesh.GetPrim().RemoveProperty("primvars:st")
    points = mesh.GetPointsAttr()
    points.ClearDefault()
    points.Set([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)], Usd.TimeCode(1))
    points.Set([(0, 0, 2), (1, 0, 2), (0, 1, 2), (1, 1, 2)], Usd.TimeCode(2))
    stage.Save()
    at = lambda t: usd.read_mesh(tmp_path / "t.usda", time=t).positions[:, 2].tolist()
    assert at(2) == [2, 2, 2, 2]
    assert at(Usd.TimeCode(1)) == [0, 0, 0, 0]
    assert at(1.5) == [1, 1, 1, 1]  # USD interpolates between samples
    for bad, message in [(float("nan"), "time code nan is not finite"),
                         (float("inf"), "time code inf is not finite"),
                         ("1", "time code '1' is not a number or Usd.TimeCode")]:
        with pytest.raises(ValueError, match=message):
            usd.read_mesh(tmp_path / "t.usda", time=bad)
    # Only time samples, no default: the default time has no points.
    with pytest.raises(ValueError, match="points has no value at the default time"):
        usd.read_mesh(tmp_path / "t.usda")


def test_errors_are_clear_exceptions(tmp_path):
    with pytest.raises(OSError, match="no such USD file"):
        usd.read_mesh(tmp_path / "missing.usda")
    (tmp_path / "junk.usda").write_text("#usda 1.0\ndef Mesh {")
    with pytest.raises(OSError, match="cannot open as USD"):
        usd.read_mesh(tmp_path / "junk.usda")
    stage = Usd.Stage.CreateNew(str(tmp_path / "empty.usda"))
    UsdGeom.Xform.Define(stage, "/World")
    stage.Save()
    with pytest.raises(ValueError, match="no UsdGeomMesh on the stage"):
        usd.read_mesh(tmp_path / "empty.usda")
    author(tmp_path / "two.usda")
    stage = Usd.Stage.Open(str(tmp_path / "two.usda"))
    UsdGeom.Mesh.Define(stage, "/World/other")
    stage.Save()
    with pytest.raises(ValueError, match=r"2 meshes, pass a prim path \(meshes: /World/patch, "
                                         r"/World/other\)"):
        usd.read_mesh(tmp_path / "two.usda")
    assert usd.list_meshes(tmp_path / "two.usda") == ["/World/patch", "/World/other"]
    assert usd.read_mesh(tmp_path / "two.usda", "/World/patch").num_faces == 4
    with pytest.raises(ValueError, match="/World is a Xform, not a Mesh"):
        usd.read_mesh(tmp_path / "two.usda", "/World")
    with pytest.raises(ValueError, match="no prim at /World/nope"):
        usd.read_mesh(tmp_path / "two.usda", "/World/nope")
    with pytest.raises(ValueError, match="not an absolute USD path"):
        usd.read_mesh(tmp_path / "two.usda", "World/patch")
    # Data a cage cannot hold names the element.
    stage, mesh, _ = triangle_stage(tmp_path / "bad.usda", UsdGeom.Tokens.vertex, False)
    mesh.GetPrim().RemoveProperty("primvars:st")
    mesh.CreateFaceVertexIndicesAttr([0, 1, 2, 2, 1, 9])
    stage.Save()
    with pytest.raises(ValueError, match=r"faceVertexIndices\[5\] = 9 is not a vertex"):
        usd.read_mesh(tmp_path / "bad.usda")
    mesh.CreateFaceVertexIndicesAttr([0, 1, 2, 2, 1, 3])
    mesh.CreateCreaseIndicesAttr([0, 1])
    mesh.CreateCreaseLengthsAttr([2])
    mesh.CreateCreaseSharpnessesAttr([1.0, 2.0, 3.0])
    stage.Save()
    with pytest.raises(ValueError, match="3 creaseSharpnesses for 1 creases"):
        usd.read_mesh(tmp_path / "bad.usda")
    # Writing: a file name USD does not know, a directory that is not there.
    cage = usd.read_mesh(tmp_path / "two.usda", "/World/patch")
    with pytest.raises(ValueError, match="not a USD file name"):
        usd.write_mesh(cage, tmp_path / "x.obj")
    with pytest.raises(OSError, match="no such directory"):
        usd.write_mesh(cage, tmp_path / "nowhere" / "x.usda")
    assert sorted(os.listdir(tmp_path)) == ["bad.usda", "empty.usda", "junk.usda", "two.usda"]


# --- mesh colors stored in USD -------------------------------------------------------------


def random_colors(cage, dtype, seed, **kw):
    colors = meshcolors.MeshColors.new(cage, dtype=dtype, **kw)
    rng = np.random.default_rng(seed)
    c = colors.colors
    if c.dtype == np.uint8:
        c[:] = rng.integers(0, 256, c.shape, dtype=np.uint8)
    else:
        # Every bit pattern but NaN: denormals, -0 and infinities included.
        raw = rng.integers(0, 2 ** (8 * c.dtype.itemsize), c.shape, dtype=np.uint64)
        values = raw.astype({2: np.uint16, 4: np.uint32}[c.dtype.itemsize]).view(c.dtype)
        values[np.isnan(values)] = 0.5
        c[:] = values
    return colors


CASES = [("catmark_cube.obj", "catmark", "u8", 3, 4, "quad"),
         ("catmark_car.obj", "catmark", "f32", 4, 2, "triangle-pair"),
         ("loop_cube.obj", "loop", "f16", 1, 4, "quad"),
         ("bilinear_nonquads0.obj", "bilinear", "f32", 2, 3, "quad"),
         ("catmark_lefthanded.obj", None, "u8", 3, 2, "quad")]


@pytest.mark.parametrize("name,scheme,dtype,channels,resolution,positioning", CASES)
def test_mesh_colors_round_trip_bit_for_bit(tmp_path, name, scheme, dtype, channels, resolution,
                                            positioning):
    cage = meshcolors.Cage.load(SHAPES / name, warn=lambda text: None)
    rng = np.random.default_rng(len(name))
    per_face = rng.integers(1, resolution + 1, cage.num_faces).astype(np.uint32)
    colors = random_colors(cage, dtype, 7, resolution=per_face, scheme=scheme or "none",
                           channels=channels, positioning=positioning)
    for ext in (".usda", ".usdc"):
        out = tmp_path / ("colors" + ext)
        usd.write_colors(colors, out, scheme=scheme)
        back = usd.read_colors(out)
        assert back.dtype == colors.dtype and back.channels == channels
        assert np.array_equal(bits(back.colors), bits(colors.colors))
        assert np.array_equal(back.layout.face_resolutions, colors.layout.face_resolutions)
        assert np.array_equal(back.layout.edge_resolutions, colors.layout.edge_resolutions)
        assert (back.layout.positioning, back.layout.division) == \
            (colors.layout.positioning, colors.layout.division)
        assert_same_cage(back.cage, cage)
        # On a cage given by the caller (the one the colors were made on).
        again = usd.read_colors(out, cage)
        assert np.array_equal(bits(again.colors), bits(colors.colors))


def test_non_default_edge_resolutions_survive(tmp_path):
    cage = meshcolors.Cage.load(SHAPES / "catmark_cube.obj")
    colors = random_colors(cage, "f32", 3, resolution=4, scheme="catmark", channels=3)
    edges = np.asarray(colors.layout.edge_resolutions).copy()
    edges[::3] = 2  # coarser than the faces on every third edge
    # The package makes such layouts only from USD (or .mcol) files: the USD binding builds one.
    layout_colors = usd._meshcolors._usd_mesh_colors(
        cage, colors.layout.face_resolutions, edges, "quad", "quads", None, "test", 3, "f32")
    assert np.array_equal(layout_colors.layout.edge_resolutions, edges)
    layout_colors.colors[:] = np.linspace(0, 1, layout_colors.colors.size,
                                          dtype=np.float32).reshape(layout_colors.colors.shape)
    usd.write_colors(layout_colors, tmp_path / "e.usda")
    back = usd.read_colors(tmp_path / "e.usda")
    assert np.array_equal(back.layout.edge_resolutions, edges)
    assert np.array_equal(bits(back.colors), bits(layout_colors.colors))


def test_mesh_colors_errors(tmp_path):
    cube = meshcolors.Cage.load(SHAPES / "catmark_cube.obj")
    colors = random_colors(cube, "u8", 1, resolution=2, scheme="catmark")
    triangles = meshcolors.Cage.load(SHAPES / "loop_cube.obj")
    quads = random_colors(triangles, "u8", 1, resolution=2, scheme="catmark")
    with pytest.raises(ValueError, match="divides faces as 'quads' but the loop surface needs "
                       "'natural': use scheme 'catmark' or scheme 'bilinear'"):
        usd.write_colors(quads, tmp_path / "x.usda", scheme="loop")
    usd.write_mesh(cube, tmp_path / "plain.usda")
    with pytest.raises(ValueError, match="no mesh colors"):
        usd.read_colors(tmp_path / "plain.usda")
    usd.write_colors(colors, tmp_path / "c.usda")
    other = meshcolors.Cage.load(SHAPES / "loop_tetrahedron.obj")
    with pytest.raises(ValueError, match="for a cage with 8 vertices, 12 edges, 6 faces; this cage has 4"):
        usd.read_colors(tmp_path / "c.usda", other)
    # Same counts, other connectivity: the fingerprint tells.
    flipped = meshcolors.Cage.from_arrays(cube.positions, cube.face_sizes,
                                          np.roll(cube.face_vertices.reshape(-1, 4), 1, axis=1)
                                          .reshape(-1), name="rolled")
    with pytest.raises(ValueError, match="made for another cage"):
        usd.read_colors(tmp_path / "c.usda", flipped)
    # A tampered layer: fewer values than its metadata says.
    stage = Usd.Stage.Open(str(tmp_path / "c.usda"))
    attr = stage.GetPrimAtPath("/catmark_cube").GetAttribute("meshcolors:colors")
    attr.Set(Vt.UCharArray([1, 2, 3]))
    stage.Save()
    with pytest.raises(ValueError, match="holds 3 values, customData says 26 colors x 3"):
        usd.read_colors(tmp_path / "c.usda")


# --- the face division check: the library's divisions_agree, as the CLI --------------------

DIVISION_PHRASE = r"divides faces as '(\w+)' but the (.+?) needs? '(\w+)'"


def cage_or_skip(name):
    try:
        return meshcolors.Cage.load(SHAPES / name, warn=lambda text: None)
    except (ValueError, OSError, RuntimeError) as e:
        pytest.skip(f"{name} does not load: {e}")


@pytest.mark.parametrize("name", sorted(p.name for p in SHAPES.glob("*.obj")))
def test_natural_colors_under_catmark_as_the_cli_decides(tmp_path, name):
    """'natural' colors under Catmull-Clark: accepted on every cage without a triangle (all
    quads, or quads and N-gons: natural is quads there, divisions_agree), read back bit for
    bit; refused on a cage with a triangle, with the CLI's words; `meshcolors sample
    --scheme catmark` decides the same."""
    cage = cage_or_skip(name)
    colors = meshcolors.MeshColors.new(cage, resolution=3, fill="noise", scheme="none")
    colors.save(tmp_path / "c.mcol")
    done = run_cli("sample", tmp_path / "c.mcol", "--cage", SHAPES / name, "--scheme", "catmark",
                   "--at", "-", "--quiet", input="", check=False)
    if done.returncode != 0 and "divides faces" not in done.stderr:
        pytest.skip(f"the CLI refuses the cage itself: {done.stderr.strip()}")
    layer = tmp_path / "c.usda"
    if np.all(np.asarray(cage.face_sizes) != 3):
        assert done.returncode == 0, done.stderr
        usd.write_colors(colors, layer, scheme="catmark")
        back = usd.read_colors(layer)
        assert back.layout.division == "natural"
        assert np.array_equal(bits(back.colors), bits(colors.colors))
        return
    assert done.returncode == 2
    with pytest.raises(ValueError) as refused:
        usd.write_colors(colors, layer, scheme="catmark")
    assert not layer.exists()
    ours = re.search(DIVISION_PHRASE, str(refused.value))
    theirs = re.search(DIVISION_PHRASE, done.stderr)
    assert ours and theirs and ours.groups() == theirs.groups() == (
        "natural", "catmark surface", "quads")
    assert str(refused.value).startswith(f"{layer}: the layout divides faces")


def test_export_and_read_check_the_division(tmp_path):
    cube = meshcolors.Cage.load(SHAPES / "catmark_cube.obj")
    natural = meshcolors.MeshColors.new(cube, resolution=4, fill="checker", scheme="none")
    # All quads: 'natural' colors export under catmark, as `meshcolors export` does.
    result = usd.export(cube, natural, tmp_path / "cube.usda", scheme="catmark")
    assert result["faces"] == 6
    # 'quads' colors on the polygons of an all-quad cage: the same lattice.
    quads = meshcolors.MeshColors.new(cube, resolution=4, fill="checker", scheme="catmark")
    usd.write_colors(quads, tmp_path / "q.usda", scheme=None)
    assert usd.read_colors(tmp_path / "q.usda").layout.division == "quads"

    tri = meshcolors.Cage.load(SHAPES / "loop_cube.obj")
    colors = meshcolors.MeshColors.new(tri, resolution=2, fill="checker", scheme="loop")
    with pytest.raises(ValueError, match=r"x\.usda: the layout divides faces as 'natural' but "
                       r"the catmark surface needs 'quads': use scheme None"):
        usd.export(tri, colors, tmp_path / "x.usda", scheme="catmark")
    assert not (tmp_path / "x.usda").exists()
    # A layer whose mesh says catmullClark over colors that need Loop is refused on reading.
    usd.write_colors(colors, tmp_path / "t.usda", scheme="loop")
    stage = Usd.Stage.Open(str(tmp_path / "t.usda"))
    mesh = UsdGeom.Mesh([p for p in stage.Traverse() if p.IsA(UsdGeom.Mesh)][0])
    mesh.GetSubdivisionSchemeAttr().Set(UsdGeom.Tokens.catmullClark)
    stage.Save()
    with pytest.raises(ValueError, match="divides faces as 'natural' but the catmark surface"):
        usd.read_colors(tmp_path / "t.usda")
