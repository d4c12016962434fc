"""meshcolors.usd.export and `meshcolors export --out X.usda` (docs/usd.md, "Export"): the
exported stage reopened with pxr has the texture coordinates, interpolation and material
network, and it is the exchange layer's asset (the OBJ export's numbers, bit for bit)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from pxr import Usd, UsdGeom, UsdShade

import meshcolors
from meshcolors import usd

ROOT = Path(__file__).resolve().parents[2]
SHAPES = ROOT / "data" / "opensubdiv-shapes"
CLI = Path(os.environ.get("MESHCOLORS_CLI", ROOT / "build" / "bin" / "meshcolors"))


def colors_on(name, resolution=4, scheme="catmark", channels=3):
    cage = meshcolors.Cage.load(SHAPES / name, warn=lambda text: None)
    return cage, meshcolors.MeshColors.new(cage, resolution=resolution, fill="checker",
                                           scheme=scheme, channels=channels)


def source(shader_input):
    """The shader and output name an input is connected to."""
    connected, name, _ = shader_input.GetConnectedSource()
    return UsdShade.Shader(connected.GetPrim()), name


def check_stage(path, faces, texture):
    """The exported stage's contract, as a renderer meets it."""
    stage = Usd.Stage.Open(str(path))
    meshes = [p for p in stage.Traverse() if p.IsA(UsdGeom.Mesh)]
    assert len(meshes) == 1
    mesh = UsdGeom.Mesh(meshes[0])
    assert len(mesh.GetFaceVertexCountsAttr().Get()) == faces
    assert mesh.GetFaceVaryingLinearInterpolationAttr().Get() == "all"
    primvars = UsdGeom.PrimvarsAPI(mesh)
    st = primvars.GetPrimvar("st")
    assert st.GetInterpolation() == UsdGeom.Tokens.faceVarying
    assert st.GetTypeName() == "texCoord2f[]"
    assert len(st.ComputeFlattened()) == len(mesh.GetFaceVertexIndicesAttr().Get())
    td = primvars.GetPrimvar("meshcolors:tdelta")
    assert td.GetInterpolation() == UsdGeom.Tokens.uniform
    assert len(td.Get()) == faces
    material, _ = UsdShade.MaterialBindingAPI(mesh.GetPrim()).ComputeBoundMaterial()
    assert material
    surface = material.ComputeSurfaceSource()[0]
    assert surface.GetIdAttr().Get() == "UsdPreviewSurface"
    tex, output = source(surface.GetInput("diffuseColor"))
    assert (tex.GetIdAttr().Get(), output) == ("UsdUVTexture", "rgb")
    asset = tex.GetInput("file").Get()
    assert asset.path == "./" + texture
    assert Path(asset.resolvedPath) == Path(path).parent / texture
    reader, output = source(tex.GetInput("st"))
    assert (reader.GetIdAttr().Get(), output) == ("UsdPrimvarReader_float2", "result")
    assert reader.GetInput("varname").Get() == "st"
    return stage, mesh, td  # the stage keeps its prims alive


def test_export_is_the_exchange_asset_with_a_material(tmp_path):
    for name, scheme in [("catmark_cube.obj", "catmark"), ("bilinear_nonquads0.obj", "bilinear"),
                         ("loop_cube.obj", "loop")]:
        cage, colors = colors_on(name, scheme=scheme)
        out = tmp_path / (Path(name).stem + ".usda")
        result = usd.export(cage, colors, out, scheme=scheme)
        assert result["files"] == [str(out), str(tmp_path / (Path(name).stem + ".png"))]
        # The same asset as the OBJ export: faces, positions, texture coordinates, image.
        obj = tmp_path / "ref" / (Path(name).stem + ".obj")
        obj.parent.mkdir(exist_ok=True)
        meshcolors.export(colors, obj, all_levels=True)
        ref = meshcolors.Cage.load(obj)
        stage, mesh, td = check_stage(out, ref.num_faces, Path(name).stem + ".png")
        assert result["faces"] == ref.num_faces and result["texcoords"] == len(ref.uvs)
        st = np.asarray(UsdGeom.PrimvarsAPI(mesh).GetPrimvar("st").ComputeFlattened())
        assert np.array_equal(st.view(np.uint32), ref.uvs[ref.uv_indices].view(np.uint32))
        points = np.asarray(mesh.GetPointsAttr().Get())
        assert np.array_equal(points.view(np.uint32), ref.positions.view(np.uint32))
        assert mesh.GetSubdivisionSchemeAttr().Get() == {
            "catmark": "catmullClark", "bilinear": "bilinear", "loop": "loop"}[scheme]
        png = (tmp_path / (Path(name).stem + ".png")).read_bytes()
        assert png == obj.with_suffix(".png").read_bytes()
        if scheme != "loop":  # quads: t_delta = level-0 texel of the face's corner 0 - t_s
            assert np.all(np.asarray(td.Get()) % 1 == 0.5)
    # Nothing else was left beside the layers (the temporary asset is gone).
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != "ref") == sorted(
        ["catmark_cube.usda", "catmark_cube.png", "bilinear_nonquads0.usda",
         "bilinear_nonquads0.png", "loop_cube.usda", "loop_cube.png"])


