"""The wedge loads only the parts of build123d it uses, and build123d stays whole for everyone else."""

import subprocess
import sys
import textwrap

import pytest

pytest.importorskip("build123d", reason="the CAD checks need build123d (pip install -e '.[test]')")

pytestmark = pytest.mark.slow

#: build the wedge and write it as STL in a fresh interpreter, then use build123d as anyone else would
SCRIPT = textwrap.dedent("""
    import sys
    from castorlab.cad.solid import wedge_model
    wedge_model(0.1, 0.05, plate="4x M8 on 80x60mm").export(sys.argv[1])
    unused = [name for name in ("sklearn", "ezdxf", "svgpathtools", "requests", "build123d.brep_from_stl",
                                "build123d.exporters3d", "build123d.importers") if name in sys.modules]
    print("unused imported:", ",".join(unused))
    import build123d                      # the rest of the process still finds all of build123d
    assert abs(build123d.Box(1, 1, 1).volume - 1.0) < 1e-9 and build123d.__version__
    namespace = {}
    exec("from build123d import *", namespace)
    assert "Box" in namespace and "detect_primitives" in namespace
    assert "build123d.brep_from_stl" in sys.modules
    try:
        build123d.no_such_name
    except AttributeError as error:
        assert "no_such_name" in str(error)
    else:
        raise AssertionError("a missing name of build123d must be an AttributeError")
""")


def test_the_wedge_imports_only_what_it_uses_and_writes_the_same_file(tmp_path):
    partial = tmp_path / "partial.stl"
    result = subprocess.run([sys.executable, "-c", SCRIPT, str(partial)], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "unused imported:"  # none of them
    # in this process the whole of build123d is imported (a package castorlab registered completes on
    # the first name asked for): the wedge uses it as it is, and writes the same file
    import build123d

    from castorlab.cad.solid import wedge_model

    assert build123d.Box and "build123d.brep_from_stl" in sys.modules
    whole = tmp_path / "whole.stl"
    wedge_model(0.1, 0.05, plate="4x M8 on 80x60mm").export(whole)
    assert partial.read_bytes() == whole.read_bytes() and whole.stat().st_size > 100_000
