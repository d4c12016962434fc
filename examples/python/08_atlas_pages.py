"""08 - Atlas pages: a texture larger than one GPU texture, as UDIM tiles.

A hero asset's mesh color texture can be larger than a GPU's largest texture (16384 x 16384
on most hardware) or than a pipeline's tile size. pack(page_size=N) packs it into pages of
at most N x N texels: one layer each of a GL texture array, UDIM tiles 1001, 1002, ... on
disk (tile 1001 + u + 10 v, as film pipelines name them). Every face lies on one page, and
its 4D texture coordinate names that page. This example packs the cow into pages of
256 x 256 texels, looks at one face point through its page, writes the pages as UDIM tiles,
and exports the asset as OBJ and (with usd-core) USD, whose materials read NAME.<UDIM>.png.
Run from anywhere:

    PYTHONPATH=build/python python3 examples/python/08_atlas_pages.py [OUT_DIR]
"""

import os
import sys
from pathlib import Path

import numpy as np

import meshcolors

DATA = Path(os.environ.get("MESHCOLORS_DATA_DIR", Path(__file__).resolve().parents[2] / "data"))
out = Path(sys.argv[1] if len(sys.argv) > 1 else "atlas_pages_example")
out.mkdir(parents=True, exist_ok=True)

# 1. Mesh colors on the cow: resolution 8 on every triangle, colored by position.
cow = meshcolors.Cage.load(DATA / "spot" / "cow.obj")
colors = meshcolors.MeshColors.new(cow, resolution=8, fill="position", scheme="none")

# 2. One page, then pages of 256 x 256: the same texels, spread over several textures.
one = meshcolors.pack(colors, range="unit")
paged = meshcolors.pack(colors, page_size=256, range="unit")
print(f"one page {one.width(0)}x{one.height(0)}; pages of {paged.width(0)}x{paged.height(0)}: "
      f"{paged.num_pages} (tiles {paged.tiles[0]} .. {paged.tiles[-1]}), "
      f"{paged.num_levels} levels")
layers = paged.pages(0)  # (pages, height, width, channels): a texture array's layers
print(f"level 0 as a texture array: {layers.shape}")

# 3. A face point through its page: the page its coordinate names, and its texel there.
face, u, v = 1000, 0.25, 0.25
page = int(paged.pages_at(face, u, v)[0])
ts_x, ts_y, td_x, td_y = paged.coordinates(face, u, v)[0]
texel = layers[page, int(ts_y + td_y), int(ts_x + td_x)]
print(f"face {face} at ({u}, {v}): page {page} (tile {paged.tiles[page]}), texel {texel}, "
      f"bilinear lookup {paged.sample(face, u, v)[0]}, mesh colors "
      f"{colors.evaluate(face, u, v)[0]}")

# 4. The pages as UDIM tiles: out/cow.1001.png, out/cow.1002.png, ...
files = paged.write_pages(str(out / "cow.<UDIM>.png"))
print(f"wrote {len(files)} tiles: {Path(files[0]).name} .. {Path(files[-1]).name}")

# 5. Standard assets: the OBJ's .mtl names cow_obj.<UDIM>.png; USD's UsdUVTexture reads
#    ./cow.<UDIM>.png (usd-core resolves the tiles), the st of each face in its page's tile.
meshcolors.export(colors, out / "cow_obj.obj", atlas=paged)
ok = np.allclose(paged.sample(face, u, v), one.sample(face, u, v), atol=1e-5)
try:
    from pxr import Sdf, UsdShade

    from meshcolors import usd
except ImportError:
    print("usd-core is not installed: no USD export")
else:
    result = usd.export(cow, colors, out / "cow_usd.usda", scheme=None, page_size=256)
    layer = Sdf.Layer.FindOrOpen(str(out / "cow_usd.usda"))
    tiles = UsdShade.UdimUtils.ResolveUdimTilePaths("./cow_usd.<UDIM>.png", layer)
    print(f"USD: {Path(result['files'][0]).name} with {result['pages']} tiles that usd-core "
          f"resolves: {sorted(int(t[1]) for t in tiles)}")
    ok = ok and len(tiles) == paged.num_pages
sys.exit(0 if ok and paged.num_pages > 1 and len(files) == paged.num_pages else 1)
