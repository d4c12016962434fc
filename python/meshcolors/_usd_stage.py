"""UsdGeomMesh <-> plain numpy arrays (the pxr side of meshcolors.usd).

Nothing here touches the compiled meshcolors module: a cage travels as a MeshData (numpy
arrays and OpenSubdiv tags as the OBJ parser stores them, core/cage.hpp CageTag), so this
layer is testable with pxr and numpy alone. meshcolors.usd turns MeshData into a Cage.

Conventions (docs/usd.md):
  - subdivisionScheme catmullClark / loop / bilinear / none <-> "catmark" / "loop" /
    "bilinear" / None (the cage's polygons);
  - interpolateBoundary none / edgeAndCorner / edgeOnly <-> `t interpolateboundary` 0 / 1 / 2
    (always authored: USD's fallback, edgeAndCorner, is not the library's, edgeOnly);
  - faceVaryingLinearInterpolation none .. all <-> `t facevaryinginterpolateboundary` 0 .. 5;
  - triangleSubdivisionRule smooth <-> `t smoothtriangles smooth` (Catmull-Clark);
  - creases <-> one `t crease` per edge, corners <-> one `t corner` per vertex, holeIndices
    <-> one `t hole`; OpenSubdiv's creasemethod (no UsdGeomMesh attribute) <-> the custom
    token attribute meshcolors:creaseMethod;
  - primvars:st (faceVarying, indexed or not, or vertex) <-> the cage's face-varying UVs.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
from pxr import Gf, Sdf, Tf, Usd, UsdGeom, Vt

from ._files import write_set

# One OpenSubdiv tag as meshcolors.Cage.tags gives it (core/cage.hpp's CageTag):
# {"name": "crease", "ints": [0, 1], "floats": [2.0], "strings": []}.
Tag = Dict[str, Any]


def tag(name: str, ints=(), floats=(), strings=()) -> Tag:
    return {"name": name, "ints": [int(i) for i in ints], "floats": [float(x) for x in floats],
            "strings": [str(s) for s in strings]}

SCHEME_TO_USD = {"catmark": UsdGeom.Tokens.catmullClark, "loop": UsdGeom.Tokens.loop,
                 "bilinear": UsdGeom.Tokens.bilinear, None: UsdGeom.Tokens.none}
SCHEME_FROM_USD = {str(v): k for k, v in SCHEME_TO_USD.items()}
BOUNDARY = ["none", "edgeAndCorner", "edgeOnly"]  # index = interpolateboundary value
FVAR = ["none", "cornersOnly", "cornersPlus1", "cornersPlus2", "boundaries", "all"]
CREASE_METHOD_ATTR = "meshcolors:creaseMethod"
USD_EXTENSIONS = (".usda", ".usdc", ".usd")


@dataclass
class MeshData:
    """A cage as arrays: what core/cage.hpp's Cage holds, plus the mesh's scheme."""

    positions: np.ndarray  # (V, 3) float32
    face_sizes: np.ndarray  # (F,) uint32
    face_vertices: np.ndarray  # (sum of face_sizes,) uint32
    uvs: Optional[np.ndarray] = None  # (U, 2) float32, or None: no UVs
    uv_indices: Optional[np.ndarray] = None  # one per corner into uvs, uint32, or None
    tags: List[Tag] = field(default_factory=list)
    name: str = ""
    scheme: Optional[str] = "catmark"  # "catmark", "loop", "bilinear", None (polygons)


def check_extension(path: str) -> None:
    ext = os.path.splitext(path)[1].lower()
    if ext not in USD_EXTENSIONS:
        raise ValueError(f"{path}: not a USD file name (known: .usda, .usdc, .usd)")


def open_stage(path: str) -> Usd.Stage:
    """Opens a layer for reading; OSError naming the path when it is missing or unreadable."""
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(2, "no such USD file", path)
    try:
        return Usd.Stage.Open(path, Usd.Stage.LoadAll)
    except Tf.ErrorException as e:
        reason = " ".join(str(e).split()).split(" : ")[-1]
        raise OSError(f"{path}: cannot open as USD ({reason})") from None


def meshes(stage: Usd.Stage) -> List[str]:
    """Paths of every UsdGeomMesh on the stage, in traversal order."""
    return [str(p.GetPath()) for p in stage.Traverse() if p.IsA(UsdGeom.Mesh)]


def find_mesh(stage: Usd.Stage, path: str, prim_path: Optional[str]) -> UsdGeom.Mesh:
    """The mesh at prim_path, or the stage's only mesh; ValueError listing the meshes."""
    found = meshes(stage)

    def listing() -> str:
        shown = ", ".join(found[:10]) + (f", ... ({len(found)} in all)" if len(found) > 10 else "")
        return f"meshes: {shown}" if found else "it has no UsdGeomMesh"

    if prim_path is None:
        if len(found) == 1:
            return UsdGeom.Mesh(stage.GetPrimAtPath(found[0]))
        if not found:
            raise ValueError(f"{path}: no UsdGeomMesh on the stage")
        raise ValueError(f"{path}: {len(found)} meshes, pass a prim path ({listing()})")
    if not Sdf.Path.IsValidPathString(prim_path) or not Sdf.Path(prim_path).IsAbsolutePath():
        raise ValueError(f"{path}: prim path '{prim_path}' is not an absolute USD path")
    prim = stage.GetPrimAtPath(prim_path)
    if not prim:
        raise ValueError(f"{path}: no prim at {prim_path} ({listing()})")
    if not prim.IsA(UsdGeom.Mesh):
        raise ValueError(f"{path}: {prim_path} is a {prim.GetTypeName() or 'typeless prim'}, "
                         f"not a Mesh ({listing()})")
    return UsdGeom.Mesh(prim)


