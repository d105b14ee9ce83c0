"""Make an interrupted recording readable again, without destroying anything.

A recorder that is killed leaves ``.mcap`` files without summary or footer (and possibly a
record cut in half) and a ``metadata.yaml`` that lags behind. Repair keeps every complete
record of the data section up to the first incomplete or corrupt one, rewrites each broken
file as a valid MCAP file (the original is kept beside it as ``<file>.corrupt``), and
rebuilds ``metadata.yaml`` from what the files hold, keeping the old custom data.
"""

from __future__ import annotations

import mmap
import re
import struct
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path

import yaml
import zstandard
from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Header, Message, Metadata, Schema
from mcap.stream_reader import breakup_chunk
from mcap.writer import CompressionType
from mcap.writer import Writer as McapWriter

from .errors import BagError, NotABagError, RepairError
from .metadata import (
    MCAP_METADATA_KEY,
    MCAP_METADATA_NAME,
    METADATA_FILE,
    BagMetadata,
    FileMetadata,
    TopicMetadata,
    metadata_from_dict,
    read_metadata,
    serialized_metadata,
    write_metadata,
)
from .qos import InvalidQosError, profiles_from_yaml
from .writer import COMPRESSIONS, DEFAULT_CHUNK_SIZE_BYTES

MCAP_MAGIC = b"\x89MCAP0\r\n"
RECORD_PREFIX_BYTES = 9  # opcode (1) + length (8)
BACKUP_SUFFIX = ".corrupt"
_FILE_INDEX = re.compile(r"_(\d+)\.mcap$")


@dataclass
class _FileContent:
    """What one storage file holds: channels with their schema, messages, metadata records."""

    path: Path
    header: Header | None = None
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    metadata_records: list[Metadata] = field(default_factory=list)
    counts: dict[int, int] = field(default_factory=dict)
    start_ns: int = 0
    end_ns: int = 0
    compression: str = "none"
    discarded_bytes: int = 0

    @property
    def message_count(self) -> int:
        return sum(self.counts.values())


@dataclass(frozen=True)
class FileRepair:
    """The outcome for one storage file."""

    path: Path
    repaired: bool
    message_count: int
    discarded_bytes: int  # bytes not carried over: an incomplete or corrupt tail, or a summary rebuilt
    backup: Path | None


@dataclass(frozen=True)
class RepairResult:
    bag_dir: Path
    files: tuple[FileRepair, ...]
    metadata: BagMetadata

    @property
    def repaired_files(self) -> int:
        return sum(1 for f in self.files if f.repaired)


def storage_files(bag_dir: Path) -> list[Path]:
    """The bag's ``.mcap`` files ordered by their split index."""

    def order(path: Path) -> tuple[int, str]:
        match = _FILE_INDEX.search(path.name)
        return (int(match.group(1)) if match else -1, path.name)

    return sorted((p for p in bag_dir.glob("*.mcap") if p.is_file()), key=order)


_RECORD_PARSERS: dict[int, Callable[[ReadDataStream], object]] = {
    Opcode.HEADER: Header.read,
    Opcode.SCHEMA: Schema.read,
    Opcode.CHANNEL: Channel.read,
    Opcode.METADATA: Metadata.read,
}


def _scan(path: Path) -> _FileContent:
    """Every complete, valid record of the data section, up to the first that is not."""
    content = _FileContent(path)
    size = path.stat().st_size
    if size < len(MCAP_MAGIC):
        raise RepairError(f"too short to be an MCAP file ({size} bytes)")
    with path.open("rb") as stream, mmap.mmap(stream.fileno(), 0, access=mmap.ACCESS_READ) as data:
        if data[: len(MCAP_MAGIC)] != MCAP_MAGIC:
            raise RepairError("not an MCAP file (bad magic)")
        offset = len(MCAP_MAGIC)
        while offset + RECORD_PREFIX_BYTES <= size:
            opcode = data[offset]
            (length,) = struct.unpack_from("<Q", data, offset + 1)
            end = offset + RECORD_PREFIX_BYTES + length
            if end > size or opcode in (Opcode.DATA_END, Opcode.FOOTER):
                break
            body = ReadDataStream(BytesIO(data[offset + RECORD_PREFIX_BYTES : end]))
            try:
                if opcode == Opcode.MESSAGE:
                    _take(content, Message.read(body, length))
                elif opcode == Opcode.CHUNK:
                    _take_chunk(content, Chunk.read(body))
                elif opcode in _RECORD_PARSERS:
                    _take(content, _RECORD_PARSERS[opcode](body))
            except (McapError, ValueError, struct.error, zstandard.ZstdError):
                break
            offset = end
    content.discarded_bytes = size - offset
    return content


