"""The configurator's web server (scripts/web.py) under hostile clients: idle connections are
closed and capped, folders are never listed, no link leads out of its folder, every path is
answered."""

import socket
import threading
import urllib.error
import urllib.request

import pytest

from .hostile import wait_for


@pytest.fixture
def site(tmp_path, monkeypatch):
    from scripts import web

    monkeypatch.setattr(web, "IDLE_SECONDS", 2)
    monkeypatch.setattr(web.Handler, "timeout", 2)
    root = tmp_path / "web"
    (root / "tools").mkdir(parents=True)
    (root / "tools" / "x.mjs").write_text("export {}")
    (root / "index.html").write_text("<p>page</p>")
    (tmp_path / "secret.txt").write_text("outside")
    (root / "link.txt").symlink_to(tmp_path / "secret.txt")
    examples = tmp_path / "examples"
    examples.mkdir()
    (examples / "a.glb").write_bytes(b"glTF")
    (examples / "out.glb").symlink_to(tmp_path / "secret.txt")
    server, url = web.serve(root=root, examples=examples)
    yield url, server
    server.shutdown()
    server.server_close()


def status(url):
    try:
        with urllib.request.urlopen(url, timeout=10) as response:
            return response.status, response.read()
    except urllib.error.HTTPError as error:
        return error.code, b""
    except (urllib.error.URLError, ConnectionError, TimeoutError):  # closed unanswered
        return None, b""


def test_files_are_served_and_nothing_else(site):
    url, _ = site
    assert status(url) == (200, b"<p>page</p>")
    assert status(url + "tools/x.mjs") == (200, b"export {}")
    assert status(url + "examples/a.glb") == (200, b"glTF")
    for path in ("tools/", "tools", "examples/", "link.txt", "examples/out.glb", "%00", "a%00b", "..%2fsecret.txt",
                 "../secret.txt", "examples/..%2f..%2fsecret.txt", "nothing.js"):
        code, body = status(url + path)
        assert code in (404, 301) and b"outside" not in body, (path, code)
        if code == 301:  # a folder without its slash: sent to the slash, which is a 404
            assert status(url + path + "/")[0] == 404, path


def test_idle_connections_are_closed_and_capped(site):
    """600 connections that send nothing stopped the server answering."""
    from scripts import web

    url, server = site
    host, port = server.server_address[:2]
    idle = []
    try:
        for _ in range(600):
            idle.append(socket.create_connection((host, port), timeout=5))
        threads = threading.active_count()
        assert threads <= web.MAX_CONNECTIONS + 10, threads
        # the idle ones are closed after IDLE_SECONDS; the server answers again
        assert wait_for(lambda: status(url)[0] == 200, 30)
        assert wait_for(lambda: threading.active_count() < 10 + web.MAX_CONNECTIONS // 4, 30)
    finally:
        for connection in idle:
            connection.close()
