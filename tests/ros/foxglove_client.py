# Copyright 2026 The swarm_route Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
A Foxglove WebSocket client for the tests, on the ``websockets`` package.

It speaks what the Foxglove app speaks to a Foxglove SDK server: subprotocol
``foxglove.sdk.v1``, the server's JSON ``serverInfo`` and ``advertise`` messages, a JSON
``subscribe``, and binary message frames (opcode 1, subscription id, log time, payload). A
protobuf channel's payload is decoded with the FileDescriptorSet the server advertised for it
(``protobuf``), a JSON channel's with ``json``: nothing of the server's own code.
"""

import base64
import json
import struct
import time

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from google.protobuf.json_format import MessageToDict
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

SUBPROTOCOL = 'foxglove.sdk.v1'
MESSAGE_DATA = 1   # the binary opcode of a message frame


def connect_when_up(port, timeout):
    """Connect to ``ws://127.0.0.1:port`` once it listens; return the open connection."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            # Entered as a context manager (websockets 17 warns otherwise); close() exits it.
            return connect(f'ws://127.0.0.1:{port}', subprotocols=[SUBPROTOCOL],
                           open_timeout=5.0, max_size=None).__enter__()
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.1)


def decoder(channel):
    """Return a function that decodes a payload of the advertised ``channel`` to a dict."""
    if channel['encoding'] == 'json':
        return lambda payload: json.loads(payload)
    assert channel['encoding'] == 'protobuf' and channel['schemaEncoding'] == 'protobuf'
    files = descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(channel['schema']))
    pool = descriptor_pool.DescriptorPool()
    for file in files.file:
        pool.Add(file)
    cls = message_factory.GetMessageClass(pool.FindMessageTypeByName(channel['schemaName']))
    return lambda payload: MessageToDict(cls.FromString(payload),
                                         preserving_proto_field_name=True)


class FoxgloveClient:
    """One connection: the channels advertised, subscriptions, decoded messages by topic."""

    def __init__(self, port, timeout=60.0, decode=True):
        """Connect; read the server's info and advertisements; ``decode`` False only counts."""
        self.socket = connect_when_up(port, timeout)
        self.subprotocol = self.socket.subprotocol
        self.server_info = None
        self.channels = {}      # topic -> advertised channel
        self._decoders = {}     # subscription id -> (topic, decode)
        self.messages = {}      # topic -> [decoded message, ...]
        self.decode = decode
        self.frames = 0         # message frames received
        self.bytes = 0          # [bytes] of their payloads

    def read(self, until, timeout):
        """Take frames until ``until(self)`` is true; False if ``timeout`` [s] or closed first."""
        deadline = time.monotonic() + timeout
        while not until(self):
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return False
            try:
                frame = self.socket.recv(timeout=remaining)
            except TimeoutError:
                return False
            except ConnectionClosed:
                return until(self)
            self._take(frame)
        return True

    def _take(self, frame):
        if isinstance(frame, str):
            message = json.loads(frame)
            if message['op'] == 'serverInfo':
                self.server_info = message
            elif message['op'] == 'advertise':
                self.channels.update({c['topic']: c for c in message['channels']})
            return
        opcode, = struct.unpack_from('<B', frame)
        if opcode == MESSAGE_DATA:
            self.frames += 1
            self.bytes += len(frame) - 13
            if not self.decode:
                return
            subscription, _log_time = struct.unpack_from('<IQ', frame, 1)
            topic, decode = self._decoders[subscription]
            self.messages.setdefault(topic, []).append(decode(frame[13:]))

    def subscribe(self, *topics):
        """Subscribe to the advertised ``topics``."""
        subscriptions = []
        for topic in topics:
            channel = self.channels[topic]
            number = len(self._decoders) + 1
            self._decoders[number] = (topic, decoder(channel))
            subscriptions.append({'id': number, 'channelId': channel['id']})
        self.socket.send(json.dumps({'op': 'subscribe', 'subscriptions': subscriptions}))

    def close(self):
        """Close the connection."""
        self.socket.close()
