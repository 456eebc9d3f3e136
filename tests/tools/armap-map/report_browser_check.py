#!/usr/bin/env python3
"""report.html in a real browser: every file it links or shows exists, and headless Chromium
renders it with every image loaded and no script error.

usage: report_browser_check.py AR_MAP_DIR [--chromium PATH] [--min-images N]
Exit 0 when it holds, 1 with the reasons otherwise, 77 (ctest's SKIP_RETURN_CODE) without Chromium.
"""
import argparse
import html.parser
import os
import re
import shutil
import subprocess
import sys
import urllib.parse


class Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs = []  # (tag, attribute, value)

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if name in ("src", "href") and value is not None:
                self.refs.append((tag, name, value))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--chromium", default=shutil.which("chromium") or shutil.which("chromium-browser") or "")
    ap.add_argument("--min-images", type=int, default=1)
    a = ap.parse_args()
    page = os.path.join(a.dir, "report.html")
    problems = []
    if not os.path.isfile(page):
        print(f"FAIL: no {page}")
        return 1
    parser = Links()
    parser.feed(open(page, encoding="utf-8").read())
    for tag, attr, value in parser.refs:
        target = urllib.parse.unquote(value.split("#")[0])
        if not target:
            continue
        if re.match(r"^[a-z]+:", target):
            problems.append(f"<{tag} {attr}={value}> points outside the folder")
            continue
        if not os.path.exists(os.path.join(a.dir, target)):
            problems.append(f"<{tag} {attr}={value}>: no such file in {a.dir}")
    images = sum(1 for t, attr, _ in parser.refs if t == "img")
    print(f"{len(parser.refs)} links and images in report.html, {images} images")
    if images < a.min_images:
        problems.append(f"{images} images, expected at least {a.min_images}")

    if not a.chromium:
        print("SKIP: no chromium (apt-get install chromium)")
        return 77 if not problems else 1
    url = "file://" + urllib.parse.quote(os.path.abspath(page))
    cmd = [a.chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-extensions",
           "--allow-file-access-from-files", "--virtual-time-budget=30000", "--enable-logging=stderr", "--v=0",
           f"--user-data-dir={os.path.join(a.dir, '.chromium-profile')}", "--dump-dom", url]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    shutil.rmtree(os.path.join(a.dir, ".chromium-profile"), ignore_errors=True)
    if run.returncode != 0:
        problems.append(f"chromium exited {run.returncode}: {run.stderr[-2000:]}")
    m = re.search(r'data-images-loaded="(\d+) of (\d+)"', run.stdout)
    if not m:
        problems.append("the page's load check never ran (no data-images-loaded in the rendered DOM)")
    else:
        loaded, total = int(m.group(1)), int(m.group(2))
        print(f"chromium: {loaded} of {total} images loaded")
        if loaded != total or total != images:
            failed = re.search(r'data-images-failed="([^"]*)"', run.stdout)
            problems.append(f"{loaded} of {total} images loaded (page has {images}); failed: "
                            f"{failed.group(1) if failed else '?'}")
    for line in run.stderr.splitlines():
        if "CONSOLE" in line and ("Uncaught" in line or "Error" in line):
            problems.append("script error: " + line.strip())
    for p in problems:
        print("FAIL: " + p)
    if not problems:
        print("OK: report.html renders whole in headless Chromium")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
