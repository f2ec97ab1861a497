"""The configurator page, served locally: ``make web`` (or ``python -m scripts.web``).

Builds the built-in examples (corpus models through ``sar export-runtime``) into
``web/examples/`` when they are missing or older than their sources, then serves ``web/`` on
http://127.0.0.1:8000/. Tests and the benchmark use :func:`serve` on a free port instead.
"""

import argparse
import csv
import functools
import http.server
import json
import sys
import threading
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WEB = ROOT / "web"
CORPUS = ROOT / "tests" / "data" / "corpus"
#: Built-in examples (corpus folders), the first is loaded by default. The corpus is Sweet Home
#: 3D's: Y up, in centimetres (its OBJ files state no unit, so the export says it).
EXAMPLES = ("bedsideTable2", "couch2", "table", "wardrobeWithSlidingDoors", "chair2", "upperShelves")
CORPUS_UNIT = "cm"

MIME = {".js": "text/javascript", ".mjs": "text/javascript", ".json": "application/json",
        ".glb": "model/gltf-binary", ".html": "text/html; charset=utf-8", ".png": "image/png"}


def example_names():
    """Display names of the corpus models, from its index.csv."""
    names = {}
    with open(CORPUS / "index.csv", newline="") as stream:
        for row in csv.DictReader(stream):
            names[Path(row["model"]).stem] = row["name"]
    return names


def build_examples(folder=WEB / "examples", models=EXAMPLES, force=False):
    """Export the example models as run-time GLBs with an index.json; returns the index.

    Only models whose GLB is missing or older than its OBJ or the engine's code are exported
    again.
    """
    from SARWorkbench import io
    from SARWorkbench.core import analyze
    from SARWorkbench.io.runtime import export_runtime

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    names = example_names()
    engine = max(p.stat().st_mtime for p in (ROOT / "SARWorkbench").rglob("*.py"))
    index = []
    for model in models:
        source = CORPUS / model / f"{model}.obj"
        target = folder / f"{model}.glb"
        if force or not target.exists() or target.stat().st_mtime < max(source.stat().st_mtime, engine):
            asset = io.load(source)
            asset.unit = CORPUS_UNIT
            data, _ = export_runtime(asset, analyze(asset.mesh, groups=asset.part_masks(), up="y"), up="y")
            io.atomic_write(target, data)
        index.append({"name": names.get(model, model), "file": target.name})
    (folder / "index.json").write_text(json.dumps(index, indent=1))
    return index


#: A connection that sends nothing for this long is closed (seconds): an idle connection held a
#: thread for ever, and some 600 of them stopped the server answering.
IDLE_SECONDS = 10

#: Connections served at once; beyond them a connection is closed at once (the page makes a
#: handful: its modules, the examples' index and a GLB).
MAX_CONNECTIONS = 64


class Handler(http.server.SimpleHTTPRequestHandler):
    """Static files from web/, with /examples/ from another folder when asked: regular files
    inside their folder only (no listing of a folder, no link followed out of it), every path
    answered (a 404 for anything else, a NUL byte too)."""

    examples = None
    timeout = IDLE_SECONDS  # socketserver sets it on the connection: reads end after it

    def translate_path(self, path):
        from urllib.parse import unquote

        clean = path.split("?", 1)[0].split("#", 1)[0]
        if "\0" in unquote(clean):
            return ""  # names nothing: a 404
        if self.examples is not None and clean.startswith("/examples/"):
            root, name = Path(self.examples), Path(unquote(clean[len("/examples/"):])).name
            target = root / name
        else:
            root, target = Path(self.directory), Path(super().translate_path(path))
        try:
            resolved = target.resolve()
        except (OSError, RuntimeError):  # a link loop
            return ""
        if resolved != root.resolve() and not resolved.is_relative_to(root.resolve()):
            return ""  # a link out of the folder
        return str(target)

    def send_head(self):
        path = self.translate_path(self.path)
        if not path or Path(path).is_dir() and not (Path(path) / "index.html").is_file():
            self.send_error(404, "File not found")  # no folder listings
            return None
        try:
            return super().send_head()
        except (OSError, ValueError):
            self.send_error(404, "File not found")
            return None

    def list_directory(self, path):
        self.send_error(404, "File not found")
        return None

    def guess_type(self, path):
        return MIME.get(Path(path).suffix.lower()) or super().guess_type(path)

    def end_headers(self):
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, format, *args):  # quiet: tests and make web read their own output
        pass


