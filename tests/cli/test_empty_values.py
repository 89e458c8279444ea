"""An option given an empty value is refused, naming it (it used to take its default without a word)."""

import pytest


@pytest.mark.parametrize(
    "argv, option",
    [
        (["design", "--population", ""], "--population"),
        (["design", "--population", "examples/population.toml", "--threshold", ""], "--threshold"),
        (
            ["design", "--population", "examples/population.toml", "--statistic", "quantile", "--quantile", " "],
            "--quantile",
        ),
        (["forces", "--cant", ""], "--cant"),
    ],
)
def test_an_empty_option_value_is_one_line_naming_the_option(cli, argv, option):
    status, _out, err = cli(*argv)
    lines = err.strip().splitlines()
    assert status == 2 and len(lines) == 1, err
    assert lines[0] == f"castorlab {argv[0]}: error: {option} is empty; give a value or leave the option out"
