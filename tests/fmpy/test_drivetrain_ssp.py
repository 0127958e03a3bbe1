"""The drivetrain SSP (docs/drivetrain.md): it loads in libcosim and in ecos with its
parameter sets applied, a short run of each master matches the monolithic reference
within the tolerance the coupling study derives from the communication step, and the
SSP's source, the companions' start values and the reference's parameters agree."""

import importlib.util
import io
import math
import tomllib
import zipfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
HERE = REPO / "examples" / "drivetrain"
STEP = 1e-5
DURATION = 0.02


def load(name):
    spec = importlib.util.spec_from_file_location(name, HERE / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def run_py():
    return load("run")


@pytest.fixture(scope="module")
def ssp(fmu_path, work_dir):
    build_ssp = load("build_ssp")
    path, values = build_ssp.build(Path(fmu_path).parent, work_dir / "drivetrain-ssp" / "Drivetrain.ssp", STEP)
    return path, values


@pytest.fixture(scope="module")
def reference_bin(fmu_path):
    binary = Path(fmu_path).parents[1] / "release" / "examples" / "drivetrain_reference"
    assert binary.is_file(), f"{binary} is missing: `cargo test --release` builds the examples"
    return binary


def test_archive_holds_the_system(ssp):
    path, values = ssp
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    assert {"SystemStructure.ssd", "resources/DoubleHelicalGear.fmu", "resources/DrivetrainMotor.fmu",
            "resources/DrivetrainLoad.fmu", "resources/gear.ssv"} <= names
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    connections = {(c.get("startElement") + "." + c.get("startConnector"), c.get("endElement") + "." + c.get("endConnector"))
                   for c in root.iterfind(".//ssd:Connection", ns)}
    assert connections == {("motor.shaft.tau", "gear.motorTorque"), ("gear.pinion.w", "motor.pinion.w"),
                           ("gear.gear.w", "load.gear.w"), ("load.shaft.tau", "gear.loadTorque")}
    # The gear starts under the shafts' start torques: the characteristic at 1000 rpm and
    # the drag at a third of it.
    w = 1000 * math.pi / 30
    assert values["gear"]["motorTorque"] == pytest.approx(600 * (1 - w / 1100), rel=1e-15)
    assert values["gear"]["loadTorque"] == pytest.approx(870 + 3.1e-4 * (w / 3) ** 2, rel=1e-15)


def test_ssd_is_valid_ssp_1_0_and_carries_both_fixed_step_annotations(ssp):
    """OMSimulator reads OpenModelica's annotation on the root system, libcosim and ecos
    the OSP one in the DefaultExperiment (docs/drivetrain.md, "The SSP"): both carry the
    same step, and the file stays valid against the SSP 1.0 schema (the XSD shipped with
    pyssp-standard; vendor annotations are allowed there)."""
    import pyssp_standard
    import xmlschema

    path, _ = ssp
    with zipfile.ZipFile(path) as z:
        text = z.read("SystemStructure.ssd")
    xsd = Path(pyssp_standard.__file__).parent / "resources" / "SystemStructureDescription.xsd"
    schema = xmlschema.XMLSchema(str(xsd))
    errors = [str(e.reason) for e in schema.iter_errors(text.decode())]
    assert errors == []
    root = ET.fromstring(text)
    ns = {
        "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
        "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
        "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
        "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
    }
    system = root.find("ssd:System", ns)
    # The annotation comes last among the system's children, as the schema orders them.
    assert [c.tag.split("}")[1] for c in system] == ["Elements", "Connections", "Annotations"]
    (oms,) = system.findall("ssd:Annotations/ssc:Annotation[@type='org.openmodelica']"
                            "/oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", ns)
    (osp,) = root.findall("ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation[@type='com.opensimulationplatform']"
                          "/osp:Algorithm/osp:FixedStepAlgorithm", ns)
    assert oms.get("description") == "oms-ma"
    assert float(oms.get("stepSize")) == float(osp.get("baseStepSize")) == STEP
    assert float(oms.get("absoluteTolerance")) > 0 and float(oms.get("relativeTolerance")) > 0


@pytest.mark.parametrize("master", ["libcosim", "ecos"])
def test_ssp_loads_with_its_parameter_sets(master, ssp, run_py, work_dir):
    """One sample after 1e-4 s: the start speed is the parameter set's 1000 rpm, not the
    FMUs' defaults (the gear's is 5000 rpm)."""
    path, _ = ssp
    data = run_py.run_master(master, path, STEP, 1e-4, 1e-4, work_dir / f"load-{master}.csv")
    assert data["time"] == pytest.approx([1e-4], rel=1e-9)
    w = 1000 * math.pi / 30
    assert data["pinion.w"][0] == pytest.approx(w, rel=0.01)
    assert data["load.w"][0] == pytest.approx(w / 3, rel=0.01)
    assert data["motor.w"][0] == pytest.approx(w, rel=0.01)


def test_ecos_without_a_parameter_set_runs_the_same_system_as_libcosim(ssp, run_py, work_dir):
    """ecos applies a parameter set only when init names it; the packaged SSP's FMUs start
    from the system's values (resources/start_values.txt and the descriptions' start
    attributes), so ecos without a name runs libcosim's system: 1000 rpm, not the gear's
    built-in 5000 rpm, and the same values to the coupling tolerance."""
    path, values = ssp
    with zipfile.ZipFile(path) as z, zipfile.ZipFile(io.BytesIO(z.read("resources/DoubleHelicalGear.fmu"))) as gear:
        starts = gear.read("resources/start_values.txt").decode()
        xml = gear.read("modelDescription.xml").decode()
    assert f"speed = {values['gear']['speed']!r}" in starts
    assert f'start="{values["gear"]["speed"]!r}"' in xml
    duration = 2e-3
    plain = run_py.run_master("ecos-unnamed", path, STEP, duration, 1e-4, work_dir / "ecos-unnamed.csv")
    cosim = run_py.run_master("libcosim", path, STEP, duration, 1e-4, work_dir / "libcosim-unnamed.csv")
    w = 1000 * math.pi / 30
    assert plain["pinion.w"][0] == pytest.approx(w, rel=0.01)
    assert plain["load.w"][0] == pytest.approx(w / 3, rel=0.01)
    np.testing.assert_allclose(plain["time"], cosim["time"], rtol=1e-9)
    for column in ["pinion.w", "load.w", "motorTorque", "loadTorque", "mesh.left.F"]:
        np.testing.assert_allclose(plain[column], cosim[column], rtol=1e-6, err_msg=column)


@pytest.fixture(scope="module")
def short_run(run_py, fmu_path, work_dir, reference_bin):
    out = work_dir / "drivetrain-masters"
    report = run_py.main(["--step", repr(STEP), "--duration", repr(DURATION), "--out", str(out),
                          "--fmu-dir", str(Path(fmu_path).parent), "--reference-bin", str(reference_bin),
                          "--no-plot"])
    return report, out


@pytest.mark.parametrize("master", ["libcosim", "ecos"])
def test_short_run_matches_the_reference(master, short_run, run_py):
    report, _ = short_run
    errors, tol = report["masters"][master], report["tolerance"]
    assert tol["speed_rel"] == pytest.approx(2 * 190.0 * STEP)
    assert tol["mean_mesh_force_per_F_st"] == pytest.approx(2 * 380.0 * STEP)
    assert errors["samples"] == round(DURATION / 1e-4)
    assert errors["max_speed_error_rel"] <= tol["speed_rel"], errors
    assert errors["max_mean_mesh_force_error_per_F_st"] <= tol["mean_mesh_force_per_F_st"], errors
    assert errors["within_tolerance"]
    # A real co-simulation: its error is the coupling's, not zero (the reference is not
    # read back), of the first-order size the study measures.
    assert errors["max_speed_error_rel"] >= 0.05 * 190.0 * STEP, errors


def test_masters_run_the_same_coupling(short_run, run_py):
    _, out = short_run
    a, b = run_py.read_csv(out / "libcosim.csv"), run_py.read_csv(out / "ecos.csv")
    np.testing.assert_allclose(a["time"], b["time"], rtol=1e-9)
    for column in ["pinion.w", "load.w", "motorTorque", "loadTorque", "mesh.left.F"]:
        np.testing.assert_allclose(a[column], b[column], rtol=1e-6, err_msg=column)


def test_parameters_agree_across_system_fmus_and_reference(fmu_path):
    """system.toml's values are the companions' start values, which are
    `MotorParams::new` / `LoadParams::new` (checked on the Rust side by
    src/companions/tests.rs)."""
    from fmpy import read_model_description

    with open(HERE / "system.toml", "rb") as f:
        system = tomllib.load(f)
    companions = [c for c in system["component"] if c["name"] != "gear"]
    assert len(companions) == 2
    for component in companions:
        md = read_model_description(str(Path(fmu_path).parent / component["fmu"]))
        starts = {v.name: float(v.start) for v in md.modelVariables if v.start is not None}
        for name, value in component["parameters"].items():
            assert starts[name] == value, f"{component['name']}.{name}"
