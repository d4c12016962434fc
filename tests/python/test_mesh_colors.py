"""meshcolors.MeshColors: new / save / load against `meshcolors new`, the zero-copy colors
view, the layout's index <-> site mapping, and evaluate() bit for bit against
`meshcolors sample` on bundled cages."""

import numpy as np
import pytest

import meshcolors as mc
from conftest import CAGES, COW, run_cli, shape
from meshcolors._meshcolors import _timing

SAMPLE_CAGES = ["catmark_cube.obj", "catmark_car.obj", "catmark_righthanded.obj",
                "bilinear_nonquads0.obj", "loop_triangle_edgeonly.obj", "catmark_pole8.obj"]


@pytest.mark.parametrize("name, dtype", [(name, "u8") for name in SAMPLE_CAGES] +
                         [("catmark_cube.obj", "f16"), ("catmark_cube.obj", "f32")])
def test_new_matches_cli_new_byte_for_byte(name, dtype, out):
    cage = mc.Cage.load(shape(name))
    colors = mc.MeshColors.new(cage, resolution=4, fill="noise", dtype=dtype)
    colors.save(out / "py.mcol")
    run_cli("new", shape(name), "--resolution", 4, "--fill", "noise", "--type", dtype,
            "--out", out / "cli.mcol", "--quiet")
    assert (out / "py.mcol").read_bytes() == (out / "cli.mcol").read_bytes()
    loaded = mc.MeshColors.load(out / "cli.mcol", cage)
    assert loaded.colors.tobytes() == colors.colors.tobytes()
    assert loaded.dtype == colors.colors.dtype == {"u8": np.uint8, "f16": np.float16,
                                                   "f32": np.float32}[dtype]


