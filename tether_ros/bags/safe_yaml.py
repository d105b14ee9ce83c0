"""YAML of bag metadata, parsed with bounds: no aliases, a limited depth, a limited size.

rosbag2 writes ``metadata.yaml`` (and the ``serialized_metadata`` of each file, and the QoS
strings of its channels) without anchors or aliases and a few levels deep. A document that
has aliases can expand without bound once its values are used (a kilobyte "billion laughs"
becomes gigabytes), and one nested thousands deep exhausts the parser's recursion: both are
refused, as is a document larger than any bag's metadata.
"""

from __future__ import annotations

from typing import Any

import yaml

from .errors import BagError

MAX_YAML_BYTES = 16 * 2**20
"""Largest metadata document read: a bag's metadata, its scenario included, is some kilobytes."""
MAX_YAML_DEPTH = 64
"""Deepest nesting of collections: rosbag2's metadata is seven levels deep."""


class UnsafeYamlError(BagError):
    """A YAML document is not valid, or has aliases, nesting or a size no bag metadata has."""


_EventParser = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""libyaml's parser when PyYAML has it: the pure-Python scanner takes seconds over thousands of open brackets."""


def _check_events(text: str, source: str) -> None:
    """Refuse aliases and deep nesting from the event stream, before anything is built of the document."""
    depth = 0
    for event in yaml.parse(text, Loader=_EventParser):
        problem = ""
        if isinstance(event, yaml.AliasEvent):
            problem = f"alias *{event.anchor}: bag metadata has none (aliases can expand without bound)"
        elif isinstance(event, yaml.CollectionStartEvent):
            depth += 1
            if depth > MAX_YAML_DEPTH:
                problem = f"nested more than {MAX_YAML_DEPTH} levels deep"
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1
        if problem:
            mark = event.start_mark
            where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
            raise UnsafeYamlError(f"{source} is refused: {problem}{where}")


class _BoundedLoader(yaml.SafeLoader):
    """The safe loader, refusing duplicate keys (a document :func:`_check_events` has passed)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[object, object]:
        seen: dict[object, yaml.Node] = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)  # type: ignore[no-untyped-call]
            if isinstance(key, str | int | float | bool) and key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r} (first on line {seen[key].start_mark.line + 1})",
                    key_node.start_mark,
                )  # fmt: skip
            seen[key] = key_node
        return super().construct_mapping(node, deep)  # type: ignore[no-any-return]


def _one_line(error: yaml.YAMLError) -> str:
    """The parser's problem and where it is, on one line."""
    if isinstance(error, yaml.MarkedYAMLError) and error.problem:
        mark = error.problem_mark
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
        return f"{' '.join(error.problem.split())}{where}"
    return " ".join(str(error).split())


def decode_text(data: bytes, source: str) -> str:
    """UTF-8 text of a metadata document; :class:`UnsafeYamlError` for bytes that are not."""
    if len(data) > MAX_YAML_BYTES:
        raise UnsafeYamlError(f"{source} is {len(data):,} bytes, more than the {MAX_YAML_BYTES:,} of any bag metadata")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise UnsafeYamlError(
            f"{source} is not UTF-8 text (byte 0x{data[err.start]:02x} at offset {err.start} is invalid)"
        ) from None


def load_yaml(text: str, source: str) -> Any:
    """Parse one YAML document of bag metadata; :class:`UnsafeYamlError` names ``source`` and the problem."""
    if len(text) > MAX_YAML_BYTES:
        raise UnsafeYamlError(
            f"{source} is {len(text):,} characters, more than the {MAX_YAML_BYTES:,} of any bag metadata"
        )
    try:
        _check_events(text, source)
        loader = _BoundedLoader(text)
        try:
            return loader.get_single_data()
        finally:
            loader.dispose()  # type: ignore[no-untyped-call]
    except yaml.YAMLError as err:
        raise UnsafeYamlError(f"{source} is not valid YAML: {_one_line(err)}") from None
