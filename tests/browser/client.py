"""Acting as a viser client from the test process.

:func:`send_gizmo` feeds a ``TransformControlsUpdateMessage`` (what a browser
sends while the gizmo is dragged) into the server's own message dispatch, on
its event loop, so the viewer's callback runs exactly as for a real client;
the pose may be anything a glitchy client could send (NaN, zero quaternion).
:func:`wait_for` polls a condition with a deadline.
"""

from __future__ import annotations

import asyncio
import time
import urllib.request


def send_gizmo(viewer, wxyz, position, name: str = "/target") -> None:
    """Deliver one gizmo update from client 0 to ``viewer``'s server."""
    from viser import _messages
    from viser.infra import ClientId

    message = _messages.TransformControlsUpdateMessage(
        name=name, wxyz=tuple(float(x) for x in wxyz), position=tuple(float(x) for x in position)
    )
    server = viewer.server._websock_server
    future = asyncio.run_coroutine_threadsafe(
        server._handle_incoming_message(ClientId(0), message), server._background_event_loop
    )
    future.result(timeout=10)


def wait_for(condition, timeout: float = 20.0, interval: float = 0.05) -> bool:
    """Poll ``condition()`` until true or ``timeout`` [s]; its last value."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if condition():
            return True
        time.sleep(interval)
    return bool(condition())


def http_ok(url: str, timeout: float = 5.0) -> bool:
    """Whether ``url`` answers HTTP 200."""
    try:
        with urllib.request.urlopen(url, timeout=timeout) as response:
            return response.status == 200
    except OSError:
        return False
