"""meshcolors.batch in one process (workers=0): every asset's row and outputs against the
same asset run alone through the `meshcolors` command; broken assets reported while the
others complete; reruns that skip unchanged assets and redo changed ones; manifests that
cannot run refused before any asset runs."""

import csv
import json
import shutil

import pytest

import meshcolors as mc
from meshcolors import batch
from batch_support import CRACKCHECK, handful, without_timings, write_manifest
from conftest import run_cli

CRACK_FIGURES = ("edges_checked", "max_gap", "max_displacement_mismatch", "crack_pixels",
                 "watertight", "self_intersections")


@pytest.fixture
def manifest(tmp_path):
    return write_manifest(tmp_path / "in" / "assets.json", handful(tmp_path / "in"))


def rows_by_name(table):
    return {row["name"]: row for row in table["assets"]}


def test_each_row_matches_the_asset_run_alone_by_the_cli(manifest, tmp_path):
    out = tmp_path / "out"
    table = batch.run_batch(manifest, out, workers=0)
    rows = rows_by_name(table)
    assert [r["name"] for r in table["assets"]] == ["baked", "heights", "seams", "triangles"]
    assert {n: r["verdict"] for n, r in rows.items()} == {
        "baked": "ok", "heights": "ok", "seams": "cracks", "triangles": "ok"}
    assert table["summary"] == {"assets": 4, "ok": 3, "cracks": 1, "error": 0, "crashed": 0,
                                "cached": 0, "not_run": 0}
    src, alone = manifest.parent, tmp_path / "alone"
    alone.mkdir()

    # Colors: the bake and the procedural fills, byte for byte the command's files.
    run_cli("bake", src / "catmark_cube.obj", "--texture", src / "texture.png",
            "--resolution", 4, "--out", alone / "baked.mcol", "--quiet")
    run_cli("new", src / "catmark_torus.obj", "--resolution", 8, "--fill", "noise",
            "--channels", 1, "--type", "f32", "--out", alone / "heights.mcol", "--quiet")
    run_cli("new", src / "loop_icosahedron.obj", "--resolution", 4, "--fill", "checker",
            "--out", alone / "triangles.mcol", "--quiet")
    for name in ("baked", "heights", "triangles"):
        ours = out / "assets" / name / f"{name}.mcol"
        assert ours.read_bytes() == (alone / f"{name}.mcol").read_bytes(), name
        assert rows[name]["colors"] == mc.MeshColors.load(ours, mc.Cage.load(
            rows[name]["cage"])).num_colors

    # The crack test: the report and the row's figures are the command's JSON.
    for name, cage, displacement, scale in (
            ("baked", "catmark_cube.obj", ["--displacement", alone / "baked.mcol"], 0.02),
            ("heights", "catmark_torus.obj", ["--displacement", alone / "heights.mcol"], 0.05),
            ("seams", "catmark_righthanded.obj",
             ["--displacement-texture", src / "heights.png"], 0.05)):
        cli = json.loads(run_cli("crackcheck", src / cage, *displacement, "--scale", scale,
                                 "--views", CRACKCHECK["views"], "--size", CRACKCHECK["size"],
                                 "--json", check=False).stdout)
        report = json.loads((out / "assets" / name / "crackcheck.json").read_text())
        # Every key of the package's report is the command's (which adds its file names).
        assert report == {k: cli[k] for k in report}, name
        assert len(report) > 25
        assert {k: rows[name][k] for k in CRACK_FIGURES} == {k: cli[k] for k in CRACK_FIGURES}
    assert rows["seams"]["crack_pixels"] > 0 and rows["baked"]["crack_pixels"] == 0

    # Pack and export: the atlas figures of `pack --json`, the asset files of `export`.
    for name, fmt, extra in (("baked", "glb", []), ("heights", "obj", []),
                             ("triangles", "glb", ["--levels", "all", "--max-width", 64])):
        cage = src / {"baked": "catmark_cube.obj", "heights": "catmark_torus.obj",
                      "triangles": "loop_icosahedron.obj"}[name]
        packing = ["--max-width", 64] if name == "triangles" else []
        atlas = json.loads(run_cli("pack", alone / f"{name}.mcol", "--cage", cage, "--out",
                                   alone / f"{name}-atlas", "--json", *packing).stdout)
        row = rows[name]
        assert (row["atlas_width"], row["atlas_height"], row["atlas_levels"],
                row["atlas_waste"]) == (atlas["width"], atlas["height"], atlas["levels"],
                                        atlas["waste"]), name
        asset = alone / name / f"{name}.{fmt}"
        asset.parent.mkdir()
        exported = json.loads(run_cli("export", alone / f"{name}.mcol", "--cage", cage,
                                      "--out", asset, "--json", *extra).stdout)
        assert row["export_vertices"] == exported["vertices"]
        produced = sorted(p.name for p in asset.parent.iterdir())
        assert sorted(p.split("/")[-1] for p in row["outputs"]
                      if not p.endswith((".mcol", ".json"))) == produced, name
        for file in produced:
            assert (out / "assets" / name / file).read_bytes() == (
                asset.parent / file).read_bytes(), (name, file)

    # The table on disk: results.json is what run_batch returned, results.csv the same rows.
    assert json.loads((out / "results.json").read_text()) == json.loads(json.dumps(table))
    with open(out / "results.csv", newline="") as f:
        lines = list(csv.reader(f))
    assert tuple(lines[0]) == batch.COLUMNS
    assert [line[0] for line in lines[1:]] == ["baked", "heights", "seams", "triangles"]
    assert [line[1] for line in lines[1:]] == ["ok", "ok", "cracks", "ok"]
    assert lines[1][batch.COLUMNS.index("outputs")] == ";".join(rows["baked"]["outputs"])