def time_code(time) -> Usd.TimeCode:
    """A Usd.TimeCode from None (default), a TimeCode or a finite number; ValueError else."""
    if time is None:
        return Usd.TimeCode.Default()
    if isinstance(time, Usd.TimeCode):
        if not time.IsDefault() and not math.isfinite(time.GetValue()):
            raise ValueError(f"time code {time.GetValue()} is not finite")
        return time
    if isinstance(time, bool) or not isinstance(time, (int, float, np.integer, np.floating)):
        raise ValueError(f"time code {time!r} is not a number or Usd.TimeCode")
    if not math.isfinite(float(time)):
        raise ValueError(f"time code {float(time)} is not finite")
    return Usd.TimeCode(float(time))


def _when(t: Usd.TimeCode) -> str:
    return "the default time" if t.IsDefault() else f"time {t.GetValue():g}"


def _get(attr: Usd.Attribute, t: Usd.TimeCode, what: str, where: str, required: bool):
    value = attr.Get(t) if attr else None
    if value is None and required:
        raise ValueError(f"{where}: {what} has no value at {_when(t)}")
    return value


def _ints(value) -> np.ndarray:
    return np.asarray(value if value is not None else [], dtype=np.int64).reshape(-1)


def mesh_scheme(mesh: UsdGeom.Mesh, where: str, t=Usd.TimeCode.Default()) -> Optional[str]:
    """The mesh's subdivisionScheme as the library names it ('catmark', 'loop', 'bilinear';
    None for none); ValueError naming `where` for another token."""
    scheme_token = str(_get(mesh.GetSubdivisionSchemeAttr(), t, "subdivisionScheme", where, False))
    if scheme_token not in SCHEME_FROM_USD:
        raise ValueError(f"{where}: subdivisionScheme '{scheme_token}' is not catmullClark, "
                         f"loop, bilinear or none")
    return SCHEME_FROM_USD[scheme_token]


