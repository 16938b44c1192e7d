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

"""The Foxglove layout in docs/: valid JSON, what its module makes, naming served channels."""

import json
from pathlib import Path

import foxglove
from foxglove_client import FoxgloveClient, SUBPROTOCOL
from swarm_route_tools.running.foxglove_layout import (layout, layout_topics, PLOT_PANEL,
                                                       SCENE_PANEL, STATUS_PANEL)
from swarm_route_tools.running.scene_feed import SceneFeed

LAYOUT = Path(__file__).resolve().parents[2] / 'docs' / 'foxglove_layout.json'


def test_the_shipped_layout_is_the_modules_and_names_only_advertised_channels():
    document = json.loads(LAYOUT.read_text(encoding='utf-8'))
    assert document == layout(), 'docs/foxglove_layout.json is stale: python3 -m ' \
        'swarm_route_tools.running.foxglove_layout docs/foxglove_layout.json'
    panels = document['configById']
    assert {SCENE_PANEL, PLOT_PANEL, STATUS_PANEL} == set(panels)
    mosaic = document['layout']
    assert {mosaic['first'], mosaic['second']['first'], mosaic['second']['second']} == set(
        panels)
    plotted = {p['value'] for p in panels[PLOT_PANEL]['paths']}
    assert plotted == {'/swarm/status_json.robots_reached',
                       '/swarm/status_json.global_best_fitness'}
    assert panels[PLOT_PANEL]['xAxisPath']['value'] == '/swarm/status_json.iteration'
    # Every topic it names is a channel a live server advertises.
    context = foxglove.Context()
    server = foxglove.start_server(name='layout_test', host='127.0.0.1', port=0,
                                   context=context)
    try:
        SceneFeed(context, 0.25, 1.0)
        client = FoxgloveClient(server.port, timeout=10.0)
        assert client.subprotocol == SUBPROTOCOL
        assert client.read(lambda c: len(c.channels) >= 3, 10.0)
        client.close()
    finally:
        server.stop()
    topics = layout_topics(document)
    assert topics == {'/swarm/scene', '/swarm/scene/static', '/swarm/status_json'}
    assert topics <= client.channels.keys()
    # The plotted fields are fields of the status channel's advertised schema.
    schema = json.loads(client.channels['/swarm/status_json']['schema'])
    for path in plotted | {panels[PLOT_PANEL]['xAxisPath']['value']}:
        assert path.split('.', 1)[1] in schema['properties'], path
