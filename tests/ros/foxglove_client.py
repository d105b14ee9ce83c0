"""A minimal Foxglove WebSocket client for the tests (RFC 6455 over a socket; no client library needed).

It speaks the server's subprotocol: JSON text frames for the control plane (``serverInfo``, ``advertise``,
``subscribe``) and binary ``messageData`` frames (opcode 1, subscription id, log time, payload).
"""

from __future__ import annotations

import base64
import json
import os
import socket
import struct
from typing import Any

SUBPROTOCOL = "foxglove.sdk.v1"
MESSAGE_DATA = 0x01
TEXT, BINARY = 0x1, 0x2


class FoxgloveClient:
    def __init__(self, host: str, port: int, timeout_s: float = 10.0, subprotocol: str = SUBPROTOCOL) -> None:
        self.socket = socket.create_connection((host, port), timeout=timeout_s)
        key = base64.b64encode(os.urandom(16)).decode()
        self.socket.sendall(
            (
                f"GET / HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
                f"Sec-WebSocket-Protocol: {subprotocol}\r\n\r\n"
            ).encode()
        )
        response = b""
        while b"\r\n\r\n" not in response:
            response += self.socket.recv(1)
        self.handshake = response.decode()
        self.buffer = b""

    def _read(self, count: int) -> bytes:
        while len(self.buffer) < count:
            chunk = self.socket.recv(65536)
            if not chunk:
                raise ConnectionError("the server closed the connection")
            self.buffer += chunk
        data, self.buffer = self.buffer[:count], self.buffer[count:]
        return data

    def frame(self) -> tuple[int, bytes]:
        """The next frame from the server: (opcode, payload); servers do not mask."""
        first, second = self._read(2)
        length = second & 0x7F
        if length == 126:
            (length,) = struct.unpack(">H", self._read(2))
        elif length == 127:
            (length,) = struct.unpack(">Q", self._read(8))
        return first & 0x0F, self._read(length)

    def send_json(self, message: dict[str, Any]) -> None:
        payload = json.dumps(message).encode()
        mask = os.urandom(4)
        header = bytes([0x80 | TEXT])
        if len(payload) < 126:
            header += bytes([0x80 | len(payload)])
        else:
            header += bytes([0x80 | 126]) + struct.pack(">H", len(payload))
        self.socket.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))

    def next_json(self, op: str) -> dict[str, Any]:
        """The next text frame whose ``op`` is ``op`` (binary frames before it are skipped)."""
        while True:
            opcode, payload = self.frame()
            if opcode == TEXT and (message := json.loads(payload))["op"] == op:
                return message  # type: ignore[no-any-return]

    def next_message_data(self) -> tuple[int, int, bytes]:
        """(subscription id, log time ns, payload) of the next messageData frame."""
        while True:
            opcode, payload = self.frame()
            if opcode == BINARY and payload[0] == MESSAGE_DATA:
                subscription, log_time = struct.unpack_from("<IQ", payload, 1)
                return subscription, log_time, payload[13:]

    def close(self) -> None:
        self.socket.close()
