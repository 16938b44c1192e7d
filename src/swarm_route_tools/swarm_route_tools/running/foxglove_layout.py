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
The Foxglove layout shipped in ``docs/foxglove_layout.json``: the scene, the progress, the status.

The file is what the Foxglove app's **Import from file** reads (the app's own export form: the
panels' configurations by id and their mosaic). Each panel's configuration is built with the
Foxglove SDK's typed layout classes (``foxglove.layouts``), which spell the app's keys, so no
key is guessed: a 3D panel on :data:`scene_feed.SCENE_TOPIC` and :data:`~scene_feed.STATIC_TOPIC`
seen from above in the ``world`` frame; a plot of the robots arrived and the global best's
fitness against the iteration; the raw status. Written again with::

    python3 -m swarm_route_tools.running.foxglove_layout docs/foxglove_layout.json
"""

import json
import sys
from typing import Any, Dict

import foxglove.layouts as fl

from .scene import FRAME
from .scene_feed import SCENE_TOPIC, STATIC_TOPIC, STATUS_JSON_TOPIC

SCENE_PANEL = '3D!swarm_scene'
PLOT_PANEL = 'Plot!swarm_progress'
STATUS_PANEL = 'RawMessages!swarm_status'
WORLD_CENTRE = (10.0, 10.0, 0.0)   # [units] the paper's 20 x 20 world's centre


def _config(model: Any) -> Dict[str, Any]:
    """Return the app's JSON of an SDK configuration object."""
    return json.loads(model.to_json())


def _series(field: str, label: str, color: str) -> fl.PlotSeries:
    return fl.PlotSeries(value=f'{STATUS_JSON_TOPIC}.{field}', label=label, enabled=True,
                         color=color, timestamp_method='receiveTime')


def layout() -> Dict[str, Any]:
    """Return the layout: a 3D panel left, the plot over the status right."""
    scene = fl.ThreeDeeConfig(
        follow_tf=FRAME, fixed_frame=FRAME, follow_mode='follow-none',
        camera_state=fl.ThreeDeeCameraState(perspective=False, distance=30.0, phi=0.0,
                                            theta_offset=0.0, target=WORLD_CENTRE),
        topics={SCENE_TOPIC: fl.BaseRendererSceneUpdateTopicSettings(visible=True),
                STATIC_TOPIC: fl.BaseRendererSceneUpdateTopicSettings(visible=True)},
        layers={'grid': fl.BaseRendererGridLayerSettings(visible=True, frame_id=FRAME,
                                                         size=20.0, divisions=20,
                                                         position=WORLD_CENTRE)})
    plot = fl.PlotConfig(
        paths=[_series('robots_reached', 'robots arrived', '#2ca02c'),
               _series('global_best_fitness', "global best's fitness [units]", '#d62728')],
        x_axis_val='custom', x_axis_label='iteration',
        x_axis_path=fl.PlotXAxisPath(value=f'{STATUS_JSON_TOPIC}.iteration', enabled=True),
        show_legend=True, legend_display='top', show_x_axis_labels=True,
        show_y_axis_labels=True)
    status = fl.RawMessagesConfig(topic_path=STATUS_JSON_TOPIC, diff_enabled=False,
                                  expansion='all')
    return {
        'configById': {SCENE_PANEL: _config(scene), PLOT_PANEL: _config(plot),
                       STATUS_PANEL: _config(status)},
        'globalVariables': {}, 'userNodes': {}, 'playbackConfig': {'speed': 1.0},
        'layout': {'direction': 'row', 'first': SCENE_PANEL, 'splitPercentage': 62,
                   'second': {'direction': 'column', 'first': PLOT_PANEL,
                              'second': STATUS_PANEL, 'splitPercentage': 55}}}


def layout_topics(document: Dict[str, Any]) -> set:
    """Return every topic a layout's panels name (3D topics, plot paths, raw messages)."""
    topics = set()
    for config in document['configById'].values():
        topics.update(config.get('topics', {}))
        paths = [p['value'] for p in config.get('paths', [])]
        paths += [config[k]['value'] for k in ('xAxisPath',) if k in config]
        paths += [config['topicPath']] if 'topicPath' in config else []
        topics.update(path.split('.', 1)[0] for path in paths)
    return topics


def main(argv=None) -> int:
    """Write the layout to the file named in ``argv`` (default: print it)."""
    argv = sys.argv[1:] if argv is None else argv
    text = json.dumps(layout(), indent=2) + '\n'
    if not argv:
        sys.stdout.write(text)
        return 0
    with open(argv[0], 'w', encoding='utf-8') as stream:
        stream.write(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
