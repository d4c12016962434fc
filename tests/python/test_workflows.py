"""The package's workflows against their CLI commands on bundled cages: limit surface
positions and normals (`sample --scheme`), bake, unbake, export, crackcheck verdicts and
numbers, Embree renders, edits and paint strokes, each compared with the command's output
file or JSON report."""

import json

import numpy as np
import pytest

import meshcolors as mc
from conftest import CAGES, COW, DATA, run_cli, shape

TEXTURE = DATA / "spot" / "cow_texture.png"


@pytest.fixture(scope="module")
def cow():
    return mc.Cage.load(COW)


@pytest.mark.parametrize("name, scheme", [("catmark_car.obj", "catmark"),
                                          ("catmark_righthanded.obj", "catmark"),
                                          ("bilinear_nonquads0.obj", "bilinear"),
                                          ("cow", "loop")])
def test_limit_surface_matches_cli_sample(name, scheme, out):
    path = str(COW) if name == "cow" else shape(name)
    cage = mc.Cage.load(path)
    surface = mc.LimitSurface(cage, scheme)
    colors = mc.MeshColors.new(cage, resolution=2, scheme=scheme, channels=1)
    colors.save(out / "c.mcol")
    rng = np.random.default_rng(5)
    n = 200
    face = rng.integers(0, cage.num_faces, n)
    layout = colors.layout
    sub = np.array([rng.integers(0, layout.num_subfaces(int(f))) for f in face])
    u, v = rng.random(n).astype(np.float32), rng.random(n).astype(np.float32)
    if scheme == "loop":
        over = u + v > 1
        u[over], v[over] = 1 - u[over], 1 - v[over]
    holes = surface.holes[face]
    face, sub, u, v = face[~holes], sub[~holes], u[~holes], v[~holes]
    limit = surface.evaluate(face, u, v, sub=sub)
    text = "".join(f"{f} {s} {a:.9g} {b:.9g}\n" for f, s, a, b in zip(face, sub, u, v))
    done = run_cli("sample", out / "c.mcol", "--cage", path, "--at", "-", "--scheme", scheme,
                   input=text)
    ours = ["".join(f"{x:.9g} " for x in np.concatenate([p, q]))
            for p, q in zip(limit["position"], limit["normal"])]
    theirs = [" ".join(line.split()[:6]) + " " for line in done.stdout.splitlines()]
    assert ours == theirs
    assert np.allclose(np.linalg.norm(limit["normal"], axis=1), 1.0)
    cross = np.cross(limit["du"], limit["dv"])
    assert np.allclose(cross / np.linalg.norm(cross, axis=1)[:, None], limit["normal"])


def test_limit_surface_errors(cow):
    with pytest.raises(ValueError, match="scheme: 'doo-sabin'"):
        mc.LimitSurface(cow, "doo-sabin")
    with pytest.raises(ValueError, match="needs triangles"):
        mc.LimitSurface(mc.Cage.load(shape("catmark_cube.obj")), "loop")
    surface = mc.LimitSurface(cow, "loop")
    with pytest.raises(ValueError, match="point 1"):
        surface.evaluate([0, 1], [0.2, np.inf], 0.1)


@pytest.mark.parametrize("scheme", ["none", "loop"])
def test_bake_matches_cli_bake_byte_for_byte(cow, scheme, out):
    colors = mc.bake(cow, TEXTURE, 4, scheme=scheme)
    colors.save(out / "py.mcol")
    run_cli("bake", COW, "--texture", TEXTURE, "--resolution", 4, "--scheme", scheme,
            "--out", out / "cli.mcol", "--quiet")
    assert (out / "py.mcol").read_bytes() == (out / "cli.mcol").read_bytes()


def test_bake_matching_texels_matches_cli(cow, out):
    colors = mc.bake(cow, TEXTURE, max_resolution=8, scheme="none")
    colors.save(out / "py.mcol")
    run_cli("bake", COW, "--texture", TEXTURE, "--match-texels", "--max-resolution", 8,
            "--scheme", "none", "--out", out / "cli.mcol", "--quiet")
    assert (out / "py.mcol").read_bytes() == (out / "cli.mcol").read_bytes()


def test_unbake_matches_cli_unbake(cow, out):
    colors = mc.bake(cow, TEXTURE, 4, scheme="none", dtype="f32")
    colors.save(out / "c.mcol")
    image, covered = mc.unbake(colors, width=128, height=96, scheme="none")
    assert image.shape == (96, 128, 3) and covered.shape == (96, 128)
    run_cli("unbake", out / "c.mcol", "--cage", COW, "--size", "128x96", "--scheme", "none",
            "--out", out / "cli.exr", "--quiet")
    cli = mc.read_image(out / "cli.exr")
    assert cli.tobytes() == image.tobytes()