def read_mesh_data(path: str, prim_path: Optional[str] = None, time=None) -> MeshData:
    """Reads a UsdGeomMesh into MeshData (see the module's conventions); ValueError naming
    the file, prim and element for what a cage cannot hold, OSError for a missing file."""
    path = os.fspath(path)
    t = time_code(time)
    stage = open_stage(path)
    mesh = find_mesh(stage, path, prim_path)
    where = f"{path}:{mesh.GetPath()}"
    points = _get(mesh.GetPointsAttr(), t, "points", where, True)
    counts = _ints(_get(mesh.GetFaceVertexCountsAttr(), t, "faceVertexCounts", where, True))
    indices = _ints(_get(mesh.GetFaceVertexIndicesAttr(), t, "faceVertexIndices", where, True))
    positions = np.array(points, dtype=np.float32).reshape(-1, 3)
    V = len(positions)
    if np.any(counts < 3):
        f = int(np.argmax(counts < 3))
        raise ValueError(f"{where}: face {f} has {counts[f]} vertices (at least 3)")
    if counts.sum() != len(indices):
        raise ValueError(f"{where}: faceVertexCounts add up to {counts.sum()} corners, "
                         f"faceVertexIndices has {len(indices)}")
    bad = np.flatnonzero((indices < 0) | (indices >= V))
    if len(bad):
        raise ValueError(f"{where}: faceVertexIndices[{bad[0]}] = {indices[bad[0]]} is not a "
                         f"vertex (the mesh has {V} points)")
    if not np.all(np.isfinite(positions)):
        v = int(np.flatnonzero(~np.all(np.isfinite(positions), axis=1))[0])
        raise ValueError(f"{where}: point {v} is not finite")
    starts = np.concatenate(([0], np.cumsum(counts)[:-1])).astype(np.int64)

    orientation = _get(mesh.GetOrientationAttr(), t, "orientation", where, False)
    corner_order = np.arange(len(indices), dtype=np.int64)
    if str(orientation) == str(UsdGeom.Tokens.leftHanded):
        # The library's cages are right-handed: reverse each face, keeping corner 0.
        for f, (s, n) in enumerate(zip(starts, counts)):
            corner_order[s + 1:s + n] = corner_order[s + 1:s + n][::-1]
    face_vertices = indices[corner_order]

    data = MeshData(positions=positions, face_sizes=counts.astype(np.uint32),
                    face_vertices=face_vertices.astype(np.uint32), name=where,
                    scheme=mesh_scheme(mesh, where, t))
    data.tags = _read_tags(mesh, t, where, V, len(counts))
    _read_st(mesh, t, where, data, corner_order)
    return data


def _token_index(value, names: Sequence[str], what: str, where: str) -> int:
    if str(value) not in names:
        raise ValueError(f"{where}: {what} '{value}' is not one of {', '.join(names)}")
    return names.index(str(value))


