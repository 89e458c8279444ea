"""``castorlab stability``: is straight running stable? Eigenvalues against speed and cant.

Two answers, each in its own column: whether straight running is stable (disturbances die out
while the caregiver holds the speed and adds the steady twist that straight running needs), and
whether the chair runs straight with no twist at all. A vertical-axis chair pushed from the side
is stable in the first sense and still circles without the caregiver's twist.
"""

from __future__ import annotations

from ._options import CANT_SIGN, add_format_argument, add_vehicle_arguments

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    """Add the options of ``castorlab stability`` to its subparser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    add_vehicle_arguments(parser)
    parser.add_argument(
        "--speeds",
        default="0.2:2:0.2",
        metavar="A:B:STEP",
        help="forward speeds (default 0.2:2:0.2 m/s; units allowed, e.g. 1:7:1km/h)",
    )
    parser.add_argument(
        "--cants",
        default=None,
        metavar="LIST",
        help="cants of the chosen castor (default: vertical and the cant designed for the handle); "
        f"{CANT_SIGN} (write --cants=-5,0,5deg)",
    )
    add_format_argument(parser)


#: N m: a steady free moment below this holds the heading with no twist of the caregiver's hands
TWIST_FREE = 1e-6
#: what the stability answer is about, in the output's header (it is not whether the chair keeps its heading)
ANSWER = (
    "straight_running: do disturbances of straight running die out (linearized; the caregiver holds the "
    "speed and adds the steady twist free_moment_held, without heading feedback); without_twist: whether the "
    "chair also runs straight when the caregiver adds no twist (else it turns, e.g. circles, whatever its "
    "stability)"
)


def run(args) -> int:
    """Run ``castorlab stability``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.

    Returns
    -------
    int
        Exit status, 0 on success (a user's error raises :class:`~castorlab.errors.CastorlabError`,
        which :func:`castorlab.cli.main` turns into one line and status 2).
    """
    import numpy as np

    from castorlab.study.answer import NoDesignError, answer_for, design_answer
    from castorlab.vehicle.maneuver import Maneuver
    from castorlab.vehicle.stability import stability_map
    from castorlab.vehicle.steady import steady_state

    from ._options import chair_meta, start_chair_command
    from ._output import write_rows
    from ._units import TILT

    units, chair = start_chair_command(args, "stability")
    speeds = np.atleast_1d(
        units.read(args.speeds, "speed", "--speeds", sweep=True, default="0.2:2:0.2", column="speed")
    )
    if args.cants is None:
        try:
            cants = np.array([0.0, design_answer(chair).cant])
        except NoDesignError:  # no design at this handle: the vertical axis alone
            cants = np.array([0.0])
    else:
        cants = np.atleast_1d(units.read(args.cants, "angle", "--cants", sweep=True, plausible=TILT, column="cant"))
    result = stability_map(chair.vehicle, speeds, cants, handle=chair.handle, castor_index=chair.castor_index)
    rows: dict[str, list] = {
        "cant": [],
        "speed": [],
        "max_real_part": [],
        "straight_running": [],
        "free_moment_held": [],
        "without_twist": [],
        "eigenvalues": [],
    }
    for i, cant in enumerate(result.cant):
        held = steady_state(
            answer_for(chair, float(cant)).designed, Maneuver(speed=result.speed), handle=chair.handle
        ).free_moment
        for j, speed in enumerate(result.speed):
            rows["cant"].append(float(cant))
            rows["speed"].append(float(speed))
            rows["max_real_part"].append(float(result.max_real[i, j]))
            rows["straight_running"].append("stable" if result.max_real[i, j] < 0 else "UNSTABLE")
            rows["free_moment_held"].append(float(held[j]))
            rows["without_twist"].append("runs straight" if abs(held[j]) < TWIST_FREE else "turns")
            rows["eigenvalues"].append(" ".join(f"{z.real:.4g}{z.imag:+.4g}j" for z in result.eigenvalues[i, j]))
    kinds = {
        "cant": "angle",
        "speed": "speed",
        "max_real_part": "1/s",
        "straight_running": "",
        "free_moment_held": "moment",
        "without_twist": "",
        "eigenvalues": "1/s",
    }
    meta = {
        **chair_meta(args, chair),
        "model": "linearized about straight running, caregiver holds the speed, no heading feedback",
        "answer": ANSWER,
    }
    from castorlab.vehicle.modes import describe_modes

    for cant, modes in zip(result.cant, result.unstable_modes):  # every growing mode, with its speed range
        meta[f"unstable_modes at cant {units.quantity(float(cant), 'angle', 'cant')}"] = describe_modes(modes)
    data, shown = units.show(rows, kinds)
    write_rows(args.out, args.format, data, shown, meta, keys=2)
    return 0
