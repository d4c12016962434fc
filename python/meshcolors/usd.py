"""USD in and out (docs/usd.md), through pxr from PyPI's usd-core.

- read_mesh / write_mesh: a UsdGeomMesh <-> a Cage (points, faces, subdivision scheme and
  rules, creases, corners, holes, primvars:st as the cage's face-varying UVs);
- write_colors / read_colors: mesh colors stored on the mesh prim in a schema-free layout
  (primvars:meshcolors:faceResolution, meshcolors:edgeResolution, meshcolors:colors with
  its customData) that loads back bit for bit;
- export: mesh colors for rendering: the mesh with its mesh color texture coordinates as
  primvars:st (faceVarying, faceVaryingLinearInterpolation = "all"), a UsdPreviewSurface +
  UsdUVTexture material reading the atlas PNG written beside the layer, and the 4D
  coordinates' per-face offsets t_delta as primvars:meshcolors:tdelta. The asset itself is
  the exchange layer's (the same faces, texture coordinates and images as `meshcolors export
  --out X.obj`), authored as USD here.

`python3 -m meshcolors.usd` is the command line the `meshcolors` CLI runs for USD
(`python3 -m meshcolors.usd --help`). Errors: ValueError for what the input cannot hold
(naming the file, prim and element), OSError for files.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
from typing import Callable, Dict, List, Optional

import numpy as np
from pxr import Sdf, Usd, UsdGeom, UsdShade, Vt

from . import Cage, MeshColors
from . import _meshcolors
from . import _usd_stage as _stage

__all__ = ["list_meshes", "read_mesh", "mesh_scheme", "write_mesh", "write_colors",
           "read_colors", "export", "asset_to_usd", "main"]


def _check_scheme_fits(colors: MeshColors, scheme: Optional[str], where: str) -> None:
    """ValueError naming `where` unless the colors' face division fits the scheme on their
    cage: the scheme's own division, or the other one where the two are one lattice (a cage
    without triangles: 'natural' colors under catmark or bilinear, 'quads' colors on the
    polygons or under loop). The library's divisions_agree, as `meshcolors export` checks."""
    _meshcolors._usd_check_scheme_fits(colors, scheme, f"{where}: the layout")


def _scheme_arg(scheme) -> Optional[str]:
    if scheme is None or scheme == "none":
        return None
    if scheme not in ("catmark", "loop", "bilinear"):
        raise ValueError(f"scheme '{scheme}' is not catmark, loop, bilinear or none")
    return scheme


def list_meshes(path: str | os.PathLike) -> List[str]:
    """The prim paths of every UsdGeomMesh in the file, in traversal order."""
    return _stage.meshes(_stage.open_stage(os.fspath(path)))


def _cage_from(data: _stage.MeshData, **options) -> Cage:
    has_uvs = data.uv_indices is not None
    return Cage.from_arrays(data.positions, data.face_sizes, data.face_vertices,
                            data.uvs if has_uvs else None, data.uv_indices if has_uvs else None,
                            data.tags, name=data.name, **options)


def read_mesh(path: str | os.PathLike, prim_path: Optional[str] = None,
              time: float | Usd.TimeCode | None = None, *, allow_non_manifold: bool = False,
              allow_inconsistent_orientation: bool = False) -> Cage:
    """The UsdGeomMesh at prim_path (default: the file's only mesh) at `time` (a number or
    Usd.TimeCode; default: the default time) as a Cage named "FILE:/prim/path".

    subdivisionScheme is not part of a Cage: mesh_scheme() gives it. A leftHanded mesh's
    faces are reversed (corner 0 kept): cages are right-handed. Raises OSError for a missing
    or unreadable file, ValueError for no mesh, several meshes without prim_path (listing
    them), a prim that is not a mesh, a bad time code, or data a cage cannot hold."""
    data = _stage.read_mesh_data(os.fspath(path), prim_path, time)
    return _cage_from(data, allow_non_manifold=allow_non_manifold,
                      allow_inconsistent_orientation=allow_inconsistent_orientation)


def mesh_scheme(path: str | os.PathLike, prim_path: Optional[str] = None,
                time: float | Usd.TimeCode | None = None) -> Optional[str]:
    """The mesh's subdivisionScheme as the library names it: 'catmark' (catmullClark),
    'loop', 'bilinear', or None (none: the cage's own polygons)."""
    path = os.fspath(path)
    stage = _stage.open_stage(path)  # alive while its prim is read
    mesh = _stage.find_mesh(stage, path, prim_path)
    return _stage.mesh_scheme(mesh, f"{path}:{mesh.GetPath()}", _stage.time_code(time))


