"""The app warms its views behind a listening socket: it answers at once, and the views' first calls are made."""

import subprocess
import sys
import textwrap

#: in a fresh interpreter (the views' first calls are once per process): the warm-up is held until the
#: server has answered a request, so the server cannot have waited for it
SCRIPT = textwrap.dedent("""
    import sys, threading, urllib.request
    from castorlab.app import api, server, warm

    hold, held = threading.Event(), threading.Event()
    (spec, _), *views = warm._CALLS

    def held_spec():
        held.set()
        assert hold.wait(20)
        return spec()

    warm._CALLS = ((held_spec, None), *views)
    app = server.make_server("127.0.0.1", 0)
    threading.Thread(target=app.serve_forever, daemon=True).start()
    assert held.wait(20), "no warm-up started"
    with urllib.request.urlopen(app.url, timeout=30) as response:
        assert response.status == 200
    warming = [t for t in threading.enumerate() if t.name == "castorlab-warm-up"]
    assert len(warming) == 1 and warming[0].is_alive() and not warm._DONE.is_set()
    assert "castorlab.vehicle.population" not in sys.modules
    hold.set()
    warming[0].join(120)
    assert warm._DONE.is_set()
    for name in ("castorlab.castor.cosine", "castorlab.vehicle.cant_design", "castorlab.castor.shimmy",
                 "castorlab.vehicle.population", "castorlab.report.population_figure"):
        assert name in sys.modules, name
    assert warm.warm_up() is False   # once per process: a second server does not warm again
    app.close()
    print("ok")
""")


def test_the_server_answers_while_it_warms_the_views():
    result = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr


def test_a_failing_view_does_not_stop_the_warm_up(monkeypatch):
    from castorlab.app import warm

    called = []

    def broken(query):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(warm, "_DONE", type(warm._DONE)())
    monkeypatch.setattr(warm, "_CALLS", ((broken, {}), (called.append, {"a": "1"})))
    assert warm.warm_up() is True and called == [{"a": "1"}]
    assert warm.warm_up() is False


def test_the_warm_up_calls_the_views_the_page_asks_for_first():
    from castorlab.app import api, warm

    assert [view for view, _ in warm._CALLS] == [
        api.inputs_spec,
        api.castor_view,
        api.chair_view,
        api.margin_view,
        api.chair_chart,
        api.shimmy_view,
    ]