def broken_assets(directory):
    (directory / "broken.obj").write_text("v 0 0 0\nv 1 0 0\nf 1 2 7\n")
    (directory / "not-an-image.png").write_text("this is text\n")
    return [
        {"name": "missing", "cage": "no-such-cage.obj", "stages": {"new": {"resolution": 2}}},
        {"name": "corrupt", "cage": "broken.obj", "stages": {"new": {"resolution": 2}}},
        {"name": "bad-texture", "cage": "catmark_righthanded.obj",
         "texture": "not-an-image.png", "stages": {"bake": {"resolution": 2}}},
        {"name": "bad-value", "cage": "catmark_cube.obj",
         "stages": {"new": {"resolution": 0}, "pack": {}}},
        {"name": "odd-resolution", "cage": "catmark_cube.obj",
         "stages": {"new": {"resolution": 3}, "pack": {}}},
    ]


def test_broken_assets_are_reported_and_the_others_complete(tmp_path):
    src = tmp_path / "in"
    good = handful(src)
    clean = batch.run_batch(write_manifest(src / "good.json", good), tmp_path / "clean")
    broken = broken_assets(src)
    mixed = [broken[0], good[0], broken[1], good[1], broken[2], good[2], broken[3],
             good[3], broken[4]]
    lines = []
    table = batch.run_batch(write_manifest(src / "mixed.json", mixed), tmp_path / "mixed",
                            progress=lambda done, total, row: lines.append((done, total, row)))
    rows = rows_by_name(table)
    assert [r["name"] for r in table["assets"]] == [a["name"] for a in mixed]
    assert [(d, t) for d, t, _ in lines] == [(i, 9) for i in range(1, 10)]
    errors = {n: rows[n]["error"] for n in ("missing", "corrupt", "bad-texture", "bad-value",
                                            "odd-resolution")}
    assert all(rows[n]["verdict"] == "error" for n in errors)
    assert errors["missing"].startswith("cage: ") and "no-such-cage.obj" in errors["missing"]
    assert errors["corrupt"].startswith("cage: ") and "broken.obj" in errors["corrupt"]
    assert errors["bad-texture"].startswith("bake: ") and "not-an-image.png" in \
        errors["bad-texture"]
    assert errors["bad-value"].startswith("new: ") and "resolution" in errors["bad-value"]
    assert errors["odd-resolution"].startswith("pack: ") and "powers of two" in \
        errors["odd-resolution"]
    assert all("\n" not in e for e in errors.values())
    # The good assets: the same rows as in a batch of their own.
    assert without_timings([rows[a["name"]] for a in good], batch.TIMING_COLUMNS) == \
        without_timings(clean["assets"], batch.TIMING_COLUMNS)
    assert table["summary"]["error"] == 5 and table["summary"]["ok"] == 3
    # An asset that failed leaves no row in the ledger: it runs again next time.
    again = batch.run_batch(src / "mixed.json", tmp_path / "mixed")
    assert [r["cached"] for r in again["assets"]] == [False, True, False, True, False, True,
                                                       False, True, False]
    assert batch.main([str(src / "mixed.json"), "--out", str(tmp_path / "mixed"),
                       "--workers", "0", "--quiet"]) == 1
    assert batch.main([str(src / "good.json"), "--out", str(tmp_path / "clean"),
                       "--workers", "0", "--quiet"]) == 1  # 'seams' has cracks


