"""Open a rosbag2 MCAP bag directory without rclpy: metadata, raw CDR messages, decoded messages."""

from __future__ import annotations

from collections.abc import Collection, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mcap.exceptions import McapError
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader, AnyReaderError

from .errors import NotABagError, RepairError, UnknownTopicError
from .metadata import SCENARIO_KEY, SCENARIO_NAME_KEY, STORAGE_IDENTIFIER, BagMetadata, TopicMetadata, read_metadata
from .repair import _read_intact, _scan  # repair's detector: the one place that knows what an intact file is
from .types import project_typestore

REPAIR_HINT = "run `tether bag repair` on it"


@dataclass(frozen=True)
class RawMessage:
    """One recorded message, still CDR-encoded."""

    topic: str
    type_name: str
    log_time_ns: int
    publish_time_ns: int
    data: bytes


@dataclass(frozen=True)
class FileCheck:
    """Whether a storage file ends properly, and what of it is readable."""

    path: Path
    complete: bool
    """It has its summary and footer: the writer closed it."""
    readable_messages: int
    readable_start_ns: int
    readable_end_ns: int
    topic_counts: dict[str, int]
    """Readable messages per topic."""
    trailing_bytes: int
    """Bytes after the last complete record of an incomplete file (an interrupted write), 0 otherwise."""

    def describe(self) -> str:
        """One line for a file that does not end properly."""
        return (
            f"{self.path} does not end properly (no summary or footer: the recording was interrupted or the "
            f"file truncated); {self.trailing_bytes:,} bytes follow its last complete record"
        )


def check_file(path: Path) -> FileCheck:
    """Read the summary of ``path``, or, when it has none, scan its data section as repair would."""
    intact = _read_intact(path)
    content = intact if intact is not None else _scan(path)
    counts: dict[str, int] = {}
    for channel_id, count in content.counts.items():
        topic = content.channels[channel_id].topic
        counts[topic] = counts.get(topic, 0) + count
    trailing = 0 if intact is not None else content.discarded_bytes
    return FileCheck(path, intact is not None, content.message_count, content.start_ns, content.end_ns, counts,
                     trailing)  # fmt: skip


class BagReader:
    """A bag directory opened for reading; validates the layout on construction."""

    def __init__(self, bag_dir: Path | str) -> None:
        self.path = Path(bag_dir)
        if not self.path.exists():
            raise NotABagError(f"{self.path} does not exist")
        self.metadata: BagMetadata = read_metadata(self.path)
        if self.metadata.storage_identifier != STORAGE_IDENTIFIER:
            storage = self.metadata.storage_identifier
            raise NotABagError(f"{self.path} uses storage {storage!r}; only {STORAGE_IDENTIFIER!r} is supported")
        missing = [name for name in self.metadata.relative_file_paths if not (self.path / name).is_file()]
        if missing:
            raise NotABagError(f"{self.path} lists missing storage files: {', '.join(missing)}")
        if not self.metadata.relative_file_paths:
            raise NotABagError(f"{self.path} lists no storage files")

    @property
    def files(self) -> list[Path]:
        return [self.path / name for name in self.metadata.relative_file_paths]

    @property
    def topics(self) -> dict[str, TopicMetadata]:
        return {topic.name: topic for topic in self.metadata.topics}

    def topic(self, name: str) -> TopicMetadata:
        """Metadata of one topic; :class:`UnknownTopicError` lists the bag's topics."""
        found = self.metadata.topic(name)
        if found is None:
            raise UnknownTopicError(name, self.topics)
        return found

    @property
    def scenario_name(self) -> str | None:
        return self.metadata.custom_data.get(SCENARIO_NAME_KEY)

    @property
    def scenario_text(self) -> str | None:
        return self.metadata.custom_data.get(SCENARIO_KEY)

    def check_files(self) -> list[FileCheck]:
        """:func:`check_file` of each storage file; :class:`NotABagError` for a file that is not MCAP at all."""
        checks = []
        for path in self.files:
            try:
                checks.append(check_file(path))
            except RepairError as err:
                raise NotABagError(f"{path}: {err}") from None
        return checks

    def _unreadable(self, path: Path, err: Exception) -> NotABagError:
        """The error for a file a reader refused: a truncated file says so, anything else gives the reader's reason."""
        incomplete = [check for check in self.check_files() if not check.complete]
        if incomplete:
            return NotABagError(f"{incomplete[0].describe()}; {REPAIR_HINT}")
        return NotABagError(f"{path} cannot be read ({err}); {REPAIR_HINT}")

    def raw_messages(
        self,
        topics: Collection[str] | None = None,
        start_ns: int | None = None,
        end_ns: int | None = None,
    ) -> Iterator[RawMessage]:
        """Messages in log-time order (files in order), optionally limited in topics and time.

        ``end_ns`` is exclusive, like MCAP's own time filters.
        """
        for name in topics or ():
            self.topic(name)
        for path in self.files:
            try:
                with path.open("rb") as stream:
                    reader = make_reader(stream)
                    for schema, channel, message in reader.iter_messages(
                        topics=list(topics) if topics is not None else None,
                        start_time=start_ns,
                        end_time=end_ns,
                        log_time_order=True,
                    ):
                        yield RawMessage(
                            topic=channel.topic,
                            type_name=schema.name if schema is not None else "",
                            log_time_ns=message.log_time,
                            publish_time_ns=message.publish_time,
                            data=message.data,
                        )
            except (McapError, ValueError, EOFError) as err:
                raise self._unreadable(path, err) from None

    def decoded_messages(self, topic: str) -> Iterator[tuple[int, Any]]:
        """``(log_time_ns, message)`` of one topic, decoded with the bag's own definitions."""
        with self.open_any_reader() as reader:
            connections = [c for c in reader.connections if c.topic == topic]
            if not connections:
                raise UnknownTopicError(topic, self.topics)
            for connection, log_time_ns, data in reader.messages(connections=connections):
                yield log_time_ns, reader.deserialize(data, connection.msgtype)

    @contextmanager
    def open_any_reader(self) -> Iterator[AnyReader]:
        """An open rosbags reader over this bag; the project's types serve bags that carry none."""
        try:
            reader = AnyReader([self.path], default_typestore=project_typestore())
            reader.open()
        except (AnyReaderError, FileNotFoundError) as err:
            raise self._unreadable(self.path, err) from None
        try:
            yield reader
        finally:
            reader.close()
