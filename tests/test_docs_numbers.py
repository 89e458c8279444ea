"""Every number the README and the docs state is computed here, so a changed result fails a test.

Three ways, by the shape of what a page says:

- ``pycon`` blocks (``>>> code`` and what it prints) of ``README.md`` and every ``docs/*.md`` page
  run as doctests, in order, one namespace per page;
- a number in prose is listed in ``CLAIMS`` with the page, the sentence fragment that holds it and
  the code that writes that fragment: the fragment must be on the page as the code writes it;
- a table is written whole by the code (``TABLES``) and must be on the page as written.

The console examples of the README and ``docs/cli.md`` run in ``tests/cli/test_readme_cli.py``,
``docs/shimmy.md``'s quoted sentences in ``tests/study/test_shimmy.py``, ``docs/export.md``'s
tables in ``tests/export/``.
"""

from __future__ import annotations

import doctest
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
DOCTEST_PAGES = [p for p in PAGES if "```pycon\n" in p.read_text()]


def _pycon(page: Path) -> str:
    return "\n".join(re.findall(r"```pycon\n(.*?)```", page.read_text(), flags=re.S))


@pytest.mark.parametrize("page", DOCTEST_PAGES, ids=[p.name for p in DOCTEST_PAGES])
def test_the_examples_print_what_the_page_says(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    test = doctest.DocTestParser().get_doctest(_pycon(page), {}, page.name, str(page), 0)
    assert test.examples, page.name
    out: list[str] = []
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test, out=out.append)
    assert runner.failures == 0, "".join(out)


def test_the_readme_example_is_run():
    assert ROOT / "README.md" in DOCTEST_PAGES


# ====================================================================== the numbers, as the pages write them
import functools  # noqa: E402

import numpy as np  # noqa: E402


def _deg(angle) -> float:
    return float(np.degrees(angle))


def _g(value, digits=3) -> str:
    """``value`` to ``digits`` significant digits, trailing zeros kept, never in exponent form."""
    return np.format_float_positional(float(value), precision=digits, unique=False, fractional=False, trim="k").rstrip(
        "."
    )


def _signed(value, digits=3) -> str:
    return ("+" if float(value) > 0 else "") + _g(value, digits)


@functools.cache
def _poc():
    """The proof-of-concept chair: as published, with a vertical axis and with its designed cant."""
    from castorlab import Vehicle, zero_moment_cant

    chair = Vehicle.preset("proof-of-concept-3-wheel")
    cant = float(zero_moment_cant(chair, handle="side-bar").cant)
    return chair, chair.with_castor(0, cant=0.0), chair.with_castor(0, cant=cant), cant


def _steady(vehicle, **maneuver):
    from castorlab import Maneuver, steady_state

    return steady_state(vehicle, Maneuver(**maneuver), handle="side-bar")


def theory_claims() -> list[str]:
    import castorlab

    chair, _vertical, designed, cant = _poc()
    castor = castorlab.Castor.preset("reference-treadmill")
    steady = _steady(designed)
    y_h = abs(chair.handle("side-bar").y)
    mount = chair.castors[0]
    estimate = float(steady.push_force) * y_h / (float(steady.normal_force[2]) * (mount.x - mount.castor.trail))
    shifts = []
    for name in ("proof-of-concept-3-wheel", "conventional-4-wheel"):
        paper = castorlab.Vehicle.preset(name)
        free = paper
        for i in range(len(paper.castors)):
            free = free.with_castor(i, rolling_law="free-axle")
        a, b = float(castorlab.zero_moment_cant(paper).cant), float(castorlab.zero_moment_cant(free).cant)
        shifts.append(f"{name} {a:.5f} to {b:.5f} rad ({100 * (b - a) / a:+.2f} %)")
    return [
        "On the presets the free-axle law moves the designed cant (all castors, pushed at the side bar) "
        f"little: {shifts[0]}, {shifts[1]}.",
        f"({castor.height_range().peak_to_peak * 1e3:.0f} mm peak to peak for the reference castor at cant 0.1 rad)",
        f"this estimate gives {estimate:.3f} rad; the full balance, which `zero_moment_cant` solves, gives "
        f"{cant:.4f} rad",
    ]


