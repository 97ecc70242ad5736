"""Open an HTML report in headless Chromium, as a user would, and say what
went wrong: console errors, broken images, a blank page.

    python tests/browser.py REPORT.html SCREENSHOT.png     (exit 1 on a problem)

A copy of the page gets a small script that logs every image that did not
load (the report itself has no script); Chromium writes console messages to
its log, which we read.  Used by tests/test_html_report.py and by .ci/run.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--no-first-run", "--hide-scrollbars",
                  "--enable-logging=stderr", "--v=0"]

PROBE = """<script>
window.addEventListener("error", (e) => console.error("page error: " + e.message));
window.addEventListener("load", () => {
  for (const img of document.images)
    if (!img.complete || img.naturalWidth === 0) console.error("broken image: " + (img.alt || img.src.slice(0, 60)));
  console.error("pnc-probe: " + document.images.length + " images checked");
});
</script>"""

CONSOLE = re.compile(r'CONSOLE[^\]]*\] "(.*)", source')


def chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")


def check_page(page: Path, screenshot: Path, width: int = 1280, height: int = 2000) -> list[str]:
    """The problems Chromium saw while showing `page`; writes `screenshot`."""
    browser = chromium()
    if browser is None:
        return ["no Chromium on PATH (Debian: apt install chromium)"]
    with tempfile.TemporaryDirectory() as scratch:
        probed = Path(scratch) / page.name
        text = page.read_text(encoding="utf-8")
        probed.write_text(text.replace("</body>", PROBE + "\n</body>"), encoding="utf-8")
        run = subprocess.run([browser, *CHROMIUM_FLAGS, f"--user-data-dir={scratch}/profile",
                              f"--screenshot={screenshot}", f"--window-size={width},{height}", probed.as_uri()],
                             capture_output=True, text=True, timeout=120, env={**os.environ, "LANG": "C.UTF-8"})
    messages = CONSOLE.findall(run.stderr)
    problems = [m for m in messages if not m.startswith("pnc-probe: ")]
    if not any(m.startswith("pnc-probe: ") for m in messages):
        problems.append(f"the page did not finish loading (chromium exit {run.returncode})")
    if not screenshot.exists() or screenshot.stat().st_size < 10_000:
        problems.append("no screenshot, or a blank one")
    return problems


def main(argv: list[str]) -> int:
    page, screenshot = Path(argv[0]), Path(argv[1])
    problems = check_page(page, screenshot)
    for problem in problems:
        print(f"{page}: {problem}", file=sys.stderr)
    if not problems:
        print(f"{page}: no console error, no broken image; screenshot {screenshot}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