class Server(http.server.ThreadingHTTPServer):
    """A thread per connection, at most :data:`MAX_CONNECTIONS` at once."""

    daemon_threads = True
    request_queue_size = 128  # a burst of connections waits in the kernel, not in SYN retries

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.slots = threading.BoundedSemaphore(MAX_CONNECTIONS)

    def process_request(self, request, client_address):
        if not self.slots.acquire(blocking=False):
            self.shutdown_request(request)  # full: closed at once, never queued for ever
            return
        try:
            super().process_request(request, client_address)
        except BaseException:
            self.slots.release()
            raise

    def process_request_thread(self, request, client_address):
        try:
            super().process_request_thread(request, client_address)
        finally:
            self.slots.release()


def serve(port=0, host="127.0.0.1", root=WEB, examples=None):
    """Start a server in a thread; returns (server, base URL). Stop with server.shutdown()."""
    handler = type("SARHandler", (Handler,), {"examples": None if examples is None else str(examples)})
    server = Server((host, port), functools.partial(handler, directory=str(root)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    return server, f"http://{host}:{server.server_address[1]}/"


def screenshot(path, fraction=0.42):
    """Pictures of the page with the default example widened by the slider (see main): at
    desktop width with its width slabs, by naive scaling, and at phone width (390 x 844) with
    the sheet folded and open; and the couch with its seat height raised by its own slider."""
    import subprocess

    path.parent.mkdir(parents=True, exist_ok=True)
    server, url = serve()
    naive = path.with_name(f"{path.stem}-naive.png")
    phone, phone_open = path.with_name(f"{path.stem}-phone.png"), path.with_name(f"{path.stem}-phone-open.png")
    config = {"url": url, "slabs_screenshot": str(path), "naive_screenshot": str(naive), "fraction": fraction,
              "phone": {"width": 390, "height": 844, "fraction": fraction, "screenshot": str(phone),
                        "open_screenshot": str(phone_open)}}
    seat = path.with_name(f"{path.stem}-seat-height.png")
    seat_config = {"url": url, "model": "examples/couch2.glb", "dimension": "seat_height", "fraction": 0.36,
                   "after": str(seat)}
    try:
        run = subprocess.run(["node", str(WEB / "tools" / "browser.mjs"), json.dumps(config)],
                             capture_output=True, encoding="utf-8", timeout=300, cwd=ROOT)
        seat_run = subprocess.run(["node", str(WEB / "tools" / "dimensions.mjs"), json.dumps(seat_config)],
                                  capture_output=True, encoding="utf-8", timeout=300, cwd=ROOT)
    finally:
        server.shutdown()
    for done in (run, seat_run):
        if done.returncode:
            print(f"the browser run failed: {(done.stdout + done.stderr)[-2000:]}", file=sys.stderr)
            return 1
    result = json.loads(run.stdout)
    moved = json.loads(seat_run.stdout)["moved"]["state"]
    state = result["moved"]["state"]
    print(f"{state['name']}: width {state['extents'][0]:.4g} -> {state['sliders']['width']['value']:.4g} "
          f"{state['unit']}; wrote {path} (slabs along the width shown), {naive} (naive scaling), "
          f"{phone} and {phone_open} (phone width, the sheet folded and open); ready in "
          f"{result['start']['timings']['ready']:.0f} ms")
    print(f"{moved['name']}: seat height -> {moved['dims']['seat_height']:.4g} {moved['unit']}, the size made "
          f"{' x '.join(f'{v:.4g}' for v in moved['made'])}; wrote {seat}")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(prog="make web", description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=8000)
    parser.add_argument("--host", default="127.0.0.1")
    parser.add_argument("--no-build", action="store_true", help="serve without (re)building the examples")
    parser.add_argument("--screenshot", metavar="PNG", help="instead of serving: load the default example "
                        "in headless Chromium, widen it with the slider and save the page with its width "
                        "slabs shown as PNG (and the same width by naive scaling as PNG-naive.png, at "
                        "phone width as PNG-phone.png and PNG-phone-open.png, the couch's seat height "
                        "raised as PNG-seat-height.png)")
    args = parser.parse_args(argv)
    if not (WEB / "node_modules" / "three" / "build" / "three.module.js").exists():
        print("three.js is not installed in web/node_modules: run `make setup` first", file=sys.stderr)
        return 2
    if not args.no_build:
        index = build_examples()
        print(f"examples: {', '.join(e['name'] for e in index)} (web/examples/)")
    if args.screenshot:
        return screenshot(Path(args.screenshot))
    try:
        server, url = serve(args.port, args.host)
    except OSError as error:
        print(f"cannot serve on {args.host}:{args.port}: {error.strerror} (try --port)", file=sys.stderr)
        return 2
    print(f"SAR configurator at {url}  (Ctrl-C stops)")
    try:
        threading.Event().wait()
    except KeyboardInterrupt:
        server.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
