#!/usr/bin/env python3
"""Loads an `ulr export-web` folder in headless Chromium and collects what the page's
test hook (viewer.js, ?test=1) posts back: the pixels of each held-out camera, the time
per frame and everything the page logged. Serves the folder on 127.0.0.1 only, records
every request, and blocks every other host in the browser.

Writes into --captures: capture_N.rgba (+ capture_N.json with width and height),
done.json (what the page posted at the end) and requests.json (every request: method,
path, status). Exit status 0 when the page finished, 1 when it did not in --timeout.
"""
import argparse
import http.server
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile
import threading
import urllib.parse


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--root", required=True, help="the exported folder")
    parser.add_argument("--captures", required=True, help="folder to write what the page posts")
    parser.add_argument("--chromium", default="chromium")
    parser.add_argument("--query", default="test=1", help="the page's URL parameters")
    parser.add_argument("--timeout", type=float, default=240.0)
    parser.add_argument("--extra-flag", action="append", default=[],
                        help="another Chromium flag (e.g. --disable-webgl, to see the page without WebGL2)")
    args = parser.parse_args()
    root = pathlib.Path(args.root).resolve()
    captures = pathlib.Path(args.captures)
    captures.mkdir(parents=True, exist_ok=True)
    requests = []
    finished = threading.Event()

    class Handler(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *a, **k):
            super().__init__(*a, directory=str(root), **k)

        def log_message(self, *a):  # requests go to requests.json, not stderr
            pass

        def send_response(self, code, message=None):
            requests.append({"method": self.command, "path": self.path, "status": code})
            super().send_response(code, message)

        def do_POST(self):
            path = urllib.parse.urlparse(self.path).path
            body = self.rfile.read(int(self.headers.get("Content-Length", "0")))
            if path.startswith("/__test/capture/"):
                index = int(path.rsplit("/", 1)[1])
                (captures / f"capture_{index}.rgba").write_bytes(body)
                meta = {"width": int(self.headers["X-Width"]), "height": int(self.headers["X-Height"])}
                (captures / f"capture_{index}.json").write_text(json.dumps(meta))
            elif path == "/__test/done":
                (captures / "done.json").write_bytes(body)
                finished.set()
            else:
                self.send_response(404)
                self.end_headers()
                return
            self.send_response(204)
            self.end_headers()

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/index.html?{args.query}"
    profile = tempfile.mkdtemp(prefix="ulr-chromium-")
    command = [args.chromium, "--headless=new", "--no-sandbox", "--use-angle=swiftshader",
               "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist", f"--user-data-dir={profile}",
               "--no-first-run", "--disable-extensions", "--disable-background-networking",
               "--disable-component-update", "--disable-sync", "--disable-default-apps",
               "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1", "--window-size=1280,960",
               *args.extra_flag, url]
    log = open(captures / "chromium.log", "wb")
    # Headless Chromium stays on the page until it is ended, below.
    browser = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
    ok = finished.wait(args.timeout)
    browser.terminate()
    try:
        browser.wait(10)
    except subprocess.TimeoutExpired:
        browser.kill()
        browser.wait()
    server.shutdown()
    shutil.rmtree(profile, ignore_errors=True)
    (captures / "requests.json").write_text(json.dumps(requests, indent=1))
    if not ok:
        print(f"the page did not finish in {args.timeout} s; see {captures / 'chromium.log'}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