def theory_tables() -> list[str]:
    import castorlab

    castor = castorlab.Castor.preset("reference-treadmill")
    cants = np.array([0.05, 0.1, 0.2, 0.3])
    frictionless = castorlab.cosine_difference(castor.replace(cant=cants)).max_difference
    rolling = castorlab.cosine_difference(castor.replace(cant=cants), rolling_resistance=0.025).max_difference
    published = {0.1: "0.0045", 0.2: "0.0089"}
    rows = ["| cant [rad] | $f_r = 0$ | $f_r = 0.025$ | published ($f_r = 0.025$) |", "|---|---|---|---|"]
    for c, a, b in zip(cants, frictionless, rolling):
        rows.append(f"| {c:g} | {_g(a, 2)} | {_g(b, 2)} | {published.get(float(c), '')} |".replace(" |  |", " | |"))
    return ["\n".join(rows)]


def vehicle_tables() -> list[str]:
    from castorlab.report.vehicle_api import push_height_effect

    chair, vertical, designed, cant = _poc()
    rest = float(_steady(chair, speed=0.0).normal_force[2])

    def row(label, s, push_note="", moment_note="", load=None):
        moment = "0" if abs(float(s.free_moment)) < 1e-9 else f"{_signed(s.free_moment)} N m"
        load = load or f"{_g(s.normal_force[2])} N"
        return f"| {label} | {moment}{moment_note} | {_g(s.push_force)} N{push_note} | {load} |"

    straight_v, straight = _steady(vertical), _steady(designed)
    pushed = f"{_g(straight.normal_force[2])} N ({_g(rest)} N)"
    y_h = abs(chair.handle("side-bar").y)
    left, right = _steady(designed, turn_radius=2.0), _steady(designed, turn_radius=-2.0)
    turns = (
        f"| the same, left turn R = 2 m / right turn R = -2 m | {_signed(left.free_moment)} / "
        f"{_signed(right.free_moment)} N m | {_g(left.push_force)} / {_g(right.push_force)} N | "
        f"{_g(left.normal_force[2])} / {_g(right.normal_force[2])} N |"
    )
    steady = "\n".join(
        [
            "| | free moment | push | castor load (at rest) |",
            "|---|---|---|---|",
            row(
                "vertical axis, straight",
                straight_v,
                load=pushed,
                moment_note=f" (the push, {_g(straight_v.push_force)} N at {y_h:.2f} m, turns the chair left)",
            ),
            row(f"designed cant {_g(cant)} rad, straight", straight, load=pushed),
            row("the same, uphill 2 %", _steady(designed, grade=0.02)),
            row("the same, downhill 2 %", _steady(designed, grade=-0.02), push_note=" (the caregiver holds back)"),
            row("the same, cross slope 2 %, right side low", _steady(designed, cross_slope=0.02)),
            turns,
        ]
    )
    effect = push_height_effect(chair)
    heights = effect["handle_height"]
    height = "\n".join(
        [
            "| handle height | " + " | ".join(f"{h:.1f} m" for h in heights) + " |",
            "|---" * (len(heights) + 1) + "|",
            f"| castor load pushed (at rest {_g(rest)} N) | "
            + " | ".join(f"{_g(n)} N" for n in effect["castor_load_pushed"])
            + " |",
            "| cant for zero free moment | "
            + " | ".join(_g(c) for c in effect["zero_moment_cant"][:-1])
            + f" | {_g(effect['zero_moment_cant'][-1])} rad |",
        ]
    )
    return [steady, height]