def test_crackcheck_matches_cli_report(out):
    path = shape("catmark_torus.obj")
    torus = mc.Cage.load(path)
    displacement = mc.MeshColors.new(torus, resolution=4, fill="noise", channels=1, dtype="f32")
    displacement.save(out / "d.mcol")
    report = mc.crackcheck(torus, displacement, 0.1, views=1, size=48, tessellation=8)
    done = run_cli("crackcheck", path, "--displacement", out / "d.mcol", "--scale", 0.1,
                   "--views", 1, "--size", 48, "--tessellation", 8, "--json", "--quiet")
    cli = json.loads(done.stdout)
    for key in ["edges_checked", "points_checked", "max_gap", "max_displacement_mismatch",
                "max_smooth_gap_relative", "sharp_edges", "crack_pixels",
                "self_intersection_pixels", "pixels_on_surface", "watertight",
                "self_intersections", "uv_seam_edges", "mismatched_edges"]:
        assert report[key] == cli[key], key
    assert report["watertight"] and done.returncode == 0
    assert report["image_test"] == "done" and report["pixels_on_surface"] > 0


def test_crackcheck_finds_the_texture_seams_the_cli_finds(out):
    cage_path = shape("catmark_righthanded.obj")
    cage = mc.Cage.load(cage_path)
    # A noise texture through the UVs cracks along every seam; the same verdict both ways.
    rng = np.random.default_rng(1)
    texture = rng.random((32, 32)).astype(np.float32)
    report = mc.crackcheck(cage, texture, 0.05, scheme="catmark", views=0)
    import subprocess
    path = out / "noise.exr"
    subprocess.run(["oiiotool", "--pattern", "noise:type=uniform:seed=1", "32x32", "1", "-d",
                    "float", "-o", str(path)], check=True, capture_output=True)
    done = run_cli("crackcheck", cage_path, "--scheme", "catmark", "--displacement-texture", path,
                   "--scale", 0.05, "--views", 0, "--json", "--quiet", check=False)
    cli = json.loads(done.stdout)
    assert not report["watertight"] and not cli["watertight"] and done.returncode == 1
    assert report["uv_seam_edges"] == cli["uv_seam_edges"] > 0


def test_export_matches_cli_export(cow, out):
    colors = mc.bake(cow, TEXTURE, 4, scheme="none")
    colors.save(out / "c.mcol")
    result = mc.export(colors, out / "py.obj", scheme="none")
    run_cli("export", out / "c.mcol", "--cage", COW, "--scheme", "none", "--out",
            out / "cli.obj", "--quiet")
    assert result["format"] == "obj" and len(result["files"]) == 3
    assert (out / "py.png").read_bytes() == (out / "cli.png").read_bytes()
    ours = (out / "py.obj").read_text().replace("py.mtl", "X.mtl").replace("py.png", "X.png")
    theirs = (out / "cli.obj").read_text().replace("cli.mtl", "X.mtl").replace("cli.png", "X.png")
    assert ours == theirs


def test_export_usd_goes_through_meshcolors_usd(cow, out):
    # meshcolors.export hands .usda/.usdc/.usd to meshcolors.usd.export (as the CLI does).
    pxr = pytest.importorskip("pxr")
    colors = mc.MeshColors.new(cow, resolution=2, fill="checker")
    result = mc.export(colors, out / "x.usda")
    assert (out / "x.usda").exists() and (out / "x.png").exists()
    stage = pxr.Usd.Stage.Open(str(out / "x.usda"))
    meshes = [p for p in stage.Traverse() if p.IsA(pxr.UsdGeom.Mesh)]
    assert len(meshes) == 1
    assert pxr.UsdGeom.Mesh(meshes[0]).GetSubdivisionSchemeAttr().Get() == "loop"
    assert result["faces"] == cow.num_faces
    with pytest.raises(TypeError, match="subdivisions"):
        mc.export(colors, out / "y.usda", subdivisions=2)
    assert not (out / "y.usda").exists()


def test_embree_render_matches_cli_render(out):
    cage_path = shape("catmark_torus.obj")
    cage = mc.Cage.load(cage_path)
    colors = mc.MeshColors.new(cage, resolution=8, fill="checker", dtype="f32")
    colors.save(out / "t.mcol")
    image = mc.render(colors, width=48, height=32, view=(30, 35))
    assert image.shape == (32, 48, 4) and image.dtype == np.float32
    run_cli("render", cage_path, "--colors", out / "t.mcol", "--out", out / "t.exr",
            "--size", "48x32", "--view", "30,35", "--quiet")
    cli = mc.read_image(out / "t.exr")
    assert cli.tobytes() == image.tobytes()



