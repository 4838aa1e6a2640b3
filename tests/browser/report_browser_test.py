#!/usr/bin/python3
"""The `browser` test: gso reproduce's report.html opened in headless Chromium (Debian's chromium and
chromium-driver, driven by python3-selenium; scripts/setup --with-browser installs them).

A small reproduction (2 + 2 runs of 20 s per figure, a 60-s Barrel, the three videos) is made, and its whole
folder is copied elsewhere, so that only relative links can work. The page is opened from the copy, and:
  * every <img> has loaded, with a non-zero natural size;
  * every <video> reports a positive, finite duration (Chromium decoded the H.264 stream's header) and no error;
  * every link and source is relative and names a file inside the copied folder that exists;
  * the table of every run has one row per run.
A screenshot of the whole page is saved as SCREENSHOT. Skips (exit 77) when Chromium or Selenium is
missing, unless GSO_REQUIRE_BROWSER=1 (as .ci/run sets it).

    tests/browser/report_browser_test.py GSO SCREENSHOT
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from urllib.parse import unquote, urlparse

SKIP = 77


def skip_or_fail(why):
    if os.environ.get("GSO_REQUIRE_BROWSER") == "1":
        print(f"FAIL: {why} (GSO_REQUIRE_BROWSER=1)", file=sys.stderr)
        sys.exit(1)
    print(f"SKIP: {why}; scripts/setup --with-browser installs it, and CI runs this test")
    sys.exit(SKIP)


def main():
    gso, screenshot = sys.argv[1], Path(sys.argv[2])
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        skip_or_fail("python3-selenium is not installed")
    chromium, driver = shutil.which("chromium"), shutil.which("chromedriver")
    if not chromium or not driver:
        skip_or_fail("chromium or chromium-driver is not installed")

    failures = []
    with tempfile.TemporaryDirectory(prefix="gso_browser_test.") as work:
        made = Path(work) / "made"
        subprocess.run([gso, "reproduce", "--quick", "--runs", "2", "--duration", "20", "--barrel-duration", "60",
                        "--jobs", "2", "--out", str(made)], check=True, stdout=subprocess.DEVNULL)
        # Copied with another name under another parent: absolute links to `made` would now be broken.
        copy = Path(work) / "elsewhere" / "report copy"
        shutil.copytree(made, copy)
        shutil.rmtree(made)

        options = webdriver.ChromeOptions()
        options.binary_location = chromium
        for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                    "--window-size=1200,900", "--mute-audio", f"--user-data-dir={work}/profile"):
            options.add_argument(arg)
        browser = webdriver.Chrome(service=Service(driver), options=options)
        try:
            browser.set_page_load_timeout(60)
            browser.get((copy / "report.html").as_uri())
            # Wait (up to 60 s) until every image is complete and every video has its metadata or an error.
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                pending = browser.execute_script(
                    "return [...document.images].filter(i => !i.complete).length +"
                    " [...document.querySelectorAll('video')].filter(v => v.readyState < 1 && !v.error).length;")
                if pending == 0:
                    break
                time.sleep(0.25)
            images = browser.execute_script(
                "return [...document.images].map(i => [i.getAttribute('src'), i.naturalWidth, i.naturalHeight]);")
            videos = browser.execute_script(
                "return [...document.querySelectorAll('video')].map(v =>"
                " [v.getAttribute('src'), v.duration, v.error ? v.error.code : 0, v.videoWidth]);")
            links = browser.execute_script(
                "return [...document.querySelectorAll('a')].map(a => [a.getAttribute('href'), a.href]);")
            run_rows = browser.execute_script(
                "const t = [...document.querySelectorAll('table')].find(t => t.rows[0].cells[0].textContent"
                " === 'group'); return t ? t.tBodies[0].rows.length : -1;")
            height = browser.execute_script("return document.documentElement.scrollHeight;")
            browser.set_window_size(1200, min(max(height, 900), 16000))
            screenshot.parent.mkdir(parents=True, exist_ok=True)
            if not browser.save_screenshot(str(screenshot)):
                failures.append(f"the screenshot could not be saved to {screenshot}")
        finally:
            browser.quit()

        if len(images) != 4:
            failures.append(f"expected 4 figures (Figs. 2-4 and phi), the page shows {len(images)}")
        for src, w, h in images:
            if not (w > 0 and h > 0):
                failures.append(f"image {src} did not load (natural size {w} x {h})")
        if len(videos) != 3:
            failures.append(f"expected 3 videos, the page has {len(videos)}")
        for src, duration, error, width in videos:
            if error or not (isinstance(duration, (int, float)) and 0 < duration < 1e6) or not width:
                failures.append(f"video {src}: duration {duration}, width {width}, media error {error}: "
                                "Chromium could not decode it")
        sources = [(src, None) for src, _, _ in images] + [(src, None) for src, *_ in videos] + links
        for written, resolved in sources:
            if not written or "://" in written or written.startswith("/"):
                failures.append(f"link or source '{written}' is not relative to the report's folder")
                continue
            url = urlparse(resolved) if resolved else None
            path = Path(unquote(url.path)) if url else (copy / unquote(written))
            inside = copy.resolve() in path.resolve().parents
            if not inside or not path.is_file():
                failures.append(f"link or source '{written}' is broken (no file {path} inside the copied folder)")
        # 2 + 2 speed-reward and spin-reward runs, 2 unguided, 1 Barrel.
        if run_rows != 7:
            failures.append(f"the table of every run has {run_rows} rows, expected 7")

    print(f"browser: {len(images)} images, {len(videos)} videos "
          f"({', '.join(f'{d:.1f} s' for _, d, _, _ in videos if isinstance(d, (int, float)))}), "
          f"{len(links)} links checked; screenshot {screenshot}")
    for f in failures:
        print(f"FAIL: {f}", file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
