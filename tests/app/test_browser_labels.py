"""The 3D castor's labels do not cover each other (the force's "F_C 60.3 N" sat on the axis label b3)."""

from __future__ import annotations

import time


def _wait(page, script, timeout=30.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if page.evaluate(script):
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {script}")


def test_no_label_of_the_castor_picture_overlaps_another(app, browser):
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    try:
        page.goto(app.url)
        _wait(page, "window.castorlab && window.castorlab.rendered.castor >= 1")
        boxes = page.evaluate("""() => Array.from(document.querySelectorAll('#castor3d text')).map((t) => {
            const b = t.getBBox(); return [t.textContent, b.x, b.y, b.x + b.width, b.y + b.height]; })""")
    finally:
        page.close()
    assert any(label.startswith("F_C ") for label, *_ in boxes) and any(label == "b3" for label, *_ in boxes)
    for i, (a, ax0, ay0, ax1, ay1) in enumerate(boxes):
        for b, bx0, by0, bx1, by1 in boxes[i + 1 :]:
            apart = ax1 <= bx0 or bx1 <= ax0 or ay1 <= by0 or by1 <= ay0
            assert apart, f"{a!r} overlaps {b!r}"
        assert ax0 >= 0 and ay0 >= 0 and ax1 <= 440 and ay1 <= 360, f"{a!r} is cut off"