def test_gl_render_draws_the_model():
    cage = mc.Cage.load(shape("catmark_torus.obj"))
    colors = mc.MeshColors.new(cage, resolution=8, fill="checker")
    try:
        image = mc.render(colors, backend="gl", width=64, height=64)
    except RuntimeError as e:
        pytest.skip(f"no OpenGL here: {e}")
    embree = mc.render(colors, width=64, height=64)
    assert image.shape == (64, 64, 4)
    covered_gl, covered_rt = image[..., 3] > 0, embree[..., 3] > 0
    assert np.mean(covered_gl == covered_rt) > 0.97


def test_pack_levels_and_coordinates(cow):
    colors = mc.bake(cow, TEXTURE, 8, scheme="none", dtype="f32")
    atlas = mc.pack(colors)
    assert atlas.num_levels == 4
    level0 = atlas.level(0)
    assert level0.shape == (atlas.stats[0]["height"], atlas.stats[0]["width"], 3)
    assert not level0.flags.writeable
    assert np.array_equal(atlas.level_image(0), level0[::-1])
    # The GPU's bilinear lookup at level 0 is the mesh colors' linear evaluation (quads
    # exactly; triangles of a pair within a texel's rounding).
    p = colors.layout.site_points()
    sampled = atlas.sample(p["face"], p["u"], p["v"], sub=p["sub"])
    assert np.allclose(sampled, colors.colors, atol=1e-5)
    coordinates = atlas.coordinates(0, [0.0, 1.0], 0.0)
    assert coordinates.shape == (2, 4)


def test_edit_matches_cli_edit(out):
    cage_path = shape("catmark_cube.obj")
    cage = mc.Cage.load(cage_path)
    colors = mc.MeshColors.new(cage, resolution=4, fill="noise")
    colors.save(out / "c.mcol")
    result = colors.subdivide_faces([0, 1, 2])
    result["colors"].save(out / "py.mcol")
    result["cage"].save(out / "py.obj")
    run_cli("edit", out / "c.mcol", "--cage", cage_path, "--op", "subdivide-faces", "--faces",
            "0-2", "--out-cage", out / "cli.obj", "--out", out / "cli.mcol", "--quiet")
    assert (out / "py.mcol").read_bytes() == (out / "cli.mcol").read_bytes()
    assert (out / "py.obj").read_text() == (out / "cli.obj").read_text()
    assert result["colors"].cage.num_faces == 6 + 3 * 3
    assert [len(f) for f in result["faces"]] == [4, 4, 4, 1, 1, 1]


def test_set_resolution_keeps_untouched_colors():
    cage = mc.Cage.load(shape("catmark_car.obj"))
    colors = mc.MeshColors.new(cage, resolution=4, fill="noise", dtype="f32")
    changed = colors.set_resolution([0, 5], 8)
    assert list(changed.layout.face_resolutions[[0, 5]]) == [8, 8]
    keep = colors.layout.face_color_offsets
    new = changed.layout.face_color_offsets
    assert np.array_equal(changed.colors[new[1]:new[2]], colors.colors[keep[1]:keep[2]])


def test_paint_stroke_matches_cli_paint(cow, out):
    colors = mc.bake(cow, TEXTURE, 4, scheme="loop")
    colors.save(out / "c.mcol")
    polyline = [[0.02063, 0.16416, 0.84438], [0.02313, 0.17630, 0.82420],
                [0.02097, 0.18885, 0.80043]]  # on the flank (data/paint/cow-strokes.txt)
    (out / "strokes.txt").write_text(
        "stroke 0.025 0.25 1 0 0 : " + " ".join(f"{x:.9g}" for p in polyline for x in p) + "\n")
    before = colors.colors.copy()
    index = colors.paint_index(scheme="loop")
    change, undo = colors.stroke(index, polyline, radius=0.025, spacing=0.25, value=[1, 0, 0])
    colors.save(out / "py.mcol")
    run_cli("paint", out / "c.mcol", "--cage", COW, "--scheme", "loop", "--strokes",
            out / "strokes.txt", "--out", out / "cli.mcol", "--quiet")
    assert (out / "py.mcol").read_bytes() == (out / "cli.mcol").read_bytes()
    assert len(change["colors"]) > 0 and change["stamps"] > 1
    untouched = np.setdiff1d(np.arange(colors.num_colors), change["colors"])
    assert np.array_equal(colors.colors[untouched], before[untouched])
    colors.undo(undo)
    assert np.array_equal(colors.colors, before)


