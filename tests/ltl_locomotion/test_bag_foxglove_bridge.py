"""The Foxglove bridge process serves live ROS topics to a WebSocket client on loopback."""

import base64
import json
import os
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path

from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from ltl_locomotion_msgs.msg import PlannerStatus

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import private_domain_id, ros_environment  # noqa: E402

PYTHON = sys.executable

PUBLISHER = r'''
import time, rclpy
from rclpy.qos import QoSProfile, DurabilityPolicy
from sensor_msgs.msg import JointState
from ltl_locomotion_msgs.msg import PlannerStatus
rclpy.init()
node = rclpy.create_node("foxglove_test_publisher")
joints = node.create_publisher(JointState, "/joint_states", 10)
latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
status = node.create_publisher(PlannerStatus, "/planner/status", latched)
status.publish(PlannerStatus(state="succeeded"))
end = time.monotonic() + 20.0
while time.monotonic() < end:
    joints.publish(JointState(name=["hip"], position=[0.5]))
    time.sleep(0.02)
'''


def _env():
    return ros_environment(private_domain_id(400))


def _recv_exact(sock, size):
    data = b""
    while len(data) < size:
        chunk = sock.recv(size - len(data))
        if not chunk:
            raise ConnectionError("server closed the connection")
        data += chunk
    return data


def _read_frame(sock):
    opcode_byte, length_byte = _recv_exact(sock, 2)
    length = length_byte & 0x7F
    if length == 126:
        length = struct.unpack(">H", _recv_exact(sock, 2))[0]
    elif length == 127:
        length = struct.unpack(">Q", _recv_exact(sock, 8))[0]
    return opcode_byte & 0x0F, _recv_exact(sock, length)


def _send_text(sock, text):
    payload = text.encode()
    mask = os.urandom(4)
    if len(payload) < 126:
        header = bytes([0x81, 0x80 | len(payload)])
    else:
        header = bytes([0x81, 0x80 | 126]) + struct.pack(">H", len(payload))
    sock.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))


def _connect(port):
    sock = socket.create_connection(("127.0.0.1", port), timeout=10)
    key = base64.b64encode(os.urandom(16)).decode()
    sock.sendall((f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                  f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
                  "Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n").encode())
    response = b""
    while b"\r\n\r\n" not in response:
        response += _recv_exact(sock, 1)
    assert response.startswith(b"HTTP/1.1 101"), response
    return sock


def test_bridge_advertises_ros2msg_channels_and_streams_cdr():
    env = _env()
    bridge = subprocess.Popen([PYTHON, "-m", "ltl_locomotion.bag.foxglove_bridge", "--port", "0",
                               "--ros-args", "-r", "__node:=foxglove_bridge"],
                              env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    publisher = subprocess.Popen([PYTHON, "-c", PUBLISHER], env=env,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        line = bridge.stdout.readline()
        assert line.startswith("foxglove_bridge: listening on ws://127.0.0.1:"), line
        sock = _connect(int(line.rsplit(":", 1)[1]))
        channels = {}
        deadline = time.monotonic() + 20.0
        while not {"/joint_states", "/planner/status"} <= set(channels) and time.monotonic() < deadline:
            opcode, data = _read_frame(sock)
            if opcode == 1:
                message = json.loads(data)
                if message["op"] == "advertise":
                    channels.update({channel["topic"]: channel for channel in message["channels"]})
        assert channels["/planner/status"]["schemaName"] == "ltl_locomotion_msgs/msg/PlannerStatus"
        joint_channel = channels["/joint_states"]
        assert (joint_channel["encoding"], joint_channel["schemaEncoding"]) == ("cdr", "ros2msg")
        assert "MSG: std_msgs/Header" in joint_channel["schema"]
        subscription = {"id": 7, "channelId": joint_channel["id"]}
        _send_text(sock, json.dumps({"op": "subscribe", "subscriptions": [subscription]}))
        while True:
            opcode, data = _read_frame(sock)
            if opcode == 2 and data[0] == 0x01:  # messageData: op, subscription id, log time, payload
                subscription_id, log_time_ns = struct.unpack("<IQ", data[1:13])
                break
        assert subscription_id == 7 and log_time_ns > 0
        received = deserialize_message(data[13:], JointState)
        assert list(received.name) == ["hip"] and list(received.position) == [0.5]
        sock.close()
    finally:
        publisher.terminate()
        bridge.terminate()
        publisher.wait(timeout=10)
        assert bridge.wait(timeout=10) == 0


def _advertised(sock, topics, timeout_s=60.0):
    channels = {}
    deadline = time.monotonic() + timeout_s
    while not set(topics) <= set(channels) and time.monotonic() < deadline:
        opcode, data = _read_frame(sock)
        if opcode == 1:
            message = json.loads(data)
            if message["op"] == "advertise":
                channels.update({channel["topic"]: channel for channel in message["channels"]})
    assert set(topics) <= set(channels), sorted(channels)
    return channels


def _first_message(sock, subscription_id, timeout_s=30.0):
    sock.settimeout(timeout_s)
    while True:
        opcode, data = _read_frame(sock)
        if opcode == 2 and data[0] == 0x01 and struct.unpack("<I", data[1:5])[0] == subscription_id:
            return data[13:]


def test_a_client_that_subscribes_late_still_gets_the_latched_sample():
    """The status is published once, before any client connects; each client that subscribes later,
    one after the other, receives it (Foxglove WebSocket protocol spoken by hand, not the SDK)."""
    env = _env()
    bridge = subprocess.Popen([PYTHON, "-m", "ltl_locomotion.bag.foxglove_bridge", "--port", "0",
                               "--ros-args", "-r", "__node:=foxglove_bridge"],
                              env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    publisher = subprocess.Popen([PYTHON, "-c", PUBLISHER], env=env,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        line = bridge.stdout.readline()
        port = int(line.rsplit(":", 1)[1])
        for subscription_id in (3, 4):
            sock = _connect(port)
            channels = _advertised(sock, ["/planner/status", "/joint_states"])
            # The status went out long before this subscription: only the latch can deliver it.
            time.sleep(1.0)
            _send_text(sock, json.dumps({"op": "subscribe", "subscriptions": [
                {"id": subscription_id, "channelId": channels["/planner/status"]["id"]}]}))
            status = deserialize_message(_first_message(sock, subscription_id), PlannerStatus)
            assert status.state == "succeeded"
            sock.close()
    finally:
        publisher.terminate()
        bridge.terminate()
        publisher.wait(timeout=10)
        assert bridge.wait(timeout=10) == 0
