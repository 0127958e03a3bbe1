"""Builds the drivetrain's SSP 1.0 archive from examples/drivetrain/system.toml.

    python examples/drivetrain/build_ssp.py [--fmu-dir target/fmu] [--out PATH] [--step H]

The archive (default target/drivetrain/DoubleHelicalGearDrivetrain.ssp) holds
SystemStructure.ssd, one parameter set per component (resources/<name>.ssv) and the three
FMUs under resources/. Its layout is the one libcosim 0.0.6 (libcosimpy) and ecos 0.7.2
(ecospy) both read (docs/drivetrain.md, "The SSP"): the SSP 1.0 namespaces with the
prefixes ssd/ssc/ssv, typed connectors, a LinearTransformation on each connection and
the OSP fixed-step annotation in the DefaultExperiment; OMSimulator reads OpenModelica's
fixed-step annotation on the root system beside it, with the same step. Connector kinds come from each
FMU's modelDescription.xml. Standard library only.
"""

import argparse
import io
import math
import re
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
SYSTEM = HERE / "system.toml"
# Every component's parameter set has this name: ecos applies the set named at init to
# each component, libcosim the first set of each.
PARAMETER_SET = "drivetrain"
NAMESPACES = (
    'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
    'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
    'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
    'xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" '
    'xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"'
)
# OMSimulator's fixed-step master ("oms-ma"): its tolerances bound the iteration of an
# algebraic loop, which the FMUs' declared dependencies leave none of (docs/drivetrain.md,
# "The SSP"); OMSimulator's own defaults.
OMS_TOLERANCES = {"absoluteTolerance": 1e-4, "relativeTolerance": 1e-4}


def oms_annotation(step):
    """OpenModelica's vendor annotation on the root system: OMSimulator takes the system's
    kind (a weakly coupled co-simulation) and its fixed step from it alone."""
    tolerances = " ".join(f'{k}="{v!r}"' for k, v in OMS_TOLERANCES.items())
    return (
        '    <ssd:Annotations>\n      <ssc:Annotation type="org.openmodelica">\n'
        "        <oms:Annotations><oms:SimulationInformation>"
        f'<oms:FixedStepMaster description="oms-ma" stepSize="{step!r}" {tolerances}/>'
        "</oms:SimulationInformation></oms:Annotations>\n"
        "      </ssc:Annotation>\n    </ssd:Annotations>\n"
    )


def read_system(path=SYSTEM):
    with open(path, "rb") as f:
        return tomllib.load(f)


