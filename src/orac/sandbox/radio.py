"""A radio link between boat and shore that can be cut: a TCP relay on loopback.

Shore connects to the relay, the relay to the boat. ``cut()`` closes every
relayed connection and refuses new ones (what the shore's Zenoh sees when
the boat goes out of radio range); ``restore()`` lets connections through
again. Used by the fault tests and the link benchmark.
"""

from __future__ import annotations

import selectors
import socket
import threading
import time


class RadioLink:
    def __init__(self, target_port: int, listen_port: int = 0, host: str = "127.0.0.1") -> None:
        self._target = (host, target_port)
        self._server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._server.bind((host, listen_port))
        self._server.listen(16)
        self._server.setblocking(False)
        self.port = int(self._server.getsockname()[1])
        self._up = threading.Event()
        self._up.set()
        self._stop = threading.Event()
        self._pairs: list[tuple[socket.socket, socket.socket]] = []
        self._lock = threading.Lock()
        self.error: BaseException | None = None
        self.bytes_relayed = 0
        self.cuts = 0
        self._thread = threading.Thread(target=self._run_guarded, name="radio-link", daemon=True)
        self._thread.start()

    @property
    def endpoint(self) -> str:
        return f"tcp/127.0.0.1:{self.port}"

    def cut(self) -> None:
        """Drop every connection and refuse new ones until :meth:`restore`."""
        self._up.clear()
        self.cuts += 1
        with self._lock:
            pairs, self._pairs = self._pairs, []
        for a, b in pairs:
            for s in (a, b):
                try:
                    s.shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass
                s.close()

    def restore(self) -> None:
        self._up.set()

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5)
        self.cut()
        self._server.close()

    def check(self) -> None:
        """Raise the relay thread's failure, if it had one (it must not die silently)."""
        if self.error is not None:
            raise RuntimeError("the radio link relay failed") from self.error

    def _run_guarded(self) -> None:
        try:
            self._run()
        except BaseException as exc:
            self.error = exc

    def _run(self) -> None:
        sel = selectors.DefaultSelector()
        sel.register(self._server, selectors.EVENT_READ)
        peers: dict[socket.socket, socket.socket] = {}
        while not self._stop.is_set():
            with self._lock:
                live = {s for pair in self._pairs for s in pair}
            for s in list(peers):
                if s not in live:
                    try:
                        sel.unregister(s)
                    except (KeyError, ValueError):
                        pass
                    peers.pop(s, None)
            for key, _ in sel.select(timeout=0.05):
                sock = key.fileobj
                assert isinstance(sock, socket.socket)
                if sock is self._server:
                    try:
                        client, _addr = self._server.accept()
                    except BlockingIOError:
                        continue
                    if not self._up.is_set():
                        client.close()  # out of range: nobody answers
                        continue
                    try:
                        upstream = socket.create_connection(self._target, timeout=2)
                    except OSError:
                        client.close()
                        continue
                    for s in (client, upstream):
                        s.setblocking(False)
                        s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                    peers[client], peers[upstream] = upstream, client
                    with self._lock:
                        self._pairs.append((client, upstream))
                    sel.register(client, selectors.EVENT_READ)
                    sel.register(upstream, selectors.EVENT_READ)
                    continue
                other = peers.get(sock)
                if other is None:
                    continue
                try:
                    data = sock.recv(1 << 16)
                except (BlockingIOError, InterruptedError):
                    continue
                except OSError:
                    data = b""
                if not data:
                    self._drop(sock, other, sel, peers)
                    continue
                try:
                    other.setblocking(True)
                    other.sendall(data)
                    other.setblocking(False)
                    self.bytes_relayed += len(data)
                except OSError:
                    self._drop(sock, other, sel, peers)
            if not self._up.is_set():
                time.sleep(0.01)
        sel.close()

    def _drop(self, a: socket.socket, b: socket.socket, sel: selectors.BaseSelector,
              peers: dict[socket.socket, socket.socket]) -> None:
        for s in (a, b):
            try:
                sel.unregister(s)
            except (KeyError, ValueError):
                pass
            peers.pop(s, None)
            s.close()
        with self._lock:
            self._pairs = [p for p in self._pairs if a not in p]
