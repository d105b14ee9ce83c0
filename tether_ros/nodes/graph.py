"""What a node can tell from the ROS graph: publishers that cannot belong to its own run.

A run has exactly one publisher per topic (the node that owns it). ``rclpy`` hands a subscription no
sender identity, so a run cannot sort another run's messages from its own once they arrive; what it can do
is see the second publisher in the graph and refuse to go on.
"""

from __future__ import annotations

from collections.abc import Iterable

from rclpy.node import Node

UNNAMED = "a node not yet named in the graph"
_UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"
"""What rmw gives as the name of an endpoint whose node's description has not arrived yet."""


def _publisher_names(node: Node, topic: str) -> str:
    names = [
        UNNAMED if info.node_name == _UNKNOWN_NODE else f"{info.node_namespace.rstrip('/')}/{info.node_name}"
        for info in node.get_publishers_info_by_topic(topic)
    ]
    return ", ".join(sorted(names)) or "?"


def foreign_publishers(node: Node, own_topics: Iterable[str], read_topics: Iterable[str]) -> str:
    """A sentence naming each topic with more than one publisher, or '' when there is none.

    ``own_topics`` are published by ``node`` itself; ``read_topics`` by one other node of the run each.
    """
    crowded = [topic for topic in (*own_topics, *read_topics) if node.count_publishers(topic) > 1]
    return "; ".join(f"{topic} has publishers {_publisher_names(node, topic)}" for topic in crowded)