def test_export_with_every_level_and_binary_layers(tmp_path):
    cage, colors = colors_on("catmark_cube.obj", resolution=8)
    result = usd.export(cage, colors, tmp_path / "cube.usdc", levels=True)
    assert result["levels"] == 4
    names = [Path(f).name for f in result["files"]]
    assert names == ["cube.usdc", "cube.png", "cube_level1.png", "cube_level2.png",
                     "cube_level3.png"]
    assert (tmp_path / "cube.usdc").read_bytes()[:8] == b"PXR-USDC"
    stage, _, td = check_stage(tmp_path / "cube.usdc", 6, "cube.png")
    levels = td.GetAttr().GetCustomDataByKey("meshcolors")
    assert list(levels["levelFiles"]) == ["./" + n for n in names[1:]]
    assert levels["levelWidths"][0] == result["width"]
    assert levels["levelHeights"][0] == result["height"]
    usd.export(cage, colors, tmp_path / "cube.usd")
    assert (tmp_path / "cube.usd").read_bytes()[:8] == b"PXR-USDC"


def check_udim_stage(path, texture, pages):
    """A paged export: the material reads NAME.<UDIM>.png, usd-core resolves one tile per
    page, and every face's texture coordinates lie in an existing tile (that of its page)."""
    stage = Usd.Stage.Open(str(path))
    mesh = UsdGeom.Mesh([p for p in stage.Traverse() if p.IsA(UsdGeom.Mesh)][0])
    material, _ = UsdShade.MaterialBindingAPI(mesh.GetPrim()).ComputeBoundMaterial()
    tex, _ = source(material.ComputeSurfaceSource()[0].GetInput("diffuseColor"))
    asset = tex.GetInput("file").Get()
    assert asset.path == "./" + texture
    assert UsdShade.UdimUtils.IsUdimIdentifier(asset.path)
    tiles = UsdShade.UdimUtils.ResolveUdimTilePaths(asset.path, stage.GetRootLayer())
    assert sorted(int(t[1]) for t in tiles) == list(range(1001, 1001 + pages))
    for resolved, _ in tiles:
        assert Path(str(resolved)).is_file()
    st = np.asarray(UsdGeom.PrimvarsAPI(mesh).GetPrimvar("st").ComputeFlattened())
    tile = 1001 + np.floor(st[:, 0]).astype(int) + 10 * np.floor(st[:, 1]).astype(int)
    assert set(tile) <= set(range(1001, 1001 + pages))
    custom = UsdGeom.PrimvarsAPI(mesh).GetPrimvar("meshcolors:tdelta").GetAttr() \
        .GetCustomDataByKey("meshcolors")
    assert custom["pages"] == pages
    assert list(custom["tiles"]) == list(range(1001, 1001 + pages))
    return st


def test_export_of_pages_writes_udim_tiles(tmp_path):
    cage, colors = colors_on("catmark_car.obj")
    result = usd.export(cage, colors, tmp_path / "car.usda", page_size=64, levels=True)
    pages = result["pages"]
    assert pages > 1
    st = check_udim_stage(tmp_path / "car.usda", "car.<UDIM>.png", pages)
    # The exchange layer's OBJ asset of the same atlas: the same UVs and the same tiles.
    obj = tmp_path / "ref" / "car.obj"
    obj.parent.mkdir()
    atlas = meshcolors.pack(colors, page_size=64, range="unit")
    assert atlas.num_pages == pages
    meshcolors.export(colors, obj, atlas=atlas, all_levels=True)
    ref = meshcolors.Cage.load(obj)
    assert np.array_equal(st.view(np.uint32), ref.uvs[ref.uv_indices].view(np.uint32))
    names = [Path(f).name for f in result["files"]]
    assert names[0] == "car.usda"
    for level in range(result["levels"]):
        level_stem = "car" if level == 0 else f"car_level{level}"
        for p in range(pages):
            name = f"{level_stem}.{1001 + p}.png"
            assert name in names
            assert (tmp_path / name).read_bytes() == (obj.parent / name).read_bytes()
    assert len(names) == 1 + result["levels"] * pages


