"""Bag throughput: BagWriter against the bare mcap writer, and loading a 24 h state bag.

Prints numbers, asserts nothing. Run: `python benchmarks/bench_bags.py [--messages N]`.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from mcap.writer import CompressionType
from mcap.writer import Writer as McapWriter

from tether_ros.bags.analysis import read_topic
from tether_ros.bags.qos import DEFAULT_PROFILE
from tether_ros.bags.types import message_type_info, new_message, project_typestore
from tether_ros.bags.writer import BagWriter, WriterOptions

STATE_TYPE = "tether_msgs/msg/TetherState"
STATE_TOPIC = "/tether/state"
NANOSECONDS_PER_SECOND = 1_000_000_000
SECONDS_PER_DAY = 86_400
DEFAULT_MESSAGES = 200_000
VARIANTS = 64  # distinct payloads cycled through, so compression sees realistic variety


def state_payloads(count: int) -> list[bytes]:
    """``count`` TetherState CDR payloads of the real size with varying values."""
    template = new_message(STATE_TYPE)
    store = project_typestore()
    payloads = []
    for step in range(count):
        template.step = step
        template.header.stamp.sec = step
        template.r = 6.878e6 + 17.0 * step
        template.psi = 1e-3 * step
        template.com_position.x = 6.878e6 * (1.0 - 1e-9 * step)
        payloads.append(bytes(store.serialize_cdr(template, STATE_TYPE)))
    return payloads


def time_bag_writer(path: Path, payloads: list[bytes], messages: int, compression: str) -> float:
    start = time.perf_counter()
    with BagWriter(path, WriterOptions(compression=compression)) as writer:
        writer.add_topic(STATE_TOPIC, STATE_TYPE, [DEFAULT_PROFILE])
        for index in range(messages):
            stamp = index * NANOSECONDS_PER_SECOND
            writer.write(STATE_TOPIC, payloads[index % len(payloads)], stamp, stamp)
    return time.perf_counter() - start


def time_raw_mcap(path: Path, payloads: list[bytes], messages: int, compression: str) -> float:
    info = message_type_info(STATE_TYPE)
    start = time.perf_counter()
    with path.open("wb") as stream:
        writer = McapWriter(stream, compression=CompressionType.ZSTD if compression == "zstd" else CompressionType.NONE)
        writer.start(profile="ros2", library="bench")
        schema = writer.register_schema(STATE_TYPE, "ros2msg", info.schema_text.encode())
        channel = writer.register_channel(STATE_TOPIC, "cdr", schema, {"topic_type_hash": info.rihs01})
        for index in range(messages):
            stamp = index * NANOSECONDS_PER_SECOND
            writer.add_message(channel, stamp, payloads[index % len(payloads)], stamp)
        writer.finish()  # type: ignore[no-untyped-call]
    return time.perf_counter() - start


def bench_writers(work: Path, messages: int) -> None:
    payloads = state_payloads(VARIANTS)
    print(f"writer, {messages} TetherState messages of {len(payloads[0])} bytes each")
    for compression in ("none", "zstd"):
        ours = time_bag_writer(work / f"bag_{compression}", payloads, messages, compression)
        raw = time_raw_mcap(work / f"raw_{compression}.mcap", payloads, messages, compression)
        size_mb = (work / f"bag_{compression}" / f"bag_{compression}_0.mcap").stat().st_size / 1e6
        print(
            f"  compression {compression:>4}: BagWriter {messages / ours:10.0f} msg/s, bare mcap writer "
            f"{messages / raw:10.0f} msg/s, BagWriter speed = {raw / ours:4.2f} x bare, file {size_mb:6.1f} MB"
        )


def bench_day_load(work: Path) -> None:
    path = work / "day"
    start = time.perf_counter()
    payloads = state_payloads(SECONDS_PER_DAY)
    with BagWriter(path) as writer:
        writer.add_topic(STATE_TOPIC, STATE_TYPE, [DEFAULT_PROFILE])
        for index, data in enumerate(payloads):
            writer.write(STATE_TOPIC, data, index * NANOSECONDS_PER_SECOND)
    built = time.perf_counter() - start
    start = time.perf_counter()
    table = read_topic(path, STATE_TOPIC)
    loaded = time.perf_counter() - start
    start = time.perf_counter()
    frame = table.to_frame()
    framed = time.perf_counter() - start
    print(f"analysis, 24 h at 1 s ({SECONDS_PER_DAY} states, built in {built:.1f} s)")
    print(f"  read_topic: {loaded:.2f} s for {len(table)} rows x {len(table.columns)} columns")
    print(f"  to_frame:   {framed:.2f} s ({frame.shape[0]} x {frame.shape[1]})")
    start = time.perf_counter()
    read_topic(path, STATE_TOPIC, ["r", "psi", "com_position.x"])
    print(f"  read_topic of 3 fields: {time.perf_counter() - start:.2f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--messages", type=int, default=DEFAULT_MESSAGES, help="messages per writer run")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench_bags_") as directory:
        work = Path(directory)
        bench_writers(work, args.messages)
        bench_day_load(work)


if __name__ == "__main__":
    main()