@functools.cache
def _four_wheel():
    from castorlab import Vehicle, zero_moment_cant
    from castorlab.constants import GRAVITY
    from castorlab.vehicle.chair import Chair
    from castorlab.vehicle.equations import Motion, solve_balance

    chair = Vehicle.preset("conventional-4-wheel")
    one = {
        m: float(zero_moment_cant(chair.replace(mass=m), handle="side-bar", castor_index=0).cant) for m in (50, 90, 160)
    }
    both = float(zero_moment_cant(chair, handle="side-bar").cant)
    canted = chair.with_castor(0, cant=one[90])

    def castor_loads(swivel):
        motion = Motion(
            speed=0.0,
            yaw_rate=0.0,
            gravity=(0.0, 0.0, -GRAVITY),
            handle=(0.0, 0.0, 0.0),
            push_direction=0.0,
            push_vertical=0.0,
            swivel=(swivel, 0.0),
            swivel_rate=None,
            slip=None,
            rolling_sign=np.sign,
        )
        normal = solve_balance(Chair.of(canted), motion, forward_acceleration=0.0, yaw_acceleration=0.0).normal
        return float(normal[2]), float(normal[3])

    return one, both, canted.castors[0].castor.height_range(), castor_loads(np.pi / 2), castor_loads(0.0)


@functools.cache
def _startups():
    """The start-ups of docs/startup.md and docs/vehicle.md: vertical axis, cant only, start-up-aware design."""
    from castorlab.vehicle.startup import StartUp, run_startups
    from castorlab.vehicle.startup_design import startup_design

    chair, vertical, cant_only, _cant = _poc()
    design = startup_design(chair)
    vehicles = (vertical, cant_only, design.designed)
    return dict(
        design=design,
        vehicles=vehicles,
        uncorrected=run_startups(vehicles),
        with_trail=startup_design(chair, variables=("rake", "bank", "trail")),
        held=run_startups(vehicles, StartUp(caregiver="holds-heading")),
        worst=run_startups(vehicles, StartUp(start="worst")),
        trailing=run_startups(cant_only, StartUp(start=0.0))[0],
    )