def test_rerun_skips_unchanged_assets_and_redoes_changed_ones(manifest, tmp_path):
    out = tmp_path / "out"
    first = batch.run_batch(manifest, out)
    assert not any(r["cached"] for r in first["assets"])
    second = batch.run_batch(manifest, out)
    assert all(r["cached"] for r in second["assets"])
    # A cached row is the row of the run that made the outputs, timings included.
    assert [dict(r, cached=False) for r in second["assets"]] == first["assets"]
    stamp = (out / "assets" / "baked" / "baked.mcol").stat().st_mtime_ns

    # A texture's bytes change (the same image, one texel black): the asset that reads it
    # runs again, the others do not.
    src = manifest.parent
    for texture, reader in (("heights.png", "seams"), ("texture.png", "baked")):
        image = mc.read_image(src / texture)
        image[0, 0] = 0
        mc.write_image(src / texture, image)
        third = rows_by_name(batch.run_batch(manifest, out))
        assert [n for n, r in third.items() if not r["cached"]] == [reader]
    assert (out / "assets" / "baked" / "baked.mcol").stat().st_mtime_ns != stamp

    # Files moved elsewhere with the same bytes (and the cage's name, which picks its scheme)
    # keep their keys; an option that changes does not.
    assets = json.loads(manifest.read_text())["assets"]
    (src / "moved").mkdir()
    shutil.move(src / "catmark_torus.obj", src / "moved" / "catmark_torus.obj")
    shutil.move(src / "texture.png", src / "moved" / "texture-moved.png")
    assets[1]["cage"] = "moved/catmark_torus.obj"
    assets[0]["texture"] = "moved/texture-moved.png"
    assets[3]["stages"]["pack"]["max_width"] = 32
    write_manifest(manifest, assets)
    fourth = rows_by_name(batch.run_batch(manifest, out))
    assert {n: r["cached"] for n, r in fourth.items()} == {
        "baked": True, "heights": True, "seams": True, "triangles": False}
    assert fourth["triangles"]["atlas_width"] <= 32

    # An output that went missing, and force.
    (out / "assets" / "heights" / "heights.obj").unlink()
    fifth = rows_by_name(batch.run_batch(manifest, out))
    assert [n for n, r in fifth.items() if not r["cached"]] == ["heights"]
    assert (out / "assets" / "heights" / "heights.obj").exists()
    assert not any(r["cached"] for r in batch.run_batch(manifest, out, force=True)["assets"])

    # The ledger holds one line per asset after a run, each with the row's key.
    lines = [json.loads(line) for line in (out / "ledger.jsonl").read_text().splitlines()]
    assert sorted(e["row"]["name"] for e in lines) == ["baked", "heights", "seams", "triangles"]
    assert all(e["key"] == e["row"]["key"] for e in lines)


def test_keys_follow_contents_options_and_version(manifest):
    assets = batch.load_manifest(manifest)
    keys = [batch.asset_key(a) for a in assets]
    assert len(set(keys)) == 4 and all(len(k) == 64 for k in keys)
    assert batch.asset_key(dict(assets[0])) == keys[0]
    assert batch.asset_key(dict(assets[0], scheme="none")) != keys[0]
    assert batch.asset_key(dict(assets[0], cage="/no/such/file.obj")) is None
    # The cage's file name is part of the key: under scheme 'auto' it picks the surface.
    renamed = manifest.parent / "cube.obj"
    shutil.copy(assets[0]["cage"], renamed)
    assert batch.asset_key(dict(assets[0], cage=str(renamed))) != keys[0]


def error_of(tmp_path, data):
    path = tmp_path / "m.json"
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    with pytest.raises(batch.ManifestError) as e:
        batch.run_batch(path, tmp_path / "out")
    assert not (tmp_path / "out" / "results.json").exists()
    return str(e.value)


