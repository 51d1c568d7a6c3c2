"""The sbrm module against the command line and against numpy: the same model gives the same mesh
figures as sbrm mesh's report.json; the arrays are views (shared memory, kept alive, read-only);
invalid models raise with the file, line and object; a sweep in one process does not grow."""
import csv
import gc
import json
import re

import numpy as np
import pytest

import sbrm


def rss_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 / 2**20


def tet_quality_numpy(points, tets):
    """Volumes, TetGen's aspect ratio and the dihedral angles, recomputed from the arrays alone."""
    x = points[tets]
    pairs = ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))
    e = {p: x[:, p[1]] - x[:, p[0]] for p in pairs}
    vol = np.einsum("ij,ij->i", e[(0, 1)], np.cross(e[(0, 2)], e[(0, 3)])) / 6
    longest = np.max([np.linalg.norm(v, axis=1) for v in e.values()], axis=0)
    faces = ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))  # opposite each vertex
    normals = [np.cross(x[:, b] - x[:, a], x[:, c] - x[:, a]) for a, b, c in faces]
    areas = [0.5 * np.linalg.norm(n, axis=1) for n in normals]
    aspect = longest / (3 * np.abs(vol) / np.max(areas, axis=0))
    # The dihedral angle at edge (i, j) lies between the faces opposite the other two vertices k, l:
    # 180 degrees minus the angle between their outward normals.
    outward = []
    for k, (a, b, c) in enumerate(faces):
        side = np.sign(np.einsum("ij,ij->i", normals[k], x[:, k] - x[:, a]))
        outward.append(normals[k] * -side[:, None])
    dihedral = []
    for i, j in pairs:
        k, l = [v for v in range(4) if v not in (i, j)]
        nk, nl = outward[k], outward[l]
        c = np.einsum("ij,ij->i", nk, nl) / (np.linalg.norm(nk, axis=1) * np.linalg.norm(nl, axis=1))
        dihedral.append(180 - np.degrees(np.arccos(np.clip(c, -1, 1))))
    return vol, aspect, np.stack(dihedral, axis=1)