def vehicle_claims() -> list[str]:
    from castorlab import linearize, simulate, zero_moment_cant
    from castorlab.constants import GRAVITY
    from castorlab.vehicle.tipping import tipping_limits

    chair, _vertical, designed, cant = _poc()
    rest, pushed = float(_steady(chair, speed=0.0).normal_force[2]), float(_steady(chair).normal_force[2])
    masses = {
        f"{float(zero_moment_cant(chair.replace(mass=m), handle='side-bar').cant):.8f}" for m in (40, 54, 120, 200)
    }
    assert len(masses) == 1, masses
    one, both, height, turned, trailing = _four_wheel()
    four = {f"{c:.8f}" for c in one.values()}
    assert len(four) == 1, four
    assert abs(abs(_deg(height.max_swivel)) - 90.0) < 1.0  # "highest at a quarter turn"
    limits, at_design = tipping_limits(chair, handle="side-bar"), tipping_limits(designed, handle="side-bar")
    grade, cross, push = np.degrees(limits.grade), np.degrees(limits.cross_slope), limits.push_force
    slow, fast = (
        sorted(linearize(designed).eigenvalues, key=lambda e: -e.real)[0],
        min(linearize(designed).eigenvalues, key=lambda e: e.real),
    )
    from castorlab import Maneuver
    from castorlab.vehicle.population import read_population
    from castorlab.vehicle.robust_design import robust_design

    com = chair.center_of_mass
    axle, loads = chair.rear_axle, _steady(designed).normal_force
    rear_pitch = axle.rolling_resistance * float(loads[0] + loads[1]) * axle.wheel_radius
    at_walk = max(linearize(designed, Maneuver(speed=0.3)).eigenvalues, key=lambda e: e.real)
    robust = robust_design(chair, read_population(ROOT / "examples" / "population.toml"))
    runs = _startups()
    start = runs["uncorrected"][1].trajectory
    run = simulate(designed, handle="side-bar", duration=60.0)
    settled = _deg(abs(run.heading[-1] - run.heading[np.searchsorted(run.time, 20.0)]))
    front = float(_steady(designed, speed=0.0).normal_force[2]) / (float(chair.mass) * GRAVITY)
    return [
        f"pitches forward onto its castor: {_g(pushed)} N instead of the {_g(rest)} N a scale shows at rest, "
        f"+{(pushed / rest - 1) * 100:.0f} %",
        f"For masses 40, 54, 120 and 200 kg the designed cant is {masses.pop()} rad to all printed digits",
        f"({four.pop()} rad for 50, 90 and 160 kg on the `conventional-4-wheel`, one castor canted; both castors "
        f"together need {both:.4f} rad)",
        f"({height.peak_to_peak * 1e3:.1f} mm peak to peak at cant {one[90]:.3f} rad, highest at a quarter turn)",
        f"At rest with the canted castor turned a quarter, it carries {turned[0]:.0f} N and the other {turned[1]:.0f} N "
        f"instead of {trailing[0]:.0f} N and {trailing[1]:.0f} N trailing",
        f"(center of mass {com[0] * 100:.1f} cm ahead of the axle, {com[2] * 100:.0f} cm up)",
        f"downhill grade of about {abs(grade[0]):.0f} degrees",
        f"grades from {grade[0]:.1f} degrees (held back downhill, the castor lifts) to {grade[1]:+.0f} degrees, cross "
        f"slopes within about +-{min(abs(cross)):.0f} degrees, a push from {push[0]:.0f} N (braking at the handle "
        f"lifts the castor) to {push[1]:+.0f} N",
        f"at the designed cant of {cant:.4f} rad, shows {np.degrees(at_design.grade[1]):+.1f} degrees and "
        f"{at_design.push_force[1]:+.0f} N",
        f"{slow.real:.2f} +- {abs(slow.imag):.2f}i and {fast.real:.1f} 1/s: stable",
        f"the front carries only {front * 100:.0f} % of the weight at rest",
        f"swings the chair round (about {round(_deg(runs['uncorrected'][1].metrics.heading_excursion), -2):.0f} degrees)",
        f"({settled:.1g} degrees from 20 s to 60 s)",
        f"the cant-only chair still swings {_deg(runs['trailing'].metrics.heading_excursion):.0f} degrees",
        f"(up to {_g(start.push_force.max(), 2)} N while the speed ramps up)",
        f"pitches the chair back by about {rear_pitch:.1f} N m",
        f"the published pull of the test condition (cant 0.1 at the side bar): {_g(_steady(chair).push_force)} N",
        f"({_g(_steady(designed, grade=0.02).normal_force[2])} N on a 2 % grade, not less)",
        f"the castor unloads ({_g(_steady(designed, grade=-0.02).normal_force[2])} N)",
        f"(free moment -/+{_g(abs(_steady(designed, grade=0.02).free_moment))} N m on a 2 % grade)",
        f"(the slowest mode of the canted chair is a damped oscillation of yaw and swivel, {at_walk.real:.2f} +- "
        f"{abs(at_walk.imag):.2f}i at 0.3 m/s)",
        f"(`free_moment_held`, {_g(abs(_steady(_vertical).free_moment))} N m for the vertical axis",
        f"needs more cant than the nominal design ({robust.cant:.3f} against {robust.nominal_cant:.3f} rad)",
        f"castor carries up to {start.normal_force[start.time <= 1.0, 2].max():.0f} N in the first second, against "
        f"{_g(_steady(designed).normal_force[2])} N pushing steadily and {_g(rest)} N at rest",
    ]