def _take_chunk(content: _FileContent, chunk: Chunk) -> None:
    records = breakup_chunk(chunk, validate_crc=True)  # raises before anything is taken
    content.compression = chunk.compression or "none"
    for record in records:
        _take(content, record)


def _take(content: _FileContent, record: object) -> None:
    if isinstance(record, Header):
        content.header = record
    elif isinstance(record, Schema):
        content.schemas[record.id] = record
    elif isinstance(record, Channel):
        content.channels[record.id] = record
    elif isinstance(record, Message):
        if record.channel_id not in content.channels:
            return  # its channel record was lost: the message cannot be interpreted
        _count(content, record.channel_id, record.log_time, record.log_time, 1)
        content.messages.append(record)
    elif isinstance(record, Metadata):
        content.metadata_records.append(record)


def _count(content: _FileContent, channel_id: int, start_ns: int, end_ns: int, count: int) -> None:
    if count == 0:
        return
    if content.message_count == 0:
        content.start_ns, content.end_ns = start_ns, end_ns
    else:
        content.start_ns = min(content.start_ns, start_ns)
        content.end_ns = max(content.end_ns, end_ns)
    content.counts[channel_id] = content.counts.get(channel_id, 0) + count


def _read_intact(path: Path) -> _FileContent | None:
    """The summary of a file that was closed properly, or None."""
    try:
        with path.open("rb") as stream:
            stream.seek(-len(MCAP_MAGIC), 2)
            if stream.read() != MCAP_MAGIC:
                return None
            stream.seek(0)
            reader = make_reader(stream)
            summary = reader.get_summary()
            if summary is None or summary.statistics is None:
                return None
            content = _FileContent(path, header=reader.get_header())
            content.schemas = dict(summary.schemas)
            content.channels = dict(summary.channels)
            content.metadata_records = list(reader.iter_metadata())
    except (McapError, OSError, ValueError, struct.error):
        return None
    statistics = summary.statistics
    for channel_id, count in statistics.channel_message_counts.items():
        _count(content, channel_id, statistics.message_start_time, statistics.message_end_time, count)
    return content


def _unique_backup(path: Path) -> Path:
    candidate = path.with_name(path.name + BACKUP_SUFFIX)
    index = 1
    while candidate.exists():
        candidate = path.with_name(f"{path.name}{BACKUP_SUFFIX}.{index}")
        index += 1
    return candidate


def _rewrite(content: _FileContent, bag_metadata: BagMetadata) -> Path:
    """Write ``content`` as a valid file in place of the original; returns the backup path."""
    temporary = content.path.with_name(content.path.name + ".repairing")
    with temporary.open("wb") as stream:
        writer = McapWriter(
            stream,
            chunk_size=DEFAULT_CHUNK_SIZE_BYTES,
            compression=COMPRESSIONS.get(content.compression, CompressionType.NONE),
        )
        header = content.header or Header(profile="ros2", library="")
        writer.start(profile=header.profile, library=header.library)
        schema_ids = {
            old: writer.register_schema(schema.name, schema.encoding, schema.data)
            for old, schema in content.schemas.items()
        }
        channel_ids = {
            old: writer.register_channel(
                channel.topic, channel.message_encoding, schema_ids.get(channel.schema_id, 0), channel.metadata
            )
            for old, channel in content.channels.items()
        }
        for message in content.messages:
            writer.add_message(
                channel_ids[message.channel_id], message.log_time, message.data, message.publish_time, message.sequence
            )
        for record in content.metadata_records:
            if record.name != MCAP_METADATA_NAME:
                writer.add_metadata(record.name, record.metadata)
        writer.add_metadata(MCAP_METADATA_NAME, {MCAP_METADATA_KEY: serialized_metadata(bag_metadata)})
        writer.finish()  # type: ignore[no-untyped-call]  # mcap's writer is unannotated
    backup = _unique_backup(content.path)
    content.path.rename(backup)
    temporary.rename(content.path)
    return backup


