"""Atlas pages in the Python package (docs/python.md, "Atlas pages"): pack(page_size=,
max_height=) splits an atlas into pages as `meshcolors pack --page-size` does (the same
page count and the same texels), every page is a view and an image, the 4D coordinates name
their page, write_pages writes UDIM tiles, and lookups through the pages reproduce the mesh
colors as the one-page atlas does."""

import numpy as np
import pytest

import meshcolors as mc
from conftest import COW, cli_json, run_cli


@pytest.fixture(scope="module")
def cow_colors():
    cage = mc.Cage.load(COW)
    return mc.MeshColors.new(cage, resolution=8, fill="position", scheme="none")


def test_pages_are_those_of_the_cli(cow_colors, out):
    cow_colors.save(out / "cow.mcol")
    report = cli_json("pack", out / "cow.mcol", "--cage", COW, "--out", out / "pages",
                      "--page-size", "256", "--json")
    atlas = mc.pack(cow_colors, page_size=256)
    assert atlas.num_pages == report["pages"] > 1
    assert atlas.tiles == [1001 + p for p in range(atlas.num_pages)]
    assert (atlas.width(0), atlas.height(0)) == (report["width"], report["height"])
    for level in range(atlas.num_levels):
        pages = atlas.pages(level)
        assert pages.shape == (atlas.num_pages, atlas.height(level), atlas.width(level), 3)
        assert not pages.flags.writeable
        for p in range(atlas.num_pages):
            assert np.array_equal(atlas.page(level, p), pages[p])
            image = atlas.page_image(level, p)
            assert np.array_equal(image, pages[p][::-1])
            # The CLI's page image (8-bit PNG) holds the same texels, rounded.
            png = mc.read_image(out / "pages" / f"level{level}.{1001 + p}.png")
            assert png.shape == image.shape
            assert np.abs(png - image).max() <= 0.5 / 255 + 1e-6


def test_lookups_through_pages_reproduce_the_colors(cow_colors):
    one = mc.pack(cow_colors)
    paged = mc.pack(cow_colors, page_size=128)
    assert one.num_pages == 1 and paged.num_pages > 2
    p = cow_colors.layout.site_points()
    a = one.sample(p["face"], p["u"], p["v"], sub=p["sub"])
    b = paged.sample(p["face"], p["u"], p["v"], sub=p["sub"])
    values = cow_colors.colors / np.float32(255)  # u8 colors in their float domain
    assert np.allclose(a, values, atol=1e-5)
    assert np.allclose(b, values, atol=1e-5)
    # Every face point names its block's page; every page holds some face.
    pages = paged.pages_at(p["face"], p["u"], p["v"], sub=p["sub"])
    assert pages.dtype == np.uint32
    assert set(pages.tolist()) == set(range(paged.num_pages))
    assert np.all(one.pages_at(p["face"], p["u"], p["v"], sub=p["sub"]) == 0)
    # A face point's level-0 texel, on the page its coordinate names, is the texel the
    # one-page atlas holds at that point: the coordinates address their pages.
    def texels(atlas, pages_of_points):
        c = atlas.coordinates(p["face"], p["u"], p["v"], sub=p["sub"])
        t = c[:, :2] + c[:, 2:]
        x, y = np.floor(t[:, 0]).astype(int), np.floor(t[:, 1]).astype(int)
        assert np.all((x >= 0) & (x < atlas.width(0)) & (y >= 0) & (y < atlas.height(0)))
        return atlas.pages(0)[pages_of_points, y, x]

    assert np.array_equal(texels(paged, pages), texels(one, np.zeros_like(pages)))


def test_write_pages_writes_udim_tiles(cow_colors, out):
    atlas = mc.pack(cow_colors, page_size=256, range="unit")
    files = atlas.write_pages(str(out / "cow.<UDIM>.exr"), format="f32")
    assert files == [str(out / f"cow.{1001 + p}.exr") for p in range(atlas.num_pages)]
    for p, f in enumerate(files):
        assert np.array_equal(mc.read_image(f), atlas.page_image(0, p))
    files = atlas.write_pages(str(out / "cow_level1.<UDIM>.png"), level=1)
    assert len(files) == atlas.num_pages
    assert np.abs(mc.read_image(files[0]) - atlas.page_image(1, 0)).max() <= 0.5 / 255 + 1e-6


def test_pages_misuse_is_a_clear_error(cow_colors, out):
    atlas = mc.pack(cow_colors, page_size=256)
    with pytest.raises(ValueError, match="pages: use page"):
        atlas.level(0)
    with pytest.raises(IndexError, match="page 9 is out of range"):
        atlas.page(0, 9)
    with pytest.raises(IndexError, match="level 9 is out of range"):
        atlas.pages(9)
    with pytest.raises(ValueError, match="no <UDIM> token"):
        atlas.write_pages(str(out / "cow.png"))
    with pytest.raises(ValueError, match="'u16' is not"):
        atlas.write_pages(str(out / "cow.<UDIM>.png"), format="u16")
    with pytest.raises(ValueError, match="page_size or max_height"):
        mc.pack(cow_colors, page_size=256, max_height=256)
    with pytest.raises(ValueError, match="9 texels"):
        mc.pack(cow_colors, page_size=8)
    assert list(out.iterdir()) == []
    # One page: level() as before.
    assert mc.pack(cow_colors).level(0).shape[0] > 0
    assert mc.pack(cow_colors, max_height=4096).num_pages == 1