def startup_tables() -> list[str]:
    runs = _startups()
    design, vehicles = runs["design"], runs["vehicles"]
    castors = [v.castors[0].castor for v in vehicles]
    unc, held, worst = runs["uncorrected"], runs["held"], runs["worst"]

    def cells(values):
        return " | ".join(values)

    def trails(m):
        return (
            "never" if not np.isfinite(m.trailing_distance) else f"{m.trailing_distance:.1f} m, {m.trailing_time:.1f} s"
        )

    heights = [c.height_range() for c in castors]
    limit = " (the limit)" if "max_height_change" in design.binding else ""
    turns = [(_steady(v, turn_radius=2.0).free_moment, _steady(v, turn_radius=-2.0).free_moment) for v in vehicles[1:]]
    rows = [
        "| | vertical axis | cant only | start-up-aware |",
        "|---|---|---|---|",
        "| cant / rake / bank | 0 / 0 / 0 | "
        + cells(
            f"{_g(c.cant)} / {_g(c.rake) if c.rake else 0} / {_g(c.bank) if c.bank else 0} rad" for c in castors[1:]
        )
        + " |",
        "| rest orientation | (any) | " + cells(f"{_deg(h.neutral_swivel):.0f} deg" for h in heights[1:]) + " |",
        "| D rises and falls | 0 | "
        + f"{heights[1].peak_to_peak * 1e3:.1f} mm | {heights[2].peak_to_peak * 1e3:.1f} mm"
        + limit
        + " |",
        "| swing in 8 m, uncorrected | "
        + cells(
            [f"{_deg(unc[0].metrics.heading_excursion):.0f} deg (circles)"]
            + [f"{_deg(r.metrics.heading_excursion):.0f} deg" for r in unc[1:]]
        )
        + " |",
        "| trails after | " + cells(trails(r.metrics) for r in unc) + " |",
        "| extra work, uncorrected | " + cells(f"{_g(r.metrics.extra_work, 2)} J" for r in unc) + " |",
        "| peak free moment holding the heading | "
        + cells(f"{_g(r.metrics.peak_free_moment)} N m" for r in held)
        + " |",
        "| free-moment impulse holding the heading | "
        + cells(f"{_g(r.metrics.free_moment_impulse)} N m s" for r in held)
        + " |",
        "| worst start (of 13), uncorrected swing | "
        + cells(f"{_deg(r.metrics.heading_excursion):.0f} deg" for r in worst)
        + " |",
        "| free moment in a 2 m turn, left / right | | "
        + cells(f"{_signed(a)} / {_signed(b)} N m" for a, b in turns)
        + " |",
    ]
    return ["\n".join(rows)]


def startup_claims() -> list[str]:
    runs = _startups()
    unc = runs["uncorrected"]
    cant_only = runs["vehicles"][1].castors[0].castor.height_range().peak_to_peak * 1e3
    from castorlab import zero_moment_cant

    chair = _poc()[0]
    raked_cant = float(zero_moment_cant(chair.with_castor(0, rake=0.1, bank=-0.3), handle="side-bar").cant)
    start = unc[1].trajectory
    peak = float(start.normal_force[start.time <= 1.0, 2].max())
    scaled = ", ".join(f"{_g(cant_only / abs(np.sin(np.radians(a))), 2)} mm at {a} deg" for a in (-90, -45, -30, -10))
    return [
        f"swings round by **{_deg(unc[1].metrics.heading_excursion):.0f} deg** in the first 8 m",
        f"the vertical axis never stops turning ({_deg(unc[0].metrics.heading_excursion):.0f} deg in 8 m, and on)",
        f"Started trailing, the cant-only chair still swings {_deg(runs['trailing'].metrics.heading_excursion):.0f} deg",
        scaled + " for the reference castor",
        "> " + runs["design"].explanation,
        "> " + runs["with_trail"].explanation,
        f"force with little cant (rake 0.1, bank -0.3: cant {_g(raked_cant, 2)} rad)",
        f"(up to {peak:.0f} N on this chair, against {_g(_steady(runs['vehicles'][1]).normal_force[2], 2)} N pushing "
        "steadily)",
    ]


def data_format_claims() -> list[str]:
    """What the analyses of the shipped example datasets give (examples/data)."""
    from castorlab.constants import GRAVITY
    from castorlab.trials.analysis import analyze, analyze_rig, analyze_wheelchair
    from castorlab.trials.examples import RIG_TRUTH
    from castorlab.trials.io import read_dataset

    data = ROOT / "examples" / "data"
    fit = analyze(read_dataset(data / "kick-test")).fit
    rig = analyze_rig(read_dataset(data / "rig"))
    pull = analyze_wheelchair(read_dataset(data / "wheelchair")).pull_force_test
    return [
        f"fits {fit.cornering_coefficient:.2f} /rad, {fit.relaxation_length * 1e3:.1f} mm and "
        f"{_g(fit.swivel_damping)} N m s/rad",
        f"the castor weight ({rig.castor_weight:.1f} N against {RIG_TRUTH['castor_mass'] * GRAVITY:.2f} N)",
        f"happens to give p = {pull['p']:.3f} for the pull force (means {pull['mean_0']:.3f} and "
        f"{pull['mean_1']:.3f} N)",
    ]