def random_points(cage, layout, n, rng):
    face = rng.integers(0, cage.num_faces, n)
    sub = np.array([rng.integers(0, layout.num_subfaces(int(f))) for f in face])
    u = rng.random(n)
    v = rng.random(n)
    # Points on borders and corners too: the shared-edge paths.
    u[: n // 8] = np.round(u[: n // 8])
    v[n // 8: n // 4] = 0.0
    triangle = (cage.face_sizes[face] == 3) & (layout.division == "natural")
    over = triangle & (u + v > 1)
    u[over], v[over] = 1 - u[over], 1 - v[over]
    return face, sub, u, v


@pytest.mark.parametrize("name", SAMPLE_CAGES + ["cow"])
@pytest.mark.parametrize("filter", ["linear", "nearest"])
def test_evaluate_matches_cli_sample_bit_for_bit(name, filter, out):
    path = str(COW) if name == "cow" else shape(name)
    cage = mc.Cage.load(path)
    colors = mc.MeshColors.new(cage, resolution=8, fill="noise", dtype="f32")
    colors.save(out / "c.mcol")
    rng = np.random.default_rng(13)
    face, sub, u, v = random_points(cage, colors.layout, 400, rng)
    values = colors.evaluate(face, u, v, sub=sub, filter=filter)
    assert values.shape == (400, 3) and values.dtype == np.float32
    # %.17g prints each double exactly; the CLI rounds it to float as numpy does.
    text = "".join(f"{f} {s} {a:.17g} {b:.17g}\n" for f, s, a, b in zip(face, sub, u, v))
    done = run_cli("sample", out / "c.mcol", "--cage", path, "--at", "-", "--scheme", "none"
                   if colors.layout.division == "natural" else "bilinear",
                   "--filter", filter, input=text)
    cli = np.array([[float(x) for x in line.split()[-3:]] for line in done.stdout.splitlines()],
                   dtype=np.float32)
    assert cli.tobytes() == values.tobytes()


def test_colors_view_is_zero_copy_and_writable(out):
    cage = mc.Cage.load(shape("catmark_cube.obj"))
    colors = mc.MeshColors.new(cage, resolution=2, dtype="f32", channels=1)
    view = colors.colors
    assert view.shape == (colors.num_colors, 1) and view.flags.writeable
    view[:] = 0.25
    assert np.all(colors.colors == 0.25)
    assert np.all(colors.evaluate(np.arange(6), 0.3, 0.6) == 0.25)
    colors.save(out / "q.mcol")
    assert np.all(mc.MeshColors.load(out / "q.mcol", cage).colors == 0.25)
    assert view.__array_interface__["data"][0] == colors.colors.__array_interface__["data"][0]
    del colors
    view[0] = 1.0  # the view keeps the colors alive
    assert view[0] == 1.0


@pytest.mark.parametrize("name", SAMPLE_CAGES)
def test_layout_index_site_round_trip(name):
    cage = mc.Cage.load(shape(name))
    layout = mc.MeshColors.new(cage, resolution=4).layout
    sites = layout.locate()
    index = layout.index_of(sites["kind"], sites["element"], sites["sub"], sites["i"], sites["j"])
    assert np.array_equal(index, np.arange(layout.num_colors))
    assert np.sum(sites["kind"] == mc.Layout.VERTEX) == layout.num_vertex_colors
    assert np.sum(sites["kind"] == mc.Layout.EDGE) == layout.num_edge_colors
    assert np.sum(sites["kind"] == mc.Layout.FACE) == layout.num_face_colors
    # Evaluating at each color's own point reads the color back exactly.
    colors = mc.MeshColors.new(cage, resolution=4, fill="noise", dtype="f32")
    p = colors.layout.site_points()
    assert colors.evaluate(p["face"], p["u"], p["v"], sub=p["sub"]).tobytes() == \
        colors.colors.tobytes()


def test_fill_with_a_python_function():
    cage = mc.Cage.load(shape("catmark_cube.obj"))
    colors = mc.MeshColors.new(cage, resolution=4, fill=lambda p: p[:, :1] * 0 + 0.5,
                               channels=1, dtype=np.float32, scheme="none")
    assert np.all(colors.colors == 0.5)


@pytest.mark.parametrize("args, kwargs, error, text", [
    ((7, 0.5, 0.5), {}, ValueError, "face[0] = 7 is out of range (the cage has 6 faces)"),
    ((-1, 0.5, 0.5), {}, ValueError, "face[0] = -1 is out of range"),
    ((0.5, 0.5, 0.5), {}, TypeError, "face: expected integers, got dtype float64"),
    ((0, "a", 0.5), {}, TypeError, "u: expected real numbers"),
    ((0, np.nan, 0.5), {}, ValueError, "point 0 (face 0, sub-face 0, u nan"),
    (([0, 1], [0.5, 1.5], 0.5), {}, ValueError, "point 1 (face 1"),
    (([0, 1], [0.5, 0.5, 0.5], 0.5), {}, ValueError, "do not broadcast"),
    (([[0]], 0, 0), {}, ValueError, "face must be one-dimensional"),
    ((0, 0.5, 0.5), dict(sub=1), ValueError, "sub-face is out of range"),
    ((0, 0.5, 0.5), dict(filter="cubic"), ValueError, "filter: 'cubic' is not"),
])
def test_evaluate_errors(args, kwargs, error, text):
    cage = mc.Cage.load(shape("catmark_cube.obj"))
    colors = mc.MeshColors.new(cage, resolution=4)
    with pytest.raises(error) as raised:
        colors.evaluate(*args, **kwargs)
    assert text in str(raised.value)


@pytest.mark.parametrize("kwargs, error, text", [
    (dict(resolution=0), ValueError, "resolution: 0 is outside"),
    (dict(resolution=[4, 4]), ValueError, "resolution must have shape (6,)"),
    (dict(resolution=4, dtype="f64"), ValueError, "is not a color type"),
    (dict(resolution=4, channels=0), ValueError, "channels: 0 is outside"),
    (dict(resolution=4, scheme="doo-sabin"), ValueError, "scheme: 'doo-sabin'"),
    (dict(resolution=4, fill="plaid"), ValueError, "unknown fill 'plaid'"),
    (dict(resolution=4, positioning="hex"), ValueError, "positioning: 'hex'"),
])
def test_new_errors(kwargs, error, text):
    cage = mc.Cage.load(shape("catmark_cube.obj"))
    with pytest.raises(error) as raised:
        mc.MeshColors.new(cage, **kwargs)
    assert text in str(raised.value)


def test_load_errors(out):
    cube = mc.Cage.load(shape("catmark_cube.obj"))
    car = mc.Cage.load(shape("catmark_car.obj"))
    mc.MeshColors.new(cube, resolution=2).save(out / "cube.mcol")
    with pytest.raises(ValueError, match="cube.mcol"):
        mc.MeshColors.load(out / "cube.mcol", car)
    with pytest.raises(OSError):
        mc.MeshColors.load(out / "missing.mcol", cube)
    with pytest.raises(OSError):
        mc.MeshColors.new(cube, resolution=2).save(out / "no" / "dir" / "x.mcol")


def loadable(name):
    try:
        return mc.Cage.load(shape(name), warn=lambda text: None)
    except (ValueError, OSError, RuntimeError) as e:
        pytest.skip(f"{name} does not load: {e}")


@pytest.mark.parametrize("name", CAGES + ["cow"])
def test_evaluate_matches_the_cpp_call_on_every_cage(name):
    """MeshColors.evaluate gives the bytes of meshcolors::evaluate on the same points, in
    every batch order (automatic, as given, grouped by face): shuffled points with borders
    and corners, both filters."""
    cage = mc.Cage.load(str(COW)) if name == "cow" else loadable(name)
    colors = mc.MeshColors.new(cage, resolution=5, dtype="f32")
    rng = np.random.default_rng(len(name))
    colors.colors[:] = rng.random(colors.colors.shape, dtype=np.float32)
    face, sub, u, v = random_points(cage, colors.layout, 3000, rng)
    for filter in ("linear", "nearest"):
        values = colors.evaluate(face, u, v, sub=sub, filter=filter)
        for order in ("automatic", "as-given", "by-face"):
            cpp = _timing.evaluate_values(colors, face, u, v, sub, filter=filter, order=order)
            assert cpp.tobytes() == values.tobytes(), (filter, order)


def test_evaluate_of_a_large_batch_is_the_cpp_call():
    """More than one batch of 2^20 points on colors beyond a core's caches (the automatic
    order groups them by face): the bytes of the C++ call on the whole array at once, and
    an invalid point past the first batch named by its index in the whole call."""
    cow = mc.Cage.load(str(COW))
    colors = mc.MeshColors.new(cow, resolution=24, fill="noise", dtype="f32")
    assert colors.colors.nbytes > 4 << 20
    n = (1 << 20) + 4321
    rng = np.random.default_rng(5)
    face = rng.integers(0, cow.num_faces, n)
    u, v = rng.random(n), rng.random(n)
    over = u + v > 1
    u[over], v[over] = 1 - u[over], 1 - v[over]
    values = colors.evaluate(face, u, v)
    cpp = _timing.evaluate_values(colors, face, u, v)
    assert values.shape == (n, 3) and cpp.tobytes() == values.tobytes()
    u[(1 << 20) + 7] = 1.5
    with pytest.raises(ValueError, match=f"point {(1 << 20) + 7}"):
        colors.evaluate(face, u, v)