@pytest.mark.parametrize("data, expected", [
    ("{\"assets\": [", "m.json:1:13: not valid JSON"),
    ({"assets": []}, "'assets' must be a non-empty list"),
    ({"asset": [{"cage": "a.obj"}]}, "unknown top-level key 'asset'"),
    ({"version": 2, "assets": [{"cage": "a.obj"}]}, "version 2 is not 1"),
    ({"assets": [{"stages": {}}]}, "assets[0]: 'cage' (a file name) is missing"),
    ({"assets": [{"cage": "a.obj", "colour": "x"}]}, "unknown asset key 'colour'"),
    ({"assets": [{"cage": "a.obj", "stages": {"paint": {}}}]}, "unknown stage key 'paint'"),
    ({"assets": [{"cage": "a.obj", "stages": {"new": {"resolutoin": 4}}}]},
     "assets[0] (a): stage 'new': unknown option key 'resolutoin' (expected one of: "
     "resolution, fill, scheme, channels, dtype, positioning)"),
    ({"assets": [{"cage": "a.obj"}, {"cage": "sub/a.obj"}]},
     "assets[1] (a): the name 'a' is taken by assets[0]"),
    ({"assets": [{"cage": "a.obj", "name": "a/b"}]}, "name \"a/b\" must be letters"),
    ({"assets": [{"cage": "a.obj", "stages": {"bake": {}}}]}, "stage 'bake' needs a 'texture'"),
    ({"assets": [{"cage": "a.obj", "stages": {"pack": {}}}]}, "stage 'pack' needs colors"),
    ({"assets": [{"cage": "a.obj", "stages": {"new": {}, "crackcheck": {}}}]},
     "stage 'crackcheck' needs the option 'scale'"),
    ({"assets": [{"cage": "a.obj", "stages": {"new": {}, "export": {"format": "fbx"}}}]},
     "format 'fbx' is not one of glb, obj, usda, usdc, usd"),
    ({"assets": [{"cage": "a.obj", "colors": "a.mcol", "stages": {"new": {}}}]},
     "new and colors both make the asset's colors"),
    ({"defaults": {"stages": {"crackcheck": {"scale": "x", "overlays": True}}},
      "assets": [{"cage": "a.obj", "colors": "a.mcol"}]},
     "stage 'crackcheck': unknown option key 'overlays'"),
])
def test_manifests_that_cannot_run_are_refused_first(tmp_path, data, expected):
    assert expected in error_of(tmp_path, data)


def test_defaults_apply_to_every_asset_and_null_drops_a_stage(tmp_path):
    src = tmp_path / "in"
    assets = handful(src)
    defaults = {"scheme": "catmark", "stages": {"crackcheck": dict(CRACKCHECK, scale=0.01)}}
    entries = [{"name": "a", "cage": "catmark_cube.obj", "stages": {"new": {"resolution": 2}}},
               {"name": "b", "cage": "catmark_cube.obj", "scheme": "none",
                "stages": {"new": {"resolution": 2}, "crackcheck": {"scale": 0.03}}},
               {"name": "c", "cage": "catmark_cube.obj",
                "stages": {"new": {"resolution": 2}, "crackcheck": None}}]
    loaded = batch.load_manifest(write_manifest(src / "d.json", entries, defaults=defaults))
    assert [a["scheme"] for a in loaded] == ["catmark", "none", "catmark"]
    assert loaded[0]["stages"]["crackcheck"] == dict(CRACKCHECK, scale=0.01)
    assert loaded[1]["stages"]["crackcheck"] == dict(CRACKCHECK, scale=0.03)
    assert list(loaded[2]["stages"]) == ["new"]
    assert loaded[0]["cage"] == str(src / "catmark_cube.obj")
    assert len(assets) == 4


def test_the_command_line_and_its_exit_statuses(manifest, tmp_path, capsys):
    out = tmp_path / "out"
    assert batch.main([str(manifest), "--out", str(out), "--workers", "0"]) == 1
    captured = capsys.readouterr()
    progress = captured.err.splitlines()
    assert len(progress) == 4 and all(line.startswith("batch: ") for line in progress)
    assert "batch: 3/4 seams: cracks (max gap" in captured.err
    assert captured.out.splitlines()[0].startswith(
        "4 assets: 3 ok, 1 cracks, 0 error, 0 crashed (0 unchanged, not run again)")
    assert batch.main([str(manifest), "--out", str(out), "--workers", "0", "--quiet"]) == 1
    assert capsys.readouterr() == ("", "")
    assert batch.main([str(tmp_path / "none.json"), "--out", str(out)]) == 4
    assert "none.json: No such file or directory" in capsys.readouterr().err
    (tmp_path / "file").write_text("")
    assert batch.main([str(manifest), "--out", str(tmp_path / "file"), "--workers", "0"]) == 4
    assert batch.main([str(manifest), "--out", str(out), "--workers", "2",
                       "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert batch.main([str(manifest), "--out", str(out), "--workers", "1",
                       "--memory-limit", "lots"]) == 2
    err = capsys.readouterr().err
    assert "--memory-limit lots: not a size" in err or "needs dask.distributed" in err
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    assert batch.main([str(bad), "--out", str(out), "--workers", "0"]) == 2
    assert "'assets' must be a non-empty list" in capsys.readouterr().err
    ok = write_manifest(tmp_path / "ok.json", [{"cage": str(manifest.parent / "catmark_cube.obj"),
                                                "stages": {"new": {"resolution": 2}}}])
    assert batch.main([str(ok), "--out", str(out), "--workers", "0", "--quiet"]) == 0
    rows = json.loads((out / "results.json").read_text())["assets"]
    assert [r["name"] for r in rows] == ["catmark_cube"]
