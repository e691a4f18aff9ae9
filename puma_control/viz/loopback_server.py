"""A live Meshcat server that listens on the loopback interface only.

Meshcat's own server binds its ZeroMQ socket to 127.0.0.1 but its web server (tornado) to
every interface (``0.0.0.0`` and ``::``), so anyone on the network could watch or drive the
scene. This module runs meshcat's server with the web server bound to ``127.0.0.1`` too. Run
as ``python -m puma_control.viz.loopback_server``, it prints ``zmq_url=...`` and
``web_url=...`` and serves until stopped; :func:`start_loopback_server` starts it as a
subprocess and reads those two lines.

Only a live view needs it (a browser that follows the scene as the program changes it); a
saved page or a notebook cell needs no server (:mod:`puma_control.viz.static_scene`).
"""

from __future__ import annotations

import atexit
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from puma_control.errors import MissingDependencyError

LOOPBACK = "127.0.0.1"
"""The only address the server listens on."""


def _serve() -> None:  # pragma: no cover - runs in the server subprocess
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class LoopbackBridge(ZMQWebSocketBridge):
        def make_app(self):
            app = super().make_app()
            listen_everywhere = app.listen

            def listen_on_loopback(port, **kwargs):
                kwargs["address"] = LOOPBACK
                return listen_everywhere(port, **kwargs)

            app.listen = listen_on_loopback
            return app

    bridge = LoopbackBridge(host=LOOPBACK)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


def _value(line: bytes, key: str) -> str:
    text = line.decode("utf-8").strip()
    if not text.startswith(key + "="):
        raise MissingDependencyError(
            f"the Meshcat server printed {text!r} instead of its {key}; check the meshcat installation"
        )
    return text[len(key) + 1 :]


def start_loopback_server() -> tuple[subprocess.Popen, str, str]:
    """Start a Meshcat server bound to 127.0.0.1 in a subprocess.

    Returns:
        ``(process, zmq_url, web_url)``; stop it with :func:`stop_server`. It is also stopped
        when this interpreter exits.

    Raises:
        MissingDependencyError: The server did not start (meshcat missing or broken); the
            message carries its error output.
    """
    package_root = str(Path(__file__).resolve().parents[2])
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH", "")) if p)
    errors = tempfile.TemporaryFile()  # a file, not a pipe: a long session cannot fill it up
    process = subprocess.Popen(
        [sys.executable, "-u", "-m", "puma_control.viz.loopback_server"],
        stdout=subprocess.PIPE,
        stderr=errors,
        env=env,
        start_new_session=True,  # a Ctrl-C in a notebook cell does not kill the server
    )
    assert process.stdout is not None
    try:
        zmq_url = _value(process.stdout.readline(), "zmq_url")
        web_url = _value(process.stdout.readline(), "web_url")
    except MissingDependencyError:
        process.kill()
        process.wait()
        errors.seek(0)
        message = errors.read().decode("utf-8", "replace").strip()[-2000:]
        raise MissingDependencyError(
            f"the Meshcat server did not start: {message}; check the meshcat installation (pip install meshcat)"
        ) from None
    finally:
        errors.close()
    atexit.register(stop_server, process)
    return process, zmq_url, web_url


def stop_server(process: subprocess.Popen) -> None:
    """Stop a server started by :func:`start_loopback_server` (nothing if it has stopped).

    Args:
        process: The server's process.
    """
    if process.poll() is None:
        process.kill()
        process.wait()
    if process.stdout is not None:
        process.stdout.close()


if __name__ == "__main__":  # pragma: no cover
    _serve()