@pytest.mark.parametrize("call, text", [
    (lambda c: c.stamp(c.paint_index(scheme="none"), [0, 0, 0], radius=-1, value=[1, 0, 0]),
     "radius"),
    (lambda c: c.stamp(c.paint_index(scheme="none"), [0, 0, 0], radius=1, value=[1, 0]),
     "value must have shape (3,)"),
    (lambda c: c.stamp(c.paint_index(scheme="none"), [0, np.nan, 0], radius=1, value=[1, 0, 0]),
     "centre"),
    (lambda c: c.split_edge(999), "edge 999 is out of range"),
    (lambda c: c.delete_faces([0, 1, 2, 3, 4, 5]), "delete"),
    (lambda c: c.split_faces([0], how="diagonal"), "how: 'diagonal'"),
])
def test_edit_and_paint_errors(call, text):
    colors = mc.MeshColors.new(mc.Cage.load(shape("catmark_cube.obj")), resolution=2)
    with pytest.raises(ValueError) as raised:
        call(colors)
    assert text in str(raised.value)


@pytest.mark.parametrize("name", CAGES)
def test_paint_through_either_index_reaches_the_same_colors(name):
    """The block index (the default, as `meshcolors paint`) and the point index reach the
    same colors and leave the same bytes, for stamps and a stroke, on every bundled cage."""
    try:
        cage = mc.Cage.load(shape(name), warn=lambda text: None)
        colors = mc.MeshColors.new(cage, resolution=4, fill="noise", dtype="f32")
        surface = mc.LimitSurface(cage)
    except (ValueError, OSError, RuntimeError) as e:
        pytest.skip(f"{name}: {e}")
    blocks, points = colors.paint_index(), colors.paint_index(kind="points")
    assert (blocks.kind, points.kind) == ("block", "points")
    assert blocks.num_colors == points.num_colors == colors.num_colors
    assert blocks.memory_bytes < points.memory_bytes
    positions = np.asarray(surface.color_positions(colors))
    size = float(np.linalg.norm(positions.max(axis=0) - positions.min(axis=0)))
    rng = np.random.default_rng(len(name))
    centres = positions[rng.integers(0, colors.num_colors, 3)]
    before = colors.colors.copy()
    results = []
    for index in (blocks, points):
        change, undo = colors.stamp(index, centres[0], radius=0.3 * size, value=[1, 0, 0.5],
                                    blend="add", opacity=0.5)
        stroke, stroke_undo = colors.stroke(index, centres, radius=0.1 * size, value=[0, 1, 0])
        results.append((change, stroke, colors.colors.copy()))
        colors.undo(stroke_undo)
        colors.undo(undo)
        assert np.array_equal(colors.colors, before)
    (change_b, stroke_b, after_b), (change_p, stroke_p, after_p) = results
    for key in ("colors", "vertices", "edges", "faces", "redraw_faces"):
        assert np.array_equal(change_b[key], change_p[key]), key
        assert np.array_equal(stroke_b[key], stroke_p[key]), key
    assert len(change_b["colors"]) > 0 and stroke_b["stamps"] == stroke_p["stamps"]
    assert after_b.tobytes() == after_p.tobytes()


def test_paint_index_kind_errors():
    colors = mc.MeshColors.new(mc.Cage.load(shape("catmark_cube.obj")), resolution=2)
    with pytest.raises(ValueError, match="kind: 'kd' is not 'block' or 'points'"):
        colors.paint_index(kind="kd")


def test_block_paint_and_filled_new_give_the_same_bits_on_1_and_2_threads(cow):
    """The block index is built on TBB, MeshColors.new fills in place on TBB: the same
    bytes with one thread as with two."""
    polyline = [[0.02063, 0.16416, 0.84438], [0.02313, 0.17630, 0.82420],
                [0.02097, 0.18885, 0.80043]]
    results = []
    for threads in (1, 2):
        try:
            mc.set_max_threads(threads)
            colors = mc.MeshColors.new(cow, resolution=6, fill="noise", scheme="loop")
            filled = colors.colors.copy()
            change, _ = colors.stroke(colors.paint_index(scheme="loop"), polyline, radius=0.025,
                                      value=[1, 0, 0])
            results.append((filled, colors.colors.copy(), change["colors"]))
        finally:
            mc.set_max_threads(0)
    (fill_1, paint_1, reached_1), (fill_2, paint_2, reached_2) = results
    assert fill_1.tobytes() == fill_2.tobytes()
    assert paint_1.tobytes() == paint_2.tobytes() and np.array_equal(reached_1, reached_2)
    assert len(reached_1) > 0