def _read_tags(mesh: UsdGeom.Mesh, t: Usd.TimeCode, where: str, V: int, F: int) -> List[Tag]:
    tags: List[Tag] = []
    boundary = _get(mesh.GetInterpolateBoundaryAttr(), t, "interpolateBoundary", where, False)
    tags.append(tag("interpolateboundary",
                 [_token_index(boundary, BOUNDARY, "interpolateBoundary", where)], [], []))
    fvar = _get(mesh.GetFaceVaryingLinearInterpolationAttr(), t, "faceVaryingLinearInterpolation",
                where, False)
    tags.append(tag("facevaryinginterpolateboundary",
                 [_token_index(fvar, FVAR, "faceVaryingLinearInterpolation", where)], [], []))
    method_attr = mesh.GetPrim().GetAttribute(CREASE_METHOD_ATTR)
    if method_attr and method_attr.HasAuthoredValue():
        method = str(method_attr.Get(t))
        if method not in ("normal", "chaikin"):
            raise ValueError(f"{where}: {CREASE_METHOD_ATTR} '{method}' is not normal or chaikin")
        tags.append(tag("creasemethod", [], [], [method]))
    rule = _get(mesh.GetTriangleSubdivisionRuleAttr(), t, "triangleSubdivisionRule", where, False)
    if str(rule) == str(UsdGeom.Tokens.smooth):
        tags.append(tag("smoothtriangles", [], [], ["smooth"]))
    elif str(rule) != str(UsdGeom.Tokens.catmullClark):
        raise ValueError(f"{where}: triangleSubdivisionRule '{rule}' is not catmullClark or smooth")

    # Creases: chains of vertices; one sharpness per chain or one per edge.
    crease_indices = _ints(_get(mesh.GetCreaseIndicesAttr(), t, "creaseIndices", where, False))
    lengths = _ints(_get(mesh.GetCreaseLengthsAttr(), t, "creaseLengths", where, False))
    sharpness = np.asarray(_get(mesh.GetCreaseSharpnessesAttr(), t, "creaseSharpnesses", where,
                                False) or [], dtype=np.float32)
    if len(lengths) or len(crease_indices):
        if np.any(lengths < 2) or lengths.sum() != len(crease_indices):
            raise ValueError(f"{where}: creaseLengths (each at least 2) add up to "
                             f"{lengths.sum()}, creaseIndices has {len(crease_indices)}")
        edges = int((lengths - 1).sum())
        if len(sharpness) not in (len(lengths), edges):
            raise ValueError(f"{where}: {len(sharpness)} creaseSharpnesses for {len(lengths)} "
                             f"creases of {edges} edges (one per crease or one per edge)")
        per_edge = len(sharpness) == edges and len(sharpness) != len(lengths)
        start, edge = 0, 0
        for c, n in enumerate(lengths):
            chain = crease_indices[start:start + n]
            for k in range(n - 1):
                a, b = int(chain[k]), int(chain[k + 1])
                for v in (a, b):
                    if v < 0 or v >= V:
                        raise ValueError(f"{where}: crease {c} names vertex {v} (the mesh has "
                                         f"{V} points)")
                s = sharpness[edge] if per_edge else sharpness[c]
                tags.append(tag("crease", [a, b], [float(s)], []))
                edge += 1
            start += n
    corner_indices = _ints(_get(mesh.GetCornerIndicesAttr(), t, "cornerIndices", where, False))
    corner_sharpness = np.asarray(_get(mesh.GetCornerSharpnessesAttr(), t, "cornerSharpnesses",
                                       where, False) or [], dtype=np.float32)
    if len(corner_indices) != len(corner_sharpness):
        raise ValueError(f"{where}: {len(corner_indices)} cornerIndices but "
                         f"{len(corner_sharpness)} cornerSharpnesses")
    for v, s in zip(corner_indices, corner_sharpness):
        if v < 0 or v >= V:
            raise ValueError(f"{where}: corner vertex {v} does not exist ({V} points)")
        tags.append(tag("corner", [int(v)], [float(s)], []))
    holes = _ints(_get(mesh.GetHoleIndicesAttr(), t, "holeIndices", where, False))
    if len(holes):
        bad = holes[(holes < 0) | (holes >= F)]
        if len(bad):
            raise ValueError(f"{where}: hole face {bad[0]} does not exist ({F} faces)")
        tags.append(tag("hole", [int(f) for f in holes], [], []))
    return tags


def _read_st(mesh: UsdGeom.Mesh, t: Usd.TimeCode, where: str, data: MeshData,
             corner_order: np.ndarray) -> None:
    pv = UsdGeom.PrimvarsAPI(mesh).GetPrimvar("st")
    if not pv or not pv.HasValue():
        return
    values = pv.Get(t)
    if values is None:
        return
    uvs = np.array(values, dtype=np.float32)
    if uvs.ndim != 2 or uvs.shape[1] != 2:
        raise ValueError(f"{where}: primvars:st is {pv.GetTypeName()}, not two floats per value")
    interpolation = pv.GetInterpolation()
    corners = len(data.face_vertices)
    if pv.IsIndexed():
        index = _ints(pv.GetIndices(t))
    elif interpolation == UsdGeom.Tokens.vertex:
        index = np.arange(len(uvs), dtype=np.int64)
    else:
        index = np.arange(len(uvs), dtype=np.int64)
    if interpolation == UsdGeom.Tokens.faceVarying:
        if len(index) != corners:
            raise ValueError(f"{where}: primvars:st is faceVarying with {len(index)} "
                             f"{'indices' if pv.IsIndexed() else 'values'}, the mesh has "
                             f"{corners} face corners")
        per_corner = index[corner_order]
    elif interpolation in (UsdGeom.Tokens.vertex, UsdGeom.Tokens.varying):
        if len(index) != len(data.positions):
            raise ValueError(f"{where}: primvars:st is {interpolation} with {len(index)} values, "
                             f"the mesh has {len(data.positions)} points")
        per_corner = index[data.face_vertices.astype(np.int64)]
    else:
        raise ValueError(f"{where}: primvars:st has interpolation '{interpolation}' (a cage's UVs "
                         f"are faceVarying or vertex)")
    bad = np.flatnonzero((per_corner < 0) | (per_corner >= len(uvs)))
    if len(bad):
        raise ValueError(f"{where}: primvars:st index {per_corner[bad[0]]} at corner {bad[0]} is "
                         f"outside its {len(uvs)} values")
    data.uvs = uvs
    data.uv_indices = per_corner.astype(np.uint32)


