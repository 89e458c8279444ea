"""The report's summary rows in the page's words: large values written out, a transient's tail below its floor,
and the note on that tail only where the row is one."""

import pytest


def test_large_values_are_written_out_not_in_exponent_notation():
    from castorlab.report.html import value_text

    assert value_text(38.2, "rad") == "2190 deg (38.2 rad)"
    assert value_text(12346.0, "N") == "12350 N"


def test_a_row_floor_shows_a_transient_tail_as_below_it():
    from castorlab.report.html import value_text

    assert value_text(8.9e-08, "N m", 1e-6) == "< 1e-06 N m"
    assert value_text(-8.9e-08, "N m", 1e-6) == "< 1e-06 N m"
    assert value_text(0.0, "N m", 1e-6) == "0 N m" and value_text(1.82, "N m", 1e-6) == "1.82 N m"
    assert value_text(8.9e-08, "N m") == "8.9e-08 N m"  # no floor: the number


def test_the_held_heading_note_speaks_of_a_tail_only_below_the_floor():
    """The row once said "(below 1e-6 N m ...)" beside 0.0003656 N m (a chair whose held heading needs a twist)."""
    from castorlab.report.trajectory_figure import HELD_FLOOR, _held_row

    tail = _held_row(9e-8, 1.8)
    assert "below 1e-06 N m" in tail.how and tail.floor == HELD_FLOOR
    real = _held_row(0.0003656, 1.8)
    assert "below" not in real.how and real.value == 0.0003656 and real.vertical == 1.8
    assert "below" not in _held_row(-0.0003656, 1.8).how


@pytest.mark.slow
def test_held_heading_row_shows_below_the_floor_not_its_digits():
    """The RMS free moment of the held heading at the designed cant is the tail of the start-up swing
    (about 9e-8 N m, unchanged by 100x tighter tolerances): the page shows '< 1e-06 N m', summary.csv the value."""
    import castorlab
    from castorlab.report import figures
    from castorlab.report.data import report_context
    from castorlab.report.html import _row

    context = report_context(None, castorlab.Vehicle.preset("proof-of-concept-3-wheel"))
    rows = {row.quantity: row for row in figures.TRAJECTORIES.compute(context).rows}
    row = rows["RMS free moment after 20 s, caregiver holds the heading"]
    assert 0 < row.value < 1e-6 and row.vertical > 1.0
    cell = _row(row)
    assert "&lt; 1e-06 N m" in cell and "e-08 N m" not in cell and f"data-value='{row.value!r}'" in cell