def _mesh_data(cage: Cage, scheme: Optional[str]) -> _stage.MeshData:
    return _stage.MeshData(
        positions=np.asarray(cage.positions), face_sizes=np.asarray(cage.face_sizes),
        face_vertices=np.asarray(cage.face_vertices),
        uvs=np.asarray(cage.uvs) if cage.has_uvs else None,
        uv_indices=np.asarray(cage.uv_indices) if cage.has_uvs else None,
        tags=cage.tags, name=cage.name, scheme=scheme)


def write_mesh(cage: Cage, path: str | os.PathLike, prim_path: Optional[str] = None, *,
               scheme: Optional[str] = "catmark") -> List[str]:
    """Writes the cage as a UsdGeomMesh at prim_path (default: /<the cage file's stem>), the
    layer's default prim, atomically (.usda text, .usdc or .usd binary crate). Every rule is
    authored explicitly (docs/usd.md, "Cages"). Raises ValueError for a tag USD cannot hold
    (hierarchical edits), OSError when the file cannot be written. Returns [path]."""
    scheme = _scheme_arg(scheme)
    prim_path = prim_path or _stage.default_prim_path(cage.name)
    stage = _stage.new_stage(prim_path)
    _stage.define_mesh(stage, prim_path, _mesh_data(cage, scheme))
    return _stage.save_stage(stage, os.fspath(path))


def _dtype_name(colors: MeshColors) -> str:
    return {np.dtype(np.uint8): "u8", np.dtype(np.float16): "f16",
            np.dtype(np.float32): "f32"}[np.dtype(colors.dtype)]


def write_colors(colors: MeshColors, path: str | os.PathLike, prim_path: Optional[str] = None,
                 *, scheme: Optional[str] = "catmark") -> List[str]:
    """Writes the colors' cage (as write_mesh) with the mesh colors stored on its prim in the
    schema-free layout of docs/usd.md ("Mesh colors in USD"); read_colors gives them back bit
    for bit. The scheme must fit the layout's face division as `meshcolors` checks it
    (catmark and bilinear: quads; loop and none: natural; on a cage without triangles
    either). Returns [path]."""
    scheme = _scheme_arg(scheme)
    layout = colors.layout
    _check_scheme_fits(colors, scheme, os.fspath(path))
    cage = colors.cage
    prim_path = prim_path or _stage.default_prim_path(cage.name)
    stage = _stage.new_stage(prim_path)
    mesh = _stage.define_mesh(stage, prim_path, _mesh_data(cage, scheme))
    _stage.write_colors_data(mesh, _stage.ColorsData(
        face_resolutions=np.asarray(layout.face_resolutions),
        edge_resolutions=np.asarray(layout.edge_resolutions), positioning=layout.positioning,
        division=layout.division, colors=np.asarray(colors.colors),
        fingerprint=_meshcolors._usd_fingerprint(cage), vertices=cage.num_vertices,
        edges=cage.num_edges, faces=cage.num_faces))
    return _stage.save_stage(stage, os.fspath(path))


def read_colors(path: str | os.PathLike, cage: Optional[Cage] = None,
                prim_path: Optional[str] = None) -> MeshColors:
    """The mesh colors write_colors stored on the mesh at prim_path (default: the only
    mesh), on `cage` (default: the cage read from the same prim, read_mesh). Raises
    ValueError when the prim holds no mesh colors, their layout is malformed, they were
    made for another cage (element counts, topology fingerprint), or the mesh's
    subdivisionScheme does not fit their face division (as write_colors checks)."""
    path = os.fspath(path)
    stage = _stage.open_stage(path)
    mesh = _stage.find_mesh(stage, path, prim_path)
    where = f"{path}:{mesh.GetPath()}"
    data = _stage.read_colors_data(mesh, where)
    if cage is None:
        cage = read_mesh(path, str(mesh.GetPath()))
    counts = (cage.num_vertices, cage.num_edges, cage.num_faces)
    if counts != (data.vertices, data.edges, data.faces):
        raise ValueError(f"{where}: the mesh colors are for a cage with {data.vertices} "
                         f"vertices, {data.edges} edges, {data.faces} faces; this cage has "
                         f"{counts[0]}, {counts[1]}, {counts[2]}")
    fingerprint = _meshcolors._usd_fingerprint(cage)
    if fingerprint != data.fingerprint:
        raise ValueError(f"{where}: the mesh colors were made for another cage (fingerprint "
                         f"0x{data.fingerprint:016x} vs 0x{fingerprint:016x})")
    colors = _meshcolors._usd_mesh_colors(cage, data.face_resolutions, data.edge_resolutions,
                                          data.positioning, data.division, data.colors, where)
    _check_scheme_fits(colors, _stage.mesh_scheme(mesh, where), where)
    return colors


