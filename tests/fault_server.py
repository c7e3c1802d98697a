"""A real HTTP server on 127.0.0.1 that misbehaves like a broken OpenAI-compatible endpoint (tests only).

`mode` picks the fault for every POST /v1/chat/completions; "ok" answers with `answer(body)`. Each POST is
counted (with its headers) before the fault, so a test can check how often the client retried.
"""

from __future__ import annotations

import json
import socket
import threading
import time
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

from http_fakes import completion

FAULTS = ("timeout", "429", "500", "503", "disconnect", "short_body", "garbage", "truncated_json",
          "wrong_shape", "truncated_stream", "empty_choices")


class FaultServer:
    def __init__(self, mode: str = "ok", answer: Callable[[dict], dict] | None = None, delay: float = 1.5):
        self.mode = mode
        self.answer = answer or (lambda body: completion('{"program": []}'))
        self.delay = delay
        self.posts: list[dict[str, Any]] = []  # {"body": ..., "headers": {...}}
        self._lock = threading.Lock()
        outer = self

        class H(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *a):
                pass

            def _raw(self, status: int, data: bytes, ctype: str = "application/json", length: int | None = None,
                     extra: dict[str, str] | None = None):
                try:
                    self.send_response(status)
                    self.send_header("Content-Type", ctype)
                    self.send_header("Content-Length", str(len(data) if length is None else length))
                    for k, v in (extra or {}).items():
                        self.send_header(k, v)
                    self.end_headers()
                    self.wfile.write(data)
                    self.wfile.flush()
                except (BrokenPipeError, ConnectionResetError):
                    pass

            def _hangup(self):
                self.close_connection = True
                try:
                    self.connection.shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass

            def do_GET(self):
                models = {"object": "list", "data": [{"id": "fake-model", "object": "model", "created": 0,
                                                      "owned_by": "test"}]}
                self._raw(200, json.dumps(models).encode())

            def do_POST(self):
                n = int(self.headers.get("Content-Length") or 0)
                raw = self.rfile.read(n)
                try:
                    body = json.loads(raw or b"{}")
                except ValueError:
                    body = {"unreadable": True}
                with outer._lock:
                    outer.posts.append({"body": body, "headers": dict(self.headers.items())})
                m = outer.mode
                if m == "ok":
                    self._raw(200, json.dumps(outer.answer(body)).encode())
                elif m == "timeout":
                    time.sleep(outer.delay)
                    self._raw(200, json.dumps(completion('{"program": []}')).encode())
                elif m in ("429", "500", "503"):
                    err = {"error": {"message": f"fault injected: HTTP {m}", "type": "server_error"}}
                    # retry-after-ms keeps the SDK's backoff short; the count of retries is what is tested
                    self._raw(int(m), json.dumps(err).encode(), extra={"retry-after-ms": "20"})
                elif m == "disconnect":
                    self._hangup()
                elif m == "short_body":  # promises 4000 bytes, sends a few, hangs up
                    self._raw(200, b'{"id": "c1", "choices": [{"index": 0, "mess', length=4000)
                    self._hangup()
                elif m == "garbage":
                    self._raw(200, b"<html><body>502 Bad Gateway (proxy)</body></html>\x00\xff")
                elif m == "truncated_json":
                    self._raw(200, json.dumps(completion('{"program": []}')).encode()[:57])
                elif m == "wrong_shape":
                    self._raw(200, b'{"choices": [{"message": 7}], "usage": "lots"}')
                elif m == "truncated_stream":  # an SSE stream cut after the first chunk
                    self._raw(200, b'data: {"id":"c1","choices":[{"delta":{"content":"{\\"prog', "text/event-stream")
                elif m == "empty_choices":
                    self._raw(200, b'{"id": "c1", "object": "chat.completion", "choices": []}')
                else:
                    raise AssertionError(f"unknown fault mode {m!r}")

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), H)
        self.httpd.daemon_threads = True
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"
        self._thread = threading.Thread(target=self.httpd.serve_forever, kwargs={"poll_interval": 0.05},
                                        daemon=True)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()