# --- writing ---------------------------------------------------------------------------


def define_parents(stage: Usd.Stage, prim_path: str) -> None:
    """Xforms for the ancestors of prim_path that do not exist yet."""
    path = Sdf.Path(prim_path).GetParentPath()
    missing = []
    while path != Sdf.Path.absoluteRootPath and not stage.GetPrimAtPath(path):
        missing.append(path)
        path = path.GetParentPath()
    for p in reversed(missing):
        UsdGeom.Xform.Define(stage, p)


def default_prim_path(name: str) -> str:
    """The prim a cage named `name` is written to: its own prim for a cage read from USD
    ("shot.usda:/World/hero" -> /World/hero), else '/' + the file's stem made a valid prim
    name ("data/catmark_cube.obj" -> /catmark_cube)."""
    file, _, prim = name.rpartition(":")
    if file and Sdf.Path.IsValidPathString(prim) and Sdf.Path(prim).IsAbsolutePath() \
            and Sdf.Path(prim).IsPrimPath() and prim != "/":
        return prim
    stem = os.path.splitext(os.path.basename(name))[0] or "mesh"
    return "/" + Tf.MakeValidIdentifier(stem)


def new_stage(prim_path: str) -> Usd.Stage:
    if not Sdf.Path.IsValidPathString(prim_path) or not Sdf.Path(prim_path).IsAbsolutePath() \
            or not Sdf.Path(prim_path).IsPrimPath():
        raise ValueError(f"prim path '{prim_path}' is not an absolute USD prim path")
    stage = Usd.Stage.CreateInMemory()
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    return stage


def _tag_error(k: int, t: Tag, what: str) -> ValueError:
    return ValueError(f"tag {k} ({t['name']}): {what}")


