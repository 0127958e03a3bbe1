"""Model Exchange (docs/fmi.md, "Model Exchange"): fmpy's CVode integrates the FMU's 24
states with the contact switches as its events, against the Co-Simulation interface at
its own tight tolerance. Over 10 ms at 1e-5 s output intervals the normal forces agree
to 1e-3 F_st in the paper's case and to 2e-3 F_st at 6700 rpm for each contact law; the
FMU switches at fmpy's events exactly the contact changes the Co-Simulation run logs
(same helix, same modes, same time to 1e-9 s), and every event fmpy handles switches at
least one helix. fmpy's events number the contact changes, less the few where CVode
found both helices of the symmetric pair in one root (they switch within 1e-15 s)."""

import math
import re

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.simulation import instantiate_fmu

STOP = 0.01
INTERVAL = 1e-5
RTOL = 1e-9
SPEED_6700 = 6700 * math.pi / 30
OUTPUTS = ["mesh.left.F", "mesh.right.F", "mesh.left.Kv"]
EVENT = re.compile(r"^t = (\S+) s: (contact loss|impact|contact change) on the (left|right) helix")

CASES = [
    ("paper case", {}, 1e-3),
    ("6700 rpm paper", {"speed": SPEED_6700, "contactLaw": 1}, 2e-3),
    ("6700 rpm kelvinVoigt", {"speed": SPEED_6700, "contactLaw": 2}, 2e-3),
    ("6700 rpm noTension", {"speed": SPEED_6700, "contactLaw": 3}, 2e-3),
]


def run(unzip_dir, model_description, fmi_type, start_values):
    """One fmpy run with the FMU's logEvents captured; for Model Exchange also the
    number of times fmpy entered event mode."""
    events = []
    # Per fmpy event (Model Exchange): how many contact changes the FMU logged in it.
    per_event = []

    def logger(environment, instance, status, category, message):
        if category == b"logEvents":
            match = EVENT.match(message.decode())
            assert match, message
            events.append((float(match.group(1)), match.group(3), message.decode()))
            if per_event:
                per_event[-1] += 1

    fmu = instantiate_fmu(unzip_dir, model_description, fmi_type, logger=logger)
    fmu.setDebugLogging(True, ["logEvents"])
    if fmi_type == "ModelExchange":
        enter_event_mode = fmu.enterEventMode

        def counting_enter_event_mode():
            per_event.append(0)
            return enter_event_mode()

        fmu.enterEventMode = counting_enter_event_mode
    values = dict(start_values)
    if fmi_type == "CoSimulation":
        values["solver.rtol"] = RTOL
    result = simulate_fmu(
        unzip_dir,
        model_description=model_description,
        fmi_type=fmi_type,
        solver="CVode",
        relative_tolerance=RTOL,
        stop_time=STOP,
        output_interval=INTERVAL,
        record_events=False,
        start_values=values,
        output=OUTPUTS,
        fmu_instance=fmu,
    )
    fmu.freeInstance()
    return result, events, per_event


def instants(events):
    """The distinct times of the logged contact changes (both helices of the symmetric
    pair switch within round-off of each other)."""
    times = []
    for t, *_ in sorted(events):
        if not times or abs(t - times[-1]) > 1e-9:
            times.append(t)
    return times


@pytest.mark.parametrize("name, start_values, limit", CASES, ids=[c[0] for c in CASES])
def test_cvode_on_model_exchange_matches_co_simulation(unzip_dir, model_description, name, start_values, limit):
    me, me_events, per_event = run(unzip_dir, model_description, "ModelExchange", start_values)
    entered = len(per_event)
    cs, cs_events, _ = run(unzip_dir, model_description, "CoSimulation", start_values)
    assert len(me) == len(cs) == round(STOP / INTERVAL) + 1
    assert np.allclose(me["time"], cs["time"], rtol=0, atol=1e-12)
    # F_st = (T_p / 2) / (r_b cos beta) = F / Kv, from the Co-Simulation run.
    loaded = np.abs(cs["mesh.left.Kv"]) > 0.1
    f_st = float(np.median(cs["mesh.left.F"][loaded] / cs["mesh.left.Kv"][loaded]))
    assert f_st > 0
    error = max(
        float(np.max(np.abs(me[f] - cs[f]))) / f_st for f in ("mesh.left.F", "mesh.right.F")
    )
    cs_instants = instants(cs_events)
    print(
        f"{name}: |F_ME - F_CS| <= {error:.2e} F_st; contact changes ME {len(me_events)}, "
        f"CS {len(cs_events)}; fmpy events {entered}, CS instants {len(cs_instants)}"
    )
    assert error <= limit, f"{name}: {error:.3e} F_st"
    # The FMU switched at fmpy's events the contact changes of the Co-Simulation run:
    # the same helix from and to the same modes, at the same time.
    assert len(me_events) == len(cs_events), (me_events, cs_events)
    key = lambda e: (round(e[0], 7), e[1])
    for me_event, cs_event in zip(sorted(me_events, key=key), sorted(cs_events, key=key)):
        assert abs(me_event[0] - cs_event[0]) < 1e-9, (me_event, cs_event)
        assert me_event[2].split(" s: ")[1] == cs_event[2].split(" s: ")[1], (me_event, cs_event)
    # No event without a switch; at most the two helices in one event.
    assert all(1 <= n <= 2 for n in per_event), per_event
    assert len(cs_instants) <= entered <= len(cs_events)


def test_description_offers_both_interfaces(model_description):
    me = model_description.modelExchange
    cs = model_description.coSimulation
    assert me.modelIdentifier == cs.modelIdentifier == "DoubleHelicalGear"
    assert model_description.numberOfContinuousStates == 24
    assert model_description.numberOfEventIndicators == 12
    assert not me.providesDirectionalDerivative
    states = [d.variable.derivative.name for d in model_description.derivatives]
    assert states[0] == "state.pinion.left.y" and states[12] == "state.pinion.left.yDot"
    assert states[11] == "state.gear.right.th" and states[23] == "state.gear.right.thDot"
