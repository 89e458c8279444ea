"""A warning about a bare number and a later error make one line on a pipe, not two: the error
line is the one line a script reads."""


def test_an_implausible_bare_number_and_the_error_it_causes_are_one_line(cli):
    status, _out, err = cli("simulate", "--duration=1s", "--cant=1.5")
    lines = err.strip().splitlines()
    assert status == 2 and len(lines) == 1, err
    assert lines[0].startswith("castorlab simulate: error:") and "warning: --cant 1.5" in lines[0]


def test_a_warning_still_reaches_the_user_when_the_run_succeeds(cli):
    status, _out, err = cli("forces", "--wheel-radius", "95")
    assert status == 0 and "did you mean 95mm?" in err