def define_mesh(stage: Usd.Stage, prim_path: str, data: MeshData) -> UsdGeom.Mesh:
    """Authors data as a UsdGeomMesh at prim_path (every rule explicit, see the module doc)."""
    define_parents(stage, prim_path)
    mesh = UsdGeom.Mesh.Define(stage, prim_path)
    root = Sdf.Path(prim_path).GetPrefixes()[0]
    stage.SetDefaultPrim(stage.GetPrimAtPath(root))
    positions = np.ascontiguousarray(data.positions, dtype=np.float32).reshape(-1, 3)
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(positions))
    counts = np.asarray(data.face_sizes, dtype=np.int32)
    mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(counts))
    mesh.CreateFaceVertexIndicesAttr(
        Vt.IntArray.FromNumpy(np.asarray(data.face_vertices, dtype=np.int32)))
    mesh.CreateOrientationAttr(UsdGeom.Tokens.rightHanded)
    if data.scheme not in SCHEME_TO_USD:
        raise ValueError(f"scheme '{data.scheme}' is not catmark, loop, bilinear or None")
    mesh.CreateSubdivisionSchemeAttr(SCHEME_TO_USD[data.scheme])
    if len(positions):
        lo, hi = positions.min(axis=0), positions.max(axis=0)
        mesh.CreateExtentAttr(Vt.Vec3fArray([Gf.Vec3f(*map(float, lo)), Gf.Vec3f(*map(float, hi))]))

    boundary, fvar, rule, method = 2, 2, None, None
    crease_pairs: List[int] = []
    crease_sharpness: List[float] = []
    corners: List[int] = []
    corner_sharpness: List[float] = []
    holes: List[int] = []
    for k, t in enumerate(data.tags):
        name = t["name"]
        ints = [int(i) for i in t.get("ints", [])]
        floats = [float(x) for x in t.get("floats", [])]
        strings = [str(x) for x in t.get("strings", [])]
        if name == "interpolateboundary":
            if len(ints) != 1 or not 0 <= ints[0] <= 2:
                raise _tag_error(k, t, "expects one value 0, 1 or 2")
            boundary = ints[0]
        elif name == "facevaryinginterpolateboundary":
            if len(ints) != 1 or not 0 <= ints[0] <= 5:
                raise _tag_error(k, t, "expects one value in 0..5")
            fvar = ints[0]
        elif name == "crease":
            if not ints or len(ints) % 2 or len(floats) not in (1, len(ints) // 2):
                raise _tag_error(k, t, "expects vertex pairs and one sharpness (or one per pair)")
            for j in range(0, len(ints), 2):
                crease_pairs += ints[j:j + 2]
                crease_sharpness.append(floats[0] if len(floats) == 1 else floats[j // 2])
        elif name == "corner":
            if not ints or len(floats) not in (1, len(ints)):
                raise _tag_error(k, t, "expects vertices and one sharpness (or one per vertex)")
            corners += ints
            corner_sharpness += floats * len(ints) if len(floats) == 1 else floats
        elif name == "hole":
            holes += ints
        elif name == "smoothtriangles":
            if strings not in (["smooth"], ["catmark"]):
                raise _tag_error(k, t, "expects smooth or catmark")
            rule = UsdGeom.Tokens.smooth if strings[0] == "smooth" else UsdGeom.Tokens.catmullClark
        elif name == "creasemethod":
            if strings not in (["normal"], ["chaikin"]):
                raise _tag_error(k, t, "expects normal or chaikin")
            method = strings[0]
        else:
            raise _tag_error(k, t, "has no UsdGeomMesh counterpart (USD holds crease, corner, "
                             "hole, interpolateboundary, facevaryinginterpolateboundary, "
                             "smoothtriangles and, as meshcolors:creaseMethod, creasemethod)")
    mesh.CreateInterpolateBoundaryAttr(BOUNDARY[boundary])
    mesh.CreateFaceVaryingLinearInterpolationAttr(FVAR[fvar])
    if rule is not None:
        mesh.CreateTriangleSubdivisionRuleAttr(rule)
    if method is not None:
        mesh.GetPrim().CreateAttribute(CREASE_METHOD_ATTR, Sdf.ValueTypeNames.Token,
                                       custom=True).Set(method)
    if crease_pairs:
        mesh.CreateCreaseIndicesAttr(Vt.IntArray(crease_pairs))
        mesh.CreateCreaseLengthsAttr(Vt.IntArray([2] * len(crease_sharpness)))
        mesh.CreateCreaseSharpnessesAttr(Vt.FloatArray(crease_sharpness))
    if corners:
        mesh.CreateCornerIndicesAttr(Vt.IntArray(corners))
        mesh.CreateCornerSharpnessesAttr(Vt.FloatArray(corner_sharpness))
    if holes:
        mesh.CreateHoleIndicesAttr(Vt.IntArray(holes))
    if data.uv_indices is not None and len(data.uv_indices):
        set_st(mesh, data.uvs, data.uv_indices)
    return mesh


def set_st(mesh: UsdGeom.Mesh, uvs: np.ndarray, uv_indices: np.ndarray) -> UsdGeom.Primvar:
    """primvars:st, faceVarying and indexed: uvs[uv_indices[corner]] at each face corner."""
    pv = UsdGeom.PrimvarsAPI(mesh).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray,
                                                 UsdGeom.Tokens.faceVarying)
    pv.Set(Vt.Vec2fArray.FromNumpy(np.ascontiguousarray(uvs, dtype=np.float32).reshape(-1, 2)))
    pv.SetIndices(Vt.IntArray.FromNumpy(np.asarray(uv_indices, dtype=np.int32)))
    return pv


def save_stage(stage: Usd.Stage, path: str,
               beside: Sequence[Tuple[str, Callable[[str], None]]] = ()) -> List[str]:
    """Writes the stage's root layer to path (format by extension; .usd is binary crate) and
    each (file name, writer(temporary path)) of `beside` next to it, as one set: every file
    goes to a temporary beside its target first and is renamed only when all were written,
    so an error leaves no partial output. Returns the paths written, the layer first."""
    path = os.fspath(path)
    check_extension(path)
    directory = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(directory):
        raise FileNotFoundError(2, "no such directory for the USD layer", path)
    targets = [(path, lambda tmp: _export_layer(stage, tmp, path))]
    targets += [(os.path.join(directory, name), write) for name, write in beside]
    return write_set(targets)


def _export_layer(stage: Usd.Stage, tmp: str, path: str) -> None:
    fmt = "usdc" if path.lower().endswith(".usd") else None
    args = {"format": fmt} if fmt else {}
    if not stage.GetRootLayer().Export(tmp, comment="", args=args):
        raise OSError(f"{path}: USD could not write the layer")


# --- mesh colors, schema-free (docs/usd.md, "Mesh colors in USD") ------------------------

COLOR_TYPES = {"u8": (np.uint8, Sdf.ValueTypeNames.UCharArray, Vt.UCharArray),
               "f16": (np.float16, Sdf.ValueTypeNames.HalfArray, Vt.HalfArray),
               "f32": (np.float32, Sdf.ValueTypeNames.FloatArray, Vt.FloatArray)}
COLORS_ATTR = "meshcolors:colors"
EDGE_RES_ATTR = "meshcolors:edgeResolution"
FACE_RES_PRIMVAR = "meshcolors:faceResolution"  # primvars:meshcolors:faceResolution
LAYOUT_VERSION = 1


@dataclass
class ColorsData:
    """Mesh colors as arrays: what a .mcol file holds (docs/file-format.md)."""

    face_resolutions: np.ndarray  # (F,) uint32
    edge_resolutions: np.ndarray  # (E,) uint32, the layout's (Topology edge order)
    positioning: str  # "quad" or "triangle_pair"
    division: str  # "natural" or "quads"
    colors: np.ndarray  # (N, C) uint8, float16 or float32, layout index order
    fingerprint: int  # Topology::fingerprint() of the cage
    vertices: int
    edges: int
    faces: int

    @property
    def dtype(self) -> str:
        return {np.dtype(v[0]): k for k, v in COLOR_TYPES.items()}[self.colors.dtype]


def write_colors_data(mesh: UsdGeom.Mesh, data: ColorsData) -> None:
    """Authors the colors on the mesh prim: primvars:meshcolors:faceResolution (int[],
    uniform), meshcolors:edgeResolution (int[]) and meshcolors:colors (uchar[], half[] or
    float[], channels interleaved), whose customData["meshcolors"] carries the rest."""
    colors = np.ascontiguousarray(data.colors)
    if colors.ndim != 2 or colors.dtype not in [np.dtype(v[0]) for v in COLOR_TYPES.values()]:
        raise ValueError(f"colors must be (N, C) uint8, float16 or float32, not "
                         f"{colors.dtype} {colors.shape}")
    dtype = data.dtype
    _, type_name, array_type = COLOR_TYPES[dtype]
    prim = mesh.GetPrim()
    pv = UsdGeom.PrimvarsAPI(mesh).CreatePrimvar(FACE_RES_PRIMVAR, Sdf.ValueTypeNames.IntArray,
                                                 UsdGeom.Tokens.uniform)
    pv.Set(Vt.IntArray.FromNumpy(np.asarray(data.face_resolutions, dtype=np.int32)))
    prim.CreateAttribute(EDGE_RES_ATTR, Sdf.ValueTypeNames.IntArray, custom=True).Set(
        Vt.IntArray.FromNumpy(np.asarray(data.edge_resolutions, dtype=np.int32)))
    attr = prim.CreateAttribute(COLORS_ATTR, type_name, custom=True)
    attr.Set(array_type.FromNumpy(colors.reshape(-1)))
    attr.SetCustomDataByKey("meshcolors", {
        "version": LAYOUT_VERSION,
        "channels": int(colors.shape[1]),
        "dtype": dtype,
        "colors": int(colors.shape[0]),
        "positioning": data.positioning,
        "division": data.division,
        "vertices": int(data.vertices),
        "edges": int(data.edges),
        "faces": int(data.faces),
        "fingerprint": f"0x{data.fingerprint:016x}",
        "order": "layout index order: vertex colors, edge colors (lower to higher vertex), "
                 "face interior colors; channels interleaved",
    })


def has_colors(mesh: UsdGeom.Mesh) -> bool:
    return bool(mesh.GetPrim().GetAttribute(COLORS_ATTR))


def read_colors_data(mesh: UsdGeom.Mesh, where: str) -> ColorsData:
    """The colors write_colors_data authored; ValueError naming what is missing or wrong."""
    prim = mesh.GetPrim()
    attr = prim.GetAttribute(COLORS_ATTR)
    if not attr:
        raise ValueError(f"{where}: no mesh colors ({COLORS_ATTR} is missing)")
    meta = attr.GetCustomDataByKey("meshcolors")
    if not isinstance(meta, dict):
        raise ValueError(f"{where}: {COLORS_ATTR} has no customData 'meshcolors'")

    def field_(key, kind):
        if key not in meta or not isinstance(meta[key], kind):
            raise ValueError(f"{where}: {COLORS_ATTR} customData meshcolors.{key} is missing "
                             f"or not a {kind.__name__}")
        return meta[key]

    if field_("version", int) != LAYOUT_VERSION:
        raise ValueError(f"{where}: mesh colors layout version {meta['version']} (this build "
                         f"reads version {LAYOUT_VERSION})")
    dtype = field_("dtype", str)
    if dtype not in COLOR_TYPES:
        raise ValueError(f"{where}: mesh colors dtype '{dtype}' is not u8, f16 or f32")
    np_type, type_name, _ = COLOR_TYPES[dtype]
    if attr.GetTypeName() != type_name:
        raise ValueError(f"{where}: {COLORS_ATTR} is {attr.GetTypeName()}, its dtype {dtype} "
                         f"needs {type_name}")
    channels, count = field_("channels", int), field_("colors", int)
    values = attr.Get()
    flat = np.asarray(values if values is not None else [], dtype=np_type)
    if channels < 1 or flat.size != channels * count:
        raise ValueError(f"{where}: {COLORS_ATTR} holds {flat.size} values, customData says "
                         f"{count} colors x {channels} channels")
    pv = UsdGeom.PrimvarsAPI(mesh).GetPrimvar(FACE_RES_PRIMVAR)
    edge_attr = prim.GetAttribute(EDGE_RES_ATTR)
    if not pv or pv.Get() is None or not edge_attr or edge_attr.Get() is None:
        raise ValueError(f"{where}: mesh colors without primvars:{FACE_RES_PRIMVAR} or "
                         f"{EDGE_RES_ATTR}")
    fingerprint = field_("fingerprint", str)
    try:
        fingerprint_value = int(fingerprint, 16)
    except ValueError:
        raise ValueError(f"{where}: fingerprint '{fingerprint}' is not hexadecimal") from None
    return ColorsData(
        face_resolutions=np.asarray(pv.Get(), dtype=np.int64),
        edge_resolutions=np.asarray(edge_attr.Get(), dtype=np.int64),
        positioning=field_("positioning", str), division=field_("division", str),
        colors=flat.reshape(count, channels), fingerprint=fingerprint_value,
        vertices=field_("vertices", int), edges=field_("edges", int), faces=field_("faces", int))
