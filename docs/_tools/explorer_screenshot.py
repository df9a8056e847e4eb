"""Write ``docs/_static/explorer-jupyterlab.png``: the explorer in a real JupyterLab.

    python docs/_tools/explorer_screenshot.py     # needs the notebook extra and Chromium

Starts JupyterLab (no token, a free local port) on a temporary notebook that calls
``ayd_ss.explore()``, opens it in headless Chromium (the DevTools client of
``tests/test_browser.py``), runs the cells with Shift+Enter as a user would, and saves
a screenshot of the page. JupyterLab and the browser are stopped at the end.
"""

from __future__ import annotations

import base64
import os
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "_static" / "explorer-jupyterlab.png"
sys.path.insert(0, str(ROOT))

from tests.test_browser import Browser, _chromium  # noqa: E402

CELLS = [
    "from ayd_ss.explorer import explore\n\nex = explore()  # sliders and selectors: move one\nex",
    "ex.speed.value = 250.0  # the same from Python: the widgets above update\n"
    "ex.results.index.values",
]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main() -> None:
    import nbformat

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        nb = nbformat.v4.new_notebook()
        nb.cells = [nbformat.v4.new_code_cell(c) for c in CELLS]
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                     "language": "python"}
        nbformat.write(nb, tmp / "explore.ipynb")
        port = _free_port()
        env = dict(os.environ, PYTHONPATH=str(ROOT), OPENBLAS_NUM_THREADS="1")
        lab = subprocess.Popen(
            [sys.executable, "-m", "jupyter", "lab", "--allow-root", "--no-browser",
             f"--port={port}", "--ServerApp.token=", "--ServerApp.password=",
             f"--ServerApp.root_dir={tmp}"],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        profile = tmp / "chromium"
        profile.mkdir()
        browser = None
        try:
            url = f"http://127.0.0.1:{port}/lab/tree/explore.ipynb"
            for _ in range(120):
                try:
                    urllib.request.urlopen(f"http://127.0.0.1:{port}/lab", timeout=2)
                    break
                except OSError:
                    time.sleep(1)
            browser = Browser(_chromium(), profile)
            browser.call("Emulation.setDeviceMetricsOverride", width=1400, height=1150,
                         deviceScaleFactor=1, mobile=False)
            browser.open(url, timeout=120, quiet=3)
            status = "document.querySelector('.jp-Notebook-ExecutionIndicator')" \
                     "?.getAttribute('data-status')"
            for _ in range(120):
                if browser.evaluate(status) == "idle":
                    break
                time.sleep(1)
            x, y = browser.evaluate(
                "(() => {const r = document.querySelector('.jp-Cell .cm-content')"
                ".getBoundingClientRect(); return [r.x + 20, r.y + 8];})()")
            for kind in ("mousePressed", "mouseReleased"):
                browser.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left",
                             clickCount=1)
            for _ in CELLS:  # Shift+Enter runs a cell and moves to the next
                for kind in ("keyDown", "keyUp"):
                    browser.call("Input.dispatchKeyEvent", type=kind, key="Enter",
                                 code="Enter", windowsVirtualKeyCode=13, modifiers=8)
                time.sleep(2)
                for _ in range(120):
                    if browser.evaluate(status) == "idle":
                        break
                    time.sleep(1)
            time.sleep(3)
            browser.evaluate("document.querySelectorAll('.jp-Notification-Toast, "
                             ".Toastify').forEach(e => e.remove())")
            data = browser.call("Page.captureScreenshot", format="png")["data"]
            OUT.write_bytes(base64.b64decode(data))
            print(OUT)
        finally:
            if browser is not None:
                browser.close()
            lab.terminate()
            lab.wait(30)


if __name__ == "__main__":
    main()