@pytest.fixture(scope="module")
def paper(data, run_cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "paper"
    run_cli("mesh", data / "paper/model.yaml", "-o", out)
    report = json.loads((out / "report.json").read_text())
    mesh = sbrm.mesh(sbrm.load_model(data / "paper/model.yaml"))
    return report, mesh


def test_mesh_equals_cli_report(paper):
    report, mesh = paper
    r = mesh.report()
    assert mesh.points.shape == (report["mesh"]["nodes"], 3)
    assert mesh.tets.shape == (report["mesh"]["tets"], 4)
    assert len(mesh.faces) == report["mesh"]["faces"]
    q, rq = r["quality"], report["quality"]
    for k in ("max", "mean", "fraction_above_6"):
        assert q["aspect_ratio"][k] == pytest.approx(rq["aspect_ratio"][k], rel=1e-12)
    for k in ("min", "max"):
        assert q["dihedral_deg"][k] == pytest.approx(rq["dihedral_deg"][k], rel=1e-12)
    assert r["mesh_dual"]["wrong_sign_edges"] == report["mesh_dual"]["wrong_sign_edges"]
    assert mesh.dual().wrong_sign_edges == report["mesh_dual"]["wrong_sign_edges"]
    for a, b in zip(mesh.region_volumes(), report["mesh"]["regions"]):
        assert a["name"] == b["name"] and a["tets"] == b["tets"]
        assert a["volume"] == pytest.approx(b["volume"], rel=1e-12)
        assert a["exact_volume"] == pytest.approx(b["exact_volume"], rel=1e-12)


def test_arrays_agree_with_numpy_and_cli(paper):
    """Independent truth: the arrays, measured by numpy, give report.json's figures."""
    report, mesh = paper
    vol, aspect, dihedral = tet_quality_numpy(mesh.points, mesh.tets)
    assert np.all(vol > 0)
    np.testing.assert_allclose(vol, mesh.volume, rtol=1e-9)
    np.testing.assert_allclose(aspect, mesh.aspect_ratio, rtol=1e-7)
    np.testing.assert_allclose(np.sort(dihedral, axis=1), np.sort(mesh.dihedral_deg, axis=1), atol=1e-6)
    rq = report["quality"]
    assert aspect.max() == pytest.approx(rq["aspect_ratio"]["max"], rel=1e-7)
    assert (aspect > 6).mean() == pytest.approx(rq["aspect_ratio"]["fraction_above_6"], abs=1e-12)
    assert dihedral.min() == pytest.approx(rq["dihedral_deg"]["min"], abs=1e-6)
    for r, row in enumerate(report["mesh"]["regions"]):
        v = vol[mesh.tet_region == r].sum()
        assert v == pytest.approx(row["exact_volume"], rel=1e-12)
    # Wrong-sign edges: T_ij < 0 for an isotropic unit K, recomputed from the P1 gradients.
    d = mesh.dual()
    x = mesh.points[mesh.tets]
    ones = np.ones((len(x), 4, 1))
    grads = np.linalg.inv(np.concatenate([x, ones], axis=2))[:, :3, :]  # columns: grad N_k
    stiff = np.einsum("tik,til->tkl", grads, grads) * vol[:, None, None]
    key = {tuple(e): i for i, e in enumerate(d.edges)}
    T = np.zeros(len(d.edges))
    for a in range(4):
        for b in range(a + 1, 4):
            lo = np.minimum(mesh.tets[:, a], mesh.tets[:, b])
            hi = np.maximum(mesh.tets[:, a], mesh.tets[:, b])
            idx = np.array([key[(p, q)] for p, q in zip(lo, hi)])
            np.add.at(T, idx, -stiff[:, a, b])
    np.testing.assert_allclose(T, d.transmissibility, rtol=1e-6, atol=1e-9 * np.abs(T).max())
    assert int((T < 0).sum()) == report["mesh_dual"]["wrong_sign_edges"]


def test_arrays_share_memory_and_keep_their_owner(data):
    mesh = sbrm.mesh(sbrm.load_model(data / "examples/layered_box.yaml"))
    p1, p2 = mesh.points, mesh.points
    assert np.shares_memory(p1, p2)  # two reads of one C++ vector, no copy
    assert not p1.flags.owndata and p1.base is not None
    assert p1.__array_interface__["data"][0] == p2.__array_interface__["data"][0]
    # The quality arrays are strided views into the per-tet records (no copy either).
    assert np.shares_memory(mesh.aspect_ratio, mesh.volume) is False  # disjoint fields of one record array
    assert mesh.aspect_ratio.strides[0] > 8
    m = mesh.to_meshio()
    assert np.shares_memory(m.points, mesh.points)
    assert np.shares_memory(m.cells[0].data, mesh.tets)
    with pytest.raises(ValueError):
        p1[0, 0] = 1.0  # read-only: the mesh is the library's
    keep, expect = mesh.tets, np.array(mesh.tets)
    del mesh, p1, p2, m
    gc.collect()
    np.testing.assert_array_equal(keep, expect)  # the array kept the mesh alive


def test_invalid_model_raises_with_location(data, run_cli):
    path = data / "broken/unknown_key.yaml"
    with pytest.raises(sbrm.ModelError) as ei:
        sbrm.load_model(path)
    e = ei.value
    # The CLI's first error line names the same place and object.
    err = run_cli("check", path, expect=1).stderr
    first = re.search(r"error: (\S+?):(\d+):(\d+): (curve '[^']+')", err)
    assert first, err
    assert (e.file, e.line, e.column, e.object) == (first.group(1), int(first.group(2)), int(first.group(3)),
                                                    first.group(4))
    assert e.object == "curve 'h_n'" and "contorl_points" in e.problems[0]["message"]
    assert len(e.problems) >= 1 and all({"file", "line", "column", "object", "message"} <= set(p) for p in e.problems)


def test_invalid_dict_names_its_line():
    d = {"name": "bad", "box": {"x": [0, 1], "y": [0, 1], "z": [0, 1]}, "curvez": []}
    with pytest.raises(sbrm.ModelError) as ei:
        sbrm.model_from_dict(d, "study.py:model")
    e = ei.value
    lines = json.dumps(d, indent=1).splitlines()
    assert e.file == "study.py:model"
    assert any("curvez" in p["message"] for p in e.problems)
    bad = next(p for p in e.problems if "curvez" in p["message"])
    assert '"curvez"' in lines[bad["line"] - 1]


def test_edit_and_rebuild(data):
    model = sbrm.load_model(data / "examples/layered_box.yaml")
    before = sbrm.mesh(model)
    cp = model.control_points("h_n")
    cp[1, 2] += 4.0  # raise the horizon's middle
    model.set_control_points("h_n", cp)
    np.testing.assert_allclose(model.control_points("h_n"), cp)
    after = sbrm.mesh(model)
    lower = [r for r in after.region_volumes() if r["name"] == "lower"][0]
    lower0 = [r for r in before.region_volumes() if r["name"] == "lower"][0]
    assert lower["exact_volume"] > lower0["exact_volume"]
    assert lower["volume"] == pytest.approx(lower["exact_volume"], rel=1e-12)
    # An edit that breaks the model raises, located, and leaves the model as it was.
    bad = cp.copy()
    bad[1, 2] = 99.0  # above the box
    with pytest.raises(sbrm.ModelError) as ei:
        model.set_control_points("h_n", bad)
    assert "h_n" in ei.value.object and ei.value.line > 0
    np.testing.assert_allclose(model.control_points("h_n"), cp)
    # Mesh options as keywords reach the mesher, and unknown ones are located errors.
    fine = sbrm.mesh(model, target_edge_length=6, min_dihedral=12)
    assert len(fine.tets) > len(after.tets) and "q1.5/12" in fine.options
    with pytest.raises(sbrm.ModelError) as ei:
        sbrm.mesh(model, min_dihedrl=12)
    assert "min_dihedral" in str(ei.value)


def test_plc_problems_as_objects(data):
    model = sbrm.load_model(data / "broken/plc_patches_cross.yaml")
    s = sbrm.surfaces(model)
    assert not s.check_ok and s.problems
    assert {"kind", "message", "where", "surfaces"} <= set(s.problems[0])
    with pytest.raises(sbrm.PlcCheckError) as ei:
        sbrm.mesh(model)
    assert ei.value.problems[0]["kind"] == s.problems[0]["kind"]


def test_computed_crossings(data):
    # data/paper/model_auto.yaml: s6 and s7 end where they cross s4 and s5 (issue 24); the derived
    # curves are on both smooth surfaces within a hundredth of mesh.tolerance.
    s = sbrm.surfaces(sbrm.load_model(data / "paper/model_auto.yaml"))
    assert s.check_ok
    x = s.intersections
    assert [c["curve"] for c in x] == ["s4|s6", "s5|s7"] and [c["ends"] for c in x] == ["s6", "s7"], x
    assert all(c["rule"] == "ends_at" and not c["exact"] and c["max_distance_to_surfaces_m"] <= 1e-5 for c in x)
    # The planar pair is exact, and a cross rule names no patch that ends.
    p = sbrm.surfaces(sbrm.load_model(data / "examples/crossing_pair_auto.yaml")).intersections
    assert len(p) == 1 and p[0]["exact"] and p[0]["ends"] is None and p[0]["from"]["point"] == [50, 0, 50]


def test_cgal_mesh(data):
    if not sbrm.cgal_mesh3:
        pytest.skip("built without CGAL Mesh_3")
    mesh = sbrm.mesh(sbrm.load_model(data / "examples/layered_box.yaml"), "cgal", seed=3)
    assert mesh.mesher == "cgal" and "seed 3" in mesh.options
    vol, aspect, _ = tet_quality_numpy(mesh.points, mesh.tets)
    np.testing.assert_allclose(aspect, mesh.aspect_ratio, rtol=1e-7)
    assert "surface_fidelity" in mesh.report()


def test_simulation_equals_cli(data, run_cli, tmp_path):
    model = sbrm.load_model(data / "examples/layered_box.yaml")
    model.set_option("simulation", {"end_time": 3.0e6, "pressure": "fixed", "outputs": 3})
    f = tmp_path / "model.yaml"
    f.write_text(model.text)
    run_cli("run", f, "-o", tmp_path / "out")
    report = json.loads((tmp_path / "out/report.json").read_text())
    sim = sbrm.simulate(sbrm.mesh(sbrm.load_model(f)))
    r = sim.report()
    assert r["simulation"]["steps"] == report["simulation"]["steps"]
    assert r["simulation"]["mass_balance_rel"] == pytest.approx(report["simulation"]["mass_balance_rel"], abs=1e-13)
    assert r["dual"]["wrong_sign_edges"] == report["dual"]["wrong_sign_edges"]
    assert sim.times[0] == 0 and sim.times[-1] == pytest.approx(3.0e6) and len(sim.times) == 4
    profile = np.loadtxt(tmp_path / "out/profile.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(sim.final_sw, profile[:, 4], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(sim.sw[-1], sim.final_sw)
    # The control volumes tile the model: their sum is the exact volume of the regions.
    exact = sum(x["exact_volume"] for x in sbrm.mesh(sbrm.load_model(f)).region_volumes())
    assert sim.cv_volume.sum() == pytest.approx(exact, rel=1e-12)
    # The production curves equal the CLI's production.csv, and the field's water balances.
    prod = sim.production()
    rows = list(csv.DictReader(open(tmp_path / "out/production.csv")))
    np.testing.assert_allclose(prod["time_s"], sorted({float(x["time_s"]) for x in rows}), rtol=1e-12)
    for name, series in list(prod["wells"].items()) + [("FIELD", prod["field"])]:
        mine = [x for x in rows if x["well"] == name]
        for col in ("water_rate_sm3_per_day", "oil_rate_sm3_per_day", "cum_water_sm3", "cum_oil_sm3",
                    "cum_water_injected_sm3", "water_cut"):
            np.testing.assert_allclose(series[col], [float(x[col]) for x in mine], rtol=1e-9, atol=1e-9)
    assert prod["field"]["cum_water_injected_sm3"][-1] == pytest.approx(report["simulation"]["water_injected_m3"],
                                                                       rel=1e-9)
    assert prod["field"]["cum_water_sm3"][-1] == pytest.approx(report["simulation"]["water_produced_m3"], rel=1e-9)


def test_sweep_without_growth(data, capsys):
    """Five sizes in one process, twice: the second round must not grow the process."""
    model = sbrm.load_model(data / "paper/model.yaml")
    sizes = [80, 70, 60, 55, 50]
    rounds = []
    for _ in range(3):
        tets = []
        for h in sizes:
            m = sbrm.mesh(model, target_edge_length=h)
            tets.append(len(m.tets))
            _ = (m.aspect_ratio > 6).mean(), m.dihedral_deg.min(), m.dual().wrong_sign_edges, m.to_meshio()
            del m
        gc.collect()
        rounds.append((rss_mb(), tets))
    with capsys.disabled():
        print(f"\n  sweep {sizes}: tets {rounds[0][1]}; RSS after each round "
              f"{', '.join(f'{r:.1f}' for r, _ in rounds)} MiB")
    assert rounds[0][1] == rounds[1][1] == rounds[2][1]
    assert len(set(rounds[0][1])) == len(sizes)
    # Rounds 2 and 3 do the same work as round 1 (allocator pools warm): no growth beyond noise.
    assert rounds[2][0] - rounds[1][0] < 8, rounds


def test_docstrings_and_stubs():
    import pathlib
    assert "keyword" in sbrm.mesh.__doc__.lower()
    assert "problems" in sbrm.ModelError.__doc__
    assert sbrm.Mesh.aspect_ratio.__doc__
    stub = pathlib.Path(sbrm.__file__).with_name("__init__.pyi")
    assert stub.exists() and "def mesh(" in stub.read_text()
    assert pathlib.Path(sbrm.__file__).with_name("py.typed").exists()


# ---- hostile input from Python (issue 23, item 6): an exception naming the option, never a crash -------


def test_set_option_refuses_values_that_crashed_the_interpreter(data):
    model = sbrm.load_model(data / "examples/layered_box.yaml")
    loop = [1, 2]
    loop.append(loop)  # a list that contains itself
    with pytest.raises(ValueError, match=r"option 'mesh.tetgen.max_volume'.*nested deeper than 64 levels"):
        model.set_option("mesh.tetgen.max_volume", loop)
    deep = 1.0
    for _ in range(10000):
        deep = [deep]
    with pytest.raises(ValueError, match="nested deeper"):
        model.set_option("mesh.target_edge_length", deep)
    with pytest.raises(OverflowError, match=r"option 'mesh.max_tets'.*does not fit in 64 bits"):
        model.set_option("mesh.max_tets", 10**400)
    # The model is as it was, and still meshes.
    assert sbrm.mesh(model).tets.shape[0] > 0


def test_a_mesh_keeps_its_model_when_the_model_changes(data):
    # The hidden corpus: simulate after the model's wells were removed crashed (the mesh's well nodes
    # pointed at wells the edited model no longer had). A mesh is of the model as it was meshed.
    model = sbrm.load_model(data / "examples/layered_box.yaml")
    model.set_option("simulation", {"end_time": 1.0e5, "pressure": "fixed", "outputs": 1})
    mesh = sbrm.mesh(model)
    wells = len(mesh.report()["mesh"]["wells"])
    assert wells > 0
    model.set_option("wells", [])
    assert len(mesh.report()["mesh"]["wells"]) == wells
    sim = sbrm.simulate(mesh)
    assert len(sim.report()["simulation"]["wells"]) == wells


def test_meshing_from_two_threads(data):
    import threading

    model = sbrm.load_model(data / "examples/layered_box.yaml")
    results, errors = [None, None], []

    def work(k):
        try:
            results[k] = sbrm.mesh(model).tets.shape[0]
        except Exception as e:  # noqa: BLE001 - any failure fails the test below
            errors.append(repr(e))

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    assert results[0] == results[1] and results[0] > 0