# --- export: mesh colors for rendering ---------------------------------------------------

LOOKS = "Looks"
MATERIAL = "meshcolors"


def _author_material(stage: Usd.Stage, mesh: UsdGeom.Mesh, texture: str,
                     channels: int) -> UsdShade.Material:
    """UsdPreviewSurface <- UsdUVTexture(texture) <- UsdPrimvarReader_float2(st), bound to
    the mesh. Bilinear lookups on the level-0 atlas reproduce the mesh colors."""
    root = Sdf.Path(str(mesh.GetPath())).GetPrefixes()[0]
    looks = root.AppendChild(LOOKS)
    UsdGeom.Scope.Define(stage, looks)
    material = UsdShade.Material.Define(stage, looks.AppendChild(MATERIAL))
    surface = UsdShade.Shader.Define(stage, material.GetPath().AppendChild("PreviewSurface"))
    surface.CreateIdAttr("UsdPreviewSurface")
    surface.CreateInput("roughness", Sdf.ValueTypeNames.Float).Set(0.8)
    surface.CreateInput("metallic", Sdf.ValueTypeNames.Float).Set(0.0)
    reader = UsdShade.Shader.Define(stage, material.GetPath().AppendChild("stReader"))
    reader.CreateIdAttr("UsdPrimvarReader_float2")
    reader.CreateInput("varname", Sdf.ValueTypeNames.Token).Set("st")
    st = reader.CreateOutput("result", Sdf.ValueTypeNames.Float2)
    tex = UsdShade.Shader.Define(stage, material.GetPath().AppendChild("MeshColorTexture"))
    tex.CreateIdAttr("UsdUVTexture")
    tex.CreateInput("file", Sdf.ValueTypeNames.Asset).Set(Sdf.AssetPath("./" + texture))
    tex.CreateInput("st", Sdf.ValueTypeNames.Float2).ConnectToSource(st)
    # Every lookup stays inside its face's block: no wrapping is ever needed.
    tex.CreateInput("wrapS", Sdf.ValueTypeNames.Token).Set("clamp")
    tex.CreateInput("wrapT", Sdf.ValueTypeNames.Token).Set("clamp")
    tex.CreateInput("sourceColorSpace", Sdf.ValueTypeNames.Token).Set(
        "sRGB" if channels >= 3 else "raw")
    rgb = tex.CreateOutput("rgb", Sdf.ValueTypeNames.Float3)
    surface.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f).ConnectToSource(rgb)
    if channels in (2, 4):
        alpha = tex.CreateOutput("a", Sdf.ValueTypeNames.Float)
        surface.CreateInput("opacity", Sdf.ValueTypeNames.Float).ConnectToSource(alpha)
    material.CreateSurfaceOutput().ConnectToSource(surface.ConnectableAPI(), "surface")
    UsdShade.MaterialBindingAPI.Apply(mesh.GetPrim()).Bind(material)
    return material