@functools.cache
def _chair_shimmy():
    """docs/shimmy.md's whole-chair table: towed castor and whole chair, vertical and canted, with and
    without the castor's estimated mass, on the solid-castor tire with an 80 mm relaxation length."""
    import dataclasses

    from castorlab import Tire
    from castorlab.castor.design import PRESET_MASSES
    from castorlab.castor.mass import CastorMass
    from castorlab.castor.shimmy import towed_castor_stability
    from castorlab.roots import find_root
    from castorlab.vehicle.shimmy import chair_shimmy
    from castorlab.vehicle.simulate import Caregiver

    chair = _poc()[0]
    tire = Tire.preset("solid-castor").replace(relaxation_length=0.08)
    mass = CastorMass(**PRESET_MASSES["reference-treadmill"][0])
    load = float(_steady(chair).normal_force[2])
    speeds = np.linspace(0.8, 1.6, 81)
    rows = []
    for massive in (False, True):
        for cant in (0.0, 0.1):
            vehicle = chair.with_castor(0, cant=cant)
            castor = vehicle.castors[0].castor.replace(mass=mass) if massive else vehicle.castors[0].castor
            vehicle = vehicle.replace(castors=(dataclasses.replace(vehicle.castors[0], castor=castor),))
            inertia = None if massive else 0.0025

            def towed_real(speed, castor=castor, inertia=inertia):
                return towed_castor_stability(
                    castor, speed, normal_force=load, tire=tire, swivel_inertia=inertia, swivel_damping=0.02
                ).max_real

            scan = np.asarray(towed_real(speeds))
            k = int(np.argmax(scan > 0))
            towed = float(find_root(towed_real, speeds[k - 1], speeds[k], xtol=1e-9))
            options = dict(tire=tire, swivel_inertia=inertia, swivel_damping=0.02)
            (critical,) = chair_shimmy(vehicle, speeds, **options).critical_speeds
            held = chair_shimmy(
                vehicle, speeds, caregiver=Caregiver(heading_gain=5.0, heading_damping=2.0), **options
            ).critical_speeds[0]
            frequency = chair_shimmy(vehicle, [critical], **options).shimmy_frequency[0]
            rows.append(
                dict(
                    cant=cant,
                    massive=massive,
                    towed=towed,
                    chair=float(critical),
                    held=float(held),
                    frequency=float(frequency),
                )
            )
    return rows, load


def shimmy_tables() -> list[str]:
    rows, _load = _chair_shimmy()
    lines = ["| castor | towed castor shimmies from | whole chair shimmies from |", "|---|---|---|"]
    for row in rows:
        name = ("vertical axis" if row["cant"] == 0 else f"cant {row['cant']:g} rad") + (
            ", estimated mass" if row["massive"] else ""
        )
        closed = " (the closed form)" if row["cant"] == 0 and not row["massive"] else ""
        lines.append(f"| {name} | {row['towed']:.3f} m/s{closed} | {row['chair']:.3f} m/s |")
    return ["\n".join(lines)]


