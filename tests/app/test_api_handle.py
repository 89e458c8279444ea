"""The app pushes a vehicle at the handle the CLI and the report pick (the side bar, else the side-most handle)."""

from castorlab import Vehicle
from castorlab.app.api import chair_from_query
from castorlab.study.rules import push_handle


def test_the_app_picks_the_reports_handle_for_a_vehicle_without_a_side_bar():
    for name in ("shopping-trolley", "rollator", "proof-of-concept-3-wheel"):
        _, handle = chair_from_query({"vehicle": name})[:2]
        assert handle.name == push_handle(Vehicle.preset(name), None), name