def _previous_metadata(bag_dir: Path, contents: Sequence[_FileContent]) -> BagMetadata | None:
    """metadata.yaml as it was, else the newest ``rosbag2`` record found in the files."""
    try:
        return read_metadata(bag_dir)
    except NotABagError:
        pass
    for content in reversed(contents):
        for record in reversed(content.metadata_records):
            if record.name == MCAP_METADATA_NAME and MCAP_METADATA_KEY in record.metadata:
                try:
                    return metadata_from_dict(yaml.safe_load(record.metadata[MCAP_METADATA_KEY]))
                except (yaml.YAMLError, KeyError, TypeError, ValueError, BagError):
                    continue
    return None


def rebuild_metadata(contents: Sequence[_FileContent], previous: BagMetadata | None) -> BagMetadata:
    """Bag metadata from the files' channels and counts; custom data from ``previous``."""
    topics: dict[str, TopicMetadata] = {}
    files = []
    for content in contents:
        files.append(
            FileMetadata(content.path.name, content.start_ns, content.end_ns - content.start_ns, content.message_count)
        )
        for channel_id, channel in content.channels.items():
            schema = content.schemas.get(channel.schema_id)
            try:
                qos = tuple(profiles_from_yaml(channel.metadata.get("offered_qos_profiles")))
            except InvalidQosError:
                qos = ()
            known = topics.get(channel.topic)
            count = content.counts.get(channel_id, 0) + (known.message_count if known else 0)
            topics[channel.topic] = TopicMetadata(
                name=channel.topic,
                type=schema.name if schema else (known.type if known else ""),
                type_description_hash=channel.metadata.get("topic_type_hash", ""),
                message_count=count,
                offered_qos_profiles=qos,
                serialization_format=channel.message_encoding,
            )
    with_messages = [c for c in contents if c.message_count]
    start = min((c.start_ns for c in with_messages), default=0)
    end = max((c.end_ns for c in with_messages), default=0)
    return BagMetadata(
        starting_time_ns=start,
        duration_ns=end - start,
        message_count=sum(c.message_count for c in contents),
        topics=tuple(topics.values()),
        files=tuple(files),
        custom_data=dict(previous.custom_data) if previous else {},
    )


def repair_bag(bag_dir: Path | str) -> RepairResult:
    """Repair every broken file of ``bag_dir`` and rewrite its metadata.yaml."""
    bag_dir = Path(bag_dir)
    if not bag_dir.is_dir():
        raise RepairError(f"{bag_dir} is not a directory")
    paths = storage_files(bag_dir)
    if not paths:
        raise RepairError(f"{bag_dir} holds no .mcap files")
    contents: list[_FileContent] = []
    broken: set[Path] = set()
    for path in paths:
        intact = _read_intact(path)
        if intact is None:
            try:
                intact = _scan(path)
            except RepairError as err:
                raise RepairError(f"{path}: {err}") from None
            broken.add(path)
        contents.append(intact)
    previous = _previous_metadata(bag_dir, contents)
    metadata = rebuild_metadata(contents, previous)
    outcomes = []
    for content in contents:
        backup = _rewrite(content, metadata) if content.path in broken else None
        outcomes.append(
            FileRepair(content.path, backup is not None, content.message_count, content.discarded_bytes, backup)
        )
    if (bag_dir / METADATA_FILE).exists():
        old_text = (bag_dir / METADATA_FILE).read_bytes()
        write_metadata(bag_dir, metadata)
        if (bag_dir / METADATA_FILE).read_bytes() != old_text:
            _unique_backup(bag_dir / METADATA_FILE).write_bytes(old_text)
    else:
        write_metadata(bag_dir, metadata)
    return RepairResult(bag_dir, tuple(outcomes), metadata)