def asset_to_usd(obj_path: str | os.PathLike, path: str | os.PathLike, *,
                 scheme: Optional[str] = "catmark", levels: bool = False,
                 prim_path: Optional[str] = None, name: Optional[str] = None) -> Dict:
    """Authors an OBJ asset of the exchange layer (`meshcolors export --out X.obj --levels
    all`: X.obj, X.mtl, X.png, X_level<l>.png, X.levels.json) as USD at `path`: the mesh
    (faces, texture coordinates and tags as exported; faceVaryingLinearInterpolation "all"),
    primvars:meshcolors:tdelta, the material, and the level images copied beside the layer
    (NAME.png, NAME_level<l>.png with `levels`; NAME = the layer's stem), all as one set.
    Returns what export() returns."""
    obj_path, path = os.fspath(obj_path), os.fspath(path)
    _stage.check_extension(path)
    scheme = _scheme_arg(scheme)
    source_dir = os.path.dirname(os.path.abspath(obj_path))
    source_stem = os.path.splitext(os.path.basename(obj_path))[0]
    with open(os.path.join(source_dir, source_stem + ".levels.json"), encoding="utf-8") as f:
        table = json.load(f)
    asset = Cage.load(obj_path)
    data = _mesh_data(asset, scheme)
    data.tags = [t for t in data.tags if t["name"] != "facevaryinginterpolateboundary"]
    data.tags.append(_stage.tag("facevaryinginterpolateboundary", [5]))  # "all"
    data.name = name or data.name
    td = np.asarray(table["td"], dtype=np.float32).reshape(-1, 2)
    if len(td) != asset.num_faces:
        raise ValueError(f"{obj_path}: the levels table has {len(td)} faces, the asset "
                         f"{asset.num_faces}")

    stem = os.path.splitext(os.path.basename(path))[0]
    level_table = table["levels"] if levels else table["levels"][:1]
    # Several pages: each level is UDIM tiles NAME.<UDIM>.png (1001 + page), the token
    # UsdUVTexture resolves per lookup from the tile the texture coordinate lies in.
    pages = int(table.get("pages", 1))
    udim = ".<UDIM>" if pages > 1 else ""
    images = [(f"{stem}{udim}.png" if e["level"] == 0 else f"{stem}_level{e['level']}{udim}.png",
               os.path.join(source_dir, e["file"]), e) for e in level_table]
    tiles = [str(1001 + p) for p in range(pages)]

    def tile_files(name: str, src: str):
        """(layer-relative name, source file) of every tile of one level image."""
        if pages == 1:
            return [(name, src)]
        return [(name.replace("<UDIM>", t), src.replace("<UDIM>", t)) for t in tiles]
    prim_path = prim_path or _stage.default_prim_path(data.name)
    stage = _stage.new_stage(prim_path)
    mesh = _stage.define_mesh(stage, prim_path, data)
    tdelta = UsdGeom.PrimvarsAPI(mesh).CreatePrimvar(
        "meshcolors:tdelta", Sdf.ValueTypeNames.Float2Array, UsdGeom.Tokens.uniform)
    tdelta.Set(Vt.Vec2fArray.FromNumpy(td))
    tdelta.GetAttr().SetCustomDataByKey("meshcolors", {
        "meaning": "t_delta of each face in texels: the level-l texel coordinate of a face point "
                   "is t_s / 2^l + t_delta, t_s = st * (level-0 width, height) - t_delta",
        "levelFiles": Vt.StringArray(["./" + n for n, _, _ in images]),
        "levelWidths": Vt.IntArray([int(e["width"]) for _, _, e in images]),
        "levelHeights": Vt.IntArray([int(e["height"]) for _, _, e in images]),
        "pages": pages,
        "tiles": Vt.IntArray([int(t) for t in tiles]),
    })
    channels = _png_channels(tile_files(images[0][0], images[0][1])[0][1])
    _author_material(stage, mesh, images[0][0], channels)
    beside = [(n, (lambda src: lambda tmp: shutil.copyfile(src, tmp))(src))
              for name, source, _ in images for n, src in tile_files(name, source)]
    files = _stage.save_stage(stage, path, beside)
    first = table["levels"][0]
    return {"format": os.path.splitext(path)[1].lstrip(".").lower(), "files": files,
            "vertices": asset.num_vertices, "faces": asset.num_faces,
            "texcoords": int(len(asset.uvs)), "levels": len(images),
            "width": int(first["width"]), "height": int(first["height"]), "pages": pages}


def _png_channels(png: str) -> int:
    """Channels of a PNG from its IHDR colour type (gray 1, gray+alpha 2, RGB 3, RGBA 4)."""
    with open(png, "rb") as f:
        header = f.read(26)
    if len(header) < 26 or header[:8] != b"\x89PNG\r\n\x1a\n":
        raise OSError(f"{png}: not a PNG file")
    return {0: 1, 4: 2, 2: 3, 6: 4}.get(header[25], 3)