def shimmy_claims() -> list[str]:
    """The numbers of docs/shimmy.md's prose (its quoted sentences are checked in tests/study/test_shimmy.py)."""
    from dataclasses import replace

    from castorlab import Castor, zero_moment_cant

    chair, _vertical, _designed, cant = _poc()
    mount = chair.castors[0]
    heavy = chair.replace(
        castors=(
            replace(mount, castor=Castor.preset("reference-treadmill", with_mass=True).replace(cant=mount.castor.cant)),
        )
    )
    mass = heavy.castors[0].castor.mass
    heavy_cant = float(zero_moment_cant(heavy, handle="side-bar").cant)
    rows, load = _chair_shimmy()
    held = max(abs(r["held"] - r["chair"]) for r in rows)
    frequencies = [r["frequency"] for r in rows]
    raised = [100 * (r["chair"] / r["towed"] - 1) for r in rows]
    vertical, canted, vertical_mass, _canted_mass = rows
    return [
        f"estimated {mass.fork_mass + mass.wheel_mass:.2f} kg castor, the cant for zero free moment rises from "
        f"{cant:.4f} to **{heavy_cant:.4f} rad**",
        f"0.0025 kg m^2, castor load {_g(load)} N):",
        f"changes these by less than {np.ceil(held * 1000) / 1000:.3f} m/s",
        f"The frequency is {min(frequencies):.1f} to {max(frequencies):.1f} Hz",
        f"raises the critical speed by {min(raised):.0f} to {max(raised):.0f} %",
        f"Cant lowers the boundary a little (about {100 * (1 - canted['chair'] / vertical['chair']):.0f} %)",
        f"shimmies about {100 * (1 - vertical_mass['chair'] / vertical['chair']):.0f} % earlier",
    ]


def wedge_claims() -> list[str]:
    from castorlab.castor.wedge import wedge, wedge_rotation
    from castorlab.errors import ParameterError

    theta = float(wedge(0.1, 0.1).wedge_angle)
    with pytest.raises(ParameterError, match=r"need a wedge angle of (\d\.\d+)") as refused:
        wedge_rotation(0.1, cant=0.2, rake=0.05)
    needed = float(re.search(r"need a wedge angle of (\d\.\d+)", str(refused.value)).group(1))
    return [
        f"(`theta = {theta:.6f}` rad for cant = rake = 0.1, not {np.hypot(0.1, 0.1):.6f})",
        f"needs a wedge angle of {_g(needed)} rad",
    ]


def wedge_tables() -> list[str]:
    from castorlab.castor.wedge import wedge

    made = wedge(0.1)

    def angle(x):
        return "0" if abs(x) < 1e-12 else _g(x).rstrip("0").rstrip(".") if abs(abs(x) - 0.1) < 1e-12 else _g(x)

    rows = ["| turn alpha | cant [rad] | rake [rad] | thick side |", "|---:|---:|---:|---:|"]
    for turn in (0, 30, 45, 60, 90, 180):
        w = made.rotated(np.radians(turn))
        rows.append(f"| {turn}° | {angle(w.cant)} | {angle(w.rake)} | {_deg(w.thick_side):.0f}° |")
    return ["\n".join(rows)]


CLAIMS = {
    "theory.md": theory_claims,
    "vehicle.md": vehicle_claims,
    "startup.md": startup_claims,
    "wedge.md": wedge_claims,
    "shimmy.md": shimmy_claims,
    "data-format.md": data_format_claims,
}
TABLES = {
    "theory.md": theory_tables,
    "vehicle.md": vehicle_tables,
    "startup.md": startup_tables,
    "wedge.md": wedge_tables,
    "shimmy.md": shimmy_tables,
}


def _flat(text: str) -> str:
    """Whitespace collapsed and a block quote's line marks dropped, so that wrapping a line changes nothing."""
    return " ".join(re.sub(r"^> ", "", text, flags=re.M).split())


@pytest.mark.slow
@pytest.mark.parametrize("page", sorted(CLAIMS), ids=sorted(CLAIMS))
def test_the_numbers_in_the_text_are_the_codes(page):
    text = _flat((ROOT / "docs" / page).read_text())
    for fragment in CLAIMS[page]():
        assert _flat(fragment) in text, f"docs/{page} does not say, as the code computes it:\n{fragment}"


@pytest.mark.slow
@pytest.mark.parametrize("page", sorted(TABLES), ids=sorted(TABLES))
def test_the_tables_are_the_codes(page):
    text = (ROOT / "docs" / page).read_text()
    for table in TABLES[page]():
        assert table in text, f"docs/{page} does not hold this table, as the code writes it:\n{table}"


if __name__ == "__main__":  # print what the pages must say, to paste after a change of the physics
    for name in sorted(CLAIMS):
        print(f"# ---- docs/{name}")
        for item in TABLES.get(name, lambda: [])() + CLAIMS[name]():
            print(item, end="\n\n")
