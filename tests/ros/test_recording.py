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

"""``run --record`` writes a rosbag2 bag that any reader decodes; ``inspect`` replays it."""

import json
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from google.protobuf.json_format import MessageToDict
from mcap.reader import make_reader
from PIL import Image
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from ros_support import spin_until
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_types_from_msg, get_typestore, Stores
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_tools.running import run_log
from swarm_route_util.interfaces import every_message, LATCHED_QOS, STATUS_TOPIC
import yaml

pytestmark = pytest.mark.ros

CLI = [sys.executable, '-m', 'swarm_route_tools.cli']
RUN_TIMEOUT = 120.0   # [s]
ROBOTS, SEED = 4, 2   # completes in 26 iterations
TOPICS = {'/swarm/broadcast', '/swarm/status', '/world/obstacles', '/world/markers'} | {
    f'/robot_{r}/path' for r in range(ROBOTS)}


def cli(*args, cwd):
    return subprocess.run(CLI + list(args), capture_output=True, text=True,
                          timeout=RUN_TIMEOUT, cwd=cwd)


def read_bag(path):
    """Return {topic: [decoded messages]} using only the definitions stored in the bag."""
    messages = {}
    with Reader(path) as reader:
        typestore = get_typestore(Stores.EMPTY)
        types = {}
        for connection in reader.connections:
            assert connection.msgdef.data, f'{connection.topic} has no stored definition'
            types.update(get_types_from_msg(connection.msgdef.data, connection.msgtype))
        typestore.register(types)
        for connection, _, raw in reader.messages():
            messages.setdefault(connection.topic, []).append(
                typestore.deserialize_cdr(raw, connection.msgtype))
    return messages


def without_times(result):
    return {k: v for k, v in result.items() if k not in ('wall_time_s', 'timing')}