def test_export_refuses_what_an_8_bit_texture_cannot_hold(tmp_path):
    cage = meshcolors.Cage.load(SHAPES / "catmark_cube.obj")
    colors = meshcolors.MeshColors.new(cage, resolution=2, scheme="catmark", dtype="f32")
    colors.colors[5, 1] = 1.5
    with pytest.raises(ValueError, match=r"color 5 .* channel 1 is 1\.5"):
        usd.export(cage, colors, tmp_path / "x.usda")
    with pytest.raises(ValueError, match="not a USD file name"):
        usd.export(cage, colors, tmp_path / "x.obj")
    assert list(tmp_path.iterdir()) == []


# --- the command line ----------------------------------------------------------------------


def cli_env(**extra):
    env = dict(os.environ)
    package_root = str(Path(meshcolors.__file__).resolve().parent.parent)
    env["PYTHONPATH"] = os.pathsep.join([package_root, env.get("PYTHONPATH", "")])
    env["MESHCOLORS_PYTHON"] = sys.executable
    env.update(extra)
    return env


def run_cli(args, env, cwd):
    return subprocess.run([str(CLI), *args], env=env, cwd=cwd, capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, timeout=120)


def cli_new_and_export(tmp_path, shape, stem, *export_args):
    """`meshcolors new` (R = 4, checker) on a bundled shape, then `export` of it to
    STEM.usda with export_args; the export's JSON report."""
    env = cli_env()
    cage = str(SHAPES / shape)
    r = run_cli(["new", cage, "--resolution", "4", "--fill", "checker", "--out", stem + ".mcol",
                 "--quiet"], env, tmp_path)
    assert r.returncode == 0, r.stderr
    r = run_cli(["export", stem + ".mcol", "--cage", cage, "--out", stem + ".usda", *export_args,
                 "--json"], env, tmp_path)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


@pytest.mark.skipif(not CLI.exists(), reason="the meshcolors command is not built")
def test_cli_exports_usd_and_reads_it_back(tmp_path):
    env = cli_env()
    report = cli_new_and_export(tmp_path, "catmark_cube.obj", "c", "--levels", "all")
    assert report["format"] == "usda" and report["levels"] == 3 and report["faces"] == 6
    assert report["files"] == ["c.usda", "c.png", "c_level1.png", "c_level2.png"]
    for f in report["files"]:
        assert (tmp_path / f).is_file()
    check_stage(tmp_path / "c.usda", 6, "c.png")
    # The library's view of the same asset: the mesh of the exported layer as a cage.
    r = run_cli(["info", "c.usda", "--resolution", "2", "--json"], env, tmp_path)
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert (info["vertices"], info["faces"]) == (8, 6)
    assert "subdivisionScheme" in info["scheme_source"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".meshcolors")]


@pytest.mark.skipif(not CLI.exists(), reason="the meshcolors command is not built")
def test_cli_exports_pages_to_usd(tmp_path):
    report = cli_new_and_export(tmp_path, "catmark_car.obj", "car", "--page-size", "64")
    assert report["pages"] > 1
    assert report["files"] == ["car.usda"] + [f"car.{1001 + p}.png"
                                              for p in range(report["pages"])]
    for f in report["files"]:
        assert (tmp_path / f).is_file()
    check_udim_stage(tmp_path / "car.usda", "car.<UDIM>.png", report["pages"])


@pytest.mark.skipif(not CLI.exists(), reason="the meshcolors command is not built")
def test_cli_without_the_package_says_what_to_install(tmp_path):
    # A Python that finds neither the package nor pxr: the same interpreter without its site.
    bare = tmp_path / "bare-python"
    bare.write_text(f'#!/bin/sh\nexec "{sys.executable}" -S -I "$@"\n')
    bare.chmod(0o755)
    env = cli_env(MESHCOLORS_PYTHON=str(bare))
    cube = str(SHAPES / "catmark_cube.obj")
    r = run_cli(["new", cube, "--resolution", "2", "--fill", "checker", "--out", "c.mcol",
                 "--quiet"], env, tmp_path)
    assert r.returncode == 0, r.stderr
    r = run_cli(["export", "c.mcol", "--cage", cube, "--out", "c.usda"], env, tmp_path)
    assert r.returncode == 2
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("meshcolors: USD needs the meshcolors package")
    assert "python3 -m pip install usd-core" in lines[0]
    assert "MESHCOLORS_PYTHON" in lines[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bare-python", "c.mcol"]