def variables(fmu):
    """{name: (causality, start)} of an FMU's description."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    out = {}
    for v in root.iter("ScalarVariable"):
        typed = next(iter(v))
        out[v.get("name")] = (v.get("causality", "local"), typed.get("start"), typed.tag)
    return root, out


def start_values(system, fmus):
    """Each component's parameter values: system.toml's, plus the start speeds from
    start_rpm and the gear's start torques, the shafts' torques at the start (the motor's
    characteristic at its start speed, the load's drag at its): the same start as
    `drivetrain::Drivetrain::new` (src/drivetrain/monolithic.rs)."""
    components = {c["name"]: dict(c.get("parameters", {})) for c in system["component"]}
    _, gear = variables(fmus["gear"])
    w_p = system["start_rpm"] * math.pi / 30
    w_g = w_p * float(gear["z_p"][1]) / float(gear["z_g"][1])
    motor, load = components["motor"], components["load"]
    components["gear"]["speed"] = w_p
    motor["w_start"] = w_p
    load["w_start"] = w_g
    stepped = load["loadStep.time"] <= system["start"]
    components["gear"]["motorTorque"] = motor["T_stall"] * (1 - w_p / motor["w_noLoad"])
    components["gear"]["loadTorque"] = (
        load["T_drag"] + load["c_drag"] * w_g * abs(w_g) + (load["loadStep.tau"] if stepped else 0.0)
    )
    # The companions' inputs start where the gear starts.
    motor["pinion.w"] = w_p
    load["gear.w"] = w_g
    return components


def with_start_values(fmu, values):
    """The FMU's archive with `values` as its start values, so that a master which
    applies no parameter set (ecos without a set named at init) runs the same system:
    resources/start_values.txt, which the binary sets over its built-in start values at
    instantiation (src/fmi/start_values.rs), and the same values as the start attributes
    of its modelDescription.xml (docs/drivetrain.md, "One SSP for every master")."""
    def start(match):
        element, name = match.group(0), match.group(1)
        if name not in values:
            return element
        done = re.subn(r'(<Real\b[^>]*?\bstart=")[^"]*"', lambda m: f'{m.group(1)}{values[name]!r}"', element, 1)
        if done[1] != 1:
            raise SystemExit(f"{fmu.name}: {name} has no Real start value to set")
        return done[0]
    out = io.BytesIO()
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                xml = re.sub(r'<ScalarVariable\s+name="([^"]*)".*?</ScalarVariable>', start, data.decode(), flags=re.S)
                data = xml.encode()
            dst.writestr(item, data)
        lines = "".join(f"{k} = {v!r}\n" for k, v in values.items())
        dst.writestr("resources/start_values.txt", f"# the system's start values ({SYSTEM.name})\n{lines}")
    return out.getvalue()


def ssv(name, values):
    rows = "\n".join(
        f'    <ssv:Parameter name={quoteattr(k)}><ssv:Real value="{v!r}"/></ssv:Parameter>' for k, v in values.items()
    )
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
        f'version="1.0" name={quoteattr(name)}>\n  <ssv:Parameters>\n{rows}\n  </ssv:Parameters>\n</ssv:ParameterSet>\n'
    )


def ssd(system, fmus, step):
    connected = {}
    for c in system["connection"]:
        for end in (c["from"], c["to"]):
            element, connector = end.split(".", 1)
            connected.setdefault(element, []).append(connector)
    elements = []
    for c in system["component"]:
        name = c["name"]
        _, described = variables(fmus[name])
        connectors = []
        for connector in dict.fromkeys(connected.get(name, [])):
            if connector not in described:
                raise SystemExit(f"system.toml: {name}.{connector}: {c['fmu']} has no variable {connector!r}")
            kind = described[connector][0]
            if kind not in ("input", "output"):
                raise SystemExit(f"system.toml: {name}.{connector} is a {kind}, not an input or output")
            connectors.append(f'          <ssd:Connector name={quoteattr(connector)} kind="{kind}"><ssc:Real/></ssd:Connector>')
        elements.append(
            f'      <ssd:Component name={quoteattr(name)} source="resources/{c["fmu"]}">\n'
            "        <ssd:Connectors>\n" + "\n".join(connectors) + "\n        </ssd:Connectors>\n"
            "        <ssd:ParameterBindings>\n"
            f'          <ssd:ParameterBinding source="resources/{name}.ssv"/>\n'
            "        </ssd:ParameterBindings>\n      </ssd:Component>"
        )
    connections = []
    for c in system["connection"]:
        (se, sc), (ee, ec) = (c["from"].split(".", 1), c["to"].split(".", 1))
        kinds = (variables(fmus[se])[1][sc][0], variables(fmus[ee])[1][ec][0])
        if kinds != ("output", "input"):
            raise SystemExit(f"system.toml: connection {c['from']} -> {c['to']} is {kinds}, not output -> input")
        connections.append(
            f"      <ssd:Connection startElement={quoteattr(se)} startConnector={quoteattr(sc)} "
            f"endElement={quoteattr(ee)} endConnector={quoteattr(ec)}>\n"
            '        <ssc:LinearTransformation factor="1" offset="0"/>\n      </ssd:Connection>'
        )
    name = quoteattr(system["name"])
    return (
        f'<?xml version="1.0" encoding="UTF-8"?>\n<ssd:SystemStructureDescription {NAMESPACES}\n'
        f'    name={name} version="1.0">\n  <ssd:System name={name}>\n    <ssd:Elements>\n'
        + "\n".join(elements)
        + "\n    </ssd:Elements>\n    <ssd:Connections>\n"
        + "\n".join(connections)
        + "\n    </ssd:Connections>\n"
        + oms_annotation(step)
        + "  </ssd:System>\n"
        f'  <ssd:DefaultExperiment startTime="{system["start"]!r}" stopTime="{system["stop"]!r}">\n'
        '    <ssd:Annotations>\n      <ssc:Annotation type="com.opensimulationplatform">\n'
        f'        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="{step!r}"/></osp:Algorithm>\n'
        "      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>\n"
        "</ssd:SystemStructureDescription>\n"
    )


def build(fmu_dir=REPO / "target" / "fmu", out=REPO / "target" / "drivetrain" / "DoubleHelicalGearDrivetrain.ssp",
          step=None, system_path=SYSTEM):
    """Writes the archive; returns its path and each component's parameter values."""
    system = read_system(system_path)
    fmus = {c["name"]: Path(fmu_dir) / c["fmu"] for c in system["component"]}
    for name, path in fmus.items():
        if not path.is_file():
            raise SystemExit(f"no FMU {path} for component {name}: build it with `cargo build --release`")
    step = system["step"] if step is None else step
    values = start_values(system, fmus)
    for c in system["component"]:
        _, described = variables(fmus[c["name"]])
        for k in values[c["name"]]:
            if k not in described or described[k][0] not in ("parameter", "input"):
                raise SystemExit(f"system.toml: {c['name']}.{k} is no parameter or input of {c['fmu']}")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    partial = out.with_suffix(".ssp.partial")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd(system, fmus, step))
        for c in system["component"]:
            z.writestr(f"resources/{c['name']}.ssv", ssv(PARAMETER_SET, values[c["name"]]))
            z.writestr(f"resources/{c['fmu']}", with_start_values(fmus[c["name"]], values[c["name"]]))
    partial.replace(out)
    return out, values


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--fmu-dir", default=str(REPO / "target" / "fmu"))
    parser.add_argument("--out", default=str(REPO / "target" / "drivetrain" / "DoubleHelicalGearDrivetrain.ssp"))
    parser.add_argument("--step", type=float, default=None, help="baseStepSize (default: system.toml's step)")
    args = parser.parse_args(argv)
    if args.step is not None and not args.step > 0:
        parser.error("--step must be > 0")
    out, _ = build(args.fmu_dir, args.out, args.step)
    print(out)


if __name__ == "__main__":
    main()