def export(cage: Cage, colors: MeshColors, path: str | os.PathLike, *,
           scheme: Optional[str] = "catmark", levels: bool = False, max_width: int = 4096,
           page_size: int = 0, prim_path: Optional[str] = None,
           progress: Optional[Callable[[int, int], bool]] = None) -> Dict:
    """Exports mesh colors as a USD asset for rendering (docs/usd.md, "Export"): packs the
    colors into a mesh color texture and writes the exchange layer's asset (the cage's faces
    in order, divided faces as their quad sub-faces, one texture coordinate per corner) as
    USD with the texture beside it (NAME.png; with levels=True every mip level
    NAME_level<l>.png). page_size N > 0 packs pages of at most N x N texels, written as UDIM
    tiles NAME.1001.png, NAME.1002.png, ... that the material reads as NAME.<UDIM>.png.
    Colors must lie in [0, 1] (8-bit PNG). progress(done, total) as the package's other
    long calls. Returns {"format", "files", "vertices", "faces", "texcoords", "levels",
    "width", "height", "pages"}."""
    path = os.fspath(path)
    _stage.check_extension(path)
    scheme = _scheme_arg(scheme)
    if _meshcolors._usd_fingerprint(cage) != _meshcolors._usd_fingerprint(colors.cage):
        raise ValueError(f"export: the mesh colors were made for another cage than {cage.name}")
    _check_scheme_fits(colors, scheme, path)
    directory = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(directory):
        raise FileNotFoundError(2, "no such directory for the USD layer", path)
    with tempfile.TemporaryDirectory(prefix=".meshcolors-usd-", dir=directory) as tmp:
        obj = os.path.join(tmp, "asset.obj")
        # The exchange layer's OBJ asset, packed for 8-bit textures as `meshcolors export`
        # packs it, with every level (the levels table carries t_delta).
        atlas = _meshcolors.pack(colors, max_width=max_width, page_size=page_size, range="unit",
                                 progress=progress)
        _meshcolors.export(colors, obj, atlas=atlas, all_levels=True, progress=progress)
        return asset_to_usd(obj, path, scheme=scheme, levels=levels, prim_path=prim_path,
                            name=cage.name)


# --- the command line the meshcolors CLI runs ---------------------------------------------


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python3 -m meshcolors.usd",
                                description="USD for meshcolors (docs/usd.md).")
    sub = p.add_subparsers(dest="command", required=True)
    a = sub.add_parser("from-asset", help="author an exchange OBJ asset (export --levels all) "
                       "as a USD asset")
    a.add_argument("obj")
    a.add_argument("--out", required=True)
    a.add_argument("--scheme", default="catmark")
    a.add_argument("--levels", choices=["0", "all"], default="0")
    a.add_argument("--name", default=None, help="the cage's name (prim name, messages)")
    a.add_argument("--prim", default=None)
    o = sub.add_parser("to-obj", help="write a USD mesh as an OBJ cage with tags")
    o.add_argument("usd")
    o.add_argument("--out", required=True)
    o.add_argument("--prim", default=None)
    o.add_argument("--time", type=float, default=None)
    i = sub.add_parser("info", help="the meshes of a USD file and their schemes")
    i.add_argument("usd")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    """Runs a command; one line on stderr and exit 2 (input) or 4 (files) on an error."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "from-asset":
            result = asset_to_usd(args.obj, args.out, scheme=args.scheme,
                                  levels=args.levels == "all", prim_path=args.prim,
                                  name=args.name)
            print(json.dumps(result))
        elif args.command == "to-obj":
            data = _stage.read_mesh_data(args.usd, args.prim, args.time)
            _cage_from(data).save(args.out)
            print(json.dumps({"prim": data.name.split(":")[-1], "scheme": data.scheme or "none"}))
        else:
            stage = _stage.open_stage(args.usd)
            found = []
            for prim_path in _stage.meshes(stage):
                data = _stage.read_mesh_data(args.usd, prim_path)
                found.append({"prim": prim_path, "scheme": data.scheme or "none",
                              "vertices": len(data.positions), "faces": len(data.face_sizes),
                              "mesh_colors": _stage.has_colors(
                                  UsdGeom.Mesh(stage.GetPrimAtPath(prim_path)))})
            print(json.dumps({"meshes": found}))
    except (ValueError, TypeError) as e:
        print(f"meshcolors.usd: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"meshcolors.usd: {e}", file=sys.stderr)
        return 4
    return 0


if __name__ == "__main__":
    sys.exit(main())