@pytest.fixture
def recorded(ros_domain_id, tmp_path):
    """Record a 4-robot run in separate processes; return its folder, bag and JSON."""
    done = cli('run', '--robots', str(ROBOTS), '--seed', str(SEED), '--record', 'bag',
               '--json', 'live.json', cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert 'recorded the run into bag' in done.stdout
    return tmp_path, tmp_path / 'bag', json.loads((tmp_path / 'live.json').read_text())


def test_bag_holds_every_topic_decodable_from_its_own_definitions(recorded):
    _, bag, live = recorded
    messages = read_bag(bag)
    assert set(messages) == TOPICS
    iterations = live['iterations']
    assert len(messages['/swarm/broadcast']) == ROBOTS * (iterations + 1)
    assert sorted((m.robot_id, m.iteration) for m in messages['/swarm/broadcast']) == [
        (r, k) for r in range(ROBOTS) for k in range(iterations + 1)]
    statuses = messages['/swarm/status']
    assert statuses[-1].phase == SwarmStatus.PHASE_COMPLETE
    assert statuses[-1].iteration == iterations
    # The world's last drawing is in the bag: each robot's path is its route.
    for robot in live['robots']:
        path = messages[f'/robot_{robot["id"]}/path'][-1]
        assert path.header.frame_id == 'world'
        assert [[p.pose.position.x, p.pose.position.y] for p in path.poses] == robot['route']
    with open(bag / 'metadata.yaml', encoding='utf-8') as stream:
        info = yaml.safe_load(stream)['rosbag2_bagfile_information']
    assert info['storage_identifier'] == 'mcap'
    qos = {t['topic_metadata']['name']: t['topic_metadata']['offered_qos_profiles'][0]
           for t in info['topics_with_message_count']}
    assert qos['/swarm/status']['durability'] == 'transient_local'
    assert qos['/swarm/status']['depth'] == 1


def test_inspect_gives_the_live_json(recorded):
    folder, bag, live = recorded
    done = cli('inspect', str(bag), '--json', 'replay.json', cwd=folder)
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"COMPLETE after {live['iterations']} iterations" in done.stdout
    replay = json.loads((folder / 'replay.json').read_text())
    assert without_times(replay) == without_times(live)

    # A bag without our metadata (as ros2 bag record writes it) needs the run's scenario,
    # and is checked against it.
    foreign = folder / 'foreign'
    foreign.mkdir()
    os.link(bag / 'bag.mcap', foreign / 'foreign.mcap')
    metadata = yaml.safe_load((bag / 'metadata.yaml').read_text())
    information = metadata['rosbag2_bagfile_information']
    information.pop('custom_data')
    information['relative_file_paths'] = ['foreign.mcap']
    information['files'][0]['path'] = 'foreign.mcap'
    (foreign / 'metadata.yaml').write_text(yaml.safe_dump(metadata))
    done = cli('inspect', str(foreign), '--seed', str(SEED), '--json', 'foreign.json',
               cwd=folder)
    assert done.returncode == 0, done.stdout + done.stderr
    assert 'no swarm_route metadata' in done.stdout
    assert without_times(json.loads((folder / 'foreign.json').read_text())) == without_times(
        live)
    wrong = cli('inspect', str(foreign), '--seed', str(SEED + 1), cwd=folder)
    assert wrong.returncode == 2
    assert 'obstacles on /world/obstacles' in wrong.stderr


def mcap_messages(path):
    """Return {topic: [decoded message dicts]} of an MCAP file, with the schemas it holds."""
    decoders, messages = {}, {}
    with open(path, 'rb') as stream:
        for schema, channel, message in make_reader(stream).iter_messages():
            if channel.id not in decoders:
                if channel.message_encoding == 'json':
                    assert schema.encoding == 'jsonschema', schema.encoding
                    decoders[channel.id] = json.loads
                else:
                    assert (channel.message_encoding, schema.encoding) == ('protobuf',
                                                                           'protobuf')
                    pool = descriptor_pool.DescriptorPool()
                    for file in descriptor_pb2.FileDescriptorSet.FromString(schema.data).file:
                        pool.Add(file)
                    cls = message_factory.GetMessageClass(pool.FindMessageTypeByName(
                        schema.name))
                    decoders[channel.id] = lambda data, cls=cls: MessageToDict(
                        cls.FromString(data), preserving_proto_field_name=True)
            messages.setdefault(channel.topic, []).append(decoders[channel.id](message.data))
    return messages


def test_inspect_writes_the_scene_into_an_mcap_and_the_run_into_a_gif(recorded):
    folder, bag, live = recorded
    done = cli('inspect', str(bag), '--scene', 'scene.mcap', '--animate', 'run.gif',
               cwd=folder)
    assert done.returncode == 0, done.stdout + done.stderr
    assert 'wrote the scene of' in done.stdout and 'wrote run.gif' in done.stdout
    messages = mcap_messages(folder / 'scene.mcap')
    assert set(messages) == {'/swarm/scene', '/swarm/scene/static', '/swarm/status_json'}
    # Every robot at every iteration, where the run's route has it.
    seen = {}
    for update in messages['/swarm/scene']:
        for entity in update.get('entities', []):
            if entity['id'].startswith('robot_'):
                k = int({kv['key']: kv['value'] for kv in entity['metadata']}['iteration'])
                p = entity['cylinders'][0]['pose']['position']
                seen[int(entity['id'][6:]), k] = [p.get('x', 0.0), p.get('y', 0.0)]
    assert seen == {(r['id'], k): position for r in live['robots']
                    for k, position in enumerate(r['route'])}
    statuses = messages['/swarm/status_json']
    assert statuses[-1]['phase'] == 'COMPLETE'
    assert statuses[-1]['iteration'] == live['iterations']
    static = [e for u in messages['/swarm/scene/static'] for e in u.get('entities', [])]
    assert {e['id'] for e in static} == {'obstacles_unseen', 'obstacles_discovered', 'target'}
    # Written again over it: refused, the file kept.
    again = cli('inspect', str(bag), '--scene', 'scene.mcap', cwd=folder)
    assert again.returncode == 2 and 'exists already' in again.stderr
    gif = Image.open(folder / 'run.gif')
    assert gif.format == 'GIF' and gif.n_frames > live['iterations'] // 2


def test_sigint_midway_leaves_a_complete_bag(ros_domain_id, ros_context, tmp_path):
    # Seed 4 does not complete within 500 iterations: the run is still going at the signal.
    process = subprocess.Popen(CLI + ['run', '--robots', '3', '--seed', '4', '--record', 'bag'],
                               cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    node = rclpy.create_node('status_watcher', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    seen = []
    node.create_subscription(SwarmStatus, STATUS_TOPIC,
                             lambda m: seen.append((m.iteration, m.phase)),
                             every_message(LATCHED_QOS))
    try:
        deadline = time.monotonic() + 60.0
        while not (seen and seen[-1][0] >= 20):
            assert time.monotonic() < deadline, 'timed out waiting for iteration 20'
            assert process.poll() is None, process.communicate()
            executor.spin_once(timeout_sec=0.05)
        process.send_signal(signal.SIGINT)
        out, err = process.communicate(timeout=30.0)
    finally:
        if process.poll() is None:
            process.kill()
        executor.shutdown()
        node.destroy_node()
    assert process.returncode == 130, out + err
    recorded = [(m.iteration, m.phase) for m in read_bag(Path(tmp_path, 'bag'))['/swarm/status']]
    assert set(seen) <= set(recorded)
    running = [k for k, phase in recorded if phase == SwarmStatus.PHASE_RUNNING]
    assert running == list(range(1, len(running) + 1))


def test_a_drain_takes_every_message_the_readers_hold(ros_context, tmp_path):
    # A drain that stopped after idle_s without a delivery lost ten statuses of a bag on a
    # loaded host (its first turn of a fresh executor took longer than that). idle_s = 0
    # stands for that host: what the readers hold is taken all the same.
    from swarm_route_core.scenario import resolve, Scenario
    from swarm_route_msgs.msg import Fault
    from swarm_route_tools.running.recorder import BagRecorder
    from swarm_route_util.interfaces import FAULT_QOS, FAULT_TOPIC

    recorder = BagRecorder(str(tmp_path / 'bag'), resolve(Scenario(robots=2, seed=1)),
                           context=ros_context)
    peer = rclpy.create_node('peer', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(peer)
    heard = []
    peer.create_subscription(Fault, FAULT_TOPIC, heard.append, every_message(FAULT_QOS))
    faults = peer.create_publisher(Fault, FAULT_TOPIC, FAULT_QOS)
    try:
        spin_until(executor, lambda: faults.get_subscription_count() == 2, what='both readers')
        for iteration in range(50):
            faults.publish(Fault(robot_id=iteration % 2, iteration=iteration, reason='test'))
        # The peer's reader, in the same participant, has them all: so has the recorder's.
        spin_until(executor, lambda: len(heard) == 50, what='the 50 faults')
        recorder.drain(idle_s=0.0)
    finally:
        recorder.close()
        executor.shutdown()
        peer.destroy_node()
        recorder.destroy_node()
    assert [m.iteration for m in read_bag(tmp_path / 'bag')[FAULT_TOPIC]] == list(range(50))


def test_run_log_phases_are_the_messages():
    assert (run_log.PHASE_WAITING, run_log.PHASE_RUNNING, run_log.PHASE_COMPLETE,
            run_log.PHASE_FAILED) == (SwarmStatus.PHASE_WAITING, SwarmStatus.PHASE_RUNNING,
                                      SwarmStatus.PHASE_COMPLETE, SwarmStatus.PHASE_FAILED)


def test_a_run_among_moving_obstacles_replays_to_the_live_json(ros_domain_id, tmp_path):
    # The safe profile among moving obstacles: the bag's /world/obstacles shows them where
    # they last were, and inspect rebuilds the same run (moving obstacles included).
    scenario = os.path.abspath('scenarios/hard/moving.yaml')
    done = cli('run', '--scenario', scenario, '--profile', 'safe', '--robots', '4', '--seed',
               '2', '--record', 'bag', '--json', 'live.json', cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert '3 obstacles and 4 moving' in done.stdout
    live = json.loads((tmp_path / 'live.json').read_text())
    assert len(live['moving_obstacles']) == 4 and live['violations']['inside_obstacle'] == 0
    done = cli('inspect', 'bag', '--json', 'replay.json', cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    replay = json.loads((tmp_path / 'replay.json').read_text())
    assert without_times(replay) == without_times(live)
    truth = read_bag(str(tmp_path / 'bag'))['/world/obstacles']
    assert len(truth) > 1   # republished as the obstacles moved
    assert sum((o.velocity.x, o.velocity.y) != (0.0, 0.0) for o in truth[-1].obstacles) == 4
