"""Bolt patterns: the text forms, positions and clear errors (no CAD kernel needed)."""

import math

import numpy as np
import pytest

from castorlab.cad.patterns import METRIC_BOLTS, BoltPattern, parse_pattern
from castorlab.errors import ParameterError, ParameterTypeError


def test_rectangle_positions_and_defaults():
    pattern = parse_pattern("4x M8 on 80x60mm")
    assert (pattern.count, pattern.bolt, pattern.layout, pattern.size) == (4, "M8", "rectangle", (0.08, 0.06))
    np.testing.assert_allclose(pattern.positions(), [[0.04, 0.03], [-0.04, 0.03], [-0.04, -0.03], [0.04, -0.03]])
    assert pattern.clearance == 9e-3 and pattern.counterbore_diameter == 15e-3
    assert pattern.counterbore_depth == pytest.approx(8.5e-3)
    assert parse_pattern(pattern.text) == pattern
    assert parse_pattern("4 x m8 on 8cm x 6cm").size == pytest.approx((0.08, 0.06))
    assert parse_pattern("4x M8 on 3x2in").size == pytest.approx((0.0762, 0.0508))


def test_circle_positions_turn_and_options():
    pattern = parse_pattern("3x M6 on 70mm circle", counterbore_depth=0.0)
    assert not pattern.has_counterbore
    points = pattern.positions()
    np.testing.assert_allclose(np.hypot(*points.T), 0.035)
    np.testing.assert_allclose(np.degrees(np.arctan2(points[:, 1], points[:, 0])), [0, 120, -120], atol=1e-12)
    turned = pattern.turned(math.pi / 2).positions()
    np.testing.assert_allclose(turned[0], [0, 0.035], atol=1e-15)
    assert parse_pattern("6x M5 on 50mm bolt circle").count == 6


@pytest.mark.parametrize(
    "text, message",
    [
        ("4x M8 on 80x60", "write the unit of the sizes"),
        ("4 M8 on 80x60mm", "cannot read this bolt pattern; allowed forms: '4x M8 on 80x60mm'"),
        ("4x M9 on 80x60mm", "unknown bolt size 'M9'; allowed: M3, M4"),
        ("3x M8 on 80x60mm", "a rectangle has 4 holes, not 3"),
        ("1x M8 on 80mm circle", "a bolt circle needs 2 or more holes"),
        ("4x M8 on 80mm square", "cannot read the layout '80mm square'"),
        ("4x M8 on 80x60furlong", "unknown or wrong unit 'furlong'"),
    ],
)
def test_bad_text_names_value_and_forms(text, message):
    with pytest.raises(ParameterError) as info:
        parse_pattern(text, "--plate")
    assert str(info.value).startswith(f"--plate = {text!r}: ")
    assert message in str(info.value)


def test_bad_options():
    with pytest.raises(ParameterTypeError):
        parse_pattern(42)
    with pytest.raises(ParameterError, match="counterbore_diameter .* larger than the clearance"):
        parse_pattern("4x M8 on 80x60mm", counterbore_diameter=8e-3)
    with pytest.raises(ParameterError, match="size = 0.0 is not allowed"):
        BoltPattern(4, "M8", "rectangle", (0.0, 0.06))
    assert set(METRIC_BOLTS) >= {"M4", "M6", "M8", "M10"}


def test_absurd_patterns_are_refused_before_any_cad_work():
    # a hostile tester's finds: 1e11 holes asked for 745 GiB, a 1e308 counterbore overflowed OpenCascade
    from castorlab.errors import ParameterError

    with pytest.raises(ParameterError, match="at most 64 holes"):
        parse_pattern("99999999999x M6 on 70mm circle", "--plate")
    with pytest.raises(ParameterError, match="counterbore_depth = 1e\\+308 m is not allowed; at most 1.0 m"):
        BoltPattern(4, "M6", "circle", (0.07,), counterbore_depth=1e308)
